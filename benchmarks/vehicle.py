"""Benchmark: pseudo-excitation evaluations, one LQR design and one particle-swarm tuning.

Usage::

    python benchmarks/vehicle.py [--no-tuning]

Targets (2 cores): one PEM evaluation of 2 500 lines in < 5 ms for Wang et al. 2022's 9-DOF
vehicle and < 20 ms with 30 flexible modes; a particle-swarm tuning (80 particles x 300
iterations, Wang et al. 2022's settings) of the three LQR weights for one speed in < 60 s.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from vehicles import PIB, wang2022_vehicle  # noqa: E402

from coupling.device_lqr import lqr_device_gain  # noqa: E402
from coupling.lqr_swarm_tuning import tune_device_weights  # noqa: E402
from coupling.pseudo_excitation import pseudo_excitation_psd  # noqa: E402
from coupling.state_space import (  # noqa: E402
    acceleration,
    device_acceleration,
    pitch_acceleration,
    vehicle_state_space,
)
from coupling.track import german_spectrum  # noqa: E402
from coupling.vehicle import vehicle_matrices  # noqa: E402
from fem.closed_forms import free_free_roots  # noqa: E402

OMEGA = np.linspace(0.6 * np.pi, 200 * np.pi, 2500)


def best_time(function, repeat=20):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times), float(np.median(times))


def pem_case(n_modes):
    roots = free_free_roots(n_modes)
    frequencies = tuple(12.3 * (roots / roots[0]) ** 2)  # a uniform beam's ratios
    v = wang2022_vehicle(PIB, n_modes=n_modes, frequencies_hz=frequencies)
    m = vehicle_matrices(v)
    system = vehicle_state_space(m, [acceleration(12.25), pitch_acceleration(),
                                     device_acceleration(0)])
    speed = 300 / 3.6
    S = german_spectrum("low").temporal_psd(OMEGA, speed)
    tau = (v.wheelset_x - v.wheelset_x[0]) / speed
    return m.n_q, lambda: pseudo_excitation_psd(system, OMEGA, S, tau)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-tuning", action="store_true", help="skip the 80 x 300 swarm")
    args = parser.parse_args()
    rows = []
    for n_modes in (2, 30):
        n_dof, run = pem_case(n_modes)
        best, median = best_time(run)
        target = 5e-3 if n_modes == 2 else 20e-3
        rows.append((f"PEM, 2500 lines, {n_dof} DOF ({n_modes} flexible modes)", best, median,
                     target))
    matrices = vehicle_matrices(wang2022_vehicle(PIB))
    best, median = best_time(
        lambda: lqr_device_gain(matrices, [1.0, 1e3, 1.0], form="correct", input_weight=1e-12))
    rows.append(("LQR design, 18 states (correct form)", best, median, None))
    if not args.no_tuning:
        start = time.perf_counter()
        result = tune_device_weights(matrices, 300.0, n_particles=80, n_iterations=300)
        elapsed = time.perf_counter() - start
        rows.append((f"PSO tuning 80 x 300, one speed ({result.n_evaluations} evaluations, "
                     f"objective {result.best_value:.4f})", elapsed, elapsed, 60.0))
    print(f"{'case':<72}{'best s':>10}{'median s':>10}{'target s':>10}")
    for name, best, median, target in rows:
        t = "" if target is None else f"{target:g}"
        print(f"{name:<72}{best:>10.4f}{median:>10.4f}{t:>10}")


if __name__ == "__main__":
    main()
