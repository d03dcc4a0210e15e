"""Nastran bulk data decks (``.bdf``, ``.dat``, ``.nas``) read into a shell carbody (fem.deck).

The bulk data section (``BEGIN BULK`` to ``ENDDATA``; a file without ``BEGIN BULK`` is taken as
bulk data throughout) in small (8-character), large (16-character, ``*``) or free (comma) field
format, continuation lines joined; ``$`` starts a comment; numbers may drop the ``E`` of the
exponent (``7.-3``).

Read: ``GRID`` (basic coordinates), ``CQUAD4`` and ``CTRIA3`` (shells), ``CBAR`` and
``CBEAM`` with ``PBAR`` and ``PBEAM`` (Euler-Bernoulli beams on their grids: A, I1, I2, J,
NSM; the orientation vector X1-X3 or grid G0 spans plane 1, in which I1 bends), ``PSHELL`` (one
homogeneous layer: ``MID2`` and ``MID3`` the membrane's material or blank for ``MID3``,
``12I/T^3`` = 1, ``TS/T`` = 5/6; ``NSM`` as mass per area), ``MAT1`` (E, nu or G, rho),
``CONM2`` (a mass at a grid), ``RBE3`` and ``RBE2`` (couplings, named ``RBE3_<eid>`` and
``RBE2_<eid>``, whose coupled grids an attachment point can move with) and ``SET1`` (a node set
named ``SET1_<sid>``).

Refused, with the card and its line: other element cards (CQUAD8, CTRIA6, CROD, CBUSH,
CHEXA, ...), a grid in another coordinate system (CP), a shell offset (ZOFFS) or corner
thicknesses, a PSHELL whose layers differ, a beam's offsets, pin flags or warping, a product
of inertia I12, a CONM2 with an offset or coordinate system, ``INCLUDE``.

Listed as not read (for a warning): every other card (``PARAM``, ``EIGRL``, ``SPC``, ...), a
grid's output system (CD) and permanent constraints (PS), a CONM2's rotary inertia, MAT1's
damping, an RBE2's rigid constraint (the patch stays elastic), a PBEAM's properties beyond its
end A (a taper), a PBAR's stress recovery points.

Why not pyNastran (BSD-3, the field's library): its last release, 1.4.1, requires numpy < 2,
which the rest of carbody's stack does not run on.
"""

import re

import numpy as np

from .deck import DeckError, build_deck, read_deck_file, unit_scales
from .properties import general_beam_section, plate_section

__all__ = ["read_bdf"]

_ELEMENTS = {"CQUAD4": 4, "CTRIA3": 3}
_BEAMS = ("CBAR", "CBEAM")
_READ = {"GRID", "PSHELL", "PBAR", "PBEAM", "MAT1", "CONM2", "RBE3", "RBE2", "SET1", *_ELEMENTS,
         *_BEAMS}
_REFUSED = {"CQUAD8", "CQUADR", "CQUAD", "CTRIA6", "CTRIAR", "CROD", "CONROD",
            "CBUSH", "CELAS1", "CELAS2", "CHEXA", "CPENTA", "CTETRA", "CSHEAR", "CONM1", "CMASS1",
            "CMASS2", "MAT2", "MAT8", "MAT9", "PCOMP", "PCOMPG", "CORD2R", "CORD2C", "CORD2S",
            "CORD1R", "INCLUDE"}
_REAL = re.compile(r"^([+-]?(?:\d+\.?\d*|\.\d+))([+-]\d+)$")


def _value(text):
    """A Nastran field: int, float (also ``7.-3``), None if blank, else its text (``THRU``)."""
    text = text.strip().upper()
    if not text:
        return None
    number = text.replace("D", "E")
    m = _REAL.match(number)
    if m:
        number = f"{m.group(1)}E{m.group(2)}"
    try:
        return float(number) if any(c in number for c in ".E") else int(number)
    except ValueError:
        return text


def _numbers(values, where, what):
    """``values`` if each is a number or None, else a DeckError naming ``what``."""
    bad = [v for v in values if isinstance(v, str)]
    if bad:
        raise DeckError(f"{where}: {what}: {bad[0]!r} is not a number")
    return values


