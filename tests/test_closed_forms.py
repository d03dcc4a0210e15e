"""Closed-form free-free beam references: the textbook checks they must pass."""

import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose

from fem.closed_forms import (
    euler_bernoulli_frequencies,
    euler_bernoulli_mode_derivative,
    euler_bernoulli_mode_shapes,
    euler_bernoulli_mode_slopes,
    free_free_roots,
    normalisation_factor,
    rigid_body_shapes,
)
from fem.timoshenko_closed_forms import (
    timoshenko_characteristic,
    timoshenko_frequencies,
    timoshenko_transfer_determinant,
)

EPS = np.finfo(float).eps

# Blevins, Formulas for Natural Frequency and Mode Shape (1979), table 8-1, free-free.
PUBLISHED_ROOTS = [
    4.730040744862704,
    7.853204624095838,
    10.995607838001671,
    14.137165491257464,
    17.278759657399480,
]

# Khadanga and Lee, Table II: the carbody as a uniform beam.
SEED_LENGTH = 24.5  # m
SEED_EI = 2.18e9  # N m^2
SEED_MASS = 26000.0  # kg
SEED_M = SEED_MASS / SEED_LENGTH  # kg/m


def gauss_rule(length, panels, order=12):
    """Composite Gauss-Legendre nodes and weights on [0, length]."""
    g, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(0.0, length, panels + 1)
    a, b = edges[:-1, None], edges[1:, None]
    return ((a + b) / 2 + (b - a) / 2 * g).ravel(), ((b - a) / 2 * w).ravel()


def steel_beam(slenderness, length=1.0):
    """Rectangular steel-like beam: E/G = 2.6, kappa = 5/6, L/r = slenderness."""
    E, rho, area = 210e9, 7850.0, 0.02
    r = length / slenderness
    EI, kGA = E * area * r**2, 5 / 6 * E / 2.6 * area
    return length, EI, kGA, rho * area, rho * area * r**2


# --- Euler-Bernoulli roots and frequencies ---------------------------------------------------


def test_roots_match_published_values():
    # The published values are printed to 16 digits; 1e-12 leaves room for their last digit.
    assert_allclose(free_free_roots(5), PUBLISHED_ROOTS, rtol=1e-12)


def test_roots_satisfy_scaled_frequency_equation():
    lam = free_free_roots(50)
    residual = np.abs(np.cos(lam) - 1 / np.cosh(lam))
    # |d/dl (cos l - 1/cosh l)| <= 1, so the residual is the root error: brentq's rtol = 4 eps
    # plus rounding of the argument of cos, together below 8 eps * lambda.
    assert np.all(residual <= 8 * EPS * lam), residual / (EPS * lam)


def test_roots_approach_odd_multiples_of_half_pi():
    lam = free_free_roots(200)
    k = np.arange(1, 201)
    gap = np.abs(lam - (2 * k + 1) * np.pi / 2)
    # cos(l) = 1/cosh(l) gives |gap| = 2 exp(-lambda) (1 + O(gap^2 + exp(-2 lambda))): relative
    # remainder below 1e-4 already for k = 1; for k <= 6 the gap (>= 2e-9) is still far above
    # the rounding of lambda (~4e-15), beyond that it is not.
    assert_allclose(gap[:6], 2 * np.exp(-lam[:6]), rtol=1e-4)
    # For k >= 20, 2 exp(-lambda) < 1e-27: only rounding of lambda (<= 1.4e-13) remains.
    assert gap[19:].max() < 1e-10
    assert np.all(np.diff(gap[:10]) < 0)


def test_two_hundred_roots_without_overflow():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lam = free_free_roots(200)
    assert np.all(np.isfinite(lam))
    # Spacing tends to pi; the gap to (2k+1) pi / 2 is already below 1e-10 here (see above).
    assert_allclose(np.diff(lam[20:]), np.pi, atol=1e-10)


def test_khadanga_first_bending_frequency_is_8_5024_hz():
    freq_hz = euler_bernoulli_frequencies(1, SEED_LENGTH, SEED_EI, SEED_M)[0] / (2 * np.pi)
    # 8.5024 Hz is quoted to 4 decimals (studies/config/defaults/khadanga_beam.yaml): half a unit in
    # the last place.
    assert abs(freq_hz - 8.5024) < 5e-5, freq_hz


def test_frequencies_scale_with_lambda_squared():
    omega = euler_bernoulli_frequencies(5, 2.0, 3.0, 5.0)
    # omega_k = lambda_k^2 / L^2 sqrt(EI/m) is a product of a few roundings.
    assert_allclose(omega, np.array(PUBLISHED_ROOTS) ** 2 / 4.0 * np.sqrt(0.6), rtol=1e-14)


