"""Reproduction of the seed papers (docs/papers.md has the full tables and the discussion)."""

import json

import numpy as np
import pytest

from coupling.control import ControlError
from coupling.vehicle import vehicle_matrices
from studies.cli import main
from studies.config import builtin_config
from studies.papers import WANG2022, khadanga, lqr_device_gain, wang2022
from studies.vehicle_model import build_vehicle


@pytest.fixture(scope="module")
def wang_paper():
    return wang2022("paper", time_domain=False)


@pytest.mark.parametrize("device", ["PT", "PIB"])
def test_table5_passive_sperling_within_10_percent_under_the_paper_convention(wang_paper, device):
    # Seed 000, Table 5, passive rows. The bar: 10 % per cell under the `paper`
    # convention. Measured: PT -8.6 .. +3.7 % (the worst is the suspect 260 km/h cell: the
    # paper's 290 and 320 km/h entries are identical), PIB +2.8 .. +8.2 %.
    ours = np.array(wang_paper["devices"][device]["sperling"])
    paper = np.array(WANG2022["sperling"][device])
    assert np.all(np.abs(ours / paper - 1) < 0.10), ours / paper - 1


def test_coupled_frequencies_include_the_prescribed_bending_modes(wang_paper):
    # The passive coupled model keeps modes near the prescribed 12.3 and 17 Hz (seed 000,
    # Table 1); the device and suspensions shift them by less than 5 %.
    f = np.array(wang_paper["devices"]["PT"]["coupled_frequencies_hz"])
    assert f.tolist() == sorted(f.tolist()) and len(f) == 9
    for target in (12.3, 17.0):
        assert np.min(np.abs(f / target - 1)) < 0.05


def test_seed000_200_kmh_weights_make_R_numerically_singular():
    # Table 2 at 200 km/h: q = (1e-6, 5.8941e4, 1e-6); the device force reaches the weighted
    # outputs only through 1/m_b and 1/m_3 (the pitch arm is zero at mid-body), so
    # R = q1/m_b^2 + q3/m_3^2 ~ 5e-14: the LQR must refuse rather than return garbage.
    matrices = vehicle_matrices(build_vehicle(builtin_config("wang2022")))
    with pytest.raises(ControlError, match="numerically singular"):
        lqr_device_gain(matrices, WANG2022["weights"]["SAIB"][0], form="paper")


def test_the_reproduction_reports_the_singular_cells_instead_of_numbers(wang_paper):
    saib = wang_paper["devices"]["SAIB"]
    assert saib["rms_mps2"][0] is None and "numerically singular" in saib["errors"][0]
    assert all(v is not None for v in saib["rms_mps2"][2:])


def test_khadanga_lqg_reduces_the_body_accelerations():
    result = khadanga()
    passive = np.array(result["devices"]["passive"]["rms"])
    active = np.array(result["devices"]["LQG"]["rms"])
    # the active suspension lowers mid-body and pitch accelerations at every speed, as seed
    # 001 reports (its 16 % and 28.6 % at an unstated speed)
    assert np.all(active[:, :2] < passive[:, :2])


def test_reproduce_command_writes_the_documented_json(tmp_path, capsys):
    out = tmp_path / "wang.json"
    assert main(["reproduce", "wang2022", "--no-time-domain", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["speeds_kmh"] == [200, 230, 260, 290, 320, 350]
    assert data["convention"] == "physical"
    for name in ("PT", "PIB", "SAT", "SAIB"):
        entry = data["devices"][name]
        assert {"rms_mps2", "sperling", "coupled_frequencies_hz"} <= set(entry)
        assert len(entry["rms_mps2"]) == 6
    out = tmp_path / "khadanga.json"
    assert main(["reproduce", "khadanga", "--json", str(out)]) == 0
    assert set(json.loads(out.read_text())["devices"]) == {"passive", "LQG"}


def test_a_pure_damping_law_is_fully_realisable():
    # f = -c_extra v_rel is a passive damper: it never injects power (share 0), and clipping
    # it changes nothing; the clipped run holds the force over each 2 ms step (zero-order
    # hold) where the linear run is exact, which alone leaves a 1e-4 difference: rel 1e-3
    from coupling.state_space import acceleration, device_stroke_rate, vehicle_state_space
    from coupling.track import track_spectrum
    from studies.papers import realisability

    matrices = vehicle_matrices(build_vehicle(builtin_config("wang2022")))
    system = vehicle_state_space(matrices, [acceleration(12.25), device_stroke_rate(0)],
                                 matrices.actuator_matrix("device", [0]))
    gain = 5000.0 * system.C[[1]]
    result = realisability(system, gain, [1], track_spectrum("german_low"),
                           matrices.vehicle.wheelset_x, 250.0, length=400.0)
    assert result["power_injection_share"] == [0.0]
    assert result["clipped_rms_mps2"] == pytest.approx(result["linear_rms_mps2"], rel=1e-3)


def test_bogie_pitch_and_antisymmetric_modes_are_uncontrollable_from_a_mid_body_device():
    # The device force acts on the carbody at mid-body: it cannot move the bogie pitch (the
    # secondary suspension joins the bogie at its centre) nor, for this symmetric vehicle, any
    # antisymmetric mode. Bogie pitch, closed form: I_t th'' + 2 c_p l_w^2 th' + 2 k_p l_w^2 th
    # = 0, so lambda = -a/2 +/- j sqrt(b - a^2/4), a = 2 c_p l_w^2 / I_t, b = 2 k_p l_w^2 / I_t.
    from studies.papers import lqr_device_plant, modal_controllability

    matrices = vehicle_matrices(build_vehicle(builtin_config("wang2022")))
    plant = lqr_device_plant(matrices)
    result = modal_controllability(plant.A, plant.B_control)
    assert not result["controllable"] and result["stabilisable"]
    assert len(result["uncontrollable_eigenvalues"]) == 10  # 18 states, 8 controllable
    a, b = 2 * 2e4 * 1.25**2 / 1200.0, 2 * 2e6 * 1.25**2 / 1200.0
    pitch = complex(-a / 2, np.sqrt(b - a**2 / 4))
    found = [complex(*e) for e in result["uncontrollable_eigenvalues"]]
    # two bogies, each with a conjugate pair; eig() to 1e-10 relative
    assert sum(abs(e - pitch) < 1e-8 * abs(pitch) for e in found) == 2


def test_weight_tuning_gives_the_same_swarm_on_local_processes():
    # the reference is the same swarm evaluated one particle after another in this process
    from studies.executor import executor
    from studies.tuning import tune_device_weights
    from studies.vehicle_model import build_vehicle

    matrices = vehicle_matrices(build_vehicle(builtin_config("wang2022")))
    kwargs = dict(n_particles=6, n_iterations=4, seed=3)
    serial = tune_device_weights(matrices, 350.0, **kwargs)
    with executor("local", workers=2) as ex:
        parallel = tune_device_weights(matrices, 350.0, map=ex.map, **kwargs)
    np.testing.assert_array_equal(parallel.best, serial.best)
    assert parallel.best_value == serial.best_value
