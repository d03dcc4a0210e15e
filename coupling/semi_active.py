r"""Semi-active limits of a device force: power injection, clipping, realisable force.

:func:`power_injection_share` measures how often a demanded force (e.g. an LQR force
:math:`-K x`) would inject power, :func:`clip_semi_active` is the clipped-optimal semi-active
force, and :func:`realisable_force` clips the demand to what an adjustable damper plus an
adjustable inerter can produce at a given relative acceleration. In a simulation the inerter's
force changes the relative acceleration it acts on (an algebraic loop);
:func:`solve_realisable_force` solves that loop exactly, and :func:`reachable_force_interval`
is the interval both clip to.

Sign convention of every device force: ``force`` is the force the device applies to body 1
(the carbody) in +z, ``relative_velocity`` is :math:`v_1 - v_2` (carbody attachment minus the
other end), so a passive damper gives ``force = -c * relative_velocity``. Arrays are
``(n_samples,)``; mismatched shapes or no samples raise :class:`~coupling.checks.ControlError`.

Validation (tests/test_semi_active.py): a passive damper has share 0 and an anti-damper share
1; a sinusoidal force in quadrature with the velocity has share 1/2 within 2/n; the clipped
force keeps the dissipative samples exactly and never injects; realisable forces of a damper
in [1, 4] N s/m plus an inerter in [0, 2] kg equal hand-computed intervals; the loop solution
is a fixed point of :func:`realisable_force` at its own acceleration and equals it when the
acceleration does not depend on the force.
"""

import numpy as np

from .checks import ControlError

__all__ = [
    "check_ranges",
    "clip_semi_active",
    "gaussian_power_statistics",
    "power_injection_share",
    "reachable_force_interval",
    "realisable_force",
    "solve_realisable_force",
]


def _force_velocity(force, relative_velocity, name="relative_velocity"):
    F = np.asarray(force, dtype=float)
    v = np.asarray(relative_velocity, dtype=float)
    if F.shape != v.shape:
        raise ControlError(f"{name}: expected shape {F.shape} (as force), got {v.shape}")
    if F.size == 0:
        raise ControlError("force: no samples")
    return F, v


def power_injection_share(force, relative_velocity):
    r"""Share of samples in which the device would inject power, in [0, 1].

    Convention (module docstring): F acts on body 1 in +z, :math:`v_{rel} = v_1 - v_2`; the
    device delivers power :math:`F v_1 - F v_2 = F v_{rel}` to the bodies, so it *injects* when
    :math:`F v_{rel} > 0`. A passive damper :math:`F = -c v_{rel}` never does (share 0). Only a
    dissipative device (damper) needs share 0; an inerter stores energy, so the instantaneous
    power of a passive inerter changes sign.

    Parameters
    ----------
    force : (n_samples,) array_like, N
    relative_velocity : (n_samples,) array_like, m/s
    """
    F, v = _force_velocity(force, relative_velocity)
    return float(np.count_nonzero(F * v > 0.0)) / F.size


def gaussian_power_statistics(mean_power, force_rms, velocity_rms):
    r"""Injection share and mean absolute power of a Gaussian force and relative velocity.

    For zero-mean jointly Gaussian F and v with correlation
    :math:`\rho = E[F v] / (\sigma_F \sigma_v)`, Sheppard's formula gives the share of time
    with :math:`F v > 0`, :math:`1/2 + \arcsin(\rho)/\pi`, and
    :math:`E|F v| = (2 \sigma_F \sigma_v / \pi)(\sqrt{1 - \rho^2} + \rho \arcsin \rho)`
    (the mean of the absolute product of a bivariate normal pair). For a linear loop on a
    Gaussian track, from the PEM covariance (coupling.pseudo_excitation.output_covariance).

    Parameters
    ----------
    mean_power : float, W
        ``E[F v_rel]`` (convention of :func:`power_injection_share`: > 0 injects on average).
    force_rms : float, N
    velocity_rms : float, m/s

    Returns
    -------
    injection_share : float, in [0, 1]
    mean_absolute_power : float, W
    """
    for name, value in (("force_rms", force_rms), ("velocity_rms", velocity_rms)):
        if not (np.isfinite(value) and value > 0.0):
            raise ControlError(f"{name} must be > 0 and finite, got {value!r}")
    scale = float(force_rms) * float(velocity_rms)
    rho = float(mean_power) / scale
    if not abs(rho) <= 1.0 + 1e-9:  # Cauchy-Schwarz, up to rounding (also refuses nan)
        raise ControlError(f"mean_power {mean_power!r} W exceeds force_rms x velocity_rms = "
                           f"{scale!r} W: not a covariance of these RMS values")
    rho = float(np.clip(rho, -1.0, 1.0))
    asin = float(np.arcsin(rho))
    return 0.5 + asin / np.pi, 2.0 * scale / np.pi * (np.sqrt(1.0 - rho**2) + rho * asin)


