"""MKL PARDISO's Cholesky through ctypes, checked against scipy's sparse LU."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.testing import assert_allclose

from fem.pardiso import PardisoCholesky, mkl_runtime

pytestmark = pytest.mark.skipif(mkl_runtime() is None, reason="the MKL runtime is not installed")


@pytest.fixture
def laplacian():
    """A 2-D five-point Laplacian plus a small shift: SPD, 900 unknowns."""
    one = sp.diags_array([-1.0, 2.0, -1.0], offsets=[-1, 0, 1], shape=(30, 30))
    eye = sp.eye_array(30)
    return sp.csr_array(sp.kron(one, eye) + sp.kron(eye, one) + 1e-3 * sp.eye_array(900))


def test_solves_equal_scipy_for_one_and_many_right_hand_sides(laplacian):
    factor = PardisoCholesky(laplacian)
    rng = np.random.default_rng(0)
    b, B = rng.standard_normal(900), rng.standard_normal((900, 5))
    lu = spla.splu(sp.csc_array(laplacian))
    # two direct solves of a matrix of 2-norm condition 371: agree to 1e-12
    assert_allclose(factor(b), lu.solve(b), rtol=1e-12, atol=1e-12)
    assert_allclose(factor(B), lu.solve(B), rtol=1e-12, atol=1e-12)
    assert factor.factor_nonzeros > laplacian.nnz // 2
    assert factor.peak_memory > 0


def test_a_solve_under_a_thread_limit_is_still_right(laplacian):
    # threadpoolctl limits MKL to one thread during ARPACK's loop; the factor was made with all
    threadpoolctl = pytest.importorskip("threadpoolctl")
    factor = PardisoCholesky(laplacian)
    b = np.random.default_rng(1).standard_normal(900)
    with threadpoolctl.threadpool_limits(limits=1, user_api="blas"):
        x = factor(b)
    assert np.linalg.norm(laplacian @ x - b) <= 1e-12 * np.linalg.norm(b)


def test_an_indefinite_matrix_is_refused(laplacian):
    with pytest.raises(np.linalg.LinAlgError, match="not positive definite"):
        PardisoCholesky(laplacian - 0.5 * sp.eye_array(900))


def test_a_wrong_right_hand_side_is_refused(laplacian):
    with pytest.raises(ValueError, match="b has 899 rows, the matrix 900"):
        PardisoCholesky(laplacian)(np.ones(899))
