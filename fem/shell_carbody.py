"""Parametric shell carbody: an extruded closed section with openings, end walls and frames.

Conventions: the body lies along global x from 0 to ``length``, z up, y lateral with x forward
and y to the left (ISO 8855 vehicle axes), so the *left* side wall is at ``y = +width / 2``.
The cross-section in the y-z plane is the mid-surface of a ``width`` x ``height`` rectangle,
floor at z = 0, roof at z = height, its four corners sharp or rounded with ``corner_radius``.

Mesh layout
-----------
- The *ring* is the section polygon, counter-clockwise in the (y, z) plane starting at the
  floor's -y end: floor, lower +y arc, +y wall, upper +y arc, roof, upper -y arc, -y wall,
  lower -y arc. Arcs get an even number of segments, about ``element_size`` long each.
- The tube is the structured grid (x stations) x (ring points): before openings are cut, the
  node of station k and ring point j is ``k * n_ring + j``, so a plain tube has
  ``(n_x + 1) * n_ring`` nodes and ``n_x * n_ring`` quads, with
  ``n_ring = 2 n_floor + 2 n_wall + 4 n_arc``. Every tube quad is a planar rectangle.
  End-wall nodes not on the rings follow (the x = 0 wall, then x = length), and their
  quads follow the tube's.
  Nodes of plate underframe webs (fem.shell_underframe.web_plates) come last, and so do
  their quads and cap beams.
- Faces are counter-clockwise seen from outside: normals point out of the body.
- Groups: ``GROUP_NAMES = ("floor", "side", "roof", "end")``. The lower arcs belong to "side"
  (the side sill), the upper arcs to "roof" (the cant rail).
- Openings (windows, doors) are rectangles in the (x, z) plane of a side wall: the x and z
  grids include their edges, the quads inside are deleted, and so are the nodes left unused
  (the numbering is then compacted, order kept). Openings cut the flat part of the wall only,
  ``corner_radius <= z <= height - corner_radius``: a rectangle reaching beyond is clipped to
  it, so a door from the floor of a body with rounded corners keeps the lower arc as a sill.
- End walls (all quads, conforming with the end rings): a tensor grid (floor y-grid x wall
  z-grid, extended over the corner strips) plus, at each rounded corner, a three-block
  quarter disc: a kite at the arc centre and two blocks along the arc (an "O-grid").
- Ring frames are two-node beams along the ring at given x stations (put in the x-grid),
  sharing the shell nodes; ``beam_groups`` says in which part of the ring (floor cross-member,
  side pillar, roof carline) each beam lies. Beams inside an opening are dropped.

The default body (:func:`wang2022_default`) at ``element_size`` 0.25 m has 6 870 nodes
(41 220 DOF) and 6 624 quads; at 0.05 m 122 182 nodes (733 092 DOF) and 120 992 quads,
generated in about 0.02 s (:func:`fem.shell_mesh.check_conforming` takes about 0.3 s;
benchmarks/shell_assembly.py).
"""

import logging
from collections.abc import Mapping

import numpy as np

from .shell_end_wall import end_wall_quads
from .shell_mesh import ShellMesh, remove_unused_nodes
from .shell_underframe import (
    FRAME,
    MAX_STATIONS,
    MEMBER_NAMES,
    check_keys,
    member_lines,
    member_stations,
    pitched_stations,
    plate_members,
    underframe_beams,
    web_plates,
)

__all__ = ["GROUP_NAMES", "MAX_STATIONS", "check_layout", "extruded_carbody", "section_ring",
           "wang2022_default"]

GROUP_NAMES = ("floor", "side", "roof", "end")
FLOOR, SIDE, ROOF, END = range(4)
OPENING_KEYS = ("count", "width", "height", "sill", "sides", "first_x", "pitch")
FRAME_KEYS = ("spacing", "first_x", "eccentricity")
SIDES = {"both": (1.0, -1.0), "left": (1.0,), "right": (-1.0,)}

log = logging.getLogger(__name__)


# --- geometry -------------------------------------------------------------------------------

