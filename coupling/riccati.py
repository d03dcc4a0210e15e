r"""Continuous algebraic Riccati equation (CARE): the solver behind ``lqr`` and ``kalman_gain``.

:func:`care` returns the stabilising solution S of

.. math:: A^T S + S A - (S B + N) R^{-1} (B^T S + N^T) + Q = 0,\quad K = R^{-1} (B^T S + N^T),

with K and the eigenvalues of :math:`A - B K`. Method: ordered real Schur form of the
Hamiltonian, balanced by a symplectic diagonal similarity (Laub 1979; Benner 1999); if the
relative residual (:func:`_residual`) exceeds 1e-11, one Newton-Kleinman step
(:func:`_newton_step`) and, if the residual is then still above the accepted ``RESIDUAL_RTOL``,
scipy's extended-pencil (QZ) solver.
:func:`coupling.control.lqr` calls it directly and :func:`coupling.control.kalman_gain` on the
dual data :math:`(A^T, C^T, G W G^T, V, G H)`; the ``names`` dict they pass words every error
for their own problem.

Checks, each a :class:`ControlError` that says why: R symmetric positive definite with
``cond(R) <= R_MAX_COND``; :math:`Q - N R^{-1} N^T` positive semidefinite to ``WEIGHT_RTOL``; no
zero-cost equilibrium (invariant zero at s = 0, :func:`_zero_at_origin`); no Hamiltonian
eigenvalue on the imaginary axis to rounding (count of stable ones, then :func:`_axis_test`);
relative residual at most ``RESIDUAL_RTOL``; estimated relative rounding error of K at most
``GAIN_RTOL``; closed loop Hurwitz. :func:`_no_solution` names unstabilisable modes if any.

:func:`riccati_residual` is the relative residual the solver accepts, public so that a caller
can report it. :class:`ControlError` and :func:`check_shape` come from :mod:`coupling.checks`,
the bottom of every control module's imports (re-exported by the :mod:`coupling.control` facade).

Validation (tests/test_control.py): scalar, double-integrator and Kalman closed forms to 1e-12
(observed 2e-15), agreement with scipy's QZ solver, Riccati residual < 1e-8 on seeded 20-state
systems, an ill-conditioned single-input case refined to that contract. One solve for 18-20
states takes 0.8-0.9 ms (Wang et al. 2022 model).
"""

import numpy as np
import scipy.linalg as sl

from .checks import ControlError, check_plant, check_shape
from .controllability import uncontrollable_eigenvalues

__all__ = ["care", "riccati_residual"]

_EPS = np.finfo(float).eps
RESIDUAL_RTOL = 1e-8  # relative Riccati residual above which a solution is rejected
R_MAX_COND = 1e12  # cond(R) above which R is numerically singular (K = R^-1 ... loses > 12 digits)
GAIN_RTOL = 1e-8  # largest accepted estimate of the relative rounding error of K (~ sqrt(eps))
WEIGHT_RTOL = 1e-10  # Q - N R^-1 N^T may be negative by this much (relative): rounding only
AXIS_MARGIN = 100.0 * np.sqrt(_EPS)  # x ||H||: rounding splits an axis pair by ~ sqrt(eps)||H||
SINGULAR_RTOL = 1e3 * _EPS  # x dim ||H||: H - i w I singular to rounding (see _axis_test)
ZERO_RTOL = 1e3 * _EPS  # x (n + m): zero-cost equilibrium, rounding only (see _zero_at_origin)


def _symmetric_pd(R, name):
    if np.linalg.norm(R - R.T) > 1e-10 * np.linalg.norm(R):  # loose: R may come from products
        raise ControlError(f"{name} must be symmetric")
    w = np.linalg.eigvalsh(0.5 * (R + R.T))
    if w[0] <= 0.0:
        raise ControlError(f"{name} must be positive definite, smallest eigenvalue {w[0]:.3g}")
    if w[-1] > R_MAX_COND * w[0]:
        raise ControlError(f"{name} is numerically singular: cond({name}) = "
                           f"{w[-1] / w[0]:.3g} > {R_MAX_COND:.0e}")
    return w[0]


