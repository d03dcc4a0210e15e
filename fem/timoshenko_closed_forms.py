r"""Closed-form free-free frequencies of a uniform Timoshenko beam (planar bending).

From the analytic characteristic equation (Huang 1961; Traill-Nash & Collar 1953,
:func:`timoshenko_characteristic`), below and above the cut-off
:math:`\omega_c = \sqrt{\kappa G A / \rho I}`, and, as an independent check, from the
transfer matrix :math:`e^{A L}` (:func:`timoshenko_transfer_determinant`).

Validation (tests/test_closed_forms.py): the two methods agree to 1e-9 on a stocky beam
(L/r = 10) and tend to Euler-Bernoulli (fem.closed_forms) as the shear flexibility and rotary
inertia vanish.
"""

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq, minimize_scalar

from .closed_forms import EPS, check_mode_count, check_positive, euler_bernoulli_frequencies, sech

__all__ = ["timoshenko_characteristic", "timoshenko_frequencies",
           "timoshenko_transfer_determinant"]

def _timoshenko_waves(omega, EI, kGA, rhoA, rhoI):
    r"""Wavenumbers of the Timoshenko beam at ``omega`` (rad/s), all (n_w,) arrays.

    Returns ``p1`` (1/m^2: :math:`\alpha^2 > 0` below the cut-off, :math:`-\alpha'^2` above),
    ``beta`` (1/m) and ``c = beta (beta^2 - sigma) / (p1 + sigma)`` (1/m), where
    :math:`\sigma = \rho A \omega^2 / \kappa G A`. The roots :math:`q = p + \sigma` of
    :math:`EI\,\kappa GA\, q^2 + \omega^2(\rho I \kappa GA - EI \rho A) q - \rho A
    \omega^2 \kappa GA = 0` (the dispersion relation shifted by :math:`\sigma`) are
    computed without cancellation.
    """
    w2 = np.asarray(omega, dtype=float) ** 2
    a = EI * kGA
    b = w2 * (rhoI * kGA - EI * rhoA)
    c0 = rhoA * w2 * kGA
    root = np.sqrt(b * b + 4.0 * a * c0)
    q_pos = np.where(b < 0, (root - b) / (2.0 * a), 2.0 * c0 / (b + root))
    q_neg = -c0 / (a * q_pos)
    sigma = rhoA * w2 / kGA
    beta = np.sqrt(sigma - q_neg)
    return q_pos - sigma, beta, beta * (-q_neg) / q_pos


def _even_odd(p1, z):
    """``(cosh(az), sinh(az)/(az))`` with a = sqrt(p1), divided by ``cosh(az)``, and that divisor.

    Returns ``(1, tanh(az)/(az), 1/cosh(az))`` for ``p1 > 0`` and ``(cos, sinc, 1)`` for
    ``p1 <= 0`` (above the cut-off), continuous across ``p1 = 0``.
    """
    a = np.sqrt(np.abs(p1)) * z
    safe = np.where(a > 0, a, 1.0)
    C = np.where(p1 > 0, 1.0, np.cos(a))
    S = np.where(p1 > 0, np.where(a > 0, np.tanh(a) / safe, 1.0), np.sinc(a / np.pi))
    return C, S, np.where(p1 > 0, sech(a), 1.0)


def timoshenko_characteristic(omega, length, EI, kGA, rhoA, rhoI, symmetry=None):
    r"""Free-free characteristic function, scaled by the positive cosh factor, (n_w,).

    ``symmetry=None``: the full determinant (derived from the general solution; cf. Huang 1961)

    .. math:: F = 2(1 - C_L\cos\beta L) + L S_L \left(c - \frac{p_1}{c}\right)\sin\beta L,

    :math:`C_z = \cosh\alpha z`, :math:`S_z = \sinh(\alpha z)/(\alpha z)` (their ``cos``
    and ``sinc`` continuation above the cut-off). It factors as :math:`F = -4\Phi_s\Phi_a`,
    with :math:`h = L/2`, into the symmetric and antisymmetric mode conditions

    .. math:: \Phi_s = C_h\sin\beta h + c\,h\,S_h\cos\beta h, \qquad
              \Phi_a = \frac{p_1}{c} h S_h\cos\beta h - C_h\sin\beta h.
    """
    p1, beta, c = _timoshenko_waves(omega, EI, kGA, rhoA, rhoI)
    if symmetry is None:
        C, S, scale = _even_odd(p1, length)
        b = beta * length
        return 2.0 * (scale - C * np.cos(b)) + length * S * (c - p1 / c) * np.sin(b)
    C, S, _ = _even_odd(p1, length / 2)
    b = beta * length / 2
    if symmetry == "symmetric":
        return C * np.sin(b) + c * length / 2 * S * np.cos(b)
    return p1 / c * length / 2 * S * np.cos(b) - C * np.sin(b)


