"""Free-free eigen solver: rigid-body null space, orthonormality, Rayleigh quotients, and
agreement with a dense generalised eigen solve (an independent computation)."""

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse as sp
from numpy.testing import assert_allclose

from fem.eigen import free_free_modes, mass_orthonormalise, modal_mass_at_unit_displacement
from fem.labels import mode_labels
from fem.pardiso import mkl_runtime
from fem.rigid_body import rigid_body_modes


@pytest.fixture(scope="module")
def solved(small_beam):
    R = small_beam.rigid_body_modes()
    return small_beam, free_free_modes(small_beam.K, small_beam.M, R, n_modes=15)


def test_rigid_body_modes_are_in_the_null_space_of_K(solved):
    model, modes = solved
    R = modes.rigid_body_shapes
    K = model.K.toarray()
    assert np.linalg.norm(K @ R) <= 1e-10 * np.linalg.norm(K) * np.linalg.norm(R)
    assert modes.n_rigid == 6


def test_all_modes_are_mass_orthonormal(solved):
    model, modes = solved
    Phi = np.hstack([modes.rigid_body_shapes, modes.shapes])
    # 1e-10: Lanczos vectors are orthogonal to about 1e-13 here; 1e-10 leaves room for roundoff.
    assert_allclose(Phi.T @ (model.M @ Phi), np.eye(Phi.shape[1]), atol=1e-10)


def test_rayleigh_quotient_equals_omega_squared(solved):
    model, modes = solved
    rayleigh = np.einsum("ij,ij->j", modes.shapes, model.K @ modes.shapes)
    # Converged eigenpairs: relative residual of order machine precision times the condition
    # of the 40-element beam (about 1e6); 1e-9 leaves margin.
    assert_allclose(rayleigh, modes.omega**2, rtol=1e-9)


def test_frequencies_match_a_dense_generalised_eigen_solve(solved):
    model, modes = solved
    omega2 = scipy.linalg.eigh(model.K.toarray(), model.M.toarray(), eigvals_only=True)
    dense = np.sqrt(np.abs(omega2[6 : 6 + len(modes.omega)]))
    # The six dense zero eigenvalues (about 1e-6 rad^2/s^2 from roundoff) are dropped first.
    assert np.all(np.abs(omega2[:6]) < 1e-6 * omega2[6])
    # A backward-stable solve perturbs eigenvalue i of the M-normalised pencil by about
    # eps * lambda_max, i.e. omega_i by eps * lambda_max / (2 lambda_i) relative: 3e-11 .. 6e-9
    # here (lambda_max / lambda_1 = 5e7). Measured: at most 3.5 % of eps * lambda_max / lambda_i.
    bound = 0.5 * np.finfo(float).eps * omega2[-1] / dense**2
    assert np.all(np.abs(modes.omega / dense - 1.0) <= bound)


def test_solve_is_reproducible(small_beam):
    R = small_beam.rigid_body_modes()
    a = free_free_modes(small_beam.K, small_beam.M, R, n_modes=5)
    b = free_free_modes(small_beam.K, small_beam.M, R, n_modes=5)
    assert_allclose(a.shapes, b.shapes, rtol=0, atol=0)


def test_a_constrained_body_is_refused(small_beam):
    K = small_beam.K.tolil()
    K[2, 2] += 1.0e6  # a vertical spring to ground at node 0
    with pytest.raises(ValueError, match="null space"):
        free_free_modes(K.tocsr(), small_beam.M, small_beam.rigid_body_modes(), n_modes=3)


def test_a_non_negative_shift_is_refused(small_beam):
    with pytest.raises(ValueError, match="shift must be negative"):
        free_free_modes(small_beam.K, small_beam.M, small_beam.rigid_body_modes(), shift=0.0)


def test_too_many_modes_are_refused(small_beam):
    with pytest.raises(ValueError, match="n_modes"):
        free_free_modes(small_beam.K, small_beam.M, small_beam.rigid_body_modes(), n_modes=10**6)


def test_mass_orthonormalise_keeps_the_span_and_orthonormalises():
    rng = np.random.default_rng(1)
    A = rng.standard_normal((30, 30))
    M = sp.csr_array(A @ A.T + 30 * np.eye(30))
    V = rng.standard_normal((30, 4))
    Q = mass_orthonormalise(V, M)
    assert_allclose(Q.T @ (M @ Q), np.eye(4), atol=1e-12)
    # same span: V = Q (Q^T M V)
    assert_allclose(Q @ (Q.T @ (M @ V)), V, atol=1e-10)


def test_rigid_body_modes_rotate_points_about_the_centre():
    nodes = np.array([[1.0, 2.0, 3.0]])
    R = rigid_body_modes(nodes, centre=(1.0, 0.0, 0.0))
    # rotation about z by 1 rad moves (0, 2, 3) relative to the centre by z x p = (-2, 0, 0)
    assert_allclose(R[:3, 5], [-2.0, 0.0, 0.0])
    assert_allclose(R[3:, 5], [0.0, 0.0, 1.0])
    assert_allclose(R[:3, 3], [0.0, -3.0, 2.0])  # x cross (0, 2, 3)


def test_modal_mass_of_a_bending_mode_is_a_quarter_of_the_body_mass(solved):
    model, modes = solved
    masses, units = modal_mass_at_unit_displacement(modes.shapes)
    # Free-free Euler-Bernoulli: integral of Y^2 over L is L with Y(0) = 2 (the closed-form
    # property used by both papers), so unit end deflection gives m L / 4 = 6500 kg; 40
    # elements reproduce it to the discretisation error of the shape, about 1e-6.
    first = mode_labels(model.K, modes.shapes).index("1st vertical bending")
    assert units[first] == "kg"
    assert masses[first] == pytest.approx(26000.0 / 4, rel=1e-5)


@pytest.mark.parametrize("solver", ["cholmod", "pardiso"])
def test_each_factorisation_gives_the_modes_of_superlu(small_beam, solver):
    if solver == "cholmod":
        pytest.importorskip("sksparse.cholmod", reason="scikit-sparse (the 'cholmod' extra)")
    elif mkl_runtime() is None:
        pytest.skip("the MKL runtime is not installed")
    R = small_beam.rigid_body_modes()
    a = free_free_modes(small_beam.K, small_beam.M, R, n_modes=8, solver=solver)
    b = free_free_modes(small_beam.K, small_beam.M, R, n_modes=8, solver="superlu")
    assert (a.solver, b.solver) == (solver, "superlu")
    # two factorisations of the same SPD matrix; converged Lanczos to 1e-12 on 246 DOF
    assert_allclose(a.omega, b.omega, rtol=1e-11)


def test_an_unknown_solver_is_refused(small_beam):
    with pytest.raises(ValueError, match="solver must be one of"):
        free_free_modes(small_beam.K, small_beam.M, small_beam.rigid_body_modes(), solver="mumps")