# --- Euler-Bernoulli mode shapes ---------------------------------------------------------------


def test_paper_normalisation_has_mean_square_one_and_end_values_two():
    x, w = gauss_rule(SEED_LENGTH, 64)
    Y = euler_bernoulli_mode_shapes(x, 10, SEED_LENGTH)
    # 64 panels x 12 Gauss points integrate these smooth shapes to rounding (~1e-15).
    assert_allclose((Y**2) @ w / SEED_LENGTH, 1.0, rtol=1e-10)
    ends = euler_bernoulli_mode_shapes([0.0, SEED_LENGTH], 10, SEED_LENGTH)
    # Y(0) = 2 is a sum of three rounded O(1) terms: a few ulps at most.
    assert_allclose(ends[:, 0], 2.0, rtol=0, atol=4 * EPS)
    # |Y(L)| = 2 involves cos and sin of lambda, rounded to eps * lambda: 1e-13 covers it.
    assert_allclose(np.abs(ends[:, 1]), 2.0, rtol=0, atol=1e-13)
    assert_allclose(np.sign(ends[:, 1]), [1, -1] * 5)  # symmetric, antisymmetric, ...


def test_modes_orthogonal_to_each_other_and_to_rigid_body_shapes():
    x, w = gauss_rule(SEED_LENGTH, 64)
    shapes = np.vstack(
        [rigid_body_shapes(x, SEED_LENGTH), euler_bernoulli_mode_shapes(x, 10, SEED_LENGTH)]
    )
    gram = (shapes * w) @ shapes.T
    scale = np.sqrt(np.diag(gram))
    cosines = gram / np.outer(scale, scale)
    # Orthogonality is exact for the exact roots; quadrature and roots are good to ~1e-14.
    assert_allclose(cosines, np.eye(12), atol=1e-12)


@pytest.mark.parametrize("order", [2, 3])
def test_free_end_conditions(order):
    lam = free_free_roots(10)
    d = euler_bernoulli_mode_derivative([0.0, SEED_LENGTH], 10, SEED_LENGTH, order)
    scale = 2 * (lam / SEED_LENGTH) ** order  # size of the derivative inside the beam
    # Moment Y'' and shear Y''' vanish at free ends; at x = L that needs cos cosh = 1, so the
    # root error (4 eps relative) times the O(lambda) derivative remains: 100 eps lambda.
    assert np.all(np.abs(d) <= 100 * EPS * lam[:, None] * scale[:, None]), d / scale[:, None]


@pytest.mark.parametrize("order", [1, 2, 3])
def test_derivatives_match_central_differences(order):
    lam = free_free_roots(6)
    x = np.linspace(1.0, SEED_LENGTH - 1.0, 41)
    h = 1e-4  # m; beta h <= 3e-4, so the truncation error (beta h)^2 / 6 is below 2e-8
    lower = euler_bernoulli_mode_derivative(x - h, 6, SEED_LENGTH, order - 1)
    upper = euler_bernoulli_mode_derivative(x + h, 6, SEED_LENGTH, order - 1)
    exact = euler_bernoulli_mode_derivative(x, 6, SEED_LENGTH, order)
    scale = 2 * (lam[:, None] / SEED_LENGTH) ** order
    # Truncation 2e-8 plus rounding eps / (beta h) ~ 1e-12, relative to the derivative's size.
    assert_allclose((upper - lower) / (2 * h) / scale, exact / scale, atol=1e-7)


def test_stable_formula_equals_naive_formula_for_small_lambda():
    x = np.linspace(0.0, SEED_LENGTH, 201)
    lam = free_free_roots(6)[:, None]
    u = lam * x / SEED_LENGTH
    s = (np.cosh(lam) - np.cos(lam)) / (np.sinh(lam) - np.sin(lam))
    naive = np.cosh(u) + np.cos(u) - s * (np.sinh(u) + np.sin(u))
    # The naive form cancels terms of size cosh(lambda) (up to 1.6e7 here) to O(1): its error
    # is a few eps cosh(lambda); the stable form is good to a few eps.
    tolerance = 10 * EPS * np.cosh(lam)
    assert np.all(np.abs(euler_bernoulli_mode_shapes(x, 6, SEED_LENGTH) - naive) <= tolerance)


