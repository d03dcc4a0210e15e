"""Particle swarm: known minima in log space, reproducibility, failed designs, bounds, inputs.

All runs are seeded. The Wang et al. 2022 settings (80 particles, 300 iterations, w = 0.58,
c1 = c2 = 1.52) are the defaults; smaller swarms keep the file well under a second.
"""

import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from numpy.testing import assert_allclose

from coupling.checks import ControlError
from coupling.swarm import SwarmResult, particle_swarm

LOWER, UPPER = [1e-6] * 3, [1e6] * 3  # Wang et al. 2022's range of the weights q1, q2, q3
CENTRE = np.array([1e-3, 10.0, 2e4])


def shifted_sphere(x):
    return float(np.sum((np.log10(x) - np.log10(CENTRE)) ** 2))


def rosenbrock_log(x):
    """Rosenbrock in z = log10 x; minimum 0 at z = (1, 1), i.e. x = (10, 10)."""
    z = np.log10(x)
    return float(100.0 * (z[1] - z[0] ** 2) ** 2 + (1.0 - z[0]) ** 2)


def half_fails(x):  # infeasible (inf, nan or an exception) wherever q1 > 1
    if x[0] > 10.0:
        raise ControlError("no stabilising solution")
    if x[0] > 1.0:
        return np.nan if x[1] > 1.0 else np.inf
    return shifted_sphere(x)


def test_shifted_sphere_in_log_space_with_seed_000_settings():
    r = particle_swarm(shifted_sphere, LOWER, UPPER, seed=0)
    assert isinstance(r, SwarmResult)
    # the swarm contracts geometrically; after 300 iterations the best point sits within
    # 1e-6 decades of the centre (observed: exactly on it to double precision)
    assert_allclose(np.log10(r.best), np.log10(CENTRE), rtol=0, atol=1e-6)
    assert r.best_value < 1e-12
    assert r.n_evaluations == 80 * 301
    assert r.history.shape == (300,)
    assert np.all(np.diff(r.history) <= 0)  # the global best never gets worse


def test_rosenbrock_in_log_space():
    r = particle_swarm(rosenbrock_log, [1e-6] * 2, [1e6] * 2, n_particles=40, n_iterations=300)
    # the curved valley is slow for a swarm: seeds 0-4 reach 6e-12 to 9e-9 decades; 1e-6
    # decades (2.3e-6 relative in x) keeps a margin of 100 over the worst of them
    assert_allclose(np.log10(r.best), [1.0, 1.0], rtol=0, atol=1e-6)
    assert r.best_value < 1e-12


def test_reproducible_and_seed_dependent():
    run = lambda seed: particle_swarm(shifted_sphere, LOWER, UPPER, n_particles=10,  # noqa: E731
                                      n_iterations=20, seed=seed)
    a, b, c = run(1), run(1), run(2)
    assert np.array_equal(a.best, b.best)
    assert np.array_equal(a.history, b.history)
    assert not np.array_equal(a.history, c.history)


def test_vectorised_equals_pointwise():
    def batch(X):
        return np.sum((np.log10(X) - np.log10(CENTRE)) ** 2, axis=1)

    a = particle_swarm(shifted_sphere, LOWER, UPPER, n_particles=16, n_iterations=30, seed=3)
    b = particle_swarm(batch, LOWER, UPPER, n_particles=16, n_iterations=30, seed=3,
                       vectorised=True)
    assert_allclose(a.history, b.history, rtol=1e-14)  # same draws, same arithmetic
    assert_allclose(a.best, b.best, rtol=1e-14)


def test_failed_designs_are_never_chosen():
    r = particle_swarm(half_fails, LOWER, UPPER, n_particles=20, n_iterations=60,
                       catch=(ControlError,))
    assert np.isfinite(r.best_value)
    assert r.best[0] <= 1.0
    assert_allclose(np.log10(r.best), np.log10(CENTRE), atol=1e-3)  # q1 = 1e-3 is feasible
    with pytest.raises(ControlError):  # not caught unless asked
        particle_swarm(half_fails, LOWER, UPPER, n_particles=20, n_iterations=5)
    never = particle_swarm(lambda x: np.inf, LOWER, UPPER, n_particles=5, n_iterations=3)
    assert never.best_value == np.inf
    assert np.all(np.isnan(never.best))


@pytest.mark.parametrize("log_scale", [True, False])
def test_bounds_respected(log_scale):
    lower, upper = np.array([2e-3, 0.5, 7.0]), np.array([3.0, 0.6, 9e4])
    seen = []

    def record(x):
        seen.append(x.copy())
        return -float(np.sum(x))  # drives every particle into the upper corner

    r = particle_swarm(record, lower, upper, n_particles=12, n_iterations=40, seed=4,
                       log_scale=log_scale)
    seen = np.array(seen)
    assert np.all(seen >= lower) and np.all(seen <= upper)
    assert_allclose(r.best, upper, rtol=1e-12)  # ends on the corner, exactly the bound


def test_linear_inertia_schedule_and_early_stop():
    r = particle_swarm(shifted_sphere, LOWER, UPPER, n_particles=20, n_iterations=300,
                       inertia=(0.9, 0.4), acceleration=(1.5, 1.7), tolerance=1e-12)
    assert len(r.history) < 300  # no gain above 1e-12 in 50 iterations well before the end
    assert r.n_evaluations == 20 * (1 + len(r.history))
    assert r.best_value < 1e-10


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(lower=[1.0, 2.0], upper=[1.0, 3.0]), "need finite lower < upper"),
    (dict(lower=[0.0], upper=[1.0]), "log_scale needs positive bounds"),
    (dict(lower=[-1.0], upper=[1.0]), "log_scale needs positive bounds"),
    (dict(n_particles=0), "n_particles must be an integer >= 1"),
    (dict(n_iterations=-1), "n_iterations must be an integer >= 0"),
    (dict(lower=[1.0, 2.0], upper=[3.0]), "same shape|one shape"),
    (dict(max_velocity=0.0), "max_velocity must be positive"),
])
def test_bad_inputs(kwargs, match):
    args = dict(lower=[1e-3], upper=[1e3]) | kwargs
    with pytest.raises(ValueError, match=match):
        particle_swarm(lambda x: 0.0, **args)


def test_a_process_pool_map_gives_the_builtin_maps_result():
    kwargs = dict(n_particles=12, n_iterations=15, seed=5, catch=(ControlError,))
    serial = particle_swarm(half_fails, LOWER, UPPER, **kwargs)
    method = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context(method)) as pool:
        pooled = particle_swarm(half_fails, LOWER, UPPER, map=pool.map, **kwargs)
        with pytest.raises(ControlError):  # not caught unless asked, from a worker too
            particle_swarm(half_fails, LOWER, UPPER, n_particles=20, n_iterations=5,
                           map=pool.map)
    np.testing.assert_array_equal(pooled.best, serial.best)
    np.testing.assert_array_equal(pooled.history, serial.history)
    assert pooled.n_evaluations == serial.n_evaluations
    assert np.isfinite(serial.best_value) and serial.best[0] <= 1.0


def test_map_does_not_apply_to_a_vectorised_objective():
    with pytest.raises(ValueError, match="does not apply with vectorised"):
        particle_swarm(shifted_sphere, LOWER, UPPER, vectorised=True, map=map)


def test_unknown_keyword_is_an_error():
    with pytest.raises(TypeError):
        particle_swarm(shifted_sphere, LOWER, UPPER, particles=10)
