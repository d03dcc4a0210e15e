"""Benchmark: one sweep, cold and warm FE cache, in this process, local processes and on Dask.

Usage::

    python benchmarks/sweep.py            # the built-in shell vehicle (41 k DOF, 80 modes)
    python benchmarks/sweep.py --beam     # the built-in beam vehicle with FE modes (seconds)
    python benchmarks/sweep.py --scheduler tcp://host:8786   # Dask on a cluster of yours

The sweep: ``vehicle.bogies.secondary_stiffness`` at 3 values x PT, PIB, SAT, SAIB x the
config's speeds (12 points). Rows, each in a fresh cache state:

- cold: no cache, the FE carbody is solved (one solve for all 12 points);
- warm: the FE cache kept, the finished points deleted: the points run again, no solve;
- resumed: everything kept: no solve, no point runs (reading and writing JSON only).

Every row's numbers are checked equal (bit for bit) to the first row's. Without
``--scheduler`` the Dask rows start a LocalCluster of 2 worker processes on 127.0.0.1 (its
start-up, about 2 s, is in the time).
"""

import argparse
import dataclasses
import shutil
import sys
import tempfile
import time
from pathlib import Path

from studies.analyses.sweep import sweep
from studies.config import builtin_config

ROOT = Path(__file__).resolve().parents[1]
TIMING = ("executor", "seconds", "resumed_points")


def sweep_config(beam):
    config = builtin_config("wang2022_beam" if beam else "wang2022_shell")
    if beam:  # the beam body's own FE modes, and Wang et al. 2022's vehicle of the shell file
        shell = builtin_config("wang2022_shell")
        config = dataclasses.replace(config, vehicle=shell.vehicle, track=shell.track,
                                     carbody=dataclasses.replace(
                                         config.carbody, reduction=dataclasses.replace(
                                             config.carbody.reduction, n_modes=20)))
    return dataclasses.replace(config, sweep=dataclasses.replace(
        config.sweep, path="vehicle.bogies.secondary_stiffness",
        values=(2.0e5, 2.6e5, 3.2e5), devices=("PT", "PIB", "SAT", "SAIB")))


def timed(config, cache, state, **executor):
    if state == "cold":
        shutil.rmtree(cache, ignore_errors=True)
    elif state == "warm":
        shutil.rmtree(cache / "sweeps", ignore_errors=True)
    start = time.perf_counter()
    result = sweep(config, cache_dir=cache, progress=False, **executor)
    return time.perf_counter() - start, result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--beam", action="store_true", help="the beam body (quick)")
    parser.add_argument("--scheduler", help="a Dask scheduler address (default: LocalCluster)")
    args = parser.parse_args()
    config = sweep_config(args.beam)
    try:
        import distributed  # noqa: F401
        dask = True
    except ImportError:
        dask = False
        print("Dask rows skipped: pip install 'carbody[dask]'", file=sys.stderr)
    plan = [("this process", dict(kind="local", workers=1)),
            ("local, 2 processes", dict(kind="local", workers=2))]
    if dask:
        plan.append(("dask", dict(kind="dask", scheduler=args.scheduler, workers=2)))
    body = "beam, 100 elements" if args.beam else "shell, 41 k DOF"
    print(f"sweep: {body}, 3 values x 4 devices x {len(config.track.speeds_kmh)} speeds "
          f"(12 points)\n")
    print("| executor | cache | FE s | total s | points run | identical |")
    print("|:---|:---|---:|---:|---:|:---|")
    reference = None
    with tempfile.TemporaryDirectory() as tmp:
        for name, executor in plan:
            cache = Path(tmp) / name.replace(" ", "_").replace(",", "")
            for state in ("cold", "warm", "resumed"):
                seconds, result = timed(config, cache, state, **executor)
                numbers = {k: v for k, v in result.to_json().items() if k not in TIMING}
                reference = reference or numbers
                run = len(result.points) - result.resumed_points
                print(f"| {name} | {state} | "
                      f"{result.seconds['fe']:.1f} | {seconds:.1f} | {run} | "
                      f"{'yes' if numbers == reference else 'NO'} |", flush=True)


if __name__ == "__main__":
    main()
