"""Surface mesh of shell elements (quads, triangles) with optional beams on its edges.

Conventions
-----------
- Nodes ``(n_nodes, 3)`` float, m; connectivity ``(n_elements, k)`` int, zero-based node
  numbers; the DOF of node ``i``, component ``c`` (ux, uy, uz, rx, ry, rz) is ``6 * i + c``.
- Faces are counter-clockwise seen from the side their normal points to (for a closed body:
  outside), so the two faces on an interior edge run along it in opposite directions.
- Every element carries a group, an index into ``ShellMesh.group_names``; beams (ring frames)
  share the shell nodes and carry the group of the panel they run along.
- A :class:`ShellMesh` is frozen: change it by making a copy (``dataclasses.replace``,
  :func:`remove_unused_nodes`).

Cheap checks (shapes, node and group numbers in range) run on construction; the expensive
one, :func:`check_conforming` (repeated nodes, edges shared by more than two faces,
coincident nodes, T-junctions, orientation), runs in :meth:`ShellMesh.validate` and in tests.
It takes about 0.3 s on the 122 182-node default carbody of :mod:`fem.shell_carbody`.
"""

from dataclasses import dataclass, field, replace

import numpy as np
from scipy.sparse import coo_array
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

__all__ = [
    "ShellMesh",
    "split_quads",
    "boundary_edges",
    "check_conforming",
    "check_mesh_quality",
    "connected_parts",
    "face_areas",
    "face_normals",
    "merge_coincident",
    "mesh_area",
    "remove_unused_nodes",
]


def _connectivity(value, k, name):
    value = np.asarray(value, dtype=np.intp)
    if value.size == 0:
        value = value.reshape(0, k)
    if value.ndim != 2 or value.shape[1] != k:
        raise ValueError(f"{name} must have shape (n, {k}), got {value.shape}")
    return value


@dataclass(frozen=True)
class ShellMesh:
    """A surface mesh of shell elements, optionally with beams on its edges.

    Attributes
    ----------
    nodes : (n_nodes, 3) float, m
    quads : (n_quads, 4) int
        Counter-clockwise seen from the side the normal points to (outside the body).
    triangles : (n_triangles, 3) int
    quad_groups : (n_quads,) int
        Index of each quad's group in ``group_names``.
    triangle_groups : (n_triangles,) int
    group_names : tuple of str
    beams : (n_beams, 2) int
        Two-node beams sharing the shell nodes (ring frames, underframe members).
    beam_groups : (n_beams,) int
        Index in ``group_names`` of the panel each beam runs along.
    beam_offsets : (n_beams, 3) float, m
        From the shell nodes to the beam's axis, the same at both ends (the beam is rigidly
        linked to its nodes: an eccentric stiffener); zero for a beam on the nodes.
    beam_members : (n_beams,) int
        Index of each beam's member kind in ``member_names`` (its section).
    member_names : tuple of str
        Names of the member kinds ("frame", "sole_bar", ...).
    """

    nodes: np.ndarray
    quads: np.ndarray
    triangles: np.ndarray
    quad_groups: np.ndarray
    triangle_groups: np.ndarray
    group_names: tuple
    beams: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.intp))
    beam_groups: np.ndarray = field(default_factory=lambda: np.zeros(0, np.intp))
    beam_offsets: np.ndarray | None = None
    beam_members: np.ndarray | None = None
    member_names: tuple = ("frame",)

    def __post_init__(self):
        nodes = np.asarray(self.nodes, dtype=float)
        if nodes.ndim != 2 or nodes.shape[1] != 3:
            raise ValueError(f"nodes must have shape (n_nodes, 3), got {nodes.shape}")
        set_ = object.__setattr__  # frozen: normalise the inputs once, here
        set_(self, "nodes", nodes)
        set_(self, "group_names", tuple(str(g) for g in self.group_names))
        for name, group_name, k in (
            ("quads", "quad_groups", 4), ("triangles", "triangle_groups", 3),
            ("beams", "beam_groups", 2),
        ):
            elements = _connectivity(getattr(self, name), k, name)
            groups = np.asarray(getattr(self, group_name), dtype=np.intp).reshape(-1)
            if len(groups) != len(elements):
                raise ValueError(f"{group_name} has {len(groups)} entries for "
                                 f"{len(elements)} {name}")
            if elements.size and (elements.min() < 0 or elements.max() >= len(nodes)):
                raise ValueError(f"{name} refer to nodes outside 0..{len(nodes) - 1}")
            if groups.size and (groups.min() < 0 or groups.max() >= len(self.group_names)):
                raise ValueError(f"{group_name} outside 0..{len(self.group_names) - 1}")
            set_(self, name, elements)
            set_(self, group_name, groups)
        n_beams = len(self.beams)
        offsets = np.zeros((n_beams, 3)) if self.beam_offsets is None else np.asarray(
            self.beam_offsets, dtype=float)
        if offsets.shape != (n_beams, 3):
            raise ValueError(f"beam_offsets must have shape ({n_beams}, 3), got {offsets.shape}")
        members = np.zeros(n_beams, np.intp) if self.beam_members is None else np.asarray(
            self.beam_members, dtype=np.intp).reshape(-1)
        set_(self, "member_names", tuple(str(m) for m in self.member_names))
        if len(members) != n_beams:
            raise ValueError(f"beam_members has {len(members)} entries for {n_beams} beams")
        if members.size and (members.min() < 0 or members.max() >= len(self.member_names)):
            raise ValueError(f"beam_members outside 0..{len(self.member_names) - 1}")
        set_(self, "beam_offsets", offsets)
        set_(self, "beam_members", members)

    @property
    def n_dof(self):
        """Number of DOF, six per node."""
        return 6 * len(self.nodes)

    def validate(self):
        """Raise ValueError unless the mesh is conforming (see :func:`check_conforming`)."""
        check_conforming(self)


