"""Bad input, as a new user types it: every case ends in exit 2 and one line, never a traceback.

Five kinds of input, each case a file or an argument that is wrong in one way:

- configurations: valid key by key but not as a whole (openings that do not fit, a corner
  radius above half the section, sizes no machine can solve, more modes than DOF, ratios
  double precision cannot solve), and files that are not YAML configurations at all;
- surface meshes: coordinates that are not finite, degenerate, non-convex, warped or sliver
  faces, unreadable files, and bodies that fall apart (unmerged STL facets, two parts), which
  ``carbody modes`` reports and the coupling studies refuse;
- FE decks: the same faults in an Abaqus / CalculiX deck;
- exchange files of a reduced body, edited and resealed (their hashes recomputed, so only the
  content checks can catch them), or edited without resealing, or from another body;
- command-line arguments out of range.

Each case runs ``studies.cli.main`` in this process (as the ``carbody`` command does) and
asserts exit status 2, exactly one line on stderr starting ``error:``, and no traceback.
"""

import hashlib
import io
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from reduction.export import manifest_digest
from studies.cli import main

BEAM = {
    "carbody": {"beam": {"elements": 30}, "reduction": {"n_modes": 6}},
    "vehicle": {"carbody": {"modes": "fe"},
                "devices": [{"x": 12.25, "mass": 4500.0, "stiffness": 1.6e5, "damping": 8e3}]},
}
SHELL = {"carbody": {"model": "shell", "length": 6.0,
                     "shell": {"width": 1.0, "height": 1.0, "element_size": 0.25,
                               "thickness": 0.01, "end_walls": True}},
         "analysis": {"n_modes": 6}}


def fails_cleanly(capsys, argv, match):
    """Run the command line; assert exit 2, one ``error:`` line containing ``match``."""
    status = main([str(a) for a in argv])
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert "Traceback" not in err, err
    assert status == 2, err
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert match in lines[0], lines[0]
    return lines[0]


def write_yaml(path, data):
    path.write_text(yaml.safe_dump(data))
    return path


def nested(data, *keys, value):
    """A deep copy of ``data`` with ``data[k1][k2]... = value``."""
    data = json.loads(json.dumps(data))
    d = data
    for k in keys[:-1]:
        d = d.setdefault(k, {})
    d[keys[-1]] = value
    return data


def shell(**changes):
    data = json.loads(json.dumps(SHELL))
    data["carbody"]["shell"].update(changes)
    return data


# --- configurations ------------------------------------------------------------------------

