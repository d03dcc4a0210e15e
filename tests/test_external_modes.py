"""Modes from another code (``carbody.modes_file``, a CalculiX ``.frd``): read (fem.frd_reader),
matched to the model's nodes, completed with rotations and normalised (fem.external_modes).

Without CalculiX: an ``.frd`` the test writes, in the manual's fixed-width records, of carbody's
own modes of a small tube, translations only and at the mid-surface nodes. Read back, the
frequencies are the printed ones and the completed shapes are carbody's own: the rotations by
static condensation differ from the dynamic ones by the rotary inertia's share, ~(t/h)^2.
tests/test_calculix.py does the same on the ``.frd`` ccx writes.
"""

import numpy as np
import pytest
import yaml
from decks import solid_panel_vehicle
from numpy.testing import assert_allclose

from fem.deck import DeckError
from fem.frd_reader import read_frd_modes
from fem.mac import modal_assurance_criterion
from studies.cli import main
from studies.config import ConfigError, load_config
from studies.models.modes import modal_analysis

TUBE = {"length": 3.0, "model": "shell", "shell": {
    "width": 1.0, "height": 1.0, "corner_radius": 0.0,
    "thickness": {"floor": 0.004, "side": 0.004, "roof": 0.004, "end": 0.004},
    "material": {"E": 70.0e9, "nu": 0.33, "rho": 2700.0}, "end_walls": True,
    "element_size": 0.125}}


def frd_text(nodes, frequency_hz, translations):
    """An .frd of these modes: node block, then per mode its 100CL value and DISP records."""
    out = ["    1C", "    1UUSER", f"    2C{len(nodes):>24}{'':37}1"]
    out += [f" -1{i + 1:>10}" + "".join(f"{v:12.5E}" for v in x) for i, x in enumerate(nodes)]
    out.append(" -3")
    for k, (f, u) in enumerate(zip(frequency_hz, translations, strict=True)):
        out += [f"    1PSTEP{k + 1:>26}", f"  100CL  {101 + k:3d}{f:12.5E}{len(nodes):>12}",
                " -4  DISP        4    1", " -5  D1          1    2    1    0",
                " -5  D2          1    2    2    0", " -5  D3          1    2    3    0",
                " -5  ALL         1    2    0    0    1ALL"]
        out += [f" -1{i + 1:>10}" + "".join(f"{v:12.5E}" for v in x) for i, x in enumerate(u)]
        out.append(" -3")
    return "\n".join([*out, "9999", ""])


