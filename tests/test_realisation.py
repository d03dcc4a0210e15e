"""Realised semi-active forces in the time domain: coupling.simulate.simulate_semi_active and
coupling.realisation, on Wang et al. 2022's vehicle (tests/vehicles.py) with its SAIB design at
350 km/h (Table 2 weights, built as studies.papers builds it). The last checks: the batch-means
error of a ratio of RMS values (ratio_batch_error) in closed cases, and the ratio estimate
PEM linear RMS x realised / linear RMS of a short track against the realised RMS of long ones.

Ranges (Wang et al. 2022, section 4): the passive model holds the base 8000 N s/m and 2080 kg,
the controlled force is the adjustable part; the inertance may reach 1e4 kg; the paper states no
damping limit, so the total damping is taken in [0, 2e4] N s/m here.
"""


import numpy as np
import pytest
import scipy.signal
from numpy.testing import assert_allclose, assert_array_equal
from vehicles import saib_loop

from coupling.checks import ControlError
from coupling.comfort import sperling_equivalent_weighting, sperling_index_from_psd
from coupling.pseudo_excitation import pseudo_excitation_psd
from coupling.realisation import realised_ride
from coupling.sample_statistics import (
    batch_means_error,
    periodogram,
    ratio_batch_error,
    rms_relative_error,
)
from coupling.semi_active import reachable_force_interval, realisable_force
from coupling.simulate import _first_order_hold, simulate, simulate_semi_active, wheelset_inputs
from coupling.spectral import rms_from_psd
from coupling.state_space import (
    with_state_feedback,
)
from coupling.track import german_spectrum
from coupling.track_realisation import realisation_wavenumbers, track_realisation

SPEED = 350 / 3.6
SPECTRUM = german_spectrum("low")
DAMPING = (-8000.0, 2e4 - 8000.0)  # adjustable part of a total c in [0, 2e4] N s/m
INERTANCE = (-2080.0, 1e4 - 2080.0)  # adjustable part of a total b in [0, 1e4] kg
SETTLE = 15.0  # s: ln(1e3) / 0.45 1/s, the slowest decay of the open and closed loop


def saib():
    """Wang et al. 2022's SAIB loop at 350 km/h (tests/vehicles.py)."""
    return saib_loop()


def _track(length, seed, dt=2e-3):
    v = saib()[0]
    x, profile = track_realisation(SPECTRUM, length, 0.05, seed, method="gaussian")
    return wheelset_inputs(x, profile, SPEED, v.wheelset_x, dt)


def test_realised_force_is_reachable_and_a_damper_never_injects_power():
    _, system, gain, V = saib()
    t, u, u_rate = _track(2000.0, seed=5)
    damper = simulate_semi_active(system, gain, V, t, u, u_rate, damping_range=(500.0, 2e4))
    F, v = damper.forces[:, 0], damper.relative_velocity[:, 0]
    # a damper with c >= 0 dissipates at every sample; F lies in [-c v] for c in [500, 2e4],
    # computed here by hand; the law evaluates the same products, so the bounds hold exactly
    assert np.all(F * v <= 0.0)
    assert np.all((np.minimum(-500.0 * v, -2e4 * v) <= F) & (F <= np.maximum(-500.0 * v,
                                                                             -2e4 * v)))
    assert 0.0 < np.mean(F != damper.demanded[:, 0]) < 1.0  # the limits act, not always
    full = simulate_semi_active(system, gain, V, t, u, u_rate, DAMPING, INERTANCE)
    F, d = full.forces[:, 0], full.demanded[:, 0]
    v, a = full.relative_velocity[:, 0], full.relative_acceleration[:, 0]
    g = full.acceleration_per_force[0, 0]
    # the algebraic loop is solved: F is realisable_force of the demand at its own a_rel (a
    # fixed point), and lies in the reachable interval of the force-free a_0 = a_rel - g F.
    # Rounding: a_rel carries ~1e-16 |a_rel|, times b <= 1e4 kg: below 1e-9 of the forces.
    scale = 1e-9 * np.max(np.abs(F))
    assert_allclose(F, realisable_force(d, v, a, DAMPING, INERTANCE), rtol=0, atol=scale)
    low, high = reachable_force_interval(v, a - g * F, g, DAMPING, INERTANCE)
    assert np.all((low - scale <= F) & (F <= high + scale))
    # power: never more than the adjustable elements allow, F v <= max over the box of
    # (-c v - b a) v = -c_lo v^2 + max_b(-b a v)
    bound = -DAMPING[0] * v**2 + np.maximum(-INERTANCE[0] * a * v, -INERTANCE[1] * a * v)
    assert np.all(F * v <= bound + scale * np.abs(v))
    assert 0.0 < np.mean(F != d) < 1.0