def test_high_modes_stay_finite_and_normalised():
    x, w = gauss_rule(SEED_LENGTH, 800)  # ~4 panels per half-wave of mode 195
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow, no invalid values
        Y = euler_bernoulli_mode_shapes(x, 195, SEED_LENGTH)[-5:]  # lambda ~ 602 ... 614
        dY = euler_bernoulli_mode_slopes(x, 195, SEED_LENGTH)[-5:]
        ends = euler_bernoulli_mode_shapes([0.0, SEED_LENGTH], 195, SEED_LENGTH)[-5:]
    assert np.all(np.isfinite(dY))
    # Same bounds as for the low modes: rounding only.
    assert_allclose((Y * w) @ Y.T / SEED_LENGTH, np.eye(5), atol=1e-10)
    assert_allclose(np.abs(ends), 2.0, atol=1e-12)


def test_unit_modal_mass_normalisation():
    x, w = gauss_rule(SEED_LENGTH, 64)
    paper = euler_bernoulli_mode_shapes(x, 4, SEED_LENGTH)
    unit = euler_bernoulli_mode_shapes(x, 4, SEED_LENGTH, "unit_modal_mass", total_mass=SEED_MASS)
    # Only a multiplication differs; the modal mass integral is good to quadrature rounding.
    assert_allclose(unit, paper / np.sqrt(SEED_MASS), rtol=1e-15)
    assert_allclose(SEED_M * (unit * w) @ unit.T, np.eye(4), atol=1e-12)
    R = rigid_body_shapes(x, SEED_LENGTH, "unit_modal_mass", total_mass=SEED_MASS)
    assert_allclose(SEED_M * (R * w) @ R.T, np.eye(2), atol=1e-12)
    slopes = euler_bernoulli_mode_slopes(x, 4, SEED_LENGTH, "unit_modal_mass", total_mass=SEED_MASS)
    assert_allclose(
        slopes, euler_bernoulli_mode_slopes(x, 4, SEED_LENGTH) / np.sqrt(SEED_MASS), rtol=1e-15
    )


def test_paper_rigid_body_shapes_are_bounce_and_pitch():
    x = np.linspace(0.0, SEED_LENGTH, 5)
    x_before = x.copy()
    assert_allclose(rigid_body_shapes(x, SEED_LENGTH), [np.ones(5), x - SEED_LENGTH / 2])
    assert_allclose(x, x_before)  # input unchanged


def test_normalisation_factor_round_trip():
    to_unit = normalisation_factor("paper", "unit_modal_mass", SEED_MASS)
    assert to_unit == pytest.approx(1 / np.sqrt(SEED_MASS), rel=1e-15)
    assert to_unit * normalisation_factor("unit_modal_mass", "paper", SEED_MASS) == pytest.approx(
        1.0
    )
    assert normalisation_factor("paper", "paper") == 1.0


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (
            lambda: euler_bernoulli_mode_shapes([0.0], 2, 1.0, "mass"),
            "unknown normalisation 'mass'",
        ),
        (lambda: euler_bernoulli_mode_shapes([0.0], 2, 1.0, "unit_modal_mass"), "total_mass"),
        (lambda: rigid_body_shapes([0.0], 1.0, "unit_modal_mass"), "total_mass"),
        (lambda: normalisation_factor("paper", "unit_modal_mass", -1.0), "total_mass"),
        (lambda: euler_bernoulli_mode_shapes([0.0, 1.5], 2, 1.0), r"x must lie in \[0, length"),
        (lambda: euler_bernoulli_mode_derivative([0.0], 2, 1.0, order=4), "order"),
        (lambda: free_free_roots(0), "at least 1"),
        (lambda: euler_bernoulli_frequencies(2, 1.0, -1.0, 1.0), "EI must be positive"),
        (lambda: timoshenko_frequencies(2, *steel_beam(10), method="fem"), "unknown method"),
        (lambda: timoshenko_frequencies(2, 1.0, 1.0, 1.0, 1.0, -1.0), "rotary_inertia"),
    ],
)
def test_errors_name_the_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --- Timoshenko ------------------------------------------------------------------------------


def test_timoshenko_analytic_and_transfer_agree_on_stocky_beam():
    beam = steel_beam(10)
    analytic = timoshenko_frequencies(12, *beam)
    transfer = timoshenko_frequencies(12, *beam, method="transfer")
    cutoff = np.sqrt(beam[2] / beam[4])
    assert 0 < np.sum(analytic < cutoff) < 12  # both regimes are exercised
    # Two independent root functions, both good to ~1e-15 here (measured 4e-16).
    assert_allclose(analytic, transfer, rtol=1e-9)


def test_timoshenko_roots_zero_the_full_free_free_determinants():
    beam = steel_beam(10)
    omega = timoshenko_frequencies(12, *beam)  # found from the symmetric/antisymmetric factors
    full = timoshenko_characteristic(omega, *beam)
    # The scaled full analytic determinant is O(1) (up to ~7 on this beam): rounding-level at
    # the roots.
    assert np.abs(full).max() < 1e-12
    # Both full-length determinants, analytic and det e^{AL}[2:4, 0:2], change sign across each
    # (simple) root: the factorisation and the half-beam transfer lose no root.
    for det in (timoshenko_characteristic, timoshenko_transfer_determinant):
        assert np.all(det(omega * (1 - 1e-9), *beam) * det(omega * (1 + 1e-9), *beam) < 0)


