"""Benchmark: shell element matrices and carbody mesh generation, wall time and peak memory.

Usage::

    python benchmarks/shell_assembly.py [--elements 100000] [--repeat 2]

Cases, each in its own process (peak memory is the process's):

- ``triangles``: K and M of about ``--elements`` DKT/Allman triangles
  (fem.shell_triangle.shell_triangle_matrices) on a slightly perturbed plate, best of
  ``--repeat`` calls (the first call also pays for the fresh pages of its results);
- ``quads``: the same for the MITC4/QM6 quadrilaterals (fem.shell_quad.shell_quad_matrices);
- ``default mesh``: the built-in Wang et al. 2022 body's mesh at 0.05 m (about 122 000 nodes,
  fem.shell_carbody.extruded_carbody) and its conformity check (check_conforming).

Targets: 5 s for 10^5 elements of either kind and for the 0.05 m mesh (2 cores).
"""

import argparse
import json
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time
import numpy as np
case, n_elements, repeat = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
times = []
if case == "default mesh":
    from fem.shell_carbody import extruded_carbody, wang2022_default
    from fem.shell_mesh import check_conforming
    for _ in range(repeat):
        t0 = time.perf_counter()
        mesh = extruded_carbody(**wang2022_default(0.05))
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    check_conforming(mesh)
    extra = {"check_s": time.perf_counter() - t0}
    size = f"{len(mesh.nodes)} nodes, {len(mesh.quads)} quads"
else:
    from fem.plate_meshes import rectangle_quads, rectangle_triangles
    from fem.properties import plate_section
    from fem.shell_quad import shell_quad_matrices
    from fem.shell_triangle import shell_triangle_matrices
    per_cell = 2 if case == "triangles" else 1
    side = int(round(np.sqrt(n_elements / per_cell)))
    if case == "triangles":
        nodes, cells = rectangle_triangles(10.0, 10.0, side, side)
        build = shell_triangle_matrices
    else:
        nodes, cells = rectangle_quads(10.0, 10.0, side, side)
        build = shell_quad_matrices
    nodes = nodes + np.random.default_rng(5).uniform(-0.005, 0.005, nodes.shape)
    xyz = nodes[cells]
    section = plate_section(200e9, 0.3, 8000.0, 0.05)
    for _ in range(repeat):
        t0 = time.perf_counter()
        Ke, Me = build(xyz, section)
        times.append(time.perf_counter() - t0)
        del Ke, Me
    extra = {}
    size = f"{len(cells)} elements"
print(json.dumps({"size": size, "first_s": times[0], "best_s": min(times),
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  **extra}))
"""

CASES = ("triangles", "quads", "default mesh")
TARGET_S = 5.0


def run(case, n_elements, repeat):
    """The child's measurements of one case (dict), in a fresh process."""
    done = subprocess.run([sys.executable, "-c", CHILD, case, str(n_elements), str(repeat)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{case}: exit {done.returncode}\n{done.stderr[-2000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--elements", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    print("| case | size | first s | best s | peak MB | target |")
    print("|:---|:---|---:|---:|---:|:---|")
    for case in CASES:
        r = run(case, args.elements, args.repeat)
        note = f"; check_conforming {r['check_s']:.2f} s" if "check_s" in r else ""
        print(f"| {case} | {r['size']}{note} | {r['first_s']:.2f} | {r['best_s']:.2f} | "
              f"{r['peak_mb']:.0f} | < {TARGET_S:g} s |", flush=True)


if __name__ == "__main__":
    main()
