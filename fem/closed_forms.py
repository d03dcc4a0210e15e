r"""Closed-form references for uniform free-free beams (planar bending, no finite elements).

Euler-Bernoulli: roots of :math:`\cos\lambda\cosh\lambda = 1`, frequencies, mode shapes and
their derivatives (Blevins, *Formulas for Natural Frequency and Mode Shape*, 1979, table 8-1),
in the papers' normalisation (Wang et al. 2022 eq. (2), Khadanga and Lee eq. (3):
:math:`Y(0) = 2`, mean of :math:`Y^2` over the length 1, so the modal mass is the carbody mass) or
per unit modal mass, plus the rigid-body bounce and pitch shapes. The shapes are evaluated with
:math:`e^{\beta x - \lambda}` so nothing overflows or cancels up to :math:`\lambda \approx 700`.

Timoshenko beams: :mod:`fem.timoshenko_closed_forms`.

Validation (tests/test_closed_forms.py): roots equal the published 4.730040744862704, ... to
1e-12; the Khadanga and Lee body bends first at 8.5024 Hz.
"""

import numpy as np
from scipy.optimize import brentq

__all__ = [
    "free_free_roots",
    "euler_bernoulli_frequencies",
    "euler_bernoulli_mode_shapes",
    "euler_bernoulli_mode_slopes",
    "euler_bernoulli_mode_derivative",
    "normalisation_factor",
    "rigid_body_shapes",
    "EPS",
    "check_mode_count",
    "check_positive",
    "sech",
]

NORMALISATIONS = ("paper", "unit_modal_mass")
EPS = np.finfo(float).eps


def check_positive(name, value):
    """``value`` as a float; ValueError naming it unless it is > 0."""
    value = float(value)
    if not value > 0.0:
        raise ValueError(f"{name} must be positive, got {value!r}")
    return value


def check_mode_count(n):
    """``n`` as an int; ValueError unless it is an integer >= 1."""
    if int(n) != n or n < 1:
        raise ValueError(f"n (number of modes) must be an integer at least 1, got {n!r}")
    return int(n)


def sech(z):
    """1/cosh(z) for z >= 0 without overflow."""
    e = np.exp(-z)
    return 2.0 * e / (1.0 + e * e)


def free_free_roots(n):
    r"""First ``n`` positive roots of the free-free frequency equation.

    .. math:: \cos\lambda_k \cosh\lambda_k = 1, \qquad
              \text{solved as } \cos\lambda - 1/\cosh\lambda = 0,

    root ``k`` bracketed in :math:`[k\pi, (k+1)\pi]`; :math:`\lambda_k \to (2k+1)\pi/2`
    with an error of about :math:`2 e^{-\lambda_k}` (Blevins 1979, table 8-1).

    Parameters
    ----------
    n : int
        Number of roots (elastic modes), at least 1.

    Returns
    -------
    lam : (n,) float ndarray
        4.730040744862704, 7.853204624095838, 10.995607838001671, ...
    """
    n = check_mode_count(n)

    def f(lam):
        return np.cos(lam) - sech(lam)

    starts = np.pi * np.arange(1, n + 1)
    return np.array([brentq(f, a, a + np.pi, xtol=4 * EPS, rtol=4 * EPS) for a in starts])


def euler_bernoulli_frequencies(n, length, EI, mass_per_length):
    r"""Free-free Euler-Bernoulli bending frequencies.

    .. math:: \omega_k = \frac{\lambda_k^2}{L^2} \sqrt{\frac{EI}{m}}

    Parameters
    ----------
    n : int
        Number of elastic modes.
    length : float, m
    EI : float, N m^2
    mass_per_length : float, kg/m

    Returns
    -------
    omega : (n,) float ndarray, rad/s
    """
    length = check_positive("length", length)
    stiffness = check_positive("EI", EI) / check_positive("mass_per_length", mass_per_length)
    return free_free_roots(n) ** 2 / length**2 * np.sqrt(stiffness)


def normalisation_factor(from_, to, total_mass=None):
    r"""Factor ``f`` with ``shape_to = f * shape_from`` for the elastic modes (and the bounce).

    ``"paper"`` has mean :math:`Y^2` = 1 over the length; ``"unit_modal_mass"`` has
    :math:`\int m Y^2 dx = 1`, so the factor is :math:`1/\sqrt{mL}` or its inverse. (The paper's
    pitch shape :math:`x - L/2` is not mean-square one; see :func:`rigid_body_shapes`.)

    Parameters
    ----------
    from_, to : {"paper", "unit_modal_mass"}
    total_mass : float, kg, optional
        :math:`m L`; required when ``from_ != to``.

    Returns
    -------
    factor : float
    """
    for value in (from_, to):
        if value not in NORMALISATIONS:
            raise ValueError(f"unknown normalisation {value!r}; allowed: {NORMALISATIONS}")
    if from_ == to:
        return 1.0
    if total_mass is None:
        raise ValueError(f"normalisation {from_!r} -> {to!r} needs total_mass = m L (kg)")
    root = np.sqrt(check_positive("total_mass", total_mass))
    return 1.0 / root if to == "unit_modal_mass" else root