def _grid(breaks, h, tol):
    """Sorted grid through every break point, each interval cut in pieces of at most ~h."""
    b = np.sort(np.asarray(breaks, float))
    b = b[np.concatenate([[True], np.diff(b) > tol])]
    n = np.maximum(1, np.ceil(np.diff(b) / h - 1e-9).astype(int))
    k = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    return np.append(np.repeat(b[:-1], n) + k * np.repeat(np.diff(b) / n, n), b[-1])


def _ring(width, height, r, h, wall_z, floor_breaks=()):
    """Ring points (n, 2), and per segment (point j to j + 1) its group and side (+1, -1, 0)."""
    w2, y0 = 0.5 * width, r - 0.5 * width  # the floor and roof run from y0 to -y0
    if -2.0 * y0 > 1e-12 * width:
        floor_y = _grid([y0, -y0, *floor_breaks], h, 1e-9 * width)
    else:
        floor_y = np.array([y0])  # no flat floor: one point
    n_arc = 2 * int(np.ceil(np.pi * r / (4.0 * h) - 1e-9)) if r > 0 else 0
    phi = np.linspace(0.0, 0.5 * np.pi, n_arc + 1)

    def line(y, z):
        return np.column_stack(np.broadcast_arrays(y, z)).astype(float)

    def arc(centre, start, end, angle):
        p = centre + r * np.column_stack([np.cos(angle + phi), np.sin(angle + phi)])
        p[0], p[-1] = start, end  # exact joints with the straight parts
        return p

    ends = {"floor": (-y0, 0.0), "wall+": (w2, r), "wall+top": (w2, height - r),
            "roof": (-y0, height), "roof-": (y0, height), "wall-": (-w2, height - r),
            "wall-bottom": (-w2, r), "start": (y0, 0.0)}
    pieces = [(line(floor_y, 0.0), FLOOR, 0.0)]
    if r > 0:
        pieces.append((arc((-y0, r), ends["floor"], ends["wall+"], -0.5 * np.pi), SIDE, 0.0))
    pieces.append((line(w2, wall_z), SIDE, 1.0))
    if r > 0:
        pieces.append((arc((-y0, height - r), ends["wall+top"], ends["roof"], 0.0), ROOF, 0.0))
    pieces.append((line(floor_y[::-1], height), ROOF, 0.0))
    if r > 0:
        pieces.append((arc((y0, height - r), ends["roof-"], ends["wall-"], 0.5 * np.pi),
                       ROOF, 0.0))
    pieces.append((line(-w2, wall_z[::-1]), SIDE, -1.0))
    if r > 0:
        pieces.append((arc((y0, r), ends["wall-bottom"], ends["start"], np.pi), SIDE, 0.0))
    points = np.concatenate([p[:-1] for p, _, _ in pieces])
    group = np.concatenate([np.full(len(p) - 1, g) for p, g, _ in pieces])
    side = np.concatenate([np.full(len(p) - 1, s) for p, _, s in pieces])
    return points, group.astype(np.intp), side, floor_y, n_arc


def section_ring(width, height, corner_radius=0.0, element_size=0.25):
    """The section polygon of :func:`extruded_carbody` (no opening edges in its z-grid).

    Returns
    -------
    points : (n, 2) float, m
        (y, z) of the ring points, counter-clockwise, not repeating the first.
    groups : (n,) int
        Group (index in ``GROUP_NAMES``) of the segment from point j to point j + 1.
    """
    r, tol = corner_radius, 1e-9 * max(width, height)
    if not 0.0 <= r <= 0.5 * min(width, height) + tol:
        raise ValueError(f"corner_radius: must be in [0, {0.5 * min(width, height)}] m, got {r}")
    r = min(r, 0.5 * min(width, height))
    wall_z = _grid([r, height - r], element_size, tol)
    points, groups, _, _, _ = _ring(width, height, r, element_size, wall_z)
    return points, groups


# --- openings and frames -----------------------------------------------------------------

