"""Abaqus / CalculiX input decks (``.inp``) read into a shell mesh with its sections and masses.

What is read (keywords and parameters case-insensitive, ``**`` comments, data lines continued
after a trailing comma):

- ``*NODE``; ``*ELEMENT`` of types S3, S4, S4R (shells) and MASS, with ``ELSET``;
- ``*NSET`` and ``*ELSET`` (ids, names of other sets, ``GENERATE``);
- ``*SHELL SECTION`` (``ELSET``, ``MATERIAL``; the thickness), ``*MATERIAL``, ``*ELASTIC``
  (isotropic E, nu), ``*DENSITY``;
- ``*ELEMENT`` of type B31 (two-node beams, Euler-Bernoulli here) with ``*BEAM SECTION``
  (``SECTION=RECT`` a, b; ``CIRC`` r; ``PIPE`` r, t: :func:`beam_shape`) or ``*BEAM GENERAL
  SECTION`` (A, I11, I12 = 0, I22, J; E, G on the third line; ``DENSITY``), each with the
  section's 1-direction ``n1`` on its second data line (required: it sets the orientation);
  I11 bends the beam in its t-n2 plane (n2 = t x n1);
- ``*MASS`` (``ELSET`` of MASS elements: a translational mass at each of their nodes);
- couplings, as the nodes an attachment point of carbody moves with (reduction.attachment):
  ``*COUPLING`` (``CONSTRAINT NAME``, ``REF NODE``, ``SURFACE``) with ``*DISTRIBUTING`` or
  ``*KINEMATIC`` and its node ``*SURFACE`` (``TYPE=NODE``), ``*DISTRIBUTING COUPLING``
  (``ELSET`` of one DCOUP3D element, whose node is the reference; the data lines' weights are
  not used) and ``*KINEMATIC COUPLING`` (``REF NODE``). A kinematic coupling's rigid
  constraint is not added to the structure (the patch it makes rigid stays elastic): listed
  with the ignored keywords.

Nodes, reference nodes and masses without a shell element: fem.deck.build_deck.

What is refused, with its line: an element type carbody has no element for (S8R, S6, C3D8,
B32, ...), a beam section of another shape, a general section with I12 != 0 or without its
n1 line, a shell section with an ``OFFSET``, ``COMPOSITE`` or ``NODAL THICKNESS``, an
anisotropic ``*ELASTIC``, a temperature-dependent property, ``*INCLUDE``, a node or element
defined twice, a shell element without a section or a section without a material.

What is ignored and listed (:attr:`fem.deck.Deck.ignored`, for the caller to warn with): the step
(``*STEP`` to ``*END STEP``: carbody computes its own free-free modes), ``*HEADING``,
``*BOUNDARY`` outside a step (a free-free body has none) and every other keyword not above.

Why not meshio: it reads the nodes, elements and sets of an ``.inp`` but not its sections,
materials or masses, which are what the stiffness and the mass need.
"""

import re

import numpy as np

from .deck import DeckError, build_deck, read_deck_file, unit_scales
from .properties import general_beam_section, plate_section

__all__ = ["BEAM_SHAPES", "BEAM_TYPES", "SHELL_TYPES", "beam_shape", "read_inp"]

SHELL_TYPES = {"S3": 3, "S4": 4, "S4R": 4}
BEAM_TYPES = {"B31": 2}
BEAM_SHAPES = ("RECT", "CIRC", "PIPE")
_READ = {"NODE", "ELEMENT", "NSET", "ELSET", "SHELL SECTION", "BEAM SECTION",
         "BEAM GENERAL SECTION", "MATERIAL", "ELASTIC", "DENSITY",
         "MASS", "SURFACE", "COUPLING", "DISTRIBUTING", "KINEMATIC", "DISTRIBUTING COUPLING",
         "KINEMATIC COUPLING"}
_REFUSED = {"INCLUDE": "an included file is not read; paste it into the deck"}


def _blocks(text, name):
    """(line, keyword, parameters, data rows) of each keyword of the deck."""
    blocks, current, continued = [], None, False
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("**"):
            continue
        if line.startswith("*"):
            parts = [p.strip() for p in line[1:].split(",")]
            parameters = {}
            for p in parts[1:]:
                if p:
                    key, _, value = p.partition("=")
                    parameters[key.strip().upper()] = value.strip()
            current = (number, parts[0].upper(), parameters, [])
            blocks.append(current)
            continued = False
            continue
        if current is None:
            raise DeckError(f"{name}, line {number}: data before the first keyword")
        fields = [f.strip() for f in line.split(",")]
        if fields[-1] == "":
            fields.pop()
        if continued:  # the row above ended with a comma: this line goes on with it
            current[3][-1][1].extend(fields)
        else:
            current[3].append((number, fields))
        continued = line.endswith(",")
    return blocks


