r"""Modal assurance criterion (MAC) and the pairing of two mode sets by it.

For mode shapes :math:`a` and :math:`b` sampled at the same degrees of freedom

.. math:: \mathrm{MAC}(a, b) = \frac{|a^T b|^2}{(a^T a)(b^T b)} \in [0, 1],

1 for shapes that differ only by a factor (sign and normalisation do not matter), 0 for
orthogonal ones (Allemang and Brown 1982; Allemang, "The modal assurance criterion - twenty
years of use and abuse", Sound and Vibration 37(8), 2003). :func:`match_modes` pairs each mode of
one set with a distinct mode of the other so that the MAC summed over the pairs is largest
(the assignment problem, ``scipy.optimize.linear_sum_assignment``), so two close modes that
changed order are paired crosswise instead of each with the other's shape.
"""

import numpy as np
from scipy.optimize import linear_sum_assignment

__all__ = ["match_modes", "modal_assurance_criterion"]


def modal_assurance_criterion(A, B):
    """MAC of every shape of ``A`` with every shape of ``B``.

    Parameters
    ----------
    A : (n, m_a) float
        Shapes as columns, sampled at n degrees of freedom.
    B : (n, m_b) float
        Shapes at the same degrees of freedom, in the same units.

    Returns
    -------
    (m_a, m_b) float
        In [0, 1]; 0 where a shape is zero.
    """
    A, B = np.asarray(A, float), np.asarray(B, float)
    if A.ndim != 2 or B.ndim != 2 or A.shape[0] != B.shape[0]:
        raise ValueError(f"A and B: expected (n, m) arrays with the same n, got {A.shape} "
                         f"and {B.shape}")
    norms = np.outer(np.einsum("ij,ij->j", A, A), np.einsum("ij,ij->j", B, B))
    cross = (A.T @ B) ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        mac = np.where(norms > 0.0, cross / np.where(norms > 0.0, norms, 1.0), 0.0)
    return np.clip(mac, 0.0, 1.0)


def match_modes(A, B):
    """Pair the shapes of ``A`` with distinct shapes of ``B``, largest total MAC.

    Parameters
    ----------
    A : (n, m_a) float
    B : (n, m_b) float

    Returns
    -------
    partner : (m_a,) int
        Column of ``B`` paired with each column of ``A``; -1 where ``B`` has too few columns.
    mac : (m_a,) float
        MAC of each pair (0 where unpaired).
    """
    M = modal_assurance_criterion(A, B)
    rows, cols = linear_sum_assignment(M, maximize=True)
    partner = np.full(M.shape[0], -1)
    partner[rows] = cols
    mac = np.zeros(M.shape[0])
    mac[rows] = M[rows, cols]
    return partner, mac
