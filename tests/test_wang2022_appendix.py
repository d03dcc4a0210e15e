"""Wang et al. 2022's appendix model against the pipeline, and its printed gains (eq. (A5))."""

import dataclasses

import numpy as np
import pytest

from coupling.device_lqr import lqr_device_plant
from coupling.parameters import Device
from coupling.pseudo_excitation import pseudo_excitation_psd
from coupling.ride import ride_study
from coupling.spectral import frequency_grid, track_input_psd
from coupling.state_space import with_state_feedback
from coupling.track import track_spectrum
from coupling.vehicle import vehicle_matrices
from fem.closed_forms import euler_bernoulli_mode_shapes, free_free_roots
from studies.config import builtin_config
from studies.models.vehicle import build_vehicle
from studies.papers import PT_DEVICE, SPEEDS, WANG2022, wang2022
from studies.papers.wang2022_appendix import (
    EFFECTIVELY_ZERO,
    MISPRINTS,
    PRINTED_GAIN_350,
    appendix_gain,
    appendix_model,
    mode_shape_constants,
)

WEIGHTS_350 = WANG2022["weights"]["SAIB"][5]  # Table 2: (9.9971e5, 1e6, 3.0070e4)
SIGNIFICANT = [i for i in range(18) if i not in EFFECTIVELY_ZERO]


def test_mode_shape_constants_with_the_exact_roots_are_the_closed_form_shapes():
    # eq. (2) with x in its last bracket is the free-free shape (paper normalisation, Y(0) = 2);
    # both evaluate the same formula, fem.closed_forms overflow-free: rounding only
    x = np.array([3.5, 21.0, 12.25])
    np.testing.assert_allclose(mode_shape_constants(24.5, x, free_free_roots(2)),
                               euler_bernoulli_mode_shapes(x, 2, 24.5), rtol=1e-10, atol=1e-12)


def test_appendix_model_without_misprints_is_the_pipeline_vehicle():
    # the transcription of (A1)-(A3) against the pipeline's assembly from the components
    # (coupling.vehicle), same shapes (exact roots): equal to rounding once the modal rows 3-4,
    # divided by m_b in the paper, are multiplied back
    model = appendix_model(misprints=(), lambdas=free_free_roots(2))
    m = vehicle_matrices(build_vehicle(builtin_config("wang2022")))
    scale = np.ones(9)
    scale[2:4] = m.vehicle.carbody.mass
    for ours, theirs in ((m.M, model.M), (m.C, model.C), (m.K, model.K)):
        np.testing.assert_allclose(scale[:, None] * theirs, ours, rtol=0,
                                   atol=1e-12 * np.abs(ours).max())
    np.testing.assert_allclose(scale * model.B1, m.actuator_matrix("device", [0])[:, 0],
                               rtol=1e-12, atol=1e-14)  # Y_4(L/2) = 0 to rounding
    np.testing.assert_allclose(model.E_k, m.E_k, rtol=1e-15)
    np.testing.assert_allclose(model.E_c, m.E_c, rtol=1e-15)


def test_printed_350_kmh_gain_is_reproduced_within_1_percent_per_significant_element():
    # Wang et al. 2022 eq. (A5), 350 km/h, Table 2's weights, the paper's LQR (no cross term,
    # rigid-bounce output) on its appendix model with its printed entries and eq. (6)'s roots.
    # Tolerance 1 % per significant element; measured: 0.97 % (z_2'), 0.93 % (z_1'), 0.68 %
    # (z_1), 0.57 % (z_2), the others <= 0.39 %, k9 = (sqrt 2 - 1) k_3 to 2.5e-6 (the printed
    # 66604.88 against 66604.71). The effectively zero elements (bogie pitch: printed 1e-12 ..
    # 1e-15; theta_b, q_4 and their rates: below 2e-4 of the force, last test) are not
    # compared: ours are 58.1, 36 734, 91.9, 46.5 against the printed -20.10, 22 692, 89.61,
    # 60.58.
    k = appendix_gain(WEIGHTS_350)
    error = k / PRINTED_GAIN_350 - 1
    assert np.abs(error[SIGNIFICANT]).max() < 0.01, np.round(100 * error, 3)
    # bogie pitch and its rate: uncontrollable, zero to rounding here as in the paper
    assert np.abs(k[[5, 7, 14, 16]]).max() < 1e-9 * np.abs(k).max()


