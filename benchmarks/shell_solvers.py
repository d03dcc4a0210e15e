"""Benchmark: sparse routes for the free-free solve of the default shell carbody.

Usage::

    python benchmarks/shell_solvers.py [--sizes 0.25 0.1 0.05] [--modes 30]

For each element size (m) the built-in Wang et al. 2022 shell body is assembled and its 6 rigid +
``--modes`` elastic modes are computed by each route, each in its own process (peak memory is
the process's): our shift-invert with MKL PARDISO (fem.pardiso, the plain install on x86-64),
with CHOLMOD (scikit-sparse, the ``cholmod`` extra) and with SuperLU in symmetric mode (scipy
alone), and scipy's ``eigsh`` with its own shift-invert factorisation (SuperLU, COLAMD, partial
pivoting). Prints wall times, the peak memory beside the estimate that fem.memory makes
before assembly, and the largest frequency difference from the first route. Routes whose
library is missing are reported as failed with the reason.
"""

import argparse
import json
import subprocess
import sys

CHILD = r"""
import dataclasses, json, resource, sys, time
import numpy as np
import scipy.sparse.linalg as spla
from studies.config import builtin_config
from studies.models.carbody import build_model
from fem.eigen import DEFAULT_SHIFT, available_solver, free_free_modes
from fem.memory import solve_memory
size, n_modes, route = float(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
config = builtin_config("wang2022_shell")
shell = dataclasses.replace(config.carbody.shell, element_size=size)
config = dataclasses.replace(config, carbody=dataclasses.replace(config.carbody, shell=shell))
t0 = time.perf_counter()
model = build_model(config)
t1 = time.perf_counter()
if route == "scipy":
    w, _ = spla.eigsh(model.K.tocsc(), k=n_modes + 6, M=model.M.tocsc(), sigma=DEFAULT_SHIFT)
    f = np.sort(np.sqrt(np.abs(w)))[6:] / (2 * np.pi)
else:
    f = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=n_modes,
                        solver=route).frequency_hz
t2 = time.perf_counter()
estimate = solve_memory(model.K.shape[0], available_solver("superlu" if route == "scipy"
                                                          else route), n_modes)
print(json.dumps({"dof": model.K.shape[0], "assembly": t1 - t0, "eigen": t2 - t1,
                  "estimate_mb": estimate / 2**20,
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "frequencies": np.asarray(f).tolist()}))
"""


def run(size, n_modes, route):
    done = subprocess.run([sys.executable, "-c", CHILD, str(size), str(n_modes), route],
                          capture_output=True, text=True)
    if done.returncode != 0:
        return {"error": done.stderr.strip().splitlines()[-1][:80]}
    return json.loads(done.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=float, nargs="+", default=[0.25, 0.1])
    parser.add_argument("--modes", type=int, default=30)
    parser.add_argument("--routes", nargs="+",
                        default=["pardiso", "cholmod", "superlu", "scipy"])
    args = parser.parse_args()
    print(f"{'size m':>7}{'DOF':>10}  {'route':<8}{'assembly s':>11}{'eigen s':>9}"
          f"{'peak MB':>9}{'est MB':>8}  max |df|/f vs {args.routes[0]}")
    for size in args.sizes:
        reference = None
        for route in args.routes:
            r = run(size, args.modes, route)
            if "error" in r:
                print(f"{size:>7.3f}{'':>10}  {route:<8} failed: {r['error']}")
                continue
            if reference is None:
                reference = r["frequencies"]
            diff = max(abs(a - b) / b for a, b in zip(r["frequencies"], reference, strict=True))
            print(f"{size:>7.3f}{r['dof']:>10}  {route:<8}{r['assembly']:>11.1f}"
                  f"{r['eigen']:>9.1f}{r['peak_mb']:>9.0f}{r['estimate_mb']:>8.0f}  {diff:.1e}",
                  flush=True)


if __name__ == "__main__":
    main()
