"""``carbody check``: a model's modes against a golden file, matched by MAC (fem.mac).

The MAC is checked against its closed forms; the check against what must come out of it: a
model checked against its own file passes, a stiffness scaled by 1.0201 moves every frequency
of a beam by exactly +1 % (K -> a K: omega^2 -> a omega^2) and fails a 1e-6 tolerance, two
modes stored in swapped order are reported as a swap and pass, a changed shape fails.
"""

import dataclasses

import numpy as np
import pytest
import yaml
from numpy.testing import assert_allclose

from fem.mac import match_modes, modal_assurance_criterion
from studies.analyses.frequency_check import (
    check_modes,
    format_check,
    golden_record,
    read_golden,
    write_golden,
)
from studies.cli import main
from studies.config import ConfigError, builtin_config
from studies.models.modes import modal_analysis


def test_mac_closed_forms():
    a = np.array([[1.0], [0.0]])
    b = np.array([[1.0, 0.0, -3.0], [1.0, 2.0, 0.0]])
    # (1, 0) against (1, 1): cos^2 45 deg = 1/2; against (0, 2): orthogonal; against (-3, 0):
    # the same shape scaled and reversed
    assert_allclose(modal_assurance_criterion(a, b), [[0.5, 0.0, 1.0]], rtol=0, atol=1e-15)
    assert modal_assurance_criterion(np.zeros((2, 1)), b).tolist() == [[0.0, 0.0, 0.0]]


def test_matching_recovers_a_permutation_and_pairs_a_rotated_pair_crosswise():
    rng = np.random.default_rng(0)
    A = np.linalg.qr(rng.standard_normal((50, 6)))[0]
    order = np.array([2, 0, 1, 5, 3, 4])
    partner, mac = match_modes(A, -3.0 * A[:, order])
    assert partner.tolist() == np.argsort(order).tolist()
    assert_allclose(mac, 1.0, rtol=0, atol=1e-12)
    # two shapes mixed by a 30 degree rotation: each pairs with the one it is closest to,
    # MAC cos^2 30 deg = 0.75 both, never both with the same
    c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    B = A[:, :2] @ np.array([[c, -s], [s, c]])
    partner, mac = match_modes(A[:, :2], B[:, ::-1])
    assert partner.tolist() == [1, 0]
    assert_allclose(mac, 0.75, rtol=0, atol=1e-12)
    partner, _ = match_modes(A, A[:, :4])  # fewer modes on the other side
    assert sorted(partner.tolist()) == [-1, -1, 0, 1, 2, 3]


@pytest.fixture(scope="module")
def beam():
    config = builtin_config("khadanga")
    return config, modal_analysis(config)


@pytest.fixture
def golden_file(beam, tmp_path):
    config, analysis = beam
    path = tmp_path / "golden.yaml"
    write_golden(path, golden_record(config, analysis))
    return path


def test_a_model_passes_its_own_golden_file(beam, golden_file):
    # a regression check of the plumbing: the solve with two more modes than stored agrees
    # with the stored one to ARPACK's convergence (1e-13 observed, 1e-9 asserted)
    config, _ = beam
    result = check_modes(config, read_golden(golden_file))
    assert result.passed
    assert [r.status for r in result.rows] == ["ok"] * 20
    assert max(abs(r.change) for r in result.rows) < 1e-9
    assert min(r.mac for r in result.rows) > 1.0 - 1e-10
    assert result.node_distance == 0.0


def test_scaled_stiffness_moves_every_frequency_by_its_square_root(beam, golden_file):
    config, _ = beam
    b = config.carbody.beam
    stiffer = dataclasses.replace(config, carbody=dataclasses.replace(config.carbody, beam=(
        dataclasses.replace(b, EI_vertical=1.0201 * b.EI_vertical,
                            EI_lateral=1.0201 * b.EI_lateral, GJ=1.0201 * b.GJ,
                            EA=1.0201 * b.EA))))
    result = check_modes(stiffer, read_golden(golden_file))
    # K -> 1.0201 K, M unchanged: every omega -> 1.01 omega exactly, the shapes unchanged;
    # the two solves converge to ARPACK's tolerance (1.5e-10 observed, 1e-9 asserted)
    assert_allclose([r.change for r in result.rows], 0.01, rtol=0, atol=1e-9)
    assert [r.status for r in result.rows] == ["frequency"] * 20
    assert not result.passed
    assert "REGRESSION: 20 of 20 modes" in format_check(result)
    data = yaml.safe_load(golden_file.read_text())
    data["tolerance"]["frequency_relative"] = 0.02  # a looser file-wide tolerance passes
    golden_file.write_text(yaml.safe_dump(data))
    assert check_modes(stiffer, read_golden(golden_file)).passed


def test_two_modes_stored_in_swapped_order_are_a_swap_not_two_failures(beam, golden_file):
    config, _ = beam
    data = yaml.safe_load(golden_file.read_text())
    # 2nd lateral bending (38.9 Hz) and 2nd torsion (39.6 Hz): a close pair
    data["modes"][4], data["modes"][5] = data["modes"][5], data["modes"][4]
    golden_file.write_text(yaml.safe_dump(data))
    result = check_modes(config, read_golden(golden_file))
    assert [r.status for r in result.rows][3:7] == ["ok", "swap", "swap", "ok"]
    assert [r.matched for r in result.rows][4:6] == [6, 5]
    assert result.passed
    assert "(2 in another order)" in format_check(result)


def test_a_changed_shape_fails_by_its_mac(beam, golden_file):
    config, _ = beam
    data = yaml.safe_load(golden_file.read_text())
    shape = np.asarray(data["modes"][0]["shape"])
    data["modes"][0]["shape"] = np.random.default_rng(1).permutation(shape).tolist()
    data["modes"][0]["mac_min"] = 0.9
    golden_file.write_text(yaml.safe_dump(data))
    result = check_modes(config, read_golden(golden_file))
    assert result.rows[0].status in ("shape", "frequency")  # paired elsewhere or poorly
    assert not result.passed


def test_the_command_line_exit_status(golden_file, tmp_path, capsys):
    assert main(["check", "studies/config/defaults/khadanga.yaml", "--golden",
                 str(golden_file)]) == 0
    assert "ok: 20 modes within their tolerances" in capsys.readouterr().out
    data = yaml.safe_load(golden_file.read_text())
    data["modes"][0]["frequency_hz"] *= 1.001
    golden_file.write_text(yaml.safe_dump(data))
    assert main(["check", "studies/config/defaults/khadanga.yaml", "--golden",
                 str(golden_file)]) == 1
    out = tmp_path / "new.yaml"
    assert main(["check", "studies/config/defaults/khadanga.yaml", "--golden", str(out),
                 "--update"]) == 0
    record = yaml.safe_load(out.read_text())
    assert record["provenance"]["carbody_sha256"] and record["provenance"]["date"]
    assert main(["check", "--golden", str(tmp_path / "none.yaml")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_a_bad_golden_file_names_the_key(golden_file):
    data = yaml.safe_load(golden_file.read_text())
    data["modes"][2]["frequency_hz"] = "fast"
    golden_file.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"modes\[2\]\.frequency_hz: must be a number, got "
                                          r"'fast'"):
        read_golden(golden_file)
    data["modes"][2]["frequency_hz"] = 10.0
    data["tolerance"]["mac_min"] = 2.0
    golden_file.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"tolerance\.mac_min: must be in \[0.0, 1.0\], got "
                                          r"2.0"):
        read_golden(golden_file)
