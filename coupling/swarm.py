r"""Global-best particle-swarm optimiser for a few positive design weights.

Kennedy & Eberhart (1995) with the inertia weight of Shi & Eberhart (1998): for particle i,

.. math:: v_i \leftarrow w v_i + c_1 r_1 (p_i - x_i) + c_2 r_2 (g - x_i),\qquad
          x_i \leftarrow x_i + v_i,

with :math:`r_1, r_2 \sim U(0, 1)` drawn per component, :math:`p_i` the particle's best point and
g the swarm's. Wang et al. 2022 (around its Table 2) tunes the LQR weights
:math:`(q_1, q_2, q_3) \in [10^{-6}, 10^6]^3` with 80 particles, 300 iterations, inertia 0.58
and acceleration factors :math:`c_1 = c_2 = 1.52`; those are the defaults. Over twelve decades
the search runs in :math:`\log_{10}` space (``log_scale=True``), else one decade would hold
almost every particle.

Conventions: the objective always receives points in the original (not log) space; a
non-finite value (a failed design) counts as :math:`+\infty` and is never chosen as a best
point; velocities are clamped to ``max_velocity`` times the box width (per component, in the
search space); a particle that would leave the box stops on its wall with that velocity
component set to zero. Results are reproducible for a given ``seed``, and the same whatever
``map`` evaluates the particles (the builtin one, a process pool, a Dask cluster).
"""

import builtins
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["SwarmResult", "particle_swarm"]


class _Guarded:
    """``objective(x)`` as a float, ``inf`` for the exceptions of ``catch`` (picklable)."""

    def __init__(self, objective, catch):
        self.objective, self.catch = objective, catch

    def __call__(self, x):
        try:
            return float(self.objective(x))
        except self.catch:
            return math.inf


@dataclass(frozen=True)
class SwarmResult:
    """Outcome of :func:`particle_swarm`.

    Attributes
    ----------
    best : (dim,) float
        Best point found, original space; all NaN if every evaluation failed.
    best_value : float
        Objective there (``inf`` if every evaluation failed).
    history : (n_iterations_run,) float
        Best value after each iteration (shorter than ``n_iterations`` after an early stop).
    n_evaluations : int
        Objective evaluations, ``n_particles * (1 + n_iterations_run)``.
    """

    best: np.ndarray
    best_value: float
    history: np.ndarray
    n_evaluations: int


def _schedule(inertia, n_iterations):
    if np.ndim(inertia) == 0:
        return np.full(max(n_iterations, 1), float(inertia))
    start, end = (float(w) for w in inertia)
    return np.linspace(start, end, max(n_iterations, 1))  # Shi & Eberhart: 0.9 -> 0.4


