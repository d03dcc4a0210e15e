"""Track irregularity spectra: values, units, band variances, realisations, shaping filters."""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.linalg import solve_continuous_lyapunov

from coupling.track import (
    SPECTRUM_NAMES,
    TrackSpectrum,
    fra_spectrum,
    german_spectrum,
    shaping_filter,
    table_spectrum,
    track_spectrum,
)
from coupling.track_realisation import realisation_wavenumbers, track_realisation

EPS = np.finfo(float).eps
WAVENUMBERS = np.array([0.0, 0.0206, 0.1, 2 * np.pi / 10, 1.0, 10.0])  # rad/m
SPEEDS = (200 / 3.6, 350 / 3.6)  # m/s, Wang et al. 2022's two speeds
# Hamid et al. 1983 (DOT/FRA/ORD-83/03.1), vertical profile: A_v in cm^2 rad/m, classes 1..6.
FRA_A_V_CM2 = {1: 1.2107, 2: 1.0181, 3: 0.6816, 4: 0.5376, 5: 0.2095, 6: 0.0339}


def label(spectrum):
    return spectrum.kind + ("_omega_r" if spectrum.kind == "fra" and spectrum.Omega_r else "")


def finite_variance_spectra():
    return [
        german_spectrum("low"),
        german_spectrum("high"),
        fra_spectrum(6, Omega_r=0.0206),
        table_spectrum([0.01, 0.1, 1.0, 10.0], [1e-3, 5e-5, 1e-7, 1e-11]),
    ]


# --- spectrum values -----------------------------------------------------------------------------


def test_german_low_matches_hand_evaluation():
    Omega = WAVENUMBERS
    hand = 4.032e-7 * 0.8246**2 / ((Omega**2 + 0.0206**2) * (Omega**2 + 0.8246**2))
    # The same five roundings in a different order: a few ulps.
    assert_allclose(german_spectrum("low").psd(Omega), hand, rtol=4 * EPS)
    # S(0) = A_v / Omega_r^2 = 4.032e-7 / 0.0206^2 = 9.501367e-4 m^2/(rad/m), quoted to 7 digits.
    assert german_spectrum("low").psd(0.0) == pytest.approx(9.501367e-4, rel=5e-8)


def test_german_high_is_low_scaled_by_roughness_ratio():
    ratio = german_spectrum("high").psd(WAVENUMBERS) / german_spectrum("low").psd(WAVENUMBERS)
    # Only A_v differs (1.080e-6 / 4.032e-7 = 2.6785714...); one rounding per value.
    assert_allclose(ratio, 1.080e-6 / 4.032e-7, rtol=4 * EPS)


@pytest.mark.parametrize("track_class", range(1, 7))
def test_fra_matches_hand_evaluation_in_cm2(track_class):
    Omega = WAVENUMBERS[1:]  # the plain FRA form is infinite at 0
    cm2 = 0.25 * FRA_A_V_CM2[track_class] * 0.8245**2 / (Omega**2 * (Omega**2 + 0.8245**2))
    # cm^2/(rad/m) -> m^2/(rad/m) is 1e-4; a few roundings.
    assert_allclose(fra_spectrum(track_class).psd(Omega), cm2 * 1e-4, rtol=4 * EPS)


def test_fra_class6_at_one_rad_per_m():
    # 0.25 * 0.0339 * 0.8245^2 / (1 * (1 + 0.8245^2)) = 3.429757e-3 cm^2/(rad/m), by hand.
    assert fra_spectrum(6).psd(1.0) == pytest.approx(3.429757e-7, rel=2e-7)
    assert fra_spectrum(6).psd(0.0) == np.inf


def test_fra_with_omega_r_is_khadanga_form():
    Omega = WAVENUMBERS
    khadanga = 0.0339e-4 * 0.8245**2 / ((Omega**2 + 0.0206**2) * (Omega**2 + 0.8245**2))
    assert_allclose(fra_spectrum(6, Omega_r=0.0206, k=1.0).psd(Omega), khadanga, rtol=4 * EPS)


