"""The vertical vehicle model: matrices, state space and the pseudo-excitation method.

References: closed-form natural frequencies of limiting cases, an independent second-order
frequency-domain solve (H S_uu H^*), and invariance under the mode-shape normalisation.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from vehicles import PIB, PT, wang2022_vehicle

from coupling.parameters import Device, beam_modal_carbody
from coupling.pseudo_excitation import (
    frequency_response,
    modal_form,
    pseudo_excitation_psd,
    transmissibility,
)
from coupling.state_space import (
    Output,
    acceleration,
    device_acceleration,
    device_stroke,
    displacement,
    pitch_acceleration,
    primary_deflection,
    secondary_deflection,
    vehicle_state_space,
    with_state_feedback,
)
from coupling.vehicle import vehicle_matrices

OMEGA = np.linspace(0.6 * np.pi, 200 * np.pi, 2500)  # Wang et al. 2022's band, 0.3-100 Hz
OUTPUTS = [acceleration(12.25), acceleration(3.5), pitch_acceleration(), device_acceleration(0),
           device_stroke(0), secondary_deflection(1), primary_deflection(2), displacement(12.25)]


def assert_spectra_close(actual, desired):
    # Near anti-resonances a spectrum dips by 10 orders of magnitude; there roundoff is
    # relative to the column's peak, not to the local value: atol 1e-10 of the peak per column.
    scale = np.abs(desired).max(axis=0)
    assert np.all(np.abs(actual - desired) <= 1e-9 * np.abs(desired) + 1e-10 * scale)


def delays(vehicle, speed):
    x = vehicle.wheelset_x
    return (x - x[0]) / speed


def flat_psd(omega):
    return 1e-6 / (1.0 + (omega / 10.0) ** 2)


def undamped_frequencies_hz(vehicle):
    m = vehicle_matrices(vehicle)
    omega2 = np.linalg.eigvals(np.linalg.solve(m.M, m.K)).real
    return np.sort(np.sqrt(omega2)) / (2 * np.pi)


def test_matrices_are_symmetric_and_positive_definite():
    m = vehicle_matrices(wang2022_vehicle(PIB))
    for A in (m.M, m.C, m.K):
        assert_allclose(A, A.T, rtol=0, atol=1e-9 * np.abs(A).max())
    assert np.all(np.linalg.eigvalsh(m.M) > 0)
    assert np.all(np.linalg.eigvalsh(m.K) > 0)  # primary springs hold the vehicle to the track


def test_results_do_not_depend_on_the_mode_shape_normalisation():
    paper = vehicle_state_space(vehicle_matrices(wang2022_vehicle(PIB)), OUTPUTS)
    unit = vehicle_state_space(
        vehicle_matrices(wang2022_vehicle(PIB, normalisation="unit_modal_mass")), OUTPUTS
    )
    v = wang2022_vehicle(PIB)
    tau = delays(v, 250 / 3.6)
    # Same physics, shapes scaled by 1/sqrt(m_b): the responses agree to roundoff.
    assert_spectra_close(
        pseudo_excitation_psd(unit, OMEGA, flat_psd(OMEGA), tau),
        pseudo_excitation_psd(paper, OMEGA, flat_psd(OMEGA), tau),
    )


def test_pseudo_excitation_equals_h_s_h_star_from_the_second_order_equations():
    v = wang2022_vehicle(PIB)
    m = vehicle_matrices(v)
    system = vehicle_state_space(m, [displacement(12.25), device_stroke(0)])
    tau = delays(v, 300 / 3.6)
    S = flat_psd(OMEGA)
    pem = pseudo_excitation_psd(system, OMEGA, S, tau)
    # Independent path: q = (K - w^2 M + j w C)^-1 (E_k + j w E_c) u, S_qq = H S_uu H^*
    s = 1j * OMEGA[:, None, None]
    dynamic = m.K - (OMEGA**2)[:, None, None] * m.M + s * m.C
    H = np.linalg.solve(dynamic, m.E_k + s * m.E_c)  # (n_f, n_q, n_w)
    d = np.exp(-1j * OMEGA[:, None] * tau)  # (n_f, n_w)
    S_uu = d[:, :, None] * d.conj()[:, None, :] * S[:, None, None]
    rows = np.array([m.carbody_row(12.25)[0],
                     m.carbody_row(12.25)[0] - m.unit_row("z_device_1")])
    S_yy = np.einsum("yq,fqw,fwv,fpv,zp->fyz", rows, H, S_uu, H.conj(), rows)
    direct = np.real(np.einsum("fyy->fy", S_yy))
    assert_spectra_close(pem, direct)


def test_eigen_and_batched_solve_paths_agree():
    v = wang2022_vehicle(PIB)
    system = vehicle_state_space(vehicle_matrices(v), OUTPUTS)
    tau = delays(v, 200 / 3.6)
    a = frequency_response(system, OMEGA, tau, method="eig")
    b = frequency_response(system, OMEGA, tau, method="solve")
    assert_spectra_close(a, b)


def test_one_diagonalisation_serves_every_speed():
    # modal_form keeps V^-1 B and C V: the responses at other delays (speeds) are those of a
    # fresh solve, on both paths (the eigen path and the line-by-line solve)
    v = wang2022_vehicle(PIB)
    system = vehicle_state_space(vehicle_matrices(v), OUTPUTS)
    for method in ("eig", "solve"):
        form = modal_form(system, method)
        assert (form.eigenvalues is None) == (method == "solve")
        for kmh in (200.0, 350.0):
            tau = delays(v, kmh / 3.6)
            assert_allclose(frequency_response(form, OMEGA, tau),
                            frequency_response(system, OMEGA, tau, method=method),
                            rtol=0, atol=0)
    # the default keeps the eigen path for this well-conditioned system
    assert modal_form(system).eigenvalues is not None


def test_a_uniform_track_lift_lifts_the_whole_vehicle():
    # omega -> 0 with all wheelsets in phase (zero delays): the vehicle rises rigidly by the
    # track displacement, and no suspension deflects.
    v = wang2022_vehicle(PIB)
    system = vehicle_state_space(vehicle_matrices(v), [displacement(0.0), displacement(24.5),
                                                       device_stroke(0), secondary_deflection(0),
                                                       primary_deflection(3)])
    H = frequency_response(system, np.array([1e-6]), np.zeros(4))[0]
    assert_allclose(H, [1, 1, 0, 0, 0], atol=1e-9)


def test_rigid_carbody_bounce_and_pitch_on_stiff_primaries():
    # With primaries 1e6 times stiffer, the bogies are held: carbody bounce
    # omega^2 = 2 k_s / m_b and pitch omega^2 = 2 k_s l_b^2 / I_b (closed forms; the
    # bogie masses move by 1e-6 of the body, hence rtol 1e-5).
    v = wang2022_vehicle(None, n_modes=0, primary_stiffness=2e12)
    f = undamped_frequencies_hz(v)
    bounce = np.sqrt(2 * 2.6e5 / 29000.0) / (2 * np.pi)
    pitch = np.sqrt(2 * 2.6e5 * 8.75**2 / 1.42e6) / (2 * np.pi)
    assert_allclose(f[:2], sorted([bounce, pitch]), rtol=1e-5)


def test_inerter_adds_to_the_device_mass_seen_by_its_spring():
    # A device under a carbody made 1e6 times heavier: its frequency is
    # sqrt(k / (m + b)) (the inerter acts as mass against the fixed body).
    device = Device(x=12.25, mass=4500.0, stiffness=160798.0, damping=0.0, inertance=2080.0)
    v = wang2022_vehicle(device, n_modes=0)
    heavy = beam_modal_carbody(29000e6, 1.42e12, 24.5, 0)
    v = type(v)(heavy, v.bogies, v.devices)
    f = undamped_frequencies_hz(v)
    expected = np.sqrt(160798.0 / (4500.0 + 2080.0)) / (2 * np.pi)
    assert np.min(np.abs(f - expected)) / expected < 1e-6


def test_khadanga_body_bends_first_at_8_50_hz():
    # Khadanga and Lee: L = 24.5 m, EI = 2.18e9 N m^2, 26 000 kg -> 8.5024 Hz (closed form)
    body = beam_modal_carbody(26000.0, 2345778.0, 24.5, 1, EI=2.18e9)
    assert body.omega[0] / (2 * np.pi) == pytest.approx(8.5024, abs=5e-5)


def test_state_feedback_adds_the_control_force_as_an_output():
    v = wang2022_vehicle(PIB)
    m = vehicle_matrices(v)
    system = vehicle_state_space(m, [acceleration(12.25)], m.actuator_matrix("device"))
    gain = np.zeros((1, system.n_states))
    closed = with_state_feedback(system, gain)
    assert closed.outputs[-1] == "control force 1"
    tau = delays(v, 250 / 3.6)
    # zero gain: the passive response, and zero force
    H_open = frequency_response(vehicle_state_space(m, [acceleration(12.25)]), OMEGA, tau)
    H_closed = frequency_response(closed, OMEGA, tau)
    assert_allclose(H_closed[:, 0], H_open[:, 0], rtol=1e-10)
    assert np.all(H_closed[:, 1] == 0)


def test_transmissibility_is_one_at_zero_frequency_for_a_rigid_lift():
    v = wang2022_vehicle(PT)
    system = vehicle_state_space(vehicle_matrices(v), [displacement(12.25)])
    assert transmissibility(system, np.array([1e-6]), np.zeros(4))[0] == pytest.approx(1, abs=1e-9)


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: vehicle_matrices(wang2022_vehicle(Device(x=30.0, mass=1, stiffness=1, damping=0))),
         "outside the carbody"),
        (lambda: vehicle_matrices(type(wang2022_vehicle())(wang2022_vehicle().carbody, ())),
         "at least one bogie"),
        (lambda: vehicle_state_space(vehicle_matrices(wang2022_vehicle()), [Output("jerk")]),
         "output kind"),
        (lambda: vehicle_state_space(vehicle_matrices(wang2022_vehicle()), [device_stroke(3)]),
         "no device number 4"),
        (lambda: vehicle_matrices(wang2022_vehicle()).actuator_matrix("roof"), "actuator kind"),
        (lambda: vehicle_matrices(wang2022_vehicle(None)).actuator_matrix("device"), "no device"),
        (lambda: vehicle_matrices(wang2022_vehicle()).carbody_row(25.0), "on the carbody"),
        (lambda: beam_modal_carbody(1.0, 1.0, 1.0, 2, frequencies_hz=[1.0]), "expected 2"),
        (lambda: frequency_response(
            vehicle_state_space(vehicle_matrices(wang2022_vehicle()), [displacement(1)]),
            np.array([]), np.zeros(4)), "non-empty"),
        (lambda: frequency_response(
            vehicle_state_space(vehicle_matrices(wang2022_vehicle()), [displacement(1)]),
            OMEGA, np.zeros(3)), "one per wheelset"),
        (lambda: pseudo_excitation_psd(
            vehicle_state_space(vehicle_matrices(wang2022_vehicle()), [displacement(1)]),
            OMEGA, -flat_psd(OMEGA), np.zeros(4)), "cannot be negative"),
    ],
)
def test_bad_input_is_refused_with_a_clear_message(build, message):
    with pytest.raises(ValueError, match=message):
        build()


def test_feedback_response_equals_the_closed_loop_solve():
    from coupling.pseudo_excitation import feedback_response

    v = wang2022_vehicle(PIB)
    m = vehicle_matrices(v)
    system = vehicle_state_space(m, OUTPUTS[:4], m.actuator_matrix("device"))
    gain = 1e3 * np.random.default_rng(5).standard_normal((1, system.n_states))
    tau = delays(v, 280 / 3.6)
    fast = feedback_response(system, OMEGA, tau).closed_loop(gain)
    direct = frequency_response(with_state_feedback(system, gain), OMEGA, tau)
    # f = -(I + K P)^-1 K x_0 is the same algebra as the closed-loop resolvent
    assert_spectra_close(np.abs(fast) ** 2, np.abs(direct) ** 2)


def test_track_design_model_matches_the_exact_input_where_pade_is_accurate():
    from coupling.track import fra_spectrum
    from coupling.track_model import track_model

    v = wang2022_vehicle(PIB)
    speed = 250 / 3.6
    spectrum = fra_spectrum(6, Omega_r=0.0206)
    model = track_model(spectrum, speed, v.wheelset_x, pade_order=6)
    omega = np.linspace(0.5, 6.0, 40)  # rad/s: omega tau < 3.1 for the rear wheelset
    s = 1j * omega
    resolvent = np.linalg.solve(s[:, None, None] * np.eye(len(model.A)) - model.A,
                                np.broadcast_to(model.B, (len(s),) + model.B.shape))[:, :, 0]
    u = resolvent @ model.C_u.T  # (n_f, n_w) per unit white noise
    rate = resolvent @ model.C_rate.T
    tau = delays(v, speed)
    # |u_1|^2 / pi is the track PSD (unit-intensity noise, docs/track.md); wheelset w lags by
    # e^{-j omega tau_w} (Pade order 6: phase error below 1e-3 rad for omega tau < 3.1);
    # the rate output is j omega times the profile
    assert_allclose(np.abs(u[:, 0]) ** 2 / np.pi, spectrum.temporal_psd(omega, speed), rtol=1e-10)
    assert_allclose(u / u[:, [0]], np.exp(-1j * omega[:, None] * tau), atol=2e-3)
    assert_allclose(rate, s[:, None] * u, rtol=1e-9, atol=1e-12 * np.abs(rate).max())
