"""Khadanga and Lee: Table III as the paper computed it, Table I's labels, the LQG.

docs/papers.md ("Khadanga and Lee") has the tables these tests check and the hypotheses that
were tried.
"""

from dataclasses import replace

import numpy as np
import pytest

from coupling.ride import ride_study
from coupling.state_space import StateSpace, with_state_feedback
from coupling.track import fra_spectrum
from coupling.track_model import augment_with_track, stationary_rms, track_model
from coupling.vehicle import vehicle_matrices
from studies.config import builtin_config
from studies.models.vehicle import build_vehicle
from studies.papers import (
    KHADANGA,
    KHADANGA_FORCE_WEIGHT,
    KHADANGA_Q0,
    KHADANGA_TABLE3_SPEED,
    khadanga,
    khadanga_lqg,
    khadanga_plant,
)

DESIGN = fra_spectrum(6, Omega_r=0.0206)  # the design spectrum of studies.papers.khadanga
PRINTED = np.array(KHADANGA["passive"])
# half a unit in the last printed digit of each Table III value (2.4569, 0.2810, 0.0278, 0.0264)
PRINTING = np.array([0.5e-4, 0.5e-4, 0.5e-4, 0.5e-4])


@pytest.fixture(scope="module")
def paper_reading():
    return khadanga("paper")


@pytest.fixture(scope="module")
def physical():
    return khadanga(time_domain=False)


def _design_rms(config, vertical="bounce", speed=KHADANGA_TABLE3_SPEED):
    """Passive RMS of the four Table III outputs on the design model (Pade 2, Lyapunov)."""
    vehicle = build_vehicle(config)
    plant = khadanga_plant(vehicle_matrices(vehicle), vertical)
    return stationary_rms(plant, track_model(DESIGN, speed, vehicle.wheelset_x, 2))[:4]


def _spread(rms):
    """max / min - 1 of printed / computed over the four outputs: 0 for one common factor."""
    ratio = PRINTED / rms
    return ratio.max() / ratio.min() - 1


def test_table3_passive_row_is_one_factor_times_the_design_model_at_219_m_per_s(paper_reading):
    # Khadanga and Lee, Table III, passive column, against the paper's own design model
    # (second-order shaping filter, second-order Pade delays, rigid bounce acceleration,
    # stationary covariance) at 219.2 m/s. One factor, taken from the vertical acceleration
    # (the value printed with the most digits), must give the other three printed values to
    # their printing precision, half a unit in the last digit (0.02 % of the pitch, 0.18-0.19 %
    # of the travels); measured: within 0.2e-4 for all three.
    ours = np.array(paper_reading["devices"]["passive"]["rms"][0])
    factor = PRINTED[0] / ours[0]
    assert np.all(np.abs(factor * ours - PRINTED) <= PRINTING), factor * ours - PRINTED
    assert paper_reading["paper_over_ours"] == pytest.approx(PRINTED / ours, rel=1e-15)
    # regression (this computation, docs/papers.md): the common factor, which no single unit
    # error we tried explains; to 1e-4, a tenth of the printing precision of the pitch value
    assert factor == pytest.approx(5.3739, abs=1e-4)


def test_table3_speed_is_pinned_by_the_ratio_of_pitch_to_vertical_acceleration():
    # d(pitch/vertical)/dv is about 0.29 % per m/s near 219 m/s, so 1 m/s either side already
    # moves the pitch value by more than its printing precision (0.02 %): the speed is
    # determined to well under 1 m/s given the model.
    config = builtin_config("khadanga")
    for speed in (KHADANGA_TABLE3_SPEED - 1.0, KHADANGA_TABLE3_SPEED + 1.0):
        ours = _design_rms(config, speed=speed)
        pitch = PRINTED[0] / ours[0] * ours[1]
        assert abs(pitch - PRINTED[1]) > 4 * PRINTING[1], (speed, pitch)


def test_table3_does_not_reproduce_with_the_bending_in_the_vertical_acceleration():
    # The same design model and speed with the mid-body acceleration (rigid bounce plus the
    # 8.5 Hz bending at mid-body) instead of the rigid bounce: the vertical ratio leaves the
    # others by 15 % (4.67 against 5.37), 300 times the spread of the bounce reading (0.05 %).
    config = builtin_config("khadanga")
    assert _spread(_design_rms(config, "bounce")) < 1e-3
    assert _spread(_design_rms(config, "mid-body")) > 0.10


