"""The mode-shape viewer without a browser: geometry, scaling, the scene, the page, the command."""

import dataclasses
import os
import re
import socket
import threading
import urllib.request
from pathlib import Path

import numpy as np
import pytest
import umsgpack

from fem.shell_mesh import split_quads
from studies.cli import main
from studies.config import load_config, parse_config
from studies.errors import UserError
from studies.models.modes import modal_analysis
from studies.viewer.geometry import (
    VIRIDIS,
    beam_box_surface,
    drawn_modes,
    node_frames,
    shell_surface,
    vertex_displacements,
    viridis,
)
from studies.viewer.mode_set import (
    ModeSet,
    default_mode,
    load_mode_set,
    mode_set_from_analysis,
    mode_set_from_reduced,
    select_modes,
)
from studies.viewer.page import pack_commands, page_html
from studies.viewer.scene import build_scene, surface_of
from studies.viewer.server import LiveServer

SMALL_SHELL = {"carbody": {"model": "shell", "length": 6.0, "shell": {
    "width": 2.0, "height": 2.0, "element_size": 0.5, "corner_radius": 0.3,
    "thickness": 0.004, "end_walls": True}}, "analysis": {"n_modes": 4}}


@pytest.fixture(scope="module")
def beam_modes():
    return mode_set_from_analysis(modal_analysis(load_config(None)))


@pytest.fixture(scope="module")
def shell_modes():
    return mode_set_from_analysis(modal_analysis(parse_config(SMALL_SHELL, "small shell")))


def normals(vertices, triangles):
    a, b, c = (vertices[triangles[:, i]] for i in range(3))
    return np.cross(b - a, c - a)


# ---------------------------------------------------------------- geometry
def test_split_quads_keeps_area_and_orientation():
    nodes = np.array([[0, 0, 0], [2, 0, 0], [2, 1, 0], [0, 1, 0]], float)
    triangles = split_quads([[0, 1, 2, 3]])
    n = normals(nodes, triangles)
    assert triangles.shape == (2, 3)
    assert np.allclose(0.5 * np.linalg.norm(n, axis=1).sum(), 2.0)   # the quad's area
    assert np.all(n[:, 2] > 0), "both triangles face +z like the quad"


def test_shell_surface_has_one_vertex_per_node(shell_modes):
    surface = surface_of(shell_modes)
    assert len(surface.vertices) == len(shell_modes.nodes)
    assert np.array_equal(surface.node_of_vertex, np.arange(len(shell_modes.nodes)))
    assert not surface.offsets.any()
    direct = shell_surface(shell_modes.nodes, triangles=shell_modes.triangles)
    assert np.array_equal(direct.triangles, surface.triangles)


def test_node_frames_of_a_beam_along_x_are_the_global_axes():
    nodes = np.column_stack([np.linspace(0, 10, 6), np.zeros(6), np.zeros(6)])
    frames = node_frames(nodes, np.column_stack([np.arange(5), np.arange(1, 6)]))
    assert np.allclose(frames, np.eye(3))


def test_beam_box_is_a_convex_box_with_outward_faces():
    n = 11
    nodes = np.column_stack([np.linspace(0, 20, n), np.zeros(n), np.zeros(n)])
    lines = np.column_stack([np.arange(n - 1), np.arange(1, n)])
    surface = beam_box_surface(nodes, lines, 3.0, 2.0)
    assert len(surface.vertices) == 8 * n + 4 * 2
    assert len(surface.triangles) == 8 * (n - 1) + 2 * 2
    low, high = surface.vertices.min(axis=0), surface.vertices.max(axis=0)
    assert np.allclose(low, [0, -1.5, -1.0]) and np.allclose(high, [20, 1.5, 1.0])
    centroid = surface.vertices[surface.triangles].mean(axis=1)
    outward = np.einsum("ij,ij->i", normals(surface.vertices, surface.triangles),
                        centroid - [10, 0, 0])
    assert np.all(outward > 0), "every face of the convex box faces away from its centre"
    area = 0.5 * np.linalg.norm(normals(surface.vertices, surface.triangles), axis=1).sum()
    assert area == pytest.approx(2 * (3 + 2) * 20 + 2 * 3 * 2)


def test_rigid_motion_of_nodes_moves_every_vertex_rigidly():
    rng = np.random.default_rng(6)
    nodes = np.column_stack([np.linspace(0, 5, 4), rng.standard_normal((4, 2)) * 0.1])
    surface = beam_box_surface(nodes, [[0, 1], [1, 2], [2, 3]], 1.0, 0.5)
    t, theta = rng.standard_normal(3), rng.standard_normal(3)
    shapes = np.concatenate([t + np.cross(theta, nodes), np.tile(theta, (4, 1))], axis=1)
    d = vertex_displacements(surface, shapes[:, :, None])
    assert d.shape == (1, len(surface.vertices), 3)
    np.testing.assert_allclose(d[0], t + np.cross(theta, surface.vertices), atol=1e-12)


