"""The viewer in a real browser: Debian's headless Chromium driven by Playwright.

Checks what a user would see, on a small shell body: the mesh is in the page with one vertex
per FE node and vertex colours, it covers the canvas, it moves (the morph influence swings and
the rendered pixels change), the mode buttons switch the mode; the HTML file fetches nothing;
the live page does the same, again after a reload; the live server listens on 127.0.0.1 only
and Ctrl-C ends it with nothing left listening. Skips when chromium or Playwright is absent
(CI installs both: `.ci/run`); never downloads a browser.
"""

import io
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from test_viewer import LOOPBACK, SMALL_SHELL, listening_addresses

CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--enable-unsafe-swiftshader"]

if not (os.access(CHROMIUM, os.X_OK) or shutil.which("chromium")):
    pytest.skip(f"no chromium at {CHROMIUM} (apt-get install chromium)", allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api",
                               reason="the Playwright package is absent (pip install playwright)")

BODY = """() => {
  const node = viewer.scene_tree.children.meshcat.children.carbody.children["<object>"];
  const g = node.object.geometry;
  return {vertices: g.attributes.position.count, colours: !!g.attributes.color,
          morphs: g.morphAttributes.position.length, mode: carbody.mode,
          influences: Array.from(node.object.morphTargetInfluences)};
}"""


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=FLAGS)
        yield chromium
        chromium.close()


@pytest.fixture(scope="module")
def shell(tmp_path_factory):
    """A small shell body's config file and its FE node count."""
    from studies.config import parse_config
    from studies.models.carbody import build_model

    path = tmp_path_factory.mktemp("viewer") / "shell.yaml"
    path.write_text(yaml.safe_dump(SMALL_SHELL))
    return path, len(build_model(parse_config(SMALL_SHELL)).mesh.nodes)


def open_viewer(browser, url):
    """A 960x600 page at ``url`` once its first frame with the mesh is drawn."""
    page = browser.new_page(viewport={"width": 960, "height": 600})
    page.requests = []
    page.on("request", lambda r: page.requests.append(r.url))
    page.goto(url)
    page.wait_for_function("window.carbody && carbody.firstFrameMs !== null", timeout=30000)
    return page


def influences(page, samples=4, dt=0.2):
    values = []
    for _ in range(samples):
        values.append(page.evaluate("carbody.mesh.morphTargetInfluences[carbody.mode]"))
        time.sleep(dt)
    return np.array(values)


def pixels(page):
    """The screenshot below the top 25 px (meshcat's controls bar), legend hidden: (h, w, 3)."""
    from PIL import Image

    page.evaluate("document.getElementById('carbody-legend').style.visibility = 'hidden'")
    image = np.asarray(Image.open(io.BytesIO(page.screenshot())).convert("RGB"))
    page.evaluate("document.getElementById('carbody-legend').style.visibility = 'visible'")
    return image[25:].astype(int)


def non_white(image):
    return int((image.min(axis=2) < 245).sum())


def assert_shows_the_mesh(page, n_nodes):
    body = page.evaluate(BODY)
    assert body["vertices"] == n_nodes, "one vertex per FE node"
    assert body["colours"] and body["morphs"] == 2
    count = non_white(pixels(page))
    assert count > 20000, f"only {count} non-white pixels: the canvas is (nearly) blank"


def assert_animates(page):
    values = influences(page)
    assert np.ptp(values) > 0.2, f"morph influence does not move: {values}"
    assert np.all(np.abs(values) <= 1.0)


# ---------------------------------------------------------------- the HTML file
@pytest.fixture(scope="module")
def html_page(browser, shell, tmp_path_factory):
    from studies.cli import main

    out = tmp_path_factory.mktemp("html") / "modes.html"
    assert main(["view", str(shell[0]), "--mode", "1", "2", "--html", str(out)]) == 0
    page = open_viewer(browser, out.as_uri())
    yield page
    page.close()


def test_html_file_shows_the_mesh_and_fetches_nothing(html_page, shell):
    assert_shows_the_mesh(html_page, shell[1])
    foreign = [u for u in html_page.requests if not u.startswith(("file:", "data:"))]
    assert not foreign, f"the HTML file fetched {foreign}"


def test_html_file_animates_and_the_pixels_move(html_page):
    assert_animates(html_page)
    html_page.evaluate("carbody.pause(Math.PI / 2)")
    time.sleep(0.3)
    up = pixels(html_page)
    html_page.evaluate("carbody.pause(-Math.PI / 2)")
    time.sleep(0.3)
    down = pixels(html_page)
    changed = int((np.abs(up - down).max(axis=2) > 30).sum())
    assert changed > 1500, f"only {changed} pixels differ between the two extreme shapes"
    html_page.evaluate("carbody.play()")


def test_mode_buttons_switch_the_mode_and_its_colours(html_page):
    html_page.click("#carbody-mode-1")
    state = html_page.evaluate(BODY)
    assert state["mode"] == 1 and state["influences"][0] == 0
    assert html_page.evaluate(
        "carbody.mesh.geometry.attributes.color === carbody.mesh.geometry.attributes.color_1")
    assert "mode 2" in html_page.inner_text("#carbody-legend")
    assert_animates(html_page)


# ---------------------------------------------------------------- the live server
def start_server(*argv):
    """``carbody view ARGV`` in a process of its own; returns (process, url)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    process = subprocess.Popen([sys.executable, "-m", "studies", "view", *argv, "--port",
                                str(port)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                               text=True, cwd=Path(__file__).parents[1])
    line = []
    reader = threading.Thread(target=lambda: line.append(process.stdout.readline()))
    reader.start()
    reader.join(60)
    if not line or "serving" not in line[0]:
        process.kill()
        pytest.fail(f"the live viewer did not start: {line}")
    return process, line[0].split()[1]


def stop(process, sig=signal.SIGINT):
    if process.poll() is None:
        process.send_signal(sig)
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
            raise


@pytest.fixture(scope="module")
def live(shell):
    process, url = start_server(str(shell[0]), "--mode", "1", "2")
    yield process, url
    stop(process)


def test_live_page_shows_the_mesh_and_animates(browser, live, shell):
    page = open_viewer(browser, live[1])
    assert_shows_the_mesh(page, shell[1])
    assert_animates(page)
    page.reload()
    page.wait_for_function("window.carbody && carbody.firstFrameMs !== null", timeout=30000)
    assert page.evaluate(BODY)["vertices"] == shell[1], "the mesh is there after a reload"
    assert_animates(page)
    page.close()


def test_live_server_listens_on_loopback_only(live):
    addresses = listening_addresses(live[0].pid)
    assert addresses, "the server listens on something"
    assert set(addresses) <= LOOPBACK, f"listening beyond 127.0.0.1: {addresses}"


def test_ctrl_c_stops_the_server_with_a_page_open(browser):
    process, url = start_server("--mode", "1")
    port = int(url.split(":")[2].split("/")[0])
    page = open_viewer(browser, url)
    stop(process, signal.SIGINT)
    assert process.returncode == 0
    assert not Path(f"/proc/{process.pid}").exists(), "the process is gone"
    with socket.socket() as s:
        assert s.connect_ex(("127.0.0.1", port)) != 0, "nothing listens on the port any more"
    page.close()
