"""The viewer's page: HTML, style and the script that animates the modes (studies.viewer.scene).

One template serves both uses: static (every meshcat command inline as base64 msgpack, and
meshcat's viewer script inline: no network) and live (the script beside the page, commands
over the websocket). The controller script finds the carbody mesh in meshcat's scene tree,
draws the legend and the mode buttons, and swings the chosen mode's morph influence.
"""

import importlib.util
from base64 import b64encode
from pathlib import Path
from string import Template

__all__ = ["pack_commands", "page_html", "write_html"]


_STYLE = """body{margin:0;background:#fff;font:13px/1.35 system-ui,sans-serif}
#meshcat-pane{width:100vw;height:100vh;overflow:hidden}
#carbody-legend{position:absolute;left:8px;top:8px;max-width:340px;padding:8px 10px;
background:rgba(255,255,255,.9);border:1px solid #ccc;border-radius:4px}
#carbody-legend button.mode{display:block;width:100%;text-align:left;margin:2px 0;
border:1px solid #bbb;background:#f6f6f6;cursor:pointer;font:inherit;padding:2px 5px}
#carbody-legend button.mode.on{background:#2a788e;color:#fff;border-color:#2a788e}
#carbody-bar{height:12px;margin-top:6px;border:1px solid #999}
#carbody-ticks{display:flex;justify-content:space-between;font-size:11px}
#carbody-legend .note{font-size:11px;color:#555;margin-top:4px}"""

_CONTROLLER = """(function () {
"use strict";
var THREE = MeshCat.THREE, legend = document.getElementById("carbody-legend");
var state = {mesh: null, mode: 0, playing: true, phase: 0, frames: 0, firstFrameMs: null,
             info: null, colours: [], t0: performance.now(), frameAtAttach: 0};
window.carbody = state;
function findBody() {
  var node = viewer.scene_tree.children.meshcat;
  node = node && node.children.carbody;
  node = node && node.children["<object>"];
  return node && node.object && node.object.isMesh ? node.object : null;
}
function el(tag, text, cls) {
  var e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  if (cls) e.className = cls;
  return e;
}
function describe(m) {
  return "mode " + m.mode + " \\u00b7 " + m.frequency_hz.toFixed(2) + " Hz" +
    (m.label ? " \\u00b7 " + m.label : "");
}
function attach(mesh) {
  var info = mesh.userData.carbody, g = mesh.geometry;
  state.mesh = mesh; state.info = info; state.frameAtAttach = viewer.renderer.info.render.frame;
  state.colours = info.modes.map(function (m, k) {
    return g.getAttribute(k === 0 ? "color" : "color_" + k); });
  var ghost = new THREE.Mesh(g, new THREE.MeshBasicMaterial({color: 0x8a9096, transparent: true,
    opacity: 0.18, depthWrite: false, side: THREE.DoubleSide, polygonOffset: true,
    polygonOffsetFactor: 2, polygonOffsetUnits: 2}));   // behind the body where they touch
  ghost.name = "undeformed"; mesh.add(ghost); state.ghost = ghost;
  legend.textContent = "";
  legend.appendChild(el("b", info.title));
  info.modes.forEach(function (m, k) {
    var b = el("button", describe(m), "mode");
    b.id = "carbody-mode-" + k; b.onclick = function () { setMode(k); };
    legend.appendChild(b);
  });
  var bar = el("div"); bar.id = "carbody-bar";
  bar.style.background = "linear-gradient(to right," + info.colormap.join(",") + ")";
  legend.appendChild(bar);
  var ticks = el("div"); ticks.id = "carbody-ticks";
  [0, 0.5, 1].forEach(function (f) {
    ticks.appendChild(el("span", (f * info.peak_m).toPrecision(3) + (f === 1 ? " m" : ""))); });
  legend.appendChild(ticks);
  state.note = el("div", "", "note"); legend.appendChild(state.note);
  var label = el("label", "", "note"), box = el("input");
  box.type = "checkbox"; box.checked = true; box.id = "carbody-ghost";
  box.onchange = function () { ghost.visible = box.checked; viewer.set_dirty(); };
  label.appendChild(box); label.appendChild(document.createTextNode(" undeformed body"));
  legend.appendChild(label);
  setMode(0);
}
function setMode(k) {
  var m = state.info.modes[k];
  state.mode = k;
  state.mesh.geometry.setAttribute("color", state.colours[k]);
  state.mesh.morphTargetInfluences.fill(0);
  Array.prototype.forEach.call(legend.querySelectorAll("button.mode"), function (b, i) {
    b.classList.toggle("on", i === k); });
  state.note.textContent = "colour: |displacement| of the drawing; mode shape (unit modal " +
    "mass) \\u00d7 " + m.scale.toPrecision(3) + " m, peak " + state.info.peak_m.toPrecision(3) +
    " m; drawn period " + state.info.period_s + " s (" + m.frequency_hz.toFixed(2) +
    " Hz in reality); keys: \\u2190 \\u2192 digits, space pauses";
  viewer.set_dirty();
}
state.setMode = setMode;
state.pause = function (phase) { state.playing = false; state.phase = phase; };
state.play = function () { state.t0 = performance.now() - 1000 * state.info.period_s *
  state.phase / (2 * Math.PI); state.playing = true; };
document.addEventListener("keydown", function (e) {
  if (!state.mesh) return;
  var n = state.info.modes.length, k = state.mode;
  if (e.key === "ArrowRight" || e.key === "ArrowDown") setMode((k + 1) % n);
  else if (e.key === "ArrowLeft" || e.key === "ArrowUp") setMode((k + n - 1) % n);
  else if (e.key >= "1" && e.key <= "9" && +e.key <= n) setMode(+e.key - 1);
  else if (e.key === " ") { if (state.playing) state.pause(state.phase); else state.play(); }
});
function tick(now) {
  requestAnimationFrame(tick);
  var mesh = findBody();
  if (!mesh || !mesh.userData.carbody) return;
  if (mesh !== state.mesh) attach(mesh);
  if (state.playing) state.phase = 2 * Math.PI * (now - state.t0) / (1000 * state.info.period_s);
  var influences = state.mesh.morphTargetInfluences, value = Math.sin(state.phase);
  if (influences[state.mode] !== value) {   // paused: nothing to redraw
    influences[state.mode] = value;
    viewer.set_dirty();
    state.frames++;
  }
  if (state.firstFrameMs === null && viewer.renderer.info.render.frame > state.frameAtAttach)
    state.firstFrameMs = performance.now();
}
requestAnimationFrame(tick);
})();"""

