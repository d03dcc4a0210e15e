"""Mode shapes in the browser: a meshcat scene, served live on 127.0.0.1 or written as one HTML.

``carbody view [CONFIG] [--mode N ...] [--scale S] [--html OUT] [--port P]`` (docs/viewer.md).

The body is one three.js mesh (:mod:`studies.viewer_geometry`: shell triangles with one vertex
per FE node, or a box section swept along a beam) sent to the page in a single meshcat
``set_object`` command: the undeformed positions, and per requested mode a relative *morph
target* (the mode shape scaled to a peak displacement of ``--scale``, default 5 % of the body
length) and a vertex colour attribute (viridis of the displacement magnitude). The page's own
script (studies.viewer_page) swings the chosen mode's morph influence as ``sin(2 pi t / 2 s)``, so
the browser deforms the mesh on the GPU and nothing is streamed; it draws the undeformed body
as a translucent ghost sharing the geometry, the legend (mode, frequency, label, colour
scale) and the mode buttons (keys: arrows, digits, space).

The live server (studies.viewer_server) is meshcat's own tornado/ZMQ bridge run in this
process, with three defects of meshcat 0.3.2's ``servers/zmqserver.py`` designed out: it
listens on 127.0.0.1 only (its ``Application.listen`` binds every interface), logs nothing per page
load (its stderr logging hangs it when piped) and replays a page's scene objects first.
Ctrl-C or SIGTERM stops the loop and closes the sockets; no child process is started. The
``--html`` file is written with no server at all: the same page with meshcat's viewer script
inline and each command as base64 msgpack, written atomically.
"""

import logging
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .config import source_label
from .errors import UserError
from .viewer_geometry import (
    VIRIDIS,
    beam_box_surface,
    drawn_modes,
    shell_surface,
    split_quads,
    vertex_displacements,
)
from .viewer_page import pack_commands, page_html, write_html
from .viewer_server import LiveServer, serve

__all__ = [
    "LiveServer",
    "ModeSet",
    "build_scene",
    "default_mode",
    "load_mode_set",
    "mode_set_from_analysis",
    "mode_set_from_reduced",
    "page_html",
    "pack_commands",
    "scene_commands",
    "select_modes",
    "serve",
    "surface_of",
    "view_command",
    "write_html",
]

log = logging.getLogger(__name__)

PEAK_FRACTION = 0.05        # default peak displacement of the drawing / body length
PERIOD_S = 2.0              # period of the drawn oscillation (not the mode's), s
BODY_PATH = "/meshcat/carbody"
CAMERA_DIRECTION = np.array([0.35, 0.3, 0.89])   # in meshcat's camera frame (x, z, -y)


def _user_error(message):

    return UserError(message)


# ---------------------------------------------------------------- what to draw
@dataclass(frozen=True)
class ModeSet:
    """Mode shapes at the nodes of a body, with what to draw them on.

    Attributes
    ----------
    nodes : (n_nodes, 3) float, m
    node_shapes : (n_nodes, 6, n_modes) float
        ux, uy, uz (m) and rx, ry, rz (rad) per unit modal coordinate.
    frequency_hz : (n_modes,) float, Hz
    labels : tuple of str
        One per mode (``""`` where unknown).
    triangles : (n_triangles, 3) int
        Shell faces, quads already split; may be empty.
    lines : (n_lines, 2) int
        Beam elements, drawn as a swept box when there are no triangles; may be empty.
    section : (float, float), m
        Width and height of the box drawn along ``lines``.
    source : str
        Where the modes come from, for the page title.
    """

    nodes: np.ndarray
    node_shapes: np.ndarray
    frequency_hz: np.ndarray
    labels: tuple
    triangles: np.ndarray
    lines: np.ndarray
    section: tuple
    source: str


def _connectivity(value, k):
    return np.zeros((0, k), np.int64) if value is None else np.asarray(value, np.int64)


def _section(config):
    beam = config.carbody.beam
    return (float(beam.section_width), float(beam.section_height))