def _ints(fields, where):
    try:
        return [int(f) for f in fields if f != ""]
    except ValueError:
        raise DeckError(f"{where}: expected integers, got {', '.join(fields)}") from None


def _floats(fields, where, count):
    try:
        values = [float(f) for f in fields if f != ""]
    except ValueError:
        raise DeckError(f"{where}: expected numbers, got {', '.join(fields)}") from None
    if len(values) < count:
        raise DeckError(f"{where}: expected {count} value(s), got {len(values)}")
    return values


def _set_members(rows, parameters, where, sets):
    """The ids (or the members of named sets) of an *NSET / *ELSET block."""
    members = []
    for number, fields in rows:
        at = f"{where.split(',')[0]}, line {number}"
        if "GENERATE" in parameters:
            start, stop, *step = _ints(fields, at)
            members.extend(range(start, stop + 1, step[0] if step else 1))
            continue
        for f in fields:
            if not f:
                continue
            if re.fullmatch(r"[-+]?\d+", f):
                members.append(int(f))
            elif f.upper() in sets:
                members.extend(sets[f.upper()])
            else:
                raise DeckError(f"{at}: {f!r} is neither a number nor a set defined above")
    return members


def read_inp(path, units="m"):
    """Read a shell carbody from an Abaqus / CalculiX deck.

    Parameters
    ----------
    path : str or Path
    units : {"m", "mm"}
        The deck's unit system: ``m`` (m, kg, s, N, Pa) or ``mm`` (mm, t, s, N, MPa).

    Returns
    -------
    fem.deck.Deck

    Raises
    ------
    DeckError
        What cannot be read, with its line (module docstring).
    """
    length, mass, stress, density = unit_scales(units)
    text, name = read_deck_file(path)
    node_ids, coordinates = [], []
    elements = {}  # id -> (type, node ids)
    element_sets, node_sets = {}, {}
    materials, shell_sections, masses, beam_sections = {}, [], [], []
    surfaces, couplings, coupling = {}, [], None
    ignored, material, in_step = [], None, False
    for number, keyword, parameters, rows in _blocks(text, name):
        where = f"{name}, line {number}"
        if keyword == "STEP":
            in_step = True
        if in_step:
            ignored.append((number, keyword))
            in_step = keyword != "END STEP"
            continue
        if keyword in _REFUSED:
            raise DeckError(f"{where}: *{keyword}: {_REFUSED[keyword]}")
        if keyword not in _READ:
            ignored.append((number, keyword))
            material = None
            continue
        if keyword == "NODE":
            for n, fields in rows:
                values = _floats(fields, f"{name}, line {n}", 4)
                node_ids.append(int(values[0]))
                coordinates.append(values[1:4])
            if "NSET" in parameters:
                node_sets.setdefault(parameters["NSET"].upper(), []).extend(
                    int(_floats(f, name, 1)[0]) for _, f in rows)
        elif keyword == "ELEMENT":
            kind = parameters.get("TYPE", "").upper()
            if kind not in SHELL_TYPES and kind not in BEAM_TYPES and kind not in ("MASS",
                                                                                 "DCOUP3D"):
                raise DeckError(f"{where}: *ELEMENT, TYPE={kind or '?'}: carbody reads the shell "
                                f"elements {', '.join(SHELL_TYPES)}, the beam "
                                f"{', '.join(BEAM_TYPES)}, MASS and DCOUP3D only")
            size = SHELL_TYPES.get(kind, BEAM_TYPES.get(kind, 1))
            ids = []
            for n, fields in rows:
                values = _ints(fields, f"{name}, line {n}")
                if len(values) != size + 1:
                    raise DeckError(f"{name}, line {n}: a {kind} element has {size} node(s), got "
                                    f"{len(values) - 1}")
                if values[0] in elements:
                    raise DeckError(f"{name}, line {n}: element {values[0]} defined twice")
                elements[values[0]] = (kind, values[1:])
                ids.append(values[0])
            if "ELSET" in parameters:
                element_sets.setdefault(parameters["ELSET"].upper(), []).extend(ids)
        elif keyword == "NSET":
            key = parameters.get("NSET", "").upper()
            node_sets.setdefault(key, []).extend(_set_members(rows, parameters, where, node_sets))
        elif keyword == "ELSET":
            key = parameters.get("ELSET", "").upper()
            element_sets.setdefault(key, []).extend(
                _set_members(rows, parameters, where, element_sets))
        elif keyword == "MATERIAL":
            material = parameters.get("NAME", "").upper()
            materials[material] = {"line": number}
        elif keyword in ("ELASTIC", "DENSITY"):
            if material is None:
                raise DeckError(f"{where}: *{keyword} outside a *MATERIAL")
            if parameters.get("TYPE", "ISOTROPIC").upper() != "ISOTROPIC":
                raise DeckError(f"{where}: *ELASTIC, TYPE={parameters['TYPE']}: only isotropic "
                                f"materials")
            if len(rows) != 1:
                raise DeckError(f"{where}: *{keyword}: one data line expected (temperature-"
                                f"dependent properties are not read), got {len(rows)}")
            count = 2 if keyword == "ELASTIC" else 1
            materials[material][keyword] = _floats(rows[0][1], f"{name}, line {rows[0][0]}",
                                                   count)[:count]
        elif keyword == "SHELL SECTION":
            for bad in ("OFFSET", "COMPOSITE", "NODAL THICKNESS"):
                if bad in parameters:
                    raise DeckError(f"{where}: *SHELL SECTION, {bad}: not modelled by carbody's "
                                    f"shells (mid-surface, one homogeneous layer)")
            if not rows:
                raise DeckError(f"{where}: *SHELL SECTION without its thickness line")
            thickness = _floats(rows[0][1], f"{name}, line {rows[0][0]}", 1)[0]
            shell_sections.append((number, parameters.get("ELSET", "").upper(),
                                   parameters.get("MATERIAL", "").upper(), thickness))
        elif keyword in ("BEAM SECTION", "BEAM GENERAL SECTION"):
            beam_sections.append(_beam_section_block(name, number, keyword, parameters, rows))
        elif keyword == "MASS":
            if not rows:
                raise DeckError(f"{where}: *MASS without its value")
            masses.append((number, parameters.get("ELSET", "").upper(),
                           _floats(rows[0][1], f"{name}, line {rows[0][0]}", 1)[0]))
        elif keyword == "SURFACE":
            if parameters.get("TYPE", "ELEMENT").upper() != "NODE":
                ignored.append((number, "SURFACE, TYPE=ELEMENT"))
                continue
            surfaces[parameters.get("NAME", "").upper()] = [r[1][:1] for r in rows]
        elif keyword == "COUPLING":
            coupling = {"line": number, "name": parameters.get("CONSTRAINT NAME", "").upper(),
                        "ref": parameters.get("REF NODE", ""), "kind": None,
                        "members": ("SURFACE", parameters.get("SURFACE", "").upper())}
            couplings.append(coupling)
        elif keyword in ("DISTRIBUTING", "KINEMATIC"):
            if coupling is None or coupling["kind"] is not None:
                raise DeckError(f"{where}: *{keyword} without the *COUPLING it belongs to")
            coupling["kind"] = keyword.lower()
            if keyword == "KINEMATIC":
                ignored.append((number, "KINEMATIC (its rigid constraint)"))
        elif keyword in ("DISTRIBUTING COUPLING", "KINEMATIC COUPLING"):
            kind = keyword.split()[0].lower()
            members = [r[1][:1] for r in rows]
            if kind == "distributing":
                elset = parameters.get("ELSET", "").upper()
                couplings.append({"line": number, "name": elset, "ref": ("ELSET", elset),
                                  "kind": kind, "members": ("LIST", members)})
            else:
                ref = parameters.get("REF NODE", "")
                couplings.append({"line": number, "name": f"REF_{ref}", "ref": ref,
                                  "kind": kind, "members": ("LIST", members)})
                ignored.append((number, "KINEMATIC COUPLING (its rigid constraint)"))
    parts = (node_ids, coordinates, elements, node_sets, element_sets, materials,
             shell_sections, masses, surfaces, couplings, beam_sections)
    return _assemble(name, parts, ignored, (length, mass, stress, density))