def test_timoshenko_close_symmetric_antisymmetric_pair_is_resolved():
    beam = steel_beam(50)
    analytic = timoshenko_frequencies(30, *beam)
    transfer = timoshenko_frequencies(30, *beam, method="transfer")
    # Modes 29 and 30 (antisymmetric, symmetric; above the cut-off) lie 7e-5 apart,
    # far inside one scan cell; both methods must still find both.
    assert (analytic[29] - analytic[28]) / analytic[29] < 1e-4
    # Below the cut-off e^{alpha L / 2} reaches ~1e11 here and costs the transfer method
    # digits (measured 2.5e-14): 1e-9 as on the stocky beam.
    assert_allclose(analytic, transfer, rtol=1e-9)


@pytest.mark.parametrize("method", ["analytic", "transfer"])
def test_timoshenko_tends_to_euler_bernoulli(method):
    eps = 1e-10  # EI / (kGA L^2) = rhoI / (rhoA L^2)
    shear, rotary = SEED_EI / (eps * SEED_LENGTH**2), eps * SEED_M * SEED_LENGTH**2
    omega = timoshenko_frequencies(5, SEED_LENGTH, SEED_EI, shear, SEED_M, rotary, method=method)
    euler = euler_bernoulli_frequencies(5, SEED_LENGTH, SEED_EI, SEED_M)
    # The first-order shift is c_k eps with c_k = 31, 77, 143, 228, 333 (k = 1..5, see the
    # Rayleigh test below): at most 3.4e-8, well inside 1e-6.
    assert_allclose(omega, euler, rtol=1e-6)
    assert np.all(omega < euler)


def test_timoshenko_first_order_rayleigh_correction():
    # Rayleigh's principle with w = Y, psi = Y' - EI Y''' / kGA (free ends: Y'' = 0) gives
    # omega_T^2 / omega_EB^2 = 1 - (EI/kGA) int Y'''^2 / int Y''^2 - (rhoI/rhoA) int Y'^2 / int Y^2
    # + O(eps^2) with eps = (r/L)^2: the residual must fall with observed order 2 in eps.
    x, w = gauss_rule(SEED_LENGTH, 64)
    norms = [
        (d * d) @ w
        for d in (euler_bernoulli_mode_derivative(x, 5, SEED_LENGTH, o) for o in range(4))
    ]
    slenderness = np.array([400.0, 200.0, 100.0])
    residuals = []
    for s in slenderness:
        L, EI, kGA, rhoA, rhoI = steel_beam(s, SEED_LENGTH)
        ratio = timoshenko_frequencies(5, L, EI, kGA, rhoA, rhoI) / euler_bernoulli_frequencies(
            5, L, EI, rhoA
        )
        predicted = np.sqrt(1 - EI / kGA * norms[3] / norms[2] - rhoI / rhoA * norms[1] / norms[0])
        residuals.append(np.abs(ratio - predicted))
    residuals = np.array(residuals)
    for k in range(5):
        rate = np.polyfit(np.log(1 / slenderness**2), np.log(residuals[:, k]), 1)[0]
        assert abs(rate - 2) < 0.1, f"mode {k + 1}: observed order {rate:.3f}"
    # At L/r = 400 the first mode's correction (2.7e-4) is predicted to 2e-7.
    assert residuals[0, 0] < 1e-6


def test_timoshenko_below_euler_bernoulli_and_ratio_decreasing():
    beam = steel_beam(10)
    ratio = timoshenko_frequencies(12, *beam) / euler_bernoulli_frequencies(
        12, beam[0], beam[1], beam[3]
    )
    # Shear flexibility and rotary inertia lower every frequency (Rayleigh), more so for
    # shorter wavelengths.
    assert np.all(ratio < 1)
    assert np.all(np.diff(ratio) < 0), ratio


def test_shear_beam_without_rotary_inertia():
    L, EI, kGA, rhoA, _ = steel_beam(10)
    analytic = timoshenko_frequencies(8, L, EI, kGA, rhoA, 0.0)
    transfer = timoshenko_frequencies(8, L, EI, kGA, rhoA, 0.0, method="transfer")
    # No cut-off without rotary inertia; same agreement bound as the full Timoshenko beam.
    assert_allclose(analytic, transfer, rtol=1e-9)
    assert np.all(analytic > timoshenko_frequencies(8, *steel_beam(10)))