def clip_semi_active(force, relative_velocity):
    """Clipped-optimal semi-active force: F where it dissipates (``F v_rel <= 0``), else 0.

    Same convention as :func:`power_injection_share`; for damping-coefficient limits use
    :func:`realisable_force`.
    """
    F, v = _force_velocity(force, relative_velocity)
    return np.where(F * v <= 0.0, F, 0.0)


def check_ranges(damping_range, inertance_range):
    """Validated ``(c_lo, c_hi), (b_lo, b_hi)`` floats; raises ControlError naming the range.

    ``damping_range``: ``c_lo <= c_hi``, ``c_lo`` finite, ``c_hi`` may be ``inf``;
    ``inertance_range``: ``b_lo <= b_hi``, both finite.
    """
    out = []
    for name, value, unit, upper_inf in (("damping_range", damping_range, "N s/m", True),
                                         ("inertance_range", inertance_range, "kg", False)):
        pair = np.asarray(value, dtype=float)
        ok = pair.shape == (2,) and not np.isnan(pair).any() and pair[0] <= pair[1]
        ok = ok and np.isfinite(pair[0]) and (upper_inf or np.isfinite(pair[1]))
        if not ok:
            high = "high may be inf" if upper_inf else "both finite"
            raise ControlError(f"{name} must be (low, high) in {unit} with low <= high, low "
                               f"finite, {high}; got {value!r}")
        out.append((float(pair[0]), float(pair[1])))
    return tuple(out)


def _corners(v, a, g, c_range, b_range):
    """Forces (-c v - b a) / (1 + b g) at the four corners of the (c, b) box, shape (..., 4)."""
    with np.errstate(invalid="ignore"):
        damp = [np.where(v == 0.0, 0.0, -c * v) for c in c_range]  # 0 * inf -> 0
    return np.stack([(d - b * a) / (1.0 + b * g) for d in damp for b in b_range], axis=-1)


def reachable_force_interval(relative_velocity, free_acceleration, acceleration_per_force=0.0,
                             damping_range=(0.0, np.inf), inertance_range=(0.0, 0.0)):
    r"""Interval of the forces an adjustable damper plus adjustable inerter can produce.

    The force on body 1 is :math:`F = -c\,v_{rel} - b\,a_{rel}` with
    :math:`c \in [c_{lo}, c_{hi}]`, :math:`b \in [b_{lo}, b_{hi}]` free at each instant, and
    the relative acceleration depends on the force itself,
    :math:`a_{rel} = a_0 + g F` (:math:`a_0` without the force, g > 0 the relative
    acceleration per newton). Solving for F,

    .. math:: F(c, b) = \frac{-c\,v_{rel} - b\,a_0}{1 + b g},

    affine in c and monotone in b (for :math:`1 + b g > 0`), so the reachable set, the image of
    the box, is the interval between the smallest and largest of the four corner values. With
    ``g = 0`` it is the interval of :func:`realisable_force`.

    Parameters
    ----------
    relative_velocity : (n_samples,) array_like, m/s
    free_acceleration : (n_samples,) array_like, m/s^2
        :math:`a_0`, the relative acceleration without the device force.
    acceleration_per_force : float or (n_samples,) array_like, 1/kg
        g; :math:`1 + b g > 0` is required at both ends of the inertance range.
    damping_range : (2,) float, N s/m
    inertance_range : (2,) float, kg

    Returns
    -------
    low, high : (n_samples,) float ndarray, N
    """
    F0 = np.zeros(np.shape(relative_velocity))
    _, v = _force_velocity(F0, relative_velocity)
    _, a = _force_velocity(F0, free_acceleration, "free_acceleration")
    c_range, b_range = check_ranges(damping_range, inertance_range)
    g = np.broadcast_to(np.asarray(acceleration_per_force, dtype=float), v.shape)
    if not np.all(np.isfinite(g)) or any(np.any(1.0 + b * g <= 0.0) for b in b_range):
        raise ControlError(
            f"acceleration_per_force (1/kg) must be finite with 1 + b g > 0 for every b in "
            f"inertance_range {b_range} (a positive effective mass); got "
            f"{float(np.min(g))!r} .. {float(np.max(g))!r}")
    F = _corners(v, a, g, c_range, b_range)
    return F.min(axis=-1), F.max(axis=-1)


