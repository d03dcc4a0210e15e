"""Power of a device force: coupling.semi_active.gaussian_power_statistics and
coupling.pseudo_excitation.output_covariance, on Wang et al. 2022's vehicle (tests/vehicles.py)
with its SAIB device at 350 km/h on the low-level German track (as tests/test_realisation.py).

Checks:

- Sheppard's formulas at their closed limits rho = -1, 0, +1; against the defining integrals
  over the conditional normal (quadrature); against a seeded bivariate normal sample;
- output_covariance: its diagonal is the PEM mean square; its off-diagonal is the polarisation
  identity E[y_i y_j] = (E[(y_i + y_j)^2] - E[y_i^2] - E[y_j^2]) / 2 of PEM mean squares; a
  damper F = -c v_rel has E[F v_rel] = -c E[v_rel^2] exactly (it only dissipates);
- the mean power, the injection share and the mean absolute power of the LQR demand by PEM
  against the time-domain loop on seeded Gaussian tracks, within 4 batch-means standard errors.

Sign convention (coupling/semi_active.py): F on the carbody in +z, v_rel = v_carbody - v_other,
the device injects power when F v_rel > 0.
"""

import dataclasses
import functools

import numpy as np
import pytest
import scipy.integrate
import scipy.stats
from numpy.testing import assert_allclose
from vehicles import saib_loop

from coupling.checks import ControlError
from coupling.pseudo_excitation import output_covariance, pseudo_excitation_psd
from coupling.semi_active import gaussian_power_statistics
from coupling.simulate import simulate, wheelset_inputs
from coupling.spectral import line_widths
from coupling.state_space import with_state_feedback
from coupling.track import german_spectrum
from coupling.track_realisation import track_realisation

SPEED = 350 / 3.6
SPECTRUM = german_spectrum("low")
DT = 2e-3
SETTLE = 15.0  # s: ln(1e3) / 0.45 1/s, the slowest decay of the open and closed loop
STROKE_RATE, FORCE = 2, 3  # outputs of the closed loop: acceleration, stroke, rate, force


def saib():
    """Wang et al. 2022's SAIB loop at 350 km/h (tests/vehicles.py)."""
    return saib_loop()


def _delays():
    v = saib()[0]
    return (v.wheelset_x - v.wheelset_x[0]) / SPEED


def _grid(closed, refine=1):
    """Midpoint grid from 0 to the Nyquist frequency of DT, spacing a quarter of the loop's
    slowest decay rate (coupling.realisation builds its PEM grid so): the time series has
    power at every frequency up to Nyquist, so the PEM band must cover all of it."""
    decay = -np.linalg.eigvals(closed.A).real.max()
    d_omega = decay / 4.0 / refine
    omega = (np.arange(int(np.ceil(np.pi / DT / d_omega))) + 0.5) * d_omega
    return omega, SPECTRUM.temporal_psd(omega, SPEED)


def _sheppard_by_quadrature(rho, sF, sv):
    """Share of F v > 0 and E|F v| of a bivariate normal pair as the defining integrals.

    Given v = sv z, F is normal with mean mu = rho sF z and deviation s = sF sqrt(1 - rho^2):
    P(F v > 0 | z) = Phi(sign(z) mu / s), E|F| = s sqrt(2/pi) exp(-mu^2 / 2 s^2) + mu (1 -
    2 Phi(-mu / s)) (the folded normal); both integrated over z by adaptive quadrature.
    """
    s = sF * np.sqrt(1.0 - rho**2)
    phi, Phi = scipy.stats.norm.pdf, scipy.stats.norm.cdf

    def share(z):
        return phi(z) * Phi(np.sign(z) * rho * sF * z / s)

    def absolute(z):
        mu = rho * sF * z
        folded = s * np.sqrt(2 / np.pi) * np.exp(-(mu**2) / (2 * s**2)) + mu * (
            1 - 2 * Phi(-mu / s))
        return phi(z) * sv * abs(z) * folded

    def integral(f):
        return sum(scipy.integrate.quad(f, a, b, epsabs=1e-13, epsrel=1e-12)[0]
                   for a, b in ((-np.inf, 0.0), (0.0, np.inf)))

    return integral(share), integral(absolute)


