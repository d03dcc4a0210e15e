"""The ride study: RMS and Sperling index of a vehicle on a random track, both conventions."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from vehicles import PIB, wang2022_vehicle

from coupling.ride import ride_study
from coupling.spectral import frequency_grid
from coupling.state_space import acceleration, vehicle_state_space
from coupling.track import track_spectrum
from coupling.vehicle import vehicle_matrices

TWO_PI = 2.0 * np.pi


@pytest.fixture(scope="module")
def rides():
    vehicle = wang2022_vehicle(PIB)
    system = vehicle_state_space(vehicle_matrices(vehicle), [acceleration(12.25),
                                                            acceleration(3.5)])
    spectrum = track_spectrum("german_low")
    return {convention: ride_study(system, vehicle.wheelset_x, spectrum, [200.0, 350.0],
                                   convention=convention)
            for convention in ("physical", "paper")}


def sperling_by_hand(freq_hz, amplitude_mps2):
    """Wang et al. 2022 eqs. (42)-(44) with the cube, F(f) of eq. (43) from 0.5 Hz up only."""
    a = 100.0 * amplitude_mps2  # cm/s^2
    F = np.where(freq_hz <= 5.9, 0.325 * freq_hz**2,
                 np.where(freq_hz <= 20.0, 400.0 / freq_hz**2, 1.0))
    keep = freq_hz > 0.5
    W_k = 0.896 * (a[keep] ** 3 * F[keep] / freq_hz[keep]) ** 0.1
    return np.sum(W_k**10) ** 0.1


def test_ride_grid_is_the_papers():
    omega, d_omega = frequency_grid((0.3, 100.0), 2500)
    # eq. (22): N = 2500 lines between 0.6 pi and 200 pi rad/s
    assert d_omega == pytest.approx((200 * np.pi - 0.6 * np.pi) / 2500, rel=1e-15)
    assert omega[0] == pytest.approx(0.6 * np.pi + d_omega / 2, rel=1e-15)


def test_rms_is_the_variance_of_the_lines(rides):
    for convention, c in (("physical", 2.0), ("paper", 4.0)):
        ride = rides[convention]
        d_omega = ride.omega[1] - ride.omega[0]
        # a_k^2 = c S_k d omega (eq. (22)), a sine of amplitude a has variance a^2 / 2
        by_hand = np.sqrt(np.sum(c * ride.psd * d_omega / 2.0, axis=1))
        assert_allclose(ride.rms, by_hand, rtol=1e-12)


def test_paper_sperling_weights_nothing_below_half_a_hertz(rides):
    ride = rides["paper"]
    d_omega = ride.omega[1] - ride.omega[0]
    f = ride.omega / TWO_PI
    for k in range(len(ride.speeds_kmh)):
        for column, output in enumerate(ride.acceleration_outputs):
            a = np.sqrt(4.0 * ride.psd[k, :, output] * d_omega)
            # An independent typing of eqs. (42)-(44): rounding only.
            assert ride.sperling[k, column] == pytest.approx(sperling_by_hand(f, a), rel=1e-12)
    # The five lines between 0.3 and 0.5 Hz are left out: with the f^2 law extended below
    # 0.5 Hz they would raise W by 0.62 % (centre, 200 km/h) to 0.12 %.
    assert np.sum(f < 0.5) == 5
