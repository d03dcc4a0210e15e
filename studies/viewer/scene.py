"""Mode shapes in the browser: a meshcat scene, served live on 127.0.0.1 or written as one HTML.

``carbody view [CONFIG] [--mode N ...] [--scale S] [--html OUT] [--port P]`` (docs/viewer.md).

The body is one three.js mesh (:mod:`studies.viewer.geometry`: shell triangles with one vertex
per FE node, or a box section swept along a beam) sent to the page in a single meshcat
``set_object`` command: the undeformed positions, and per requested mode a relative *morph
target* (the mode shape scaled to a peak displacement of ``--scale``, default 5 % of the body
length) and a vertex colour attribute (viridis of the displacement magnitude). The page's own
script (studies.viewer.page) swings the chosen mode's morph influence as ``sin(2 pi t / 2 s)``, so
the browser deforms the mesh on the GPU and nothing is streamed; it draws the undeformed body
as a translucent ghost sharing the geometry, the legend (mode, frequency, label, colour
scale) and the mode buttons (keys: arrows, digits, space).

The live server (studies.viewer.server) is meshcat's own tornado/ZMQ bridge run in this
process, with three defects of meshcat 0.3.2's ``servers/zmqserver.py`` designed out: it
listens on 127.0.0.1 only (its ``Application.listen`` binds every interface), logs nothing per page
load (its stderr logging hangs it when piped) and replays a page's scene objects first.
Ctrl-C or SIGTERM stops the loop and closes the sockets; no child process is started. The
``--html`` file is written with no server at all: the same page with meshcat's viewer script
inline and each command as base64 msgpack, written atomically.
"""

import logging
import math
from pathlib import Path

import numpy as np

from ..errors import UserError
from .geometry import (
    VIRIDIS,
    beam_box_surface,
    drawn_modes,
    shell_surface,
    vertex_displacements,
)
from .mode_set import load_mode_set, select_modes
from .page import pack_commands, write_html
from .server import serve

__all__ = ["build_scene", "scene_commands", "surface_of", "view_command"]

log = logging.getLogger(__name__)

PEAK_FRACTION = 0.05        # default peak displacement of the drawing / body length
PERIOD_S = 2.0              # period of the drawn oscillation (not the mode's), s
BODY_PATH = "/meshcat/carbody"
CAMERA_DIRECTION = np.array([0.35, 0.3, 0.89])   # in meshcat's camera frame (x, z, -y)


def surface_of(mode_set):
    """The :class:`~studies.viewer.geometry.Surface` of a mode set (triangles, else a box)."""
    if len(mode_set.triangles):
        return shell_surface(mode_set.nodes, triangles=mode_set.triangles)
    if len(mode_set.lines):
        return beam_box_surface(mode_set.nodes, mode_set.lines, *mode_set.section)
    raise UserError(f"{mode_set.source}: nothing to draw (no triangles and no lines)")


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
    surface : studies.viewer.geometry.Surface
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
        raise UserError(f"--scale {scale}: must be a positive length in m")
    if port is not None and not 1 <= port <= 65535:
        raise UserError(f"--port {port}: must be 1 to 65535")
    html = getattr(args, "html", None)
    if html is not None and port is not None:
        raise UserError(f"--port {port}: only for the live server, not with --html")
    if html is not None and not Path(html).parent.resolve().is_dir():
        raise UserError(f"--html {html}: the folder {Path(html).parent} does not exist")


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
    from ..config import load_config

    _checked_options(args)
    mode_set = load_mode_set(load_config(args.config))
    title, commands = build_scene(mode_set, args.mode, args.scale)
    if args.html:
        try:
            write_html(args.html, title, pack_commands(commands))
        except OSError as e:
            raise UserError(f"--html {args.html}: cannot write ({e.strerror or e})") from e
        print(f"wrote {args.html}")
        return

    def ready(url):
        print(f"serving {url}  (127.0.0.1 only; Ctrl-C stops)", flush=True)

    serve(title, commands, args.port, ready)
    print("stopped", flush=True)