@pytest.mark.parametrize("name", SPECTRUM_NAMES)
def test_names_give_the_same_spectrum_as_constructors(name):
    family, level = name.split("_")
    expected = german_spectrum(level) if family == "german" else fra_spectrum(int(level))
    assert track_spectrum(name) == expected


def test_spectra_are_frozen_and_hashable():
    table = table_spectrum(np.array([0.1, 1.0]), np.array([1e-4, 1e-6]))
    with pytest.raises(dataclasses.FrozenInstanceError):
        table.kind = "fra"
    assert hash(table) == hash(table_spectrum([0.1, 1.0], [1e-4, 1e-6]))


# --- spatial and temporal domains ----------------------------------------------------------------


@pytest.mark.parametrize("speed", SPEEDS)
def test_temporal_psd_is_spatial_psd_at_omega_over_v_divided_by_v(speed):
    spectrum = german_spectrum("low")
    omega = np.linspace(0.0, 200 * np.pi, 11)
    assert_allclose(
        spectrum.temporal_psd(omega, speed), spectrum.psd(omega / speed) / speed, rtol=4 * EPS
    )


@pytest.mark.parametrize("speed", SPEEDS)
def test_wang2022_eq41_corrected_is_two_pi_times_temporal_psd(speed):
    # Wang et al. 2022 eq. (41) with its typos corrected (product of first powers, not a sum of
    # squares): 2 pi A_v Omega_c^2 v^3 / ((w^2 + v^2 Omega_r^2)(w^2 + v^2 Omega_c^2)) is our
    # one-sided S(omega) per Hz, i.e. 2 pi times the PSD per rad/s (docs/track.md).
    w = np.linspace(0.6 * np.pi, 200 * np.pi, 25)
    A, c, r, v = 4.032e-7, 0.8246, 0.0206, speed
    eq41 = 2 * np.pi * A * c**2 * v**3 / ((w**2 + v**2 * r**2) * (w**2 + v**2 * c**2))
    assert_allclose(eq41, 2 * np.pi * german_spectrum("low").temporal_psd(w, v), rtol=8 * EPS)


@pytest.mark.parametrize("spectrum", finite_variance_spectra() + [fra_spectrum(6)], ids=label)
@pytest.mark.parametrize("band", [(0.02, 0.2), (0.1, 2.0), (1.0, 9.0)])
def test_band_variance_same_in_space_and_time(spectrum, band):
    lo, hi = band
    closed = spectrum.band_variance(lo, hi)
    kinks = list(spectrum.table_wavenumber) or None
    spatial = quad(spectrum.psd, lo, hi, points=kinks, epsabs=0, epsrel=1e-13, limit=200)[0]
    # Adaptive Gauss-Kronrod on a smooth (piecewise smooth at the table points) integrand,
    # asked for 1e-13: agreement to 1e-11 leaves room for its error estimate.
    assert spatial == pytest.approx(closed, rel=1e-11)
    for v in SPEEDS:
        temporal = quad(
            lambda w, v=v: spectrum.temporal_psd(w, v),
            v * lo,
            v * hi,
            points=None if kinks is None else [v * p for p in kinks],
            epsabs=0,
            epsrel=1e-13,
            limit=200,
        )[0]
        assert temporal == pytest.approx(closed, rel=1e-11)


def test_german_total_variance_closed_form():
    # int_0^inf dO / ((Omega^2 + a^2)(Omega^2 + b^2)) = pi / (2 a b (a + b)) (Gradshteyn 3.112),
    # so sigma^2 = pi A_v b / (2 a (a + b)) = 2.99956e-5 m^2, sigma = 5.48 mm (low level).
    a, b, A = 0.0206, 0.8246, 4.032e-7
    expected = np.pi * A * b / (2 * a * (a + b))
    assert german_spectrum("low").band_variance(0.0, np.inf) == pytest.approx(expected, rel=8 * EPS)
    assert np.sqrt(expected) == pytest.approx(5.4768e-3, rel=1e-4)  # quoted to 5 digits