def _coordinates(x, length):
    length = check_positive("length", length)
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"x must be a 1-D array of positions, got shape {x.shape}")
    slack = 1e-12 * length
    if x.size and (x.min() < -slack or x.max() > length + slack):
        raise ValueError(f"x must lie in [0, length = {length}], got [{x.min()}, {x.max()}]")
    return np.clip(x, 0.0, length), length


def euler_bernoulli_mode_derivative(x, n, length, order=0, normalisation="paper", total_mass=None):
    r"""Evaluate the 0th to 3rd derivative of the free-free Euler-Bernoulli mode shapes.

    .. math:: Y_k(x) = \cosh\beta x + \cos\beta x - s_k(\sinh\beta x + \sin\beta x),
              \quad \beta = \lambda_k / L, \quad
              s_k = \frac{\cosh\lambda_k - \cos\lambda_k}{\sinh\lambda_k - \sin\lambda_k}

    (Wang et al. 2022 eq. (2) and Khadanga and Lee eq. (3), both with typos, see docs/papers.md).
    The hyperbolic part is :math:`\cosh u - s\sinh u = \tfrac{1-s}{2}e^{u} + \tfrac{1+s}{2}e^{-u}`
    with :math:`\tfrac{1-s}{2}e^{u} = e^{u-\lambda}(\cos\lambda - \sin\lambda - e^{-\lambda})
    / (1 - e^{-2\lambda} - 2e^{-\lambda}\sin\lambda)`, :math:`u = \beta x`.

    Parameters
    ----------
    x : (n_x,) array_like, m
        Positions in [0, L].
    n : int
        Number of elastic modes.
    length : float, m
    order : {0, 1, 2, 3}
        Derivative order; order ``k`` carries units 1/m^k (paper normalisation).
    normalisation : {"paper", "unit_modal_mass"}
    total_mass : float, kg, optional
        :math:`m L`, required for ``"unit_modal_mass"``.

    Returns
    -------
    dY : (n, n_x) float ndarray
    """
    if order not in (0, 1, 2, 3):
        raise ValueError(f"order must be 0, 1, 2 or 3, got {order!r}")
    factor = normalisation_factor("paper", normalisation, total_mass)
    x, length = _coordinates(x, length)
    lam = free_free_roots(n)[:, None]
    u = lam * x[None, :] / length
    e = np.exp(-lam)
    den = 1.0 - e * e - 2.0 * e * np.sin(lam)
    s = (1.0 + e * e - 2.0 * e * np.cos(lam)) / den
    grow = np.exp(u - lam) * (np.cos(lam) - np.sin(lam) - e) / den
    decay = np.exp(-u) * (1.0 + s) / 2.0
    hyperbolic = grow + decay if order % 2 == 0 else grow - decay
    trig = (np.cos(u) - s * np.sin(u), -np.sin(u) - s * np.cos(u))[order % 2]
    sign = -1.0 if order >= 2 else 1.0
    return factor * (lam / length) ** order * (hyperbolic + sign * trig)


def euler_bernoulli_mode_shapes(x, n, length, normalisation="paper", total_mass=None):
    r"""Free-free Euler-Bernoulli mode shapes :math:`Y_k(x)`, shape (n, n_x).

    Paper normalisation: :math:`Y(0) = 2`, :math:`|Y(L)| = 2`, :math:`\frac{1}{L}\int_0^L
    Y^2 dx = 1`; ``"unit_modal_mass"`` divides by :math:`\sqrt{mL}` (units 1/sqrt(kg)).
    See :func:`euler_bernoulli_mode_derivative` for the formula and parameters.
    """
    return euler_bernoulli_mode_derivative(x, n, length, 0, normalisation, total_mass)


def euler_bernoulli_mode_slopes(x, n, length, normalisation="paper", total_mass=None):
    """Slopes :math:`dY_k/dx` of the free-free mode shapes, shape (n, n_x), 1/m (paper).

    See :func:`euler_bernoulli_mode_derivative` for the formula and parameters.
    """
    return euler_bernoulli_mode_derivative(x, n, length, 1, normalisation, total_mass)


def rigid_body_shapes(x, length, normalisation="paper", total_mass=None):
    r"""Bounce and pitch shapes of a free beam, shape (2, n_x).

    Paper (Khadanga and Lee eq. (2)): :math:`Y_1 = 1`, :math:`Y_2 = x - L/2` (m). Unit modal mass:
    :math:`1/\sqrt{mL}` and :math:`(x - L/2)/\sqrt{m L^3/12}`.

    Parameters
    ----------
    x : (n_x,) array_like, m
    length : float, m
    normalisation : {"paper", "unit_modal_mass"}
    total_mass : float, kg, optional
        :math:`m L`, required for ``"unit_modal_mass"``.

    Returns
    -------
    R : (2, n_x) float ndarray
    """
    factor = normalisation_factor("paper", normalisation, total_mass)
    x, length = _coordinates(x, length)
    R = np.vstack([np.ones_like(x), x - length / 2])
    if normalisation == "unit_modal_mass":
        R[0] *= factor
        R[1] *= factor * np.sqrt(12.0) / length
    return R
