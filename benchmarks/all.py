"""One table of the project's timing targets: each case in its own process, time and peak memory.

Usage::

    python benchmarks/all.py            # the quick cases (about 5 minutes on 2 cores)
    python benchmarks/all.py --full     # also the large ones of the per-subject scripts

The machine line names the sparse factorisation the shell solves use: MKL PARDISO (the plain
``pip install`` on x86-64), else CHOLMOD when the ``cholmod`` extra is installed, else SuperLU.

The per-subject scripts beside this one measure each subject in depth (beam_modes.py,
shell_solvers.py, shell_vs_calculix.py, vehicle.py, viewer.py, sweep.py); this one runs a
representative case of each through the public API or the command line and prints
``case | size | seconds | peak MB | target``. Speed targets live here, never in the tests.

Peak MB is the memory of the case's process and every process it starts (the run's and the
sweep's workers): on Linux the peak of their summed proportional set size (PSS: a page shared
by n processes counts 1/n in each), sampled every 0.1 s from /proc; elsewhere the larger of the
process's and its largest child's peak resident set (``ru_maxrss``).
"""

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time

CASES = [
    # (case, size, python code or CLI args, target)
    ("beam modes, Euler-Bernoulli", "10 000 elements, 20 modes",
     "from studies.config import parse_config; from studies.models.modes import modal_analysis; "
     "modal_analysis(parse_config({'carbody': {'beam': {'elements': 10000}}}))", "< 5 s"),
    ("beam modes, Timoshenko", "100 000 elements, 20 modes",
     "from studies.config import parse_config; from studies.models.modes import modal_analysis; "
     "modal_analysis(parse_config({'carbody': {'beam': {'theory': 'timoshenko', "
     "'elements': 100000}}}))", "< 20 s"),
    ("shell element matrices", "100 352 triangles, K and M (shell_assembly.py: quads, mesh)",
     "from fem.plate_meshes import rectangle_triangles; from fem.properties import "
     "plate_section; from fem.shell_triangle import shell_triangle_matrices; "
     "n, t = rectangle_triangles(10.0, 10.0, 224, 224); "
     "shell_triangle_matrices(n[t], plate_section(200e9, 0.3, 8000.0, 0.05))", "< 5 s"),
    ("shell modes, default body", "41 k DOF, 80 modes",
     ["reduce", "studies/config/defaults/wang2022_shell.yaml", "--out", "{tmp}/body"], "< 30 s"),
    ("PEM ride, default beam vehicle", "4 speeds, 2500 lines", ["ride"], "< 5 s"),
    ("reproduce Wang et al. 2022", "4 devices x 6 speeds, time domain", ["reproduce", "wang2022"],
     "< 30 s"),
    ("mode-count convergence, default beam", "0..20 modes, mesh study",
     ["convergence", "--json", "{tmp}/conv.json"], "< 20 s"),
    ("viewer HTML, default shell", "3 modes",
     ["view", "studies/config/defaults/wang2022_shell.yaml", "--mode", "1", "2", "3", "--html",
      "{tmp}/modes.html"], "< 30 s"),
    ("sweep, default shell vehicle", "3 values x 4 devices x 6 speeds, cold cache, 2 processes",
     "import sys, tempfile; sys.path.insert(0, 'benchmarks'); from sweep import sweep_config; "
     "from studies.analyses.sweep import sweep; d = tempfile.TemporaryDirectory(); "
     "sweep(sweep_config(False), cache_dir=d.name, progress=False); d.cleanup()", "< 30 s"),
    ("carbody run (the main job)", "default shell vehicle, 5 devices",
     ["run", "--out", "{tmp}/report"], "<= 70 s"),
]
FULL = [
    ("shell modes, fine mesh", "element 0.1 m (~250 k DOF), 30 modes",
     "from studies.config import builtin_config; from studies.models.modes import modal_analysis; "
     "import dataclasses as d; c = builtin_config('wang2022_shell'); "
     "modal_analysis(d.replace(c, carbody=d.replace(c.carbody, shell=d.replace("
     "c.carbody.shell, element_size=0.1))))", "< 120 s"),
    ("shell convergence, default", "0..80 modes, mesh study",
     ["convergence", "studies/config/defaults/wang2022_shell.yaml", "--json", "{tmp}/sconv.json"],
     "< 300 s"),
]


_WRAPPER = """
import json, resource, sys
what = json.loads(sys.argv[1])
if isinstance(what, str):
    exec(what)
else:
    from studies.cli import main
    code = main(what)
    if code:
        sys.exit(code)
print("MAXRSS", max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
                   resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss))
"""


def _tree(pid):
    """pid and its descendants (Linux /proc)."""
    pids = [pid]
    try:
        for task in os.listdir(f"/proc/{pid}/task"):
            try:
                with open(f"/proc/{pid}/task/{task}/children") as f:
                    children = f.read().split()
            except OSError:
                continue
            for child in children:
                pids += _tree(int(child))
    except OSError:
        pass
    return pids


def _pss_bytes(pid):
    try:
        with open(f"/proc/{pid}/smaps_rollup") as f:
            for line in f:
                if line.startswith("Pss:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def run_case(what, tmp):
    """(seconds, peak MB) of one case in a fresh process (module docstring: peak MB)."""
    import json

    if not isinstance(what, str):
        what = [a.format(tmp=tmp) for a in what]
    start = time.perf_counter()
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        process = subprocess.Popen(
            [sys.executable, "-c", _WRAPPER, json.dumps(what)], stdout=out, stderr=err,
            text=True, cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        sampled = os.path.exists(f"/proc/{process.pid}/smaps_rollup")
        peak = 0
        while process.poll() is None:
            if sampled:
                peak = max(peak, sum(_pss_bytes(pid) for pid in _tree(process.pid)))
            time.sleep(0.1)
        seconds = time.perf_counter() - start
        out.seek(0)
        err.seek(0)
        stdout, stderr = out.read(), err.read()
    if process.returncode != 0:
        raise RuntimeError(f"{what}: exit {process.returncode}\n{stderr[-2000:]}")
    if sampled and peak:
        return seconds, peak / 2**20
    kib = int(stdout.strip().splitlines()[-1].split()[1])
    return seconds, kib / 1024.0


def machine():
    """One line: CPU, cores, memory, Python and BLAS."""
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo")
                   if line.startswith("model name"))
    except (OSError, StopIteration):
        cpu = platform.processor() or platform.machine()
    memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    import numpy
    import scipy

    from fem.eigen import available_solver

    route = {"pardiso": "MKL PARDISO", "cholmod": "CHOLMOD (cholmod extra)",
             "superlu": "SuperLU (scipy alone)"}[available_solver()]
    return (f"{cpu}, {os.cpu_count()} cores, {memory:.0f} GiB, Python "
            f"{platform.python_version()}, numpy {numpy.__version__}, scipy {scipy.__version__}, "
            f"sparse factorisation {route}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="also the large cases")
    args = parser.parse_args()
    print(f"machine: {machine()}\n")
    print("| case | size | seconds | peak MB | target |")
    print("|:---|:---|---:|---:|:---|")
    with tempfile.TemporaryDirectory() as tmp:
        for case, size, what, target in CASES + (FULL if args.full else []):
            seconds, peak = run_case(what, tmp)
            print(f"| {case} | {size} | {seconds:.1f} | {peak:.0f} | {target} |", flush=True)
    print("\npeak MB: the case's process and the processes it starts (module docstring)")


if __name__ == "__main__":
    main()