def _step_by_step(system, gain, V, t, u, u_rate, damping, inertance):
    """The realised loop as its definition reads: the full state advanced one step at a time.

    xi_{k+1} = Phi xi_k + G0 u_k + G1 u_{k+1} + Gf F_k, x_k = xi_k + B_rate u_k, the demand
    -K x_k and F_k the realisable force of the demand with the inerter loop solved
    (coupling.semi_active.solve_realisable_force) at the force-free a_0 = V x'(F = 0).
    """
    from coupling.semi_active import solve_realisable_force

    n_w = u.shape[1]
    B = np.hstack([system.B_track + system.A @ system.B_rate, system.B_control])
    Phi, G0, G1 = _first_order_hold(system.A, B, t[1] - t[0])
    Gf = G0[:, n_w:] + G1[:, n_w:]
    g = V @ system.B_control
    xi = np.zeros(system.n_states)
    forces, outputs = np.zeros((len(t), gain.shape[0])), np.zeros((len(t), len(system.C)))
    for k in range(len(t)):
        x = xi + system.B_rate @ u[k]
        x_rate = system.A @ x + system.B_track @ u[k] + system.B_rate @ u_rate[k]
        forces[k] = solve_realisable_force(-gain @ x, V @ x, V @ x_rate, g[0, 0] if len(g) == 1
                                           else 0.0, damping, inertance)
        outputs[k] = (system.C @ x + system.D_track @ u[k] + system.D_rate @ u_rate[k]
                      + system.D_control @ forces[k])
        if k + 1 < len(t):
            xi = Phi @ xi + G0[:, :n_w] @ u[k] + G1[:, :n_w] @ u[k + 1] + Gf @ forces[k]
    return forces, outputs


@pytest.mark.parametrize("n_samples", [2, 127, 128, 1001])
def test_the_realised_loop_equals_its_step_by_step_definition(n_samples):
    # the loop runs on the law's three signals by superposition over blocks of 128 samples
    # (coupling.simulate); the full-state recursion step by step is the reference. Rounding
    # only: the two sum the same terms in another order (observed 3e-12 of the largest force
    # over 1001 samples, asserted 1e-10); the clipping decisions are the same (a demand within
    # rounding of a corner would differ by rounding too)
    _, system, gain, V = saib()
    t, u, u_rate = (a[:n_samples] for a in _track(600.0, seed=2))
    real = simulate_semi_active(system, gain, V, t, u, u_rate, DAMPING, INERTANCE)
    forces, outputs = _step_by_step(system, gain, V, t, u, u_rate, DAMPING, INERTANCE)
    scale = np.abs(forces).max()
    assert_allclose(real.forces, forces, rtol=0, atol=1e-10 * scale)
    n_y = len(system.outputs)
    size = np.abs(outputs).max(axis=0)
    assert_allclose(real.response.outputs[:, :n_y] / size, outputs / size, rtol=0, atol=1e-10)
    if n_samples > 100:
        assert 0.0 < np.mean(real.forces[:, 0] != real.demanded[:, 0]) < 1.0  # limits act


