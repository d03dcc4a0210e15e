r"""Four-node flat shell quadrilateral (MITC4 bending, QM6 membrane, drilling penalty).

DOF layout: 4 nodes x (ux, uy, uz, rx, ry, rz), so element DOF ``6 a + c`` is component ``c`` of
corner ``a`` (see :mod:`fem.dofs`); Ke, Me are (n_e, 24, 24) in the global frame. Corners are
numbered counter-clockwise about the element normal, natural coordinates (-1, -1), (1, -1),
(1, 1), (-1, 1).

Local frame. ``e3`` is the normal of the mean plane, ``(x3 - x1) x (x4 - x2)``;
``e1`` is ``(x2 - x1) + (x3 - x4)`` made normal to ``e3``; ``e2 = e3 x e1``. The corners are
projected onto the mean plane through their centroid. A warped quad has corner heights
``h_a = +-h`` above that plane; the flat element is connected to the true corners by rigid
offsets, ``u_flat = u + r x (-h_a e3)`` (MacNeal's warping correction), which keeps the six
rigid-body motions of the warped element exact. The correction is meant for small warping.

Formulation (local frame, 2 x 2 Gauss integration throughout):

- Bending and transverse shear: Mindlin-Reissner plate with bilinear ``w``, ``beta_x = ry``,
  ``beta_y = -rx``; curvatures from the bilinear rotations, transverse shear by the MITC4
  assumed strain of Bathe and Dvorkin (1985): covariant shear strains tied at the edge
  midpoints, :math:`\gamma_\xi = \tfrac12(1-\eta)\gamma_\xi^B + \tfrac12(1+\eta)\gamma_\xi^D`,
  :math:`\gamma_\eta = \tfrac12(1-\xi)\gamma_\eta^C + \tfrac12(1+\xi)\gamma_\eta^A`.
  No shear locking; passes the constant-curvature patch test on any straight-edged quad.
  Shear rigidity ``kappa G t_s`` with kappa = 5/6.
- Membrane: bilinear plus the incompatible modes ``1 - xi^2``, ``1 - eta^2`` of Wilson et al.
  (1973) with Taylor's correction (Taylor, Beresford and Wilson 1976, QM6): their strains use
  the centre Jacobian and are scaled by ``det J0 / det J``, so they integrate to zero and the
  membrane patch test is passed on distorted meshes. The four internal DOF are condensed out.
  Exact in pure in-plane bending of rectangles: no membrane locking of coarse side walls.
- Drilling: a Hughes-Brezzi penalty on the difference between the drilling rotation ``rz``
  (bilinear) and the rotation of the bilinear membrane field,

  .. math:: \Pi_d = \tfrac12\, \alpha\, G\, t_m \int_A
            \Big(r_z - \tfrac12(\partial_x v - \partial_y u)\Big)^2 dA,
            \qquad \alpha = \texttt{drilling},\quad G = \frac{E}{2 (1 + \nu)},

  integrated at 2 x 2 points (no spurious zero-energy pattern of ``rz``). The modulus is the
  shear modulus, the natural scale of the term (Hughes and Brezzi 1989, "On drilling degrees
  of freedom", Comput. Methods Appl. Mech. Engrg. 72: 105-121), as in the triangle
  (:mod:`fem.shell_triangle`): a drilling rotation ``rz`` without displacement stores
  ``alpha G t_m rz^2 / 2`` per unit area in either element, so mixed meshes are penalised
  evenly. It vanishes for rigid in-plane rotations and for every constant-strain state with
  ``rz`` equal to the exact rotation, so rigid-body modes and the patch test stay exact.
- Consistent mass from the bilinear functions: ``mass_per_area`` on u, v, w;
  ``rotary_inertia_per_area`` on rx, ry and, as a small inertia of no physical meaning for a
  Mindlin shell, on the drilling rotation rz too, so that M is positive definite (the drilling
  modes then lie far above the structural ones).

Validation (tests/test_shell_quad.py): rigid-body modes in the null space to 1e-10 for a
distorted warped element, a warped mesh and a folded mesh; membrane and bending patch tests on
the MacNeal-Harder patch in a tilted plane, translations exact to 1e-10; thin cantilever strip
(L/t = 1000, 8 x 1): 0.9961 of P L^3 / (3 E I), equal to the closed form 1 - 1/(4 n^2) of tied
constant shear to 1e-8; in-plane cantilever, 10 x 1: 0.996 of the Timoshenko formula (a plain
bilinear membrane: 0.67). NAFEMS FV12 (free plate) at 16 x 16: 1.6243, 2.3705, 2.9436 Hz
(NAFEMS 1.622, 2.360, 2.922; a CalculiX S8R fine mesh 1.6187, 2.3592, 2.9218, see
tests/references.py); observed order of modes 2, 3, 6, 7 on 12 ... 32 elements per side 1.98,
1.97, 2.00, 2.00 (theory 2); the twist-dominated
modes 1, 4, 5, 8 converge at 0.7-1.5 on uniform meshes while h >> t (free-edge boundary layer),
mode 1 within 0.03 % on a mesh graded to t/8 at the edges. Trapezoidal (corner shifts 0.2 h) and
31-degree skewed 16 x 16 meshes: first five within 1.4 %. NAFEMS FV16 (cantilever plate):
16 x 16 within -0.66 ... +0.47 % and 32 x 32 within -0.81 ... -0.28 % of the table.
Element build time: benchmarks/shell_assembly.py.
"""