def test_viridis_ends_and_clipping():
    colours = viridis(np.array([-1.0, 0.0, 0.5, 1.0, 2.0]))
    assert colours.dtype == np.uint8
    assert np.array_equal(colours[[0, 1]], VIRIDIS[[0, 0]])
    assert np.array_equal(colours[[3, 4]], VIRIDIS[[-1, -1]])
    assert np.array_equal(colours[2], VIRIDIS[5])


def test_drawn_modes_reach_the_peak_and_colour_it_yellow():
    rng = np.random.default_rng(1)
    d = rng.standard_normal((2, 50, 3))
    morphs, colours, factors = drawn_modes(d, 1.5)
    size = np.linalg.norm(morphs, axis=2)
    np.testing.assert_allclose(size.max(axis=1), 1.5, rtol=1e-6)
    np.testing.assert_allclose(morphs, d * factors[:, None, None], rtol=1e-6)
    top = size.argmax(axis=1)
    assert np.array_equal(colours[[0, 1], top], VIRIDIS[[-1, -1]])


# ---------------------------------------------------------------- modes
def test_node_shapes_follow_the_dof_layout(beam_modes):
    shapes = modal_analysis(load_config(None)).modes.shapes
    node, component, mode = 37, 4, 2
    assert beam_modes.node_shapes[node, component, mode] == shapes[6 * node + component, mode]


def test_default_mode_is_the_first_vertical_bending(beam_modes):
    assert default_mode(beam_modes.labels) == 1
    assert default_mode(("1st racking", "1st vertical bending", "2nd vertical bending")) == 2
    assert default_mode(("1st racking", "1st torsion")) == 1


def test_select_modes_keeps_order_and_drops_repeats():
    labels = ("a", "b", "c")
    assert select_modes(labels, None) == [0]
    assert select_modes(labels, [3, 1, 3]) == [2, 0]


@pytest.mark.parametrize("number", [0, 4, -1])
def test_a_mode_out_of_range_names_the_option_and_the_range(number):
    with pytest.raises(UserError, match=rf"--mode {number}: .* allowed 1 to 3"):
        select_modes(("a", "b", "c"), [number])


# ---------------------------------------------------------------- scene and page
def test_scene_has_the_mesh_its_morph_targets_and_the_legend(shell_modes):
    title, commands = build_scene(shell_modes, [1, 3], scale=0.2)
    assert commands[0]["type"] == "set_object" and commands[0]["path"] == "/meshcat/carbody"
    obj = commands[0]["object"]
    data = obj["geometries"][0]["data"]
    position = np.frombuffer(data["attributes"]["position"]["array"].data, np.float32)
    assert len(position) == 3 * len(shell_modes.nodes)
    assert np.allclose(position.reshape(-1, 3).min(0), -position.reshape(-1, 3).max(0), atol=1e-5)
    assert set(data["attributes"]) == {"position", "color", "color_1"}
    assert data["attributes"]["color"]["normalized"] and data["morphTargetsRelative"]
    morphs = [np.frombuffer(m["array"].data, np.float32).reshape(-1, 3)
              for m in data["morphAttributes"]["position"]]
    assert [np.linalg.norm(m, axis=1).max() for m in morphs] == pytest.approx([0.2, 0.2])
    index = np.frombuffer(data["index"]["array"].data, np.uint16)
    assert np.array_equal(index.reshape(-1, 3), shell_modes.triangles)
    info = obj["object"]["userData"]["carbody"]
    assert [m["mode"] for m in info["modes"]] == [1, 3] and info["peak_m"] == 0.2
    assert info["modes"][1]["frequency_hz"] == shell_modes.frequency_hz[2]
    assert info["modes"][1]["label"] == shell_modes.labels[2]
    hidden = {c["path"] for c in commands if c.get("property") == "visible"}
    assert hidden == {"/Grid", "/Axes", "/Background"}


def test_default_scale_is_five_percent_of_the_body_length(beam_modes):
    _, commands = build_scene(beam_modes)
    info = commands[0]["object"]["object"]["userData"]["carbody"]
    assert info["peak_m"] == pytest.approx(0.05 * 24.5)
    assert [m["label"] for m in info["modes"]] == ["1st vertical bending"]
    assert info["n_vertices"] == 8 * 101 + 8