def test_a_damper_loop_of_two_actuators_equals_its_step_by_step_definition():
    # two secondary-suspension dampers (the vectorised law of several actuators)
    from coupling.state_space import acceleration, secondary_deflection_rate, vehicle_state_space
    from coupling.vehicle import vehicle_matrices

    v = saib()[0]
    m = vehicle_matrices(v)
    system = vehicle_state_space(m, [acceleration(12.25), secondary_deflection_rate(0),
                                     secondary_deflection_rate(1)], m.actuator_matrix("secondary"))
    V = system.C[[1, 2]]
    gain = 2e4 * V + 10.0 * np.random.default_rng(1).standard_normal(V.shape)  # damper-like
    t, u, u_rate = (a[:700] for a in _track(600.0, seed=3))
    real = simulate_semi_active(system, gain, V, t, u, u_rate, (0.0, 3e4))
    forces, outputs = _step_by_step(system, gain, V, t, u, u_rate, (0.0, 3e4), (0.0, 0.0))
    assert_allclose(real.forces, forces, rtol=0, atol=1e-10 * np.abs(forces).max())
    size = np.abs(outputs).max(axis=0)
    assert_allclose(real.response.outputs[:, :3] / size, outputs / size, rtol=0, atol=1e-10)


def _zoh_linear(system, gain, t, u, u_rate):
    """The sampled linear loop, force -K x_k held over each step, as one linear recursion."""
    n_w = u.shape[1]
    B = np.hstack([system.B_track + system.A @ system.B_rate, system.B_control])
    Phi, G0, G1 = _first_order_hold(system.A, B, t[1] - t[0])
    Gf = G0[:, n_w:] + G1[:, n_w:]
    w = np.zeros((len(t), system.n_states))
    w[:-1] = u[:-1] @ G0[:, :n_w].T + u[1:] @ G1[:, :n_w].T - u[:-1] @ (Gf @ gain @ system.B_rate).T
    eye = np.eye(system.n_states)
    _, xi, _ = scipy.signal.dlsim((Phi - Gf @ gain, eye, eye, 0 * eye, t[1] - t[0]), w)
    x = xi + u @ system.B_rate.T
    f = -x @ gain.T
    return x @ system.C.T + u @ system.D_track.T + u_rate @ system.D_rate.T + f @ system.D_control.T


def test_a_passive_damper_demand_is_realised_unchanged():
    v, system, _, V = saib()
    gain = 5000.0 * V  # f = -c0 v_rel, c0 = 5000 N s/m inside the damping range
    t, u, u_rate = _track(2000.0, seed=6)
    real = simulate_semi_active(system, gain, V, t, u, u_rate, (1000.0, 2e4))
    assert_array_equal(real.forces, real.demanded)  # never clipped, to the last bit
    # equal to the sampled linear loop computed as one linear recursion (scipy dlsim); the
    # recursion contracts, so rounding stays at ~1e-13 of the signal: 1e-9 is generous
    y = real.response.outputs[:, :3]
    scale = np.max(np.abs(y), axis=0)
    assert_allclose(y / scale, _zoh_linear(system, gain, t, u, u_rate) / scale, rtol=0, atol=1e-9)
    # against the continuous linear loop (simulate, exact first-order hold) only the zero-order
    # hold of the force differs: first order in dt
    err = []
    for dt in (4e-3, 2e-3, 1e-3):
        ride = realised_ride(system, gain, V, SPECTRUM, SPEED, v.wheelset_x, length=2000.0,
                             seed=6, dt=dt, damping_range=(1000.0, 2e4), settle=5.0)
        assert not ride.clipped_share.any()
        assert_allclose(ride.demanded_force_rms, ride.realised_force_rms, rtol=1e-15)
        err.append(np.abs(np.append(ride.realised_rms / ride.linear_rms,
                                    ride.realised_force_rms / ride.linear_force_rms) - 1.0))
    err = np.array(err)
    assert err.max() < 1e-3  # the sampled loop is the linear one to 0.1 % at 4 ms
    rate = np.polyfit(np.log([4e-3, 2e-3, 1e-3]), np.log(err), 1)[0]
    # stroke, stroke rate and force show the leading term cleanly (measured 0.97-0.99); the
    # acceleration, driven directly by the held force (D_control), mixes in higher orders on
    # this 2 km track (0.71) and is held to the 0.1 % bound only
    assert np.all(np.abs(rate[1:] - 1.0) < 0.1), rate