# --- validation helpers -------------------------------------------------------------------

def face_areas(mesh):
    """Areas (m^2) of the quads (n_quads,) and triangles (n_triangles,).

    A quad's area is half the norm of its diagonals' cross product, exact for a planar quad.
    """
    p = mesh.nodes
    q, t = mesh.quads, mesh.triangles
    quad = 0.5 * np.linalg.norm(np.cross(p[q[:, 2]] - p[q[:, 0]], p[q[:, 3]] - p[q[:, 1]]), axis=1)
    tri = 0.5 * np.linalg.norm(np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]), axis=1)
    return quad, tri


def face_normals(mesh):
    """Unit normals of the quads (n_quads, 3) (from the diagonals) and triangles (n_tri, 3)."""
    p = mesh.nodes
    q, t = mesh.quads, mesh.triangles
    quad = np.cross(p[q[:, 2]] - p[q[:, 0]], p[q[:, 3]] - p[q[:, 1]])
    tri = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    return [n / np.linalg.norm(n, axis=1, keepdims=True) for n in (quad, tri)]


def mesh_area(mesh):
    """Shell area per group: dict group name -> m^2 (every name of ``mesh.group_names``)."""
    quad, tri = face_areas(mesh)
    n = len(mesh.group_names)
    total = np.bincount(mesh.quad_groups, quad, n) + np.bincount(mesh.triangle_groups, tri, n)
    return {name: float(a) for name, a in zip(mesh.group_names, total, strict=True)}


def _edges(mesh):
    """Directed edges of every face in its node order: (n_edges, 2) int."""
    parts = [f[:, [i, (i + 1) % f.shape[1]]] for f in (mesh.quads, mesh.triangles)
             for i in range(f.shape[1])]
    return np.concatenate(parts)


def _edge_keys(mesh):
    """Undirected edges as keys ``i * n_nodes + j`` (i < j).

    Returns the unique keys, their counts and the index of every directed edge's key.
    """
    edges = np.sort(_edges(mesh), axis=1)
    key = edges[:, 0].astype(np.int64) * max(len(mesh.nodes), 1) + edges[:, 1]
    unique, inverse, counts = np.unique(key, return_inverse=True, return_counts=True)
    return unique, counts, inverse


