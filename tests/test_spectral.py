"""The one quadrature of a one-sided PSD: line widths, RMS, line amplitudes, conventions."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from coupling.spectral import frequency_grid, line_amplitudes, line_widths, rms_from_psd

TWO_PI = 2.0 * np.pi


def test_the_ride_grid_gives_every_line_its_interval():
    omega, d_omega = frequency_grid((0.3, 100.0), 2500)
    # Wang et al. 2022 eq. (22): Delta omega = (omega_u - omega_l) / N for every line.
    assert_allclose(line_widths(omega), d_omega, rtol=1e-12)
    assert d_omega == pytest.approx(TWO_PI * 99.7 / 2500, rel=1e-15)


def test_a_flat_band_integrates_to_its_width():
    omega, _ = frequency_grid((0.5, 30.0), 77)
    # A flat one-sided PSD S0 over the band [0.5, 30] Hz has variance S0 * 2 pi * 29.5:
    # the midpoint rule is exact for a constant, rounding only.
    assert rms_from_psd(omega, np.full(77, 2e-3)) == pytest.approx(
        np.sqrt(2e-3 * TWO_PI * 29.5), rel=1e-14)


def test_the_midpoint_rule_is_second_order():
    # integral_0^pi sin(w) dw = 2; lines at the midpoints of n intervals.
    errors, steps = [], []
    for n in (20, 40, 80, 160):
        h = np.pi / n
        omega = h * (np.arange(n) + 0.5)
        errors.append(abs(rms_from_psd(omega, np.sin(omega)) ** 2 - 2.0))
        steps.append(h)
    order = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    # theory 2 (error -h^2/24 integral f''); measured 2.000
    assert order == pytest.approx(2.0, abs=0.01)


def test_parseval_for_a_seeded_signal():
    rng = np.random.default_rng(20240611)
    n, dt = 4096, 1.0 / 256.0
    x = rng.standard_normal(n)
    x -= x.mean()
    X = np.fft.rfft(x)
    d_omega = TWO_PI / (n * dt)
    omega = d_omega * np.arange(X.size)
    psd = 2.0 * np.abs(X) ** 2 / (n**2 * d_omega)  # one-sided, (m/s^2)^2/(rad/s)
    psd[0] = 0.0
    psd[-1] /= 2.0  # the Nyquist bin has no mirror image: it is not doubled
    # Every rfft bin is one cell of width d omega: Parseval exactly, rounding of 2049 terms.
    assert rms_from_psd(omega, psd) == pytest.approx(np.std(x), rel=1e-12)


def test_the_paper_convention_doubles_the_variance():
    omega = np.linspace(1.0, 50.0, 300)
    psd = np.exp(-(((omega - 20.0) / 6.0) ** 2))
    # a_k^2 = 4 S dw (Wang et al. 2022 eq. (22)) against 2 S dw: twice the variance.
    assert rms_from_psd(omega, psd, "paper") == pytest.approx(
        np.sqrt(2.0) * rms_from_psd(omega, psd), rel=1e-15)


@pytest.mark.parametrize("convention", ["physical", "paper"])
def test_line_amplitudes_carry_the_variance(convention):
    omega, d_omega = frequency_grid((0.3, 100.0), 500)
    psd = 1.0 / (1.0 + (omega / 30.0) ** 4)
    a = line_amplitudes(omega, psd, convention)
    c = {"physical": 2.0, "paper": 4.0}[convention]
    # by hand: a_k = sqrt(c S_k d omega), and a sine of amplitude a has variance a^2 / 2
    assert_allclose(a, np.sqrt(c * psd * d_omega), rtol=1e-13)
    assert np.sqrt(np.sum(a**2) / 2.0) == pytest.approx(
        rms_from_psd(omega, psd, convention), rel=1e-13)


def test_columns_are_independent_spectra():
    omega = np.linspace(0.5, 10.0, 50)
    psd = np.column_stack([np.ones(50), omega, omega**2])
    assert_allclose(rms_from_psd(omega, psd),
                    [rms_from_psd(omega, column) for column in psd.T], rtol=1e-15)


W3 = np.array([1.0, 2.0, 3.0])


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: rms_from_psd([], []), "at least 2 frequencies"),
        (lambda: rms_from_psd([1.0, 3.0, 2.0], W3), "strictly increasing"),
        (lambda: rms_from_psd(W3, [1.0, -1.0, 1.0]), r"psd must be finite and >= 0"),
        (lambda: rms_from_psd(W3, [1.0, 1.0]), "psd must have the shape of omega"),
        (lambda: rms_from_psd([-1.0, 0.0, 1.0], W3), r"omega \(rad/s\) must be >= 0"),
        (lambda: rms_from_psd(W3, W3, "two-sided"), "unknown convention 'two-sided'"),
        (lambda: line_amplitudes(W3, W3, "two-sided"), "unknown convention 'two-sided'"),
        (lambda: line_widths([0.0]), "at least 2 frequencies"),
    ],
)
def test_errors_name_the_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()
