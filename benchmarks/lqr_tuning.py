"""Benchmark: fast LQR-weight tuning per speed, against the 80 x 300 particle swarm.

Usage::

    python benchmarks/lqr_tuning.py [--no-swarm] [--speeds 200 350] [--objective eq37]

Prints vehicle | speed | evaluations | LQR designs | seconds | eq. (37) objective with the
paper's weights -> tuned, for SAIB on Wang et al. 2022's beam vehicle (the settings of
tests/test_controller_tuning.py: correct form, input weight 1e-12 1/N^2) and on the default FE shell
vehicle (``wang2022_shell``, studies.analyses.device_variants' settings, the search budget of its
``tuning`` section, as ``carbody run`` uses it; ``--objective rms_centre`` is what the run tunes
for), then the time of one LQR design on each plant and the swarm of Wang et al. 2022 (80 x 300,
seed 0) on the beam vehicle, whose best objectives are tests/test_controller_tuning.py's regression
values. Target (2 cores): <= 10 s per speed on the FE body.
"""

import argparse
import time

import numpy as np

from coupling.lqr_swarm_tuning import tune_device_weights
from coupling.lqr_tuning import lqr_weights_gain
from coupling.vehicle import vehicle_matrices
from studies.analyses.controller_tuning import lqr_tuning_plant, tune_lqr
from studies.analyses.device_systems import paper_weights
from studies.analyses.tuning import lqr_options
from studies.config import builtin_config
from studies.models.reduced_body import fe_reduced_body
from studies.models.vehicle import build_vehicle

FE_OPTIONS = lqr_options(builtin_config("wang2022_shell").tuning)  # carbody run's budget


def lqr_seconds(plant, weights, input_weight, repeat=3):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        lqr_weights_gain(plant, weights, "correct", input_weight)
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-swarm", action="store_true", help="skip the 80 x 300 swarm")
    parser.add_argument("--speeds", type=float, nargs="+", default=[200.0, 350.0])
    parser.add_argument("--objective", default="eq37",
                        choices=["eq37", "rms_centre", "sperling_centre", "sperling_worst"])
    args = parser.parse_args()
    rows = []
    beam, shell = builtin_config("wang2022"), builtin_config("wang2022_shell")
    reduced = fe_reduced_body(shell)
    cases = [("Wang beam", beam, None, dict(input_weight=1e-12), {}),
             ("FE shell, 80 modes", shell, reduced, {}, FE_OPTIONS)]
    for name, config, body, design, options in cases:
        start = time.perf_counter()
        out = tune_lqr(config, "SAIB", body, args.speeds, objective=args.objective, **design,
                       **options)
        elapsed = (time.perf_counter() - start) / len(args.speeds)
        for k, kmh in enumerate(args.speeds):
            paper, tuned = out["objective"]["paper"][k], out["objective"]["tuned"][k]
            rows.append((name, kmh, out["evaluations"][k], out["designs"][k], elapsed,
                         f"{paper:.4f} -> {tuned:.4f}", out["weights"][f"{kmh:g}"]))
    print(f"{'vehicle':<20}{'km/h':>6}{'evals':>7}{'LQRs':>6}{'s/speed':>9}  "
          f"{args.objective + ' paper -> tuned':<26}weights (q1, q2, q3)")
    for name, kmh, n, d, s, obj, w in rows:
        print(f"{name:<20}{kmh:>6g}{n:>7}{d:>6}{s:>9.2f}  {obj:<26}"
              + ", ".join(f"{q:.3g}" for q in w))
    for name, config, body, design, _ in cases:
        plant, _ = lqr_tuning_plant(config, "SAIB", body)
        t = lqr_seconds(plant, paper_weights("SAIB", 350.0), design.get("input_weight", 1e-9))
        print(f"one LQR design, {name}, {plant.n_states} states: {t:.3f} s")
    if not args.no_swarm:
        matrices = vehicle_matrices(build_vehicle(beam))
        for kmh in args.speeds:
            start = time.perf_counter()
            result = tune_device_weights(matrices, kmh)
            print(f"PSO 80 x 300, Wang beam, {kmh:g} km/h: {result.n_evaluations} evaluations, "
                  f"{time.perf_counter() - start:.1f} s, objective {result.best_value!r}, "
                  f"weights {result.best.tolist()}")


if __name__ == "__main__":
    main()