@pytest.fixture(scope="module")
def own(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tube")
    (folder / "shell.yaml").write_text(yaml.safe_dump({"carbody": TUBE,
                                                       "analysis": {"n_modes": 8}}))
    analysis = modal_analysis(load_config(folder / "shell.yaml"))
    modes, n = analysis.modes, len(analysis.model.mesh.nodes)
    f = np.concatenate([np.full(6, 1e-4), modes.frequency_hz])
    shapes = np.concatenate([modes.rigid_body_shapes.T, modes.shapes.T]).reshape(14, n, 6)
    (folder / "body.frd").write_text(frd_text(analysis.model.mesh.nodes, f, shapes[:, :, :3]))
    return folder, analysis


def test_the_modes_of_a_file_are_the_models_own_again(own):
    folder, analysis = own
    (folder / "external.yaml").write_text(yaml.safe_dump({"carbody": {
        **TUBE, "modes_file": "body.frd"}, "analysis": {"n_modes": 8}}))
    external = modal_analysis(load_config(folder / "external.yaml"))
    # frequencies as printed (6 digits)
    assert_allclose(external.modes.frequency_hz, analysis.modes.frequency_hz, rtol=1e-5)
    mac = modal_assurance_criterion(external.modes.shapes, analysis.modes.shapes)
    # close pairs of a square tube mix: compare each shape with the span of the modes of its
    # frequency; the condensed rotations and 6-digit translations leave 1.5e-9 (measured)
    f = analysis.modes.frequency_hz
    span = [mac[i][np.abs(f - fi) < 1e-4 * fi].sum() for i, fi in enumerate(f)]
    assert_allclose(span, 1.0, rtol=0, atol=1e-4)
    M = analysis.model.M
    gram = external.modes.shapes.T @ (M @ external.modes.shapes)
    assert_allclose(gram, np.eye(8), rtol=0, atol=1e-5)  # 7.8e-7 measured: 6 printed digits
    assert external.modes.labels == analysis.modes.labels


def test_a_file_of_another_model_is_refused(own, tmp_path):
    folder, analysis = own
    text = (folder / "body.frd").read_text()
    for change, message in (
            (lambda t: t.replace(" -1         1 0.00000E+00", " -1         1 3.00000E-02", 1),
             "from the model's nearest node"),
            (lambda t: t.replace("DISP", "STRESS"), r"no displacements \(DISP\)"),
            (lambda t: t.replace("  100CL  101 1.00000E-04", "  100CL  101 2.00000E+01", 1),
             "does not start with the six rigid-body modes")):
        (tmp_path / "body.frd").write_text(change(text))
        (tmp_path / "external.yaml").write_text(yaml.safe_dump({"carbody": {
            **TUBE, "modes_file": "body.frd"}, "analysis": {"n_modes": 8}}))
        with pytest.raises(ConfigError, match=message):
            modal_analysis(load_config(tmp_path / "external.yaml"))
    (tmp_path / "external.yaml").write_text(yaml.safe_dump({"carbody": {
        **TUBE, "modes_file": "body.frd"}, "analysis": {"n_modes": 9}}))
    (tmp_path / "body.frd").write_text(text)
    with pytest.raises(ConfigError, match="analysis.n_modes: 9, but body.frd holds 8"):
        modal_analysis(load_config(tmp_path / "external.yaml"))
    (tmp_path / "empty.frd").write_text("    1C\n 9999\n")
    with pytest.raises(DeckError, match="no node block"):
        read_frd_modes(tmp_path / "empty.frd")


def test_export_inp_asks_ccx_for_the_shapes(tmp_path):
    (tmp_path / "shell.yaml").write_text(yaml.safe_dump({"carbody": TUBE}))
    assert main(["export-inp", str(tmp_path / "shell.yaml"), str(tmp_path / "b.inp"),
                 "--shapes"]) == 0
    assert "*NODE FILE\nU\n*END STEP" in (tmp_path / "b.inp").read_text()


def test_the_vehicle_rides_on_a_files_modes_as_on_its_own(tmp_path):
    # the built-in vehicle on a solid-panel shell body (element 0.3 m), with its own modes and
    # with the same modes through an .frd (6 printed digits): the same ride to 1e-4
    from studies.analyses.ride_summary import comfort_summary

    data = solid_panel_vehicle()
    data["analysis"] = {"n_modes": 20}
    (tmp_path / "own.yaml").write_text(yaml.safe_dump(data))
    own_config = load_config(tmp_path / "own.yaml")
    analysis = modal_analysis(own_config)
    modes, n = analysis.modes, len(analysis.model.mesh.nodes)
    f = np.concatenate([np.full(6, 1e-4), modes.frequency_hz])
    shapes = np.concatenate([modes.rigid_body_shapes.T, modes.shapes.T]).reshape(26, n, 6)
    (tmp_path / "body.frd").write_text(frd_text(analysis.model.mesh.nodes, f, shapes[:, :, :3]))
    data["carbody"]["modes_file"] = "body.frd"
    (tmp_path / "external.yaml").write_text(yaml.safe_dump(data))
    a = comfort_summary(own_config)
    b = comfort_summary(load_config(tmp_path / "external.yaml"))
    assert_allclose(b.rms_mps2, a.rms_mps2, rtol=1e-4)
    assert_allclose(b.sperling, a.sperling, rtol=1e-4)