def test_sheppard_at_its_closed_limits():
    sF, sv = 1000.0, 0.03  # N, m/s: the size of the SAIB force and stroke rate
    # rho = -1: F = -c v, a damper: never injects, |F v| = c v^2 has mean sF sv
    share, absolute = gaussian_power_statistics(-sF * sv, sF, sv)
    assert_allclose([share, absolute / (sF * sv)], [0.0, 1.0], rtol=0, atol=1e-12)
    # rho = 0: F, v independent: each sign half the time; E|F v| = E|F| E|v|, the product of
    # the half-normal means sF sqrt(2 / pi) and sv sqrt(2 / pi)
    share, absolute = gaussian_power_statistics(0.0, sF, sv)
    assert_allclose([share, absolute / (sF * sv)], [0.5, 2 / np.pi], rtol=0, atol=1e-12)
    # rho = +1: F = +c v, an "anti-damper": always injects, E|F v| = sF sv again
    share, absolute = gaussian_power_statistics(sF * sv, sF, sv)
    assert_allclose([share, absolute / (sF * sv)], [1.0, 1.0], rtol=0, atol=1e-12)


@pytest.mark.parametrize("rho", [-0.7, 0.084, 0.3, 0.95])
def test_sheppard_equals_its_defining_integrals(rho):
    sF, sv = 1000.0, 0.03
    share, absolute = gaussian_power_statistics(rho * sF * sv, sF, sv)
    ref_share, ref_absolute = _sheppard_by_quadrature(rho, sF, sv)
    # quadrature to ~1e-12 of smooth, exponentially decaying integrands: 1e-9 is generous
    assert_allclose(share, ref_share, rtol=1e-9)
    assert_allclose(absolute, ref_absolute, rtol=1e-9)


@pytest.mark.parametrize(("rho", "seed"), [(0.3, 1), (-0.7, 2)])
def test_sheppard_against_a_bivariate_normal_sample(rho, seed):
    sF, sv, n = 1000.0, 0.03, 400_000
    z = np.random.default_rng(seed).standard_normal((2, n))
    F, v = sF * z[0], sv * (rho * z[0] + np.sqrt(1 - rho**2) * z[1])
    share, absolute = gaussian_power_statistics(rho * sF * sv, sF, sv)
    # independent pairs: the share is a binomial proportion, SE sqrt(p (1 - p) / n), and
    # E|F v| a sample mean, SE std / sqrt(n), both from the sample (measured 7e-4 and 2e-3
    # of E|F v|); a false failure of 4 of them has probability 6e-5 per comparison
    p = np.mean(F * v > 0.0)
    assert abs(p - share) < 4 * np.sqrt(p * (1 - p) / n), (p, share)
    a = np.abs(F * v)
    assert abs(a.mean() - absolute) < 4 * a.std(ddof=1) / np.sqrt(n), (a.mean(), absolute)


def test_sheppard_rejects_a_zero_or_undefined_scale():
    for force_rms, velocity_rms in ((0.0, 0.03), (np.nan, 0.03), (1000.0, np.nan),
                                    (1000.0, np.inf), (-1.0, -1.0)):
        with pytest.raises(ControlError, match="_rms must be > 0 and finite"):
            gaussian_power_statistics(1.0, force_rms, velocity_rms)
    # Cauchy-Schwarz: |E[F v]| <= sigma_F sigma_v; nan is no covariance either
    for mean_power in (10.0, -10.0, np.nan):
        with pytest.raises(ControlError, match="not a covariance of these RMS values"):
            gaussian_power_statistics(mean_power, 1.0, 1.0)


def test_output_covariance_is_the_pem_mean_square_and_cross_spectrum():
    _, system, gain, _ = saib()
    closed = with_state_feedback(system, gain)
    omega, track = _grid(closed)
    cov = output_covariance(closed, omega, track, _delays())
    S = pseudo_excitation_psd(closed, omega, track, _delays())
    ms = np.sum(line_widths(omega)[:, None] * S, axis=0)
    # the same sums in another order: rounding only, 1e-12
    assert_allclose(np.diag(cov), ms, rtol=1e-12)
    sigma = np.sqrt(ms)
    assert_allclose(cov / np.outer(sigma, sigma), (cov / np.outer(sigma, sigma)).T, rtol=0,
                    atol=1e-12)
    assert_allclose(output_covariance(closed, omega, track, _delays(), rows=[3, 2]),
                    cov[np.ix_([3, 2], [3, 2])], rtol=1e-12)
    # polarisation: the output y_i / s_i + y_j / s_j of the same loop has the PEM mean square
    # 2 + 2 rho_ij; rho_ij from it, to rounding of numbers of order 1
    for i, j in ((STROKE_RATE, FORCE), (0, FORCE), (0, 1)):
        rows = {k: getattr(closed, k)[i] / sigma[i] + getattr(closed, k)[j] / sigma[j]
                for k in ("C", "D_track", "D_rate", "D_control")}
        pair = dataclasses.replace(closed, **{k: r[None] for k, r in rows.items()},
                                   outputs=("sum",))
        S_pair = pseudo_excitation_psd(pair, omega, track, _delays())[:, 0]
        rho = (np.sum(line_widths(omega) * S_pair) - 2.0) / 2.0
        assert_allclose(cov[i, j] / (sigma[i] * sigma[j]), rho, rtol=0, atol=1e-12)
    # a stationary process is uncorrelated with its derivative, E[x x'] = d/dt E[x^2] / 2 = 0:
    # the stroke and its rate (H_rate = j omega H_stroke, so Re(H_s H_rate^*) = 0 per line)
    assert abs(cov[1, 2] / (sigma[1] * sigma[2])) < 1e-12


