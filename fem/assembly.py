"""Assembly of element matrices into global sparse matrices.

:func:`assemble` sums any element matrices through a COO matrix. For the K and M of one mesh,
:func:`block_pattern` finds the node-block sparsity once (from node pairs, 36 times fewer than
DOF pairs) and :func:`scatter_elements` adds element matrices into its data with a
``bincount``, with no sort of the DOF pairs, a block of elements at a time, so the element
matrices of a whole mesh need never be held at once; :func:`pattern_matrix` makes the matrix.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

__all__ = [
    "BlockPattern",
    "assemble",
    "block_pattern",
    "pattern_matrix",
    "scatter_elements",
]


def assemble(element_matrices, element_dofs, n_dof):
    """Sum element matrices into one global sparse matrix.

    Parameters
    ----------
    element_matrices : (n_elements, n_dof_e, n_dof_e) float
    element_dofs : (n_elements, n_dof_e) int
        Global DOF numbers of each element, from :func:`fem.dofs.dof_map`.
    n_dof : int
        Number of global DOF.

    Returns
    -------
    (n_dof, n_dof) scipy.sparse.csr_array
        Duplicates summed, exact zeros dropped.
    """
    n_elements, n_dof_e = element_dofs.shape
    rows = np.repeat(element_dofs, n_dof_e, axis=1).ravel()
    cols = np.tile(element_dofs, (1, n_dof_e)).ravel()
    A = sp.coo_array(
        (np.asarray(element_matrices).ravel(), (rows, cols)), shape=(n_dof, n_dof)
    ).tocsr()
    A.eliminate_zeros()  # structural zeros of the element blocks cost matvec and fill time
    return A


@dataclass(frozen=True)
class BlockPattern:
    """Sparsity of a matrix of full node blocks, and where element matrices go in it.

    Every pair of nodes that share an element couples through a full ``d x d`` block
    (``d`` DOF per node); the CSR arrays are those of the assembled matrix before its exact
    zeros are dropped.

    Attributes
    ----------
    n_dof : int
    indptr : (n_dof + 1,) int64
    indices : (nnz,) int32
        Columns, sorted within each row.
    blocks : tuple of (n_elements, n_nodes_e, n_nodes_e) int64
        For each connectivity, the block number of every pair of its element's nodes.
    block_start : (n_blocks, d, d) int32
        Position in the CSR data of every entry of every block.
    diagonal : (n_dof,) int32
        Position in the CSR data of every diagonal entry.
    """

    n_dof: int
    indptr: np.ndarray
    indices: np.ndarray
    blocks: tuple
    block_start: np.ndarray
    diagonal: np.ndarray


def block_pattern(connectivities, n_nodes, dofs_per_node=6):
    """The node-block pattern of elements of one or more kinds on the same nodes.

    Parameters
    ----------
    connectivities : sequence of (n_elements, n_nodes_e) int
        Node numbers of each element, one array per element kind (quads, triangles, beams).
    n_nodes : int
    dofs_per_node : int

    Returns
    -------
    BlockPattern
        Each node couples at least with itself, so every diagonal entry is in the pattern.
    """
    d = dofs_per_node
    connectivities = [np.asarray(c, dtype=np.int64) for c in connectivities]
    keys = [np.arange(n_nodes, dtype=np.int64) * (n_nodes + 1)]
    for c in connectivities:
        keys.append((c[:, :, None] * n_nodes + c[:, None, :]).ravel())
    unique, inverse = np.unique(np.concatenate(keys), return_inverse=True)
    node_rows, node_cols = np.divmod(unique, n_nodes)
    per_row = np.bincount(node_rows, minlength=n_nodes)
    node_indptr = np.concatenate([[0], np.cumsum(per_row)])
    rank = np.arange(len(unique)) - node_indptr[node_rows]
    n_dof = d * n_nodes
    indptr = np.concatenate([[0], np.cumsum(np.repeat(d * per_row, d))])
    if indptr[-1] >= 2**31:
        raise ValueError(f"{indptr[-1]} nonzeros exceed 32-bit indices")
    within = np.arange(d)
    block_start = (indptr[d * node_rows[:, None, None] + within[:, None]]
                   + d * rank[:, None, None] + within).astype(np.int32)
    indices = np.empty(indptr[-1], dtype=np.int32)
    indices[block_start] = (d * node_cols[:, None, None] + within).astype(np.int32)
    blocks, offset = [], n_nodes
    for c in connectivities:
        size = c.shape[1] ** 2 * len(c)
        blocks.append(inverse[offset:offset + size].reshape(len(c), c.shape[1], c.shape[1]))
        offset += size
    diagonal = block_start[inverse[:n_nodes]][:, within, within].ravel()
    return BlockPattern(n_dof=n_dof, indptr=indptr, indices=indices, blocks=tuple(blocks),
                        block_start=block_start, diagonal=diagonal)


def scatter_elements(pattern, kind, start, matrices, data):
    """Add the matrices of consecutive elements of one kind into CSR data of the pattern.

    Parameters
    ----------
    pattern : BlockPattern
    kind : int
        Index of the connectivity in ``pattern.blocks``.
    start : int
        Number of the first of these elements in that connectivity.
    matrices : sequence of (n, n_dof_e, n_dof_e) float
        Their matrices (e.g. stiffness and mass), DOF node by node as
        :func:`fem.dofs.dof_map`.
    data : sequence of (nnz,) float
        One CSR data array per matrix, summed into in place.
    """
    n = len(matrices[0])
    blocks = pattern.blocks[kind][start:start + n]
    where = pattern.block_start[blocks].transpose(0, 1, 3, 2, 4).ravel()  # (n, a, c, b, c')
    low, high = int(where.min()), int(where.max()) + 1  # consecutive elements: a narrow band
    where = (where - low).astype(np.intp)
    for values, out in zip(matrices, data, strict=True):
        out[low:high] += np.bincount(where, weights=np.asarray(values).ravel(),
                                     minlength=high - low)


def pattern_matrix(pattern, data):
    """The CSR matrix of a pattern's data, exact zeros dropped (as :func:`assemble`).

    The pattern's arrays are copied first: dropping the zeros works in place.
    """
    A = sp.csr_array((data, pattern.indices.copy(), pattern.indptr.copy()),
                     shape=(pattern.n_dof,) * 2)
    A.eliminate_zeros()  # structural zeros of the element blocks cost matvec and fill time
    return A
