"""A carbody read from a user's FE deck: the shell mesh with its sections, masses, sets, couplings.

The readers of the deck formats (fem.inp_reader for Abaqus / CalculiX, fem.bdf_reader for
Nastran) turn their cards into plain tables and :func:`build_deck` makes the :class:`Deck`:

- nodes that no shell element uses are dropped (they would carry no stiffness), the others
  keep their order; a set keeps its nodes of the model;
- a coupling's reference node usually carries no element and is dropped too; the coupling
  keeps its position, and a mass on it is spread equally over the coupled nodes (of the first
  coupling on that node);
- a mass on any other node without a shell element is refused (it would move freely).
"""

import dataclasses
from pathlib import Path

import numpy as np

from .shell_mesh import ShellMesh

__all__ = ["UNITS", "Coupling", "Deck", "DeckError", "build_deck", "read_deck_file",
           "unit_scales"]

# length, mass, stiffness (Pa) and density scale factors to SI of a deck's unit system
UNITS = {"m": (1.0, 1.0, 1.0, 1.0),  # m, kg, s, N, Pa
         "mm": (1e-3, 1e3, 1e6, 1e12)}  # mm, t, s, N, MPa (t/mm^3)


class DeckError(ValueError):
    """A deck that cannot be read as it stands; the message names the line or card."""


def unit_scales(units):
    """(length, mass, stress, density) factors to SI of a deck's unit system (:data:`UNITS`)."""
    if units not in UNITS:
        raise DeckError(f"units: must be one of {', '.join(UNITS)}, got {units!r}")
    return UNITS[units]


def read_deck_file(path):
    """(text, file name) of a deck or result file; a DeckError if it cannot be read."""
    path = Path(path)
    try:
        return path.read_text(errors="replace"), path.name
    except OSError as e:
        raise DeckError(f"{path}: cannot read ({e.strerror or e})") from e


@dataclasses.dataclass(frozen=True)
class Coupling:
    """A coupling of the deck (RBE3-like ``distributing`` or RBE2-like ``kinematic``).

    Attributes
    ----------
    kind : str
    reference : (3,) float, m
        The reference node's position.
    reference_id : int
        Its number in the deck.
    nodes : (k,) int
        The coupled nodes, indices into the mesh's nodes.
    """

    kind: str
    reference: np.ndarray
    reference_id: int
    nodes: np.ndarray


@dataclasses.dataclass(frozen=True)
class Deck:
    """A shell carbody read from a deck, in SI units.

    Attributes
    ----------
    mesh : fem.shell_mesh.ShellMesh
        One group per shell section (property) of the deck.
    sections : dict of str to fem.properties.ShellSection
    node_masses : (n_nodes,) float, kg
        Lumped translational masses.
    node_ids : (n_nodes,) int
        The deck's node numbers, in the order of ``mesh.nodes``.
    node_sets, element_sets : dict of str to (k,) int
        Node indices (into ``mesh.nodes``; nodes of the model only) and the deck's element
        numbers of each set.
    ignored : tuple of (int or str, str)
        Where (line or card) and what of the deck was not read, for the caller to warn with.
    couplings : dict of str to Coupling
    beam_section : fem.properties.BeamSection or None
        One value per beam of ``mesh.beams`` (Euler-Bernoulli elements on the shell nodes).
    beam_orientation : (n_beams, 3) float or None
        Each beam's reference vector in its local x-z plane: ``EI_vertical`` bends in it.
    """

    mesh: ShellMesh
    sections: dict
    node_masses: np.ndarray
    node_ids: np.ndarray
    node_sets: dict
    element_sets: dict
    ignored: tuple
    couplings: dict = dataclasses.field(default_factory=dict)
    beam_section: object = None
    beam_orientation: np.ndarray | None = None


