"""Mode shapes from a CalculiX result file (``.frd``, ASCII) of a ``*FREQUENCY`` step.

The CalculiX manual (section "Result (frd) file") describes the records read here: the node
block (``2C``: one ``-1`` record per node, its number and coordinates), and per mode a
parameter header (``1PSTEP``) and a ``100CL`` result block whose value is the mode's frequency
in cycles per time unit, with the ``DISP`` data set (``-4  DISP``, then one ``-1`` record per
node: number and the three displacement components). Records are fixed width: ``-1`` in
columns 1-3, the node number in the next 10, then 12 columns per value. The deck needs
``*NODE FILE`` with ``U`` in its step for ccx to write the displacements.

Shell elements are expanded into solids by CalculiX, which writes the results of the extra
nodes too; the caller picks the nodes of its own model by number.
"""

import dataclasses

import numpy as np

from .deck import DeckError, read_deck_file

__all__ = ["FrdModes", "read_frd_modes"]


@dataclasses.dataclass(frozen=True)
class FrdModes:
    """The modes of an ``.frd`` file, in its units.

    Attributes
    ----------
    node_ids : (n,) int
    coordinates : (n, 3) float
    frequency_hz : (m,) float
        Every mode of the step, rigid-body ones included, ascending as written.
    displacements : (m, n, 3) float
        Per mode, at ``node_ids``.
    """

    node_ids: np.ndarray
    coordinates: np.ndarray
    frequency_hz: np.ndarray
    displacements: np.ndarray


def _values(line, count, where):
    try:
        return [float(line[13 + 12 * i:25 + 12 * i]) for i in range(count)]
    except ValueError:
        raise DeckError(f"{where}: not a result record of three values: {line.strip()!r}") \
            from None


def read_frd_modes(path):
    """Read the node coordinates and the modes' displacements of a CalculiX ``.frd`` file.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    FrdModes

    Raises
    ------
    fem.deck.DeckError
        A file that is not an ASCII ``.frd`` of a frequency step with displacements.
    """
    text, name = read_deck_file(path)
    lines = text.splitlines()
    ids, xyz, frequencies, modes = [], [], [], []
    block, current, i = None, None, 0
    while i < len(lines):
        line = lines[i]
        record = line[:3].strip()  # -1 .. -5: data records; otherwise a block key
        key = record if record.startswith("-") else line[:8].strip()
        where = f"{name}, line {i + 1}"
        if key == "2C":
            block = "nodes"
        elif key.startswith("100C"):
            try:
                frequencies.append(float(line[12:24]))
            except ValueError:
                raise DeckError(f"{where}: a result block without its value") from None
            block = "result"
        elif key == "-4":
            block = "disp" if line[4:12].strip() == "DISP" else "other"
            if block == "disp":
                current = {}
                modes.append(current)
        elif key == "-3":
            block = None
        elif key == "-1" and block == "nodes":
            ids.append(int(line[3:13]))
            xyz.append(_values(line, 3, where))
        elif key == "-1" and block == "disp":
            current[int(line[3:13])] = _values(line, 3, where)
        i += 1
    if not ids:
        raise DeckError(f"{name}: no node block (2C): not an ASCII CalculiX result file")
    if not modes:
        raise DeckError(f"{name}: no displacements (DISP): the deck's *FREQUENCY step needs "
                        f"*NODE FILE with U")
    if len(modes) != len(frequencies):
        raise DeckError(f"{name}: {len(frequencies)} result blocks but {len(modes)} "
                        f"displacement sets: only a *FREQUENCY step's DISP output is read")
    ids = np.asarray(ids, int)
    displacements = np.zeros((len(modes), len(ids), 3))
    for m, values in enumerate(modes):
        missing = [n for n in ids if n not in values]
        if missing:
            raise DeckError(f"{name}: mode {m + 1} has no displacement at node {missing[0]}")
        displacements[m] = [values[n] for n in ids]
    return FrdModes(node_ids=ids, coordinates=np.asarray(xyz, float),
                    frequency_hz=np.asarray(frequencies, float), displacements=displacements)
