"""The chain FE -> reduced file -> vehicle -> comfort, checked against the closed-form carbody.

Reference: coupling.parameters.beam_modal_carbody, the free-free Euler-Bernoulli modes of a
uniform beam in closed form, with prescribed frequencies (Wang et al. 2022's 12.3 and 17 Hz,
which no uniform beam has: the reduced body is "tuned" by giving its two vertical bending modes
those frequencies, the shapes stay its own).
"""

import dataclasses

import numpy as np
import pytest

from coupling.parameters import Bogie, Device, Suspension, Vehicle, beam_modal_carbody
from coupling.reduced_carbody import reduced_modal_carbody
from coupling.ride import ride_study
from coupling.state_space import (
    acceleration,
    device_stroke,
    secondary_deflection,
    vehicle_state_space,
)
from coupling.track import track_spectrum
from coupling.vehicle import vehicle_matrices
from fem.closed_forms import euler_bernoulli_mode_shapes
from reduction.attachment import suspension_points
from reduction.basis import modal_damping, select_modes
from reduction.export import ReducedBody, read_reduced, write_reduced
from reduction.reduce import floor_line_points, reduce_body
from studies.config import parse_config
from studies.models.modes import modal_analysis

L, MASS = 24.5, 29000.0
BOGIE_X = (L / 2 - 8.75, L / 2 + 8.75)
DEVICE_X = (L / 2 + 1.3,)
TUNED_HZ = np.array([12.3, 17.0])
ZETA = 0.015
# a device hanging on one section (hanger_dx = 0), as the closed-form model idealises it
POINTS = suspension_points(BOGIE_X, 1.0, 0.0, DEVICE_X, hanger_dx=0.0) + floor_line_points(
    L, (L / 2, *BOGIE_X, *DEVICE_X))


def vehicle(carbody):
    bogies = tuple(Bogie(x, 2200.0, 1200.0, 1.25, Suspension(2.0e6, 2.0e4),
                         Suspension(2.6e5, 2.0e4)) for x in BOGIE_X)
    return Vehicle(carbody, bogies, (Device(DEVICE_X[0], 4500.0, 160798.0, 8000.0, 2080.0),))


def comfort(carbody):
    """RMS and Sperling at the centre and over both bogies, strokes, at 200 and 350 km/h."""
    v = vehicle(carbody)
    outputs = [acceleration(L / 2), acceleration(BOGIE_X[0]), acceleration(BOGIE_X[1]),
               secondary_deflection(0), device_stroke(0)]
    result = ride_study(vehicle_state_space(vehicle_matrices(v), outputs), v.wheelset_x,
                        track_spectrum("german_low"), [200.0, 350.0], lines=1500)
    return np.concatenate([result.rms.ravel(), result.sperling.ravel()])


def fe_beam(elements):
    config = parse_config({"carbody": {"length": L, "beam": {
        "elements": elements, "mass_per_length": MASS / L, "rotary_inertia_vertical": 0.0,
        "rotary_inertia_lateral": 0.0}}, "analysis": {"n_modes": 8}})
    return modal_analysis(config)


def tuned(body):
    """The body with its two vertical bending modes at TUNED_HZ."""
    return dataclasses.replace(body, frequency_hz=TUNED_HZ.copy())


@pytest.fixture(scope="module")
def closed_form():
    pitch = MASS * L**2 / 12.0
    return comfort(beam_modal_carbody(MASS, pitch, L, 2, frequencies_hz=TUNED_HZ,
                                      damping_ratios=ZETA))


def exact_body():
    """A reduced body whose point shapes are the closed-form ones (unit modal mass)."""
    x = np.array([p.position[0] for p in POINTS])
    phi = euler_bernoulli_mode_shapes(x, 2, L) / np.sqrt(MASS)  # mean phi^2 = 1/MASS
    shapes = np.zeros((len(POINTS), 6, 2))
    shapes[:, 2, :] = phi.T
    return ReducedBody(
        frequency_hz=TUNED_HZ, damping_ratio=np.full(2, ZETA), modal_mass=np.ones(2),
        point_names=tuple(p.name for p in POINTS),
        point_positions=np.array([p.position for p in POINTS]), point_shapes=shapes,
        mass=MASS, centre_of_mass=np.array([L / 2, 0.0, 0.0]),
        inertia=np.diag([1.0, MASS * L**2 / 12.0, 1.0]), labels=("1st vertical bending",
                                                                 "2nd vertical bending"))


def test_exact_shapes_through_the_file_give_the_closed_form_comfort(tmp_path, closed_form):
    _, manifest = write_reduced(tmp_path / "exact", exact_body())
    ours = comfort(reduced_modal_carbody(read_reduced(manifest), L, BOGIE_X, DEVICE_X))
    # the same model, the same arithmetic: only roundoff differs (tolerance 1e-6)
    np.testing.assert_allclose(ours, closed_form, rtol=1e-9)


