"""Vehicle, track and response keys of the configuration: defaults and every bad-input path."""

import pytest

from studies.config import ConfigError, builtin_config, parse_config
from studies.models.vehicle import build_vehicle


def rejects(data, pattern, build=False):
    def load():
        config = parse_config(data)
        if build:
            build_vehicle(config)

    with pytest.raises(ConfigError, match=pattern):
        load()


def test_the_default_vehicle_is_seed_001s():
    # Khadanga and Lee, Table II: M_b 26 000 kg (from the beam), I_b 2 345 778 kg m^2,
    # bogies at L/2 -/+ 8.75 m, first bending 8.5024 Hz (closed form of the beam)
    vehicle = build_vehicle(parse_config({}))
    assert vehicle.carbody.mass == pytest.approx(26000.0, rel=1e-12)
    assert vehicle.carbody.pitch_inertia == 2345778.0
    assert [b.x for b in vehicle.bogies] == [3.5, 21.0]
    assert vehicle.carbody.omega[0] / (2 * 3.141592653589793) == pytest.approx(8.5024, abs=5e-5)
    assert vehicle.devices == ()


def test_the_paper_vehicles_load():
    wang = build_vehicle(builtin_config("wang2022"))
    assert wang.carbody.omega.tolist() == pytest.approx([2 * 3.141592653589793 * 12.3,
                                                         2 * 3.141592653589793 * 17.0])
    assert wang.devices[0].inertance == 2080.0
    assert build_vehicle(builtin_config("khadanga")).bogies[0].mass == 7000.0


@pytest.mark.parametrize(
    ("data", "pattern"),
    [
        ({"track": {"speeds_kmh": [200, -10]}}, r"track\.speeds_kmh: must all be > 0"),
        ({"track": {"speeds_kmh": []}}, r"track\.speeds_kmh: must be a non-empty list"),
        ({"track": {"spectrum": "german_medium"}}, r"track\.spectrum: must be one of"),
        ({"response": {"band_hz": [100, 0.3]}}, r"response\.band_hz: must be \[low, high\]"),
        ({"response": {"band_hz": [0.3]}}, r"response\.band_hz: must be \[low, high\]"),
        ({"response": {"lines": 2}}, r"response\.lines: must be between 10"),
        ({"response": {"convention": "two-sided"}}, r"response\.convention: must be one of"),
        ({"vehicle": {"carbody": {"modes": "fem"}}}, r"vehicle\.carbody\.modes: must be one of"),
        ({"vehicle": {"carbody": {"n_modes": -1}}}, r"vehicle\.carbody\.n_modes: must be between"),
        ({"vehicle": {"bogies": {"mass": 0}}}, r"vehicle\.bogies\.mass: must be > 0"),
        ({"vehicle": {"devices": [{"x": 12, "mass": 1, "stiffness": 1}]}},
         r"vehicle\.devices\[0\]\.damping: required key is missing"),
        ({"vehicle": {"devices": [{"x": 1, "mass": 1, "stiffness": 1, "damping": 0,
                                   "inertance": -1}]}}, r"inertance: must be >= 0"),
        ({"vehicle": {"bogie": {}}}, r"did you mean 'bogies'"),
        ({"vehicle": {"devices": [{"x": 1, "mass": 1, "stiffness": 1, "damping": 0,
                                   "damping_range": [2e4, 1e3]}]}},
         r"devices\[0\]\.damping_range: must be \[low, high\] with 0 <= low <= high"),
        ({"vehicle": {"devices": [{"x": 1, "mass": 1, "stiffness": 1, "damping": 0,
                                   "inertance_range": [0, float("inf")]}]}},
         r"devices\[0\]\.inertance_range\[1\]: must be a finite number"),
        ({"response": {"track_seed": -1}}, r"response\.track_seed: must be between 0"),
        ({"tuning": {"lqr_starts": 6}}, r"tuning\.lqr_starts: must be 0 or a power of 2"),
        ({"tuning": {"lqr_evaluations": 0}}, r"tuning\.lqr_evaluations: must be between 1"),
    ],
)
def test_bad_values_are_refused_when_read(data, pattern):
    rejects(data, pattern)


@pytest.mark.parametrize(
    ("data", "pattern"),
    [
        ({"vehicle": {"devices": [{"x": 30, "mass": 1, "stiffness": 1, "damping": 0}]}},
         r"vehicle\.devices\[0\]\.x: must be within \[0, 24\.5\]"),
        ({"vehicle": {"bogies": {"x": [3.5, 26.0]}}}, r"vehicle\.bogies\.x\[1\]: must be within"),
        ({"vehicle": {"bogies": {"semi_spacing": 12.0}}}, r"wheelset of bogie 1 .* off the"),
        ({"vehicle": {"carbody": {"n_modes": 2, "frequencies_hz": [12.3]}}},
         r"frequencies_hz: must have one value per mode"),
        ({"carbody": {"beam": {"sections": [{"x": 0.0, "EI_vertical": 1e9}]}}},
         r"closed_form needs a uniform beam"),
    ],
)
def test_vehicle_rules_are_checked_when_the_vehicle_is_built(data, pattern):
    parse_config(data)  # a carbody-only study does not need the vehicle keys to fit
    rejects(data, pattern, build=True)
