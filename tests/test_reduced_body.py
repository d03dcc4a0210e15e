"""``carbody reduce`` and ``vehicle.carbody.modes: fe``: config to file to vehicle, and errors."""

import numpy as np
import pytest
import yaml

from reduction.export import read_reduced
from studies.analyses.device_variants import device_ride
from studies.cli import main
from studies.config import ConfigError, parse_config
from studies.models.reduced_body import attachment_points, reduce_config
from studies.models.vehicle import build_vehicle

BEAM = {
    "carbody": {"beam": {"elements": 30}, "reduction": {"n_modes": 6, "residual_modes": True}},
    "vehicle": {"carbody": {"modes": "fe"},
                "devices": [{"x": 12.25, "mass": 4500.0, "stiffness": 1.6e5, "damping": 8e3}]},
}
SHELL = {
    "carbody": {"model": "shell", "length": 8.0,
                "shell": {"width": 2.0, "height": 2.0, "element_size": 0.5, "end_walls": True},
                "reduction": {"n_modes": 6, "radius": 0.6, "seat_y": 0.5, "hanger_y": 0.5}},
    "analysis": {"n_modes": 6},
    "vehicle": {"carbody": {"modes": "fe"}, "bogies": {"semi_spacing": 2.5}},
}


def write(tmp_path, data, name="body.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_reduce_command_writes_a_file_the_vehicle_reads(tmp_path, capsys):
    config_path = write(tmp_path, BEAM)
    assert main(["reduce", str(config_path), "--out", str(tmp_path / "red")]) == 0
    assert "residual flexibility 1" in capsys.readouterr().out
    body = read_reduced(tmp_path / "red.yaml")
    assert body.n_modes == 6 + 8  # 4 seats + 4 hangers: 8 residual modes
    assert body.labels[0] == "1st vertical bending" and body.node_shapes.shape[1:] == (6, 14)
    assert body.source["model"] == "beam" and len(body.source["carbody_sha256"]) == 64
    # the vehicle built from the file is the vehicle built from a fresh solve
    from_file = parse_config({**BEAM, "carbody": {**BEAM["carbody"], "reduction": {
        **BEAM["carbody"]["reduction"], "file": str(tmp_path / "red.yaml")}}})
    a = build_vehicle(from_file).carbody
    b = build_vehicle(parse_config(BEAM)).carbody
    np.testing.assert_array_equal(a.omega, b.omega)
    np.testing.assert_allclose(a.shapes_at([0.0, 7.3, 24.5]), b.shapes_at([0.0, 7.3, 24.5]),
                               rtol=0, atol=1e-12 * np.abs(b.shapes_at([0.0])).max())


def test_shell_body_reduces_and_drives_the_vehicle(tmp_path):
    config = parse_config(SHELL)
    body, analysis = reduce_config(config)
    assert body.n_modes == 6 and body.triangles.shape[1] == 3
    np.testing.assert_allclose(body.mass, analysis.model.mass_properties()[0], rtol=1e-12)
    vehicle = build_vehicle(config, reduced=body)
    assert vehicle.carbody.n_modes == 6 and set(vehicle.carbody.seats) == {
        ("secondary", 0), ("secondary", 1)}


def test_a_bad_reduced_file_is_a_config_error(tmp_path, capsys):
    (tmp_path / "red.yaml").write_text("schema: somebody-else/3\n")
    data = {**BEAM, "carbody": {**BEAM["carbody"], "reduction": {"file": str(tmp_path / "red")}}}
    config = parse_config(data)
    with pytest.raises(ConfigError, match=r"carbody\.reduction\.file: .*schema must be"):
        build_vehicle(config)


def test_point_names_must_not_repeat_the_standard_ones():
    data = {"carbody": {"reduction": {"points": [{"name": "floor_001",
                                                  "position": [1.0, 0.0, 0.0]}]}}}
    with pytest.raises(ConfigError, match="names must be unique"):
        attachment_points(parse_config(data))


@pytest.mark.parametrize(("reduction", "pattern"), [
    ({"damping": {"kind": "bands"}}, r"damping\.bands: kind 'bands' needs at least one row"),
    ({"damping": {"kind": "viscous"}}, r"damping\.kind: must be one of"),
    ({"band_hz": [30, 10]}, r"reduction\.band_hz: must be \[low, high\]"),
    ({"sides": "left"}, r"reduction\.sides: must be one of 'average', 'both'"),
    ({"points": [{"name": "p", "position": [1, 2]}]}, r"points\[0\]\.position: must be"),
    ({"residual_modes": "yes"}, r"residual_modes: must be true or false"),
])
def test_bad_reduction_keys_name_the_key(reduction, pattern):
    def reduce():
        reduce_config(parse_config({"carbody": {"reduction": reduction}}))

    with pytest.raises(ConfigError, match=pattern):
        reduce()


def test_a_patch_too_small_for_the_mesh_names_the_key():
    data = {**SHELL, "carbody": {**SHELL["carbody"], "reduction": {"radius": 0.05}}}
    with pytest.raises(ConfigError, match=r"carbody\.reduction: .*increase its radius"):
        reduce_config(parse_config(data))


def test_a_reduced_file_of_another_length_is_refused(tmp_path):
    body, _ = reduce_config(parse_config(BEAM))
    from reduction.export import write_reduced

    write_reduced(tmp_path / "red", body)
    data = {**BEAM, "carbody": {**BEAM["carbody"], "length": 20.0,
                                "reduction": {"file": str(tmp_path / "red.yaml")}}}
    with pytest.raises(ConfigError, match="reduced body is 24.5 m long, carbody.length is 20 m"):
        build_vehicle(parse_config(data))


def test_ride_command_runs_the_chain_from_a_reduced_file(tmp_path, capsys):
    import json

    assert main(["reduce", str(write(tmp_path, BEAM)), "--out", str(tmp_path / "red")]) == 0
    data = {**BEAM, "carbody": {**BEAM["carbody"], "reduction": {
        "file": str(tmp_path / "red.yaml")}}}
    out = tmp_path / "ride.json"
    assert main(["ride", str(write(tmp_path, data, "fe.yaml")), "--json", str(out)]) == 0
    summary = json.loads(out.read_text())
    assert summary["carbody_modes"] == "fe" and len(summary["modes"]) == 14
    # reference: the same vehicle on a fresh solve and reduction, no file in between (the
    # file stores the arrays bit for bit, so only the order of the arithmetic may differ)
    body, _ = reduce_config(parse_config(BEAM))
    direct = device_ride(parse_config(BEAM), "configured", reduced=body)
    np.testing.assert_allclose(summary["rms_mps2"], direct.rms_mps2, rtol=1e-12)
    np.testing.assert_allclose(summary["sperling"], direct.sperling, rtol=1e-12)
    assert "Sperling" in capsys.readouterr().out