def _coupled_nodes(name, c, surfaces, node_sets):
    """Deck node ids of a coupling's coupled nodes."""
    where = f"{name}, line {c['line']}"
    kind, spec = c["members"]
    if kind == "SURFACE":
        if spec not in surfaces:
            raise DeckError(f"{where}: *COUPLING, SURFACE={spec}: no such node surface")
        spec = surfaces[spec]
    members = []
    for (f,) in (m for m in spec if m):
        if re.fullmatch(r"[-+]?\d+", f):
            members.append(int(f))
        elif f.upper() in node_sets:
            members.extend(node_sets[f.upper()])
        else:
            raise DeckError(f"{where}: coupling {c['name']}: {f!r} is neither a node nor a node "
                            f"set")
    return members


def _assemble(name, parts, ignored, scales):
    """The deck's tables for fem.deck.build_deck: sections resolved, masses and couplings."""
    (node_ids, coordinates, elements, node_sets, element_sets, materials, shell_sections,
     masses, surfaces, couplings, beam_blocks) = parts
    length, mass, stress, density = scales
    groups, sections, section_of = [], {}, {}
    for line, elset, material, thickness in shell_sections:
        at = f"{name}, line {line}"
        if elset not in element_sets:
            raise DeckError(f"{at}: *SHELL SECTION, ELSET={elset}: no such element set")
        m = materials.get(material)
        if m is None or "ELASTIC" not in m or "DENSITY" not in m:
            raise DeckError(f"{at}: *SHELL SECTION, MATERIAL={material}: no such material with "
                            f"*ELASTIC and *DENSITY")
        (E, nu), (rho,) = m["ELASTIC"], m["DENSITY"]
        sections[elset] = plate_section(E * stress, nu, rho * density, thickness * length)
        groups.append(elset)
        for e in element_sets[elset]:
            if e in section_of:
                raise DeckError(f"{at}: element {e} already has the section of {section_of[e]}")
            if elements.get(e, ("MASS",))[0] in SHELL_TYPES:
                section_of[e] = elset
    shells = []
    for e, (kind, members) in elements.items():
        if kind not in SHELL_TYPES:
            continue
        if e not in section_of:
            raise DeckError(f"{name}: {kind} element {e} has no *SHELL SECTION")
        shells.append((e, members, section_of[e]))
    resolved = []
    for c in couplings:
        where = f"{name}, line {c['line']}"
        if c["kind"] is None:
            raise DeckError(f"{where}: *COUPLING without *DISTRIBUTING or *KINEMATIC")
        ref = c["ref"]
        if isinstance(ref, tuple):  # the DCOUP3D element of a *DISTRIBUTING COUPLING's ELSET
            found = [elements[e][1][0] for e in element_sets.get(ref[1], ())
                     if elements.get(e, ("",))[0] == "DCOUP3D"]
            if len(found) != 1:
                raise DeckError(f"{where}: *DISTRIBUTING COUPLING, ELSET={ref[1]}: needs one "
                                f"DCOUP3D element (its node is the reference), got {len(found)}")
            ref = found[0]
        try:
            ref = int(ref)
        except ValueError:
            raise DeckError(f"{where}: coupling {c['name']}: REF NODE={ref!r} is not a node "
                            f"number") from None
        resolved.append((c["name"], c["kind"], ref, _coupled_nodes(name, c, surfaces, node_sets),
                         where))
    point_masses = []
    for line, elset, value in masses:
        where = f"{name}, line {line}"
        if elset not in element_sets:
            raise DeckError(f"{where}: *MASS, ELSET={elset}: no such element set")
        for e in element_sets[elset]:
            kind, (n, *_) = elements.get(e, ("", [None]))
            if kind != "MASS":
                raise DeckError(f"{where}: *MASS, ELSET={elset}: element {e} is not a MASS "
                                f"element")
            point_masses.append((n, value * mass, where))
    beams, beam_sections = _beams(name, elements, element_sets, materials, beam_blocks,
                                  np.asarray(coordinates, float), node_ids, scales)
    return build_deck(name, node_ids, np.asarray(coordinates, float) * length, shells, sections,
                      point_masses, node_sets, element_sets, resolved, ignored, beams,
                      beam_sections)