def build_deck(name, node_ids, coordinates, shells, sections, masses=(), node_sets=None,
               element_sets=None, couplings=(), ignored=(), beams=(), beam_sections=None):
    """The :class:`Deck` of a reader's tables.

    Parameters
    ----------
    name : str
        The file, for messages.
    node_ids : (n,) int
    coordinates : (n, 3) float, m
    shells : sequence of (int, sequence of int, str)
        Element number, its 3 or 4 node numbers, its section's name.
    sections : dict of str to fem.properties.ShellSection
        In the order the groups take.
    masses : sequence of (int, float, str)
        Node number, mass (kg), where it was given.
    node_sets, element_sets : dict of str to sequence of int
        Deck numbers.
    couplings : sequence of (str, str, int, sequence of int, str)
        Name, kind, reference node, coupled nodes (deck numbers), where it was given.
    ignored : sequence of (int or str, str)
    beams : sequence of (int, (int, int), str, (3,) float)
        Element number, its two node numbers, its section's name, its orientation vector.
    beam_sections : dict of str to fem.properties.BeamSection

    Returns
    -------
    Deck
    """
    all_ids = np.asarray(node_ids, int)
    if len(all_ids) == 0:
        raise DeckError(f"{name}: no nodes")
    unique, counts = np.unique(all_ids, return_counts=True)
    if np.any(counts > 1):
        raise DeckError(f"{name}: node {unique[counts > 1][0]} defined twice")
    defined = {int(i): k for k, i in enumerate(all_ids)}
    for e, members, _ in shells:
        missing = [n for n in members if n not in defined]
        if missing:
            raise DeckError(f"{name}: element {e} uses node {missing[0]}, not defined")
    for e, members, _, _ in beams:
        missing = [n for n in members if n not in defined]
        if missing:
            raise DeckError(f"{name}: element {e} uses node {missing[0]}, not defined")
    used = sorted({defined[n] for _, members, _ in shells for n in members}
                  | {defined[n] for _, members, _, _ in beams for n in members})
    if not used:
        raise DeckError(f"{name}: no shell or beam element")
    ids = all_ids[used]
    index = {int(i): k for k, i in enumerate(ids)}
    xyz = np.asarray(coordinates, float).reshape(-1, 3)
    groups = list(sections)
    quads, quad_groups, triangles, triangle_groups = [], [], [], []
    for _, members, group in shells:
        target = (quads, quad_groups) if len(members) == 4 else (triangles, triangle_groups)
        target[0].append([index[n] for n in members])
        target[1].append(groups.index(group))
    coupled = {}
    for cname, kind, ref, members, where in couplings:
        if ref not in defined:
            raise DeckError(f"{where}: coupling {cname}: reference node {ref} not defined")
        outside = [n for n in members if n not in index]
        if outside:
            raise DeckError(f"{where}: coupling {cname}: node {outside[0]} is on no shell "
                            f"element")
        coupled[cname] = Coupling(kind=kind, reference=xyz[defined[ref]], reference_id=int(ref),
                                  nodes=np.asarray([index[n] for n in members], np.intp))
    by_reference = {}
    for c in coupled.values():
        by_reference.setdefault(c.reference_id, c)
    node_masses = np.zeros(len(ids))
    for n, value, where in masses:
        if n in index:
            node_masses[index[n]] += value
        elif n in by_reference:
            nodes = by_reference[n].nodes
            np.add.at(node_masses, nodes, value / len(nodes))
        else:
            raise DeckError(f"{where}: a mass on node {n}, which is on no shell element and is "
                            f"no coupling's reference: it would move freely")
    node_sets = dict(node_sets or {})
    for key, members in node_sets.items():
        missing = [n for n in members if n not in defined]
        if missing:
            raise DeckError(f"{name}: node set {key}: node {missing[0]} is not defined")
    beam_section = beam_orientation = None
    if beams:
        from .properties import BeamSection

        per_beam = [beam_sections[section].broadcast(1) for _, _, section, _ in beams]
        beam_section = BeamSection(**{f.name: np.concatenate([getattr(b, f.name)
                                                              for b in per_beam])
                                      for f in dataclasses.fields(BeamSection)})
        beam_orientation = np.asarray([v for _, _, _, v in beams], float)
    mesh = ShellMesh(
        nodes=xyz[used],
        quads=np.asarray(quads, np.intp).reshape(-1, 4),
        triangles=np.asarray(triangles, np.intp).reshape(-1, 3),
        quad_groups=np.asarray(quad_groups, np.intp),
        triangle_groups=np.asarray(triangle_groups, np.intp),
        group_names=tuple(groups) or ("beams",),
        beams=np.asarray([[index[n] for n in members] for _, members, _, _ in beams],
                         np.intp).reshape(-1, 2),
        beam_groups=np.zeros(len(beams), np.intp),
    )
    return Deck(mesh=mesh, sections=dict(sections), node_masses=node_masses, node_ids=ids,
                node_sets={k: np.asarray([index[n] for n in v if n in index], np.intp)
                           for k, v in node_sets.items()},
                element_sets={k: np.asarray(v, int) for k, v in (element_sets or {}).items()},
                ignored=tuple(sorted(ignored, key=lambda item: (str(type(item[0])), item[0]))),
                couplings=coupled, beam_section=beam_section, beam_orientation=beam_orientation)