def test_plain_fra_variance_diverges_at_zero_wavenumber():
    assert fra_spectrum(6).band_variance(0.0, 1.0) == np.inf
    # From lo = 2 pi / 1000 to inf: k A_v (1/lo - (pi/2 - arctan(lo/b)) / b) with b = Omega_c;
    # dropping arctan(lo/b) ~ lo/b changes it by lo / b^2 relative to 1/lo: 6e-5.
    lo, b = 2 * np.pi / 1000, 0.8245
    expected = 0.25 * 0.0339e-4 * (1 / lo - np.pi / (2 * b))
    assert fra_spectrum(6).band_variance(lo, np.inf) == pytest.approx(expected, rel=1e-4)


# --- tables --------------------------------------------------------------------------------------


def test_table_log_log_interpolation_reproduces_power_laws():
    Omega = np.array([0.1, 1.0, 10.0])
    table = table_spectrum(Omega, 2e-7 * Omega**-3.0)
    probe = np.geomspace(0.1, 10.0, 17)
    # A power law is a straight line in log-log: exact up to exp/log rounding (~1e-15 * 10).
    assert_allclose(table.psd(probe), 2e-7 * probe**-3.0, rtol=1e-13)
    # int_0.1^10 2e-7 Omega^-3 dO = 1e-7 (0.1^-2 - 10^-2) = 9.999e-6 m^2.
    assert table.band_variance(0.1, 10.0) == pytest.approx(1e-7 * (100 - 0.01), rel=1e-13)


def test_table_band_variance_for_inverse_wavenumber_law():
    # S = 1e-6 / Omega: the power-law integral degenerates to a logarithm.
    table = table_spectrum([0.5, 2.0], [2e-6, 5e-7])
    assert table.band_variance(0.5, 2.0) == pytest.approx(1e-6 * np.log(4.0), rel=1e-13)


def test_table_extrapolate_zero_outside_range():
    table = table_spectrum([0.1, 1.0], [1e-4, 1e-6], extrapolate="zero")
    assert_allclose(table.psd([0.05, 0.1, 1.0, 2.0]), [0.0, 1e-4, 1e-6, 0.0], rtol=1e-14)
    assert table.band_variance(0.0, 5.0) == pytest.approx(table.band_variance(0.1, 1.0))


# --- realisations --------------------------------------------------------------------------------


def test_realisation_band_is_two_pi_over_length_to_below_nyquist():
    Omega, dOmega = realisation_wavenumbers(1000.0, 0.25)  # N = 4000 samples
    assert dOmega == pytest.approx(2 * np.pi / 1000.0, rel=4 * EPS)
    assert Omega[0] == pytest.approx(2 * np.pi / 1000.0, rel=4 * EPS)
    assert Omega.size == 1999 and Omega[-1] < np.pi / 0.25 <= Omega[-1] + dOmega


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_phase_realisation_satisfies_parseval_exactly(seed):
    spectrum = german_spectrum("low")
    x, z = track_realisation(spectrum, 1000.0, 0.25, seed)
    Omega, dOmega = realisation_wavenumbers(1000.0, 0.25)
    assert_allclose(x, 0.25 * np.arange(4000), rtol=0, atol=0)
    # Parseval over the full period: the sampled variance is sum a_k^2 / 2 = sum S_k dOmega
    # for any phases; rounding of 4000-term sums only.
    assert np.var(z) == pytest.approx(np.sum(spectrum.psd(Omega) * dOmega), rel=1e-12)
    assert abs(np.mean(z)) < 1e-15 * np.std(z) * 4000