def care(A, B, Q, R, N, names, gain_rtol=GAIN_RTOL):
    """Stabilising CARE solution, gain and closed-loop eigenvalues, with all checks."""
    n, m = B.shape
    r_min = _symmetric_pd(R, names["R"])
    RiNt = np.linalg.solve(R, N.T)
    At, G, Qt = A - B @ RiNt, B @ np.linalg.solve(R, B.T), Q - N @ RiNt
    G, Qt = 0.5 * (G + G.T), 0.5 * (Qt + Qt.T)
    w = np.linalg.eigvalsh(Qt)
    if w[0] < -WEIGHT_RTOL * (np.linalg.norm(Q) + np.linalg.norm(N @ RiNt)):
        raise ControlError(f"{names['weight']} must be positive semidefinite, smallest "
                           f"eigenvalue {w[0]:.3g}")
    _zero_at_origin(A, B, Q, R, N, names)
    # Hamiltonian, balanced by a symplectic diagonal similarity diag(d, 1/d) (Benner 1999)
    H = np.block([[At, -G], [-Qt, -At.T]])
    Habs = np.abs(H)
    np.fill_diagonal(Habs, 0.0)
    s = sl.matrix_balance(Habs, permute=False, separate=True)[1][0]
    d = 2.0 ** np.round(0.5 * np.log2(s[:n] / s[n:]))
    T, U, k = sl.schur(_scaled(H, d), sort="lhp")
    if k != n:  # the spectrum is symmetric about the axis: k != n means eigenvalues on it
        _no_solution(A, B, f"the Hamiltonian has {k} eigenvalues with Re < 0, need {n}", names)
    if np.min(np.abs(np.diag(T))) <= AXIS_MARGIN * np.linalg.norm(T):  # diag(T) = Re(lambda)
        _axis_test(A, B, H, At, G, Qt, names)
    U11, U21 = U[:n, :n], U[n:, :n]
    S, residual = None, np.inf
    if np.linalg.cond(U11) < 1.0 / np.sqrt(_EPS):
        Sb = np.linalg.solve(U11.T, U21.T).T
        S = 0.5 * (Sb + Sb.T) / (d[:, None] * d[None, :])
        residual = _residual(A, B, Q, N, S, R)
    if residual > 1e-3 * RESIDUAL_RTOL:  # rare (ill-conditioned): refine, then try QZ
        S, residual = min([(S, residual), _newton_step(A, B, Q, R, N, S)], key=lambda c: c[1])
    if residual > RESIDUAL_RTOL:  # a rescue: QZ rarely improves an accepted Newton step
        try:
            S2 = sl.solve_continuous_are(A, B, Q, R, s=N)
        except (np.linalg.LinAlgError, ValueError) as err:
            if residual > RESIDUAL_RTOL:
                _no_solution(A, B, f"scipy: {err}", names)
        else:
            candidates = [(S, residual), (S2, _residual(A, B, Q, N, S2, R))]
            S, residual = min(candidates + [_newton_step(A, B, Q, R, N, S2)], key=lambda c: c[1])
    if residual > RESIDUAL_RTOL:
        raise ControlError(f"Riccati residual {residual:.2e} (relative) > {RESIDUAL_RTOL:.0e}: the "
                           f"solution is not accurate (ill-conditioned weights or plant)")
    K = np.linalg.solve(R, B.T @ S + N.T)
    size = np.linalg.norm(B) * np.linalg.norm(S) + np.linalg.norm(N)
    gain_err = _EPS * size / (r_min * max(np.linalg.norm(K), np.finfo(float).tiny))
    if gain_err > gain_rtol:
        raise ControlError(
            f"{names['R']} = {r_min:.3g} (smallest eigenvalue) is numerically singular relative "
            f"to {names['BS']} ({names['size']} = {size:.3g}): the gain {names['gain']} of norm "
            f"{np.linalg.norm(K):.3g} carries an estimated relative rounding error "
            f"{gain_err:.1e} > {gain_rtol:.0e}")
    E = np.linalg.eigvals(A - B @ K)
    if E.real.max() >= 0.0:
        _no_solution(A, B, f"closed-loop eigenvalue {E[np.argmax(E.real)]:.3g}", names)
    return K, S, E


def _zero_at_origin(A, B, Q, R, N, names):
    r"""Reject an invariant zero at s = 0 of the weighted system (an exact test, no eigenvalues).

    If an equilibrium :math:`A x + B u = 0` costs nothing, :math:`x^T Q x + 2 x^T N u + u^T R u
    = 0`, the Hamiltonian is singular and no stabilising solution exists. Rounding (the
    cancellation in :math:`Q - N R^{-1} N^T`) can hide that from any eigenvalue test by lifting
    the double eigenvalue 0 by up to :math:`\epsilon^{1/4}`, hence this test on the data.
    """
    n, m = B.shape
    Z = np.linalg.qr(np.hstack([A, B]).T, mode="complete")[0][:, n:]  # null space of [A, B]
    Zx, Zu = Z[:n], Z[n:]
    Tq, Tn, Tr = Zx.T @ Q @ Zx, Zx.T @ N @ Zu, Zu.T @ R @ Zu
    scale = np.linalg.norm(Tq) + 2.0 * np.linalg.norm(Tn) + np.linalg.norm(Tr)
    cost = np.linalg.eigvalsh(Tq + Tn + Tn.T + Tr)[0]
    if cost <= ZERO_RTOL * (n + m) * scale:
        raise ControlError(
            f"no stabilising Riccati solution: the weighted system has an invariant zero at "
            f"s = 0, an equilibrium {names['equilibrium']} whose cost is zero to rounding "
            f"({cost / max(scale, np.finfo(float).tiny):.1e} of its terms){names['hint']}")


def _scaled(H, d):
    t = np.concatenate([d, 1.0 / d])
    return H * (t[None, :] / t[:, None])


