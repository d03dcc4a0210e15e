"""Underframe members of the parametric shell carbody: sole bars, bolsters, cross-members.

A carbody carries its air-spring loads through a bolster beam at each bogie centre into the
sole bars (side sills) along both lower edges, and hangs its equipment from cross-members
under the floor. Here each member is a line of two-node beams on the floor's grid lines,
hanging below the floor at its real eccentricity (fem.shell.offset_beam_matrices): the beam
axis lies ``eccentricity`` m below the floor's mid-surface, rigidly linked to the floor nodes
above it, so the floor and the member bend as one composite section.

Layout on the extruded body (fem.shell_carbody):

- ``sole_bar``: along x, at both ends of the floor (``y = -/+ (width / 2 - corner_radius)``,
  where the floor meets the lower corner arcs), over the whole length;
- ``bolster``: across the floor, from sole bar to sole bar, at each station of ``x``;
- ``cross_member``: across the floor every ``pitch`` m (stations centred on the body unless
  ``first_x`` is given), except where a bolster is;
- ``stringer``: along x at each floor line ``y`` (put into the floor grid).

A member is a beam (``model: beam``, the default) or, where the user prefers, plates
(``model: plates``): a vertical web of shell quads hanging ``web_height`` m from the floor's
mid-surface (fem.shell_carbody puts its rows ``element_size`` apart at most), with the flange
as a beam cap along the web's lower edge (:func:`flange_cap_section`). Webs that cross share
the nodes of their common vertical line, so a cross-member is welded to the sole bar's web.
With the floor as its upper flange such a member is an open I (or T) section: web shear,
shear lag and the local modes of the web are in the model, and the seats and hangers attach
to the flange. The edges where a web meets the floor or another web belong to three
or four faces: such a mesh is not a two-sided surface, so fem.shell_mesh.check_conforming
(which expects one) does not apply to it; fem.shell_mesh.check_mesh_quality does.

The member names are those of :data:`MEMBER_NAMES`, which also holds the ring frames' name.
"""

import dataclasses
import difflib

import numpy as np

from .properties import general_beam_section

__all__ = ["MAX_STATIONS", "MEMBER_NAMES", "MODELS", "UNDERFRAME_KEYS", "box_member_section",
           "check_keys", "flange_cap_section", "member_lines", "member_section",
           "member_stations", "pitched_stations", "plate_members", "underframe_beams",
           "web_plates"]

MEMBER_NAMES = ("frame", "sole_bar", "bolster", "cross_member", "stringer")
FRAME, SOLE_BAR, BOLSTER, CROSS_MEMBER, STRINGER = range(len(MEMBER_NAMES))
UNDERFRAME_KEYS = ("sole_bar", "bolster", "cross_members", "stringers")
MODELS = ("beam", "plates")
_COMMON = ("model", "eccentricity", "web_height")
_MEMBER_KEYS = {"sole_bar": _COMMON, "bolster": ("x", *_COMMON),
                "cross_members": ("pitch", "first_x", *_COMMON), "stringers": ("y", *_COMMON)}


def check_keys(spec, allowed, what):
    """Raise ValueError naming the first key of ``spec`` not in ``allowed`` (and a close one)."""
    for key in spec:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ValueError(f"{what}: unknown key {key!r}{hint}; allowed: {', '.join(allowed)}")


def _check_member(spec, what):
    model = spec.get("model", "beam")
    if model not in MODELS:
        raise ValueError(f"{what}.model must be one of {', '.join(MODELS)}, got {model!r}")
    if model == "beam":  # the beam's axis may lie on the floor; a web must have a height
        key, bound, ok = "eccentricity", ">= 0", lambda v: v >= 0
    else:
        key, bound, ok = "web_height", "> 0", lambda v: v > 0
    value = spec.get(key)
    if value is None or not np.isfinite(value) or not ok(value):
        raise ValueError(f"{what}.{key} must be {bound} m for a {model!r} member, got {value!r}")


MAX_STATIONS = 10_000  # frames or cross-members along the body: 2.5 mm apart on a 25 m body


