r"""Controllability and stabilisability of a pair ``(A, B)``.

:func:`controllable_subspace` computes the orthogonal staircase (controllability Hessenberg)
form by repeated SVD rank decisions (Van Dooren 1981; Varga 1981); :func:`is_controllable`,
:func:`uncontrollable_eigenvalues` and :func:`is_stabilisable` read it.
:func:`controllability_matrix` (the Kalman matrix) is kept for reference only: its columns grow
like :math:`\|A\|^k`, so its numerical rank is unreliable.

Conventions: A is (n, n) in 1/s, B is (n, m); the rank tolerance is relative to
:math:`\|A\|_F`, default ``10 n eps`` (as MATLAB's ``ctrbf``); B is scaled to the norm of A
first. Shapes are checked by :func:`coupling.checks.check_shape` (errors are
:class:`~coupling.checks.ControlError`).

Validation (tests/test_controllability.py): diag(-1, ..., -20) with one input is controllable
although its Kalman matrix (condition ~1e26) has numerical rank ~7; two identical oscillators
with one input have a 2-dimensional controllable subspace and the other copy's eigenvalues to
1e-12; rotated duplicate double integrators (defective eigenvalue 0) still give the
2-dimensional subspace and are not stabilisable.
"""

import numpy as np

from .checks import check_plant

__all__ = [
    "controllability_matrix", "controllable_subspace", "is_controllable",
    "uncontrollable_eigenvalues", "is_stabilisable",
]

_EPS = np.finfo(float).eps


def controllability_matrix(A, B):
    """Kalman matrix ``[B, A B, ..., A^(n-1) B]``, (n, n m); badly scaled, see is_controllable."""
    A, B = check_plant(A, B)
    blocks = [B]
    for _ in range(A.shape[0] - 1):
        blocks.append(A @ blocks[-1])
    return np.hstack(blocks)


def controllable_subspace(A, B, tol=None):
    r"""Orthogonal staircase (controllability Hessenberg) form of ``(A, B)``.

    Repeated SVD rank decisions (Van Dooren 1981; Varga 1981) on B and then on the sub-diagonal
    blocks of :math:`U^T A U`. Backward stable: unlike the rank of the Kalman matrix, whose
    columns grow like :math:`\|A\|^k`, it never forms powers of A. B is scaled to the norm of A
    first (controllability does not depend on the scale of B).

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
    tol : float, optional
        Relative rank tolerance; singular values below ``tol * ||A||_F`` count as zero.
        Default ``10 n eps`` (as MATLAB's ``ctrbf``).

    Returns
    -------
    n_c : int
        Dimension of the controllable subspace.
    U : (n, n) float
        Orthogonal; its first ``n_c`` columns span the controllable subspace.
    A_s : (n, n) float
        :math:`U^T A U`; ``A_s[n_c:, n_c:]`` holds the uncontrollable dynamics.
    """
    A, B = check_plant(A, B)
    n = A.shape[0]
    scale = max(np.linalg.norm(A), np.linalg.norm(B), np.finfo(float).tiny)
    tol = 10.0 * n * _EPS if tol is None else float(tol)
    U, A_s = np.eye(n), A.copy()
    block, k, k_prev = B * (scale / max(np.linalg.norm(B), np.finfo(float).tiny)), 0, 0
    while k < n:
        W, s, _ = np.linalg.svd(block, full_matrices=True)
        r = int(np.sum(s > tol * scale))
        if r == 0:
            break
        A_s[k:, :] = W.T @ A_s[k:, :]
        A_s[:, k:] = A_s[:, k:] @ W
        U[:, k:] = U[:, k:] @ W
        k_prev, k = k, k + r
        block = A_s[k:, k_prev:k]
    return k, U, A_s


def is_controllable(A, B, tol=None):
    """True if ``(A, B)`` is controllable (staircase test of :func:`controllable_subspace`)."""
    return controllable_subspace(A, B, tol)[0] == np.asarray(A).shape[0]


def uncontrollable_eigenvalues(A, B, tol=None):
    """Eigenvalues of the uncontrollable part ``A_s[n_c:, n_c:]`` (staircase form), 1/s."""
    n_c, _, A_s = controllable_subspace(A, B, tol)
    return np.linalg.eigvals(A_s[n_c:, n_c:])


def is_stabilisable(A, B, tol=None):
    """True if every uncontrollable eigenvalue has a negative real part."""
    return bool(np.all(uncontrollable_eigenvalues(A, B, tol).real < 0.0))
