"""Benchmark: sparse Cholesky routes for ``K - sigma M`` of the default shell carbody.

Usage::

    python benchmarks/factorisations.py [--sizes 0.25 0.113 0.043] [--routes ...]

For each element size (m) the built-in Wang et al. 2022 shell body (24.5 x 3 x 3 m tube with end
walls) is assembled and ``K - sigma M`` (sigma = -(2 pi x 1 Hz)^2) factorised by each route in
a process of its own: the time to factorise, to solve for 1, 12 and 36 right-hand sides (one
BLAS thread, as in the eigen iterations), the memory the factor adds to the process and the
process's peak, and the relative residual of the 36-vector solve. Routes whose library is not
installed are skipped with the reason:

- ``superlu``: scipy's SuperLU in symmetric mode (minimum degree on A^T + A, no pivoting);
- ``cholmod``: CHOLMOD through scikit-sparse (the ``cholmod`` extra, built against the
  system's SuiteSparse and BLAS);
- ``cholespy``: CHOLMOD in the cholespy wheel (its own reference BLAS);
- ``pardiso``: MKL PARDISO through fem.pardiso (nested dissection, two-level factorisation);
- ``pypardiso``: MKL PARDISO through pypardiso (``mtype=2``, upper triangle, ``iparm[0] = 1``
  and the other parameters zero, as fem.pardiso did first), if installed.
"""

import argparse
import json
import subprocess
import sys

CHILD = r"""
import dataclasses, json, resource, sys, time
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from threadpoolctl import threadpool_limits
from studies.config import builtin_config
from studies.models.carbody import build_model
from fem.eigen import DEFAULT_SHIFT

def rss_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize() / 2**20

size, route = float(sys.argv[1]), sys.argv[2]
config = builtin_config("wang2022_shell")
shell = dataclasses.replace(config.carbody.shell, element_size=size)
config = dataclasses.replace(config, carbody=dataclasses.replace(config.carbody, shell=shell))
t0 = time.perf_counter()
model = build_model(config)
A = sp.csc_matrix(model.K - DEFAULT_SHIFT * model.M)
A.sort_indices()
n = A.shape[0]
del model
t1 = time.perf_counter()
before = rss_mb()
if route == "cholmod":
    from sksparse.cholmod import cholesky
    factor = cholesky(A)
    solve = factor
elif route == "cholespy":
    import cholespy
    factor = cholespy.CholeskySolverD(n, A.indptr.astype(np.int32), A.indices.astype(np.int32),
                                      A.data, cholespy.MatrixType.CSC)
    def solve(b):
        b = np.ascontiguousarray(b)
        x = np.empty_like(b)
        factor.solve(b, x)
        return x
elif route == "superlu":
    lu = spla.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    solve = lu.solve
elif route == "pardiso":
    from fem.pardiso import PardisoCholesky
    solve = PardisoCholesky(A)
elif route == "pypardiso":
    import pypardiso
    pardiso = pypardiso.PyPardisoSolver(mtype=2)
    pardiso.set_iparm(1, 1)
    upper = sp.triu(A, format="csr")
    pardiso.factorize(upper)
    solve = lambda b: pardiso.solve(upper, b)
t2 = time.perf_counter()
factor_mb = rss_mb() - before
rng = np.random.default_rng(0)
times = {}
with threadpool_limits(1, user_api="blas"):
    for k in (1, 12, 36):
        B = rng.standard_normal((n, k)) if k > 1 else rng.standard_normal(n)
        t = time.perf_counter()
        X = solve(B)
        times[k] = time.perf_counter() - t
residual = np.linalg.norm(A @ X - B) / np.linalg.norm(B)
print(json.dumps({"dof": n, "assembly": t1 - t0, "factor": t2 - t1, "solve1": times[1],
                  "solve12": times[12], "solve36": times[36], "factor_mb": factor_mb,
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "residual": float(residual)}))
"""


def run(size, route):
    done = subprocess.run([sys.executable, "-c", CHILD, str(size), route],
                          capture_output=True, text=True)
    if done.returncode != 0:
        return {"error": done.stderr.strip().splitlines()[-1][:70]}
    return json.loads(done.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=float, nargs="+", default=[0.25, 0.113])
    parser.add_argument("--routes", nargs="+",
                        default=["superlu", "cholmod", "cholespy", "pardiso", "pypardiso"])
    args = parser.parse_args()
    print("| size m | DOF | route | factor s | solve 1 s | solve 12 s | solve 36 s | "
          "factor MB | peak MB | residual |")
    print("|---:|---:|:---|---:|---:|---:|---:|---:|---:|---:|")
    for size in args.sizes:
        for route in args.routes:
            r = run(size, route)
            if "error" in r:
                print(f"| {size:g} | | {route} | {r['error']} |")
                continue
            print(f"| {size:g} | {r['dof']} | {route} | {r['factor']:.2f} | {r['solve1']:.3f} | "
                  f"{r['solve12']:.3f} | {r['solve36']:.3f} | {r['factor_mb']:.0f} | "
                  f"{r['peak_mb']:.0f} | {r['residual']:.1e} |", flush=True)


if __name__ == "__main__":
    main()