import dataclasses

import numpy as np

__all__ = ["shell_quad_matrices", "shell_quad_frames", "SHEAR_CORRECTION"]

SHEAR_CORRECTION = 5.0 / 6.0
_BLOCK = 2048  # elements per block of the vectorised computation

# 2 x 2 Gauss points (all weights 1) and the corners in natural coordinates.
_XI_NODE = np.array([-1.0, 1.0, 1.0, -1.0])
_ETA_NODE = np.array([-1.0, -1.0, 1.0, 1.0])
_GAUSS_XI = _XI_NODE / np.sqrt(3.0)
_GAUSS_ETA = _ETA_NODE / np.sqrt(3.0)
_N = 0.25 * (1 + _GAUSS_XI[:, None] * _XI_NODE) * (1 + _GAUSS_ETA[:, None] * _ETA_NODE)
_DN = 0.25 * np.stack(  # (gauss point, d/dxi or d/deta, corner)
    [
        _XI_NODE * (1 + _GAUSS_ETA[:, None] * _ETA_NODE),
        _ETA_NODE * (1 + _GAUSS_XI[:, None] * _XI_NODE),
    ],
    axis=1,
)
_DN_CENTRE = 0.25 * np.stack([_XI_NODE, _ETA_NODE])
# Natural derivatives of the incompatible modes 1 - xi^2, 1 - eta^2: (gauss point, d, mode).
_DP = np.zeros((4, 2, 2))
_DP[:, 0, 0], _DP[:, 1, 1] = -2.0 * _GAUSS_XI, -2.0 * _GAUSS_ETA

# Element DOF of the membrane set (u1..u4, v1..v4, rz1..rz4) and of the bending set
# (w1..w4, beta_x1..4, beta_y1..4) with beta_x = ry, beta_y = -rx.
_CORNERS = 6 * np.arange(4)
_MEMBRANE_DOFS = np.concatenate([_CORNERS + 0, _CORNERS + 1, _CORNERS + 5])
_BENDING_DOFS = np.concatenate([_CORNERS + 2, _CORNERS + 4, _CORNERS + 3])
_BENDING_SIGNS = np.concatenate([np.ones(8), -np.ones(4)])