def _physical_fields(line):
    """(name, data fields, large) of one line in any field format."""
    if "," in line:  # free field: name, data fields, perhaps a continuation marker (+...)
        fields = [f.strip() for f in line.split(",")]
        large = fields[0].endswith("*")
        data = fields[1:]
        width = 4 if large else 8
        if len(data) > width and data[width].startswith("+"):
            data = data[:width]
        return fields[0].upper(), data, large
    line = line.expandtabs(8).ljust(80)
    name = line[:8].strip().upper()
    if name.endswith("*") or name == "*":
        return name, [line[8 + 16 * i:24 + 16 * i].strip() for i in range(4)], True
    return name, [line[8 + 8 * i:16 + 8 * i].strip() for i in range(8)], False


def _cards(text, name):
    """(line, card, fields) of each bulk data card, continuations joined."""
    upper = text.upper()
    in_bulk = "BEGIN BULK" not in upper and "BEGIN SUPER" not in upper
    cards = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("$", 1)[0].rstrip()
        if not line.strip():
            continue
        if not in_bulk:
            in_bulk = line.strip().upper().startswith("BEGIN")
            continue
        if line.strip().upper().startswith("ENDDATA"):
            break
        card, fields, _ = _physical_fields(line)
        if card.startswith("INCLUDE"):
            raise DeckError(f"{name}, line {number}: INCLUDE: an included file is not read; "
                            f"paste it into the deck")
        if (card == "" or card.startswith("+") or card == "*" or card.startswith("*")) and cards:
            cards[-1][2].extend(fields)
            continue
        cards.append((number, card.rstrip("*"), list(fields)))
    return cards


