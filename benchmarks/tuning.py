"""Benchmark: passive tuning of one PIB device (k, c, b) on the beam and the shell vehicle.

Usage::

    python benchmarks/tuning.py [--kinds rms_centre sperling_worst ...] [--run]

Wang et al. 2022's vehicle (beam carbody, 2 modes) and the built-in shell vehicle
(``wang2022_shell``, 80 FE modes; the FE solve and reduction are done first and not timed), on
the German low-interference track at 6 speeds, 200-350 km/h, 0.3-100 Hz in 2 500 lines,
outputs: vertical acceleration at the body centre and over both bogies. Each case is timed
from the vehicle to the tuned design: one open-loop solve (coupling.device_tuning
.device_response) and the search (tune_passive). Target (2 cores): <= 20 s per passive device
on the shell vehicle.

``--run`` then times the whole ``carbody run`` on the built-in shell vehicle (FE modes, the
designs tuned for it, all five variants at six speeds with the semi-active forces realised,
convergence, report) step by step. Target (2 cores, the README's plain ``pip install``):
<= 5 min.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from vehicles import PIB, wang2022_vehicle  # noqa: E402

from coupling.device_tuning import (  # noqa: E402
    OBJECTIVE_KINDS,
    DeviceObjective,
    device_response,
    tune_passive,
)
from coupling.spectral import frequency_grid, track_input_psd  # noqa: E402
from coupling.state_space import acceleration  # noqa: E402
from coupling.track import track_spectrum  # noqa: E402

SPEEDS_KMH = np.linspace(200.0, 350.0, 6)
BOUNDS = {"stiffness": (1e4, 1e7), "damping": (1e2, 1e6), "inertance": (10.0, 1e5)}
TARGET_S = 20.0
RUN_TARGET_S = 300.0


def time_run():
    """Step times of ``carbody run`` on the built-in shell vehicle, in a scratch folder."""
    import tempfile

    from studies.config import builtin_config
    from studies.run import DEFAULT_RUN_CONFIG, run_study

    with tempfile.TemporaryDirectory() as out:
        results = run_study(builtin_config(DEFAULT_RUN_CONFIG), out)
    seconds = results.seconds
    print(f"\ncarbody run, built-in {DEFAULT_RUN_CONFIG}: step | seconds")
    for step, value in seconds.items():
        print(f"{step:<16} | {value:8.1f}")
    total = seconds["total"]
    print(f"whole run {total:.0f} s, target <= {RUN_TARGET_S:g} s: "
          f"{'met' if total <= RUN_TARGET_S else 'MISSED'}")


def shell_vehicle():
    """The built-in shell vehicle with its 80-mode reduced FE carbody (not timed)."""
    from studies.config import builtin_config
    from studies.models.reduced_body import fe_reduced_body
    from studies.models.vehicle import build_vehicle

    config = builtin_config("wang2022_shell")
    return build_vehicle(config, reduced=fe_reduced_body(config))


def tune_case(vehicle, kind):
    """Open-loop solve and tuning of device 0; returns the result, paper value and times."""
    omega, _ = frequency_grid((0.3, 100.0), 2500)
    speeds = SPEEDS_KMH / 3.6
    spectrum = track_spectrum("german_low")
    psds = np.array([track_input_psd(spectrum, omega, v) for v in speeds])
    x = vehicle.wheelset_x
    outputs = [acceleration(0.5 * vehicle.carbody.length)] + [acceleration(b.x)
                                                              for b in vehicle.bogies]
    start = time.perf_counter()
    response = device_response(vehicle, 0, outputs, omega, (x - x[0])[None] / speeds[:, None])
    setup = time.perf_counter() - start
    result = tune_passive(response, psds, BOUNDS, kind=kind)
    search = time.perf_counter() - start - setup
    paper = DeviceObjective(response, psds, kind).evaluate({})  # the vehicle's own: the PIB
    return result, paper, setup, search


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kinds", nargs="+", default=list(OBJECTIVE_KINDS),
                        choices=OBJECTIVE_KINDS)
    parser.add_argument("--run", action="store_true", help="also time the whole carbody run")
    args = parser.parse_args()
    start = time.perf_counter()
    shell = shell_vehicle()
    print(f"shell vehicle: {shell.carbody.n_modes} FE modes, reduced in "
          f"{time.perf_counter() - start:.1f} s (not counted)")
    vehicles = (("beam, 2 modes", wang2022_vehicle(PIB)), (f"shell, {shell.carbody.n_modes} "
                                                          "modes", shell))
    head = (f"{'case':<34} | {'evaluations':>11} | {'solve s':>7} | {'search s':>8} | "
            f"{'total s':>7} | objective paper -> tuned | k (N/m), c (N s/m), b (kg)")
    print(head)
    print("-" * len(head))
    worst = 0.0
    for name, vehicle in vehicles:
        for kind in args.kinds:
            result, paper, setup, search = tune_case(vehicle, kind)
            p = result.parameters
            if name.startswith("shell"):
                worst = max(worst, setup + search)
            change = f"{paper:10.5f} -> {result.objective:10.5f}"
            print(f"{name + ', ' + kind:<34} | {result.evaluations:>11d} | {setup:7.2f} | "
                  f"{search:8.2f} | {setup + search:7.2f} | {change:>24} | "
                  f"{p['stiffness']:.4g}, {p['damping']:.4g}, {p['inertance']:.4g}")
    print(f"paper PIB: k = {PIB.stiffness:g} N/m, c = {PIB.damping:g} N s/m, "
          f"b = {PIB.inertance:g} kg")
    print(f"shell vehicle, slowest tuning {worst:.1f} s, target <= {TARGET_S:g} s: "
          f"{'met' if worst <= TARGET_S else 'MISSED'}")
    if args.run:
        time_run()


if __name__ == "__main__":
    main()
