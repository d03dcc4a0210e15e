r"""Block shift-invert Lanczos: the lowest eigenpairs of ``K x = lambda M x`` from block solves.

The operator is :math:`T = (K - \sigma M)^{-1} M`, self-adjoint in the M-inner product, with
eigenvalues :math:`\theta = 1 / (\lambda - \sigma)`: the lowest :math:`\lambda` are the largest
:math:`\theta`. A block of ``b`` M-orthonormal vectors is multiplied by T with one
multi-right-hand-side solve (BLAS-3 in a supernodal factor, where ARPACK's one-vector loop is
BLAS-2), and the Krylov basis grows block by block:

.. math:: T V_j = V_{j-1} B_{j-1}^T + V_j A_j + V_{j+1} B_j,

kept M-orthonormal by full reorthogonalisation (classical Gram-Schmidt, twice) against every
earlier block and against a given subspace (the rigid-body modes), so no vector is spent on it.
The eigenpairs of the block-tridiagonal matrix of the :math:`A_j, B_j` are the Ritz pairs; the
residual of Ritz pair ``i`` is :math:`\| B_j s_{\mathrm{last}, i} \|` (Saad, *Numerical Methods
for Large Eigenvalue Problems*, 2nd ed., SIAM 2011, sections 6.3 and 6.6), so convergence costs no
extra solve. A block of ``b >= 2`` holds an exactly repeated pair, which one-vector Lanczos
finds only through rounding.

Once the wanted Ritz pairs have converged, one more block solve refines their vectors (block
inverse iteration) and a Rayleigh-Ritz step with K and M gives the eigenvalues as Rayleigh
quotients; their residuals ``|K phi - lambda M phi| / |K phi|`` are computed from K and M, not
estimated.
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sl

__all__ = ["BlockLanczosResult", "block_lanczos"]


@dataclass(frozen=True)
class BlockLanczosResult:
    """The converged eigenpairs of :func:`block_lanczos` and what they cost.

    Attributes
    ----------
    eigenvalues : (k,) float
        Rayleigh quotients ``phi^T K phi`` (the vectors are M-normalised), ascending.
    vectors : (n, k) float
        M-orthonormal eigenvectors.
    residuals : (k,) float
        ``|K phi - lambda M phi| / |K phi|`` of each pair.
    block_size, blocks : int
        Vectors per block and Lanczos blocks solved, the refining solve of the wanted vectors
        counted as one more block.
    """

    eigenvalues: np.ndarray
    vectors: np.ndarray
    residuals: np.ndarray
    block_size: int
    blocks: int


def _orthonormalise(W, MW, M, Q, rng):
    """An M-orthonormal basis V of the block W, M-orthogonal to Q, with ``W ~ V C``.

    Classical Gram-Schmidt against Q, then an eigen-decomposition of the Gram matrix (SVQB);
    a second pass only where the first removed more than half of a column's M-norm ("twice
    is enough", Giraud, Langou and Rozloznik 2005). ``MW`` is ``M @ W``, and ``M @ V`` is
    returned beside V, so each pass costs one product with M. Directions of W lost to rounding
    (M-norm below 1e-10 of W's) are replaced by random ones, orthogonalised the same way, with
    zero rows of C: a breakdown of the Krylov space, after which the iteration goes on in a
    fresh direction.
    """
    n, b = W.shape
    before = np.sqrt(np.maximum(np.einsum("ij,ij->j", W, MW), 0.0))
    reference = before.max()
    C = np.eye(b)
    for attempt in range(2):
        if Q.shape[1]:
            W = W - Q @ (Q.T @ MW)
            MW = M @ W
        d, U = np.linalg.eigh(_symmetric(W.T @ MW))
        keep = np.sqrt(np.maximum(d, 0.0)) > 1e-10 * reference
        C = (np.sqrt(np.where(keep, d, 0.0))[:, None] * U.T) @ C
        after = np.sqrt(np.maximum(np.einsum("ij,ij->j", W, MW), 0.0))
        scale = 1.0 / np.sqrt(d[keep])
        W, MW = (W @ U)[:, keep] * scale, (MW @ U)[:, keep] * scale
        if not keep.all():
            fresh = rng.standard_normal((n, b - W.shape[1]))
            basis = np.hstack([Q, W])
            for _ in range(2):
                fresh -= basis @ (basis.T @ (M @ fresh))
            Mfresh = M @ fresh
            d2, U2 = np.linalg.eigh(_symmetric(fresh.T @ Mfresh))
            full, Mfull = np.empty((n, b)), np.empty((n, b))
            full[:, keep], full[:, ~keep] = W, (fresh @ U2) / np.sqrt(d2)
            Mfull[:, keep], Mfull[:, ~keep] = MW, (Mfresh @ U2) / np.sqrt(d2)
            W, MW = full, Mfull
        if attempt == 0 and np.all(after > 0.5 * before):
            break
        before, reference = np.ones(b), 1.0  # the first pass left unit M-norms
    return W, MW, C


def block_lanczos(K, M, solve, n_wanted, shift, deflation=None, block_size=6, tol=1e-8,
                  max_blocks=None, seed=0):
    """Lowest ``n_wanted`` eigenpairs of ``K x = lambda M x`` by block shift-invert Lanczos.

    Parameters
    ----------
    K, M : (n, n) sparse
        Symmetric; M positive definite; ``K - shift M`` positive definite.
    solve : callable
        ``solve(B) -> X`` with ``(K - shift M) X = B`` for a block ``B`` of shape (n, b).
    n_wanted : int
    shift : float
        The shift sigma of ``solve``, below every wanted eigenvalue.
    deflation : (n, r) float, optional
        An M-orthonormal basis of eigenvectors to leave out (the rigid-body modes).
    block_size : int
        Vectors per block: at least the largest multiplicity of a wanted eigenvalue (a block
        of b vectors holds at most b copies of one).
    tol : float
        Convergence of a Ritz pair of T: residual estimate <= ``tol * theta``.
    max_blocks : int, optional
        Default: enough for a basis of ``max(8 * n_wanted, 120)`` vectors.
    seed : int
        Seed of the starting block.

    Returns
    -------
    BlockLanczosResult

    Raises
    ------
    RuntimeError
        If the wanted pairs have not converged within ``max_blocks``.
    """
    n = K.shape[0]
    b = int(block_size)
    rng = np.random.default_rng(seed)
    R = np.zeros((n, 0)) if deflation is None else np.asarray(deflation, float)
    r = R.shape[1]
    max_blocks = max_blocks or -(-max(8 * n_wanted, 120) // b)
    max_blocks = max(1, min(max_blocks, (n - r) // b - 1))
    Q = np.empty((n, r + (max_blocks + 1) * b))  # the rigid modes, then the Lanczos blocks
    Q[:, :r] = R
    start = rng.standard_normal((n, b))
    Q[:, r:r + b], MV, _ = _orthonormalise(start, M @ start, M, R, rng)
    A, B = [], []
    for j in range(max_blocks):
        lo, hi = r + j * b, r + (j + 1) * b
        Vj = Q[:, lo:hi]
        W = solve(MV)
        Aj = _symmetric(MV.T @ W)
        W -= Vj @ Aj
        if B:
            W -= Q[:, lo - b:lo] @ B[-1].T
        Q[:, hi:hi + b], MV, Bj = _orthonormalise(W, M @ W, M, Q[:, :hi], rng)
        A.append(Aj)
        B.append(Bj)
        theta, S = _ritz(A, B)
        wanted = np.argsort(theta)[::-1][:n_wanted]
        estimate = np.linalg.norm(Bj @ S[-b:, wanted], axis=0)
        if len(theta) >= n_wanted + b and np.all(estimate <= tol * theta[wanted]):
            return _refined_pairs(K, M, solve, Q[:, r:hi] @ S[:, wanted], R, b, j + 1)
    raise RuntimeError(f"block Lanczos: {n_wanted} eigenpairs not converged in {max_blocks} "
                       f"blocks of {b}")


def _ritz(A, B):
    """Eigenpairs of the block-tridiagonal matrix of the diagonal blocks A and the B below."""
    b, m = A[0].shape[0], len(A)
    T = np.zeros((m * b, m * b))
    for j, Aj in enumerate(A):
        T[j * b:(j + 1) * b, j * b:(j + 1) * b] = Aj
        if j + 1 < m:
            T[(j + 1) * b:(j + 2) * b, j * b:(j + 1) * b] = B[j]
            T[j * b:(j + 1) * b, (j + 1) * b:(j + 2) * b] = B[j].T
    return sl.eigh(T)


def _refined_pairs(K, M, solve, Phi, R, block_size, blocks):
    """One step of block inverse iteration on the Ritz vectors, then Rayleigh-Ritz with K, M.

    The Lanczos residual bounds the error in the M-norm; the residual ``K phi - lambda M phi``
    also weighs the error's stiff components by up to ``|K| / lambda``. One more solve of the
    wanted block divides each component along an eigenvector of eigenvalue ``mu`` by
    ``(mu - sigma) / (lambda - sigma)``: the stiff ones vanish, and the Rayleigh-Ritz step on
    the refined block gives the eigenvalues as Rayleigh quotients with residuals of the order
    of rounding.
    """
    Y = solve(M @ Phi)
    for _ in range(2):
        Y -= R @ (R.T @ (M @ Y))
    KY = K @ Y
    lam, C = sl.eigh(_symmetric(Y.T @ KY), _symmetric(Y.T @ (M @ Y)))
    Phi, KPhi = Y @ C, KY @ C
    scale = 1.0 / np.sqrt(np.einsum("ij,ij->j", Phi, M @ Phi))
    Phi, KPhi = Phi * scale, KPhi * scale
    residuals = (np.linalg.norm(KPhi - (M @ Phi) * lam, axis=0)
                 / np.maximum(np.linalg.norm(KPhi, axis=0), np.finfo(float).tiny))
    return BlockLanczosResult(lam, Phi, residuals, block_size, blocks + 1)


def _symmetric(G):
    return 0.5 * (G + G.T)