def read_bdf(path, units="m"):
    """Read a shell carbody from a Nastran bulk data deck.

    Parameters
    ----------
    path : str or Path
    units : {"m", "mm"}
        The deck's unit system: ``m`` (m, kg, s, N, Pa) or ``mm`` (mm, t, s, N, MPa).

    Returns
    -------
    fem.deck.Deck
        One group per PSHELL (``PSHELL_<pid>``).

    Raises
    ------
    DeckError
        What cannot be read, with its card and line (module docstring).
    """
    length, mass, stress, density = unit_scales(units)
    text, name = read_deck_file(path)
    grids, shells, pshells, mat1, masses, couplings, sets, ignored = {}, [], {}, {}, [], [], {}, []
    beams, pbeams = [], {}
    for line, card, fields in _cards(text, name):
        where = f"{name}, line {line}: {card}"
        if card in _REFUSED:
            raise DeckError(f"{where}: carbody has no element or property for it (it reads "
                            f"{', '.join(sorted(_READ))})")
        if card not in _READ:
            ignored.append((line, card))
            continue
        f = [_value(v) for v in fields] + [None] * 16
        if card == "GRID":
            gid, cp, x, y, z, cd, ps = _numbers(f[:7], where, "GRID fields")
            if cp:
                raise DeckError(f"{where} {gid}: coordinates in system CP={cp} are not read; "
                                f"give them in the basic system")
            if gid in grids:
                raise DeckError(f"{where}: grid {gid} defined twice")
            grids[gid] = [v or 0.0 for v in (x, y, z)]
            if cd:
                ignored.append((line, "GRID CD (output coordinate system)"))
            if ps:
                ignored.append((line, "GRID PS (permanent constraint: the body is free)"))
        elif card in _ELEMENTS:
            k = _ELEMENTS[card]
            eid, pid, *nodes = _numbers(f[:2 + k], where, "element fields")
            offset, corners = f[2 + k + 1], f[10:10 + k]
            if offset:
                raise DeckError(f"{where} {eid}: ZOFFS={offset}: shell offsets are not modelled "
                                f"(mid-surface elements)")
            if any(c for c in corners):
                raise DeckError(f"{where} {eid}: corner thicknesses are not read (one thickness "
                                f"per PSHELL)")
            if any(n is None for n in nodes):
                raise DeckError(f"{where} {eid}: {k} grids expected")
            shells.append((eid, [int(n) for n in nodes], pid, where))
        elif card in _BEAMS:
            eid, pid, ga, gb = _numbers(f[:4], where, "beam fields")
            x, offt = f[4:7], f[7]
            if (card == "CBAR" and isinstance(offt, str) and offt not in ("GGG",)) or any(
                    f[8:16]) or (card == "CBEAM" and any(f[16:18])):
                raise DeckError(f"{where} {eid}: pin flags, offsets or warping are not "
                                f"modelled (a beam on its two grids)")
            if isinstance(x[0], int) and x[1] is None and x[2] is None:
                orientation = ("G0", x[0])
            else:
                orientation = ("X", [float(v or 0.0) for v in _numbers(x, where, "X1-X3")])
            beams.append((eid, (int(ga), int(gb)), pid, orientation, where))
        elif card in ("PBAR", "PBEAM"):
            values = _numbers(f[1:8], where, f"{card} fields")
            i12 = values[4] if card == "PBEAM" else f[18]
            if i12:
                raise DeckError(f"{where} {f[0]}: I12 = {i12}: only principal axes")
            if card == "PBEAM" and any(v is not None for v in f[8:]):
                ignored.append((line, "PBEAM beyond end A (a taper is not modelled)"))
            if card == "PBAR" and any(v is not None for v in f[8:16]):
                ignored.append((line, "PBAR stress recovery points"))
            mid, area, i1, i2 = values[:4]
            torsion, nsm = (values[5], values[6]) if card == "PBEAM" else (values[4], values[5])
            pbeams[f[0]] = (where, (mid, area, i1, i2, torsion, nsm))
        elif card == "PSHELL":
            pshells[f[0]] = (where, _numbers(f[1:8], where, "PSHELL fields"))
        elif card == "MAT1":
            mat1[f[0]] = (where, _numbers(f[1:8], where, "MAT1 fields"))
            if f[7]:
                ignored.append((line, "MAT1 GE (structural damping: carbody's is modal)"))
        elif card == "CONM2":
            eid, gid, cid, m = _numbers(f[:4], where, "CONM2 fields")
            if cid or any(f[4:7]):
                raise DeckError(f"{where} {eid}: an offset or coordinate system (CID, X1-X3) is "
                                f"not read; put the mass on its grid")
            if any(f[8:14]):
                ignored.append((line, "CONM2 rotary inertia"))
            masses.append((int(gid), float(m or 0.0) * mass, where))
        elif card == "RBE3":
            couplings.append(_rbe3(f, where, fields))
        elif card == "RBE2":
            eid, gn = f[0], f[1]
            members = [int(v) for v in f[3:] if isinstance(v, int)]
            couplings.append((f"RBE2_{eid}", "kinematic", int(gn), members, where))
            ignored.append((line, "RBE2 (its rigid constraint)"))
        elif card == "SET1":
            sets[f"SET1_{f[0]}"] = _set1(fields[1:], where)
    sections, shell_rows = {}, []
    for eid, nodes, pid, where in shells:
        group = f"PSHELL_{pid}"
        if group not in sections:
            sections[group] = _pshell(pid, pshells, mat1, where, (length, stress, density))
        shell_rows.append((eid, nodes, group))
    if not grids:
        raise DeckError(f"{name}: no GRID")
    ids = list(grids)
    coordinates = np.asarray([grids[i] for i in ids], float) * length
    beam_rows, beam_sections = [], {}
    for eid, (ga, gb), pid, (kind, value), where in beams:
        if ga not in grids or gb not in grids:
            raise DeckError(f"{where} {eid}: grid {ga if ga not in grids else gb} not defined")
        if kind == "G0":
            if value not in grids:
                raise DeckError(f"{where} {eid}: orientation grid G0 = {value} not defined")
            v = np.subtract(grids[value], grids[ga])
        else:
            v = np.asarray(value, float)
        axis = np.subtract(grids[gb], grids[ga])
        if np.linalg.norm(np.cross(axis, v)) <= 1e-6 * np.linalg.norm(axis) * np.linalg.norm(v):
            raise DeckError(f"{where} {eid}: its orientation vector is along the beam")
        group = f"PBEAM_{pid}"
        if group not in beam_sections:
            beam_sections[group] = _pbeam(pid, pbeams, mat1, where, (length, stress, density))
        beam_rows.append((eid, (ga, gb), group, v))
    return build_deck(name, ids, coordinates, shell_rows, sections, masses, sets, {},
                      couplings, ignored, beam_rows, beam_sections)


