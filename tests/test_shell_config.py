"""The shell carbody from the configuration: keys, errors, `carbody modes` and `export-inp`."""

import json

import numpy as np
import pytest

from studies.cli import main
from studies.config import ConfigError, builtin_config, load_config, parse_config
from studies.models.carbody import build_model

SMALL = {"carbody": {"model": "shell", "length": 6.0,
                     "shell": {"width": 1.0, "height": 1.0, "element_size": 0.25,
                               "thickness": 0.01, "end_walls": True}},
         "analysis": {"n_modes": 6}}


def small(**shell):
    data = json.loads(json.dumps(SMALL))
    data["carbody"]["shell"].update(shell)
    return data


def test_one_thickness_sets_every_panel_and_a_mapping_sets_each():
    shell = parse_config(small(thickness=0.008)).carbody.shell
    assert (shell.thickness.floor, shell.thickness.roof, shell.thickness.end) == (0.008,) * 3
    shell = parse_config(small(thickness={"floor": 0.02, "side": 0.005, "roof": 0.004,
                                          "end": 0.003})).carbody.shell
    assert (shell.thickness.floor, shell.thickness.side) == (0.02, 0.005)


@pytest.mark.parametrize(
    ("shell", "pattern"),
    [
        ({"thickness": -0.01}, r"carbody\.shell\.thickness: must be > 0"),
        ({"thickness": {"flor": 0.01}},
         r"carbody\.shell\.thickness\.flor: unknown key; did you mean .floor."),
        ({"material": {"nu": 0.5}}, r"carbody\.shell\.material\.nu: must be in \[0, 0\.5\)"),
        ({"end_walls": "yes"}, r"carbody\.shell\.end_walls: must be true or false"),
        ({"windows": {"count": 3, "width": 1, "height": 0.5, "sides": "top"}},
         r"carbody\.shell\.windows\.sides: must be one of"),
        ({"windows": {"count": 3, "width": 1}}, r"carbody\.shell\.windows\.height: required key"),
        ({"element_size": 0}, r"carbody\.shell\.element_size: must be > 0"),
        ({"double_skin": {"core_depth": -1}}, r"double_skin\.core_depth: must be > 0"),
        ({"underframe": {"sole_bar": {"model": "plate"}}},
         r"underframe\.sole_bar\.model: must be one of 'beam', 'plates'"),
        ({"underframe": {"sole_bar": {"model": "plates", "properties": {
            "area": 1e-3, "I_vertical": 1e-6, "I_lateral": 1e-6, "J": 1e-6,
            "shear_area_vertical": 1e-3, "shear_area_lateral": 1e-3}}}},
         r"underframe\.sole_bar\.properties: is for model 'beam'"),
    ],
)
def test_bad_shell_keys_are_refused(shell, pattern):
    with pytest.raises(ConfigError, match=pattern):
        parse_config(small(**shell))


def test_total_mass_below_the_structure_is_refused():
    with pytest.raises(ConfigError, match=r"total_mass: the structure alone weighs"):
        build_model(parse_config(small(total_mass=10.0)))


def test_total_mass_sets_the_nonstructural_mass():
    model = build_model(parse_config(small(total_mass=2000.0)))
    assert model.mass_properties()[0] == pytest.approx(2000.0, rel=1e-12)


def test_plate_members_keep_the_total_mass_on_the_panels():
    # the webs weigh what their plates weigh; total_mass tops up the panels only
    plates = {"model": "plates", "depth": 0.1, "width": 0.08, "web_thickness": 0.004,
              "flange_thickness": 0.005}
    config = parse_config(small(total_mass=2000.0, underframe={"sole_bar": plates}))
    model = build_model(config)
    assert model.mass_properties()[0] == pytest.approx(2000.0, rel=1e-12)
    web = model.sections["sole_bar"]
    assert float(web.mass_per_area) == pytest.approx(2700.0 * 0.004, rel=1e-15)
    assert model.mesh.group_names[-1] == "sole_bar"


def test_the_builtin_shell_body_weighs_29_t():
    config = builtin_config("wang2022_shell")
    assert config.carbody.model == "shell" and config.carbody.shell.total_mass == 29000.0