WINDOW = {"count": 2, "width": 0.5, "height": 0.3, "sill": 0.4}
CONFIGS = [
    ("window above the wall", shell(windows={**WINDOW, "sill": 0.8}),
     "carbody.shell.windows: the top at z = 1.1 m is above the flat side wall"),
    ("windows overlap", shell(windows={**WINDOW, "count": 3, "width": 0.8, "pitch": 0.5}),
     "carbody.shell: openings overlap"),
    ("window off the body", shell(windows={**WINDOW, "count": 1, "first_x": 0.1}),
     "carbody.shell.windows: openings from x = -0.15"),
    ("door off the body", shell(doors={"count": 1, "width": 0.8, "height": 0.5, "first_x": 5.9}),
     "carbody.shell.doors: openings from"),
    ("window in the corner arc", shell(corner_radius=0.3, windows={**WINDOW, "sill": 0.0,
                                                                    "height": 0.1}),
     "misses the flat side wall"),
    ("corner radius above half the section", shell(corner_radius=0.6),
     "carbody.shell.corner_radius: must be in [0, 0.5] m"),
    ("frames off the body", shell(frames={"spacing": 1.0, "first_x": 7.0}),
     "carbody.shell.frames: first_x = 7.0 m is outside the body"),
    ("frames a micrometre apart", shell(frames={"spacing": 1e-6}),
     "carbody.shell.frames: spacing 1e-06 m puts 6e+06 stations"),
    ("cross-members a micrometre apart",
     shell(underframe={"cross_members": {"pitch": 1e-6}}),
     "carbody.shell.underframe.cross_members: pitch 1e-06 m"),
    ("bolster off the body", shell(underframe={"bolster": {"x": [7.5]}}),
     "carbody.shell.underframe.bolster.x"),
    ("stringer outside the floor", shell(underframe={"stringers": {"y": [0.6]}}),
     "carbody.shell.underframe.stringers.y"),
    ("plate member with beam properties", shell(underframe={"sole_bar": {
        "model": "plates", "properties": {"area": 1e-3, "I_vertical": 1e-6, "I_lateral": 1e-6,
                                          "J": 1e-6, "shear_area_vertical": 1e-3,
                                          "shear_area_lateral": 1e-3}}}),
     "carbody.shell.underframe.sole_bar.properties: is for model 'beam'"),
    ("unknown member model", shell(underframe={"sole_bar": {"model": "plate"}}),
     "carbody.shell.underframe.sole_bar.model: must be one of"),
    ("element size of a micrometre", shell(element_size=1e-6),
     "carbody.shell.element_size: 1e-06 m puts 6e+06 elements"),
    ("more modes than a coarse shell has", nested(shell(element_size=3.0), "analysis",
                                                  "n_modes", value=999),
     "analysis.n_modes: must be below the body's about"),
    ("more modes than a beam has", nested(BEAM, "carbody", "beam", "elements", value=2) | {
        "analysis": {"n_modes": 30}}, "analysis.n_modes: must be <= 6*(elements+1) - 6"),
    ("panel far thinner than its elements", shell(thickness=1e-6),
     "carbody.shell.thickness.floor: 1e-06 m is 4e-06 of carbody.shell.element_size"),
    ("panels 1e4 times apart", shell(thickness={"floor": 0.01, "side": 0.01, "roof": 0.01,
                                                "end": 1e2}),
     "panel thicknesses may differ by at most 1000 times"),
    ("springs 1e12 times apart", nested(BEAM, "vehicle", "bogies", "primary_stiffness",
                                        value=1e15),
     "vehicle.bogies.primary_stiffness: 1e+15 N/m is 6.25e+09 times"),
    ("masses 1e9 times apart", nested(BEAM, "vehicle", "bogies", "mass", value=1e-5),
     "the vehicle's masses may differ by at most"),
    ("a NaN modulus", shell(material={"E": float("nan")}),
     "carbody.shell.material.E: must be a finite number"),
    ("negative thickness", shell(thickness=-0.01), "carbody.shell.thickness: must be > 0"),
    ("misspelt key", shell(windws=WINDOW), "carbody.shell.windws: unknown key"),
    ("a bogie off the body", nested(BEAM, "vehicle", "bogies", "semi_spacing", value=30.0),
     "vehicle.bogies.semi_spacing: must be within [0, 24.5]"),
    ("floor points a nanometre apart", nested(BEAM, "carbody", "reduction", "floor_spacing",
                                              value=1e-9),
     "carbody.reduction.floor_spacing: puts 2.45e+10 points"),
    ("more reduced modes than a beam has", nested(BEAM, "carbody", "reduction", "n_modes",
                                                  value=999),
     "(or carbody.reduction.n_modes): 999 modes asked, the model has 186 DOF"),
    ("a user point named like a seat", nested(BEAM, "carbody", "reduction", "points", value=[
        {"name": "secondary_1_left", "position": [3.0, 0.0, 0.0]}]),
     "carbody.reduction.points: names must be unique"),
    ("a device off the body", nested(BEAM, "vehicle", "devices", value=[
        {"x": 30.0, "mass": 4500.0, "stiffness": 1.6e5, "damping": 8e3}]),
     "vehicle.devices[0].x: must be within"),
]


@pytest.mark.parametrize(("data", "match"), [c[1:] for c in CONFIGS], ids=[c[0] for c in CONFIGS])
def test_a_configuration_that_does_not_fit_is_one_line(tmp_path, capsys, data, match):
    # ride: the vehicle's rules are checked too (a carbody-only command skips them)
    fails_cleanly(capsys, ["ride", write_yaml(tmp_path / "c.yaml", data)], match)


def test_a_body_too_large_for_the_memory_is_refused_before_meshing(tmp_path, capsys):
    # 1 mm elements on the 6 m tube: about 1.4e8 DOF, some 650 GB for the solve
    line = fails_cleanly(capsys, ["modes", write_yaml(tmp_path / "c.yaml",
                                                      shell(element_size=0.001))],
                         "carbody.shell.element_size: the free-free solve of")
    assert "allowed here: at least" in line