def _openings(spec, what, length, height, r, tol):
    """Rows (side, x0, x1, z0, z1) of the openings of one spec (a dict or a list of dicts)."""
    if spec is None:
        return np.zeros((0, 5))
    rows = []
    for s in [spec] if isinstance(spec, Mapping) else spec:
        check_keys(s, OPENING_KEYS, what)
        missing = [k for k in ("count", "width", "height") if s.get(k) is None]
        if missing:
            raise ValueError(f"{what}: missing key(s) {missing}")
        count, width, tall = int(s["count"]), float(s["width"]), float(s["height"])
        sill = float(s.get("sill") or 0.0)
        if count < 0 or width <= 0 or tall <= 0:
            raise ValueError(f"{what}: count must be >= 0, width and height > 0, got "
                             f"{count}, {width}, {tall}")
        if count == 0:
            continue
        sides = s.get("sides") or "both"
        if sides not in SIDES:
            raise ValueError(f"{what}: sides must be one of {tuple(SIDES)}, got {sides!r}")
        first, pitch = s.get("first_x"), s.get("pitch")
        if pitch is None:
            spread = count > 1 and first is not None
            pitch = (length - 2.0 * first) / (count - 1) if spread else length / count
        if first is None:
            first = 0.5 * (length - (count - 1) * pitch)
        centres = float(first) + float(pitch) * np.arange(count)
        x0, x1 = centres - 0.5 * width, centres + 0.5 * width
        if x0.min() < -tol or x1.max() > length + tol:
            raise ValueError(f"{what}: openings from x = {x0.min():.4g} to {x1.max():.4g} m "
                             f"leave the body (0 to {length:.4g} m)")
        if sill + tall > height - r + tol:
            raise ValueError(f"{what}: the top at z = {sill + tall:.4g} m is above the flat side "
                             f"wall (it ends at height - corner_radius = {height - r:.4g} m)")
        z0, z1 = max(sill, r), min(sill + tall, height - r)
        if z1 <= z0 + tol:
            raise ValueError(f"{what}: z = {sill:.4g} to {sill + tall:.4g} m misses the flat "
                             f"side wall ({r:.4g} to {height - r:.4g} m)")
        for side in SIDES[sides]:
            rows.append(np.column_stack([np.full(count, side), x0, x1,
                                         np.full(count, z0), np.full(count, z1)]))
    return np.concatenate(rows) if rows else np.zeros((0, 5))


def _check_overlaps(openings, tol):
    o = openings
    same = o[:, None, 0] == o[None, :, 0]
    overlap_x = (o[:, None, 1] < o[None, :, 2] - tol) & (o[None, :, 1] < o[:, None, 2] - tol)
    overlap_z = (o[:, None, 3] < o[None, :, 4] - tol) & (o[None, :, 3] < o[:, None, 4] - tol)
    clash = same & overlap_x & overlap_z & ~np.eye(len(o), dtype=bool)
    if np.any(clash):
        i, j = np.argwhere(clash)[0]
        raise ValueError(f"openings overlap: x {o[i, 1]:.4g}-{o[i, 2]:.4g} m and "
                         f"{o[j, 1]:.4g}-{o[j, 2]:.4g} m on the same side")


def _frame_stations(spec, length, tol):
    if spec is not None:
        check_keys(spec, FRAME_KEYS, "frames")
    return pitched_stations(spec, "spacing", length, tol, "frames")


# --- the layout, checked before anything is meshed ---------------------------------------

MAX_GRID = 1e6  # elements along the body or around its section: 25 um on a 25 m body


def _layout(length, width, height, corner_radius, element_size, windows, doors, frames,
            underframe):
    """Checked sizes, openings and stations of :func:`extruded_carbody` (no mesh)."""
    values = (length, width, height, element_size)
    if not all(np.isfinite(v) and v > 0 for v in values):
        raise ValueError("length, width, height and element_size must be > 0, got "
                         f"{length}, {width}, {height}, {element_size}")
    r, h = float(corner_radius), float(element_size)
    tol = 1e-9 * max(length, width, height)
    if not 0.0 <= r <= 0.5 * min(width, height) + tol:
        raise ValueError(f"corner_radius: must be in [0, {0.5 * min(width, height):g}] m (half "
                         f"the smaller of width and height), got {r}")
    r = min(r, 0.5 * min(width, height))
    perimeter = 2.0 * (width + height)
    if max(length, perimeter) / h > MAX_GRID:
        raise ValueError(f"element_size: {h:g} m puts {max(length, perimeter) / h:.3g} elements "
                         f"along the body or around its section; at most {MAX_GRID:g}")
    openings = np.concatenate([_openings(windows, "windows", length, height, r, tol),
                               _openings(doors, "doors", length, height, r, tol)])
    _check_overlaps(openings, tol)
    stations = _frame_stations(frames, length, tol)
    bolster_x, cross_x, stringer_y = member_stations(underframe, length, width, r, tol)
    return r, h, tol, openings, stations, bolster_x, cross_x, stringer_y