def test_modes_of_a_shell_config(tmp_path, capsys):
    path = tmp_path / "tube.yaml"
    path.write_text(json.dumps(SMALL))  # JSON is YAML
    out = tmp_path / "modes.json"
    assert main(["modes", str(path), "--json", str(out)]) == 0
    summary = json.loads(out.read_text())
    assert summary["rigid_body_modes"] == 6 and summary["model"]["type"] == "shell"
    assert len(summary["modes"]) == 6
    kinds = ("vertical bending", "lateral bending", "torsion", "axial", "breathing", "racking",
             "local panel", "end wall")
    assert all(any(k in m["label"] for k in kinds) for m in summary["modes"])


def test_export_inp_writes_a_calculix_deck(tmp_path, capsys):
    path = tmp_path / "tube.yaml"
    path.write_text(json.dumps(SMALL))
    deck = tmp_path / "tube.inp"
    assert main(["export-inp", str(path), str(deck)]) == 0
    text = deck.read_text()
    assert "*ELEMENT, TYPE=S4" in text and "*SHELL SECTION" in text and "*FREQUENCY" in text
    nodes = text.split("*NODE\n", 1)[1].split("*", 1)[0].strip().splitlines()
    assert len(nodes) == len(build_model(parse_config(SMALL)).nodes)


def test_export_inp_refuses_a_beam_and_a_double_skin(tmp_path, capsys):
    beam = tmp_path / "beam.yaml"
    beam.write_text("analysis: {n_modes: 3}\n")
    assert main(["export-inp", str(beam), str(tmp_path / "x.inp")]) == 2
    assert "export-inp needs shell or mesh" in capsys.readouterr().err
    skin = tmp_path / "skin.yaml"
    skin.write_text(json.dumps(small(double_skin={"skin_thickness": 0.003, "core_depth": 0.05})))
    assert main(["export-inp", str(skin), str(tmp_path / "y.inp")]) == 2
    assert "double-skin" in capsys.readouterr().err


def test_a_long_plain_tube_agrees_with_its_equivalent_beam(tmp_path, capsys):
    # 20 m x 0.5 m x 0.7 m, 20 mm walls, no openings or end walls: the first bending modes
    # agree to 0.1 % (tests/test_shell_model.py measures 0.03 %); the table says so
    tube = {"carbody": {"model": "shell", "length": 20.0,
                        "shell": {"width": 0.5, "height": 0.7, "thickness": 0.02,
                                  "element_size": 0.1}},
            "analysis": {"n_modes": 8}}
    path = tmp_path / "tube.yaml"
    path.write_text(json.dumps(tube))
    out = tmp_path / "compare.json"
    assert main(["compare-beam", str(path), "--json", str(out)]) == 0
    rows = {(r["kind"], r["order"]): r for r in json.loads(out.read_text())["rows"]}
    for kind in ("vertical bending", "lateral bending"):
        assert rows[(kind, 1)]["agrees"], rows[(kind, 1)]
        assert abs(rows[(kind, 1)]["ratio"] - 1) < 1e-2


def test_an_imported_mesh_solves_like_the_generated_one(tmp_path, capsys):
    # The generated 6 m tube written as OBJ and read back (carbody.model: mesh) is the same
    # structure node for node: the same frequencies to roundoff.
    from fem.shell_carbody import extruded_carbody

    mesh = extruded_carbody(6.0, 1.0, 1.0, element_size=0.25, end_walls=True)
    lines = [f"v {x:.17g} {y:.17g} {z:.17g}" for x, y, z in mesh.nodes]
    lines += ["f " + " ".join(str(n + 1) for n in q) for q in mesh.quads]
    (tmp_path / "tube.obj").write_text("\n".join(lines) + "\n")
    data = {"carbody": {"model": "mesh", "length": 6.0,
                        "mesh": {"file": "tube.obj", "thickness": 0.01}},
            "analysis": {"n_modes": 6}}
    (tmp_path / "mesh.yaml").write_text(json.dumps(data))
    assert main(["modes", str(tmp_path / "mesh.yaml"), "--json", str(tmp_path / "a.json")]) == 0
    (tmp_path / "gen.yaml").write_text(json.dumps(SMALL))
    assert main(["modes", str(tmp_path / "gen.yaml"), "--json", str(tmp_path / "b.json")]) == 0
    a = [m["frequency_hz"] for m in json.loads((tmp_path / "a.json").read_text())["modes"]]
    b = [m["frequency_hz"] for m in json.loads((tmp_path / "b.json").read_text())["modes"]]
    assert a == pytest.approx(b, rel=1e-9)