def mode_set_from_analysis(result):
    """The modes of a :func:`studies.modes.modal_analysis` result.

    Parameters
    ----------
    result : studies.modes.ModalAnalysis

    Returns
    -------
    ModeSet
        Beam models give ``lines`` (their elements), shell and mesh models ``triangles``
        (quads split); ring-frame beams of shells lie on the shell and are not drawn.
    """
    mesh, modes = result.model.mesh, result.modes
    nodes = np.asarray(mesh.nodes, float)
    n_modes = modes.shapes.shape[1]
    labels = tuple(modes.labels) or ("",) * n_modes
    if hasattr(mesh, "quads"):
        triangles = np.concatenate([split_quads(mesh.quads), _connectivity(mesh.triangles, 3)])
        lines = _connectivity(None, 2)
    else:
        triangles, lines = _connectivity(None, 3), _connectivity(mesh.elements, 2)
    return ModeSet(nodes, modes.shapes.reshape(len(nodes), 6, n_modes), modes.frequency_hz,
                   labels, triangles, lines, _section(result.config),
                   f"{source_label(result.config.source)} ({result.config.carbody.model})")


def mode_set_from_reduced(body, section, source="reduced body"):
    """The modes of a reduced-body exchange file (``reduction.export.ReducedBody``).

    Draws the file's ``triangles``, else its ``lines``; a file with neither but with collinear
    nodes (a beam body) is drawn as a chain of its nodes in order.

    Parameters
    ----------
    body : reduction.export.ReducedBody
        With ``nodes`` and ``node_shapes``.
    section : (float, float), m
        Box section drawn along lines.
    source : str

    Returns
    -------
    ModeSet

    Raises
    ------
    studies.cli.UserError
        No node shapes, or nothing to draw them on.
    """
    nodes, shapes = body.nodes, body.node_shapes
    if nodes is None or shapes is None:
        raise _user_error(f"{source}: the reduced-body file has no nodes/node_shapes to draw")
    nodes, shapes = np.asarray(nodes, float), np.asarray(shapes, float)
    frequency_hz = np.asarray(body.frequency_hz, float)
    labels = tuple(body.labels or ("",) * len(frequency_hz))
    triangles = _connectivity(body.triangles, 3)
    lines = _connectivity(body.lines, 2)
    expected = (len(nodes), 6, len(frequency_hz))
    if shapes.shape != expected or len(labels) != len(frequency_hz):
        raise _user_error(f"{source}: node_shapes has shape {shapes.shape}, expected "
                          f"{expected}, and {len(labels)} labels for {expected[2]} modes")
    for name, connectivity in (("triangles", triangles), ("lines", lines)):
        if len(connectivity) and not 0 <= connectivity.min() <= connectivity.max() < len(nodes):
            raise _user_error(f"{source}: {name} refer to nodes outside 0 .. {len(nodes) - 1}")
    if not len(triangles) and not len(lines):
        if not _collinear(nodes):
            raise _user_error(f"{source}: the reduced-body file has no triangles or lines "
                              "to draw its nodes with (write it with the mesh connectivity)")
        lines = np.column_stack([np.arange(len(nodes) - 1), np.arange(1, len(nodes))])
    return ModeSet(nodes, shapes, frequency_hz, labels, triangles, lines, tuple(section), source)


def _collinear(nodes):
    if len(nodes) < 2:
        return False
    centred = nodes - nodes.mean(axis=0)
    s = np.linalg.svd(centred, compute_uv=False)
    return bool(s[0] > 0 and s[1] <= 1e-9 * s[0])


def _reduction_file(config):
    """The configured reduction file if it exists yet (else the modes are solved)."""
    from .reduce import reduction_file

    path = reduction_file(config)
    if path is None:
        return None
    if any((path.parent / (path.name + suffix)).is_file() for suffix in ("", ".yaml", ".npz")):
        return path
    log.info("carbody.reduction.file %s does not exist yet: solving the modes", path)
    return None


def load_mode_set(config):
    """The modes to draw: from the configured reduction file if it has node shapes, else solved.

    Parameters
    ----------
    config : studies.config.Config

    Returns
    -------
    ModeSet
    """
    path = _reduction_file(config)
    if path is not None:
        from reduction.export import ReducedFileError, read_reduced

        try:
            body = read_reduced(path)
        except ReducedFileError as e:
            raise _user_error(f"carbody.reduction.file: {e}") from e
        if body.node_shapes is not None:
            return mode_set_from_reduced(body, _section(config), f"{path.name} (reduced)")
        log.warning("%s has no node shapes: solving the modes instead", path)
    from .modes import modal_analysis

    return mode_set_from_analysis(modal_analysis(config))