def _grids(length, width, height, r, h, tol, openings, stations, bolster_x, cross_x,
           stringer_y):
    """The x grid, the side wall's z grid and :func:`_ring` of a checked layout."""
    x = _grid(np.concatenate([[0.0, length], openings[:, 1], openings[:, 2], stations,
                              bolster_x, cross_x]), h, tol)
    wall_z = _grid(np.concatenate([[r, height - r], openings[:, 3], openings[:, 4]]), h, tol)
    return x, wall_z, _ring(width, height, r, h, wall_z, stringer_y)


def check_layout(length, width, height, corner_radius=0.0, element_size=0.25, end_walls=False,
                 windows=None, doors=None, frames=None, underframe=None):
    """Check what :func:`extruded_carbody` would build, and estimate its size, without meshing.

    Parameters
    ----------
    Those of :func:`extruded_carbody`.

    Returns
    -------
    int
        The number of nodes, estimated from the grids' lengths (within a few per cent of the
        mesh's for bodies with openings; exact for a plain tube without end walls).

    Raises
    ------
    ValueError
        What :func:`extruded_carbody` would refuse: sizes, a corner radius above half the
        section, openings that leave the body or the flat side wall or overlap, frames or
        members off the body or too many of them, more than :data:`MAX_GRID` elements along
        the body or around its section.
    """
    r, h, tol, openings, stations, bolster_x, cross_x, stringer_y = _layout(
        length, width, height, corner_radius, element_size, windows, doors, frames, underframe)
    x, wall_z, (ring, *_) = _grids(length, width, height, r, h, tol, openings, stations,
                                   bolster_x, cross_x, stringer_y)
    n_x, n_ring = len(x), len(ring)
    walls = 2.0 * (width / h + 1) * (height / h + 1) if end_walls else 0.0
    lines = {"sole_bar": 2 * n_x, "bolster": len(bolster_x) * width / h,
             "cross_members": len(cross_x) * width / h, "stringers": len(stringer_y) * n_x}
    webs = sum(np.ceil(spec.get("web_height", 0.0) / h) * lines[key]
               for key, spec in (underframe or {}).items()
               if isinstance(spec, dict) and spec.get("model") == "plates")
    return int(n_x * n_ring + walls + webs)


# --- the generator --------------------------------------------------------------------------