RAW_FILES = [
    ("not YAML", "carbody: {beam: [\n", "line"),
    ("a list at the top", "- 1\n- 2\n", "the top level must be a mapping"),
    ("nested 5000 levels deep", "a: " + "[" * 5000 + "]" * 5000 + "\n", "nested"),
    ("a python object tag", "carbody: !!python/object:os.system ls\n", "python/object"),
    ("not UTF-8", b"carbody:\n  length: \xff\xfe\n", "UTF-8"),
    ("empty", "", "empty"),
]


@pytest.mark.parametrize(("content", "match"), [c[1:] for c in RAW_FILES],
                         ids=[c[0] for c in RAW_FILES])
def test_a_file_that_is_not_a_configuration_is_one_line(tmp_path, capsys, content, match):
    path = tmp_path / "c.yaml"
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    fails_cleanly(capsys, ["config", path], match)


def test_a_missing_or_folder_configuration_is_one_line(tmp_path, capsys):
    fails_cleanly(capsys, ["config", tmp_path / "none.yaml"], "none.yaml")
    fails_cleanly(capsys, ["config", tmp_path], str(tmp_path.name))


# --- surface meshes -------------------------------------------------------------------------

def obj(vertices, faces):
    lines = [f"v {x} {y} {z}" for x, y, z in vertices]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    return "\n".join(lines) + "\n"


def strip(n=4, length=4.0):
    """A 4 m x 1 m strip of quads along x: the vertices and faces of a good OBJ."""
    x = np.linspace(0.0, length, n + 1)
    vertices = [(xi, y, 0.0) for y in (0.0, 1.0) for xi in x]
    faces = [(i, i + 1, n + 2 + i, n + 1 + i) for i in range(n)]
    return vertices, faces


def mesh_config(tmp_path, text, name="body.obj", **mesh):
    path = tmp_path / name
    (path.write_bytes if isinstance(text, bytes) else path.write_text)(text)
    data = {"carbody": {"model": "mesh", "mesh": {"file": name, **mesh}},
            "analysis": {"n_modes": 4}}
    return write_yaml(tmp_path / "c.yaml", data)


def with_vertex(index, value):
    v, f = strip()
    v[index] = value
    return obj(v, f)


def with_face(index, face):
    v, f = strip()
    f[index] = face
    return obj(v, f)


MESHES = [
    ("a NaN coordinate", with_vertex(2, (float("nan"), 0.0, 0.0)), "not finite"),
    ("an infinite coordinate", with_vertex(3, (1.0, float("inf"), 0.0)), "not finite"),
    ("a face repeating a node", with_face(1, (1, 2, 2, 7)), "repeat a node"),
    ("a zero-area face", obj([(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0)],
                             [(0, 1, 2), (0, 1, 3)]), "zero area"),
    ("a bow-tie quad", with_face(0, (0, 1, 5, 6)), "bow tie"),
    ("an arrowhead quad", obj([(0, 0, 0), (2, 0, 0), (0.5, 0.5, 0), (0, 2, 0)], [(0, 1, 2, 3)]),
     "not convex"),
    ("a warped quad", with_vertex(6, (1.0, 1.0, 1.5)), "warped"),
    ("a sliver", obj([(0, 0, 0), (1, 0, 0), (0.5, 1e-5, 0), (0, 1, 0)],
                     [(0, 1, 2), (0, 2, 3)]), "aspect ratios"),
    ("a pentagon", obj([(0, 0, 0), (1, 0, 0), (1.5, 0.5, 0), (1, 1, 0), (0, 1, 0)],
                       [(0, 1, 2, 3, 4)]), "vertices"),
    ("no faces", "v 0 0 0\nv 1 0 0\n", "no faces"),
]


@pytest.mark.parametrize(("text", "match"), [c[1:] for c in MESHES], ids=[c[0] for c in MESHES])
def test_a_mesh_that_cannot_be_shell_elements_is_one_line(tmp_path, capsys, text, match):
    line = fails_cleanly(capsys, ["modes", mesh_config(tmp_path, text)], match)
    assert line.startswith("error: carbody.mesh.file: ") and "body.obj" in line  # key, file


@pytest.mark.parametrize(("name", "content", "match"), [
    ("body.stl", b"solid junk\nthis is not an stl\n" * 3, "no faces found"),
    ("body.stl", bytes(range(256)) * 4, "no faces found"),
    ("body.stl", b"", "the file is empty"),
    ("body.step", b"ISO-10303-21;", "unknown mesh format"),
    ("body.ply", b"ply\nformat ascii 1.0\nelement vertex 3\n", "cannot read the mesh"),
], ids=["text STL without facets", "binary garbage STL", "empty STL", "STEP file",
        "truncated PLY"])