@pytest.mark.parametrize("correct", ["mass_row_3", "bogie_rows", "roots"])
def test_the_reproduction_needs_the_printed_entries_and_roots(correct):
    # with M's row 3, or the bogie rows of C and K, as the equations of motion give them, or
    # with the exact roots 4.7300, 7.8532 for eq. (6)'s 3 pi / 2, 5 pi / 2, the significant
    # gains miss the printed ones by 70 %, 13 % and 10 % (measured): these misprints and the
    # approximate roots were in the computation, not only in the print
    misprints = [name for name in MISPRINTS if name != correct]
    lambdas = free_free_roots(2) if correct == "roots" else (1.5 * np.pi, 2.5 * np.pi)
    k = appendix_gain(WEIGHTS_350, appendix_model(misprints=misprints, lambdas=lambdas))
    assert np.abs(k[SIGNIFICANT] / PRINTED_GAIN_350[SIGNIFICANT] - 1).max() > 0.05


def test_the_effectively_zero_gains_carry_less_than_1e_3_of_the_force():
    # share_i = |k_i| RMS(x_i) / RMS(F) for the printed gain on the pipeline's vehicle (same
    # coordinates and signs; F = -K x with the paper's B, so our force is +K x), 350 km/h,
    # physical convention. Measured: the eight effectively zero elements <= 1.7e-4 (theta_b'),
    # the ten significant >= 0.04 (z_1): the 1e-3 line falls in a gap of 200
    m = vehicle_matrices(build_vehicle(builtin_config("wang2022")))
    plant = lqr_device_plant(m)
    n = plant.n_states
    states = dataclasses.replace(plant, C=np.eye(n), D_track=np.zeros((n, 4)),
                                 D_rate=np.zeros((n, 4)), D_control=np.zeros((n, 1)),
                                 outputs=tuple(range(n)))
    closed = with_state_feedback(states, -PRINTED_GAIN_350[None, :])
    omega, d_omega = frequency_grid((0.3, 100.0), 2500)
    v, x = 350.0 / 3.6, m.vehicle.wheelset_x
    psd = pseudo_excitation_psd(closed, omega, track_input_psd(
        track_spectrum("german_low"), omega, v, "physical"), (x - x[0]) / v)
    rms = np.sqrt(np.sum(psd, axis=0) * d_omega)
    share = np.abs(PRINTED_GAIN_350) * rms[:n] / rms[n]
    assert share[list(EFFECTIVELY_ZERO)].max() < 1e-3
    assert share[SIGNIFICANT].min() > 1e-2


@pytest.fixture(scope="module")
def pipeline_sperling():
    result = wang2022("paper", time_domain=False)
    return {name: np.array(result["devices"][name]["sperling"]) for name in ("PT", "PIB", "SAIB")}


def _sperling(system, speeds=SPEEDS):
    x = build_vehicle(builtin_config("wang2022")).wheelset_x
    return ride_study(system, x, track_spectrum("german_low"), speeds, (0.3, 100.0), 2500,
                      "paper").sperling[:, 0]


@pytest.mark.parametrize("name", ["PT", "PIB"])
def test_table5_of_the_authors_model(pipeline_sperling, name):
    # without misprints and with the exact roots the appendix model is the pipeline's vehicle,
    # so its Table 5 row is the reproduction's (rounding of two assemblies: 1e-10). As the
    # authors built it, the passive rows change by -0.1 .. +0.0 % (PT) and -1.1 .. -0.2 % (PIB,
    # measured): their model explains at most 1.1 % of the +2 .. +8 % PIB residual
    device = {"PT": Device(x=12.25, mass=4500.0, **PT_DEVICE), "PIB": None}[name]
    exact = appendix_model(misprints=(), lambdas=free_free_roots(2), device=device)
    np.testing.assert_allclose(_sperling(exact.ride_system()), pipeline_sperling[name],
                               rtol=1e-10)
    change = _sperling(appendix_model(device=device).ride_system()) / pipeline_sperling[name] - 1
    bounds = {"PT": (-0.002, 0.001), "PIB": (-0.012, -0.001)}[name]
    assert np.all((bounds[0] < change) & (change < bounds[1])), np.round(100 * change, 2)


def test_table5_saib_with_the_authors_controller(pipeline_sperling):
    # the SAIB closed loop of the authors' model (its gain, eqs. (26)-(32)) at 260-350 km/h,
    # where Table 2's weights weigh the body: 0.5-1.3 % below the reproduction (measured),
    # about a tenth of the +8 % residual. At 200 and 230 km/h the same design on the authors'
    # model gives an index of 21-25: Table 2's pitch-only weights there, on a model whose
    # pitch the force can move, are not what the paper computed its Table 5 with.
    model = appendix_model()
    ours = []
    for kmh, weights in zip(SPEEDS[2:], WANG2022["weights"]["SAIB"][2:], strict=True):
        closed = with_state_feedback(model.ride_system(), appendix_gain(weights, model)[None])
        ours.append(_sperling(closed, [kmh])[0])
    change = np.array(ours) / pipeline_sperling["SAIB"][2:] - 1
    assert np.all((-0.015 < change) & (change < -0.004)), np.round(100 * change, 2)