_PAGE = Template("""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>$title</title><link rel="icon" href="data:,">
<style>$style</style></head>
<body><div id="meshcat-pane"></div>
<div id="carbody-legend"><b>$title</b><div>loading the mesh ...</div></div>
$commands$viewer_script
<script>var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
$start</script>
<script>$controller</script>
</body></html>
""")

_FEED = """document.querySelectorAll("script.carbody-command").forEach(function (e) {
  var text = atob(e.textContent), bytes = new Uint8Array(text.length);
  for (var i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
  viewer.handle_command_bytearray(bytes);
});"""


def _viewer_js_path():
    spec = importlib.util.find_spec("meshcat")
    return Path(spec.submodule_search_locations[0]) / "viewer" / "dist" / "main.min.js"


def page_html(title, packed=None):
    """The viewer page: static (``packed`` commands inline, no network) or live (websocket).

    Parameters
    ----------
    title : str
    packed : list of bytes, optional
        msgpack commands (:func:`pack_commands`); None for the live server's page, which
        loads ``main.min.js`` beside it and connects to its websocket.

    Returns
    -------
    str
    """
    import html

    if packed is None:
        commands, script = "", '<script src="main.min.js"></script>'
        start = "viewer.connect();"
    else:
        commands = "".join(f'<script type="application/octet-stream" class="carbody-command">'
                           f"{b64encode(p).decode('ascii')}</script>\n" for p in packed)
        script = f"<script>{_viewer_js_path().read_text(encoding='utf-8')}</script>"
        start = _FEED
    return _PAGE.substitute(title=html.escape(title), style=_STYLE, commands=commands,
                            viewer_script=script, start=start, controller=_CONTROLLER)


def write_html(path, title, packed):
    """Write the self-contained page atomically (temporary file, then rename)."""
    from reduction.export import write_bytes_atomic

    write_bytes_atomic(path, page_html(title, packed).encode("utf-8"))


def pack_commands(commands):
    """Encode each lowered command with msgpack, as meshcat sends it: list of bytes."""
    import umsgpack

    return [umsgpack.packb(c) for c in commands]