def test_table3_does_not_reproduce_with_the_physical_evaluation():
    # carbody's default evaluation (exact delays, the plain FRA class 6 spectrum, 0.3-100 Hz,
    # mid-body acceleration) at the same speed: the four ratios spread by 91 % (with
    # Omega_r = 0.0206 rad/m, the best speed over 40-1400 km/h, 218 km/h, still leaves 36 %,
    # docs/papers.md).
    config = builtin_config("khadanga")
    vehicle = build_vehicle(config)
    plant = khadanga_plant(vehicle_matrices(vehicle), "mid-body")
    result = ride_study(plant, vehicle.wheelset_x, fra_spectrum(6), [KHADANGA_TABLE3_SPEED * 3.6])
    assert _spread(result.rms[0, :4]) > 0.5


@pytest.mark.parametrize(
    ("bogies", "at_least"),
    [
        # Table I reads "C_s, C_p: damping coefficient of primary and secondary": 113 000 N s/m
        # primary, 78 400 N s/m secondary (spread 44 % at 219.2 m/s, 38 % at the best speed)
        (dict(primary_damping=113000.0, secondary_damping=78400.0), 0.30),
        # "K_s, K_p: spring stiffness of primary and secondary": 355 900 N/m primary,
        # 2.37e6 N/m secondary (spread 97 %, 87 % at the best speed)
        (dict(primary_stiffness=355900.0, secondary_stiffness=2.37e6), 0.80),
    ],
)
def test_table1_labels_read_literally_do_not_reproduce_table3(bogies, at_least):
    # Against the 0.05 % spread of the reading of eqs. (8)-(15) (K_s, C_s secondary), which is
    # what studies/config/defaults/khadanga.yaml uses.
    config = builtin_config("khadanga")
    vc = config.vehicle
    swapped = replace(config, vehicle=replace(vc, bogies=replace(vc.bogies, **bogies)))
    assert _spread(_design_rms(config)) < 1e-3
    assert _spread(_design_rms(swapped)) > at_least


def test_lqg_lowers_the_cost_it_was_designed_for_below_the_passive_one():
    # What optimality guarantees, and all it guarantees: on its design model the LQG
    # minimises E[z^T Q0 z + R_u |u|^2] over every causal output feedback, u = 0 included, so
    # its cost (here without the sensor noise, which only adds) is below the passive cost at
    # every speed, the paper's 219.2 m/s included. The reference is the passive cost by the
    # same Lyapunov equation; an inequality, no tolerance. Single outputs have no such bound.
    config = builtin_config("khadanga")
    vehicle = build_vehicle(config)
    matrices = vehicle_matrices(vehicle)
    for vertical, speed in [("mid-body", kmh / 3.6) for kmh in config.track.speeds_kmh] + [
        ("bounce", KHADANGA_TABLE3_SPEED)
    ]:
        plant = khadanga_plant(matrices, vertical)
        track = track_model(DESIGN, speed, vehicle.wheelset_x, 2)
        augmented, gain = khadanga_lqg(plant, track)
        passive = stationary_rms(plant, track)
        closed = stationary_rms(with_state_feedback(augmented, gain), track)
        J_passive = KHADANGA_Q0 @ passive[:4] ** 2
        J_lqg = KHADANGA_Q0 @ closed[:4] ** 2 + KHADANGA_FORCE_WEIGHT * np.sum(closed[-2:] ** 2)
        assert J_lqg < J_passive, (vertical, speed, J_lqg / J_passive)


def test_regression_lqg_improvements(physical, paper_reading):
    # Regression (this computation, tabulated in docs/papers.md to 0.1 percentage point):
    # our LQG's improvements (100 (1 - active/passive)) in vertical and pitch acceleration and
    # front and rear travel, tolerance half that last digit. Khadanga and Lee's 16 % and
    # 28.6 % (Table III) are not comparable: they belong to weights Q, R, sensors and noise
    # the paper does not give (docs/papers.md). The physical claim both share, that the
    # accelerations fall, is asserted first.
    physical_improvement = np.array(physical["devices"]["LQG"]["improvement_percent"])
    paper_improvement = np.array(paper_reading["devices"]["LQG"]["improvement_percent"])
    assert np.all(physical_improvement[:, :2] > 0) and np.all(paper_improvement[:, :2] > 0)
    expected = [[34.7, 36.8, -17.8, 10.8], [50.0, 43.5, -18.7, 9.5], [46.0, 50.1, -19.1, 5.0],
                [7.7, 53.1, -19.4, 0.1]]  # 200, 250, 300, 350 km/h
    np.testing.assert_allclose(physical_improvement, expected, atol=0.05)
    np.testing.assert_allclose(paper_improvement, [[47.5, 55.4, -17.7, -15.6]], atol=0.05)