def shell_quad_frames(xyz):
    """Local frames of quadrilaterals and their corners projected onto the mean plane.

    Parameters
    ----------
    xyz : (n_e, 4, 3) float, m
        Corner coordinates, counter-clockwise about the intended normal.

    Returns
    -------
    R : (n_e, 3, 3) float
        Rows are e1, e2, e3 in global components: ``u_local = R @ u_global``.
    xy : (n_e, 4, 2) float, m
        Projected corner coordinates in (e1, e2) about the corner centroid.
    h : (n_e, 4) float, m
        Corner heights above the mean plane (``+h, -h, +h, -h``; zero for a flat quad, and
        set to zero when below ``1e-12`` of the diagonals' geometric mean).
    """
    xyz = np.asarray(xyz, float)
    if xyz.ndim != 3 or xyz.shape[1:] != (4, 3):
        raise ValueError(f"xyz must have shape (n_e, 4, 3), got {xyz.shape}")
    normal = np.cross(xyz[:, 2] - xyz[:, 0], xyz[:, 3] - xyz[:, 1])
    norm = np.linalg.norm(normal, axis=1)
    size = np.linalg.norm(xyz[:, 2] - xyz[:, 0], axis=1) * np.linalg.norm(
        xyz[:, 3] - xyz[:, 1], axis=1
    )
    if np.any(norm <= 1e-12 * size) or np.any(size == 0.0):
        raise ValueError(f"{np.count_nonzero(norm <= 1e-12 * size)} degenerate quadrilateral(s)")
    e3 = normal / norm[:, None]
    d = xyz[:, 1] - xyz[:, 0] + xyz[:, 2] - xyz[:, 3]
    e1 = d - np.sum(d * e3, axis=1)[:, None] * e3
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    R = np.stack([e1, np.cross(e3, e1), e3], axis=1)
    local = np.einsum("eij,eaj->eai", R, xyz - xyz.mean(axis=1, keepdims=True))
    h = local[:, :, 2]
    # Heights of round-off size (a flat quad in a tilted plane) are zero: offsets of 1e-12
    # of the diagonal change the element's energy by about 1e-24 of itself.
    h[np.abs(h).max(axis=1) <= 1e-12 * np.sqrt(size)] = 0.0
    return R, local[:, :, :2], h


def _jacobians(xy):
    """Jacobians ``J[a, b] = d x_b / d xi_a`` (n, 4, 2, 2) at the Gauss points, determinants."""
    J = _DN @ xy[:, None]  # (n, gauss, 2, 2)
    return J, J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]


def _plane_block(weight, nu, dA, dB):
    r"""``sum_g weight B_A^T D B_B`` for the isotropic plane-stress law ``D / C``.

    Used for membrane strains of (u, v) and, with (beta_x, beta_y), bending curvatures:
    :math:`D = C\,[[1, \nu, 0], [\nu, 1, 0], [0, 0, (1-\nu)/2]]` on
    ``(d_x a, d_y b, d_y a + d_x b)`` of a vector field (a, b).

    Parameters
    ----------
    weight : (n_e, 4) float
        ``C det J`` at the Gauss points.
    nu : (n_e,) float
    dA, dB : (n_e, 4, 2, na) and (n_e, 4, 2, nb) float
        Cartesian x- and y-derivatives of the two sets of functions at the Gauss points.

    Returns
    -------
    (n_e, 2 na, 2 nb) float
        Rows (a-components of A, then b-components), columns likewise for B.
    """
    na, nb = dA.shape[-1], dB.shape[-1]
    # All four products of derivatives at once: blocks (d_x d_x, d_x d_y; d_y d_x, d_y d_y).
    left = (weight[:, :, None, None] * dA).reshape(len(dA), 4, 2 * na)
    P = np.matmul(left.transpose(0, 2, 1), dB.reshape(len(dB), 4, 2 * nb))
    xx, xy = P[:, :na, :nb], P[:, :na, nb:]
    yx, yy = P[:, na:, :nb], P[:, na:, nb:]
    g = 0.5 * (1.0 - nu)[:, None, None]
    nu = nu[:, None, None]
    return np.block([[xx + g * yy, nu * xy + g * yx], [nu * yx + g * xy, yy + g * xx]])


def _tying(xy, a, b):
    """Covariant transverse shear strain at the midpoint of edge a -> b, on the bending set."""
    v = np.zeros((len(xy), 12))
    v[:, a], v[:, b] = -0.5, 0.5
    quarter = 0.25 * (xy[:, b] - xy[:, a])
    v[:, 4 + a] = v[:, 4 + b] = quarter[:, 0]
    v[:, 8 + a] = v[:, 8 + b] = quarter[:, 1]
    return v