def boundary_edges(mesh):
    """Edges used by one face only: (n_boundary, 2) int, each ``(i, j)`` with ``i < j``, sorted."""
    key, counts, _ = _edge_keys(mesh)
    single = key[counts == 1]
    return np.column_stack(np.divmod(single, max(len(mesh.nodes), 1)))


def _check_repeated_nodes(mesh, name=""):
    """Raise ValueError naming the first faces (up to five) that use a node twice."""
    for kind in ("quads", "triangles"):
        faces = np.sort(getattr(mesh, kind), axis=1)
        bad = np.flatnonzero(np.any(np.diff(faces, axis=1) == 0, axis=1))
        if bad.size:
            raise ValueError(f"{name}{kind} {bad[:5].tolist()} repeat a node")


def check_conforming(mesh, check_orientation=True, tolerance=1e-9):
    """Raise ValueError unless the faces form a conforming surface mesh.

    Checks that no face repeats a node, that every edge is shared by at most two faces (one:
    a boundary edge), that no two nodes used by faces coincide, that no boundary node lies
    inside a boundary edge (a T-junction: a crack), and, with ``check_orientation``, that the
    two faces on an interior edge run along it in opposite directions (consistent normals).
    Compare :func:`boundary_edges` with the expected boundary (openings, free ends) to find
    cracks that none of these local tests can see.

    Parameters
    ----------
    mesh : ShellMesh
    check_orientation : bool
    tolerance : float
        Distances below ``tolerance`` times the bounding-box diagonal count as zero.
    """
    _check_repeated_nodes(mesh)
    directed = _edges(mesh)
    if len(directed) == 0:
        return
    _, counts, inverse = _edge_keys(mesh)
    if counts.max() > 2:
        edge = directed[np.flatnonzero(counts[inverse] > 2)[0]]
        raise ValueError(f"edge {edge.tolist()} is shared by {counts.max()} faces")
    if check_orientation:
        forward = np.bincount(inverse, directed[:, 0] < directed[:, 1], len(counts))
        wrong = np.flatnonzero((counts == 2) & (forward != 1))
        if wrong.size:
            edge = directed[np.flatnonzero(inverse == wrong[0])[0]]
            raise ValueError(f"the two faces on edge {edge.tolist()} have opposite normals")
    used = np.unique(directed)
    points = mesh.nodes[used]
    tol = tolerance * max(np.linalg.norm(np.ptp(points, axis=0)), np.finfo(float).tiny)
    pairs = cKDTree(points).query_pairs(tol, output_type="ndarray")
    if len(pairs):
        raise ValueError(f"nodes {used[pairs[0]].tolist()} coincide: a crack (merge them)")
    boundary = boundary_edges(mesh)
    if len(boundary):
        on_boundary = np.unique(boundary)
        p0, p1 = mesh.nodes[boundary[:, 0]], mesh.nodes[boundary[:, 1]]
        half = 0.5 * np.linalg.norm(p1 - p0, axis=1)
        hits = cKDTree(mesh.nodes[on_boundary]).query_ball_point(0.5 * (p0 + p1), half + tol)
        edge = np.repeat(np.arange(len(boundary)), [len(h) for h in hits])
        node = on_boundary[np.concatenate(hits).astype(np.intp)]
        d = p1[edge] - p0[edge]
        t = np.einsum("ij,ij->i", mesh.nodes[node] - p0[edge], d) / np.einsum("ij,ij->i", d, d)
        off = np.linalg.norm(mesh.nodes[node] - p0[edge] - t[:, None] * d, axis=1)
        inside = (off <= tol) & (t * 2 * half[edge] > tol) & ((1 - t) * 2 * half[edge] > tol)
        if np.any(inside):
            i = np.flatnonzero(inside)[0]
            raise ValueError(f"node {node[i]} lies inside boundary edge "
                             f"{boundary[edge[i]].tolist()}: a T-junction (crack)")


