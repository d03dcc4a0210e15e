"""Block-pattern assembly against the plain COO sum of the same element matrices."""

import numpy as np
import pytest
import scipy.sparse as sp
from numpy.testing import assert_allclose

from fem.assembly import assemble, block_pattern, pattern_matrix, scatter_elements
from fem.dofs import dof_map


@pytest.fixture
def mixed_mesh():
    """Quads, triangles and two-node beams on 40 nodes, random element matrices."""
    rng = np.random.default_rng(3)
    kinds = [rng.integers(0, 40, size=(n, k)) for n, k in ((25, 4), (15, 3), (10, 2))]
    kinds = [np.array([rng.permutation(40)[:c.shape[1]] for _ in c]) for c in kinds]
    matrices = [rng.standard_normal((len(c), 6 * c.shape[1], 6 * c.shape[1])) for c in kinds]
    matrices[0][:, 2, 7] = 0.0  # a structural zero that must stay out of the result
    return kinds, matrices


def block_sum(pattern, matrices, diagonal, chunk):
    """Scatter every kind's matrices ``chunk`` elements at a time, add the diagonal."""
    data = np.zeros(len(pattern.indices))
    for kind, m in enumerate(matrices):
        for start in range(0, len(m), chunk):
            scatter_elements(pattern, kind, start, [m[start:start + chunk]], [data])
    data[pattern.diagonal] += diagonal
    return pattern_matrix(pattern, data)


def coo_sum(kinds, matrices, n_dof):
    return sum(assemble(m, dof_map(c), n_dof) for c, m in zip(kinds, matrices, strict=True))


def test_block_assembly_equals_the_coo_sum(mixed_mesh):
    kinds, matrices = mixed_mesh
    pattern = block_pattern(kinds, 40)
    diagonal = np.arange(240.0)
    A = block_sum(pattern, matrices, diagonal, chunk=4)
    reference = coo_sum(kinds, matrices, 240) + sp.diags_array(diagonal)
    # the same sums of the same numbers in another order: round-off of a few terms of size 1
    assert_allclose(A.toarray(), reference.toarray(), atol=1e-14)
    assert A.has_sorted_indices
    A.check_format(full_check=True)


def test_scattering_two_matrices_at_once_leaves_the_pattern_intact(mixed_mesh):
    kinds, matrices = mixed_mesh
    pattern = block_pattern(kinds, 40)
    indices, indptr = pattern.indices.copy(), pattern.indptr.copy()
    first, second = np.zeros(len(indices)), np.zeros(len(indices))
    for kind, m in enumerate(matrices):
        scatter_elements(pattern, kind, 0, (m, 2.0 * m), (first, second))
    A, B = pattern_matrix(pattern, first), pattern_matrix(pattern, second)
    assert_allclose(B.toarray(), 2.0 * A.toarray(), rtol=1e-15)
    np.testing.assert_array_equal(pattern.indices, indices)
    np.testing.assert_array_equal(pattern.indptr, indptr)


def test_every_diagonal_entry_is_in_the_pattern():
    # node 2 belongs to no element: its diagonal still takes a lumped mass
    pattern = block_pattern([np.array([[0, 1]])], 3)
    A = block_sum(pattern, [np.ones((1, 12, 12))], np.full(18, 5.0), chunk=1)
    assert_allclose(A.diagonal(), np.r_[np.full(12, 6.0), np.full(6, 5.0)])
