"""Nastran bulk data decks read back (fem.bdf_reader): a deck the test writes of a shell body,
in large-field (grids), small-field (quads, properties) and free-field (triangles) format,
gives carbody's own model of that body; what the reader does not model is refused with its
card and line, or listed.
"""


import numpy as np
import pytest
import scipy.sparse.linalg as sla
from decks import mixed_tube, solid_panel_vehicle
from numpy.testing import assert_allclose

from fem.bdf_reader import read_bdf
from fem.deck import DeckError
from fem.eigen import free_free_modes
from fem.properties import plate_section
from fem.shell import shell_model

THICKNESS = {"floor": 0.006, "side": 0.004, "roof": 0.003, "end": 0.005}


def small(*fields):
    """One small-field line: the card name and up to 8 fields of 8 characters."""
    return "".join(f"{f!s:<8}"[:8] for f in fields)


def real8(x):
    """A real in 8 characters, Nastran style (the exponent without E: 7.-3)."""
    return f"{x:.2E}".replace("E", "").replace("+0", "+").replace("-0", "-")


def nastran_deck(mesh, sections, mass_node):
    lines = ["SOL 103", "CEND", "BEGIN BULK", "$ grids in large field: 16 significant"]
    for i, (x, y, z) in enumerate(mesh.nodes):
        lines += [f"{'GRID*':<8}{i + 1:<16}{'':<16}{x:<16.10g}{y:<16.10g}*",
                  f"{'*':<8}{z:<16.10g}"]
    for g, name in enumerate(mesh.group_names):
        s = sections[name]
        t = float(s.membrane_thickness)
        lines.append(small("PSHELL", g + 1, g + 1, t, g + 1, "", "", "", ""))
        lines.append(small("MAT1", g + 1, real8(70e9), "", 0.33, 2700.0))
    eid = 1
    for quad, g in zip(mesh.quads, mesh.quad_groups, strict=True):
        lines.append(small("CQUAD4", eid, g + 1, *(int(n) + 1 for n in quad)))
        eid += 1
    for tri, g in zip(mesh.triangles, mesh.triangle_groups, strict=True):
        lines.append(f"CTRIA3,{eid},{g + 1},{tri[0] + 1},{tri[1] + 1},{tri[2] + 1}")
        eid += 1
    lines += [small("CONM2", 900001, mass_node + 1, "", 250.0),
              small("EIGRL", 1, "", "", 16), "PARAM,COUPMASS,1", "ENDDATA"]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def body():
    mesh = mixed_tube()
    # the MAT1 card prints E as 7.00+10 (8 characters): exactly 70 GPa
    sections = {g: plate_section(70e9, 0.33, 2700.0, THICKNESS[g]) for g in mesh.group_names}
    return mesh, sections


def test_a_nastran_deck_of_a_body_gives_its_matrices_and_frequencies(body, tmp_path):
    mesh, sections = body
    path = tmp_path / "body.bdf"
    path.write_text(nastran_deck(mesh, sections, mass_node=6))
    deck = read_bdf(path)
    lumped = np.zeros(len(mesh.nodes))
    lumped[6] = 250.0
    ours = shell_model(mesh, sections, lumped)
    read = shell_model(deck.mesh, deck.sections, deck.node_masses)
    assert deck.mesh.group_names == ("PSHELL_1", "PSHELL_2", "PSHELL_3", "PSHELL_4")
    for a, b in ((ours.K, read.K), (ours.M, read.M)):
        assert sla.norm(a - b) <= 1e-9 * sla.norm(a)  # 10-digit grids
    f_ours = free_free_modes(ours.K, ours.M, ours.rigid_body_modes(), 10).frequency_hz
    f_read = free_free_modes(read.K, read.M, read.rigid_body_modes(), 10).frequency_hz
    assert_allclose(f_read, f_ours, rtol=1e-6)
    assert [c for _, c in deck.ignored] == ["EIGRL", "PARAM"]


PLATE = """$ a 2 x 1 m plate, mm-t-s units
BEGIN BULK
GRID    1               0.      0.      0.
GRID    2               1000.   0.      0.
GRID    3               2000.   0.      0.
GRID    4               0.      1000.   0.
GRID    5               1000.   1000.   0.
GRID    6               2000.   1000.   0.
GRID    100             1000.   500.    100.
CQUAD4  1       1       1       2       5       4
CTRIA3  2       1       2       3       6
CTRIA3  3       1       2       6       5
PSHELL  1       1       4.      1
MAT1    1       70000.          .33     2.7-9
RBE3    10              100     123456  1.0     123     2       5
RBE2    11      100     123456  4       5       6
CONM2   20      100             .5
SET1    7       4       THRU    6
ENDDATA
"""