def pitched_stations(spec, pitch_key, length, tol, what):
    """Stations every ``spec[pitch_key]`` m from ``spec["first_x"]`` (default: centred).

    Ring frames (``spacing``) and cross-members (``pitch``) are laid out so.

    Parameters
    ----------
    spec : dict or None
    pitch_key : str
    length, tol : float, m
    what : str
        The spec's key, for the messages.

    Returns
    -------
    (n,) float, m
        Empty without ``spec``.

    Raises
    ------
    ValueError
        A pitch that is not > 0 or gives more than :data:`MAX_STATIONS` stations, a
        ``first_x`` off the body.
    """
    if spec is None:
        return np.zeros(0)
    pitch = spec.get(pitch_key)
    if not isinstance(pitch, int | float) or not pitch > 0:
        raise ValueError(f"{what}: {pitch_key} must be > 0 m, got {pitch!r}")
    if length / pitch > MAX_STATIONS:
        raise ValueError(f"{what}: {pitch_key} {pitch:g} m puts {length / pitch:.3g} stations on "
                         f"the {length:g} m body; at most {MAX_STATIONS}")
    first = spec.get("first_x")
    if first is None:
        first = 0.5 * (length - pitch * np.floor(length / pitch + 1e-9))
    if not -tol <= first <= length + tol:
        raise ValueError(f"{what}: first_x = {first} m is outside the body (0 to {length} m)")
    return np.arange(float(first), length + tol, float(pitch))


def member_stations(underframe, length, width, corner_radius, tol):
    """Where the underframe needs grid lines: x stations and floor y lines.

    Parameters
    ----------
    underframe : dict
        Keys of :data:`UNDERFRAME_KEYS`, each a dict (module docstring) or None.
    length, width, corner_radius : float, m
    tol : float, m

    Returns
    -------
    bolster_x, cross_x : (n,) float, m
        Stations of the bolsters and the cross-members.
    stringer_y : (n,) float, m
    """
    u = underframe or {}
    check_keys(u, UNDERFRAME_KEYS, "underframe")
    for key, allowed in _MEMBER_KEYS.items():
        if u.get(key) is not None:
            check_keys(u[key], allowed, f"underframe.{key}")
            _check_member(u[key], f"underframe.{key}")
    bolster_x = np.sort(np.asarray((u.get("bolster") or {}).get("x") or [], float))
    if np.any((bolster_x < -tol) | (bolster_x > length + tol)):
        raise ValueError(f"underframe.bolster.x: {bolster_x.tolist()} m must lie on the body "
                         f"(0 to {length:.4g} m)")
    cross_x = pitched_stations(u.get("cross_members"), "pitch", length, tol,
                               "underframe.cross_members")
    if len(cross_x):
        if len(bolster_x):
            near = np.min(np.abs(cross_x[:, None] - bolster_x[None, :]), axis=1)
            cross_x = cross_x[near > tol]
    stringer_y = np.sort(np.asarray((u.get("stringers") or {}).get("y") or [], float))
    half_floor = 0.5 * width - corner_radius
    if np.any(np.abs(stringer_y) >= half_floor - tol):
        raise ValueError(f"underframe.stringers.y: {stringer_y.tolist()} m must lie inside the "
                         f"flat floor (|y| < {half_floor:.4g} m)")
    return bolster_x, cross_x, stringer_y


def member_lines(underframe, x, floor_y, n_ring, bolster_x, cross_x, stringer_y, tol):
    """The floor-node lines the underframe's members run along (tube grid, before openings).

    Parameters
    ----------
    underframe : dict
    x : (n_x + 1,) float, m
        The tube's x grid (holds every station).
    floor_y : (n_floor + 1,) float, m
        The floor's y grid: ring points 0 .. n_floor.
    n_ring : int
    bolster_x, cross_x, stringer_y : from :func:`member_stations` (which checks the spec)
    tol : float, m

    Returns
    -------
    list of (str, int, list of (n,) int)
        Per member present: its key in :data:`UNDERFRAME_KEYS`, its index in
        :data:`MEMBER_NAMES` and its lines, each the node numbers ``station * n_ring +
        ring_point`` in order along the member.
    """
    u = underframe or {}
    n_floor, n_x = len(floor_y) - 1, len(x) - 1
    along = [np.arange(n_x + 1) * n_ring + j for j in range(n_floor + 1)]  # on ring point j

    def across(stations):
        at = np.searchsorted(x, np.asarray(stations) - tol)
        return [k * n_ring + np.arange(n_floor + 1) for k in at]

    out = []
    if u.get("sole_bar") is not None:
        out.append(("sole_bar", SOLE_BAR, [along[0], along[n_floor]]))
    if len(bolster_x):
        out.append(("bolster", BOLSTER, across(bolster_x)))
    if len(cross_x):
        out.append(("cross_members", CROSS_MEMBER, across(cross_x)))
    if len(stringer_y):
        j = np.searchsorted(floor_y, stringer_y - tol)
        out.append(("stringers", STRINGER, [along[i] for i in j]))
    return out