def test_a_missing_mesh_file_is_a_config_error(tmp_path, capsys):
    data = {"carbody": {"model": "mesh", "mesh": {"file": "nowhere.stl"}}}
    (tmp_path / "m.yaml").write_text(json.dumps(data))
    assert main(["modes", str(tmp_path / "m.yaml")]) == 2
    assert "carbody.mesh.file" in capsys.readouterr().err


def test_equipment_on_a_patch_counts_in_the_total_mass():
    # 600 kg on a 0.5 m floor patch at x = 2 m of a 6 m body: the body still weighs
    # total_mass, and the centre of mass is the mass-weighted mean of the symmetric
    # 1400 kg shell (x = 3 m) and the patch nodes' mean x (the patch is symmetric: 2 m):
    # (1400 * 3 + 600 * 2) / 2000 = 2.7 m, to roundoff
    data = small(total_mass=2000.0)
    data["carbody"]["point_masses"] = [{"x": 2.0, "mass": 600.0, "patch_radius": 0.5}]
    model = build_model(parse_config(data))
    mass, centre, _ = model.mass_properties()
    assert mass == pytest.approx(2000.0, rel=1e-12)
    assert centre[0] == pytest.approx(2.7, abs=1e-9)


def test_ring_frames_stiffen_the_racking_mode():
    # Racking of an open tube is resisted by the ring-bending of its walls: per metre of
    # body the plate rigidity D = E t^3 / (12 (1 - nu^2)) = 6.55e3 N m. Frames every 1 m add
    # their ring-bending EI = E t d^2 (d + 3 b) / 6 = 1.17e5 N m^2 (fem.properties
    # box_frame_section). With the same mode shape the frequency rises by
    # sqrt(1 + EI / (D s)) = 4.34; the frames' own mass (+12 % on the ring) lowers that by
    # about 5 %: measured 4.24. Tolerance 10 % for the mass and the mode-shape change.
    # This holds for frames on the skin (eccentricity 0). Standing on the inner face (the
    # default eccentricity e = t/2 + d/2) a frame bends with the skin as one transformed
    # section, EI_c = E (I_p + A_p z_p^2 + I_f + A_f z_f^2) about its neutral axis. With the
    # whole 1 m of skin between frames as its flange that gives sqrt(1 + (EI_c - E I_p) /
    # (D s)) = 7.31, an upper bound (shear lag narrows the flange that works with the frame);
    # the frame alone, 4.34, is the lower bound. Measured 6.36.
    from studies.models.modes import modal_analysis

    def racking(**shell):
        data = small(end_walls=False, **shell)
        data["analysis"] = {"n_modes": 40}
        result = modal_analysis(parse_config(data))
        return min(f for f, label in zip(result.modes.frequency_hz, result.modes.labels,
                                         strict=True) if "racking" in label)

    E, nu, t, d, b, tf = 70e9, 0.33, 0.01, 0.1, 0.05, 0.004
    D = E * t**3 / (12 * (1 - nu**2))
    EI = E * tf * d**2 * (d + 3 * b) / 6
    estimate = (1 + EI / (D * 1.0)) ** 0.5
    frames = {"spacing": 1.0, "depth": d, "width": b, "thickness": tf}
    plain = racking()
    assert racking(frames={**frames, "eccentricity": 0.0}) / plain == pytest.approx(estimate,
                                                                                 rel=0.1)
    e = t / 2 + d / 2
    a_p, i_p, a_f, i_f = 1.0 * t, 1.0 * t**3 / 12, 2 * tf * (b + d), EI / E
    z_n = -a_f * e / (a_p + a_f)
    composite = E * (i_p + a_p * z_n**2 + i_f + a_f * (e + z_n) ** 2)
    upper = (1 + (composite - E * i_p) / (D * 1.0)) ** 0.5
    assert estimate < racking(frames=frames) / plain < upper


# ---------------------------------------------------------------- a mesh body's length