def test_units_couplings_and_sets_of_a_plate(tmp_path):
    path = tmp_path / "plate.bdf"
    path.write_text(PLATE)
    deck = read_bdf(path, units="mm")
    assert_allclose(deck.mesh.nodes[:, 0], [0.0, 1.0, 2.0, 0.0, 1.0, 2.0])
    s = deck.sections["PSHELL_1"]
    assert_allclose([s.E, s.membrane_thickness, s.mass_per_area], [70e9, 0.004, 10.8])
    assert deck.couplings["RBE3_10"].nodes.tolist() == [1, 4]
    assert deck.couplings["RBE2_11"].nodes.tolist() == [3, 4, 5]
    assert_allclose(deck.couplings["RBE3_10"].reference, [1.0, 0.5, 0.1])
    # 0.5 t on grid 100, the reference of RBE3 10 (the first on it): 250 kg on grids 2 and 5
    assert_allclose(deck.node_masses, [0, 250.0, 0, 0, 250.0, 0])
    assert deck.node_sets["SET1_7"].tolist() == [3, 4, 5]
    assert "RBE2 (its rigid constraint)" in [c for _, c in deck.ignored]


@pytest.mark.parametrize(("change", "message"), [
    (("CTRIA3  3", "CTRIA6  3"), r"line 12: CTRIA6: carbody has no element"),
    (("GRID    2       ", "GRID    2       5"), r"line 4: GRID 2: coordinates in system CP=5"),
    (("PSHELL  1       1       4.      1", "PSHELL  1       1       4.      2"),
     r"line 13: PSHELL 1: MID2 = 2, MID3 = None"),
    (("CTRIA3  2       1       2       3       6",
      "CTRIA3  2       1       2       3       6               2."),
     r"line 11: CTRIA3 2: ZOFFS=2.0: shell offsets"),
    (("CONM2   20      100             .5", "CONM2   20      100             .5      10."),
     r"CONM2 20: an offset"),
    (("MAT1    1       70000.          .33", "MAT1    1       70000.  20000.  .33"),
     r"MAT1 1: G = 20000.0 differs"),
    (("BEGIN BULK", "BEGIN BULK\nINCLUDE 'parts.bdf'"), r"line 3: INCLUDE"),
])
def test_what_the_reader_does_not_model_is_refused_with_its_card(tmp_path, change, message):
    path = tmp_path / "plate.bdf"
    path.write_text(PLATE.replace(*change))
    with pytest.raises(DeckError, match=message):
        read_bdf(path, units="mm")


def test_a_nastran_deck_body_runs_through_the_command_line(body, tmp_path, capsys, caplog):
    import yaml

    from studies.cli import main

    mesh, sections = body
    (tmp_path / "body.bdf").write_text(nastran_deck(mesh, sections, mass_node=6))
    (tmp_path / "deck.yaml").write_text(yaml.safe_dump(
        {"carbody": {"model": "deck", "deck": {"file": "body.bdf"}}, "analysis": {"n_modes": 6}}))
    assert main(["modes", str(tmp_path / "deck.yaml")]) == 0
    assert "carbody: deck (shell)" in capsys.readouterr().out
    assert "not read" in caplog.text and "EIGRL" in caplog.text and "PARAM" in caplog.text
    assert main(["view", str(tmp_path / "deck.yaml"), "--html", str(tmp_path / "m.html")]) == 0
    assert (tmp_path / "m.html").stat().st_size > 10_000


def test_the_vehicle_rides_on_a_nastran_deck_body_and_it_reduces(tmp_path):
    # the built-in shell vehicle with solid panels, as a shell body and as a Nastran deck the
    # test writes of its mesh: the same ride (grids to 10 digits: 1e-6 asserted); `carbody
    # reduce` writes the deck body's exchange file
    import yaml

    from studies.analyses.ride_summary import comfort_summary
    from studies.cli import main
    from studies.config import load_config
    from studies.models.carbody import build_model

    data = solid_panel_vehicle()
    data["carbody"]["shell"]["material"]["E"] = 70e9  # MAT1 prints E as 7.00+10 exactly
    (tmp_path / "shell.yaml").write_text(yaml.safe_dump(data))
    shell_config = load_config(tmp_path / "shell.yaml")
    model = build_model(shell_config)
    text = nastran_deck(model.mesh, model.sections, mass_node=0)
    (tmp_path / "body.bdf").write_text(text.replace(small("CONM2", 900001, 1, "", 250.0), ""))
    data["carbody"] = {"model": "deck", "deck": {"file": "body.bdf"},
                       "reduction": data["carbody"]["reduction"]}
    (tmp_path / "deck.yaml").write_text(yaml.safe_dump(data))
    a = comfort_summary(shell_config)
    b = comfort_summary(load_config(tmp_path / "deck.yaml"))
    assert_allclose(b.rms_mps2, a.rms_mps2, rtol=1e-6)
    assert_allclose(b.sperling, a.sperling, rtol=1e-6)
    assert main(["reduce", str(tmp_path / "deck.yaml"), "--out", str(tmp_path / "body")]) == 0
    assert (tmp_path / "body.npz").exists() and (tmp_path / "body.yaml").exists()