def test_random_phase_periodogram_equals_psd_at_every_wavenumber():
    spectrum = fra_spectrum(6)
    _, z = track_realisation(spectrum, 500.0, 0.5, seed=7)
    Omega, dOmega = realisation_wavenumbers(500.0, 0.5)
    X = np.fft.rfft(z)[1 : Omega.size + 1]
    periodogram = 2 * np.abs(X) ** 2 / (z.size**2 * dOmega)  # one-sided, m^2/(rad/m)
    # Deterministic amplitudes: exact up to FFT rounding relative to the largest component.
    assert_allclose(periodogram, spectrum.psd(Omega), rtol=1e-9, atol=1e-12 * periodogram.max())


def test_discrete_variance_converges_to_band_integral_with_order_three():
    spectrum = german_spectrum("low")
    lengths = np.array([1000.0, 2000.0, 4000.0, 8000.0])
    errors = []
    for length in lengths:
        Omega, d = realisation_wavenumbers(length, 0.5)
        exact = spectrum.band_variance(Omega[0] - d / 2, Omega[-1] + d / 2)
        errors.append(abs(np.sum(spectrum.psd(Omega) * d) / exact - 1))
    rate = np.polyfit(np.log(2 * np.pi / lengths), np.log(errors), 1)[0]
    # Midpoint rule: error ~ dOmega^2 / 24 (S'(hi) - S'(lo)); S is even in Omega, so
    # S'(lo) ~ S''(0) dOmega / 2 and S'(hi) is negligible: order 3 in dOmega.
    assert abs(rate - 3) < 0.1, f"observed order {rate:.3f}"


def test_gaussian_realisation_variance_matches_psd_integral_on_average():
    spectrum = german_spectrum("low")
    Omega, dOmega = realisation_wavenumbers(2000.0, 0.5)
    power = spectrum.psd(Omega) * dOmega
    variances = [
        np.var(track_realisation(spectrum, 2000.0, 0.5, s, "gaussian")[1]) for s in range(16)
    ]
    # Each component's sampled variance is power_k * E_k, E_k ~ Exp(1) independent: the mean over
    # 16 seeds has standard deviation sqrt(sum power^2 / 16); 5 of them (two-sided p ~ 6e-7).
    tolerance = 5 * np.sqrt(np.sum(power**2) / 16)
    assert abs(np.mean(variances) - power.sum()) < tolerance


@pytest.mark.parametrize("band", [(0.02, 0.2), (0.2, 1.0), (1.0, 6.0)])
def test_gaussian_periodogram_matches_psd_in_bands(band):
    spectrum = german_spectrum("low")
    Omega, dOmega = realisation_wavenumbers(2000.0, 0.5)
    inside = (Omega >= band[0]) & (Omega < band[1])
    ratios = []
    for seed in range(8):
        _, z = track_realisation(spectrum, 2000.0, 0.5, seed, method="gaussian")
        X = np.fft.rfft(z)[1 : Omega.size + 1][inside]
        ratios.append(2 * np.abs(X) ** 2 / (z.size**2 * dOmega) / spectrum.psd(Omega[inside]))
    ratios = np.concatenate(ratios)
    # periodogram / PSD ~ Exp(1) per bin (chi^2_2 / 2), independent across bins and seeds:
    # the mean of n of them is 1 with standard error 1/sqrt(n); allow 5 standard errors.
    assert abs(ratios.mean() - 1) < 5 / np.sqrt(ratios.size), (ratios.mean(), ratios.size)


def test_realisation_reproducible_with_seed():
    spectrum = german_spectrum("high")
    first = track_realisation(spectrum, 200.0, 0.5, seed=3)[1]
    assert_allclose(track_realisation(spectrum, 200.0, 0.5, seed=3)[1], first, rtol=0, atol=0)
    assert not np.allclose(track_realisation(spectrum, 200.0, 0.5, seed=4)[1], first)


# --- shaping filters -----------------------------------------------------------------------------


def frequency_response(A, B, C, D, omega):
    n = A.shape[0]
    return np.array([(C @ np.linalg.solve(1j * w * np.eye(n) - A, B) + D)[0, 0] for w in omega])


