"""Benchmark: assembly and free-free eigen solve of beam carbodies, 10^2 .. 10^5 elements.

Usage::

    python benchmarks/beam_modes.py [--sizes 100 1000 10000 100000] [--modes 20]

Each size runs in its own process so that the peak resident memory is that size's alone.
Prints one row per theory and size: DOF, assembly and eigen-solve wall time, peak memory, and
the relative error of the first vertical bending frequency against its closed form.
Target: 10^5 elements (600k DOF), 20 elastic modes, under 20 s on 2 cores.
"""

import argparse
import json
import subprocess
import sys
import time

CHILD = r"""
import json, resource, sys, time
import numpy as np
from fem.carbody import beam_carbody
from fem.closed_forms import euler_bernoulli_frequencies
from fem.timoshenko_closed_forms import timoshenko_frequencies
from fem.eigen import free_free_modes
from fem.labels import mode_labels
from fem.properties import BeamSection, thin_walled_box_inertias

n, n_modes, theory = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
L, m = 24.5, 26000.0 / 24.5
polar, vertical, lateral = thin_walled_box_inertias(m, 3.0, 3.0)
s = BeamSection(EA=5e9, EI_vertical=2.18e9, EI_lateral=6e9, GJ=3e9, mass_per_length=m,
                polar_inertia=polar, shear_stiffness_vertical=1e9, shear_stiffness_lateral=1e9,
                rotary_inertia_vertical=vertical, rotary_inertia_lateral=lateral)
t0 = time.perf_counter()
model = beam_carbody(L, n, s, theory=theory)
t1 = time.perf_counter()
modes = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=n_modes)
t2 = time.perf_counter()
labels = mode_labels(model.K, modes.shapes)
first = [i for i, l in enumerate(labels) if "vertical bending" in l]
if theory == "euler-bernoulli":
    exact = euler_bernoulli_frequencies(1, L, 2.18e9, m)[0]
else:
    exact = timoshenko_frequencies(1, L, 2.18e9, 1e9, m, vertical)[0]
error = modes.omega[first[0]] / exact - 1 if first else float("nan")
print(json.dumps({"dof": model.mesh.n_dof, "assembly": t1 - t0, "eigen": t2 - t1,
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "error": error}))
"""


def run(n, n_modes, theory):
    done = subprocess.run(
        [sys.executable, "-c", CHILD, str(n), str(n_modes), theory],
        capture_output=True, text=True, check=True,
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100, 1000, 10000, 100000])
    parser.add_argument("--modes", type=int, default=20)
    args = parser.parse_args()
    print(f"beam carbody, {args.modes} elastic modes, shift-invert Lanczos (SuperLU symmetric)")
    header = (f"{'theory':<16}{'elements':>9}{'DOF':>9}{'assembly s':>12}{'eigen s':>10}"
              f"{'total s':>9}{'peak MB':>9}{'f1 rel. error':>15}")
    print(header)
    print("-" * len(header))
    start = time.perf_counter()
    for theory in ("euler-bernoulli", "timoshenko"):
        for n in args.sizes:
            r = run(n, args.modes, theory)
            print(f"{theory:<16}{n:>9}{r['dof']:>9}{r['assembly']:>12.2f}{r['eigen']:>10.2f}"
                  f"{r['assembly'] + r['eigen']:>9.2f}{r['peak_mb']:>9.0f}{r['error']:>15.1e}")
    print(f"(wall time of the whole benchmark: {time.perf_counter() - start:.0f} s)")
    print("Euler-Bernoulli beyond about 1000 elements: the f1 error is roundoff, not the mesh")
    print("(the condition of K grows like n^4; fem.carbody.euler_bernoulli_roundoff predicts it).")


if __name__ == "__main__":
    main()
