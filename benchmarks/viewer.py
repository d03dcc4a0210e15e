"""Benchmark: the mode-shape viewer on shell meshes of about 20 000 and 200 000 triangles.

Usage::

    python benchmarks/viewer.py [--triangles 20000 200000] [--modes 1 3]

For each size, the default carbody's shell mesh (fem.shell_carbody, Wang et al. 2022) is
generated at the element size giving about that many triangles, with the free-free beam's first
bending shape (beta L = 4.730) as synthetic vertical modes (no eigen solve: the viewer's cost
does not depend on where the shapes come from). It prints one row per size and mode count: nodes,
triangles, time to build and write the HTML, its size, and in headless Chromium (Debian's, in
software rendering: SwiftShader) the time from navigation to the first frame with the mesh
drawn (``carbody.firstFrameMs``, median of 3 fresh pages after a warm-up page) and the
animation's frame rate; then the same first-frame
time from the live server (one mode). Target: 200k triangles load within a few
seconds and their HTML stays under about 15 MB.
"""

import argparse
import multiprocessing
import tempfile
import time
from pathlib import Path

import numpy as np

from fem.shell_carbody import extruded_carbody, wang2022_default
from fem.shell_mesh import split_quads
from studies.viewer.mode_set import ModeSet
from studies.viewer.page import pack_commands, write_html
from studies.viewer.scene import build_scene
from studies.viewer.server import LiveServer

CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--enable-unsafe-swiftshader"]
DEFAULT_TRIANGLES = 13248          # Wang et al. 2022 shell at 0.25 m elements


def shell_faces(triangles):
    """The Wang et al. 2022 shell mesh with about ``triangles`` triangles (3 %), and its faces."""
    h = 0.25 * np.sqrt(DEFAULT_TRIANGLES / triangles)
    for _ in range(6):
        mesh = extruded_carbody(**wang2022_default(h))
        faces = np.concatenate([split_quads(mesh.quads),
                                np.asarray(mesh.triangles).reshape(-1, 3)])
        if abs(len(faces) / triangles - 1) < 0.03:
            break
        h *= np.sqrt(len(faces) / triangles)
    return mesh, faces


def synthetic_mode_set(triangles, n_modes):
    """The Wang et al. 2022 shell mesh near ``triangles`` triangles, ``n_modes`` bending shapes."""
    mesh, faces = shell_faces(triangles)
    x = mesh.nodes[:, 0] / np.ptp(mesh.nodes[:, 0])
    shapes = np.zeros((len(mesh.nodes), 6, n_modes))
    for k in range(n_modes):
        b = (4.730041 + np.pi * k) * x            # free-free beam roots, roughly
        bl = 4.730041 + np.pi * k
        sigma = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
        shapes[:, 2, k] = np.cosh(b) + np.cos(b) - sigma * (np.sinh(b) + np.sin(b))
    return ModeSet(mesh.nodes, shapes, 10.0 + np.arange(n_modes), ("synthetic bending",) * n_modes,
                   faces, np.zeros((0, 2), np.int64), (3.0, 3.0), f"{len(faces)} triangles")


def first_frame(browser, url):
    """Seconds from navigation to the first frame with the mesh drawn, and the open page."""
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.goto(url)
    page.wait_for_function("window.carbody && carbody.firstFrameMs !== null", timeout=120000)
    return page.evaluate("carbody.firstFrameMs") / 1000.0, page


def measure_page(browser, url, repeats=3, seconds=3.0):
    """Median first-frame time of ``repeats`` fresh pages, and the frame rate of the last."""
    times = []
    for _ in range(repeats):
        t, page = first_frame(browser, url)
        times.append(t)
        if len(times) < repeats:
            page.close()
    start = page.evaluate("[carbody.frames, performance.now()]")
    time.sleep(seconds)
    end = page.evaluate("[carbody.frames, performance.now()]")
    page.close()
    return float(np.median(times)), (end[0] - start[0]) / ((end[1] - start[1]) / 1000.0)


def _serve(title, commands, urls):
    server = LiveServer(title, commands)
    urls.put(server.url)
    server.run()


def live_first_frame(browser, title, commands):
    """First-frame time of the live page, served by a forked process (as the CLI would)."""
    context = multiprocessing.get_context("fork")
    urls = context.Queue()
    server = context.Process(target=_serve, args=(title, commands, urls))
    server.start()
    try:
        return measure_page(browser, urls.get(timeout=60), seconds=0.5)[0]
    finally:
        server.terminate()
        server.join()


def _packed(scene):
    title, commands = scene
    return title, pack_commands(commands)


def main():
    from playwright.sync_api import sync_playwright

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--triangles", type=int, nargs="+", default=[20_000, 200_000])
    parser.add_argument("--modes", type=int, nargs="+", default=[1, 3])
    args = parser.parse_args()
    print(f"{'nodes':>8} {'triangles':>9} {'modes':>5} {'build+write s':>13} {'HTML MB':>8} "
          f"{'file load s':>11} {'fps':>5} {'live load s':>11}")
    with sync_playwright() as p, tempfile.TemporaryDirectory() as tmp:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=FLAGS)
        warm = Path(tmp) / "warm.html"            # the first page of a browser compiles shaders
        write_html(warm, *_packed(build_scene(synthetic_mode_set(5000, 1), [1])))
        first_frame(browser, warm.as_uri())[1].close()
        for triangles in args.triangles:
            for n_modes in args.modes:
                mode_set = synthetic_mode_set(triangles, n_modes)
                path = Path(tmp) / f"v{triangles}_{n_modes}.html"
                t = time.perf_counter()
                title, commands = build_scene(mode_set, list(range(1, n_modes + 1)))
                write_html(path, title, pack_commands(commands))
                written = time.perf_counter() - t
                load, fps = measure_page(browser, path.as_uri())
                live = (f"{live_first_frame(browser, title, commands):11.2f}" if n_modes == 1
                        else f"{'':>11}")
                print(f"{len(mode_set.nodes):>8} {len(mode_set.triangles):>9} {n_modes:>5} "
                      f"{written:>13.2f} {path.stat().st_size / 1e6:>8.2f} {load:>11.2f} "
                      f"{fps:>5.1f} {live}", flush=True)
        browser.close()


if __name__ == "__main__":
    main()