@pytest.mark.parametrize(
    "spectrum",
    [german_spectrum("low"), german_spectrum("high"), fra_spectrum(6, Omega_r=0.0206)],
    ids=label,
)
@pytest.mark.parametrize("speed", SPEEDS)
def test_shaping_filter_output_psd_equals_temporal_psd(spectrum, speed):
    A, B, C, D = shaping_filter(spectrum, speed)
    omega = np.geomspace(0.01, 2000.0, 200)
    H = frequency_response(A, B, C, D, omega)
    # Unit-intensity white noise has one-sided PSD 1/pi. A 2x2 solve and a product: ~10 eps.
    assert_allclose(np.abs(H) ** 2 / np.pi, spectrum.temporal_psd(omega, speed), rtol=1e-12)
    rate = frequency_response(A, B, np.array([[1.0, A[1, 1]]]), D, omega)  # [1, -v b]: dz/dt
    # xi_1 - v b z cancels down to omega z for omega << v b: rounding eps v b |z| remains.
    bound = 1e-12 * np.abs(omega * H) + 8 * EPS * abs(A[1, 1]) * np.abs(H)
    assert np.all(np.abs(rate - 1j * omega * H) <= bound)
    assert np.all(np.linalg.eigvals(A).real < 0)  # stable; no zeros, so minimum phase


@pytest.mark.parametrize("speed", SPEEDS)
def test_shaping_filter_lyapunov_variance_is_total_variance(speed):
    spectrum = german_spectrum("low")
    A, B, C, _ = shaping_filter(spectrum, speed)
    P = solve_continuous_lyapunov(A, -B @ B.T)  # unit intensity: A P + P A^T + B B^T = 0
    # Lyapunov solve of a 2x2 system whose poles differ by a factor 40: 1e-12.
    assert (C @ P @ C.T)[0, 0] == pytest.approx(spectrum.band_variance(0.0, np.inf), rel=1e-12)


def test_spatial_shaping_filter_matches_spatial_psd():
    spectrum = german_spectrum("low")
    A, B, C, D = shaping_filter(spectrum)
    Omega = np.geomspace(1e-3, 20.0, 50)
    H = frequency_response(A, B, C, D, Omega)
    assert_allclose(np.abs(H) ** 2 / np.pi, spectrum.psd(Omega), rtol=1e-12)


