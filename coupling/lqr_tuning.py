r"""Fast tuning of Wang et al. 2022's LQR output weights (q1, q2, q3), speed by speed.

Wang et al. 2022 (section 3) searches :math:`(q_1, q_2, q_3) \in [10^{-6}, 10^6]^3` by a particle
swarm of 80 particles over 300 iterations (24 080 designs per speed) for the minimum of its
eq. (37),

.. math:: J(q) = \sum_{i=1}^{3} \frac{\sigma_i^{\mathrm{LQR}}(q)}{\sigma_i^{\mathrm{passive}}},

the sum over the outputs of its eq. (26) (the rigid-body bounce z_b'', theta_b'' and the
device's z_3'', the first three outputs of the plant) of the closed-loop RMS over the passive
(no force) RMS on the random track. Here the same objective is minimised by

1. a seeded global start: a scrambled Sobol sample of ``n_start`` points of the box in
   :math:`\log_{10}` space, plus any given starting weights (the paper's);
2. a bounded Nelder-Mead search in :math:`\log_{10} q` from the best of them.

The LQR gain of a weight vector does not depend on the speed (only the responses do), so the
designs are cached and shared: the global start costs its LQR designs once for all speeds, and
each speed's local search starts from the best of the global points, its own starting weights
and the optimum of the previous speed. Each evaluation is one LQR design (or a cache hit) and
one closed loop from precomputed open-loop responses
(:class:`coupling.pseudo_excitation.FeedbackResponse`); the RMS is
:func:`coupling.spectral.rms_from_psd`. A design the LQR refuses (:func:`lqr_weights_gain`:
the Riccati-residual and closed-loop-stability checks of :func:`coupling.control.lqr`) scores
``inf``; if every design of a speed is refused, its result carries the reason.

Wang et al. 2022's own search, the particle swarm (80 x 300) of the same objective at one
speed, is :func:`coupling.lqr_swarm_tuning.tune_device_weights`.

Validation (tests/test_controller_tuning.py): within 1 % of the 80 x 300 swarm's best objective on
Wang et al. 2022's vehicle at 200 and 350 km/h with about 100 evaluations per speed, never worse
than the starting weights, the reported objective equal to an independent PEM evaluation of the
closed loop to 1e-9.
"""

import logging
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize
from scipy.stats import qmc

from .control import ControlError, lqr, output_weights
from .pseudo_excitation import FeedbackResponse, feedback_response
from .spectral import rms_from_psd

__all__ = [
    "WEIGHT_BOUNDS",
    "LqrWeightsResult",
    "eq37_objective",
    "feedback_responses",
    "local_search",
    "lqr_weights_gain",
    "tune_lqr_weights",
]

log = logging.getLogger(__name__)

WEIGHT_BOUNDS = (1e-6, 1e6)  # Wang et al. 2022, section 3: each weight in [1e-6, 1e6]
_MAX_EIGENVECTOR_CONDITION = 1e8  # as coupling.pseudo_excitation


def lqr_weights_gain(plant, weights, form="correct", input_weight=0.0):
    """LQR gain of the force for output weights (q1, q2, q3) on the first three outputs.

    The design of :func:`coupling.device_lqr.lqr_device_design` (same arithmetic, so the same gain
    to the last bit): :func:`coupling.control.output_weights` then
    :func:`coupling.control.lqr` without its gain-rounding estimate (``gain_rtol=inf``); the
    Riccati residual (<= 1e-8 relative) and the closed-loop stability are checked.

    Parameters
    ----------
    plant : StateSpace
        Open loop with one actuator (``B_control`` (n, 1)); outputs 0-2 are those of Wang et
        al. 2022's eq. (26).
    weights : (3,) float
        ``(q1, q2, q3)``, in (s^2/m)^2 and s^4 (per output unit squared).
    form : {"correct", "paper"}
        With or without the cross term.
    input_weight : float, 1/N^2
        Added to R; 0 for none.

    Returns
    -------
    (1, n) float, N per state unit

    Raises
    ------
    ControlError
        The LQR's refusal, naming the failed check.
    """
    Q, R, N = output_weights(plant.C[:3], plant.D_control[:3], np.asarray(weights, float),
                             form=form, input_weight=input_weight or None)
    return lqr(plant.A, plant.B_control, Q, R, N, gain_rtol=np.inf)[0]


