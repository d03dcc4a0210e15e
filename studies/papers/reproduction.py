"""What every reproduction shares: coupled frequencies, controllability, realisability, tables.

Used by :mod:`studies.papers.wang2022` and :mod:`studies.papers.khadanga`.
"""


import numpy as np

from coupling.semi_active import power_injection_share
from coupling.simulate import simulate, simulate_clipped, wheelset_inputs
from coupling.state_space import (
    with_state_feedback,
)
from coupling.track_realisation import track_realisation

__all__ = ["coupled_frequencies_hz", "format_reproduction", "modal_controllability",
           "realisability"]


def coupled_frequencies_hz(matrices):
    """Undamped natural frequencies (Hz, ascending) of a passive vehicle, eig(M^-1 K)."""
    omega2 = np.linalg.eigvals(np.linalg.solve(matrices.M, matrices.K)).real
    return np.sort(np.sqrt(np.abs(omega2))) / (2 * np.pi)


def realisability(open_loop, gain, velocity_outputs, spectrum, wheelset_x, kmh, seed=0,
                  length=1000.0, dt=2e-3):
    """Can a semi-active device give the force of a feedback law? A time-domain check.

    On a random track (``length`` m, seed ``seed``) the linear closed loop gives the demanded
    forces and the relative velocities across the actuators; the share of time in which a
    force would inject power (``F v_rel > 0``) says how far from semi-active it is. The
    clipped variant (force zero whenever it would inject power) is simulated too.

    Parameters
    ----------
    open_loop : StateSpace
        With the actuators as control inputs; output 0 is the rated acceleration.
    gain : (n_u, n) float
        ``f = -gain x``.
    velocity_outputs : sequence of int
        Output rows giving each actuator's relative velocity (carbody side minus other end).
    spectrum : TrackSpectrum
    wheelset_x : (n_w,) float, m
    kmh : float, km/h

    Returns
    -------
    dict
        ``power_injection_share`` per actuator, and the RMS of output 0 with the linear and
        the clipped force (m/s^2).
    """
    x, profile = track_realisation(spectrum, length, 0.05, seed)
    t, u, u_rate = wheelset_inputs(x, profile, kmh / 3.6, wheelset_x, dt)
    n_u = gain.shape[0]
    linear = simulate(with_state_feedback(open_loop, gain), t, u, u_rate)
    rows = list(velocity_outputs)
    clipped, _, _ = simulate_clipped(open_loop, gain, open_loop.C[rows], t, u, u_rate)
    skip = t > 2.0  # let the start-up transient pass
    forces, v_rel = linear.outputs[skip, -n_u:], linear.outputs[skip][:, rows]
    return {
        "power_injection_share": [power_injection_share(forces[:, i], v_rel[:, i])
                                  for i in range(n_u)],
        "linear_rms_mps2": float(np.sqrt(np.mean(linear.outputs[skip, 0] ** 2))),
        "clipped_rms_mps2": float(np.sqrt(np.mean(clipped.outputs[skip, 0] ** 2))),
    }


def modal_controllability(A, B, tol=1e-8):
    """Popov-Belevitch-Hautus test on each mode: ``|w^H B| / (|w| |B|)`` for left eigenvectors.

    A mode whose measure is below ``tol`` cannot be moved by the actuators. For Wang et al. 2022's
    symmetric vehicle with the device at mid-body, the antisymmetric modes (pitch, second
    bending) and the bogie pitch modes are uncontrollable: their measures are 1e-18, ten
    orders below the controllable ones. (The staircase test of coupling.control needs a rank
    tolerance of 1e-10 of |A| to see the same split here; its default 10 n eps is too tight
    for this scaling.)

    Returns
    -------
    dict
        ``controllable`` (bool), ``uncontrollable_eigenvalues`` ([re, im] pairs, 1/s),
        ``stabilisable`` (bool: every uncontrollable mode is stable).
    """
    lam, W = np.linalg.eig(np.asarray(A).T)
    B = np.asarray(B)
    measure = np.linalg.norm(W.conj().T @ B, axis=1) / (
        np.linalg.norm(W, axis=0) * np.linalg.norm(B))
    bad = lam[measure < tol]
    return {
        "controllable": bool(len(bad) == 0),
        "stabilisable": bool(np.all(bad.real < 0)),
        "uncontrollable_eigenvalues": [[float(e.real), float(e.imag)] for e in bad],
    }


def _cells(values, digits=4):
    return " ".join("   n/a " if v is None else f"{v:7.{digits}f}" for v in values)


def format_reproduction(result):
    """Plain-text tables of a reproduction result, ours beside the paper's."""
    lines = [f"{result['study']}: convention {result['convention']}",
             "speeds (km/h)     " + " ".join(f"{s:7.0f}" for s in result["speeds_kmh"])]
    paper = result.get("paper", {})
    for quantity, label in (("rms_mps2", "RMS (m/s^2)"), ("sperling", "Sperling")):
        lines.append("")
        lines.append(label)
        for name, entry in result["devices"].items():
            lines.append(f"  {name:<6} ours   {_cells(entry[quantity])}")
            if name in paper.get(quantity, {}):
                lines.append(f"  {name:<6} paper  {_cells(paper[quantity][name])}")
    if "paper_over_ours" in result:  # khadanga, convention paper
        lines += ["", "printed / ours, passive: " + _cells(result["paper_over_ours"])
                  + "  (" + ", ".join(result["outputs"]) + ")"]
    return "\n".join(lines)
