r"""Surfaces to draw mode shapes on: beam swept boxes, shell triangles, viridis colours.

Pure numpy; :mod:`studies.viewer.scene` turns these arrays into a meshcat scene.

A drawn surface is a set of vertices, each attached to one FE node at an offset from it, so
the displacement of vertex ``v`` in a mode is the small-rotation rigid motion of its node:

.. math:: d_v = u_{n(v)} + \theta_{n(v)} \times r_v

with ``u`` (ux, uy, uz) and ``theta`` (rx, ry, rz) the node's six DOF (``6*i + c``, see
``fem/__init__.py``) and ``r_v`` the vertex offset. Shell vertices *are* the FE nodes
(offset 0, one vertex per node); a beam is drawn as a box section swept along its axis, with
vertices at the corners of each node's section, so plane sections stay plane and rotate with
the beam's rotations.
"""

from dataclasses import dataclass

import numpy as np

from fem.shell_mesh import split_quads

__all__ = [
    "VIRIDIS", "Surface", "beam_box_surface", "drawn_modes", "node_frames", "shell_surface",
    "vertex_displacements", "viridis"
]

# matplotlib's viridis at 0, 0.1, ..., 1 (sRGB, 0-255); linear interpolation between the stops
# is within 2/255 of the full 256-entry table.
VIRIDIS = np.array([
    [68, 1, 84], [72, 36, 117], [65, 68, 135], [53, 95, 141], [42, 120, 142], [33, 145, 140],
    [34, 168, 132], [68, 191, 112], [122, 209, 81], [189, 223, 38], [253, 231, 37],
], dtype=float)


@dataclass(frozen=True)
class Surface:
    """Triangles to draw, each vertex carried by one FE node.

    Attributes
    ----------
    vertices : (n_vertices, 3) float, m
        Undeformed vertex positions.
    triangles : (n_triangles, 3) int
        Vertex indices, counter-clockwise seen from outside where the mesh says so.
    node_of_vertex : (n_vertices,) int
        The FE node that carries each vertex.
    offsets : (n_vertices, 3) float, m
        Vertex position minus its node's position (zero for shells).
    """

    vertices: np.ndarray
    triangles: np.ndarray
    node_of_vertex: np.ndarray
    offsets: np.ndarray


def shell_surface(nodes, quads=None, triangles=None):
    """The surface of a shell mesh: one vertex per FE node, quads split into triangles.

    Parameters
    ----------
    nodes : (n_nodes, 3) float, m
    quads : (n_quads, 4) int, optional
    triangles : (n_triangles, 3) int, optional

    Returns
    -------
    Surface
        ``n_nodes`` vertices (unused nodes included, so vertex ``i`` is node ``i``).
    """
    nodes = np.asarray(nodes, dtype=float)
    parts = [np.zeros((0, 3), np.int64)]
    if quads is not None:
        parts.append(split_quads(quads))
    if triangles is not None:
        parts.append(np.asarray(triangles, dtype=np.int64).reshape(-1, 3))
    faces = np.concatenate(parts)
    return Surface(nodes, faces, np.arange(len(nodes)), np.zeros_like(nodes))


def node_frames(nodes, lines):
    """A section frame at each node of a line mesh: axis, lateral and vertical unit vectors.

    The axis is the mean direction of the elements meeting at the node; the lateral vector is
    horizontal (``z x axis``, or global y for a vertical axis) and the vertical one completes
    the right-handed frame. A beam along x gets ``(x, y, z)`` at every node.

    Parameters
    ----------
    nodes : (n_nodes, 3) float, m
    lines : (n_elements, 2) int

    Returns
    -------
    (n_nodes, 3, 3) float
        ``frames[i] = [axis, lateral, vertical]``; nodes on no element get the global axes.
    """
    nodes = np.asarray(nodes, dtype=float)
    lines = np.asarray(lines, dtype=np.int64).reshape(-1, 2)
    direction = nodes[lines[:, 1]] - nodes[lines[:, 0]]
    direction /= np.maximum(np.linalg.norm(direction, axis=1, keepdims=True), 1e-300)
    axis = np.zeros_like(nodes)
    np.add.at(axis, lines[:, 0], direction)
    np.add.at(axis, lines[:, 1], direction)
    length = np.linalg.norm(axis, axis=1, keepdims=True)
    axis = np.where(length > 1e-12, axis / np.maximum(length, 1e-300), [1.0, 0.0, 0.0])
    lateral = np.cross([0.0, 0.0, 1.0], axis)
    size = np.linalg.norm(lateral, axis=1, keepdims=True)
    lateral = np.where(size > 1e-9, lateral / np.maximum(size, 1e-300), [0.0, 1.0, 0.0])
    vertical = np.cross(axis, lateral)
    return np.stack([axis, lateral, vertical], axis=1)


# section corners in (lateral, vertical) half-sizes, counter-clockwise seen along the axis
_CORNERS = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])