def test_a_damper_force_only_dissipates():
    _, system, _, V = saib()
    c = 5000.0  # N s/m
    closed = with_state_feedback(system, c * V)  # F = -c v_rel, appended as output 3
    omega, track = _grid(closed)
    cov = output_covariance(closed, omega, track, _delays(), rows=[STROKE_RATE, FORCE])
    # H_F = -c H_v at every line, so E[F v] = -c E[v^2] and E[F^2] = c^2 E[v^2] (exact up to
    # rounding of the product by c)
    assert_allclose(cov[0, 1], -c * cov[0, 0], rtol=1e-12)
    assert_allclose(cov[1, 1], c**2 * cov[0, 0], rtol=1e-12)
    assert cov[0, 1] < 0.0  # a damper takes power out, on average and ...
    share, absolute = gaussian_power_statistics(cov[0, 1], *np.sqrt(np.diag(cov))[::-1])
    # ... at every instant: rho = -1 up to rounding eps ~ 1e-16, and the share 1/2 + asin(rho)
    # / pi has slope 1/sqrt(1 - rho^2) there: sqrt(2 eps) / pi ~ 1e-8
    assert share < 1e-7
    assert_allclose(absolute, -cov[0, 1], rtol=1e-12)  # |F v| = c v^2, E|F v| = -E[F v]


@functools.lru_cache
def _lqr_power_samples(seeds=(11, 12, 13, 14), length=48_000.0, batches=10):
    """Batch means of F v, [F v > 0] and |F v| of the linear LQR loop on seeded tracks."""
    v, system, gain, _ = saib()
    closed = with_state_feedback(system, gain)
    out = []
    for seed in seeds:
        x, profile = track_realisation(SPECTRUM, length, 0.05, seed, method="gaussian")
        t, u, u_rate = wheelset_inputs(x, profile, SPEED, v.wheelset_x, DT)
        y = simulate(closed, t, u, u_rate).outputs[t >= SETTLE]
        p = y[:, FORCE] * y[:, STROKE_RATE]
        n = len(p) // batches * batches
        p = p[:n].reshape(batches, -1)  # contiguous batches of one track
        out.append(np.stack([p.mean(axis=1), np.mean(p > 0.0, axis=1),
                             np.abs(p).mean(axis=1)], axis=1))
    return np.vstack(out)


def test_mean_power_of_the_lqr_demand_by_pem_and_in_the_time_domain():
    _, system, gain, _ = saib()
    closed = with_state_feedback(system, gain)
    omega, track = _grid(closed)
    cov = output_covariance(closed, omega, track, _delays(), rows=[STROKE_RATE, FORCE])
    power = cov[0, 1]
    # the grid is converged: four times finer moves the mean power by < 1e-9 of it (measured
    # 7e-12), far below the statistical tolerance below
    fine = output_covariance(closed, *_grid(closed, refine=4), _delays(),
                             rows=[STROKE_RATE, FORCE])[0, 1]
    assert abs(fine / power - 1.0) < 1e-9
    share, absolute = gaussian_power_statistics(power, np.sqrt(cov[1, 1]), np.sqrt(cov[0, 0]))
    # time domain: 4 tracks x 10 contiguous batches of ~48 s each, 20 times the slowest decay
    # time 1 / 0.45 s, so the 40 batch means are independent to a good approximation; their
    # standard error of the mean from their scatter; 4 of them (false failure 6e-5 each if the
    # batch means are normal; with 39 degrees of freedom the t tail is ~3e-4)
    batch = _lqr_power_samples()
    mean = batch.mean(axis=0)
    se = batch.std(axis=0, ddof=1) / np.sqrt(len(batch))
    assert abs(mean[0] - power) < 4 * se[0], (mean[0], power, se[0])
    assert abs(mean[1] - share) < 4 * se[1], (mean[1], share, se[1])
    assert abs(mean[2] - absolute) < 4 * se[2], (mean[2], absolute, se[2])
    # the comparison discriminates: the LQR demand injects power on average (E[F v] > 0, rho
    # ~ 0.08) and more than half the time, each by more than 4 standard errors
    assert power > 4 * se[0] and share - 0.5 > 4 * se[1]