# --- bad input -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: german_spectrum("low").temporal_psd([1.0], 0.0), "speed must be positive"),
        (lambda: german_spectrum("low").temporal_psd([1.0], -50.0), "speed must be positive"),
        (lambda: shaping_filter(german_spectrum("low"), -1.0), "speed must be positive"),
        (lambda: german_spectrum("low").psd([-0.1]), "one-sided"),
        (lambda: german_spectrum("low").psd([np.nan]), "finite"),
        (lambda: german_spectrum("low").temporal_psd([np.inf], 50.0), "omega must be finite"),
        (lambda: track_spectrum("german_lo"), "did you mean 'german_low'"),
        (lambda: track_spectrum("ore_b176"), r"unknown track spectrum 'ore_b176'.*fra_6"),
        (lambda: german_spectrum("medium"), "'low' or 'high'"),
        (lambda: fra_spectrum(0), "1..6"),
        (lambda: fra_spectrum(7), "1..6"),
        (lambda: fra_spectrum(2.5), "1..6"),
        (lambda: fra_spectrum(True), "1..6"),
        (lambda: fra_spectrum(6, Omega_r=1.0), "Omega_r"),
        (lambda: TrackSpectrum("german_low", 4e-7, 0.8246, 0.0), "0 < Omega_r"),
        (lambda: TrackSpectrum("ore", 4e-7, 0.8246, 0.02), "unknown spectrum kind"),
        (lambda: TrackSpectrum("fra", -1.0, 0.8245), "A_v must be positive"),
        (lambda: table_spectrum([], []), ">= 2"),
        (lambda: table_spectrum([1.0], [1e-6]), ">= 2"),
        (lambda: table_spectrum([1.0, 2.0], [1e-6]), "equal length"),
        (lambda: table_spectrum([2.0, 1.0], [1e-6, 1e-7]), "strictly increasing"),
        (lambda: table_spectrum([1.0, 1.0], [1e-6, 1e-7]), "strictly increasing"),
        (lambda: table_spectrum([-1.0, 1.0], [1e-6, 1e-7]), "wavenumber must be finite and pos"),
        (lambda: table_spectrum([0.0, 1.0], [1e-6, 1e-7]), "wavenumber must be finite and pos"),
        (lambda: table_spectrum([1.0, 2.0], [1e-6, -1e-7]), "psd must be finite and positive"),
        (lambda: table_spectrum([1.0, np.inf], [1e-6, 1e-7]), "finite"),
        (lambda: table_spectrum([1.0, 2.0], [np.nan, 1e-7]), "finite"),
        (lambda: table_spectrum([1.0, 2.0], [1e-6, 1e-7], extrapolate="linear"), "extrapolate"),
        (lambda: table_spectrum([1.0, 2.0], [1e-6, 1e-7]).psd([0.5]), r"0.5 rad/m outside"),
        (lambda: table_spectrum([1.0, 2.0], [1e-6, 1e-7]).psd([1.5, 3.0]), r"3.0 rad/m outside"),
        (lambda: table_spectrum([1.0, 2.0], [1e-6, 1e-7]).band_variance(0.5, 2.0), "outside"),
        (lambda: german_spectrum("low").band_variance(2.0, 1.0), "0 <= lo <= hi"),
        (lambda: shaping_filter(fra_spectrum(6)), "infinite variance"),
        (lambda: shaping_filter(table_spectrum([1.0, 2.0], [1e-6, 1e-7])), "no rational form"),
        (lambda: track_realisation(german_spectrum("low"), 1.0, 0.5, 0), "at least 4 samples"),
        (lambda: track_realisation(german_spectrum("low"), 100.0, 0.0, 0), "dx must be positive"),
        (lambda: track_realisation(german_spectrum("low"), -5.0, 0.1, 0), "length must be pos"),
        (
            lambda: track_realisation(german_spectrum("low"), 10.0, 0.1, 0, "white"),
            "unknown method",
        ),
    ],
)
def test_errors_name_the_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_inputs_not_mutated():
    Omega, S = np.array([0.1, 1.0, 10.0]), np.array([1e-4, 1e-6, 1e-9])
    before = Omega.copy(), S.copy()
    table_spectrum(Omega, S).psd(Omega)
    assert_allclose(Omega, before[0], rtol=0, atol=0)
    assert_allclose(S, before[1], rtol=0, atol=0)


def test_band_limited_realisation_keeps_only_the_band_and_its_variance():
    spectrum = german_spectrum("low")
    Omega, dOmega = realisation_wavenumbers(1000.0, 0.25)
    band = (0.05, 2.0)  # rad/m
    full = track_realisation(spectrum, 1000.0, 0.25, seed=4)[1]
    z = track_realisation(spectrum, 1000.0, 0.25, seed=4, band=band)[1]
    inside = (Omega >= band[0]) & (Omega <= band[1])
    X, X_full = np.fft.rfft(z)[1 : Omega.size + 1], np.fft.rfft(full)[1 : Omega.size + 1]
    # the same draws: the band's components unchanged, the others removed (FFT rounding)
    scale = np.abs(X_full).max()
    assert_allclose(X[inside], X_full[inside], rtol=0, atol=1e-12 * scale)
    assert np.abs(X[~inside]).max() < 1e-12 * scale
    # Parseval: the variance is the PSD summed over the band only
    assert np.var(z) == pytest.approx(np.sum(spectrum.psd(Omega[inside]) * dOmega), rel=1e-12)
    with pytest.raises(ValueError, match="band must be"):
        track_realisation(spectrum, 1000.0, 0.25, seed=4, band=(2.0, 1.0))