def beam_shape(kind, dimensions):
    """Area, I11, I22 and torsion constant J of an Abaqus beam section shape.

    ``RECT`` (a along n1, b along n2): A = a b, I11 = a b^3 / 12, I22 = b a^3 / 12, and
    Saint-Venant's torsion constant of a rectangle of long side h and short side w, the series
    ``h w^3 / 3 (1 - 192 w / (pi^5 h) sum_{n odd} tanh(n pi h / (2 w)) / n^5)`` (Timoshenko and
    Goodier, *Theory of Elasticity*, torsion of a rectangular bar), summed to n = 99;
    ``CIRC`` (r): pi r^4 / 4 and J = 2 I; ``PIPE`` (r outer, t wall): the annulus, J = 2 I.
    """
    if kind == "RECT":
        a, b = dimensions[:2]
        h, w = max(a, b), min(a, b)
        n = np.arange(1, 100, 2)
        series = np.sum(np.tanh(n * np.pi * h / (2.0 * w)) / n**5)
        torsion = h * w**3 / 3.0 * (1.0 - 192.0 * w / (np.pi**5 * h) * series)
        return a * b, a * b**3 / 12.0, b * a**3 / 12.0, torsion
    if kind == "CIRC":
        r = dimensions[0]
        return np.pi * r**2, np.pi * r**4 / 4.0, np.pi * r**4 / 4.0, np.pi * r**4 / 2.0
    r, t = dimensions[:2]
    i = np.pi * (r**4 - (r - t) ** 4) / 4.0
    return np.pi * (r**2 - (r - t) ** 2), i, i, 2.0 * i