def _pem_lines(closed, length, dt):
    """PEM spectra on the realisation's lines below the Nyquist frequency: the expectation."""
    v = saib()[0]
    Omega, _ = realisation_wavenumbers(length, 0.05)
    omega = SPEED * Omega
    omega = omega[omega < np.pi / dt]
    delays = (v.wheelset_x - v.wheelset_x[0]) / SPEED
    return omega, pseudo_excitation_psd(closed, omega, SPECTRUM.temporal_psd(omega, SPEED),
                                        delays)


def test_linear_time_domain_rms_and_sperling_agree_with_pem():
    _, system, gain, _ = saib()
    closed = with_state_feedback(system, gain)
    length, dt = 24000.0, 2e-3
    omega, S = _pem_lines(closed, length, dt)
    pem = rms_from_psd(omega, S)
    W_pem = sperling_index_from_psd(omega, S[:, 0])
    weighted = sperling_equivalent_weighting(omega / (2 * np.pi)) ** 2 * S[:, 0]
    for seed in (1, 2, 3):
        t, u, u_rate = _track(length, seed, dt)
        y = simulate(closed, t, u, u_rate).outputs[t >= SETTLE]
        T = len(y) * dt
        # standard error of each RMS from its PEM spectrum (Bendat & Piersol); 4 of them:
        # a false failure has probability 6e-5 per comparison
        eps = rms_relative_error(omega, S, T)
        assert np.all(eps < 0.06) and eps[0] < 0.021  # about 2 % on the mid-body acceleration
        rms = np.sqrt(np.mean(y**2, axis=0))
        assert np.all(np.abs(rms / pem - 1.0) < 4 * eps), (seed, rms / pem - 1.0, eps)
        # Sperling: W = (2 int B_F^2 S)^0.15, so its relative error is 0.15 * 2 * eps_w with
        # eps_w the RMS error of the B_F-weighted process
        W = sperling_index_from_psd(*periodogram(y[:, 0], dt))
        eps_w = rms_relative_error(omega, weighted, T)
        assert abs(W / W_pem - 1.0) < 4 * 0.3 * eps_w, (seed, W / W_pem - 1.0, eps_w)


def test_error_estimate_matches_the_scatter_over_seeds():
    _, system, gain, _ = saib()
    closed = with_state_feedback(system, gain)
    length, dt, n_seeds = 3000.0, 2e-3, 30
    rms = []
    for seed in range(n_seeds):
        t, u, u_rate = _track(length, 100 + seed, dt)
        y = simulate(closed, t, u, u_rate).outputs[t >= SETTLE, 0]
        rms.append(np.sqrt(np.mean(y**2)))
    omega, S = _pem_lines(closed, length, dt)
    eps = rms_relative_error(omega, S[:, 0], len(y) * dt)
    observed = np.std(rms, ddof=1) / np.mean(rms)
    # a sample standard deviation of 30 values has relative error 1/sqrt(2 * 29) = 0.13:
    # agreement within 3 of it
    assert abs(observed / eps - 1.0) < 3 / np.sqrt(2 * (n_seeds - 1)), (observed, eps)