def feedback_responses(plant, omega, delays):
    """Open-loop responses at several speeds from one eigendecomposition of the plant.

    ``A = V diag(lambda) V^-1`` is speed independent; each speed only changes the wheelset
    phases. Falls back to :func:`coupling.pseudo_excitation.feedback_response` (one batched
    solve per speed) if ``cond(V) >= 1e8``.

    Parameters
    ----------
    plant : StateSpace
    omega : (n_f,) float, rad/s
    delays : sequence of (n_w,) float, s
        Wheelset delays behind the first, one array per speed.

    Returns
    -------
    list of FeedbackResponse
    """
    omega = np.asarray(omega, float)
    lam, V = np.linalg.eig(plant.A)
    if np.linalg.cond(V) >= _MAX_EIGENVECTOR_CONDITION:
        return [feedback_response(plant, omega, tau) for tau in delays]
    G = np.linalg.solve(V, np.hstack([plant.B_track, plant.B_rate, plant.B_control]))
    n_w = plant.B_track.shape[1]
    G_track, G_rate, G_force = G[:, :n_w], G[:, n_w:2 * n_w], G[:, 2 * n_w:]
    s = 1j * omega
    pole = 1.0 / (s[:, None] - lam)  # (n_f, n)
    X_force = np.einsum("ni,fi,iu->fnu", V, pole, G_force)
    Y_force = np.einsum("yn,fnu->fyu", plant.C, X_force) + plant.D_control[None]
    result = []
    for tau in delays:
        d = np.exp(-s[:, None] * np.asarray(tau, float)[None, :])
        X_track = ((d @ G_track.T + s[:, None] * (d @ G_rate.T)) * pole) @ V.T
        direct = d @ plant.D_track.T + s[:, None] * (d @ plant.D_rate.T)
        result.append(FeedbackResponse(omega, X_track, X_force, X_track @ plant.C.T + direct,
                                       Y_force))
    return result


def _rms(response, outputs, track_psd):
    return rms_from_psd(response.omega, np.abs(outputs[:, :3]) ** 2 * track_psd[:, None])


def eq37_objective(response, track_psd, gain):
    """Wang et al. 2022's eq. (37): sum of closed-loop over passive RMS of outputs 0-2.

    Parameters
    ----------
    response : FeedbackResponse
    track_psd : (n_f,) float, m^2/(rad/s)
        One-sided temporal track PSD at ``response.omega``.
    gain : (1, n) float
        ``f = -gain x``.

    Returns
    -------
    float
    """
    passive = _rms(response, response.Y_track, track_psd)
    return float(np.sum(_rms(response, response.closed_loop(gain), track_psd) / passive))


@dataclass(frozen=True)
class LqrWeightsResult:
    """Tuned weights at one speed.

    Attributes
    ----------
    weights : (3,) float or None
        Best (q1, q2, q3) found; None if every design was refused.
    objective : float
        The score there, eq. (37) by default (``inf`` if none).
    start_weights : (3,) float or None
        The given starting weights (the paper's), if any.
    start_objective : float or None
        Eq. (37) of the starting weights (``inf`` if refused; None if none given).
    evaluations : int
        Objective evaluations at this speed (global start and local search).
    designs : int
        LQR designs solved for this speed (the cache serves the others).
    error : str or None
        Why no design exists (the last refusal), None if one does.
    start_error : str or None
        Why the starting weights were refused, None if they were not.
    """

    weights: np.ndarray | None
    objective: float
    start_weights: np.ndarray | None
    start_objective: float | None
    evaluations: int
    designs: int
    error: str | None
    start_error: str | None


class _Designs:
    """LQR gains by weight vector (speed independent), with the refusals."""

    def __init__(self, plant, form, input_weight):
        self.plant, self.form, self.input_weight = plant, form, input_weight
        self.cache, self.solved = {}, 0

    def gain(self, weights):
        key = tuple(float(w) for w in weights)
        if key not in self.cache:
            self.solved += 1
            try:
                self.cache[key] = lqr_weights_gain(self.plant, key, self.form, self.input_weight)
            except ControlError as e:
                self.cache[key] = e
        return self.cache[key]


def _to_weights(z, bounds=WEIGHT_BOUNDS):
    lo, hi = bounds
    return np.clip(10.0 ** np.asarray(z, float), lo, hi)  # clip: 10**log10(b) may round


def local_search(f, candidates, lo, hi, step=1.0, xatol=0.02, fatol=1e-5,
                 max_evaluations=120):
    """The best of ``candidates``, then a bounded Nelder-Mead search from it.

    Parameters
    ----------
    f : callable
        ``f(z) -> float`` on points ``z`` of the box ``[lo, hi]^d`` (e.g. log10 weights);
        ``inf`` for a refused point.
    candidates : sequence of (d,) float
        Start points (a global sample, given starts); each is evaluated.
    lo, hi : float
        The box, the same in every coordinate.
    step : float
        Edge of the initial simplex (turned inwards at the upper bound).
    xatol, fatol, max_evaluations
        Nelder-Mead's simplex and objective tolerances and its evaluation budget.

    Returns
    -------
    z : (d,) float ndarray or None
        The best point, None if every candidate scored inf.
    value : float
        ``f`` there (``inf`` if none); never worse than the best candidate.
    values : list of float
        ``f`` at each candidate, in order.
    """
    values = [f(z) for z in candidates]
    best = int(np.argmin(values))
    z0 = np.asarray(candidates[best], float)
    if not np.isfinite(values[best]):
        return None, np.inf, values
    simplex = np.vstack([z0] + [z0 + step * unit * (1.0 if z0[i] + step <= hi else -1.0)
                                for i, unit in enumerate(np.eye(len(z0)))])
    found = minimize(f, z0, method="Nelder-Mead", bounds=[(lo, hi)] * len(z0),
                     options=dict(initial_simplex=simplex, xatol=xatol, fatol=fatol,
                                  maxfev=max_evaluations))
    if found.fun <= values[best]:
        return np.asarray(found.x, float), float(found.fun), values
    return z0, float(values[best]), values