def test_packed_commands_decode_to_the_same_scene(beam_modes):
    _, commands = build_scene(beam_modes, [2])
    packed = pack_commands(commands)
    back = umsgpack.unpackb(packed[0])
    assert back["object"]["object"]["userData"] == commands[0]["object"]["object"]["userData"]
    assert umsgpack.unpackb(packed[1]) == commands[1]


def test_static_page_is_self_contained(beam_modes):
    from studies.viewer.page import _viewer_js_path

    _, commands = build_scene(beam_modes)
    page = page_html("t", pack_commands(commands))
    viewer_js = _viewer_js_path().read_text(encoding="utf-8")
    assert viewer_js in page, "meshcat's viewer script is inline"
    ours = page.replace(viewer_js, "")
    links = re.findall(r"""(?:src|href)\s*=\s*["']?([^"' >]*)""", ours)
    assert links == ["data:,"], "nothing to fetch but an empty icon"
    assert "viewer.connect" not in ours
    assert len(re.findall(r'class="carbody-command"', ours)) == len(commands)
    live = page_html("t")
    assert '<script src="main.min.js">' in live and "viewer.connect();" in live


# ---------------------------------------------------------------- reduced-body files
def reduced_body(mode_set, n_modes=None, **fields):
    from reduction.export import ReducedBody

    n = n_modes or len(mode_set.frequency_hz)
    return ReducedBody(
        frequency_hz=mode_set.frequency_hz[:n], damping_ratio=np.full(n, 0.02),
        modal_mass=np.ones(n), point_names=("a",), point_positions=np.zeros((1, 3)),
        point_shapes=mode_set.node_shapes[:1, :, :n], mass=1.0, centre_of_mass=np.zeros(3),
        inertia=np.eye(3), nodes=mode_set.nodes, node_shapes=mode_set.node_shapes[:, :, :n],
        **fields)


def test_modes_from_a_reduced_body_with_triangles(shell_modes):
    body = reduced_body(shell_modes, labels=shell_modes.labels, triangles=shell_modes.triangles)
    drawn = mode_set_from_reduced(body, (1.0, 1.0))
    assert drawn.labels == shell_modes.labels
    assert np.array_equal(drawn.triangles, shell_modes.triangles)
    assert len(surface_of(drawn).vertices) == len(shell_modes.nodes)


def test_a_beam_file_without_connectivity_is_drawn_as_a_chain(beam_modes):
    drawn = mode_set_from_reduced(reduced_body(beam_modes), (3.0, 3.0))
    assert np.array_equal(drawn.lines, beam_modes.lines) and drawn.labels[0] == ""


def test_a_file_with_nothing_to_draw_is_a_user_error(shell_modes):
    with pytest.raises(UserError, match="no triangles or lines"):
        mode_set_from_reduced(reduced_body(shell_modes), (1.0, 1.0))
    with pytest.raises(UserError, match="no nodes/node_shapes"):
        mode_set_from_reduced(dataclasses.replace(reduced_body(shell_modes), nodes=None),
                              (1.0, 1.0))


def test_inconsistent_reduced_arrays_are_a_user_error(shell_modes):
    body = reduced_body(shell_modes, triangles=shell_modes.triangles)
    n = len(shell_modes.nodes)
    with pytest.raises(UserError, match=rf"node_shapes has shape \({n}, 6, 3\), expected"):
        mode_set_from_reduced(dataclasses.replace(body, node_shapes=body.node_shapes[..., :3]),
                              (1.0, 1.0))
    with pytest.raises(UserError, match=f"triangles refer to nodes outside 0 .. {n - 1}"):
        mode_set_from_reduced(dataclasses.replace(body, triangles=body.triangles + 1),
                              (1.0, 1.0))


