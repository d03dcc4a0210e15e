r"""Pseudo-excitation method (PEM): output spectra of a linear vehicle on a random track.

The wheelsets see one track profile, delayed: ``u_w(t) = r(t - tau_w)``. For a one-sided
track PSD ``S_rr(omega)`` the pseudo excitation ``u = e^{-j omega tau} sqrt(S_rr) e^{j omega t}``
gives the response ``y = H(omega) e^{-j omega tau} sqrt(S_rr)``, and the output PSD is
``S_yy = |y|^2``, the same as ``H S_uu H^*`` with the rank-one input cross-spectrum
``S_uu = d d^* S_rr`` (Lin's method; tested against it). Everything is vectorised over
frequency: the state matrix is diagonalised once, ``A = V diag(lambda) V^-1``, so
``(j omega I - A)^-1 = V diag(1 / (j omega - lambda)) V^-1`` costs O(n) per frequency line;
a system whose eigenvectors are too ill-conditioned is solved line by line in one batched
``numpy.linalg.solve`` instead. :func:`modal_form` keeps the diagonalisation, so a ride at
many speeds (other delays and track spectra, the same system) pays for it once.
"""

from dataclasses import dataclass

import numpy as np

from .spectral import line_widths

__all__ = [
    "FeedbackResponse",
    "ModalForm",
    "feedback_response",
    "frequency_response",
    "modal_form",
    "output_covariance",
    "pseudo_excitation_psd",
    "transmissibility",
]

_MAX_EIGENVECTOR_CONDITION = 1e8


def _check_omega(omega):
    omega = np.atleast_1d(np.asarray(omega, float))
    if omega.ndim != 1 or len(omega) == 0:
        raise ValueError("omega: expected a non-empty 1-D array of frequencies in rad/s")
    if not np.all(np.isfinite(omega)) or np.any(omega < 0.0):
        raise ValueError("omega: frequencies must be finite and >= 0 rad/s")
    return omega


@dataclass(frozen=True)
class ModalForm:
    """A system's state matrix diagonalised once, for responses at any frequencies and delays.

    Attributes
    ----------
    system : StateSpace
    eigenvalues : (n,) complex or None
        ``lambda`` of ``A = V diag(lambda) V^-1``; None when the eigenvectors are too
        ill-conditioned and every frequency line is solved directly.
    track_input, rate_input : (n, n_w) complex or None
        ``V^-1 B_track`` and ``V^-1 B_rate``.
    output : (n_y, n) complex or None
        ``C V``.
    """

    system: object
    eigenvalues: np.ndarray = None
    track_input: np.ndarray = None
    rate_input: np.ndarray = None
    output: np.ndarray = None


def modal_form(system, method="auto"):
    """Diagonalise a system for :func:`frequency_response` at many frequencies or delays.

    Parameters
    ----------
    system : StateSpace
    method : {"auto", "eig", "solve"}
        ``eig``: always diagonalise; ``solve``: never; ``auto``: diagonalise unless the
        eigenvector matrix's condition number (2-norm) exceeds 1e8.

    Returns
    -------
    ModalForm
    """
    if method not in ("auto", "eig", "solve"):
        raise ValueError(f"method must be 'auto', 'eig' or 'solve', got {method!r}")
    if method == "solve":
        return ModalForm(system)
    lam, V = np.linalg.eig(system.A)
    if method == "auto" and not np.linalg.cond(V) < _MAX_EIGENVECTOR_CONDITION:
        return ModalForm(system)
    inputs = np.linalg.solve(V, np.hstack([system.B_track, system.B_rate]))
    n_w = system.B_track.shape[1]
    return ModalForm(system, lam, inputs[:, :n_w], inputs[:, n_w:], system.C @ V)


def frequency_response(system, omega, delays, method="auto"):
    """Complex response of every output to a unit harmonic track profile at the first wheelset.

    Parameters
    ----------
    system : StateSpace or ModalForm
        Open or closed loop, without free control inputs; a :class:`ModalForm` reuses its
        diagonalisation (``method`` is then ignored).
    omega : (n_f,) float, rad/s
    delays : (n_w,) float, s
        Delay of each wheelset behind the first (``delays[0] = 0``).
    method : {"auto", "eig", "solve"}
        As :func:`modal_form`.

    Returns
    -------
    (n_f, n_y) complex
        Output per m of track profile amplitude.
    """
    form = system if isinstance(system, ModalForm) else None
    system = system.system if form is not None else system
    omega = _check_omega(omega)
    delays = np.asarray(delays, float)
    if delays.shape != (system.B_track.shape[1],):
        raise ValueError(
            f"delays: expected {system.B_track.shape[1]} values (one per wheelset), "
            f"got shape {delays.shape}"
        )
    if form is None:
        form = modal_form(system, method)
    s = 1j * omega
    d = np.exp(-s[:, None] * delays[None, :])  # (n_f, n_w) wheelset phases
    direct = d @ system.D_track.T + s[:, None] * (d @ system.D_rate.T)
    if form.eigenvalues is not None:
        modal = np.hstack([d, s[:, None] * d]) @ np.vstack([form.track_input.T,
                                                            form.rate_input.T])
        modal /= s[:, None] - form.eigenvalues  # (n_f, n) modal coordinates
        return modal @ form.output.T + direct
    drive = d @ system.B_track.T + s[:, None] * (d @ system.B_rate.T)  # (n_f, n)
    n = system.n_states
    resolvent = s[:, None, None] * np.eye(n) - system.A
    x = np.linalg.solve(resolvent, drive[:, :, None])[:, :, 0]
    return x @ system.C.T + direct


