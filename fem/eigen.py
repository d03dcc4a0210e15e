"""Free-free natural modes: rigid-body modes separated, elastic modes by shift-invert Lanczos.

The six rigid-body modes are built from the geometry (:func:`fem.rigid_body.rigid_body_modes`),
checked to lie in the null space of K, and mass-orthonormalised. The elastic modes are the
lowest eigenpairs of ``K phi = omega^2 M phi`` in the M-orthogonal complement of the rigid-body
modes: ARPACK in shift-invert mode with a negative shift (K itself is singular) and the
rigid-body components projected out of every iterate, so no Lanczos vector is spent on them,
or the block shift-invert Lanczos of :mod:`fem.block_lanczos` (``method="block"``).
``K - shift M`` (symmetric positive definite) is factorised once: by MKL PARDISO
(:mod:`fem.pardiso`; the ``mkl`` wheel, a dependency on x86-64) when the MKL runtime is
there, else by CHOLMOD (scikit-sparse, the optional ``cholmod`` extra) when that is, else by
SuperLU in symmetric mode (minimum degree on A^T + A, no pivoting), about half the time and
memory of SuperLU's default unsymmetric ordering. On the 400k-DOF default shell body the eigen
solve took 19-23 s with PARDISO, 32 s with CHOLMOD and 102-120 s with SuperLU
(docs/validation.md).
"""

import contextlib
import logging
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .memory import check_solve_memory

__all__ = [
    "METHODS",
    "available_solver",
    "Modes",
    "free_free_modes",
    "mass_orthonormalise",
    "mechanism_count",
    "modal_mass_at_unit_displacement",
    "shift_invert_solver",
]

log = logging.getLogger(__name__)

DEFAULT_SHIFT = -((2.0 * np.pi * 1.0) ** 2)  # (rad/s)^2: -(2 pi x 1 Hz)^2
ZERO_FREQUENCY_HZ = 1e-3  # an elastic mode below this is a mechanism (a carbody's first: > 1 Hz)


@dataclass(frozen=True)
class Modes:
    """Free-free modes of a body.

    Attributes
    ----------
    omega : (n_modes,) float, rad/s
        Elastic natural angular frequencies, ascending.
    shapes : (n_dof, n_modes) float
        Elastic mode shapes, mass-normalised: ``shapes.T @ M @ shapes = I``.
    rigid_body_shapes : (n_dof, 6) float
        Rigid-body modes (x, y, z translation, then rotations about the centre of mass),
        mass-orthonormalised and M-orthogonal to the elastic ones.
    labels : tuple of str
        One label per elastic mode, e.g. ``"1st vertical bending"``; empty if not labelled.
    solver : str
        The sparse factorisation used: ``"cholmod"``, ``"pardiso"`` or ``"superlu"``.
    rigid_body_residual : float
        ``|K R| / (|K| |R|)`` of the given rigid-body modes (numerically zero).
    """

    omega: np.ndarray
    shapes: np.ndarray
    rigid_body_shapes: np.ndarray
    labels: tuple = ()
    solver: str = ""
    rigid_body_residual: float = float("nan")

    @property
    def frequency_hz(self):
        """(n_modes,) float, Hz: elastic natural frequencies."""
        return self.omega / (2.0 * np.pi)

    @property
    def n_rigid(self):
        """Number of rigid-body modes (6)."""
        return self.rigid_body_shapes.shape[1]

    @property
    def n_mechanisms(self):
        """Elastic modes below :data:`ZERO_FREQUENCY_HZ` (:func:`mechanism_count`)."""
        return mechanism_count(self.frequency_hz)


def mechanism_count(frequency_hz):
    """Elastic modes below :data:`ZERO_FREQUENCY_HZ`: zero-energy motions besides the six."""
    return int(np.count_nonzero(np.asarray(frequency_hz) < ZERO_FREQUENCY_HZ))


def mass_orthonormalise(V, M):
    """Modified Gram-Schmidt in the M inner product, column by column.

    Parameters
    ----------
    V : (n_dof, k) float
        Linearly independent vectors.
    M : (n_dof, n_dof) sparse
        Symmetric positive definite mass matrix.

    Returns
    -------
    (n_dof, k) float
        ``Q.T @ M @ Q = I``, spanning the same nested subspaces as ``V``.
    """
    Q = np.array(V, float, copy=True)
    for j in range(Q.shape[1]):
        for _ in range(2):  # twice is enough (Kahan-Parlett)
            MQj = M @ Q[:, j]
            Q[:, j] -= Q[:, :j] @ (Q[:, :j].T @ MQj)
        Q[:, j] /= np.sqrt(Q[:, j] @ (M @ Q[:, j]))
    return Q