def beam_box_surface(nodes, lines, width, height):
    """A box section ``width`` x ``height`` swept along a beam mesh.

    Each side of the box has its own two vertices per node (vertex ``8*i + 2*side + j``), so
    normals computed from the undeformed surface are those of flat sides; each element gives
    four side faces of two triangles; a node on one element only (a free end) gets a cap of two
    triangles on four more vertices, after the ``8 n_nodes`` side vertices.

    Parameters
    ----------
    nodes : (n_nodes, 3) float, m
        Beam axis nodes.
    lines : (n_elements, 2) int
        Element end nodes.
    width, height : float, m
        Section envelope along the lateral and vertical directions of :func:`node_frames`.

    Returns
    -------
    Surface
        ``8 n_nodes + 4 n_free_ends`` vertices, ``8 n_elements + 2 n_free_ends`` triangles,
        outward normals.
    """
    nodes = np.asarray(nodes, dtype=float)
    lines = np.asarray(lines, dtype=np.int64).reshape(-1, 2)
    frames = node_frames(nodes, lines)
    half = _CORNERS * [0.5 * width, 0.5 * height]                      # (4, 2)
    corners = (half[None, :, 0, None] * frames[:, None, 1]
               + half[None, :, 1, None] * frames[:, None, 2])          # (n, 4, 3)
    side_corner = np.stack([np.arange(4), (np.arange(4) + 1) % 4], axis=1).ravel()  # (8,)
    degree = np.bincount(lines.ravel(), minlength=len(nodes))
    ends = np.flatnonzero(degree == 1)
    offsets = np.concatenate([corners[:, side_corner].reshape(-1, 3),
                              corners[ends].reshape(-1, 3)])
    node_of_vertex = np.concatenate([np.repeat(np.arange(len(nodes)), 8), np.repeat(ends, 4)])
    side = 2 * np.arange(4)
    a0, a1 = 8 * lines[:, 0, None] + side, 8 * lines[:, 0, None] + side + 1   # (e, 4)
    b0, b1 = 8 * lines[:, 1, None] + side, 8 * lines[:, 1, None] + side + 1
    sides = np.stack([a0, a1, b1, a0, b1, b0], axis=-1).reshape(-1, 3)
    caps = _end_caps(ends, lines, 8 * len(nodes))
    return Surface(nodes[node_of_vertex] + offsets, np.concatenate([sides, caps]),
                   node_of_vertex, offsets)


def _end_caps(ends, lines, first_vertex):
    """Two triangles closing the section at each free end, facing away from its element."""
    is_first = np.isin(ends, lines[:, 0])          # the end is the element's node 0: faces -axis
    v = first_vertex + 4 * np.arange(len(ends))[:, None] + np.arange(4)
    forward = v[:, [0, 2, 1, 0, 3, 2]]             # clockwise seen along +axis
    backward = v[:, [0, 1, 2, 0, 2, 3]]
    return np.where(is_first[:, None], forward, backward).reshape(-1, 3)


def vertex_displacements(surface, node_shapes):
    r"""Displacement of every vertex of ``surface`` in each mode.

    Parameters
    ----------
    surface : Surface
    node_shapes : (n_nodes, 6, n_modes) float
        ux, uy, uz (m) and rx, ry, rz (rad) of each node per mode.

    Returns
    -------
    (n_modes, n_vertices, 3) float, m
        :math:`u + \theta \times r` at each vertex (see the module docstring).
    """
    node_shapes = np.asarray(node_shapes, dtype=float)
    carried = np.moveaxis(node_shapes[surface.node_of_vertex], -1, 0)   # (k, v, 6)
    rotation = np.cross(carried[..., 3:], surface.offsets[None])
    return carried[..., :3] + rotation


def viridis(values):
    """The viridis colour of each value in [0, 1] (clipped).

    Parameters
    ----------
    values : (n,) float

    Returns
    -------
    (n, 3) uint8
        sRGB, 0-255.
    """
    t = np.clip(np.asarray(values, dtype=float), 0.0, 1.0) * (len(VIRIDIS) - 1)
    i = np.minimum(t.astype(np.int64), len(VIRIDIS) - 2)
    w = (t - i)[:, None]
    return np.rint((1.0 - w) * VIRIDIS[i] + w * VIRIDIS[i + 1]).astype(np.uint8)


def drawn_modes(displacements, peak):
    """Scale each mode to a peak vertex displacement and colour it by magnitude.

    Parameters
    ----------
    displacements : (n_modes, n_vertices, 3) float, m per unit modal coordinate
    peak : float, m
        Largest displacement of the drawing.

    Returns
    -------
    morphs : (n_modes, n_vertices, 3) float32, m
        Scaled displacements (relative morph targets).
    colours : (n_modes, n_vertices, 3) uint8
        viridis of ``|morph| / peak``.
    factors : (n_modes,) float
        Drawing scale of each mode shape (m per unit modal coordinate).
    """
    size = np.linalg.norm(displacements, axis=2)
    largest = size.max(axis=1)
    factors = np.where(largest > 0, peak / np.where(largest > 0, largest, 1.0), 0.0)
    morphs = (displacements * factors[:, None, None]).astype(np.float32)
    colours = viridis((size * factors[:, None] / peak).ravel()).reshape(*size.shape, 3)
    return morphs, colours, factors