def test_the_configured_reduction_file_replaces_the_solve(tmp_path, beam_modes):
    from reduction.export import write_reduced

    config = load_config(None)
    shapes = beam_modes.node_shapes[:, :, :2] * 2.0       # a file that a solve cannot give
    body = dataclasses.replace(reduced_body(beam_modes, 2), frequency_hz=np.array([1.0, 2.0]),
                               node_shapes=shapes, lines=beam_modes.lines,
                               labels=("file mode a", "file mode b"))
    write_reduced(tmp_path / "body", body)
    reduction = dataclasses.replace(config.carbody.reduction, file=str(tmp_path / "body.npz"))
    config = dataclasses.replace(config, carbody=dataclasses.replace(config.carbody,
                                                                     reduction=reduction))
    drawn = load_mode_set(config)
    assert drawn.labels == ("file mode a", "file mode b")
    assert np.array_equal(drawn.node_shapes, shapes) and "reduced" in drawn.source
    (tmp_path / "broken.yaml").write_text("schema: something else\n")
    broken = dataclasses.replace(reduction, file=str(tmp_path / "broken.yaml"))
    with pytest.raises(UserError, match="carbody.reduction.file: .*schema"):
        load_mode_set(dataclasses.replace(config, carbody=dataclasses.replace(
            config.carbody, reduction=broken)))
    missing = dataclasses.replace(reduction, file=str(tmp_path / "absent"))
    config = dataclasses.replace(config, carbody=dataclasses.replace(config.carbody,
                                                                     reduction=missing))
    assert load_mode_set(config).labels[0] == "1st vertical bending", "absent file: solved"


# ---------------------------------------------------------------- the command
def test_view_html_writes_one_file_atomically(tmp_path, capsys):
    out = tmp_path / "v.html"
    out.write_text("old")
    assert main(["view", "--mode", "1", "2", "--scale", "0.5", "--html", str(out)]) == 0
    text = out.read_text()
    assert text.startswith("<!DOCTYPE html>") and text.count('class="carbody-command"') > 1
    assert "wrote" in capsys.readouterr().out
    assert [p.name for p in tmp_path.iterdir()] == ["v.html"], "no temporary file left"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--mode", "21"], "--mode 21: the body has 20 elastic modes"),
        (["--scale", "-1"], "--scale -1.0: must be a positive length in m"),
        (["--scale", "nan"], "--scale nan"),
        (["--port", "70000"], "--port 70000: must be 1 to 65535"),
        (["--port", "7000"], "--port 7000: only for the live server, not with --html"),
        (["--html", "/nonexistent/dir/v.html"], "--html /nonexistent/dir/v.html: the folder"),
    ],
)
def test_view_user_errors_are_one_line_and_status_2(tmp_path, capsys, argv, message):
    out = [] if "--html" in argv else ["--html", str(tmp_path / "v.html")]
    assert main(["view", *argv, *out]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and message in err and err.count("\n") == 1
    assert not (tmp_path / "v.html").exists()


def test_mode_set_is_a_frozen_dataclass(beam_modes):
    with pytest.raises(dataclasses.FrozenInstanceError):
        beam_modes.labels = ()
    assert isinstance(beam_modes, ModeSet)


# ---------------------------------------------------------------- the live server
def listening_addresses(pid):
    """Local addresses (hex, as /proc/net/tcp* spells them) that process ``pid`` listens on."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except FileNotFoundError:        # closed meanwhile
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = []
    for table in ("tcp", "tcp6"):
        for row in Path(f"/proc/net/{table}").read_text().splitlines()[1:]:
            fields = row.split()
            if fields[3] == "0A" and fields[9] in inodes:          # state LISTEN
                found.append(fields[1].split(":")[0])
    return found


LOOPBACK = {"0100007F", "00000000000000000000000001000000", "0000000000000000FFFF00000100007F"}


@pytest.fixture
def server(beam_modes):
    title, commands = build_scene(beam_modes, [1, 2])
    ready, box = threading.Event(), {}

    def run():
        box["server"] = LiveServer(title, commands)
        ready.set()
        box["server"].run()

    thread = threading.Thread(target=run)
    thread.start()
    assert ready.wait(30)
    yield box["server"]
    box["server"].stop()
    thread.join(10)
    assert not thread.is_alive()


def test_live_server_serves_page_script_and_scene_on_loopback_only(server):
    page = urllib.request.urlopen(server.url, timeout=10).read().decode()
    assert "viewer.connect();" in page and 'class="carbody-command"' not in page
    script = urllib.request.urlopen(server.url + "main.min.js", timeout=10).read()
    assert len(script) > 100_000
    addresses = listening_addresses(os.getpid())
    assert addresses and set(addresses) <= LOOPBACK, addresses
    first = _first_websocket_message(server.url.replace("http", "ws").replace("/static/", "/"))
    assert umsgpack.unpackb(first)["type"] == "set_object", "the mesh comes first"


def _first_websocket_message(url):
    import asyncio

    from tornado.websocket import websocket_connect

    async def receive():
        connection = await websocket_connect(url)
        message = await connection.read_message()
        connection.close()
        return message

    return asyncio.run(asyncio.wait_for(receive(), 10))


def test_a_port_in_use_is_a_user_error():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with pytest.raises(UserError, match=rf"--port {port}: cannot listen on 127.0.0.1"):
            LiveServer("t", [], port)
