"""Reproduction of the papers (docs/papers.md has the full tables and the discussion)."""

import json
from pathlib import Path

import numpy as np
import pytest

from coupling.checks import ControlError
from coupling.device_lqr import lqr_device_design, lqr_device_plant
from coupling.parameters import Device
from coupling.state_space import acceleration, vehicle_state_space
from coupling.vehicle import vehicle_matrices
from studies.cli import main
from studies.config import builtin_config
from studies.models.vehicle import build_vehicle
from studies.papers import PT_DEVICE, WANG2022, wang2022


@pytest.fixture(scope="module")
def wang_paper():
    return wang2022("paper", time_domain=False)


# Wang et al. 2022, Table 5 (Sperling), `paper` convention, LQR as printed (no cross term).
# Per cell: |ours / paper - 1| <= tolerance, the measured error rounded up to the next 0.5 %
# (at least 1 %). Measured (docs/papers.md, "Table 5"):
#   PT   +3.3  +0.6  -8.9  -2.6  +0.3  -3.3 %: ours rises smoothly with speed, the paper's row
#        does not (its 260 km/h cell is 8.6 % above the mean of its neighbours, its 290 and
#        320 km/h cells are identical): the residual is the paper's scatter;
#   PIB  +2.2  +6.4  +7.0  +5.7  +5.7  +8.0 % and
#   SAIB +4.1  +9.3  +8.4  +8.3  +8.0  +8.5 %: systematic; the authors' own model (the appendix
#        matrices with their misprints, eq. (6)'s roots, tests/test_wang2022_appendix.py)
#        accounts for 0.3-1.1 % (PIB) and 0.4-1.2 % (SAIB at 260-350 km/h) of it, the rest is
#        not identified.
# SAT is not compared: with Table 4's weights (q1 = 1e-6) the LQR leaves PT's Sperling index
# within 0.2 % on our model and on the authors', where the paper's SAT row is 1-18 % below PT.
TABLE5_TOLERANCE = {
    "PT": [0.035, 0.01, 0.09, 0.03, 0.01, 0.035],
    "PIB": [0.025, 0.065, 0.075, 0.06, 0.06, 0.085],
    "SAIB": [0.045, 0.095, 0.085, 0.085, 0.085, 0.09],
}


@pytest.mark.parametrize("device", ["PT", "PIB", "SAIB"])
def test_table5_sperling_per_cell_under_the_paper_convention(wang_paper, device):
    ours = np.array(wang_paper["devices"][device]["sperling"], dtype=float)
    paper = np.array(WANG2022["sperling"][device])
    error = ours / paper - 1
    assert np.all(np.abs(error) <= TABLE5_TOLERANCE[device]), np.round(100 * error, 2)


def test_sat_is_not_comparable_table4_weights_leave_pt_unchanged(wang_paper):
    # why Table 5's SAT row is not compared: with Table 4's weights the LQR force changes PT's
    # Sperling index by less than 0.2 % (measured 0.02-0.17 %), while the paper's SAT row is
    # 1-18 % below its PT row; no tolerance on our side could make the two agree
    sat = np.array(wang_paper["devices"]["SAT"]["sperling"])
    pt = np.array(wang_paper["devices"]["PT"]["sperling"])
    assert np.all(np.abs(sat / pt - 1) < 0.002)
    paper = np.array(WANG2022["sperling"]["SAT"]) / np.array(WANG2022["sperling"]["PT"]) - 1
    assert paper.max() < -0.01 and paper.min() < -0.18


def test_coupled_frequencies_include_the_prescribed_bending_modes(wang_paper):
    # The passive coupled model keeps modes near the prescribed 12.3 and 17 Hz (Wang et al. 2022,
    # Table 1); the device and suspensions shift them by less than 5 %.
    f = np.array(wang_paper["devices"]["PT"]["coupled_frequencies_hz"])
    assert f.tolist() == sorted(f.tolist()) and len(f) == 9
    for target in (12.3, 17.0):
        assert np.min(np.abs(f / target - 1)) < 0.05


@pytest.fixture(scope="module")
def saib_matrices():
    return vehicle_matrices(build_vehicle(builtin_config("wang2022")))


