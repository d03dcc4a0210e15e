"""Tuning of Wang et al. 2022's LQR weights: the particle swarm and the fast local search."""

import json

import numpy as np
import pytest

from coupling.checks import ControlError
from coupling.device_lqr import lqr_device_gain, lqr_device_plant
from coupling.lqr_tuning import feedback_responses, lqr_weights_gain, tune_lqr_weights
from coupling.pseudo_excitation import feedback_response, pseudo_excitation_psd
from coupling.spectral import frequency_grid, rms_from_psd, track_input_psd
from coupling.state_space import with_state_feedback
from coupling.track import track_spectrum
from coupling.vehicle import vehicle_matrices
from studies.analyses.controller_tuning import tune_lqr
from studies.config import builtin_config
from studies.models.vehicle import build_vehicle
from studies.papers import WANG2022

SPEEDS = [200.0, 350.0]
FORM, INPUT_WEIGHT = "correct", 1e-12  # tune_device_weights' defaults
# Regression values: best eq. (37) objective of the 80 x 300 particle swarm (Wang et al. 2022's
# settings, coupling.lqr_swarm_tuning.tune_device_weights, seed 0) on Wang et al. 2022's
# SAIB vehicle at 200 and 350 km/h; printed by `python benchmarks/lqr_tuning.py`. Cached, not
# recomputed: one speed takes about 55 s, two exceed the 60 s a test may take. Best points found:
# (1e-6, 2.8e-4, 1e6) and (1e-6, 1.3e-4, 1e6).
SWARM_BEST = {200.0: 2.1667906808945165, 350.0: 2.178661617390126}


@pytest.fixture(scope="module")
def wang():
    matrices = vehicle_matrices(build_vehicle(builtin_config("wang2022")))
    plant = lqr_device_plant(matrices)
    x = matrices.vehicle.wheelset_x
    omega, _ = frequency_grid((0.3, 100.0), 2500)
    spectrum = track_spectrum("german_low")
    delays = [(x - x[0]) / (kmh / 3.6) for kmh in SPEEDS]
    psds = [track_input_psd(spectrum, omega, kmh / 3.6) for kmh in SPEEDS]
    start = [WANG2022["weights"]["SAIB"][WANG2022["speeds_kmh"].index(kmh)] for kmh in SPEEDS]
    responses = feedback_responses(plant, omega, delays)
    results = tune_lqr_weights(plant, responses, psds, FORM, INPUT_WEIGHT, start)
    return dict(matrices=matrices, plant=plant, omega=omega, delays=delays, psds=psds,
                responses=responses, results=results)


@pytest.mark.parametrize("k", [0, 1])
def test_local_search_matches_the_80_by_300_swarm_within_1_percent(wang, k):
    # the swarm spends 24 080 evaluations; the local search at most n_start + 2 + 120
    result = wang["results"][k]
    reference = SWARM_BEST[SPEEDS[k]]
    assert result.error is None
    assert result.objective <= 1.01 * reference, (result.objective, reference)
    assert result.evaluations <= 32 + 2 + 120


@pytest.mark.parametrize("k", [0, 1])
def test_tuned_weights_are_never_worse_than_the_paper_weights(wang, k):
    result = wang["results"][k]
    assert np.isfinite(result.start_objective) and result.start_error is None
    assert result.objective <= result.start_objective


@pytest.mark.parametrize("k", [0, 1])
def test_reported_objective_equals_an_independent_pem_evaluation(wang, k):
    # independent route: the design of studies.papers, the closed loop as a new state-space
    # model (its own eigen solve), PEM spectra and the project's quadrature. Both are exact
    # linear algebra on a system with cond(V) ~ 1e3: 1e-9 relative is far above the rounding
    result = wang["results"][k]
    plant, omega, psd, tau = wang["plant"], wang["omega"], wang["psds"][k], wang["delays"][k]
    gain = lqr_device_gain(None, result.weights, FORM, INPUT_WEIGHT, plant)
    closed = with_state_feedback(plant, gain)
    rms_closed = rms_from_psd(omega, pseudo_excitation_psd(closed, omega, psd, tau)[:, :3])
    rms_passive = rms_from_psd(omega, pseudo_excitation_psd(plant, omega, psd, tau)[:, :3])
    assert result.objective == pytest.approx(np.sum(rms_closed / rms_passive), rel=1e-9)


def test_gain_is_the_gain_of_the_papers_design(wang):
    # same arithmetic as studies.papers.lqr_device_design, hence the same bits
    plant = wang["plant"]
    weights = WANG2022["weights"]["SAIB"][3]
    np.testing.assert_array_equal(lqr_weights_gain(plant, weights, FORM, INPUT_WEIGHT),
                                  lqr_device_gain(None, weights, FORM, INPUT_WEIGHT, plant))


def test_modal_responses_equal_the_batched_solve(wang):
    # one eigendecomposition for all speeds against one linear solve per line; cond(V) ~ 1e3,
    # so both agree to ~1e-13 of the largest entry; 1e-10 leaves a wide margin
    fast = wang["responses"][1]
    slow = feedback_response(wang["plant"], wang["omega"], wang["delays"][1])
    for name in ("X_track", "X_force", "Y_track", "Y_force"):
        a, b = getattr(fast, name), getattr(slow, name)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * np.abs(b).max(), err_msg=name)


def test_a_speed_without_any_stabilising_design_reports_the_refusal(wang):
    # the correct form of acceleration outputs without an input weight has an invariant zero
    # at s = 0 (a static force accelerates nothing): every weight vector is refused
    results = tune_lqr_weights(wang["plant"], wang["responses"][:1], wang["psds"][:1],
                               "correct", 0.0, [WANG2022["weights"]["SAIB"][0]], n_start=4)
    (result,) = results
    assert result.weights is None and result.objective == np.inf
    assert result.start_objective == np.inf
    for error in (result.error, result.start_error):
        assert "invariant zero" in error
    with pytest.raises(ControlError, match="invariant zero"):
        lqr_weights_gain(wang["plant"], [1.0, 1.0, 1.0], "correct", 0.0)


def test_studies_wrapper_returns_json_ready_weights_per_speed():
    out = tune_lqr(builtin_config("wang2022"), "SAIB", speeds_kmh=[350.0])
    json.dumps(out, allow_nan=False)
    assert list(out["weights"]) == ["350"]
    assert out["paper_weights"]["350"] == WANG2022["weights"]["SAIB"][5]
    assert out["errors"] == [None] and out["paper_errors"] == [None]
    assert out["objective"]["tuned"][0] <= out["objective"]["paper"][0]


def test_weight_tuning_gives_the_same_swarm_on_local_processes():
    # the reference is the same swarm evaluated one particle after another in this process
    from coupling.lqr_swarm_tuning import tune_device_weights
    from studies.analyses.executor import executor

    matrices = vehicle_matrices(build_vehicle(builtin_config("wang2022")))
    kwargs = dict(n_particles=6, n_iterations=4, seed=3)
    serial = tune_device_weights(matrices, 350.0, **kwargs)
    with executor("local", workers=2) as ex:
        parallel = tune_device_weights(matrices, 350.0, map=ex.map, **kwargs)
    np.testing.assert_array_equal(parallel.best, serial.best)
    assert parallel.best_value == serial.best_value