def timoshenko_transfer_determinant(omega, length, EI, kGA, rhoA, rhoI, symmetry=None):
    r"""Free-free determinant from the transfer matrix :math:`T = e^{A x}`, (n_w,).

    :math:`y = [w, \psi, M = EI\psi', V = \kappa GA(w' - \psi)]`, :math:`y' = A y`,

    .. math:: A = \begin{bmatrix} 0 & 1 & 0 & 1/\kappa GA \\ 0 & 0 & 1/EI & 0 \\
              0 & -\rho I\omega^2 & 0 & -1 \\ -\rho A\omega^2 & 0 & 0 & 0 \end{bmatrix}.

    ``symmetry=None``: :math:`\det T(L)_{[2:4, 0:2]}` (M = V = 0 at both ends). Symmetric
    modes start at midspan from :math:`y = [w, 0, M, 0]`, antisymmetric ones from
    :math:`[0, \psi, 0, V]`, so :math:`\det T(L/2)_{[2:4], [0, 2]}` or
    :math:`{}_{[2:4], [1, 3]}` vanishes. Built in :math:`[w/L, \psi, ML/EI, VL^2/EI]`, which
    only multiplies the determinant by a positive constant. Accurate while :math:`e^{\alpha L}`
    is moderate: it is the independent check, not the reference.
    """
    w2 = np.atleast_1d(np.asarray(omega, dtype=float)) ** 2
    A = np.zeros((w2.size, 4, 4))
    A[:, 0, 1] = A[:, 1, 2] = 1.0
    A[:, 0, 3] = EI / (kGA * length**2)
    A[:, 2, 3] = -1.0
    A[:, 2, 1] = -rhoI * w2 * length**2 / EI
    A[:, 3, 0] = -rhoA * w2 * length**4 / EI
    i, j = {None: (0, 1), "symmetric": (0, 2), "antisymmetric": (1, 3)}[symmetry]
    T = expm(A if symmetry is None else A / 2)
    return T[:, 2, i] * T[:, 3, j] - T[:, 2, j] * T[:, 3, i]


def _branch_omega(k, EI, kGA, rhoA, rhoI, upper):
    """Frequency (rad/s) of the lower or upper dispersion branch at wavenumber ``k`` (1/m)."""
    k2, plus, minus = k * k, EI * rhoA + rhoI * kGA, EI * rhoA - rhoI * kGA
    b = k2 * plus + rhoA * kGA
    root = np.sqrt((k2 * minus) ** 2 + 2 * k2 * rhoA * kGA * plus + (rhoA * kGA) ** 2)
    if upper:
        return np.sqrt((b + root) / (2 * rhoA * rhoI))
    return np.sqrt(2 * EI * kGA * k2 * k2 / (b + root))


def _scan_roots(func, grid, f):
    """Roots of the vectorised ``func`` between the points of the increasing ``grid``.

    ``f`` holds ``func(grid)``. brentq on each sign change, and on both sides of any dip of
    ``|f|`` that a bounded minimisation finds to cross zero (two close roots in one cell).
    """

    def scalar(w, sign=1.0):
        return sign * func(np.array([w]))[0]

    cells = [(grid[i], grid[i + 1]) for i in np.flatnonzero((f[:-1] >= 0) != (f[1:] >= 0))]
    a = np.abs(f)
    for i in np.flatnonzero((a[1:-1] < a[:-2]) & (a[1:-1] < a[2:])) + 1:
        if (f[i - 1] >= 0) == (f[i] >= 0) == (f[i + 1] >= 0):
            lo, hi, opts = grid[i - 1], grid[i + 1], {"xatol": 1e-13 * grid[i + 1]}
            best = minimize_scalar(scalar, bounds=(lo, hi), args=(np.sign(f[i]),), options=opts)
            if best.fun < 0:
                cells += [(lo, best.x), (best.x, hi)]
    return [brentq(scalar, lo, hi, xtol=1e-15 * hi, rtol=4 * EPS) for lo, hi in cells]


