"""Block shift-invert Lanczos against ARPACK, on bodies whose pairs are exact by symmetry.

A square tube bends alike in y and z, a square free plate has the (2, 0) and (0, 2) plate
modes' combinations and its other symmetric pairs: the frequencies of each pair agree to
rounding, so a solver that misses one of a pair, or any mode below the last one asked for, is
seen. The reference is ARPACK (scipy's eigsh, shift-invert, one vector at a time) on the same
matrices: the two must agree to 1e-8 relative, the tolerance asked of the solver, although
both reach about 1e-12. The checks of the result are those of free_free_modes: M-orthonormal
vectors (to 1e-8), M-orthogonal to the rigid-body modes, and residuals reported from K and M.
"""

import numpy as np
import pytest
import scipy.sparse as sp

from fem.block_lanczos import block_lanczos
from fem.eigen import DEFAULT_SHIFT, free_free_modes, mass_orthonormalise, shift_invert_solver
from fem.plate_meshes import rectangle_quads
from fem.properties import plate_section
from fem.shell import shell_model
from fem.shell_carbody import extruded_carbody
from fem.shell_mesh import ShellMesh

STEEL = plate_section(2.1e11, 0.3, 7850.0, 0.004)


def square_tube():
    mesh = extruded_carbody(6.0, 2.0, 2.0, element_size=0.25)
    return shell_model(mesh, {g: STEEL for g in mesh.group_names})


def square_plate():
    nodes, quads = rectangle_quads(10.0, 10.0, 12, 12)
    mesh = ShellMesh(nodes=nodes, quads=quads, triangles=np.zeros((0, 3), int),
                     quad_groups=np.zeros(len(quads), int),
                     triangle_groups=np.zeros(0, int), group_names=("plate",))
    return shell_model(mesh, {"plate": plate_section(2.1e11, 0.3, 7850.0, 0.05)})


def both(model, n_modes):
    rigid = model.rigid_body_modes()
    arpack = free_free_modes(model.K, model.M, rigid, n_modes=n_modes, method="arpack")
    block = free_free_modes(model.K, model.M, rigid, n_modes=n_modes, method="block")
    return arpack, block


@pytest.fixture(scope="module")
def tube():
    return square_tube()


@pytest.mark.parametrize("build", [square_tube, square_plate], ids=["square tube", "plate"])
def test_block_lanczos_finds_every_mode_arpack_finds(build):
    model = build()
    arpack, block = both(model, 20)
    np.testing.assert_allclose(block.omega, arpack.omega, rtol=1e-8)
    pairs = np.flatnonzero(np.diff(arpack.omega) < 1e-8 * arpack.omega[1:])
    assert len(pairs) >= 2, "the body should have exact pairs for the test to mean anything"


def test_the_vectors_are_m_orthonormal_and_free_of_rigid_motion(tube):
    arpack, block = both(tube, 22)
    M = sp.csr_array(tube.M)
    gram = block.shapes.T @ (M @ block.shapes)
    assert np.max(np.abs(gram - np.eye(22))) < 1e-8
    assert np.max(np.abs(block.rigid_body_shapes.T @ (M @ block.shapes))) < 1e-8
    # the lowest k modes, k not splitting a pair, span ARPACK's space: every principal angle
    # is zero (cosines 1). ARPACK's vectors of an exact pair come out M-orthogonal only to
    # about 3e-4, so they are orthonormalised first; 1e-6 is the square root of the
    # eigenvalues' 1e-12 agreement
    w = arpack.omega
    k = max(i for i in range(1, 22) if w[i] - w[i - 1] > 1e-6 * w[i])
    reference = mass_orthonormalise(arpack.shapes[:, :k], M)
    cosines = np.linalg.svd(reference.T @ (M @ block.shapes[:, :k]), compute_uv=False)
    np.testing.assert_allclose(cosines, 1.0, atol=1e-6)


def test_residuals_are_reported_from_k_and_m(tube):
    K, M = sp.csr_array(tube.K), sp.csr_array(tube.M)
    R = mass_orthonormalise(tube.rigid_body_modes(), M)
    solve, _ = shift_invert_solver(K - DEFAULT_SHIFT * M)
    found = block_lanczos(K, M, solve, 10, DEFAULT_SHIFT, deflation=R, block_size=6)
    phi, lam = found.vectors, found.eigenvalues
    direct = np.linalg.norm(K @ phi - (M @ phi) * lam, axis=0) / np.linalg.norm(K @ phi, axis=0)
    # both at rounding level (1e-10 to 5e-9), where the order of the arithmetic changes the
    # value by up to a third: the same to a factor 2, and below 1e-8
    assert np.all(direct < 1e-8)
    np.testing.assert_allclose(found.residuals, direct, rtol=0.5)
    # no worse than ARPACK's own vectors of the same modes (the same relative measure)
    arpack = free_free_modes(K, M, tube.rigid_body_modes(), n_modes=10)
    phi_a, lam_a = arpack.shapes, arpack.omega**2
    theirs = (np.linalg.norm(K @ phi_a - (M @ phi_a) * lam_a, axis=0)
              / np.linalg.norm(K @ phi_a, axis=0))
    assert np.all(found.residuals <= 10 * np.maximum(theirs, 1e-9)), (found.residuals, theirs)
    assert found.blocks * found.block_size >= 10 + 6


def test_an_eigenvalue_repeated_as_often_as_the_block_size_is_found_every_time():
    # twenty eigenvalues, each 6 times (a diagonal pencil, exact): a block of 6 holds all six
    # copies, so the lowest 14 are six 1's, six 4's and two 9's. One-vector Lanczos finds
    # the copies of an exact multiple eigenvalue only through rounding
    lam = np.repeat((np.arange(20.0) + 1.0) ** 2, 6)
    K, M = sp.diags(lam).tocsr(), sp.identity(120, format="csr")
    solve, _ = shift_invert_solver(sp.csc_array(K + M))
    found = block_lanczos(K, M, solve, 14, -1.0, block_size=6)
    np.testing.assert_allclose(found.eigenvalues, lam[:14], rtol=1e-12)


def test_too_few_blocks_is_an_error_not_a_wrong_answer(tube):
    K, M = sp.csr_array(tube.K), sp.csr_array(tube.M)
    solve, _ = shift_invert_solver(K - DEFAULT_SHIFT * M)
    with pytest.raises(RuntimeError, match="20 eigenpairs not converged in 2 blocks of 6"):
        block_lanczos(K, M, solve, 20, DEFAULT_SHIFT, block_size=6, max_blocks=2)


def test_an_unknown_method_is_refused(tube):
    with pytest.raises(ValueError, match="method must be one of"):
        free_free_modes(tube.K, tube.M, tube.rigid_body_modes(), n_modes=4, method="lobpcg")
