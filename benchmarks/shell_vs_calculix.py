"""Benchmark: the shell carbody solved here and by CalculiX on the same mesh.

Usage::

    python benchmarks/shell_vs_calculix.py [--dof 50000 200000 1000000 2000000] [--modes 30]
        [--ccx-max-dof 200000] [--ccx-timeout SECONDS] [--ours-only] [--blas-threads 1]
        [--solver auto] [--keep DIR]

For each target size an aluminium box tube (24.5 m x 3 m x 3 m, 10 mm walls, end walls) is
meshed with the element size that gives about that many DOF, solved here (6 rigid +
``--modes`` elastic modes) and exported as a deck that CalculiX (Debian's calculix-ccx,
``ccx``) solves with OMP_NUM_THREADS=2 and CCX_NPROC_EQUATION_SOLVER=1 (its multi-threaded
SPOOLES back-substitutions were slower on 2 cores). Prints both frequency lists, the
largest relative difference of the first ten elastic frequencies, both wall times (ours:
assembly + eigen solve; ccx: the whole run), their ratio, ccx's CPU time and equation count,
and the peak resident memory of each run beside our estimate of it made before assembly
(fem.memory). Each side runs in its own process and its peak memory is read from that
process alone (``os.wait4``), so neither includes the other. ccx runs up to
``--ccx-max-dof`` (its SPOOLES solve takes hours at 10^6 DOF). Ends with the targets: 10^6 DOF
in <= 60 s and <= 6 GB, 2 x 10^6 DOF in <= 150 s and within the machine's memory, each
including assembly; the estimate within 20 % of the peak.

``--blas-threads`` sets OPENBLAS_NUM_THREADS for our process (default 1): on the loaded
2-core machine, multi-threaded OpenBLAS inside ARPACK's small dense updates made a 15k-DOF
solve 3.5x slower (3.5 s instead of 0.07 s in ``dsaupd``). MKL's threads (PARDISO) are not
limited by it. ``--ccx-timeout`` stops ccx after that many
seconds and reports what was measured until then; ``--ours-only`` skips ccx.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LENGTH, WIDTH, HEIGHT, THICKNESS = 24.5, 3.0, 3.0, 0.010
ALUMINIUM = (70e9, 0.33, 2700.0)

CHILD = r"""
import json, resource, sys, time
t_start = time.perf_counter()
import numpy as np
from fem.eigen import available_solver, free_free_modes
from fem.memory import solve_memory
from fem.properties import plate_section
from fem.shell import shell_model
from fem.shell_carbody import extruded_carbody
from studies.report.inp_deck import write_inp
size, n_modes, deck, solver = float(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
L, W, H, t, E, nu, rho = (float(v) for v in sys.argv[5:12])
t0 = time.perf_counter()
mesh = extruded_carbody(L, W, H, element_size=size, end_walls=True)
estimate = solve_memory(mesh.n_dof, available_solver(solver), n_modes) / 2**20
section = plate_section(E, nu, rho, t)
sections = {name: section for name in mesh.group_names}
t1 = time.perf_counter()
model = shell_model(mesh, sections)
t2 = time.perf_counter()
modes = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=n_modes,
                        solver=solver)
t3 = time.perf_counter()
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # before the deck is written
if deck != "-":
    write_inp(deck, mesh, sections, n_modes)
print(json.dumps({"dof": mesh.n_dof, "elements": len(mesh.quads) + len(mesh.triangles),
                  "mesh": t1 - t0, "assembly": t2 - t1, "eigen": t3 - t2,
                  "deck": time.perf_counter() - t3, "solver": modes.solver,
                  "frequencies": modes.frequency_hz.tolist(), "peak_mb": peak,
                  "estimate_mb": estimate}))