def particle_swarm(objective, lower, upper, n_particles=80, n_iterations=300, inertia=0.58,
                   acceleration=1.52, log_scale=True, seed=0, vectorised=False, tolerance=None,
                   stall_iterations=50, max_velocity=0.2, catch=(), map=None):
    """Minimise ``objective`` over the box ``[lower, upper]``.

    Parameters
    ----------
    objective : callable
        ``objective(x) -> float`` for one point ``x`` of shape (dim,), or, with
        ``vectorised=True``, ``objective(X) -> (n_particles,)`` for ``X`` of shape
        (n_particles, dim). Points are in the original space.
    lower, upper : (dim,) array_like
        Box bounds, ``lower < upper``; both positive when ``log_scale``.
    n_particles : int
        Swarm size (Wang et al. 2022: 80).
    n_iterations : int
        Iterations after the initial evaluation (Wang et al. 2022: 300).
    inertia : float or (2,) float
        Constant w, or ``(start, end)`` for a linear decrease over the run, e.g. ``(0.9, 0.4)``.
    acceleration : float or (2,) float
        ``c1 = c2``, or ``(c1, c2)`` (cognitive, social).
    log_scale : bool
        Search in ``log10`` space.
    seed : int
        Seed of ``numpy.random.default_rng``.
    vectorised : bool
        Evaluate the whole swarm in one call.
    tolerance : float, optional
        Stop early once the best value has improved by no more than ``tolerance`` over the
        last ``stall_iterations`` iterations.
    stall_iterations : int
        A swarm's best often stalls for tens of iterations before it improves again (more so
        with a high inertia); 50 is safe for the Wang et al. 2022 settings.
    max_velocity : float
        Velocity clamp, a fraction of the box width per iteration (search space).
    catch : tuple of exception types
        Exceptions of these types raised by the objective (e.g. ``(ControlError,)``) count as
        failed designs (``inf``); others propagate.
    map : callable, optional
        ``map(f, points) -> values`` in the order of ``points``: how the particles of one
        iteration are evaluated, e.g. ``ex.map`` of a studies.analyses.executor (then ``objective``
        and ``catch`` must be picklable). Default: the builtin map, one after another. Not with
        ``vectorised``.

    Returns
    -------
    SwarmResult
    """
    lo, hi = np.atleast_1d(np.asarray(lower, float)), np.atleast_1d(np.asarray(upper, float))
    if lo.ndim != 1 or lo.shape != hi.shape or lo.size == 0:
        raise ValueError(f"lower and upper must be (dim,) arrays of one shape, got {lo.shape} "
                         f"and {hi.shape}")
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo < hi)):
        raise ValueError(f"need finite lower < upper, got lower={lo}, upper={hi}")
    if log_scale and not np.all(lo > 0.0):
        raise ValueError(f"log_scale needs positive bounds, got lower={lo}")
    for name, value, least in (("n_particles", n_particles, 1), ("n_iterations", n_iterations, 0),
                               ("stall_iterations", stall_iterations, 1)):
        if int(value) != value or value < least:
            raise ValueError(f"{name} must be an integer >= {least}, got {value!r}")
    if not max_velocity > 0.0:
        raise ValueError(f"max_velocity must be positive, got {max_velocity!r}")
    if vectorised and map is not None:
        raise ValueError("map evaluates one point per call; it does not apply with vectorised")
    evaluate_all = map or builtins.map
    c1, c2 = ((float(acceleration),) * 2 if np.ndim(acceleration) == 0
              else (float(a) for a in acceleration))
    weights = _schedule(inertia, n_iterations)
    n_particles, n_iterations, dim = int(n_particles), int(n_iterations), lo.size

    s_lo, s_hi = (np.log10(lo), np.log10(hi)) if log_scale else (lo, hi)
    v_max = max_velocity * (s_hi - s_lo)

    def to_space(S):
        return np.clip(10.0**S if log_scale else S, lo, hi)  # clip: 10**log10(b) may round

    def evaluate(S):
        X = to_space(S)
        if vectorised:
            try:
                f = np.asarray(objective(X), dtype=float).reshape(-1)
            except catch:
                f = np.full(n_particles, math.inf)
            if f.shape != (n_particles,):
                raise ValueError(f"vectorised objective: expected shape ({n_particles},), "
                                 f"got {f.shape}")
        else:
            f = np.fromiter(evaluate_all(_Guarded(objective, catch), list(X)), float,
                            count=n_particles)
        return np.where(np.isfinite(f), f, math.inf)  # nan and -inf are failures too

    rng = np.random.default_rng(seed)
    X = s_lo + rng.random((n_particles, dim)) * (s_hi - s_lo)
    V = (2.0 * rng.random((n_particles, dim)) - 1.0) * v_max
    P, p_val = X.copy(), evaluate(X)
    g = int(np.argmin(p_val))
    history = []
    for it in range(n_iterations):
        r1, r2 = rng.random((2, n_particles, dim))
        V = weights[it] * V + c1 * r1 * (P - X) + c2 * r2 * (P[g] - X)
        np.clip(V, -v_max, v_max, out=V)
        X = X + V
        wall = (X < s_lo) | (X > s_hi)
        X = np.clip(X, s_lo, s_hi)
        V[wall] = 0.0
        f = evaluate(X)
        better = f < p_val
        P[better], p_val[better] = X[better], f[better]
        g = int(np.argmin(p_val))
        history.append(p_val[g])
        if (tolerance is not None and it + 1 > stall_iterations
                and history[-1 - stall_iterations] - history[-1] <= tolerance):
            break
    best_value = float(p_val[g])
    best = to_space(P[g]) if math.isfinite(best_value) else np.full(dim, np.nan)
    return SwarmResult(best, best_value, np.asarray(history),
                       n_particles * (1 + len(history)))
