"""Regression tests on natural frequencies of the built-in carbodies (tests/golden/).

The stored values come from tests/golden/regenerate.py; the physics anchors are checked here
against closed forms independently of the stored file.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml

from fem.closed_forms import euler_bernoulli_frequencies
from fem.timoshenko_closed_forms import timoshenko_frequencies
from studies.config import BUILTIN_BODIES, builtin_config
from studies.models.carbody import beam_section
from studies.models.modes import modal_analysis

GOLDEN = yaml.safe_load((Path(__file__).parent / "golden" / "frequencies.yaml").read_text())


@pytest.fixture(scope="module", params=sorted(BUILTIN_BODIES))
def body(request):
    return request.param, modal_analysis(builtin_config(request.param))


def test_every_built_in_body_has_golden_frequencies():
    assert sorted(GOLDEN["bodies"]) == sorted(BUILTIN_BODIES)


def test_frequencies_and_labels_match_the_golden_file(body):
    name, result = body
    stored = GOLDEN["bodies"][name]["modes"]
    assert [m["label"] for m in stored] == list(result.modes.labels)
    np.testing.assert_allclose(
        result.modes.frequency_hz,
        [m["frequency_hz"] for m in stored],
        rtol=GOLDEN["tolerance_relative"],  # 1e-9, justified in tests/golden/regenerate.py
    )


def test_khadanga_body_gives_8_5024_hz_first_vertical_bending():
    # Khadanga and Lee, Table II: L = 24.5 m, EI = 2.18e9 N m^2, 26 000 kg. Closed form
    # 4.730041^2 / (2 pi L^2) sqrt(EI / m) = 8.50242 Hz, which the paper's "8-8.5 Hz" rounds.
    result = modal_analysis(builtin_config("khadanga_beam"))
    assert result.modes.labels[0] == "1st vertical bending"
    assert round(result.modes.frequency_hz[0], 4) == 8.5024


@pytest.mark.parametrize("name", ["khadanga_beam", "wang2022_beam"])
def test_euler_bernoulli_bodies_match_the_closed_form(name):
    config = builtin_config(name)
    beam, length = config.carbody.beam, config.carbody.length
    result = modal_analysis(config)
    vertical = [i for i, label in enumerate(result.modes.labels) if "vertical bending" in label]
    closed = euler_bernoulli_frequencies(len(vertical), length, beam.EI_vertical,
                                         beam.mass_per_length) / (2 * np.pi)
    # 100 Hermite elements: frequency error O(h^4), measured 3.5e-9 on the first mode and
    # 2.8e-7 on the fourth; 1e-6 bounds the first four.
    np.testing.assert_allclose(result.modes.frequency_hz[vertical][:4], closed[:4], rtol=1e-6)


def test_timoshenko_body_matches_the_timoshenko_frequency_equation():
    config = builtin_config("khadanga_timoshenko")
    section, _ = beam_section(config.carbody.beam)
    result = modal_analysis(config)
    vertical = [i for i, label in enumerate(result.modes.labels) if "vertical bending" in label]
    closed = timoshenko_frequencies(
        3, config.carbody.length, section.EI_vertical, section.shear_stiffness_vertical,
        section.mass_per_length, section.rotary_inertia_vertical,
    ) / (2 * np.pi)
    # 100 interdependent-interpolation elements: the error is O(h^2) (constant shear strain per
    # element, see tests/test_beam_timoshenko.py), measured 6.3e-6, 3.8e-5 and 1.17e-4 on the
    # first three vertical modes; 2e-4 bounds them.
    np.testing.assert_allclose(result.modes.frequency_hz[vertical][:3], closed, rtol=2e-4)
