"""Time-domain simulation of the vehicle on a track profile.

The wheelsets run over one profile ``r(s)``: wheelset w sees ``u_w(t) = r(s_0 + v t - (x_w -
x_1))``, the exact delay, by interpolation of the sampled profile (no Pade approximation).
The linear system is integrated exactly for inputs linear between samples (first-order hold):
with ``xi = x - B_rate u`` the track rate leaves the state equation,
``xi' = A xi + (B_track + A B_rate) u``, which is discretised by the matrix exponential and
run as one first-order recursion per eigenvalue (``scipy.signal.lfilter``), so a long run
costs no Python loop. A semi-active controller is nonlinear; it runs step by step with the
force held over each step (zero-order hold): at sample k the demand ``-K x_k`` is clipped to
the forces an adjustable damper c in ``damping_range`` plus an adjustable inerter b in
``inertance_range`` can give (coupling.semi_active). The loop needs only the few signals the
law reads (demand, relative velocity and acceleration). By superposition they are the track's
part, run by the recursion above, plus the forces' part, which over a block of samples is the
free response of the block's starting state plus a convolution with the Markov parameters
``R Phi^m G_f``: a step of the loop costs a few operations on these signals, no product with
the n x n transition matrix; the outputs follow from the forces by the recursion again.

Algebraic loop: the inerter part ``-b a_rel`` acts on a relative acceleration that the force
itself changes, ``a_rel = a_0 + g F`` at the same instant (``g = V B_control``, V the rows
giving ``v_rel``, so ``a_rel = V x'``). The force enters linearly, so the loop is solved
exactly at every sample (:func:`coupling.semi_active.solve_realisable_force`): no lag of one
step, and the applied force is a fixed point of ``realisable_force(demand, v_rel, a_rel(F))``
(tests/test_simulate.py checks this to rounding).
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.signal

from .checks import ControlError
from .semi_active import check_ranges, solve_realisable_force

__all__ = [
    "SemiActiveResponse",
    "TimeResponse",
    "simulate",
    "simulate_clipped",
    "simulate_semi_active",
    "wheelset_inputs",
]


@dataclass(frozen=True)
class TimeResponse:
    """Sampled outputs: ``t`` (n_t,) s, ``outputs`` (n_t, n_y), ``names`` of the outputs."""

    t: np.ndarray
    outputs: np.ndarray
    names: tuple


def wheelset_inputs(track_x, profile, speed, wheelset_x, dt):
    """Track profile and its rate under each wheelset, sampled in time.

    Parameters
    ----------
    track_x : (n_s,) float, m
        Increasing positions along the track of the profile samples.
    profile : (n_s,) float, m
    speed : float, m/s
    wheelset_x : (n_w,) float, m
        Wheelset positions along the body, front first.
    dt : float, s

    Returns
    -------
    t : (n_t,) float, s
        From the moment the last wheelset is on the profile until the first leaves it.
    u, u_rate : (n_t, n_w) float
        Profile (m) and its time rate (m/s) under each wheelset.
    """
    if speed <= 0.0:
        raise ValueError(f"speed must be > 0 m/s, got {speed}")
    if dt <= 0.0:
        raise ValueError(f"dt must be > 0 s, got {dt}")
    track_x = np.asarray(track_x, float)
    behind = np.asarray(wheelset_x, float) - wheelset_x[0]
    span = track_x[-1] - track_x[0] - behind.max()
    if span <= 0.0:
        raise ValueError("the track profile is shorter than the vehicle's wheelbase")
    t = np.arange(0.0, span / speed, dt)
    s = track_x[0] + behind.max() + speed * t[:, None] - behind[None, :]
    slope = np.gradient(profile, track_x)
    return t, np.interp(s, track_x, profile), speed * np.interp(s, track_x, slope)


def _first_order_hold(A, B, dt):
    """Phi, Gamma_0, Gamma_1: x_{k+1} = Phi x_k + Gamma_0 u_k + Gamma_1 u_{k+1} (exact, FOH)."""
    n, m = B.shape
    block = np.zeros((n + 2 * m, n + 2 * m))
    block[:n, :n] = A * dt
    block[:n, n : n + m] = B * dt
    block[n : n + m, n + m :] = np.eye(m)
    E = scipy.linalg.expm(block)
    Phi, Ga, Gb = E[:n, :n], E[:n, n : n + m], E[:n, n + m :]
    return Phi, Ga - Gb, Gb


_BLOCK = 8192  # samples per block of the modal recursion
_LOOP_BLOCK = 128  # samples per block of the semi-active loop's superposition


class _Recursion:
    """``x_{k+1} = Phi x_k + w_k`` from ``x_0 = 0``, one first-order filter per eigenvalue.

    Phi is real, so its complex eigenvalues come in conjugate pairs whose modal coordinates
    are conjugate: only the one with ``Im > 0`` is run, and counted twice in the real part.
    """

    def __init__(self, Phi):
        lam, V = np.linalg.eig(Phi)
        self.eigenvalues, self.V = lam, V
        self.kept = np.flatnonzero(lam.imag >= 0.0)
        self.weights = np.where(lam[self.kept].imag > 0.0, 2.0, 1.0)
        if np.count_nonzero(lam.imag > 0.0) != np.count_nonzero(lam.imag < 0.0):
            raise ValueError("the transition matrix's eigenvalues are not conjugate pairs")

    def outputs(self, Y, matrices, drives):
        """``Y x_k`` for every sample, with ``w_k = sum_i matrices[i] @ drives[i][k]``.

        Parameters
        ----------
        Y : (n_o, n) float
        matrices : sequence of (n, m_i) float
        drives : sequence of (n_t - 1, m_i) float

        Returns
        -------
        (n_t, n_o) float
        """
        lam = self.eigenvalues[self.kept]
        H = np.linalg.solve(self.V, np.hstack(matrices))[self.kept]  # modal inputs
        w = np.hstack(drives)
        YV = (Y @ self.V[:, self.kept]) * self.weights
        out = np.zeros((len(w) + 1, len(Y)))
        z_last = np.zeros(len(lam), complex)  # modal state at the last sample of a block
        # in blocks of samples: memory ~ n x block, not n x n_t, for tracks of any length
        for start in range(1, len(out), _BLOCK):
            stop = min(start + _BLOCK, len(out))
            modal = H @ w[start - 1:stop - 1].T  # (n, block): x_k from w_{k-1}
            z = np.empty_like(modal)
            for i, mu in enumerate(lam):
                z[i], _ = scipy.signal.lfilter([1.0], [1.0, -mu], modal[i], zi=[mu * z_last[i]])
            z_last = z[:, -1]
            out[start:stop] = np.real(YV @ z).T
        return out


def simulate(system, t, u, u_rate):
    """Outputs of a linear system driven by sampled track inputs (exact for linear-in-t input).

    Parameters
    ----------
    system : StateSpace
        Without free control inputs (open loop, or closed by ``with_state_feedback``).
    t : (n_t,) float, s, equally spaced
    u, u_rate : (n_t, n_w) float
        Track profile (m) and rate (m/s) under each wheelset.

    Returns
    -------
    TimeResponse
        Starting from rest (``xi = 0``).
    """
    dt = t[1] - t[0]
    B = system.B_track + system.A @ system.B_rate
    Phi, G0, G1 = _first_order_hold(system.A, B, dt)
    direct = system.D_track + system.C @ system.B_rate
    y = u @ direct.T + u_rate @ system.D_rate.T
    y += _Recursion(Phi).outputs(system.C, [G0, G1], [u[:-1], u[1:]])
    return TimeResponse(t=t, outputs=y, names=system.outputs)


def _held_force_loop(signals, Phi, R, Gf, law, n_law, scalar):
    """Forces of a sample-by-sample law on ``R xi_k``, each force held over its step.

    Parameters
    ----------
    signals : (n_t, n_s) float
        The signals ``R xi_k`` without the forces' part; returned with it (a new array).
    Phi : (n, n) float
        Transition matrix of one step.
    R : (n_s, n) float
        The signal rows of the state.
    Gf : (n, n_u) float
        State change per held newton: ``xi_{k+1} = Phi xi_k + Gf f_k + (track)``.
    law : callable
        Of the first ``n_law`` signals: ``scalar``: ``law(*signals_k) -> float``; else
        ``law(signals_k) -> (n_u,)``. The other signals are only carried along.
    n_law : int
    scalar : bool

    Returns
    -------
    signals : (n_t, n_s) float
    forces : (n_t, n_u) float
    """
    n_t, (n, n_u) = len(signals), Gf.shape
    block = min(_LOOP_BLOCK, n_t)
    RP = np.empty((block, *R.shape))  # R Phi^m
    RP[0] = R
    for m in range(1, block):
        RP[m] = RP[m - 1] @ Phi
    markov = RP @ Gf  # (block, n_s, n_u): R Phi^m Gf
    W = np.empty((block, n, n_u))  # Phi^(block - 1 - m) Gf: a block's forces to its end state
    W[-1] = Gf
    for m in range(block - 2, -1, -1):
        W[m] = Phi @ W[m + 1]
    W = W.transpose(1, 0, 2).reshape(n, block * n_u)
    Phi_block = np.linalg.matrix_power(Phi, block)
    signals = np.array(signals, float)
    forces = np.zeros((n_t, n_u))
    x = np.zeros(n)  # the forces' part of the state at the start of a block
    h = markov[:, :, 0]
    for k0 in range(0, n_t, block):
        n_b = min(block, n_t - k0)
        s, f = signals[k0:k0 + n_b], forces[k0:k0 + n_b]
        s += RP[:n_b] @ x
        if scalar:
            for i in range(n_b):
                fi = law(*s[i, :n_law].tolist())
                if fi != 0.0:
                    f[i, 0] = fi
                    s[i + 1:] += fi * h[:n_b - 1 - i]
        else:
            for i in range(n_b):
                f[i] = law(s[i, :n_law])
                s[i + 1:] += markov[:n_b - 1 - i] @ f[i]
        if n_b == block:
            x = Phi_block @ x + W @ f.ravel()
    return signals, forces


@dataclass(frozen=True)
class SemiActiveResponse:
    """A semi-active closed loop in the time domain.

    Attributes
    ----------
    response : TimeResponse
        The system outputs followed by the applied forces (``"control force i"``, N).
    demanded : (n_t, n_u) float, N
        The demand ``-gain x`` at each sample.
    relative_velocity : (n_t, n_u) float, m/s
    relative_acceleration : (n_t, n_u) float, m/s^2
        ``V x'`` with the applied force.
    acceleration_per_force : (n_u, n_u) float, 1/kg
        ``V B_control``: the relative acceleration per newton of each force.
    """

    response: TimeResponse
    demanded: np.ndarray
    relative_velocity: np.ndarray
    relative_acceleration: np.ndarray
    acceleration_per_force: np.ndarray

    @property
    def forces(self):
        """(n_t, n_u) float, N: the applied forces."""
        return self.response.outputs[:, -self.demanded.shape[1]:]


def _scalar_law(c_range, b_range, g):
    """The clipping law for one actuator on Python floats (the loop's hot path)."""
    (c_lo, c_hi), (b_lo, b_hi) = c_range, b_range
    den_lo, den_hi = 1.0 + b_lo * g, 1.0 + b_hi * g

    def law(demand, v, a0):
        d1, d2 = (0.0, 0.0) if v == 0.0 else (-c_lo * v, -c_hi * v)
        corners = ((d1 - b_lo * a0) / den_lo, (d1 - b_hi * a0) / den_hi,
                   (d2 - b_lo * a0) / den_lo, (d2 - b_hi * a0) / den_hi)
        return min(max(demand, min(corners)), max(corners))

    return law


def simulate_semi_active(system, gain, velocity_rows, t, u, u_rate,
                         damping_range=(0.0, np.inf), inertance_range=(0.0, 0.0)):
    r"""State feedback ``f = -gain x`` realised by an adjustable damper and inerter.

    At each sample the applied force is the demand clipped to
    :math:`\{-c\,v_{rel} - b\,a_{rel}: c \in [c_{lo}, c_{hi}], b \in [b_{lo}, b_{hi}]\}`
    (clipped-optimal law), with the algebraic loop through :math:`a_{rel}` solved exactly
    (module docstring), and held over the step. ``damping_range=(0, inf)`` without inertance
    is the clipped damper: the demand where ``f v_rel <= 0``, else 0.

    Parameters
    ----------
    system : StateSpace
        Open loop with control inputs (``B_control``, ``D_control``).
    gain : (n_u, n) float
    velocity_rows : (n_u, n) float
        Rows of the state giving each actuator's relative velocity (carbody attachment minus
        the other end), m/s per state unit.
    t : (n_t,) float, s, equally spaced
    u, u_rate : (n_t, n_w) float
        Track profile (m) and rate (m/s) under each wheelset.
    damping_range : (2,) float, N s/m
        Range of the adjustable damping, the same for every actuator; high may be ``inf``.
    inertance_range : (2,) float, kg
        Range of the adjustable inertance, finite; not ``(0, 0)`` only with one actuator.

    Returns
    -------
    SemiActiveResponse
        Starting from rest (``xi = 0``).
    """
    gain, V = np.atleast_2d(gain), np.atleast_2d(velocity_rows)
    n, n_u = system.n_states, system.B_control.shape[1]
    for name, M in (("gain", gain), ("velocity_rows", V)):
        if M.shape != (n_u, n):
            raise ControlError(f"{name}: expected shape {(n_u, n)} (n_u, n_states), "
                               f"got {M.shape}")
    c_range, b_range = check_ranges(damping_range, inertance_range)
    if b_range != (0.0, 0.0) and n_u != 1:
        raise ControlError(f"inertance_range needs a single actuator (the loop is solved per "
                           f"actuator), got {n_u}")
    dt = t[1] - t[0]
    B = np.hstack([system.B_track + system.A @ system.B_rate, system.B_control])
    Phi, G0, G1 = _first_order_hold(system.A, B, dt)
    n_w = u.shape[1]
    Gf = G0[:, n_w:] + G1[:, n_w:]  # force held constant over the step
    g = V @ system.B_control  # (n_u, n_u) relative acceleration per newton
    if n_u == 1 and any(1.0 + b * g[0, 0] <= 0.0 for b in b_range):
        raise ControlError(f"inertance_range {b_range} kg: 1 + b g <= 0 with g = {g[0, 0]:.4g} "
                           f"1/kg, the device's effective mass would not be positive")
    # per sample: [demand, v_rel, a_0] = R xi + r_k with x = xi + B_rate u_k, a_0 = V x' (f = 0)
    R = np.vstack([-gain, V, V @ system.A])
    r = u @ (R @ system.B_rate).T
    r[:, 2 * n_u:] += u @ (V @ system.B_track).T + u_rate @ (V @ system.B_rate).T
    RC = np.vstack([R, system.C])  # the law's signals, then the outputs' state part
    signals = _Recursion(Phi).outputs(RC, [G0[:, :n_w], G1[:, :n_w]], [u[:-1], u[1:]])
    signals[:, :3 * n_u] += r
    if n_u == 1:  # the law on Python floats
        law = _scalar_law(c_range, b_range, float(g[0, 0]))
    else:  # damper only: no loop, any number of actuators
        def law(o):
            return solve_realisable_force(o[:n_u], o[n_u:2 * n_u], o[2 * n_u:], 0.0,
                                          c_range, b_range)
    signals, forces = _held_force_loop(signals, Phi, RC, Gf, law, 3 * n_u, n_u == 1)
    signals, xi_outputs = signals[:, :3 * n_u], signals[:, 3 * n_u:]
    y = (
        xi_outputs
        + u @ (system.C @ system.B_rate + system.D_track).T
        + u_rate @ system.D_rate.T
        + forces @ system.D_control.T
    )
    names = system.outputs + tuple(f"control force {i + 1}" for i in range(n_u))
    return SemiActiveResponse(
        response=TimeResponse(t=t, outputs=np.hstack([y, forces]), names=names),
        demanded=signals[:, :n_u],
        relative_velocity=signals[:, n_u:2 * n_u],
        relative_acceleration=signals[:, 2 * n_u:] + forces @ g.T,
        acceleration_per_force=g,
    )


def simulate_clipped(system, gain, velocity_rows, t, u, u_rate, damping_range=(0.0, np.inf),
                     inertance_range=(0.0, 0.0)):
    """State feedback ``f = -gain x``, clipped to what a semi-active device can give.

    :func:`simulate_semi_active` returned as a tuple. With the default ranges (a damper with
    any c >= 0) the demanded force is kept where it dissipates power, ``f v_rel <= 0``, and
    set to zero where it would inject power (clipped optimal control), and to zero at
    ``v_rel = 0`` exactly (no damper force without motion).

    Parameters
    ----------
    system : StateSpace
        Open loop with control inputs (``B_control``, ``D_control``).
    gain : (n_u, n) float
    velocity_rows : (n_u, n) float
        Rows of the state giving each actuator's relative velocity.
    t : (n_t,) float, s
    u, u_rate : (n_t, n_w) float
    damping_range : (2,) float, N s/m
    inertance_range : (2,) float, kg

    Returns
    -------
    response : TimeResponse
        The system outputs followed by the applied forces.
    demanded : (n_t, n_u) float, N
        The unclipped forces.
    relative_velocity : (n_t, n_u) float, m/s
        Across each actuator.
    """
    result = simulate_semi_active(system, gain, velocity_rows, t, u, u_rate, damping_range,
                                  inertance_range)
    return result.response, result.demanded, result.relative_velocity
