"""LQR, Kalman filter and LQG against closed forms.

Controllability is tested in tests/test_controllability.py, semi-active limits in
tests/test_semi_active.py.

Tolerances: on the well-conditioned closed-form cases (CARE condition number O(1)) the
solution is accurate to a few ulps (observed at most 1.6e-15 relative); 1e-12 leaves a factor of
several hundred. Random systems are seeded; independent references are scipy's QZ-based
``solve_continuous_are`` and Lyapunov equations.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.linalg import solve_continuous_are, solve_continuous_lyapunov

from coupling.checks import ControlError, check_shape
from coupling.control import closed_loop, kalman_gain, lqe, lqg, lqr, output_weights
from coupling.control import riccati_residual as control_riccati_residual

RTOL_CLOSED_FORM = 1e-12  # see module docstring


def random_system(n, m, seed, p=None):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n)) / np.sqrt(n)
    B = rng.standard_normal((n, m))
    return rng, A, B


def random_weights(rng, n, m):
    """Q, R, N from a random positive definite joint weight [[Q, N], [N^T, R]]."""
    M = rng.standard_normal((n + m, n + m))
    W = M.T @ M + 0.1 * np.eye(n + m)
    return W[:n, :n], W[n:, n:], W[:n, n:]


def riccati_residual(A, B, Q, R, N, S):
    SBN = S @ B + N
    res = A.T @ S + S @ A - SBN @ np.linalg.solve(R, SBN.T) + Q
    return np.linalg.norm(res) / (2 * np.linalg.norm(S @ A) + np.linalg.norm(Q)
                                  + np.linalg.norm(SBN @ np.linalg.solve(R, SBN.T)))


def test_check_shape_names_matrix_and_both_shapes():
    with pytest.raises(ControlError, match=r"^B: expected shape \(8, 1\), got \(8, 2\)$"):
        check_shape(np.zeros((8, 2)), (8, 1), "B")
    with pytest.raises(ControlError, match=r"A: expected shape \(any, any\), got \(3,\)"):
        check_shape(np.zeros(3), (None, None), "A")
    with pytest.raises(ControlError, match="Q: contains inf or nan"):
        check_shape([[np.nan]], (1, 1), "Q")


@pytest.mark.parametrize(("a", "b", "q", "r"), [(0.0, 1.0, 1.0, 1.0), (0.0, 2.0, 3.0, 0.5),
                                                (-1.5, 0.7, 2.0, 4.0), (2.0, -3.0, 0.1, 10.0)])
def test_scalar_riccati_closed_form(a, b, q, r):
    # 2 a S - S^2 b^2 / r + q = 0, positive root; K = b S / r; a - b K = -sqrt(a^2 + q b^2 / r)
    S_ref = (a * r + np.sqrt(a**2 * r**2 + q * b**2 * r)) / b**2
    K, S, E = lqr([[a]], [[b]], [[q]], [[r]])
    assert_allclose(S, [[S_ref]], rtol=RTOL_CLOSED_FORM)
    assert_allclose(K, [[b * S_ref / r]], rtol=RTOL_CLOSED_FORM)
    assert_allclose(E, [-np.sqrt(a**2 + q * b**2 / r)], rtol=RTOL_CLOSED_FORM)
    if a == 0.0:  # the textbook special case S = sqrt(q r) / |b|, K = sqrt(q / r) sign(b)
        assert_allclose(S, [[np.sqrt(q * r) / abs(b)]], rtol=RTOL_CLOSED_FORM)
        assert_allclose(abs(K), [[np.sqrt(q / r)]], rtol=RTOL_CLOSED_FORM)


def test_double_integrator_closed_form():
    q1, q2, r = 4.0, 1.0, 0.25
    s12 = np.sqrt(q1 * r)
    s22 = np.sqrt(r * (q2 + 2 * s12))
    S_ref = np.array([[np.sqrt(q1 * (q2 + 2 * s12)), s12], [s12, s22]])
    K, S, E = lqr([[0, 1], [0, 0]], [[0], [1]], np.diag([q1, q2]), [[r]])
    assert_allclose(S, S_ref, rtol=RTOL_CLOSED_FORM)
    assert_allclose(K, [[np.sqrt(q1 / r), np.sqrt((q2 + 2 * s12) / r)]], rtol=RTOL_CLOSED_FORM)
    # characteristic polynomial s^2 + k2 s + k1 of the closed loop
    assert_allclose(np.sort_complex(E), np.sort_complex(np.roots([1, K[0, 1], K[0, 0]])),
                    rtol=RTOL_CLOSED_FORM)


def test_cross_term_equals_transformed_problem():
    rng, A, B = random_system(6, 2, seed=1)
    Q, R, N = random_weights(rng, 6, 2)
    K, S, _ = lqr(A, B, Q, R, N)
    RiNt = np.linalg.solve(R, N.T)
    # reference: scipy's QZ solver on (A - B R^-1 N^T, B, Q - N R^-1 N^T, R), no cross term;
    # two backward-stable solvers of a well-conditioned CARE agree to ~1e-14 (1e-10 is safe)
    St = solve_continuous_are(A - B @ RiNt, B, Q - N @ RiNt, R)
    Kt = np.linalg.solve(R, B.T @ St)
    assert_allclose(S, St, rtol=0, atol=1e-10 * np.linalg.norm(S))
    assert_allclose(K, Kt + RiNt, rtol=0, atol=1e-10 * np.linalg.norm(K))


def test_riccati_residual_20_states_and_agreement_with_scipy():
    rng, A, B = random_system(20, 2, seed=2)
    Q, R, N = random_weights(rng, 20, 2)
    A0, B0, Q0 = A.copy(), B.copy(), Q.copy()
    K, S, E = lqr(A, B, Q, R, N)
    assert riccati_residual(A, B, Q, R, N, S) < 1e-8  # the contract of lqr
    assert np.all(E.real < 0)
    assert_allclose(np.sort_complex(E), np.sort_complex(np.linalg.eigvals(A - B @ K)), rtol=1e-10)
    S_scipy = solve_continuous_are(A, B, Q, R, s=N)
    # two backward-stable solvers differ by cond(CARE) * eps; 1e-8 covers cond up to ~1e7
    assert_allclose(S, S_scipy, rtol=0, atol=1e-8 * np.linalg.norm(S))
    assert_allclose(S, S.T, rtol=0, atol=1e-14 * np.linalg.norm(S))  # symmetrised exactly
    for before, after in ((A0, A), (B0, B), (Q0, Q)):
        assert np.array_equal(before, after)  # inputs not mutated


def test_public_riccati_residual_is_the_relative_residual():
    # coupling.control.riccati_residual (what lqr accepts and studies.papers reports) against
    # this file's own formula, at a wrong S (the solution scaled by 1.01: a residual of about
    # 1e-2, far above rounding) where both must agree to rounding of the sums, 1e-12; at the
    # solution it is below lqr's contract 1e-8
    rng, A, B = random_system(12, 2, seed=4)
    Q, R, N = random_weights(rng, 12, 2)
    _, S, _ = lqr(A, B, Q, R, N)
    wrong = control_riccati_residual(A, B, Q, R, N, 1.01 * S)
    assert wrong > 1e-3
    assert wrong == pytest.approx(riccati_residual(A, B, Q, R, N, 1.01 * S), rel=1e-12)
    assert control_riccati_residual(A, B, Q, R, N, S) < 1e-8
    with pytest.raises(ControlError, match=r"S: expected shape \(12, 12\), got \(12, 11\)"):
        control_riccati_residual(A, B, Q, R, N, S[:, :11])


def test_ill_conditioned_single_input_is_refined_to_the_contract():
    # one input for 20 random states: ||S|| ~ 3e9, and both the Schur method and scipy's QZ
    # solver stop at a relative residual ~3e-8; one Newton-Kleinman step brings it to ~5e-12
    rng, A, B = random_system(20, 1, seed=2)
    Q, R, N = random_weights(rng, 20, 1)
    K, S, E = lqr(A, B, Q, R, N)
    assert np.linalg.norm(S) > 1e9
    assert riccati_residual(A, B, Q, R, N, S) < 1e-8
    assert np.all(E.real < 0)


def test_output_weights_expand_the_output_cost():
    rng = np.random.default_rng(4)
    Cy, Dy, q = rng.standard_normal((3, 5)), rng.standard_normal((3, 1)), np.array([1, 2, 0.5])
    Q, R, N = output_weights(Cy, Dy, q)
    x, u = rng.standard_normal(5), rng.standard_normal(1)
    y = Cy @ x + Dy @ u
    assert_allclose(x @ Q @ x + u @ R @ u + 2 * x @ N @ u, y @ np.diag(q) @ y, rtol=1e-13)
    Qp, Rp, Np = output_weights(Cy, Dy, np.diag(q), form="paper")
    assert_allclose(Qp, Q, rtol=1e-15)
    assert_allclose(Rp, R, rtol=1e-15)
    assert not Np.any()
    with pytest.raises(ControlError, match="form: expected 'correct' or 'paper'"):
        output_weights(Cy, Dy, q, form="printed")
    with pytest.raises(ControlError, match="Q0 must be positive semidefinite"):
        output_weights(Cy, Dy, [1, -1, 1])
    with pytest.raises(ControlError, match=r"Dy: expected shape \(3, any\), got \(2, 1\)"):
        output_weights(Cy, Dy[:2], q)


def closed_loop_cost(A, B, Cy, Dy, Q0, K):
    """P with x0^T P x0 = integral of y^T Q0 y for u = -K x (Lyapunov equation)."""
    Acl, Ccl = A - B @ K, Cy - Dy @ K
    return solve_continuous_lyapunov(Acl.T, -Ccl.T @ Q0 @ Ccl)


def test_correct_form_is_optimal_and_paper_form_is_not():
    rng, A, B = random_system(6, 1, seed=5)
    Cy, Dy = rng.standard_normal((3, 6)), rng.standard_normal((3, 1))
    Q0 = np.diag([1.0, 3.0, 0.5])
    K, S, _ = lqr(A, B, *output_weights(Cy, Dy, Q0))
    P = closed_loop_cost(A, B, Cy, Dy, Q0, K)
    assert_allclose(P, S, rtol=0, atol=1e-9 * np.linalg.norm(S))  # observed 8e-14
    Kp, Sp, _ = lqr(A, B, *output_weights(Cy, Dy, Q0, form="paper"))
    Pp = closed_loop_cost(A, B, Cy, Dy, Q0, Kp)
    excess = np.linalg.eigvalsh(Pp - S)
    assert excess.min() > -1e-9 * np.linalg.norm(S)  # no x0 does better than the optimum
    x0 = rng.standard_normal(6)
    # the paper gain costs more: by 0.19 % for this x0, ~1e10 times the Lyapunov rounding
    assert x0 @ Pp @ x0 > (1 + 1e-3) * (x0 @ S @ x0)
    assert not np.allclose(Sp, Pp, rtol=1e-3)  # and its Riccati S is not its own cost


def test_acceleration_outputs_need_an_input_weight():
    # one mass on a spring and damper, y = acceleration = (u - k x - c v) / m: J = int y^2 is
    # zero for u = k x + c v, which leaves a double integrator: invariant zero at s = 0
    m, k, c = 2.0, 8.0, 0.4
    A, B = np.array([[0, 1], [-k / m, -c / m]]), np.array([[0], [1 / m]])
    Cy, Dy = A[1:], B[1:]  # the acceleration row of x' = A x + B u
    with pytest.raises(ControlError, match="invariant zero"):
        lqr(A, B, *output_weights(Cy, Dy, [1.0]))
    K, S, E = lqr(A, B, *output_weights(Cy, Dy, [1.0], input_weight=0.1 * (1 / m) ** 2))
    assert np.all(E.real < 0)


def body_and_device():
    """Carbody-like mass on a spring, device mass on a spring below it, force between them."""
    M, K = np.diag([10.0, 2.0]), np.array([[120.0, -20.0], [-20.0, 20.0]])
    C = np.array([[2.5, -0.5], [-0.5, 0.5]])
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Mi @ K, -Mi @ C]])
    B = np.concatenate([[0.0, 0.0], Mi @ [1.0, -1.0]])[:, None]
    return A, B, A[2:], B[2:]  # outputs: both accelerations, y = S (A x + B u)


def test_regularised_correct_form_beats_the_paper_form_on_accelerations():
    A, B, Cy, Dy = body_and_device()
    Q0 = np.diag([1.0, 0.5])
    with pytest.raises(ControlError, match="invariant zero at s = 0"):
        lqr(A, B, *output_weights(Cy, Dy, Q0))
    Kp, _, _ = lqr(A, B, *output_weights(Cy, Dy, Q0, form="paper"))
    R0 = output_weights(Cy, Dy, Q0)[1]
    Kr, _, Er = lqr(A, B, *output_weights(Cy, Dy, Q0, input_weight=1e-4 * R0))
    assert np.all(Er.real < 0)
    excess = closed_loop_cost(A, B, Cy, Dy, Q0, Kp) - closed_loop_cost(A, B, Cy, Dy, Q0, Kr)
    # the stated J of every initial state is lower with the cross term: the smallest eigenvalue
    # of the cost difference is 0.89 against ~1e-14 rounding of the Lyapunov solutions
    assert np.linalg.eigvalsh(excess).min() > 0.5


def test_numerically_singular_R_is_named_with_its_value():
    with pytest.raises(ControlError, match=r"R is numerically singular: cond\(R\) = 1e\+13"):
        lqr(-np.eye(2), np.eye(2), np.eye(2), np.diag([1.0, 1e-13]))
    # a heavily weighted uncontrollable mode (as Wang et al. 2022's pitch at 200 km/h) makes S huge
    # while R is tiny: K = R^-1 B^T S would amplify the rounding of S beyond 1e-8
    A, B, Q = np.diag([-1.0, -2.0]), np.array([[1.0], [0.0]]), np.diag([1.0, 1e10])
    with pytest.raises(ControlError, match=r"R = 1e-14 \(smallest eigenvalue\) is numerically "
                                           r"singular relative to B\^T S"):
        lqr(A, B, Q, [[1e-14]])
    K, _, _ = lqr(A, B, Q, [[1e-14]], gain_rtol=np.inf)  # accepted on request
    assert_allclose(K[0, 0], 1e7, rtol=1e-6)  # scalar closed form: sqrt(q / r) for a << K


def test_bad_weights_are_rejected():
    A, B = -np.eye(2), np.eye(2)[:, :1]
    with pytest.raises(ControlError, match="R must be positive definite"):
        lqr(A, B, np.eye(2), [[-1.0]])
    with pytest.raises(ControlError, match="R must be symmetric"):
        lqr(A, np.eye(2), np.eye(2), [[1.0, 0.5], [0.0, 1.0]])
    with pytest.raises(ControlError, match=r"Q - N R\^-1 N\^T must be positive semidefinite"):
        lqr(A, B, np.eye(2), [[1.0]], [[2.0], [0.0]])
    with pytest.raises(ControlError, match=r"B: expected shape \(2, any\), got \(3, 1\)"):
        lqr(A, np.ones((3, 1)), np.eye(2), [[1.0]])
    with pytest.raises(ControlError, match=r"N: expected shape \(2, 1\), got \(1, 2\)"):
        lqr(A, B, np.eye(2), [[1.0]], np.zeros((1, 2)))


def test_no_stabilising_solution():
    # unstable mode the input cannot reach
    with pytest.raises(ControlError, match=r"\(A, B\) is not stabilisable: eigenvalues \[1"):
        lqr(np.diag([1.0, -1.0]), [[0.0], [1.0]], np.eye(2), [[1.0]])
    # undamped oscillator, no state weight: Hamiltonian eigenvalues +-i on the axis
    with pytest.raises(ControlError, match="no stabilising Riccati solution"):
        lqr([[0.0, 1.0], [-1.0, 0.0]], [[0.0], [1.0]], np.zeros((2, 2)), [[1.0]])


@pytest.mark.parametrize(("a", "g", "c", "w", "v"), [(0.0, 1.0, 1.0, 1.0, 1.0),
                                                     (-2.0, 0.5, 3.0, 4.0, 0.1)])
def test_scalar_kalman_closed_form(a, g, c, w, v):
    # 2 a P - P^2 c^2 / v + g^2 w = 0: P = (a v + sqrt(a^2 v^2 + g^2 w c^2 v)) / c^2, L = P c / v
    P_ref = (a * v + np.sqrt(a**2 * v**2 + g**2 * w * c**2 * v)) / c**2
    L, P = kalman_gain([[a]], [[g]], [[c]], [[w]], [[v]])
    assert_allclose(P, [[P_ref]], rtol=RTOL_CLOSED_FORM)
    assert_allclose(L, [[P_ref * c / v]], rtol=RTOL_CLOSED_FORM)
    assert lqe is kalman_gain


def test_kalman_is_dual_of_lqr():
    rng, A, G = random_system(8, 3, seed=6)
    C = rng.standard_normal((2, 8))
    W, V, H = random_weights(rng, 3, 2)
    L, P = kalman_gain(A, G, C, W, V, H)
    K, S, _ = lqr(A.T, C.T, G @ W @ G.T, V, G @ H)
    assert_allclose(L, K.T, rtol=1e-14)  # the same computation, transposed
    assert_allclose(P, S, rtol=1e-14)
    with pytest.raises(ControlError, match="V must be positive definite"):
        kalman_gain(A, G, C, W, -V, H)


def match_eigenvalues(a, b):
    """Largest distance between the multisets a and b, pairing each of a with its nearest."""
    b = list(b)
    worst = 0.0
    for x in a:
        j = int(np.argmin(np.abs(np.asarray(b) - x)))
        worst = max(worst, abs(b.pop(j) - x))
    return worst


def test_lqg_separation_principle():
    rng, A, B = random_system(6, 2, seed=7)
    G = rng.standard_normal((6, 2))
    C, D = rng.standard_normal((3, 6)), rng.standard_normal((3, 2))
    Q, R, N = random_weights(rng, 6, 2)
    W, V = np.eye(2), 0.1 * np.eye(3)
    ctrl = lqg(A, B, G, C, D, Q, R, N, W, V)
    cl = closed_loop(A, B, G, C, D, ctrl)
    E = np.linalg.eigvals(cl.A)
    assert np.all(E.real < 0)
    expected = np.concatenate([np.linalg.eigvals(A - B @ ctrl.K),
                               np.linalg.eigvals(A - ctrl.L @ C)])
    # eigenvalues of a 12 x 12 non-normal matrix: observed 8e-11 relative; 1e-8 is far below
    # the smallest spacing of the expected eigenvalues (0.02)
    assert match_eigenvalues(E, expected) < 1e-8 * np.abs(E).max()
    assert cl.B_w.shape == (12, 2) and cl.B_v.shape == (12, 3)
    Cy, Dv = cl.output(np.eye(6)[:1], np.zeros((1, 2)))  # the first state is the first xi
    assert_allclose(Cy, np.eye(12)[:1])
    assert not Dv.any()


def test_closed_loop_static_output_feedback_with_feedthrough():
    rng, A, B = random_system(4, 1, seed=8)
    C, D, k = rng.standard_normal((1, 4)), np.array([[0.3]]), 0.7
    static = type("Static", (), dict(A_c=np.array([[-1.0]]), B_c=np.zeros((1, 1)),
                                     C_c=np.zeros((1, 1)), D_c=np.array([[-k]])))()
    cl = closed_loop(A, B, rng.standard_normal((4, 1)), C, D, static)
    # u = -k (C x + D u) => u = -k / (1 + k D) C x
    assert_allclose(cl.A[:4, :4], A - B @ (k / (1 + k * D)) @ C, rtol=1e-14)