def tune_lqr_weights(plant, responses, track_psds, form="correct", input_weight=0.0,
                     start_weights=None, n_start=32, seed=0, step=1.0, xatol=0.02,
                     fatol=1e-5, max_evaluations=120, bounds=WEIGHT_BOUNDS, score=None):
    """Minimise Wang et al. 2022's eq. (37), or another ride score, over (q1, q2, q3) per speed.

    Parameters
    ----------
    plant : StateSpace
        Open loop with one actuator; outputs 0-2 weighted (:func:`lqr_weights_gain`).
    responses : sequence of FeedbackResponse
        One per speed (:func:`feedback_responses`), on one frequency grid.
    track_psds : sequence of (n_f,) float, m^2/(rad/s)
        One-sided temporal track PSD per speed.
    form : {"correct", "paper"}
    input_weight : float, 1/N^2
    start_weights : sequence of (3,) float, optional
        Starting weights per speed (the paper's); they join the global start.
    n_start : int
        Sobol points of the global start (a power of 2), shared by all speeds; 0 for none.
    seed : int
        Seed of the scrambled Sobol sample.
    step : float, decades
        Edge of the initial Nelder-Mead simplex in log10 q.
    xatol : float, decades
        Nelder-Mead's simplex size tolerance in log10 q.
    fatol : float
        Nelder-Mead's objective tolerance (eq. (37) is a sum of three ratios near 1).
    max_evaluations : int
        Nelder-Mead's evaluation budget per speed.
    bounds : (2,) float
        Every weight searched in ``[low, high]``, 0 < low < high (default Wang et al. 2022's
        [1e-6, 1e6]).
    score : callable, optional
        ``score(omega, outputs, track_psd) -> float`` of the closed loop at one speed, lower
        is better: ``outputs`` ``(n_f, n_y)`` complex per m of track amplitude, ``track_psd``
        ``(n_f,)`` m^2/(rad/s). Default eq. (37), the sum of the RMS of outputs 0-2 over their
        passive (no force) RMS.

    Returns
    -------
    list of LqrWeightsResult
        One per speed, in order.
    """
    if len(responses) != len(track_psds):
        raise ValueError(f"responses and track_psds: expected one of each per speed, got "
                         f"{len(responses)} and {len(track_psds)}")
    if start_weights is not None and len(start_weights) != len(responses):
        raise ValueError(f"start_weights: expected one (q1, q2, q3) per speed, got "
                         f"{len(start_weights)} for {len(responses)} speeds")
    designs = _Designs(plant, form, input_weight)
    bounds = tuple(float(b) for b in bounds)
    if len(bounds) != 2 or not 0.0 < bounds[0] < bounds[1]:
        raise ValueError(f"bounds: expected (low, high) with 0 < low < high, got {bounds!r}")
    lo, hi = np.log10(bounds)
    points = np.empty((0, 3))
    if n_start:
        sample = qmc.Sobol(3, scramble=True, seed=seed).random(n_start)
        points = lo + sample * (hi - lo)
    results, previous = [], None
    for k, (response, psd) in enumerate(zip(responses, track_psds, strict=True)):
        psd = np.asarray(psd, float)
        passive = _rms(response, response.Y_track, psd)
        solved_before, count, refusal = designs.solved, [0], [None]

        def f(z, response=response, psd=psd, passive=passive, count=count, refusal=refusal):
            count[0] += 1
            gain = designs.gain(_to_weights(z, bounds))
            if isinstance(gain, ControlError):
                refusal[0] = str(gain)
                return np.inf
            outputs = response.closed_loop(gain)
            if score is not None:
                return float(score(response.omega, outputs, psd))
            return float(np.sum(_rms(response, outputs, psd) / passive))

        start, start_value, start_error = None, None, None
        candidates = list(points)
        if start_weights is not None:
            start = np.asarray(start_weights[k], float)
            z_start = np.log10(np.clip(start, *bounds))
            start_value = f(z_start)
            if not np.isfinite(start_value):
                start_error = refusal[0]
            candidates.append(z_start)
        if previous is not None:
            candidates.append(previous)
        z, value, _ = local_search(f, candidates, lo, hi, step, xatol, fatol, max_evaluations)
        if z is not None:
            previous = z
            weights, error = _to_weights(z, bounds), None
        else:
            weights, value, error = None, np.inf, refusal[0]
            log.info("no stabilising LQR design at speed %d: %s", k, error)
        results.append(LqrWeightsResult(weights, float(value), start, start_value, count[0],
                                        designs.solved - solved_before, error, start_error))
    return results