def surface_of(mode_set):
    """The :class:`~studies.viewer_geometry.Surface` of a mode set (triangles, else a box)."""
    if len(mode_set.triangles):
        return shell_surface(mode_set.nodes, triangles=mode_set.triangles)
    if len(mode_set.lines):
        return beam_box_surface(mode_set.nodes, mode_set.lines, *mode_set.section)
    raise _user_error(f"{mode_set.source}: nothing to draw (no triangles and no lines)")


def default_mode(labels):
    """1-based number of the first mode labelled vertical bending, else 1."""
    return next((i + 1 for i, label in enumerate(labels) if "vertical bending" in label), 1)


def select_modes(labels, requested):
    """0-based indices of the requested 1-based elastic modes, in order, without repeats.

    Raises
    ------
    studies.cli.UserError
        A number outside 1 .. ``len(labels)``.
    """
    if not requested:
        return [default_mode(labels) - 1]
    n = len(labels)
    for number in requested:
        if not 1 <= number <= n:
            raise _user_error(f"--mode {number}: the body has {n} elastic modes "
                              f"(analysis.n_modes), allowed 1 to {n}")
    return list(dict.fromkeys(number - 1 for number in requested))


# ---------------------------------------------------------------- the meshcat scene
_EXT = {np.dtype(np.uint8): ("Uint8Array", 0x12), np.dtype(np.uint16): ("Uint16Array", 0x14),
        np.dtype(np.uint32): ("Uint32Array", 0x16), np.dtype(np.float32): ("Float32Array", 0x17)}


def _attribute(array, normalized=False, name=None):
    """A three.js buffer attribute as meshcat's msgpack extension types carry it."""
    import umsgpack

    array = np.ascontiguousarray(array)
    typename, code = _EXT[array.dtype]
    data = {"itemSize": array.shape[1] if array.ndim == 2 else 1, "type": typename,
            "array": umsgpack.Ext(code, array.tobytes()), "normalized": normalized}
    if name is not None:
        data["name"] = name
    return data


def _uuid(name):
    import uuid

    return str(uuid.uuid5(uuid.NAMESPACE_URL, f"carbody/{name}"))


def scene_commands(surface, morphs, colours, info):
    """The meshcat commands of the scene: the body mesh, then camera, lights and backdrop.

    Parameters
    ----------
    surface : studies.viewer_geometry.Surface
    morphs : (n_modes, n_vertices, 3) float32, m
    colours : (n_modes, n_vertices, 3) uint8
    info : dict
        JSON-ready legend data, stored as ``userData.carbody`` of the mesh.

    Returns
    -------
    list of dict
        Lowered commands (meshcat's wire format), the ``set_object`` first.
    """
    vertices = surface.vertices
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    centre, extent = 0.5 * (low + high), float(max(np.max(high - low), 1e-9))
    radius = 0.5 * float(np.linalg.norm(high - low)) or extent
    index_type = np.uint16 if len(vertices) <= 0xFFFF else np.uint32
    attributes = {"position": _attribute((vertices - centre).astype(np.float32)),
                  "color": _attribute(colours[0], normalized=True)}
    attributes.update({f"color_{k}": _attribute(c, normalized=True)
                       for k, c in enumerate(colours[1:], start=1)})
    geometry = {"uuid": _uuid("geometry"), "type": "BufferGeometry", "data": {
        "attributes": attributes,
        "index": _attribute(surface.triangles.astype(index_type).ravel()),
        "morphAttributes": {"position": [_attribute(m, name=f"mode {d['mode']}")
                                         for m, d in zip(morphs, info["modes"], strict=True)]},
        "morphTargetsRelative": True}}
    material = {"uuid": _uuid("material"), "type": "MeshLambertMaterial", "color": 0xFFFFFF,
                "vertexColors": True, "side": 2}
    body = {"metadata": {"version": 4.5, "type": "Object"}, "geometries": [geometry],
            "materials": [material],
            "object": {"uuid": _uuid("object"), "type": "Mesh", "name": "carbody",
                       "geometry": geometry["uuid"], "material": material["uuid"],
                       "matrix": np.eye(4).ravel().tolist(), "userData": {"carbody": info}}}
    camera = "/Cameras/default/rotated/<object>"   # y up in this frame: (x, z, -y) of the body
    # three-quarter view from -y, the bounding sphere inside meshcat's 75 degree vertical view
    eye = CAMERA_DIRECTION / np.linalg.norm(CAMERA_DIRECTION) * radius / np.sin(np.radians(37.5))
    properties = [("/Grid", "visible", False), ("/Axes", "visible", False),
                  ("/Background", "visible", False),
                  (camera, "position", eye.tolist()),
                  (camera, "near", extent / 1000.0), (camera, "far", 50.0 * extent)]
    for name, sign in (("PointLightPositiveX", -1.0), ("PointLightNegativeX", 1.0)):
        light = f"/Lights/{name}/<object>"
        properties += [(light, "position", [sign * extent, sign * extent, extent]),
                       (light, "distance", 0.0)]
    return [{"type": "set_object", "path": BODY_PATH, "object": body}] + [
        {"type": "set_property", "path": p, "property": k, "value": v} for p, k, v in properties]