def _beam_section_block(name, number, keyword, parameters, rows):
    """One *BEAM (GENERAL) SECTION block, checked: its element set, shape or data, n1."""
    where = f"{name}, line {number}: *{keyword}"
    kind = parameters.get("SECTION", "GENERAL" if "GENERAL" in keyword else "").upper()
    if keyword == "BEAM SECTION" and kind not in BEAM_SHAPES:
        raise DeckError(f"{where}, SECTION={kind or '?'}: carbody reads the shapes "
                        f"{', '.join(BEAM_SHAPES)} (or a *BEAM GENERAL SECTION)")
    if keyword == "BEAM GENERAL SECTION" and kind != "GENERAL":
        raise DeckError(f"{where}, SECTION={kind}: only SECTION=GENERAL")
    if len(rows) < 2:
        raise DeckError(f"{where}: needs the section's n1 direction on its second data line")
    dims = _floats(rows[0][1], f"{name}, line {rows[0][0]}", 5 if kind == "GENERAL" else
                   {"RECT": 2, "CIRC": 1, "PIPE": 2}[kind])
    n1 = _floats(rows[1][1], f"{name}, line {rows[1][0]}", 3)[:3]
    block = {"where": where, "elset": parameters.get("ELSET", "").upper(), "kind": kind,
             "dims": dims, "n1": n1, "material": parameters.get("MATERIAL", "").upper()}
    if kind == "GENERAL":
        if dims[2] != 0.0:
            raise DeckError(f"{where}: I12 = {dims[2]}: only principal axes (I12 = 0)")
        if len(rows) < 3:
            raise DeckError(f"{where}: needs E and G on its third data line")
        block["EG"] = _floats(rows[2][1], f"{name}, line {rows[2][0]}", 2)[:2]
        block["density"] = float(parameters.get("DENSITY", 0.0) or 0.0)
    return block


def _beams(name, elements, element_sets, materials, blocks, coordinates, node_ids, scales):
    """fem.deck.build_deck's beam rows and sections of the deck's B31 elements."""
    length, _, stress, density = scales
    at = {int(n): k for k, n in enumerate(node_ids)}
    beams, sections, section_of = [], {}, {}
    for b in blocks:
        if b["elset"] not in element_sets:
            raise DeckError(f"{b['where']}, ELSET={b['elset']}: no such element set")
        if b["kind"] == "GENERAL":
            (A, I11, _, I22, J), (E, G) = b["dims"], b["EG"]
            E, G, rho = E * stress, G * stress, b["density"] * density
        else:
            m = materials.get(b["material"])
            if m is None or "ELASTIC" not in m or "DENSITY" not in m:
                raise DeckError(f"{b['where']}, MATERIAL={b['material']}: no such material with "
                                f"*ELASTIC and *DENSITY")
            (E, nu), (rho,) = m["ELASTIC"], m["DENSITY"]
            E, rho = E * stress, rho * density
            G = E / (2.0 * (1.0 + nu))
            A, I11, I22, J = beam_shape(b["kind"], b["dims"])
        # I11 about n1: bending in the t-n2 plane, carbody's local x-z plane with v_ref = n2
        sections[b["elset"]] = general_beam_section(E, G, rho, A * length**2, I11 * length**4,
                                                    I22 * length**4, J * length**4)
        for e in element_sets[b["elset"]]:
            if elements.get(e, ("",))[0] in BEAM_TYPES:
                section_of[e] = (b["elset"], np.asarray(b["n1"], float), b["where"])
    for e, (kind, members) in elements.items():
        if kind not in BEAM_TYPES:
            continue
        if e not in section_of:
            raise DeckError(f"{name}: {kind} element {e} has no *BEAM SECTION")
        elset, n1, where = section_of[e]
        if any(n not in at for n in members):
            continue  # build_deck names the missing node
        t = coordinates[at[members[1]]] - coordinates[at[members[0]]]
        n2 = np.cross(t / np.linalg.norm(t), n1)
        if np.linalg.norm(n2) < 1e-6 * np.linalg.norm(n1):
            raise DeckError(f"{where}: n1 = {n1.tolist()} is along beam element {e}")
        beams.append((e, tuple(members), elset, n2))
    return beams, sections