@pytest.mark.parametrize(("elements", "tolerance"), [(20, 1e-5), (40, 1e-6)])
def test_fe_beam_shapes_give_the_closed_form_comfort(tmp_path, closed_form, elements,
                                                    tolerance):
    # Measured: 2.7e-6 at 20 elements, 1.1e-7 at 40 and 4.6e-9 at 80: the cubic shape
    # functions interpolate the mode shapes between nodes with an O(h^4) error.
    analysis = fe_beam(elements)
    keep = select_modes(analysis.modes.frequency_hz, analysis.modes.labels,
                        label_contains=("vertical bending",), n_modes=2)
    body = reduce_body(analysis.model, analysis.modes, POINTS, keep,
                       lambda w: modal_damping(w, "constant", ZETA))
    np.testing.assert_allclose(body.mass, MASS, rtol=1e-12)
    np.testing.assert_allclose(body.inertia[1, 1], MASS * L**2 / 12, rtol=1e-12)
    _, manifest = write_reduced(tmp_path / "fe", tuned(body))
    ours = comfort(reduced_modal_carbody(read_reduced(manifest), L, BOGIE_X, DEVICE_X))
    np.testing.assert_allclose(ours, closed_form, rtol=tolerance)


def test_non_vertical_modes_leave_the_vertical_response_alone(closed_form):
    # lateral bending, torsion and axial modes do not move the averaged seats vertically
    analysis = fe_beam(40)
    body = reduce_body(analysis.model, analysis.modes, POINTS, np.arange(8),
                       lambda w: modal_damping(w, "constant", ZETA))
    vertical = [i for i, label in enumerate(body.labels) if "vertical bending" in label][:2]
    others = [i for i, label in enumerate(body.labels) if "vertical" not in label]
    assert len(others) >= 4  # lateral bending, torsion, axial
    frequency = body.frequency_hz.copy()
    frequency[vertical] = TUNED_HZ
    body = dataclasses.replace(body, frequency_hz=frequency)
    only_vertical = comfort(reduced_modal_carbody(body, L, BOGIE_X, DEVICE_X, modes=vertical))
    np.testing.assert_allclose(only_vertical, closed_form, rtol=1e-6)
    with_others = comfort(reduced_modal_carbody(body, L, BOGIE_X, DEVICE_X,
                                                modes=vertical + others))
    np.testing.assert_allclose(with_others, only_vertical, rtol=1e-9)


def test_coupled_results_do_not_depend_on_the_mode_normalisation():
    body = exact_body()
    scale = np.array([3.7, -0.02])  # any scale and sign per mode
    scaled = dataclasses.replace(body, point_shapes=body.point_shapes * scale,
                                 modal_mass=body.modal_mass * scale**2)
    a = comfort(reduced_modal_carbody(body, L, BOGIE_X, DEVICE_X))
    b = comfort(reduced_modal_carbody(scaled, L, BOGIE_X, DEVICE_X))
    np.testing.assert_allclose(a, b, rtol=1e-10)


def test_both_sides_equal_the_average_for_symmetric_modes_and_differ_for_torsion():
    body = exact_body()
    average = comfort(reduced_modal_carbody(body, L, BOGIE_X, DEVICE_X, sides="average"))
    both = comfort(reduced_modal_carbody(body, L, BOGIE_X, DEVICE_X, sides="both"))
    np.testing.assert_allclose(both, average, rtol=1e-10)  # uz equal on both seats
    twisted = body.point_shapes.copy()
    left = [k for k, n in enumerate(body.point_names) if n.endswith("_left")]
    twisted[left, 2, 1] *= -1.0  # mode 2 moves the two sides in opposition (torsion-like)
    body = dataclasses.replace(body, point_shapes=twisted)
    K = {}
    for sides in ("average", "both"):
        carbody = reduced_modal_carbody(body, L, BOGIE_X, DEVICE_X, sides=sides)
        matrices = vehicle_matrices(vehicle(carbody))
        K[sides] = matrices.K[matrices.index("q_2"), matrices.index("q_2")]
    # averaged, the opposed seat motions cancel; split, each half spring k/2 adds k/2 phi^2
    seats = [k for k, n in enumerate(body.point_names) if n.startswith("secondary_")]
    expected = 0.5 * 2.6e5 * np.sum(twisted[seats, 2, 1] ** 2)
    np.testing.assert_allclose(K["both"] - K["average"], expected, rtol=1e-10)


def test_a_vehicle_that_does_not_match_the_reduced_points_is_refused():
    with pytest.raises(ValueError, match=r"no device 1 hanger attachment points at x = 5 m"):
        reduced_modal_carbody(exact_body(), L, BOGIE_X, (5.0,))
    with pytest.raises(ValueError, match="sides must be one of"):
        reduced_modal_carbody(exact_body(), L, BOGIE_X, DEVICE_X, sides="left")