def test_lqr_bounce_output_is_the_rigid_bounce_acceleration(saib_matrices):
    # Wang et al. 2022 eq. (26) weighs z_b'', the rigid-body bounce of its eq. (8), not the
    # mid-body acceleration. Independent construction from M q'' + C q' + K q = B_f F:
    # z_b'' = e^T M^-1 (-K q - C q' + B_f F) with e selecting z_b. Both routes invert the same M
    # (condition ~1e7): 1e-12 of the row's norm is rounding.
    m = saib_matrices
    plant = lqr_device_plant(m)
    B_f = m.actuator_matrix("device", [0])
    e = np.zeros(m.n_q)
    e[m.index("z_b")] = 1.0
    row = np.linalg.solve(m.M.T, e)  # e^T M^-1
    C_ref = np.concatenate([-row @ m.K, -row @ m.C])
    assert plant.outputs[0] == "bounce_acceleration"
    np.testing.assert_allclose(plant.C[0], C_ref, rtol=0, atol=1e-12 * np.abs(C_ref).max())
    np.testing.assert_allclose(plant.D_control[0], row @ B_f, rtol=1e-12)
    # the mid-body acceleration adds the modal terms sum_i Y_i(L/2) q_i'' (Y_3(L/2) = -1.216)
    L = m.vehicle.carbody.length
    mid = vehicle_state_space(m, [acceleration(L / 2)], B_f)
    shapes = m.vehicle.carbody.shapes_at([L / 2])[:, 0]
    modal = sum(Y * np.linalg.solve(m.M.T, m.unit_row(f"q_{i + 1}"))
                for i, Y in enumerate(shapes))
    np.testing.assert_allclose(mid.C[0] - plant.C[0],
                               np.concatenate([-modal @ m.K, -modal @ m.C]),
                               rtol=0, atol=1e-12 * np.abs(C_ref).max())
    assert np.abs(mid.C[0] - plant.C[0]).max() > 0.1 * np.abs(C_ref).max()


@pytest.mark.parametrize("speed", [0, 1])
def test_saib_designs_at_200_and_230_kmh_pass_the_riccati_and_stability_checks(
        saib_matrices, speed):
    # Table 2 at 200 and 230 km/h: q = (1e-6, 5.8941e4 | 1e6, 1e-6). R = q1 d1^2 + q3 d3^2 with
    # d = D_y of the bounce and device rows (the pitch arm is zero at mid-body): 1.88e-14 1/N^2.
    # Refused before for that size alone; the design passes the solver's checks: relative
    # Riccati residual <= 1e-8 (observed 1.6e-15 and 2.7e-14) and a stable closed loop
    # (observed max Re = -0.571 1/s).
    weights = WANG2022["weights"]["SAIB"][speed]
    design = lqr_device_design(saib_matrices, weights, "paper")
    d = lqr_device_plant(saib_matrices).D_control[:, 0]
    assert design.R == pytest.approx(weights[0] * d[0] ** 2 + weights[2] * d[2] ** 2, rel=1e-12)
    assert design.R < 2e-14
    assert design.riccati_residual < 1e-8
    assert design.max_real_eigenvalue < 0
    # independent reference: the force cannot move the pitch of this symmetric vehicle (10
    # uncontrollable modes, test below) and Q has no cross weight between the symmetric and
    # antisymmetric motions, so the gain cannot depend on q2. Without q2 the design is well
    # conditioned (S 1e4 times smaller); measured agreement 3e-8 (200) and 7e-6 (230 km/h),
    # the rounding of the q2 block of S; 1e-4 leaves a factor of 13
    reference = lqr_device_design(saib_matrices, [weights[0], 0.0, weights[2]], "paper")
    np.testing.assert_allclose(design.gain, reference.gain,
                               rtol=0, atol=1e-4 * np.abs(reference.gain).max())


def test_control_doc_quotes_the_lqr_feedthrough_and_R_of_the_code(saib_matrices):
    # docs/control.md quotes D_y of the LQR outputs and R of Table 2's 200 km/h weights; they
    # are computed here from the code's matrices. PT has the closed form D_y = [1/m_b, 0,
    # -1/m_3] (no inerter: the force only meets the two masses), to rounding
    doc = (Path(__file__).parents[1] / "docs" / "control.md").read_text()
    pib = saib_matrices.vehicle.devices[0]
    pt = Device(x=pib.x, mass=pib.mass, **PT_DEVICE)
    d_pt = lqr_device_plant(vehicle_matrices(build_vehicle(builtin_config("wang2022"),
                                                           devices=[pt]))).D_control[:, 0]
    np.testing.assert_allclose(d_pt, [1 / 29000.0, 0.0, -1 / 4500.0], rtol=1e-12, atol=1e-20)
    d_pib = lqr_device_plant(saib_matrices).D_control[:, 0]
    q = WANG2022["weights"]["SAIB"][0]
    R = q[0] * d_pib[0] ** 2 + q[2] * d_pib[2] ** 2
    for value in (*d_pt[[0, 2]], *d_pib[[0, 2]], R):
        assert f"{value:.3e}" in doc, f"{value:.3e} not quoted in docs/control.md"


def test_an_unsolvable_design_is_still_refused(saib_matrices):
    # the correct form (with the cross term) of acceleration outputs without an input weight
    # has an invariant zero at s = 0 (a static force accelerates nothing): no stabilising
    # solution exists, and the refusal names the check
    with pytest.raises(ControlError, match="no stabilising Riccati solution: .*invariant zero"):
        lqr_device_design(saib_matrices, WANG2022["weights"]["SAIB"][5], "correct", 0.0)


def test_the_reproduction_reports_every_saib_cell_with_its_checks(wang_paper):
    saib = wang_paper["devices"]["SAIB"]
    assert saib["errors"] == [None] * 6
    assert all(v is not None for v in saib["rms_mps2"])
    assert max(saib["riccati_residual"]) < 1e-8
    assert max(saib["closed_loop_max_real_1_per_s"]) < 0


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
    from coupling.device_lqr import lqr_device_plant
    from studies.papers import modal_controllability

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

