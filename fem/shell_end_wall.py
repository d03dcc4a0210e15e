"""The plane end wall of the parametric shell carbody: all quads, conforming with the tube's ring.

A tensor grid (the floor's y grid x the wall's z grid, extended over the corner strips) and, at
each rounded corner, a three-block quarter disc: a kite at the arc centre and two blocks along
the arc (an "O-grid"), each block a transfinite (Coons) patch of its four boundary polylines.
"""

import numpy as np

from .shell_mesh import merge_coincident

__all__ = ["block_quads", "coons_patch", "end_wall_quads", "quarter_disc"]


def coons_patch(bottom, top, left, right):
    """Transfinite (Coons) patch: (ni + 1, nj + 1, 2) points from four boundary polylines."""
    u = np.linspace(0.0, 1.0, len(bottom))[:, None, None]
    v = np.linspace(0.0, 1.0, len(left))[None, :, None]
    corners = ((1 - u) * (1 - v) * bottom[0] + u * (1 - v) * bottom[-1]
               + (1 - u) * v * top[0] + u * v * top[-1])
    return ((1 - v) * bottom[:, None] + v * top[:, None] + (1 - u) * left[None] + u * right[None]
            - corners)


def block_quads(ni, nj, offset=0):
    """Quads of a structured (ni + 1) x (nj + 1) block numbered i * (nj + 1) + j."""
    i, j = np.meshgrid(np.arange(ni), np.arange(nj), indexing="ij")
    a = (i * (nj + 1) + j).ravel() + offset
    return np.column_stack([a, a + nj + 1, a + nj + 2, a + 1])


def quarter_disc(n_r, m):
    """Blocks of the unit quarter disc, local (a, b) coordinates, arc with 2 m segments.

    The kite O, A = (rho, 0), P (at radius rho on the diagonal), B = (0, rho), rho = m / n_r,
    has m x m cells; each arc block (A, F = (1, 0), Q on the arc at 45 deg, P and its mirror
    image) has (n_r - m) x m, so both radii carry n_r equal segments.
    """
    k, rho = n_r - m, m / n_r
    A, P, B = np.array([rho, 0.0]), rho * np.sqrt(0.5) * np.ones(2), np.array([0.0, rho])
    Q, F = np.sqrt(0.5) * np.ones(2), np.array([1.0, 0.0])
    s, t = np.linspace(0.0, 1.0, m + 1)[:, None], np.linspace(0.0, 1.0, k + 1)[:, None]
    kite = coons_patch(s * A, B + s * (P - B), s * B, A + s * (P - A))
    theta = 0.25 * np.pi * s[:, 0]
    along = coons_patch(A + t * (F - A), P + t * (Q - P), A + s * (P - A),
                   np.column_stack([np.cos(theta), np.sin(theta)]))
    return [kite, along, along[..., ::-1]]


def end_wall_quads(ring, floor_y, wall_z, width, height, r, n_arc, h, tol):
    """Quads of the plane end wall in (y, z), conforming with the end ring of the tube.

    Parameters
    ----------
    ring : (n_ring, 2) float, m
        The section polygon in (y, z) (:func:`fem.shell_carbody.section_ring`).
    floor_y, wall_z : (n,) float, m
        The y grid of the floor and the z grid of the side walls, between the corner arcs.
    width, height, r : float, m
        The section envelope and its corner radius (0 for sharp corners).
    n_arc : int
        Segments of each corner arc (even).
    h, tol : float, m
        Element size and the distance under which two points are one.

    Returns
    -------
    nodes : (n, 2) float, m
        The ring's n_ring points first, in its order.
    quads : (n_q, 4) int
        Counter-clockwise in (y, z).
    """
    w2, y0 = 0.5 * width, r - 0.5 * width
    points, quads, offset = [ring], [], len(ring)
    Y, Z = floor_y, wall_z
    n_r = max(int(np.ceil(r / h - 1e-9)), n_arc // 2 + 1) if r > 0 else 0
    if r > 0:
        Y = np.concatenate([np.linspace(-w2, y0, n_r + 1)[:-1], floor_y,
                            np.linspace(-y0, w2, n_r + 1)[1:]])
        Z = np.concatenate([np.linspace(0.0, r, n_r + 1)[:-1], wall_z,
                            np.linspace(height - r, height, n_r + 1)[1:]])
    grid = np.stack(np.meshgrid(Y, Z, indexing="ij"), axis=-1)
    cells = block_quads(len(Y) - 1, len(Z) - 1, offset)
    yc = 0.5 * (Y[1:] + Y[:-1])[:, None]
    zc = 0.5 * (Z[1:] + Z[:-1])[None, :]
    corner = (np.abs(yc) > -y0 + tol) & ((zc < r - tol) | (zc > height - r + tol))
    points.append(grid.reshape(-1, 2))
    quads.append(cells[~corner.ravel()])
    offset += grid.shape[0] * grid.shape[1]
    if r > 0:
        frames = [((-y0, r), (0, -1), (1, 0)), ((-y0, height - r), (1, 0), (0, 1)),
                  ((y0, height - r), (0, 1), (-1, 0)), ((y0, r), (-1, 0), (0, -1))]
        blocks = quarter_disc(n_r, n_arc // 2)
        for centre, e1, e2 in frames:
            for b in blocks:
                local = b.reshape(-1, 2)
                points.append(np.asarray(centre) + r * (local[:, :1] * e1 + local[:, 1:] * e2))
                quads.append(block_quads(b.shape[0] - 1, b.shape[1] - 1, offset))
                offset += len(local)
    points, quads = np.concatenate(points), np.concatenate(quads)
    inverse, first = merge_coincident(points, tol)
    n_ring = len(ring)
    if not np.array_equal(inverse[:n_ring], np.arange(n_ring)):
        raise RuntimeError("end wall: two ring points merged (element size too small?)")
    nodes, quads = points[first], inverse[quads]
    p = nodes[quads]
    d1, d2 = p[:, 2] - p[:, 0], p[:, 3] - p[:, 1]
    flip = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0] < 0  # make all counter-clockwise in (y, z)
    quads[flip] = quads[flip][:, ::-1]
    used = np.zeros(len(nodes), bool)
    used[quads.ravel()] = True
    if not used[:n_ring].all():
        raise RuntimeError("end wall does not reach every ring point")
    new = np.cumsum(used) - 1
    return nodes[used], new[quads]