def extruded_carbody(length, width, height, corner_radius=0.0, element_size=0.25,
                     end_walls=False, windows=None, doors=None, frames=None, underframe=None):
    """Shell mesh of a carbody: a closed section extruded along x, with openings.

    Parameters
    ----------
    length, width, height : float, m
        Body length along x, mid-surface width (y) and height (z) of the section.
    corner_radius : float, m
        Radius of the four section corners, 0 (sharp) to ``min(width, height) / 2``.
    element_size : float, m
        Target edge length; grids put break points (ends, opening edges, frames) exactly and
        cut each interval into ``ceil(interval / element_size)`` equal pieces.
    end_walls : bool
        Close both ends with a plane wall (group "end").
    windows, doors : dict or list of dict, optional
        Openings in the side walls, keys ``count``, ``width``, ``height`` (m), ``sill`` (m, the
        lower edge; default 0, i.e. from the floor as for doors), ``sides`` ("both",
        "left" = +y, "right" = -y; default "both"), ``first_x`` (m, centre of the first
        opening) and ``pitch`` (m, centre to centre). Without ``pitch`` the openings are
        spread evenly: ``length / count`` apart, or from ``first_x`` to
        ``length - first_x`` if that is given; without ``first_x`` the row is centred on the
        body. ``None`` values mean the default. Openings on one side must not overlap.
    frames : dict, optional
        Ring frames: ``spacing`` (m), ``first_x`` (m; default: the stations centred on the
        body) and ``eccentricity`` (m, default 0): how far inside the skin the frame's axis
        lies (fem.shell_mesh.ShellMesh.beam_offsets). Beams along the whole ring at every
        station.
    underframe : dict, optional
        Sole bars, bolsters, cross-members and stringers under the floor
        (fem.shell_underframe: keys ``sole_bar``, ``bolster``, ``cross_members``,
        ``stringers``), each as beams or as plates.

    Returns
    -------
    ShellMesh
        Quads only; groups ``GROUP_NAMES`` and then, if members are plates, one group per
        such member kind (its web; named as in fem.shell_underframe.MEMBER_NAMES); see the
        module docstring for the numbering.
    """
    r, h, tol, openings, stations, bolster_x, cross_x, stringer_y = _layout(
        length, width, height, corner_radius, element_size, windows, doors, frames, underframe)
    x, wall_z, (ring, group, side, floor_y, n_arc) = _grids(
        length, width, height, r, h, tol, openings, stations, bolster_x, cross_x, stringer_y)
    shortest = min(np.diff(x).min(), np.diff(wall_z).min() if len(wall_z) > 1 else h,
                   0.5 * np.pi * r / n_arc if n_arc else h)
    if shortest < 0.2 * h:
        log.warning("openings, frames or a small corner radius leave a grid interval of %.3g m "
                    "for an element size of %.3g m: sliver elements", shortest, h)
    n_ring, n_x = len(ring), len(x) - 1
    nodes = np.column_stack([np.repeat(x, n_ring), np.tile(ring[:, 0], n_x + 1),
                             np.tile(ring[:, 1], n_x + 1)])
    a = (np.arange(n_x)[:, None] * n_ring + np.arange(n_ring)).ravel()
    d = (np.arange(n_x)[:, None] * n_ring + np.roll(np.arange(n_ring), -1)).ravel()
    quads = np.column_stack([a, d, d + n_ring, a + n_ring])  # ring direction first: outward
    keep = np.ones((n_x, n_ring), bool)
    xc, zc = 0.5 * (x[1:] + x[:-1]), 0.5 * (ring[:, 1] + np.roll(ring[:, 1], -1))
    frame_at = np.searchsorted(x, stations - tol)
    beams = (frame_at[:, None] * n_ring
             + np.stack([np.arange(n_ring), np.roll(np.arange(n_ring), -1)], -1)[:, None])
    beams = beams.transpose(1, 0, 2).reshape(-1, 2)  # station-major
    keep_beam = np.ones((len(stations), n_ring), bool)
    for s, x0, x1, z0, z1 in openings:  # one pass per opening, vectorised over the mesh
        in_wall = (side == s) & (zc > z0) & (zc < z1)
        keep[np.ix_((xc > x0) & (xc < x1), in_wall)] = False
        keep_beam[np.ix_((stations > x0 + tol) & (stations < x1 - tol), in_wall)] = False
    quads, quad_groups = quads[keep.ravel()], np.tile(group, n_x)[keep.ravel()]
    beams, beam_groups = beams[keep_beam.ravel()], np.tile(group, len(stations))[keep_beam.ravel()]
    segment = np.roll(ring, -1, axis=0) - ring  # (dy, dz); outward normal (dz, -dy)
    inward = np.column_stack([np.zeros(n_ring), segment[:, 1], -segment[:, 0]])
    inward *= -1.0 / np.linalg.norm(segment, axis=1)[:, None]
    e_frame = float((frames or {}).get("eccentricity") or 0.0)
    if not e_frame >= 0:
        raise ValueError(f"frames: eccentricity must be >= 0 m, got {e_frame!r}")
    beam_offsets = e_frame * np.tile(inward, (len(stations), 1))[keep_beam.ravel()]
    lines = member_lines(underframe, x, floor_y, n_ring, bolster_x, cross_x, stringer_y, tol)
    floor_beams, members, floor_offsets = underframe_beams(underframe, lines)
    beams = np.concatenate([beams, floor_beams])
    beam_groups = np.concatenate([beam_groups, np.full(len(floor_beams), FLOOR)])
    beam_offsets = np.concatenate([beam_offsets, floor_offsets])
    beam_members = np.concatenate([np.full(len(beam_groups) - len(members), FRAME), members])
    if end_walls:
        wall_nodes, wall_quads = end_wall_quads(ring, floor_y, wall_z, width, height, r, n_arc,
                                                h, tol)
        inner = wall_nodes[n_ring:]
        parts, faces = [nodes], [quads]
        for station, sign in ((0, -1.0), (n_x, 1.0)):
            first_new = sum(len(p) for p in parts)
            number = np.concatenate([station * n_ring + np.arange(n_ring),
                                     first_new + np.arange(len(inner))])
            parts.append(np.column_stack([np.full(len(inner), x[station]), inner]))
            faces.append(number[wall_quads if sign > 0 else wall_quads[:, ::-1]])
        nodes, quads = np.concatenate(parts), np.concatenate(faces)
        quad_groups = np.concatenate([quad_groups, np.full(2 * len(wall_quads), END)])
    group_names = GROUP_NAMES
    plates = plate_members(underframe, lines)
    if plates:
        levels = _grid([0.0, *(height for _, height, _ in plates)], h, tol)
        web_nodes, web_quads, quad_line, caps, cap_line = web_plates(
            nodes, [p[0] for p in plates], [p[1] for p in plates], levels, tol)
        kind = np.array([p[2] for p in plates])
        present = sorted(set(kind.tolist()))
        group_names = GROUP_NAMES + tuple(MEMBER_NAMES[m] for m in present)
        group_of = {m: len(GROUP_NAMES) + i for i, m in enumerate(present)}
        nodes, quads = np.concatenate([nodes, web_nodes]), np.concatenate([quads, web_quads])
        quad_groups = np.concatenate([quad_groups, [group_of[m] for m in kind[quad_line]]])
        beams = np.concatenate([beams, caps])
        beam_groups = np.concatenate([beam_groups, np.full(len(caps), FLOOR)])
        beam_offsets = np.concatenate([beam_offsets, np.zeros((len(caps), 3))])
        beam_members = np.concatenate([beam_members, kind[cap_line]])
    mesh = ShellMesh(nodes=nodes, quads=quads, triangles=np.zeros((0, 3), np.intp),
                     quad_groups=quad_groups, triangle_groups=np.zeros(0, np.intp),
                     group_names=group_names, beams=beams, beam_groups=beam_groups,
                     beam_offsets=beam_offsets, beam_members=beam_members,
                     member_names=MEMBER_NAMES)
    if len(openings):
        mesh, _ = remove_unused_nodes(mesh)
    log.debug("extruded carbody: %d nodes, %d quads, %d beams, %d openings",
              len(mesh.nodes), len(mesh.quads), len(mesh.beams), len(openings))
    return mesh


def wang2022_default(element_size=0.25):
    """Keyword arguments of :func:`extruded_carbody` for the default (Wang et al. 2022) body.

    The body of Wang et al. 2022: L = 24.5 m, section 3.1 m x 3.5 m (as in
    studies/config/defaults/wang2022_beam.yaml). The paper gives no drawing; the rest is a plausible
    intercity car of ours: 0.4 m corner radius, end walls, 12 windows 1.2 m x 0.85 m per side
    (sill 0.95 m, 1.6 m pitch, centred), two 1.3 m x 2.0 m doors per side centred 1.6 m from
    each end (0.6 m of wall between door and first window). Geometry only, no sections.

    Use as ``extruded_carbody(**wang2022_default(0.05))``.
    """
    return {
        "length": 24.5, "width": 3.1, "height": 3.5, "corner_radius": 0.4,
        "element_size": element_size, "end_walls": True,
        "windows": {"count": 12, "width": 1.2, "height": 0.85, "sill": 0.95, "sides": "both",
                    "pitch": 1.6},
        "doors": {"count": 2, "width": 1.3, "height": 2.0, "sill": 0.0, "sides": "both",
                  "first_x": 1.6, "pitch": 21.3},
    }