# ---------------------------------------------------------------- the command
def _checked_options(args):
    scale, port = getattr(args, "scale", None), getattr(args, "port", None)
    if scale is not None and not (math.isfinite(scale) and scale > 0):
        raise _user_error(f"--scale {scale}: must be a positive length in m")
    if port is not None and not 1 <= port <= 65535:
        raise _user_error(f"--port {port}: must be 1 to 65535")
    html = getattr(args, "html", None)
    if html is not None and port is not None:
        raise _user_error(f"--port {port}: only for the live server, not with --html")
    if html is not None and not Path(html).parent.resolve().is_dir():
        raise _user_error(f"--html {html}: the folder {Path(html).parent} does not exist")


def build_scene(mode_set, modes=None, scale=None):
    """Surface, scaled modes and commands of the chosen modes of a mode set.

    Parameters
    ----------
    mode_set : ModeSet
    modes : list of int, optional
        1-based elastic mode numbers; default :func:`default_mode`.
    scale : float, optional
        Peak displacement of the drawing, m; default 5 % of the body's largest extent.

    Returns
    -------
    (str, list of dict)
        The page title and the lowered commands.
    """
    chosen = select_modes(mode_set.labels, modes)
    surface = surface_of(mode_set)
    extent = float(np.max(np.ptp(surface.vertices, axis=0)))
    peak = scale if scale is not None else PEAK_FRACTION * extent
    morphs, colours, factors = drawn_modes(
        vertex_displacements(surface, mode_set.node_shapes[:, :, chosen]), peak)
    title = f"carbody modes: {mode_set.source}"
    info = {"title": title, "peak_m": peak, "period_s": PERIOD_S, "source": mode_set.source,
            "n_nodes": len(mode_set.nodes), "n_vertices": len(surface.vertices),
            "colormap": ["#%02x%02x%02x" % tuple(int(c) for c in rgb) for rgb in VIRIDIS],
            "modes": [{"mode": i + 1, "frequency_hz": float(mode_set.frequency_hz[i]),
                       "label": mode_set.labels[i], "scale": float(f)}
                      for i, f in zip(chosen, factors, strict=True)]}
    return title, scene_commands(surface, morphs, colours, info)


def view_command(args):
    """``carbody view``: write ``--html OUT`` or serve live until Ctrl-C (docs/viewer.md)."""
    from .config import load_config

    _checked_options(args)
    mode_set = load_mode_set(load_config(args.config))
    title, commands = build_scene(mode_set, args.mode, args.scale)
    if args.html:
        try:
            write_html(args.html, title, pack_commands(commands))
        except OSError as e:
            raise _user_error(f"--html {args.html}: cannot write ({e.strerror or e})") from e
        print(f"wrote {args.html}")
        return

    def ready(url):
        print(f"serving {url}  (127.0.0.1 only; Ctrl-C stops)", flush=True)

    serve(title, commands, args.port, ready)
    print("stopped", flush=True)