def test_an_unreadable_mesh_file_is_one_line(tmp_path, capsys, name, content, match):
    fails_cleanly(capsys, ["modes", mesh_config(tmp_path, content, name=name)], match)


def tube_in_two(tmp_path, merge):
    """A square tube 4 m long as STL facets (unmerged unless asked), or as two OBJ tubes."""
    import trimesh

    box = trimesh.creation.box(extents=(4.0, 1.0, 1.0))
    box.apply_translation((2.0, 0.0, 0.5))
    if merge is None:
        other = box.copy()
        other.apply_translation((0.0, 3.0, 0.0))
        both = trimesh.util.concatenate([box, other])
        return mesh_config(tmp_path, obj(both.vertices, both.faces))
    path = tmp_path / "body.stl"
    box.export(path)
    return mesh_config(tmp_path, path.read_bytes(), name="body.stl", merge_vertices=merge)


@pytest.mark.parametrize("merge", [False, None], ids=["unmerged STL facets", "two parts"])
def test_a_body_that_falls_apart_is_reported_by_modes_and_refused_by_the_studies(
        tmp_path, capsys, merge):
    path = tube_in_two(tmp_path, merge)
    assert main(["modes", str(path)]) == 0
    assert "mechanism (zero frequency)" in capsys.readouterr().out
    fails_cleanly(capsys, ["reduce", path, "--out", tmp_path / "red"], "is a mechanism")
    fails_cleanly(capsys, ["ride", write_yaml(tmp_path / "fe.yaml", {
        **yaml.safe_load(path.read_text()), "vehicle": {"carbody": {"modes": "fe"}}})],
        "is a mechanism")


# --- FE decks -------------------------------------------------------------------------------

DECK = """*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 2, 0, 0
4, 0, 1, 0
5, 1, 1, 0
6, 2, 1, 0
*ELEMENT, TYPE=S4, ELSET=PLATE
1, 1, 2, 5, 4
2, 2, 3, 6, 5
*MATERIAL, NAME=AL
*ELASTIC
7e10, 0.33
*DENSITY
2700
*SHELL SECTION, ELSET=PLATE, MATERIAL=AL
0.004
"""
DECKS = [
    ("a NaN coordinate", ("2, 1, 0, 0", "2, nan, 0, 0"), "not finite"),
    ("an element on a missing node", ("2, 2, 3, 6, 5", "2, 2, 3, 6, 9"), "node 9"),
    ("a bow-tie element", ("1, 1, 2, 5, 4", "1, 1, 2, 4, 5"), "bow tie"),
    ("a corner of 180 degrees", ("6, 2, 1, 0", "6, 2, 1e-7, 0"), "nearly 180 degrees"),
    ("a degenerate element", ("2, 2, 3, 6, 5", "2, 2, 3, 3, 5"), "repeat a node"),
    ("a collapsed element", ("5, 1, 1, 0", "5, 1, 0, 0"), "carbody.deck.file"),
    ("an element type carbody does not read", ("TYPE=S4,", "TYPE=S8R,"), "S8R"),
    ("no shell section", ("*SHELL SECTION, ELSET=PLATE", "*SHELL SECTION, ELSET=NONE"),
     "NONE"),
    ("a keyword inside the data", ("*DENSITY\n2700", "*DENSITY\n2700, x"), "carbody.deck.file"),
]


@pytest.mark.parametrize(("change", "match"), [c[1:] for c in DECKS], ids=[c[0] for c in DECKS])
def test_a_deck_that_cannot_be_a_body_is_one_line(tmp_path, capsys, change, match):
    (tmp_path / "body.inp").write_text(DECK.replace(*change))
    data = {"carbody": {"model": "deck", "deck": {"file": "body.inp"}},
            "analysis": {"n_modes": 4}}
    fails_cleanly(capsys, ["modes", write_yaml(tmp_path / "c.yaml", data)], match)


def test_a_deck_of_another_format_is_one_line(tmp_path, capsys):
    (tmp_path / "body.cdb").write_text(DECK)
    data = {"carbody": {"model": "deck", "deck": {"file": "body.cdb"}}}
    fails_cleanly(capsys, ["modes", write_yaml(tmp_path / "c.yaml", data)],
                  "carbody.deck.format: not given")