def _pairs(line):
    return np.column_stack([line[:-1], line[1:]])


def underframe_beams(underframe, lines):
    """The beams of the members modelled as beams (``model: beam``, the default).

    Parameters
    ----------
    underframe : dict
    lines : from :func:`member_lines`

    Returns
    -------
    beams : (n_beams, 2) int
    members : (n_beams,) int
        Index in :data:`MEMBER_NAMES`.
    offsets : (n_beams, 3) float, m
        ``(0, 0, -eccentricity)``: below the floor.
    """
    beams, members, offsets = [], [], []
    for key, member, member_lines_ in lines:
        spec = underframe[key]
        if spec.get("model", "beam") != "beam":
            continue
        b = np.concatenate([_pairs(line) for line in member_lines_])
        beams.append(b)  # the eccentricities were checked by member_stations
        members.append(np.full(len(b), member))
        offsets.append(np.tile([0.0, 0.0, -float(spec["eccentricity"])], (len(b), 1)))
    if not beams:
        return np.zeros((0, 2), np.intp), np.zeros(0, np.intp), np.zeros((0, 3))
    return (np.concatenate(beams).astype(np.intp), np.concatenate(members).astype(np.intp),
            np.concatenate(offsets))


def plate_members(underframe, lines):
    """The members modelled as plates (``model: plates``): (line, web height, member) rows.

    Returns
    -------
    list of ((n,) int, float, int)
        Each line of such a member, the member's ``web_height`` (m) and its index in
        :data:`MEMBER_NAMES`.
    """
    return [(line, float(underframe[key]["web_height"]), member)
            for key, member, member_lines_ in lines
            if underframe[key].get("model", "beam") == "plates" for line in member_lines_]


def web_plates(nodes, lines, heights, levels, tol):
    """Vertical web plates hanging below lines of nodes, with a cap beam on each lower edge.

    A web hangs straight down (-z) from its line of nodes to ``height`` below them, on the
    depths ``levels``; webs that cross (a bolster and a sole bar) share the nodes of their
    common vertical line, so they are welded there. The cap beams along each web's lower
    edge carry its flange.

    Parameters
    ----------
    nodes : (n_nodes, 3) float, m
    lines : sequence of (n_i,) int
        Node numbers along each web's upper edge.
    heights : (n_lines,) float, m
        Each web's height; every height must be one of ``levels``.
    levels : (n_levels,) float, m
        Increasing depths from 0: the rows of the webs' grid.
    tol : float, m

    Returns
    -------
    new_nodes : (n_new,) float, m
        Numbered from ``len(nodes)`` on.
    quads : (n_quads, 4) int
    quad_line : (n_quads,) int
        Index in ``lines`` of each web quad.
    caps : (n_caps, 2) int
    cap_line : (n_caps,) int
    """
    levels = np.asarray(levels, float)
    bottom = [int(np.searchsorted(levels, hgt - tol)) for hgt in heights]
    n_rows = len(levels)
    keys = np.concatenate([np.asarray(line)[:, None] * n_rows + np.arange(1, b + 1)
                           for line, b in zip(lines, bottom, strict=True)], axis=None)
    unique, inverse = np.unique(keys, return_inverse=True)
    top, row = np.divmod(unique, n_rows)
    new_nodes = nodes[top] - levels[row][:, None] * np.array([0.0, 0.0, 1.0])
    quads, quad_line, caps, cap_line, start = [], [], [], [], 0
    for i, (line, b) in enumerate(zip(lines, bottom, strict=True)):
        grid = np.empty((len(line), b + 1), np.intp)
        grid[:, 0] = line
        grid[:, 1:] = len(nodes) + inverse[start:start + len(line) * b].reshape(len(line), b)
        start += len(line) * b
        q = np.stack([grid[:-1, :-1], grid[1:, :-1], grid[1:, 1:], grid[:-1, 1:]], -1)
        quads.append(q.reshape(-1, 4))
        quad_line.append(np.full(len(quads[-1]), i))
        caps.append(_pairs(grid[:, b]))
        cap_line.append(np.full(len(line) - 1, i))
    return (new_nodes, np.concatenate(quads), np.concatenate(quad_line), np.concatenate(caps),
            np.concatenate(cap_line))