def pseudo_excitation_psd(system, omega, track_psd, delays, method="auto"):
    """One-sided PSD of every output of a vehicle on a random track.

    Parameters
    ----------
    system : StateSpace or ModalForm
    omega : (n_f,) float, rad/s
    track_psd : (n_f,) float
        One-sided temporal track PSD at omega, m^2/(rad/s).
    delays : (n_w,) float, s

    Returns
    -------
    (n_f, n_y) float
        Output PSDs in (output unit)^2/(rad/s).
    """
    track_psd = _check_track_psd(omega, track_psd)
    H = frequency_response(system, omega, delays, method)
    return np.abs(H) ** 2 * track_psd[:, None]


def _check_track_psd(omega, track_psd):
    track_psd = np.asarray(track_psd, float)
    if track_psd.shape != np.shape(np.atleast_1d(omega)):
        raise ValueError(
            f"track_psd: expected one value per frequency, got shape {track_psd.shape}"
        )
    if np.any(track_psd < 0.0):
        raise ValueError("track_psd: a power spectral density cannot be negative")
    return track_psd


def output_covariance(system, omega, track_psd, delays, rows=None, method="auto"):
    r"""Covariance :math:`E[y_i y_j]` of outputs on a random track, within the band of omega.

    .. math:: E[y_i y_j] = \sum_k \Delta\omega_k\,\mathrm{Re}(H_i H_j^*)(\omega_k)\,S(\omega_k)

    the one-sided cross-spectral density integrated by the line widths of
    :func:`coupling.spectral.line_widths` (its diagonal is the mean square of
    :func:`pseudo_excitation_psd`). E.g. the mean power of an actuator, ``E[F v_rel]``.

    Parameters
    ----------
    system : StateSpace or ModalForm
    omega : (n_f,) float, rad/s
    track_psd : (n_f,) float, m^2/(rad/s), one-sided
    delays : (n_w,) float, s
    rows : sequence of int, optional
        Outputs to include; default all.

    Returns
    -------
    (m, m) float
        In (output unit i) x (output unit j).
    """
    track_psd = _check_track_psd(omega, track_psd)
    H = frequency_response(system, omega, delays, method)
    if rows is not None:
        H = H[:, list(rows)]
    weighted = H * (line_widths(omega) * track_psd)[:, None]
    return np.real(weighted.T @ H.conj())


def transmissibility(system, omega, delays, output=0):
    """|output| per unit profile amplitude, all wheelsets moving with their delays.

    Every wheelset sees the same amplitude (only the phase lags), so this is Wang et al. 2022's
    Fig. 8 ratio of the mid-body displacement to the first wheelset's profile. Returns
    (n_f,) float; ``system`` may be a :class:`ModalForm`.
    """
    return np.abs(frequency_response(system, omega, delays)[:, output])


@dataclass(frozen=True)
class FeedbackResponse:
    r"""Open-loop responses from which any state-feedback closed loop follows cheaply.

    With ``f = -K x`` and the open-loop state responses to the track, ``x_0``, and to the
    actuator forces, ``P`` (both per unit track amplitude at each frequency),

    .. math:: f = -(I + K P)^{-1} K x_0,\qquad y = y_0 + Y_f f,

    which is the closed-loop response of :func:`frequency_response` on
    ``with_state_feedback(system, K)`` without a new eigen solve: a gain search (particle
    swarm) then costs two small products per frequency line.

    Attributes
    ----------
    omega : (n_f,) float, rad/s
    X_track : (n_f, n) complex
        Open-loop states per m of track.
    X_force : (n_f, n, n_u) complex
        Open-loop states per N of each actuator.
    Y_track : (n_f, n_y) complex
    Y_force : (n_f, n_y, n_u) complex
    """

    omega: np.ndarray
    X_track: np.ndarray
    X_force: np.ndarray
    Y_track: np.ndarray
    Y_force: np.ndarray

    def closed_loop(self, gain):
        """(n_f, n_y + n_u) complex outputs, then forces, of the loop ``f = -gain x``."""
        gain = np.atleast_2d(gain)
        Kx = self.X_track @ gain.T  # (n_f, n_u)
        KP = np.matmul(gain, self.X_force)  # (n_f, n_u, n_u)
        if gain.shape[0] == 1:
            f = -Kx / (1.0 + KP[:, 0])
        else:
            f = -np.linalg.solve(np.eye(gain.shape[0]) + KP, Kx[:, :, None])[:, :, 0]
        y = self.Y_track + np.matmul(self.Y_force, f[:, :, None])[:, :, 0]
        return np.hstack([y, f])


def feedback_response(system, omega, delays):
    """Precompute the open-loop responses of a system with actuators (see FeedbackResponse).

    Parameters
    ----------
    system : StateSpace
        Open loop with ``B_control`` and ``D_control``.
    omega : (n_f,) float, rad/s
    delays : (n_w,) float, s

    Returns
    -------
    FeedbackResponse
    """
    omega = _check_omega(omega)
    s = 1j * omega
    d = np.exp(-s[:, None] * np.asarray(delays, float)[None, :])
    drive = d @ system.B_track.T + s[:, None] * (d @ system.B_rate.T)
    n = system.n_states
    resolvent = s[:, None, None] * np.eye(n) - system.A
    rhs = np.concatenate([drive[:, :, None],
                          np.broadcast_to(system.B_control, (len(s),) + system.B_control.shape)],
                         axis=2)
    X = np.linalg.solve(resolvent, rhs)
    X_track, X_force = X[:, :, 0], X[:, :, 1:]
    direct = d @ system.D_track.T + s[:, None] * (d @ system.D_rate.T)
    return FeedbackResponse(
        omega=omega,
        X_track=X_track,
        X_force=X_force,
        Y_track=X_track @ system.C.T + direct,
        Y_force=np.einsum("yn,fnu->fyu", system.C, X_force) + system.D_control[None],
    )