# --- exchange files of a reduced body --------------------------------------------------------

@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    """A reduced beam body: its manifest and arrays as written (bytes) and its config."""
    folder = tmp_path_factory.mktemp("reduced")
    config = write_yaml(folder / "beam.yaml", BEAM)
    assert main(["reduce", str(config), "--out", str(folder / "red")]) == 0
    return (folder / "red.yaml").read_text(), (folder / "red.npz").read_bytes()


def reseal(manifest, arrays):
    """The manifest with the arrays' and its own hashes recomputed: only content can fail."""
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    data = buffer.getvalue()
    manifest = {**manifest, "arrays": {**manifest["arrays"],
                                       "sha256": hashlib.sha256(data).hexdigest()}}
    manifest["manifest_sha256"] = manifest_digest(manifest)
    return manifest, data


def edit_array(key, change):
    def edit(manifest, arrays):
        arrays[key] = change(np.array(arrays[key], dtype=float))
        return manifest, arrays
    return edit


def edit_manifest(change):
    def edit(manifest, arrays):
        change(manifest)
        return manifest, arrays
    return edit


def _set(array, index, value):
    array[index] = value
    return array


def _move_seat(m):
    m["points"][0]["position"][0] += 0.5


def _rename_seat(m):
    m["points"][0]["name"] = "secondary_9_left"


EXCHANGE = [
    ("a NaN frequency", edit_array("frequency_hz", lambda a: _set(a, 1, np.nan)),
     "frequency_hz is not finite"),
    ("a negative frequency", edit_array("frequency_hz", lambda a: _set(a, 0, -3.0)),
     "frequency_hz must be > 0"),
    ("a zero modal mass", edit_array("modal_mass", lambda a: _set(a, 2, 0.0)),
     "modal_mass must be > 0"),
    ("shapes not of unit modal mass", edit_array("modal_mass", lambda a: _set(a, 2, 1.5)),
     "must be 1 within"),
    ("an infinite shape value", edit_array("point_shapes", lambda a: _set(a, (0, 2, 0), np.inf)),
     "point_shapes is not finite"),
    ("damping above critical", edit_array("damping_ratio", lambda a: _set(a, 0, 1.5)),
     "damping_ratio must be in [0, 1)"),
    ("a zero body mass", edit_array("mass", lambda a: np.float64(0.0)), "mass must be > 0"),
    ("an inertia that is not positive", edit_array("inertia", lambda a: -a),
     "inertia must be a symmetric positive definite"),
    ("the centre of mass off the body", edit_array("centre_of_mass", lambda a: a + 100.0),
     "lies outside the body"),
    ("a mode below 1 mHz", edit_array("frequency_hz", lambda a: _set(a, 0, 1e-5)),
     "is a mechanism"),
    ("a moved seat", edit_manifest(_move_seat), "point 'secondary_1_left' is at"),
    ("a renamed seat", edit_manifest(_rename_seat), "the file has no point 'secondary_1_left'"),
    ("points twice", edit_manifest(lambda m: m["points"].append(dict(m["points"][0]))),
     "points named more than once"),
    ("a deleted key", edit_manifest(lambda m: m.pop("normalisation")),
     "incomplete manifest, missing normalisation"),
    ("points not a list", edit_manifest(lambda m: m.update(points={"a": 1})),
     "points must be a list"),
    ("a position as text", edit_manifest(lambda m: m["points"][0].update(position="3.5, 1, 0")),
     "points[0] must be"),
    ("n_modes as text", edit_manifest(lambda m: m.update(n_modes="six")),
     "n_modes must be an integer"),
    ("another body's manifest", edit_manifest(lambda m: m["source"].update(
        carbody_sha256="0" * 64)), "reduced from another body"),
    ("another length", edit_manifest(lambda m: m["source"].update(length=20.0)),
     "the reduced body is 20.0 m long"),
]


@pytest.mark.parametrize(("edit", "match"), [c[1:] for c in EXCHANGE],
                         ids=[c[0] for c in EXCHANGE])