def _fix_signs(shapes):
    """Make each mode's first component of at least half its largest magnitude positive."""
    magnitude = np.abs(shapes)
    first = np.argmax(magnitude >= 0.5 * magnitude.max(axis=0), axis=0)
    signs = np.sign(shapes[first, np.arange(shapes.shape[1])])
    return shapes * np.where(signs == 0.0, 1.0, signs)


SOLVERS = ("auto", "pardiso", "cholmod", "superlu")


def _single_threaded_blas():
    """Limit BLAS to one thread (threadpoolctl) during the Lanczos iterations, if available.

    ARPACK's steps are many small BLAS-2 operations; on a busy 2-core machine multi-threaded
    BLAS made them 50 times slower (docs/validation.md). The factorisation, before, keeps
    all threads.
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api="blas")


def available_solver(solver="auto"):
    """The factorisation a ``solver`` setting stands for on this installation.

    Parameters
    ----------
    solver : {"auto", "pardiso", "cholmod", "superlu"}

    Returns
    -------
    {"pardiso", "cholmod", "superlu"}
        ``auto``: the first installed of these.

    Raises
    ------
    ValueError
        An unknown name, or a named solver that is not installed.
    """
    if solver not in SOLVERS:
        raise ValueError(f"solver must be one of {SOLVERS}, got {solver!r}")
    if solver in ("auto", "pardiso"):
        from .pardiso import mkl_runtime

        if mkl_runtime() is not None:
            return "pardiso"
        if solver == "pardiso":
            raise ValueError("solver 'pardiso' needs the MKL runtime: pip install mkl "
                             "(x86-64 Linux, Windows and macOS)")
    if solver in ("auto", "cholmod"):
        try:
            import sksparse.cholmod  # noqa: F401
        except ImportError:
            if solver == "cholmod":
                raise ValueError(
                    "solver 'cholmod' needs scikit-sparse: pip install 'carbody[cholmod]' "
                    "(and the system's SuiteSparse, e.g. Debian's libsuitesparse-dev)"
                ) from None
        else:
            return "cholmod"
    return "superlu"


def shift_invert_solver(A, solver="auto"):
    """Factorise a sparse symmetric positive definite matrix once; return its solve.

    Parameters
    ----------
    A : (n, n) sparse
    solver : {"auto", "pardiso", "cholmod", "superlu"}
        ``pardiso``: MKL PARDISO's Cholesky (:class:`fem.pardiso.PardisoCholesky`; the ``mkl``
        wheel, a dependency on x86-64 Linux and Windows); ``cholmod``: CHOLMOD's supernodal
        Cholesky (scikit-sparse, the ``cholmod`` extra, built against the system's
        SuiteSparse); ``superlu``: scipy's SuperLU in symmetric mode. ``auto`` takes the
        first of these that is installed.

    Returns
    -------
    solve : callable
        ``solve(b) -> x`` with ``A x = b``; ``b`` of shape (n,) or (n, k).
    name : str
    """
    name = available_solver(solver)
    if name == "pardiso":
        from .pardiso import PardisoCholesky

        return PardisoCholesky(A), name
    if name == "cholmod":
        from sksparse.cholmod import cholesky

        return cholesky(sp.csc_matrix(A)), name
    lu = spla.splu(
        sp.csc_array(A),
        permc_spec="MMD_AT_PLUS_A",
        diag_pivot_thresh=0.0,
        options={"SymmetricMode": True},
    )
    return lu.solve, "superlu"


METHODS = ("arpack", "block")


def free_free_modes(K, M, rigid_body_modes, n_modes=20, shift=DEFAULT_SHIFT, seed=0,
                    solver="auto", method="arpack", block_size=12):
    """Rigid-body and lowest elastic modes of an unconstrained body.

    Parameters
    ----------
    K : (n_dof, n_dof) sparse, N/m
        Stiffness matrix, singular with the rigid-body modes as null space.
    M : (n_dof, n_dof) sparse, kg
        Mass matrix, symmetric positive definite.
    rigid_body_modes : (n_dof, 6) float
        The rigid-body motions, e.g. from :func:`fem.rigid_body.rigid_body_modes`.
    n_modes : int
        Number of elastic modes wanted.
    shift : float, (rad/s)^2
        Negative shift of the shift-invert iteration.
    seed : int
        Seed of the Lanczos starting vector (results are reproducible).
    solver : {"auto", "pardiso", "cholmod", "superlu"}
        Factorisation of ``K - shift M``, see :func:`shift_invert_solver`.
    method : {"arpack", "block"}
        ``arpack``: ARPACK's shift-invert Lanczos, one right-hand side per solve; ``block``:
        block shift-invert Lanczos (:func:`fem.block_lanczos.block_lanczos`), ``block_size``
        right-hand sides per solve.
    block_size : int
        Vectors per block of the ``block`` method (at least the largest multiplicity).

    Returns
    -------
    Modes

    Raises
    ------
    ValueError
        If the rigid-body modes are not in the null space of K, or ``shift >= 0``.
    fem.memory.SolveMemoryError
        If the solve's estimated memory exceeds what the machine has available.
    """
    if shift >= 0.0:
        raise ValueError(f"shift must be negative (K is singular), got {shift}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    n_dof = K.shape[0]
    most = n_dof - rigid_body_modes.shape[1] - 1
    if not 1 <= n_modes <= most:
        raise ValueError(f"n_modes must be 1..{most}, got {n_modes}")
    K = sp.csr_array(K)
    M = sp.csr_array(M)  # CSR: ARPACK calls M @ v about four times per solve
    residual = np.linalg.norm(K @ rigid_body_modes)
    scale = spla.norm(K) * np.linalg.norm(rigid_body_modes)
    if residual > 1e-10 * scale:
        raise ValueError(
            f"the rigid-body modes are not in the null space of K: |K R| / (|K| |R|) = "
            f"{residual / scale:.1e} > 1e-10 (is the body constrained?)"
        )
    R = mass_orthonormalise(rigid_body_modes, M)
    MR = M @ R  # (M R)^T v = R^T M v, without a product with M per Lanczos step

    def deflate(v):
        return v - R @ (MR.T @ v)

    check_solve_memory(n_dof, available_solver(solver), n_modes)
    solve, name = shift_invert_solver(K - shift * M, solver)
    if method == "block":
        from .block_lanczos import block_lanczos

        found = block_lanczos(K, M, solve, n_modes, shift, deflation=R,
                              block_size=min(block_size, (n_dof - R.shape[1]) // 4 or 1),
                              seed=seed)
        omega2, shapes = found.eigenvalues, found.vectors
    else:
        op = spla.LinearOperator((n_dof, n_dof), matvec=lambda v: deflate(solve(v)),
                                 dtype=float)
        v0 = deflate(np.random.default_rng(seed).standard_normal(n_dof))
        with _single_threaded_blas():
            omega2, shapes = spla.eigsh(K, k=n_modes, M=M, sigma=shift, which="LM", OPinv=op,
                                        v0=v0)
    order = np.argsort(omega2)
    omega2, shapes = omega2[order], shapes[:, order]
    shapes = shapes / np.sqrt(np.einsum("ij,ij->j", shapes, M @ shapes))
    if np.any(omega2 < 1e-6 * abs(shift)):
        log.warning(
            "%d elastic mode(s) with near-zero frequency: the model has a mechanism",
            np.count_nonzero(omega2 < 1e-6 * abs(shift)),
        )
    return Modes(
        omega=np.sqrt(np.abs(omega2)),
        shapes=_fix_signs(shapes),
        rigid_body_shapes=R,
        solver=name,
        rigid_body_residual=float(residual / scale),
    )


def modal_mass_at_unit_displacement(shapes):
    """Generalised mass of each mode scaled to a largest nodal translation of 1 m.

    For a mass-normalised shape with largest translation ``a`` this is ``1 / a^2``. A mode with
    no translation (pure torsion of a beam about its axis) is scaled to a largest rotation of
    1 rad instead, and its generalised mass is then a modal inertia in kg m^2.

    Parameters
    ----------
    shapes : (n_dof, n_modes) float
        Mass-normalised shapes, six DOF per node.

    Returns
    -------
    masses : (n_modes,) float, kg or kg m^2
    units : tuple of str
        ``"kg"`` or ``"kg m^2"`` for each mode.
    """
    per_node = shapes.reshape(-1, 6, shapes.shape[1])
    translation = np.abs(per_node[:, :3]).max(axis=(0, 1))
    rotation = np.abs(per_node[:, 3:]).max(axis=(0, 1))
    rotational = translation < 1e-9 * rotation
    amplitude = np.where(rotational, rotation, translation)
    units = tuple("kg m^2" if r else "kg" for r in rotational)
    return 1.0 / amplitude**2, units