def test_the_paper_reading_rejects_an_unknown_convention():
    with pytest.raises(ValueError, match="convention must be one of"):
        khadanga("seed")


def _static_system(n_w, rows):
    """A system without states whose outputs are track profiles: y = D_track u."""
    D = np.zeros((len(rows), n_w))
    D[np.arange(len(rows)), rows] = 1.0
    empty = np.zeros((0, 0))
    return StateSpace(A=empty, B_track=np.zeros((0, n_w)), B_rate=np.zeros((0, n_w)),
                      B_control=np.zeros((0, 0)), C=np.zeros((len(rows), 0)), D_track=D,
                      D_rate=np.zeros((len(rows), n_w)), D_control=np.zeros((len(rows), 0)),
                      outputs=tuple(f"profile {w + 1}" for w in rows))


def test_stationary_rms_of_the_profiles_is_the_spectrum_variance():
    # Closed form: the shaping filter's variance is integral_0^inf S(Omega) dOmega
    # (TrackSpectrum.band_variance), and a Pade delay is all-pass, so every wheelset's
    # profile has that variance. Tolerance 1e-10: a Lyapunov solve of a 10-state, well
    # balanced system (measured 9e-16).
    x = build_vehicle(builtin_config("khadanga")).wheelset_x
    track = track_model(DESIGN, 60.0, x, 2)
    rms = stationary_rms(_static_system(4, [0, 1, 2, 3]), track)
    np.testing.assert_allclose(rms, np.sqrt(DESIGN.band_variance(0.0, np.inf)), rtol=1e-10)


def test_stationary_rms_equals_the_integral_of_the_output_psd():
    # Independent computation: the one-sided PSD of y = C xi driven by unit-intensity noise is
    # |C (j omega - A)^-1 G|^2 / pi (docs/track.md); its integral by the trapezoidal rule on
    # 40 000 log-spaced lines over 1e-3..1e4 rad/s, for the mid-body acceleration and the
    # front secondary deflection. Measured 1.3e-8 relative (1.3e-9 on 2e5 lines over
    # 1e-5..1e6 rad/s: the error is the grid's); tolerance 1e-6.
    vehicle = build_vehicle(builtin_config("khadanga"))
    plant = khadanga_plant(vehicle_matrices(vehicle))
    track = track_model(DESIGN, 250 / 3.6, vehicle.wheelset_x, 2)
    A, G, _, C, _ = augment_with_track(plant, track)
    rows = [0, 2]
    omega = np.geomspace(1e-3, 1e4, 40000)
    lam, V = np.linalg.eig(A)
    modal = np.linalg.solve(V, G)[:, 0]
    H = (C[rows] @ V) @ (modal[:, None] / (1j * omega[None, :] - lam[:, None]))
    psd = np.abs(H) ** 2 / np.pi
    integral = np.sqrt(np.trapezoid(psd, omega, axis=1))
    np.testing.assert_allclose(stationary_rms(plant, track)[rows], integral, rtol=1e-6)


def test_stationary_rms_refuses_an_unstable_system():
    x = build_vehicle(builtin_config("khadanga")).wheelset_x
    track = track_model(DESIGN, 60.0, x, 2)
    system = _static_system(4, [0])
    unstable = replace(system, A=np.array([[0.5]]), B_track=np.zeros((1, 4)),
                       B_rate=np.zeros((1, 4)), B_control=np.zeros((1, 0)), C=np.zeros((1, 1)))
    with pytest.raises(ValueError, match="no stationary response"):
        stationary_rms(unstable, track)


def test_reproduce_command_with_the_paper_convention(tmp_path, capsys):
    import json

    from studies.cli import main

    out = tmp_path / "khadanga.json"
    assert main(["reproduce", "khadanga", "--convention", "paper", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["speeds_kmh"] == [pytest.approx(KHADANGA_TABLE3_SPEED * 3.6)]
    assert data["outputs"][0] == "bounce acceleration"
    assert "printed / ours, passive:  5.3739" in capsys.readouterr().out