def test_an_edited_and_resealed_exchange_file_is_refused(tmp_path, capsys, reduced, edit,
                                                         match):
    text, data = reduced
    with np.load(io.BytesIO(data)) as f:
        arrays = {k: f[k] for k in f.files}
    manifest, arrays = edit(yaml.safe_load(text), arrays)
    manifest, data = reseal(manifest, arrays)
    (tmp_path / "red.npz").write_bytes(data)
    write_yaml(tmp_path / "red.yaml", manifest)
    config = nested(BEAM, "carbody", "reduction", "file", value="red.yaml")
    line = fails_cleanly(capsys, ["ride", write_yaml(tmp_path / "c.yaml", config)], match)
    assert line.startswith("error: carbody.reduction.file: ")


UNSEALED = [
    ("an edited manifest", lambda m, d: (m.replace("secondary_1_left", "secondary_1_lefty"), d),
     "manifest_sha256 does not match"),
    ("truncated arrays", lambda m, d: (m, d[: len(d) // 2]), "sha256 does not match"),
    ("an older schema", lambda m, d: (m.replace("carbody.reduced/2", "carbody.reduced/1"), d),
     "older carbody"),
    ("a manifest that is not YAML", lambda m, d: ("points: [\n" + m, d), "not a YAML manifest"),
    ("no arrays file", lambda m, d: (m, None), "is missing"),
]


@pytest.mark.parametrize(("edit", "match"), [c[1:] for c in UNSEALED],
                         ids=[c[0] for c in UNSEALED])
def test_an_exchange_file_edited_without_resealing_is_refused(tmp_path, capsys, reduced, edit,
                                                              match):
    manifest, data = edit(*reduced)
    (tmp_path / "red.yaml").write_text(manifest)
    if data is not None:
        (tmp_path / "red.npz").write_bytes(data)
    config = nested(BEAM, "carbody", "reduction", "file", value="red.yaml")
    fails_cleanly(capsys, ["ride", write_yaml(tmp_path / "c.yaml", config)], match)


# --- command-line arguments ------------------------------------------------------------------

ARGUMENTS = [
    (["convergence", "--n-modes", "-1"], "argument --n-modes: must be an integer >= 1"),
    (["convergence", "--n-modes", "many"], "argument --n-modes: must be an integer >= 1"),
    (["convergence", "--tolerance", "2"], "argument --tolerance: must be a number between"),
    (["reduce", "--out", ""], "argument --out: must be a file name, not empty"),
    (["reduce"], "the following arguments are required: --out"),
    (["run", "--out", " "], "argument --out: must be a file name"),
    (["view", "--port", "http"], "argument --port: invalid int value: 'http'"),
    (["export-inp", "c.yaml", ""], "argument out: must be a file name, not empty"),
    (["tune", "--json", ""], "argument --json: must be a file name, not empty"),
    (["check"], "the following arguments are required: --golden"),
    (["sweep", "c.yaml", "--json", "o.json", "--workers", "0"],
     "argument --workers: must be an integer from 1 to 1024"),
    (["reproduce", "wang2022", "--seed", "-4"], "argument --seed"),
    (["fly"], "invalid choice: 'fly'"),
    (["modes", "--nonsense"], "unrecognized arguments: --nonsense"),
]


@pytest.mark.parametrize(("argv", "match"), ARGUMENTS, ids=[" ".join(a[0]) for a in ARGUMENTS])
def test_a_bad_argument_is_one_line(capsys, argv, match):
    fails_cleanly(capsys, argv, match)


def test_a_worker_that_dies_is_one_line(monkeypatch, capsys):
    from concurrent.futures.process import BrokenProcessPool

    import studies.cli

    def dies(args):
        raise BrokenProcessPool("A process in the process pool was terminated abruptly")

    monkeypatch.setattr(studies.cli, "_modes", dies)
    assert main(["modes"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("error: a worker process died") and len(err.splitlines()) == 1


def test_the_installed_command_prints_one_line_and_no_traceback(tmp_path):
    # the real process, with its own logging set-up: a configuration, a mesh and an argument
    cases = [["modes", str(write_yaml(tmp_path / "w.yaml", CONFIGS[0][1]))],
             ["modes", str(mesh_config(tmp_path, MESHES[0][1]))],
             ["convergence", "--n-modes", "-1"]]
    for argv in cases:
        done = subprocess.run([sys.executable, "-m", "studies", *argv], capture_output=True,
                              text=True, timeout=120, cwd=tmp_path)
        assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
        assert len(done.stderr.strip().splitlines()) == 1, done.stderr