MAX_ASPECT_RATIO = 1.0e3  # longest edge squared over the area: a needle or sliver
MAX_WARP = 0.1  # a quad's corner height above its mean plane over its mean edge length
MIN_CORNER_RATIO = 1e-3  # a quad's smallest corner Jacobian over its largest: 179.94 degrees


def _shape_measures(faces, corners, normals):
    """Convexity, corner ratio, aspect ratio numerator and warp of faces of non-zero area.

    ``corners`` (n, k, 3) are the faces' corner coordinates, ``normals`` (n, 3) their unit
    normals (fem.shell_mesh.face_normals).
    """
    edges = np.roll(corners, -1, axis=1) - corners
    # convex: every corner turns the same way about the face normal
    turn = np.einsum("nkj,nj->nk", np.cross(edges, np.roll(edges, -1, axis=1)), normals)
    convex = np.all(turn > 0, axis=1)
    corner = turn.min(axis=1) / turn.max(axis=1)
    length = np.linalg.norm(edges, axis=2)
    height = np.abs(np.einsum("nkj,nj->nk", corners - corners.mean(axis=1, keepdims=True),
                              normals)).max(axis=1)
    return convex, corner, length.max(axis=1) ** 2, height / length.mean(axis=1)


def check_mesh_quality(mesh, name="mesh"):
    """Raise ValueError unless the mesh's faces can be shell elements; the worst are named.

    Refused: coordinates that are not finite; a face that repeats a node; a face of zero
    area; a quad that is not convex (a bow tie, or a re-entrant corner); a face whose aspect
    ratio (longest edge squared over the area: 1 for a square, 2.31 for an equilateral
    triangle) exceeds :data:`MAX_ASPECT_RATIO`; a quad with a corner of nearly 180 degrees
    (its smallest corner Jacobian, the cross product of the two edges there, below
    :data:`MIN_CORNER_RATIO` of its largest); a quad warped by more than :data:`MAX_WARP` of
    its size. Each message names up to five faces, the worst first (zero-based numbers, quads
    and triangles counted separately as in :class:`ShellMesh`).

    Parameters
    ----------
    mesh : ShellMesh
    name : str
        The file, for the messages.
    """
    used = np.unique(np.concatenate([mesh.quads.ravel(), mesh.triangles.ravel(),
                                     mesh.beams.ravel()]))
    bad = used[~np.all(np.isfinite(mesh.nodes[used]), axis=1)]
    if bad.size:
        raise ValueError(f"{name}: node(s) {bad[:5].tolist()} have coordinates that are not "
                         f"finite: {mesh.nodes[bad[0]].tolist()}")
    _check_repeated_nodes(mesh, f"{name}: ")
    size = max(float(np.linalg.norm(np.ptp(mesh.nodes[used], axis=0))), np.finfo(float).tiny)
    areas = face_areas(mesh)
    for kind, area in zip(("quads", "triangles"), areas, strict=True):
        zero = np.flatnonzero(area <= 1e-14 * size**2)
        if zero.size:
            raise ValueError(f"{name}: {kind} {zero[:5].tolist()} have zero area (degenerate, "
                             "or a bow tie)")

    def worst(mask, score):
        index = np.flatnonzero(mask)
        return index[np.argsort(-score[index])][:5].tolist()

    for kind, faces, area, normals in zip(("quads", "triangles"), (mesh.quads, mesh.triangles),
                                          areas, face_normals(mesh), strict=True):
        convex, corner, longest2, warp = _shape_measures(faces, mesh.nodes[faces], normals)
        if kind == "quads":
            if not np.all(convex):
                raise ValueError(f"{name}: quads {worst(~convex, -area)} are not convex (a bow "
                                 "tie or a re-entrant corner); split them into triangles or fix "
                                 "the node order")
            flat = corner < MIN_CORNER_RATIO
            if np.any(flat):
                raise ValueError(f"{name}: quads {worst(flat, -corner)} have a corner of nearly "
                                 f"180 degrees (corner Jacobian ratio down to {corner.min():.3g}, "
                                 f"allowed {MIN_CORNER_RATIO:g}); make them triangles")
        aspect = longest2 / area
        needle = aspect > MAX_ASPECT_RATIO
        if np.any(needle):
            raise ValueError(f"{name}: {kind} {worst(needle, aspect)} have aspect ratios up to "
                             f"{aspect.max():.3g} (allowed {MAX_ASPECT_RATIO:g}): slivers")
        warped = warp > MAX_WARP  # zero for triangles: flat
        if np.any(warped):
            raise ValueError(f"{name}: quads {worst(warped, warp)} are warped by up to "
                             f"{warp.max():.3g} of their size (allowed {MAX_WARP:g}); split them "
                             "into triangles")