def plate_obj(path, x0=-5.0, length=10.0, width=2.0, nx=20, ny=4):
    """An OBJ file of a flat ``length`` x ``width`` plate of quads from x = x0, z = 0."""
    x, y = np.meshgrid(np.linspace(x0, x0 + length, nx + 1), np.linspace(0.0, width, ny + 1))
    lines = [f"v {a!r} {b!r} 0" for a, b in zip(x.ravel().tolist(), y.ravel().tolist(),
                                                strict=True)]
    for j in range(ny):
        for i in range(nx):
            first = j * (nx + 1) + i + 1  # OBJ numbers vertices from 1
            lines.append(f"f {first} {first + 1} {first + nx + 2} {first + nx + 1}")
    path.write_text("\n".join(lines) + "\n")
    return path


def mesh_body(tmp_path, **carbody):
    plate_obj(tmp_path / "plate.obj")
    data = {"carbody": {"model": "mesh", "mesh": {"file": "plate.obj"}, **carbody},
            "analysis": {"n_modes": 4}}
    (tmp_path / "plate.yaml").write_text(json.dumps(data))
    return tmp_path / "plate.yaml"


def test_a_mesh_body_is_as_long_as_its_mesh(tmp_path, capsys):
    path = mesh_body(tmp_path)
    assert main(["modes", str(path), "--json", str(tmp_path / "modes.json")]) == 0
    # Reference: the plate written spans x = -5 ... 5 m, so the body is 10 m long (not the
    # beam default 24.5 m), to round-off of the OBJ's repr() coordinates.
    assert "length 10 m" in capsys.readouterr().out
    report = json.loads((tmp_path / "modes.json").read_text())
    assert report["model"]["length"] == pytest.approx(10.0, rel=1e-15)
    # The mesh is shifted to start at x = 0: its centre of mass (a uniform plate) is at half
    # the length, as for the parametric bodies.
    assert report["model"]["centre_of_mass"][0] == pytest.approx(5.0, rel=1e-12)
    assert build_model(load_config(path)).mesh.nodes[:, 0].min() == 0.0


def test_the_vehicle_sits_on_the_mesh_body(tmp_path):
    from studies.models.reduced_body import attachment_points
    from studies.models.vehicle import build_vehicle

    config = load_config(mesh_body(tmp_path, point_masses=[{"x": 9.0, "mass": 100.0}]))
    # The built-in bogies (centres 8.75 m either side of the middle) do not fit a 10 m body:
    # refused against the mesh's length, not the beam default 24.5 m.
    with pytest.raises(ConfigError, match=r"vehicle\.bogies.*\[0, 10\.0\]"):
        build_vehicle(config)
    data = json.loads((tmp_path / "plate.yaml").read_text())
    data["vehicle"] = {"bogies": {"semi_spacing": 3.0, "half_wheelbase": 1.0},
                       "carbody": {"modes": "rigid"}}
    config = parse_config(data, source=str(tmp_path / "plate.yaml"))
    vehicle = build_vehicle(config)
    # Reference: bogies at L / 2 -/+ 3 m and the centre output at L / 2, L = 10 m.
    assert vehicle.carbody.length == pytest.approx(10.0, rel=1e-15)
    assert vehicle.carbody.x_centre == pytest.approx(5.0, rel=1e-15)
    assert [b.x for b in vehicle.bogies] == pytest.approx([2.0, 8.0], rel=1e-15)
    floor = [p.position[0] for p in attachment_points(config) if p.name.startswith("floor")]
    assert min(floor) >= 0.0 and max(floor) <= 10.0 + 1e-12 and 5.0 in floor


@pytest.mark.parametrize("length", [24.5, 10.1])
def test_a_length_that_is_not_the_mesh_extent_is_refused(tmp_path, capsys, length):
    path = mesh_body(tmp_path, length=length)
    with pytest.raises(ConfigError, match=r"^carbody\.length: .* spans 10 m along x "
                                          r"\(x = -5 to 5 m\); leave carbody\.length out"):
        load_config(path)
    assert main(["modes", str(path)]) == 2
    assert f"carbody.length: {length}" in capsys.readouterr().err


def test_the_mesh_extent_given_as_length_is_accepted(tmp_path):
    # Written to 17 digits by repr(): the extent is 10 m to round-off, well within 1e-6.
    assert load_config(mesh_body(tmp_path, length=10.0)).carbody.length == pytest.approx(10.0)
