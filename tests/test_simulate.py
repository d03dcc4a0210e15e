"""Time-domain simulation against the frequency domain: a harmonic track gives the PEM
amplitude and phase, and the first-order-hold discretisation is exact for linear inputs."""

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose
from vehicles import PIB, wang2022_vehicle

from coupling.pseudo_excitation import frequency_response
from coupling.simulate import _first_order_hold, simulate, simulate_clipped, wheelset_inputs
from coupling.state_space import (
    acceleration,
    device_stroke,
    displacement,
    vehicle_state_space,
)
from coupling.vehicle import vehicle_matrices

SPEED = 250 / 3.6


def test_a_harmonic_track_gives_the_frequency_response_in_steady_state():
    v = wang2022_vehicle(PIB)
    system = vehicle_state_space(vehicle_matrices(v), [acceleration(12.25), device_stroke(0),
                                                       displacement(3.5)])
    wavelength = 20.0  # m: 3.47 Hz at 250 km/h, between bounce and bending
    x = np.linspace(0.0, 3000.0, 300001)
    profile = 1e-3 * np.sin(2 * np.pi * x / wavelength)
    t, u, u_rate = wheelset_inputs(x, profile, SPEED, v.wheelset_x, dt=1e-3)
    response = simulate(system, t, u, u_rate)
    omega = 2 * np.pi * SPEED / wavelength
    H = frequency_response(system, np.array([omega]), (v.wheelset_x - v.wheelset_x[0]) / SPEED)[0]
    # steady state after 20 s (the slowest mode, 0.6 Hz with 20 % damping, has decayed to
    # 1e-30); least-squares fit of a sine at omega to the last 10 s
    keep = t > t[-1] - 10.0
    # the first wheelset sees r(s_0 + v t) = 1e-3 sin(omega t + phase0)
    s0 = x[0] + (v.wheelset_x[-1] - v.wheelset_x[0])
    phase0 = 2 * np.pi * s0 / wavelength
    basis = np.column_stack([np.sin(omega * t[keep] + phase0), np.cos(omega * t[keep] + phase0)])
    coef, *_ = np.linalg.lstsq(basis, response.outputs[keep], rcond=None)
    # y = 1e-3 |H| sin(omega t + phase0 + arg H) = a sin(.) + b cos(.) with a + j b = 1e-3 H.
    # The linear interpolation of a 20 m sine sampled every 1 cm and the 1 ms time step
    # (0.35 % of the period) leave relative errors below 1e-4.
    assert_allclose((coef[0] + 1j * coef[1]) / 1e-3, H, rtol=1e-4)


def test_first_order_hold_is_exact_for_a_ramp():
    rng = np.random.default_rng(3)
    A = rng.standard_normal((4, 4)) - 3 * np.eye(4)
    B = rng.standard_normal((4, 2))
    dt = 0.1
    Phi, G0, G1 = _first_order_hold(A, B, dt)
    u0, u1 = np.array([1.0, -2.0]), np.array([0.5, 3.0])
    # exact: x(dt) = int_0^dt e^{A (dt - t)} B (u0 + (u1 - u0) t / dt) dt, by Gauss quadrature
    nodes, weights = np.polynomial.legendre.leggauss(20)
    tq, wq = 0.5 * dt * (nodes + 1), 0.5 * dt * weights
    exact = sum(w * scipy.linalg.expm(A * (dt - s)) @ B @ (u0 + (u1 - u0) * s / dt)
                for s, w in zip(tq, wq, strict=True))
    assert_allclose(G0 @ u0 + G1 @ u1, exact, rtol=1e-12)
    assert_allclose(Phi, scipy.linalg.expm(A * dt), rtol=1e-13)


def test_clipped_control_never_injects_power():
    v = wang2022_vehicle(PIB)
    m = vehicle_matrices(v)
    system = vehicle_state_space(m, [acceleration(12.25)], m.actuator_matrix("device"))
    rng = np.random.default_rng(0)
    gain = 1e3 * rng.standard_normal((1, system.n_states))
    n_q = m.n_q
    velocity = np.zeros((1, 2 * n_q))
    velocity[0, n_q:] = m.actuator_matrix("device")[:, 0]  # carbody minus device velocity
    x = np.linspace(0.0, 500.0, 50001)
    profile = 1e-3 * np.sin(2 * np.pi * x / 30.0) + 5e-4 * np.sin(2 * np.pi * x / 7.0)
    t, u, u_rate = wheelset_inputs(x, profile, SPEED, v.wheelset_x, dt=2e-3)
    response, demanded, v_rel = simulate_clipped(system, gain, velocity, t, u, u_rate)
    force = response.outputs[:, -1]
    # the applied force is the demand where that dissipates, else zero (and zero at v_rel = 0
    # exactly: a damper gives no force without motion): never f v_rel > 0
    assert np.all(force * v_rel[:, 0] <= 0.0)
    d, vr = demanded[:, 0], v_rel[:, 0]
    assert np.array_equal(force, np.where((d * vr <= 0.0) & (vr != 0.0), d, 0.0))
    assert 0 < np.count_nonzero(force) < len(force)