def _phase_grid(omega_max, args, per_pi):
    """Frequencies (rad/s) at which beta L, and above the cut-off alpha' L, step by pi/per_pi."""
    length, material = args[0], args[1:]
    p1_max, beta_max, _ = _timoshenko_waves(omega_max, *material)
    step = np.pi / per_pi / length
    grid = [_branch_omega(step * np.arange(1, np.ceil(beta_max / step) + 2), *material, False)]
    if args[4] > 0 and p1_max < 0:
        k = step * np.arange(0, np.ceil(np.sqrt(-p1_max) / step) + 2)
        grid.append(_branch_omega(k, *material, True))
    grid = np.unique(np.concatenate(grid + [[omega_max]]))
    return grid[grid <= omega_max]


def timoshenko_frequencies(
    n, length, EI, shear_stiffness, mass_per_length, rotary_inertia, method="analytic"
):
    r"""First ``n`` elastic free-free frequencies of a uniform planar Timoshenko beam.

    .. math:: EI\psi'' + \kappa GA(w' - \psi) + \rho I\omega^2\psi = 0, \qquad
              \kappa GA(w'' - \psi') + \rho A\omega^2 w = 0,

    :math:`EI\psi' = \kappa GA(w' - \psi) = 0` at both ends; the two rigid-body zeros are
    excluded. Symmetric and antisymmetric modes are found separately (so the two families may
    have arbitrarily close roots): ``"analytic"`` from the factors of the characteristic
    equation, ``"transfer"`` from half-beam transfer matrices :math:`e^{AL/2}`. The scan grid
    steps :math:`\beta L` and, above :math:`\omega_c = \sqrt{\kappa GA/\rho I}`,
    :math:`\alpha' L` by at most :math:`\pi/16`, a fraction of the root spacing, and stops
    once ``n`` sign changes lie behind it, at the latest at the n-th Euler-Bernoulli
    frequency: by Rayleigh's principle at least ``n`` Timoshenko roots lie below it, so finding
    fewer means a miss, and the grid is refined (error if that does not help).

    Parameters
    ----------
    n : int
        Number of elastic modes.
    length : float, m
    EI : float, N m^2
    shear_stiffness : float, N
        :math:`\kappa G A`.
    mass_per_length : float, kg/m
        :math:`\rho A`.
    rotary_inertia : float, kg m
        :math:`\rho I`, mass moment of inertia per unit length; 0 gives a shear beam.
    method : {"analytic", "transfer"}

    Returns
    -------
    omega : (n,) float ndarray, rad/s
    """
    n = check_mode_count(n)
    names = ("length", "EI", "shear_stiffness", "mass_per_length")
    values = (length, EI, shear_stiffness, mass_per_length)
    args = (*map(check_positive, names, values), float(rotary_inertia))
    if not args[4] >= 0.0:
        raise ValueError(f"rotary_inertia must be >= 0, got {rotary_inertia!r}")
    if method not in ("analytic", "transfer"):
        raise ValueError(f"unknown method {method!r}; allowed: ('analytic', 'transfer')")
    det = timoshenko_characteristic if method == "analytic" else timoshenko_transfer_determinant
    funcs = [lambda w, s=s: det(w, *args, symmetry=s) for s in ("symmetric", "antisymmetric")]
    omega_max = euler_bernoulli_frequencies(n, length, EI, mass_per_length)[-1] * (1 + 1e-6)
    for per_pi in (16, 64, 256):
        grid = _phase_grid(omega_max, args, per_pi)
        f, end = [np.empty(0), np.empty(0)], 0
        while end < grid.size:  # extend the scan by chunks until n sign changes lie behind it
            chunk = grid[max(end - 1, 0) : end + 1024]
            f = [np.concatenate([fj[:-1], func(chunk)]) for fj, func in zip(f, funcs, strict=True)]
            end = min(end + 1024, grid.size)
            if sum(np.count_nonzero((fj[:-1] >= 0) != (fj[1:] >= 0)) for fj in f) >= n:
                break
        roots = np.sort(
            [r for fj, g in zip(f, funcs, strict=True) for r in _scan_roots(g, grid[:end], fj)]
        )
        if roots.size >= n:
            return roots[:n]
    raise RuntimeError(f"found {roots.size} < {n} Timoshenko roots below omega = {omega_max}")