def _warping_offsets(A, h):
    """``W.T @ A @ W`` for the rigid offsets ``u_flat = u - h ry``, ``v_flat = v + h rx``."""
    B = A.reshape(len(A), 4, 6, 4, 6).copy()
    hc = h[:, None, None, :]
    B[..., 4] -= hc * B[..., 0]  # columns: ry gets -h u
    B[..., 3] += hc * B[..., 1]  # columns: rx gets +h v
    hr = h[:, :, None, None]
    B[:, :, 4] -= hr * B[:, :, 0]
    B[:, :, 3] += hr * B[:, :, 1]
    return B.reshape(A.shape)


def shell_quad_matrices(xyz, section, drilling=1e-3):
    """Stiffness and consistent mass of 4-node flat shell quadrilaterals, in the global frame.

    Parameters
    ----------
    xyz : (n_e, 4, 3) float, m
        Corner coordinates in order around the element; the normal follows the right-hand
        rule on that order. A warped quad is projected onto its mean plane and joined to its
        corners by rigid offsets.
    section : fem.properties.ShellSection
        Scalars or one value per element.
    drilling : float
        Drilling penalty factor alpha >= 0 (dimensionless): stiffness
        ``alpha G t_m int (rz - omega)^2 dA`` with ``G = E / (2 (1 + nu))``, the same
        convention as :func:`fem.shell_triangle.shell_triangle_matrices` (see the module
        docstring). 0 leaves ``rz`` without stiffness (K then has a zero-energy drilling
        mode at every node of a flat region).

    Returns
    -------
    Ke : (n_e, 24, 24) float
        Stiffness, N/m on translations (N, N m on rotations).
    Me : (n_e, 24, 24) float
        Consistent mass, kg on translations (kg m^2 on rotations).

    Raises
    ------
    ValueError
        On a wrong shape, a degenerate (zero-area or crossed) or non-convex quad, or
        ``drilling < 0``.
    """
    if not drilling >= 0.0:
        raise ValueError(f"drilling must be >= 0, got {drilling}")
    R, xy, h = shell_quad_frames(xyz)
    n = len(xy)
    bad = np.any(_jacobians(xy)[1] <= 0.0, axis=1)
    if np.any(bad):
        raise ValueError(
            f"{np.count_nonzero(bad)} quadrilateral(s) not convex (det J <= 0), "
            f"first: element {np.argmax(bad)}"
        )
    s = section.broadcast(n)
    Ke, Me = np.empty((n, 24, 24)), np.empty((n, 24, 24))
    # Blocks of elements keep the temporaries small (in cache, no fresh pages to fault in).
    for start in range(0, n, _BLOCK):
        part = slice(start, start + _BLOCK)
        K, M = _local_matrices(xy[part], h[part], _section_part(s, part), drilling)
        Ke[part] = _to_global(K, R[part])
        # Unwarped, every 3 x 3 block of M is a multiple of the identity, which T.T M T keeps.
        Me[part] = _to_global(M, R[part]) if np.any(h[part] != 0.0) else M
    return Ke, Me


def _section_part(section, part):
    """The properties of a block of elements of a broadcast section."""
    return dataclasses.replace(
        section, **{f.name: getattr(section, f.name)[part] for f in dataclasses.fields(section)}
    )


def _to_global(A, R):
    """``T.T @ A @ T`` for a symmetric ``A`` (n, 24, 24), ``T`` block-diagonal of ``R``."""
    n = len(A)
    AT = (A.reshape(n, 192, 3) @ R).reshape(n, 24, 24)
    ATt = np.ascontiguousarray(AT.transpose(0, 2, 1))  # = T.T @ A.T = T.T @ A
    return (ATt.reshape(n, 192, 3) @ R).reshape(n, 24, 24)  # (T.T A T).T, symmetric