def test_realised_rms_scatter_converges_with_order_minus_one_half():
    _, system, gain, V = saib()
    T0, settle, dt = 5.0, 10.0, 2e-3  # windows of 5, 20, 80 s; 10 s leaves 1 % of a transient
    n0 = int(round(T0 / dt))
    windows = {1: [], 4: [], 16: []}
    for seed in range(5):
        t, u, u_rate = _track(SPEED * (settle + 16 * T0) + 20.0, 200 + seed, dt)
        real = simulate_semi_active(system, gain, V, t, u, u_rate, DAMPING, INERTANCE)
        y = real.response.outputs[t >= settle, 0][: 16 * n0]
        for m in windows:  # disjoint windows of m T0: independent samples of an m T0 track
            windows[m] += list(np.sqrt(np.mean(y.reshape(16 // m, m * n0) ** 2, axis=1)))
    spread = [np.std(windows[m], ddof=1) / np.mean(windows[m]) for m in (1, 4, 16)]
    rate = np.polyfit(np.log([1.0, 4.0, 16.0]), np.log(spread), 1)[0]
    # 80, 20 and 5 samples give the log-spreads standard errors 0.08, 0.16, 0.35, hence the
    # fitted slope about 0.13: within 0.3 of -1/2
    assert abs(rate + 0.5) < 0.3, (rate, spread)


def test_statistical_tools_against_closed_forms():
    # band-limited white noise, S = s^2 / W on [0, W]: eps = 1 / (2 sqrt(B T)), B = W / 2 pi Hz
    omega = (np.arange(1000) + 0.5) * 0.1  # midpoints: the line widths cover [0, 100]
    assert rms_relative_error(omega, np.full_like(omega, 0.01), 50.0) == pytest.approx(
        0.5 / np.sqrt(100.0 * 50.0 / (2 * np.pi)), rel=1e-12)
    # Parseval: the periodogram's line sum is the mean square without the mean
    rng = np.random.default_rng(4)
    y = rng.standard_normal(1001)
    w, P = periodogram(y, 0.01)
    assert np.sum(P) * (w[1] - w[0]) == pytest.approx(np.mean((y - y.mean()) ** 2), rel=1e-12)
    # batch means of white noise: the RMS error is 1/sqrt(2 n) (the mean square of n unit
    # Gaussians has variance 2/n), within the 1/sqrt(2 * 99) scatter of 100 batches, times 4
    z = rng.standard_normal(100_000)
    assert batch_means_error(z, 100) == pytest.approx(1 / np.sqrt(2 * len(z)),
                                                      rel=4 / np.sqrt(2 * 99))


def test_bad_input_names_the_argument():
    v, system, gain, V = saib()
    t, u, u_rate = _track(500.0, seed=0)
    with pytest.raises(ControlError, match="damping_range must be"):
        simulate_semi_active(system, gain, V, t, u, u_rate, damping_range=(2.0, 1.0))
    with pytest.raises(ControlError, match=r"inertance_range must be .* both finite"):
        simulate_semi_active(system, gain, V, t, u, u_rate, inertance_range=(0.0, np.inf))
    with pytest.raises(ControlError, match=r"velocity_rows: expected shape \(1, 18\)"):
        simulate_semi_active(system, gain, V[:, :5], t, u, u_rate)
    with pytest.raises(ControlError, match="acceleration_per_force"):
        reachable_force_interval([1.0], [0.0], 1e-3, inertance_range=(-2000.0, 0.0))
    with pytest.raises(ValueError, match="speed must be > 0"):
        realised_ride(system, gain, V, SPECTRUM, -1.0, v.wheelset_x, length=500.0)
    with pytest.raises(ValueError, match="rated must index the 3 outputs"):
        realised_ride(system, gain, V, SPECTRUM, SPEED, v.wheelset_x, length=500.0, rated=(3,))
    with pytest.raises(ValueError, match="batches must be an integer"):
        batch_means_error(np.ones(10), 1)
    with pytest.raises(ValueError, match="duration must be > 0"):
        rms_relative_error([1.0, 2.0], [1.0, 1.0], 0.0)


def test_ratio_batch_error_in_closed_cases():
    rng = np.random.default_rng(8)
    y = rng.standard_normal((20_000, 2))
    # y = a y_ref: every batch has the ratio a^2, no scatter at all (rounding ~1e-16)
    assert ratio_batch_error(-3.0 * y[:, 0], y[:, 0]) == pytest.approx(0.0, abs=1e-12)
    assert_allclose(ratio_batch_error(y * [2.0, 0.5], y, batches=20), 0.0, rtol=0, atol=1e-12)
    # independent white noise: each batch mean square of n_b unit Gaussians has variance
    # 2 / n_b, so the ratio of two has 4 / n_b, the mean of B ratios 4 / n, and the RMS ratio
    # the relative error sqrt(4 / n) / 2 = 1 / sqrt(n); within 4 x the 1/sqrt(2 * 99) scatter
    # of a standard deviation of 100 batches
    z = rng.standard_normal((2, 100_000))
    assert ratio_batch_error(z[0], z[1], 100) == pytest.approx(1 / np.sqrt(z.shape[1]),
                                                               rel=4 / np.sqrt(2 * 99))
    with pytest.raises(ValueError, match=r"y_reference: expected shape \(20000, 2\)"):
        ratio_batch_error(y, y[:, 0])
    with pytest.raises(ValueError, match="batches must be an integer"):
        ratio_batch_error(y, y, 1)


def test_ratio_estimate_of_a_short_track_agrees_with_long_tracks():
    v, system, gain, V = saib()

    def ride(seed, length=None):
        return realised_ride(system, gain, V, SPECTRUM, SPEED, v.wheelset_x, length=length,
                             seed=seed, damping_range=DAMPING, inertance_range=INERTANCE,
                             rated=(0,), target_error=0.05)

    short = ride(0)  # the default length for 5 % on the linear acceleration RMS: ~38 s
    ratio = short.realised_rms / short.linear_rms
    # the limits matter: the realised RMS differs from the linear one by several % (measured
    # +7 % acceleration, -20 % stroke, -10 % stroke rate); on the rated acceleration by more
    # than 4 of ratio_batch_error (measured 6.6 of them)
    assert abs(ratio[0] - 1.0) > 4 * short.ratio_batch_error[0], (ratio, short.ratio_batch_error)
    estimate = short.pem_rms * ratio  # the PEM value is exact; the ratio carries the error
    # three tracks 4 times longer, other seeds, realised directly
    length = SPEED * (short.settle + 4 * short.duration) + np.ptp(v.wheelset_x)
    long = [ride(seed, length) for seed in (1, 2, 3)]
    direct = np.mean([r.realised_rms for r in long], axis=0)
    se_long = np.sqrt(np.mean([r.realised_batch_error**2 for r in long], axis=0) / len(long))
    # relative standard errors of the two sides, independent tracks; 4 of the combined one.
    # Each batch error comes from 10 batches (a t distribution with 9 degrees of freedom: a
    # false failure has probability ~3e-3 per output); over 30 seeds the short-track
    # estimate scattered about the mean of 16 long tracks as 1.2-1.3 of its ratio_batch_error
    se = np.hypot(short.ratio_batch_error, se_long)
    assert np.all(np.abs(estimate / direct - 1.0) < 4 * se), (estimate / direct - 1.0, se)
    # the point of the estimate: the ratio of two loops on one track scatters much less than
    # the realised RMS itself (measured 0.26-0.37 of it)
    assert np.all(short.ratio_batch_error < short.realised_batch_error), (
        short.ratio_batch_error, short.realised_batch_error)


def test_a_band_limited_track_gives_the_pem_values_of_that_band():
    # the track holds only the wavelengths of 0.3-100 Hz at the speed; the PEM spectrum that
    # sets the length is cut to the same band, so the linear time-domain RMS is its PEM RMS
    # within the statistical error (4 standard errors)
    _, system, gain, V = saib()
    v = saib()[0]
    ride = realised_ride(system, gain, V, SPECTRUM, SPEED, v.wheelset_x, seed=3,
                         damping_range=DAMPING, inertance_range=INERTANCE, settle=SETTLE,
                         target_error=0.04, band_hz=(0.3, 100.0))
    assert np.all(np.abs(ride.linear_rms / ride.pem_rms - 1) < 4 * ride.rms_error)
    with pytest.raises(ValueError, match="band_hz must be"):
        realised_ride(system, gain, V, SPECTRUM, SPEED, v.wheelset_x, length=500.0,
                      band_hz=(100.0, 0.3))