def solve_realisable_force(force, relative_velocity, free_acceleration, acceleration_per_force,
                           damping_range=(0.0, np.inf), inertance_range=(0.0, 0.0)):
    r"""Realisable force with the inerter's algebraic loop solved exactly.

    The demand is clipped to :func:`reachable_force_interval`. The result F is consistent:
    with :math:`a_{rel} = a_0 + g F` it equals :func:`realisable_force` of the demand at
    :math:`a_{rel}` (the upper end :math:`h(F) = \max_b(-b\,a_{rel}(F)) - c\,v - F` decreases
    strictly in F when :math:`1 + b g > 0`, so the loop has exactly this one solution).

    Parameters
    ----------
    force : (n_samples,) array_like, N
        Demanded force.
    relative_velocity : (n_samples,) array_like, m/s
    free_acceleration : (n_samples,) array_like, m/s^2
    acceleration_per_force : float or (n_samples,) array_like, 1/kg
    damping_range : (2,) float, N s/m
    inertance_range : (2,) float, kg

    Returns
    -------
    (n_samples,) float ndarray, N
    """
    F, _ = _force_velocity(force, relative_velocity)
    low, high = reachable_force_interval(relative_velocity, free_acceleration,
                                         acceleration_per_force, damping_range, inertance_range)
    return np.clip(F, low, high)


def realisable_force(force, relative_velocity, relative_acceleration=None,
                     damping_range=(0.0, np.inf), inertance_range=(0.0, 0.0)):
    r"""Nearest force an adjustable damper plus adjustable inerter can produce.

    The device force on body 1 is :math:`F = -c\,v_{rel} - b\,a_{rel}` with
    :math:`c \in [c_{lo}, c_{hi}]`, :math:`b \in [b_{lo}, b_{hi}]` chosen freely each
    instant, at a *given* relative acceleration (for the loop in which the force moves the
    acceleration, :func:`solve_realisable_force`). The reachable forces form an interval; the
    demand is clipped to it. For Wang et al. 2022's device (base 8000 N s/m and 2080 kg in the
    passive model, F the adjustable part) pass the ranges of the *adjustable* parts, e.g.
    ``damping_range=(-8000, c_max - 8000)``.

    Parameters
    ----------
    force : (n_samples,) array_like, N
        Demanded force (e.g. :math:`-K x`).
    relative_velocity : (n_samples,) array_like, m/s
    relative_acceleration : (n_samples,) array_like, m/s^2, optional
        Required when ``inertance_range`` is not ``(0, 0)``.
    damping_range : (2,) float, N s/m
        Low finite, high may be ``inf``.
    inertance_range : (2,) float, kg
        Finite.

    Returns
    -------
    (n_samples,) float ndarray, N
    """
    F, _ = _force_velocity(force, relative_velocity)
    _, b_range = check_ranges(damping_range, inertance_range)
    if relative_acceleration is None and b_range != (0.0, 0.0):
        raise ControlError("relative_acceleration is required with an inertance_range")
    a = np.zeros_like(F) if relative_acceleration is None else relative_acceleration
    return solve_realisable_force(F, relative_velocity, a, 0.0, damping_range, inertance_range)