def test_wheelset_inputs_are_the_delayed_profile():
    x = np.linspace(0.0, 100.0, 10001)
    profile = np.sin(x)
    wheelsets = np.array([3.5, 6.0, 21.0, 23.5])
    t, u, u_rate = wheelset_inputs(x, profile, 10.0, wheelsets, dt=0.01)
    # wheelset w is (x_w - x_1) / v behind the first: u_w(t) = u_1(t - tau_w)
    tau = (wheelsets - wheelsets[0]) / 10.0
    k = 500
    for w in range(4):
        assert u[k, w] == pytest.approx(
            np.sin(x[0] + 20.0 + 10.0 * (t[k] - tau[w])), abs=1e-6)
        assert u_rate[k, w] == pytest.approx(
            10.0 * np.cos(x[0] + 20.0 + 10.0 * (t[k] - tau[w])), abs=1e-3)
    with pytest.raises(ValueError, match="speed must be > 0"):
        wheelset_inputs(x, profile, -1.0, wheelsets, dt=0.01)
    with pytest.raises(ValueError, match="shorter than the vehicle"):
        wheelset_inputs(x[:100], profile[:100], 10.0, wheelsets, dt=0.01)


def _period_mean_square(method, seed, length=1000.0, dx=0.05):
    """Mid-body acceleration mean square over one period of a periodic random track."""
    from coupling.track import german_spectrum
    from coupling.track_realisation import realisation_wavenumbers, track_realisation

    v = wang2022_vehicle(PIB)
    system = vehicle_state_space(vehicle_matrices(v), [acceleration(12.25)])
    spectrum = german_spectrum("low")
    x, profile = track_realisation(spectrum, length, dx, seed, method=method)
    periods = 3  # the synthesis is periodic in length: run 3 periods, keep the last one
    x3 = np.concatenate([x + k * length for k in range(periods)])
    t, u, u_rate = wheelset_inputs(x3, np.tile(profile, periods), SPEED, v.wheelset_x, 1e-3)
    y = simulate(system, t, u, u_rate).outputs[:, 0]
    period = length / SPEED
    keep = (t >= t[-1] - period) & (t < t[-1])
    time_domain = np.mean(y[keep] ** 2)
    # the same lines in the frequency domain: sum of |H|^2 S d omega at omega_k = v Omega_k
    Omega, d_Omega = realisation_wavenumbers(length, dx)
    omega = SPEED * Omega
    H = frequency_response(system, omega, (v.wheelset_x - v.wheelset_x[0]) / SPEED)[:, 0]
    lines = np.abs(H) ** 2 * spectrum.temporal_psd(omega, SPEED) * SPEED * d_Omega
    return time_domain, lines


def test_time_domain_mean_square_equals_the_pem_sum_for_random_phases():
    # Random phases, exact amplitudes: over a whole period the cross terms between lines
    # vanish, so the time-domain mean square equals the PEM line sum up to the linear
    # interpolation of the 5 cm profile samples and the 1 ms step: 1e-3.
    time_domain, lines = _period_mean_square("random_phase", seed=1)
    assert time_domain == pytest.approx(lines.sum(), rel=1e-3)


def test_time_domain_rms_agrees_with_pem_within_its_statistical_spread():
    # Gaussian line coefficients: each line's power is the PEM value times an Exp(1)
    # variable, so the mean square over a period has relative standard deviation
    # sigma = sqrt(sum w_k^2) / sum w_k with w_k the PEM line powers. Three seeds must each
    # fall within 4 sigma (probability of a false failure below 1e-4 per seed).
    for seed in (2, 3, 4):
        time_domain, lines = _period_mean_square("gaussian", seed=seed)
        sigma = np.sqrt(np.sum(lines**2)) / lines.sum()
        assert abs(time_domain / lines.sum() - 1) < 4 * sigma, (seed, sigma)


def test_the_blocks_of_a_long_simulation_join_exactly(monkeypatch):
    # the solution of x_{k+1} = Phi x_k + d_k does not depend on where the recursion is cut:
    # blocks of 7 samples against one block, rounding only
    import importlib

    sim = importlib.import_module("coupling.simulate")

    v = wang2022_vehicle(PIB)
    system = vehicle_state_space(vehicle_matrices(v), [acceleration(12.25), device_stroke(0)])
    x = np.linspace(0.0, 200.0, 4001)
    profile = 1e-3 * np.sin(2 * np.pi * x / 17.0) + 5e-4 * np.sin(2 * np.pi * x / 3.1)
    t, u, u_rate = wheelset_inputs(x, profile, SPEED, v.wheelset_x, dt=2e-3)
    monkeypatch.setattr(sim, "_BLOCK", 10**9)
    whole = simulate(system, t, u, u_rate).outputs
    monkeypatch.setattr(sim, "_BLOCK", 7)
    blocks = simulate(system, t, u, u_rate).outputs
    assert_allclose(blocks, whole, rtol=0, atol=1e-12 * np.abs(whole).max())