def _local_matrices(xy, h, s, drilling):
    """Stiffness and mass (n, 24, 24) in the local frame; see :func:`shell_quad_matrices`."""
    n = len(xy)
    E, nu = s.E, s.nu

    J, det = _jacobians(xy)
    inv = np.stack([J[..., 1, 1], -J[..., 0, 1], -J[..., 1, 0], J[..., 0, 0]], axis=-1)
    inv = inv.reshape(J.shape) / det[..., None, None]
    dN = inv @ _DN  # (n, gauss, x or y, corner)

    # Membrane, QM6: incompatible-mode strains with the centre Jacobian, scaled det J0 / det J.
    J0 = _DN_CENTRE @ xy
    det0 = J0[:, 0, 0] * J0[:, 1, 1] - J0[:, 0, 1] * J0[:, 1, 0]
    inv0 = np.stack([J0[:, 1, 1], -J0[:, 0, 1], -J0[:, 1, 0], J0[:, 0, 0]], axis=-1)
    inv0 = inv0.reshape(J0.shape) / det0[:, None, None]
    dP = (inv0[:, None] @ _DP) * (det0[:, None] / det)[..., None, None]
    w_m = E * s.membrane_thickness / (1.0 - nu**2)
    w_m = w_m[:, None] * det
    K_cc = _plane_block(w_m, nu, dN, dN)
    K_ca = _plane_block(w_m, nu, dN, dP)
    K_aa = _plane_block(w_m, nu, dP, dP)
    K_membrane = np.zeros((n, 12, 12))
    K_membrane[:, :8, :8] = K_cc - K_ca @ np.linalg.solve(K_aa, K_ca.transpose(0, 2, 1))
    # Drilling: b . d = rz - (d_x v - d_y u) / 2 at each Gauss point.
    b = np.concatenate([0.5 * dN[:, :, 1], -0.5 * dN[:, :, 0], np.broadcast_to(_N, (n, 4, 4))], 2)
    G = E / (2.0 * (1.0 + nu))
    gamma_d = drilling * G * s.membrane_thickness  # N/m, see the module docstring
    K_membrane += ((gamma_d[:, None] * det)[..., None] * b).transpose(0, 2, 1) @ b

    # Bending on (w, beta_x, beta_y): curvatures from the rotations, MITC4 transverse shear.
    K_bending = np.zeros((n, 12, 12))
    w_b = E * s.bending_thickness**3 / (12.0 * (1.0 - nu**2))
    K_bending[:, 4:, 4:] = _plane_block(w_b[:, None] * det, nu, dN, dN)
    tie_b, tie_d = _tying(xy, 0, 1), _tying(xy, 3, 2)  # gamma_xi at eta = -1, +1
    tie_c, tie_a = _tying(xy, 0, 3), _tying(xy, 1, 2)  # gamma_eta at xi = -1, +1
    eta, xi = _GAUSS_ETA[None, :, None], _GAUSS_XI[None, :, None]
    gamma_natural = np.stack(
        [
            0.5 * (1 - eta) * tie_b[:, None] + 0.5 * (1 + eta) * tie_d[:, None],
            0.5 * (1 - xi) * tie_c[:, None] + 0.5 * (1 + xi) * tie_a[:, None],
        ],
        axis=2,
    )
    B_shear = (inv @ gamma_natural).reshape(n, 8, 12)  # (gamma_xz, gamma_yz)
    w_s = (SHEAR_CORRECTION * G * s.shear_thickness)[:, None] * det
    K_bending += (np.repeat(w_s, 2, axis=1)[..., None] * B_shear).transpose(0, 2, 1) @ B_shear

    Ke = np.zeros((n, 24, 24))
    Ke[:, _MEMBRANE_DOFS[:, None], _MEMBRANE_DOFS] = K_membrane
    signs = _BENDING_SIGNS[:, None] * _BENDING_SIGNS
    Ke[:, _BENDING_DOFS[:, None], _BENDING_DOFS] = K_bending * signs

    # Consistent mass: the same bilinear integral for every component.
    NN = (det @ (_N[:, :, None] * _N[:, None, :]).reshape(4, 16)).reshape(n, 4, 4)
    inertia = np.stack([s.mass_per_area] * 3 + [s.rotary_inertia_per_area] * 3, axis=1)
    Me = NN[:, :, None, :, None] * (inertia[:, :, None] * np.eye(6))[:, None, :, None, :]
    Me = Me.reshape(n, 24, 24)

    if np.any(h != 0.0):
        Ke, Me = _warping_offsets(Ke, h), _warping_offsets(Me, h)
    return Ke, Me