"""


def element_size_for(dof):
    """Element size (m) giving about ``dof`` DOF: six per node, one node per h^2 of surface."""
    area = 2 * (WIDTH + HEIGHT) * LENGTH + 2 * WIDTH * HEIGHT  # tube plus two end walls, m^2
    return (6.0 * area / dof) ** 0.5


def run_measured(cmd, cwd, env, timeout=None):
    """Run ``cmd``; return (stdout, return code or None on timeout, wall s, CPU s, peak MB)."""
    out_path = Path(cwd) / f"stdout.{os.getpid()}.{time.monotonic_ns()}"
    with open(out_path, "w") as out:
        start = time.perf_counter()
        proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT)
        deadline = None if timeout is None else start + timeout
        status = None
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if deadline is not None and time.perf_counter() > deadline:
                proc.kill()
                _, _, usage = os.wait4(proc.pid, 0)
                status = None
                break
            time.sleep(0.2)
        wall = time.perf_counter() - start
    proc.returncode = 0  # reaped by wait4 already: keep Popen from waiting again
    code = None if status is None else os.waitstatus_to_exitcode(status)
    text = out_path.read_text(errors="replace")
    out_path.unlink()
    return text, code, wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024


def run_ours(size, n_modes, deck, blas_threads, solver="auto"):
    env = dict(os.environ, OPENBLAS_NUM_THREADS=str(blas_threads),
               PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    args = [str(v) for v in (size, n_modes, deck, solver, LENGTH, WIDTH, HEIGHT, THICKNESS,
                             *ALUMINIUM)]
    text, code, wall, cpu, peak = run_measured(
        [sys.executable, "-c", CHILD, *args], cwd=tempfile.gettempdir(), env=env)
    if code != 0:
        raise RuntimeError(f"our solve failed:\n{text[-3000:]}")
    ours = json.loads(text.strip().splitlines()[-1])
    ours.update(process_wall=wall, process_cpu=cpu, process_peak_mb=peak)
    return ours


def run_ccx(deck, timeout):
    """Solve ``deck`` with ccx: frequencies (Hz, all modes; None if it failed or was stopped)."""
    from studies.report.inp_deck import read_ccx_frequencies

    env = dict(os.environ, OMP_NUM_THREADS="2", CCX_NPROC_EQUATION_SOLVER="1")
    stem = deck[:-4]
    text, code, wall, cpu, peak = run_measured(
        ["ccx", "-i", os.path.basename(stem)], cwd=os.path.dirname(deck), env=env,
        timeout=timeout)
    equations = re.search(r"number of equations\s+(\d+)", text)
    measured = {"wall": wall, "cpu": cpu, "peak_mb": peak,
                "equations": int(equations.group(1)) if equations else None}
    measured["exit"] = code
    if code != 0:  # None: stopped at the time limit
        measured["log"] = text[-1500:]
        return None, measured
    return read_ccx_frequencies(Path(stem + ".dat").read_text()), measured


def hz(values):
    return " ".join(f"{f:.3f}" for f in values)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dof", type=int, nargs="+", default=[50000, 200000, 1000000, 2000000])
    parser.add_argument("--ccx-max-dof", type=int, default=200000)
    parser.add_argument("--solver", default="auto", help="fem.eigen's factorisation")
    parser.add_argument("--modes", type=int, default=30)
    parser.add_argument("--ccx-timeout", type=float, default=None, help="seconds")
    parser.add_argument("--ours-only", action="store_true")
    parser.add_argument("--blas-threads", type=int, default=1)
    parser.add_argument("--keep", help="keep the decks and ccx files in this folder")
    args = parser.parse_args(argv)
    use_ccx = not args.ours_only
    if use_ccx and shutil.which("ccx") is None:
        sys.exit("ccx not found: apt-get install calculix-ccx (or --ours-only)")
    print(f"load average at start: {' '.join(f'{v:.2f}' for v in os.getloadavg())}, "
          f"{os.cpu_count()} cores", flush=True)
    rows, results = [], []
    for dof in args.dof:
        size = element_size_for(dof)
        with tempfile.TemporaryDirectory() as tmp:
            folder = Path(args.keep) / f"dof{dof}" if args.keep else Path(tmp)
            folder.mkdir(parents=True, exist_ok=True)
            deck = str(folder / "body.inp")
            with_ccx = use_ccx and dof <= args.ccx_max_dof
            ours = run_ours(size, args.modes, deck if with_ccx else "-", args.blas_threads,
                            args.solver)
            results.append((dof, ours))
            f_ours = ours["frequencies"]
            ours_wall = ours["assembly"] + ours["eigen"]
            print(f"{ours['dof']} DOF, h = {size:.4f} m (h/t = {size / THICKNESS:.1f}), "
                  f"{ours['elements']} elements\n"
                  f"   ours: {ours['solver']}, mesh {ours['mesh']:.1f} s, assembly "
                  f"{ours['assembly']:.1f} s, eigen {ours['eigen']:.1f} s; whole process "
                  f"{ours['process_wall']:.1f} s wall, {ours['process_cpu']:.1f} s CPU (imports, "
                  f"mesh, solve, deck writing {ours['deck']:.1f} s), peak "
                  f"{ours['process_peak_mb']:.0f} MB (before the deck {ours['peak_mb']:.0f} MB)\n"
                  f"   ours Hz: {hz(f_ours)}", flush=True)
            row = (f"{ours['dof']:>9} {size:>6.4f} {size / THICKNESS:>5.1f} "
                   f"{ours['assembly']:>6.1f} {ours['eigen']:>7.1f} {ours_wall:>7.1f} "
                   f"{ours['process_peak_mb']:>8.0f} {ours['estimate_mb']:>7.0f}")
            if not with_ccx:
                rows.append(row + "   (ccx not run)")
                continue
            ccx, measured = run_ccx(deck, args.ccx_timeout)
        row += (f" {measured['equations'] or '?':>9} {measured['wall']:>7.1f} "
                f"{measured['cpu']:>7.1f} {measured['peak_mb']:>7.0f}")
        if ccx is None:
            why = ("stopped at the time limit" if measured["exit"] is None
                   else f"failed (exit {measured['exit']})")
            print(f"   ccx {why} after {measured['wall']:.0f} s wall, {measured['cpu']:.0f} s "
                  f"CPU, peak {measured['peak_mb']:.0f} MB, "
                  f"{measured['equations'] or '?'} equations",
                  flush=True)
            if measured["exit"] is not None:
                print("   ccx log tail:", measured["log"].strip())
            rows.append(row + f"   ccx {why}")
            continue
        rigid, f_ccx = ccx[:6], ccx[6:]
        if not (len(f_ccx) >= len(f_ours) and max(rigid) < 1e-2 * f_ccx[0]):
            raise RuntimeError(f"ccx did not give 6 near-zero modes first: {ccx[:8]}")
        n = min(10, len(f_ours))
        diff = max(abs(a - b) / b for a, b in zip(f_ours[:n], f_ccx[:n], strict=True))
        print(f"   ccx: {measured['equations']} equations, {measured['wall']:.1f} s wall, "
              f"{measured['cpu']:.1f} s CPU, peak {measured['peak_mb']:.0f} MB; rigid Hz "
              + " ".join(f"{f:.1e}" for f in rigid)
              + f"\n   ccx  Hz: {hz(f_ccx[: len(f_ours)])}", flush=True)
        rows.append(row + f" {ours_wall / measured['wall']:>6.2f} {diff:>8.2%}")
    print(f"\n{'DOF':>9} {'h m':>6} {'h/t':>5} {'asm s':>6} {'eig s':>7} {'ours s':>7} "
          f"{'ours MB':>8} {'est MB':>7} {'ccx eqs':>9} {'ccx s':>7} {'ccx cpu':>7} "
          f"{'ccx MB':>7} {'ratio':>6} {'max df/f':>8}")
    print("\n".join(rows))
    print("ours s = assembly + eigen solve; est MB = our peak estimated before assembly; ratio "
          "= ours s / ccx s (wall); max df/f over the first ten elastic modes, relative to ccx")
    print_targets(results)


TARGETS = {1000000: (60.0, 6 * 1024), 2000000: (150.0, None)}  # s, MB (None: the machine's)


def print_targets(results):
    """The targets of the requested sizes that have one, met or not, as measured."""
    total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**20
    lines = []
    for dof, ours in results:
        if dof in TARGETS:
            seconds, megabytes = TARGETS[dof]
            megabytes = megabytes or total
            wall = ours["assembly"] + ours["eigen"]
            peak = ours["process_peak_mb"]
            met = "met" if wall <= seconds and peak <= megabytes else "NOT met"
            lines.append(f"{dof:>9} target {seconds:.0f} s, {megabytes:.0f} MB: measured "
                         f"{wall:.1f} s, {peak:.0f} MB ({ours['dof']} DOF): {met}")
        error = ours["estimate_mb"] / ours["process_peak_mb"] - 1.0
        lines.append(f"{dof:>9} memory estimate {ours['estimate_mb']:.0f} MB against the peak "
                     f"{ours['process_peak_mb']:.0f} MB: {error:+.0%} "
                     f"({'within' if abs(error) <= 0.2 else 'NOT within'} 20 %)")
    print("\ntargets (2 cores, " + (results[0][1]["solver"] if results else "-") + "):")
    print("\n".join(lines))

if __name__ == "__main__":
    main()