def connected_parts(mesh):
    """Number of the mesh's parts (faces and beams connected through shared nodes) and sizes.

    Returns
    -------
    n_parts : int
    elements : (n_parts,) int
        Elements (faces and beams) of each part, largest first.
    """
    elements = [mesh.quads, mesh.triangles, mesh.beams]
    rows = np.concatenate([np.repeat(np.arange(sum(len(e) for e in elements[:i]),
                                               sum(len(e) for e in elements[:i + 1])),
                                     e.shape[1]) for i, e in enumerate(elements)])
    cols = np.concatenate([e.ravel() for e in elements])
    n_el, n = sum(map(len, elements)), len(mesh.nodes)
    graph = coo_array((np.ones(len(rows)), (rows, n_el + cols)), shape=(n_el + n, n_el + n))
    _, labels = connected_components(graph, directed=False)
    counts = np.bincount(np.unique(labels[:n_el], return_inverse=True)[1])
    return len(counts), np.sort(counts)[::-1]


def merge_coincident(points, tolerance):
    """Number points, giving those closer than ``tolerance`` (m) one number.

    Parameters
    ----------
    points : (n, d) float, m
    tolerance : float, m

    Returns
    -------
    inverse : (n,) int
        New number of every point, numbered in order of first appearance.
    first : (n_unique,) int
        Index of the first point of each new number (keep its coordinates).
    """
    n = len(points)
    pairs = cKDTree(points).query_pairs(tolerance, output_type="ndarray")
    graph = coo_array((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    n_labels, labels = connected_components(graph, directed=False)
    first = np.full(n_labels, n)
    np.minimum.at(first, labels, np.arange(n))
    order = np.argsort(first)
    rank = np.empty(n_labels, np.intp)
    rank[order] = np.arange(n_labels)
    return rank[labels], first[order]


def remove_unused_nodes(mesh):
    """Drop the nodes no element uses, keeping the order of the others.

    Returns
    -------
    mesh : ShellMesh
    kept : (n_kept,) int
        Old number of every remaining node.
    """
    used = np.zeros(len(mesh.nodes), bool)
    for elements in (mesh.quads, mesh.triangles, mesh.beams):
        used[elements.ravel()] = True
    kept = np.flatnonzero(used)
    new = np.full(len(mesh.nodes), -1, np.intp)
    new[kept] = np.arange(len(kept))
    return replace(mesh, nodes=mesh.nodes[kept], quads=new[mesh.quads],
                   triangles=new[mesh.triangles], beams=new[mesh.beams]), kept


def split_quads(quads):
    """Split quadrilaterals into two triangles each, along the 0-2 diagonal.

    Parameters
    ----------
    quads : (n_quads, 4) int
        Corner node indices in cyclic order.

    Returns
    -------
    (2 n_quads, 3) int
        Triangles ``(0, 1, 2)`` and ``(0, 2, 3)`` of each quad, in the quads' orientation.
    """
    quads = np.asarray(quads, dtype=np.int64).reshape(-1, 4)
    return quads[:, [0, 1, 2, 0, 2, 3]].reshape(-1, 3)