def _osborne_scaling(At, G, Qt, sweeps=10):
    """Scaling d minimising ||diag(d, 1/d)^-1 H diag(d, 1/d)||_F (damped coordinate updates).

    Unlike gebal it also shrinks one-sided couplings (a weighted uncontrollable mode), clamped
    to 2^(+-50).
    """
    a2, g2, q2 = At**2, G**2, Qt**2
    np.fill_diagonal(a2, 0.0)
    gd, qd = np.diag(g2).copy(), np.diag(q2).copy()
    np.fill_diagonal(g2, 0.0)
    np.fill_diagonal(q2, 0.0)
    lx = np.zeros(len(a2))  # log2 of d^2
    for _ in range(sweeps):
        x = np.exp2(lx)
        grow = 2.0 * (a2.T @ (1.0 / x)) + 2.0 * (q2 @ x) + qd * x  # coefficient of d_i^2
        shrink = 2.0 * (a2 @ x) + 2.0 * (g2 @ (1.0 / x)) + gd / x  # coefficient of d_i^-2
        with np.errstate(divide="ignore"):
            target = 0.5 * (np.log2(shrink) - np.log2(grow))
        target = np.where(np.isfinite(target), target,
                          np.where(shrink > 0, lx + 20, np.where(grow > 0, lx - 20, lx)))
        lx = np.clip(0.5 * (lx + target), -100.0, 100.0)
    return np.exp2(np.round(0.5 * lx))


def _axis_test(A, B, H, At, G, Qt, names):
    """Reject if the Hamiltonian is singular to rounding at an eigenvalue near the axis.

    An eigenvalue pair that coalesces on the imaginary axis (an invariant zero there) is split
    by rounding by about sqrt(eps) ||H||, so a small |Re| alone proves nothing; but H - i w I
    is then singular to working precision: sigma_min / ||H|| ~ eps, against sigma_min ~ |Re|
    for a genuine eigenvalue. Tested after the stronger balancing of :func:`_osborne_scaling`.
    """
    Hb = _scaled(H, _osborne_scaling(At, G, Qt))
    h_norm = np.linalg.norm(Hb)
    lam = np.linalg.eigvals(Hb)
    eye = np.eye(len(Hb))
    for w in np.unique(np.round(np.abs(lam[np.abs(lam.real) <= AXIS_MARGIN * h_norm].imag), 12)):
        smin = np.linalg.svd(Hb - 1j * w * eye, compute_uv=False)[-1]
        if smin <= SINGULAR_RTOL * len(Hb) * h_norm:
            _no_solution(A, B, f"the Hamiltonian is singular to rounding at s = {w:.3g}j "
                         f"(sigma_min / ||H|| = {smin / h_norm:.1e})", names)


def _newton_step(A, B, Q, R, N, S):
    """One Newton-Kleinman step from S (a Lyapunov equation); returns (S_new, residual)."""
    if S is None:
        return None, np.inf
    K = np.linalg.solve(R, B.T @ S + N.T)
    try:
        S1 = sl.solve_continuous_lyapunov((A - B @ K).T, -(Q - N @ K - K.T @ N.T + K.T @ R @ K))
    except (np.linalg.LinAlgError, ValueError):
        return None, np.inf
    S1 = 0.5 * (S1 + S1.T)
    return S1, _residual(A, B, Q, N, S1, R)


def riccati_residual(A, B, Q, R, N, S):
    r"""Relative residual of the LQR Riccati equation at S (what :func:`care` accepts to 1e-8).

    .. math:: \frac{\|A^T S + S A - (S B + N) R^{-1} (B^T S + N^T) + Q\|_F}
              {2 \|S A\|_F + \|(S B + N) R^{-1} (B^T S + N^T)\|_F + \|Q\|_F}

    Parameters
    ----------
    A : (n, n) array_like, 1/s
    B : (n, m) array_like
    Q : (n, n) array_like
    R : (m, m) array_like
    N : (n, m) array_like
    S : (n, n) array_like

    Returns
    -------
    float
    """
    A, B = check_plant(A, B)
    n, m = B.shape
    return _residual(A, B, check_shape(Q, (n, n), "Q"), check_shape(N, (n, m), "N"),
                     check_shape(S, (n, n), "S"), check_shape(R, (m, m), "R"))


def _residual(A, B, Q, N, S, R):
    SA = S @ A
    SBN = S @ B + N
    quad = SBN @ np.linalg.solve(R, SBN.T)
    res = SA + SA.T - quad + Q
    scale = 2.0 * np.linalg.norm(SA) + np.linalg.norm(quad) + np.linalg.norm(Q)
    return np.linalg.norm(res) / max(scale, np.finfo(float).tiny)


def _no_solution(A, B, reason, names):
    """Raise the no-stabilising-solution error, naming unstabilisable modes if any."""
    bad = [lam for lam in uncontrollable_eigenvalues(A, B) if lam.real >= 0.0]
    why = (f"{names['pair']}: eigenvalues {np.round(bad, 6)}" if bad else
           "the weighted system has an invariant zero on the imaginary axis (to rounding): a "
           f"motion on the axis that {names['weight']} does not see")
    raise ControlError(f"no stabilising Riccati solution: {reason}; {why}")