def member_section(E, nu, rho, area, I_vertical, I_lateral, torsion, shear_area_vertical,
                   shear_area_lateral):
    """Timoshenko section of a member from its properties (m^2, m^4; shear areas m^2).

    fem.properties.general_beam_section with the shear stiffnesses ``G A_s`` and the rotary
    inertias ``rho I`` about the bending axes.

    Returns
    -------
    BeamSection
    """
    G = E / (2.0 * (1.0 + nu))
    section = general_beam_section(E, G, rho, area, I_vertical, I_lateral, torsion)
    return dataclasses.replace(
        section, shear_stiffness_vertical=G * shear_area_vertical,
        shear_stiffness_lateral=G * shear_area_lateral, rotary_inertia_vertical=rho * I_vertical,
        rotary_inertia_lateral=rho * I_lateral)


def box_member_section(E, nu, rho, depth, width, web_thickness, flange_thickness):
    r"""Section of a thin-walled rectangular hollow member (an extruded box), mid-line sizes.

    ``depth`` (m) is vertical (webs of ``web_thickness``), ``width`` (m) horizontal (flanges
    of ``flange_thickness``). For a member whose local z axis is vertical (``v_ref`` = global
    z), the vertical bending is :class:`~fem.properties.BeamSection`'s ``EI_vertical``:

    .. math::
        A = 2 (d t_w + b t_f),\quad I_v = \frac{t_w d^3}{6} + \frac{t_f b d^2}{2},\quad
        I_l = \frac{t_f b^3}{6} + \frac{t_w d b^2}{2},\quad
        J = \frac{4 (b d)^2}{2 b / t_f + 2 d / t_w}

    (Bredt's torsion constant of a closed single cell), shear areas ``2 d t_w`` (vertical
    shear, the webs) and ``2 b t_f`` (lateral shear, the flanges).

    Returns
    -------
    BeamSection
        Of :func:`member_section` (Timoshenko beams).
    """
    d, b, tw, tf = depth, width, web_thickness, flange_thickness
    return member_section(
        E, nu, rho, area=2.0 * (d * tw + b * tf),
        I_vertical=tw * d**3 / 6.0 + tf * b * d**2 / 2.0,
        I_lateral=tf * b**3 / 6.0 + tw * d * b**2 / 2.0,
        torsion=4.0 * (b * d) ** 2 / (2.0 * b / tf + 2.0 * d / tw),
        shear_area_vertical=2.0 * d * tw, shear_area_lateral=2.0 * b * tf)


def flange_cap_section(E, nu, rho, width, thickness):
    r"""Section of a flat flange ``width`` x ``thickness`` (m) as a beam cap of a plate web.

    Local z vertical (``v_ref`` = global z), the flange horizontal:

    .. math::
        A = b t,\quad I_v = \frac{b t^3}{12},\quad I_l = \frac{t b^3}{12},\quad
        J = \frac{b t^3}{3}

    (the thin strip's torsion constant), shear areas ``5/6 A``.

    Returns
    -------
    BeamSection
        Of :func:`member_section`.
    """
    b, t = width, thickness
    return member_section(E, nu, rho, area=b * t, I_vertical=b * t**3 / 12.0,
                          I_lateral=t * b**3 / 12.0, torsion=b * t**3 / 3.0,
                          shear_area_vertical=5.0 / 6.0 * b * t,
                          shear_area_lateral=5.0 / 6.0 * b * t)