def _pbeam(pid, pbeams, mat1, where, scales):
    """The BeamSection of a PBAR or PBEAM."""
    length, stress, density = scales
    if pid not in pbeams:
        raise DeckError(f"{where}: PID {pid} is no PBAR or PBEAM")
    at, (mid, area, i1, i2, torsion, nsm) = pbeams[pid]
    if not area or not i1 or not i2:
        raise DeckError(f"{at} {pid}: needs A, I1 and I2 > 0")
    E, G, rho = _mat1(mid, mat1, at)
    return general_beam_section(E * stress, G * stress, (rho or 0.0) * density,
                                area * length**2, i1 * length**4, i2 * length**4,
                                (torsion or 0.0) * length**4, (nsm or 0.0) * density * length**2)


def _mat1(mid, mat1, where):
    """E, G, rho of a MAT1, checked to be isotropic."""
    if mid not in mat1:
        raise DeckError(f"{where}: MID = {mid} is no MAT1")
    mat, (E, G, nu, rho, _, _, _) = mat1[mid]
    if E is None or E <= 0:
        raise DeckError(f"{mat} {mid}: needs E > 0")
    if nu is None:
        if G is None:
            raise DeckError(f"{mat} {mid}: needs NU (or G)")
        nu = E / (2.0 * G) - 1.0
    elif G is not None and abs(G - E / (2.0 * (1.0 + nu))) > 1e-3 * G:
        raise DeckError(f"{mat} {mid}: G = {G} differs from E / (2 (1 + NU)) = "
                        f"{E / (2.0 * (1.0 + nu)):.6g}: only isotropic materials")
    return E, E / (2.0 * (1.0 + nu)), rho


def _pshell(pid, pshells, mat1, where, scales):
    """The ShellSection of a PSHELL, checked to be one homogeneous layer."""
    length, stress, density = scales
    if pid not in pshells:
        raise DeckError(f"{where}: PID {pid} is no PSHELL")
    at, (mid1, t, mid2, bending, mid3, shear, nsm) = pshells[pid]
    if t is None or t <= 0 or mid1 is None:
        raise DeckError(f"{at} {pid}: needs MID1 and a thickness T > 0")
    if mid2 != mid1 or (mid3 not in (None, mid1)):
        raise DeckError(f"{at} {pid}: MID2 = {mid2}, MID3 = {mid3}: carbody's shells have one "
                        f"material for membrane, bending and shear (MID1 = {mid1})")
    if bending not in (None, 1.0) or (shear is not None and abs(shear - 5.0 / 6.0) > 1e-4):
        raise DeckError(f"{at} {pid}: 12I/T^3 = {bending}, TS/T = {shear}: only a homogeneous "
                        f"plate (1 and 0.833333)")
    E, G, rho = _mat1(mid1, mat1, at)
    return plate_section(E * stress, E / (2.0 * G) - 1.0, (rho or 0.0) * density, t * length,
                         (nsm or 0.0) * density * length)


def _rbe3(f, where, fields):
    """(name, kind, reference, coupled grids, where) of an RBE3 (weights not used)."""
    eid, ref = f[0], f[2]
    members, expect_component = [], False
    for raw, value in zip(fields[4:], f[4:], strict=False):
        if raw.strip().upper() == "UM":
            break
        if isinstance(value, float):  # a weight: its components follow
            expect_component = True
            continue
        if expect_component:
            expect_component = False
            continue
        if isinstance(value, int):
            members.append(value)
    if ref is None or not members:
        raise DeckError(f"{where} {eid}: needs REFGRID and coupled grids")
    return (f"RBE3_{eid}", "distributing", int(ref), members, where)


def _set1(fields, where):
    """The grids of a SET1 (with ``THRU`` ranges)."""
    members, values = [], [v.strip().upper() for v in fields if v.strip()]
    i = 0
    while i < len(values):
        if values[i] == "THRU":
            start, stop = members[-1], int(values[i + 1])
            members.extend(range(start + 1, stop + 1))
            i += 2
            continue
        value = _value(values[i])
        if not isinstance(value, int):
            raise DeckError(f"{where}: {values[i]!r} is not a grid number")
        members.append(value)
        i += 1
    return members
