r"""Free-free modes computed by another FE code, completed and normalised on this model.

Another code (CalculiX, from the deck carbody reads) gives each mode's translations at the
shell nodes. carbody's shell nodes also have three rotations, which the reduction's residual
modes and the viewer use; they follow from the translations ``u`` by static condensation on
this model's stiffness, the rotations that make the strain energy least for the given ``u``:

.. math:: K_{\theta\theta}\,\theta = -K_{\theta u}\,u

(Guyan's reduction; ``K_thth`` is positive definite thanks to the drilling stiffness). Each
completed shape is then made M-orthogonal to this model's rigid-body modes and mass-normalised
with this model's M, so the reduction sees the same normalisation as for its own modes. What
the normalisation changed (the other code's mass matrix against this one's) and how far the
completed shapes are from M-orthogonal are reported.
"""

import dataclasses

import numpy as np

from .eigen import Modes, mass_orthonormalise, shift_invert_solver

__all__ = ["ExternalModes", "modes_from_translations"]


@dataclasses.dataclass(frozen=True)
class ExternalModes:
    """Modes of another code on this model.

    Attributes
    ----------
    modes : fem.eigen.Modes
        ``solver`` is ``"external"``.
    modal_mass : (m,) float
        ``u^T M u`` of each completed shape before normalisation, with the other code's own
        normalisation (1 for a code that mass-normalises).
    orthogonality : float
        Largest ``|phi_i^T M phi_j|``, i != j, of the normalised shapes.
    """

    modes: Modes
    modal_mass: np.ndarray
    orthogonality: float


def modes_from_translations(K, M, rigid_body_modes, frequency_hz, translations, solver="auto"):
    """Full, mass-normalised mode shapes from the translations of another code's modes.

    Parameters
    ----------
    K, M : (6 n, 6 n) sparse
        This model's stiffness and mass.
    rigid_body_modes : (6 n, 6) float
        This model's (mass-orthonormalised here).
    frequency_hz : (m,) float
        The elastic modes' frequencies, ascending.
    translations : (m, n, 3) float
        Their translations at this model's nodes, in its order.
    solver : str
        The factorisation of ``K_thth`` (fem.eigen.shift_invert_solver).

    Returns
    -------
    ExternalModes
    """
    frequency_hz = np.asarray(frequency_hz, float)
    translations = np.asarray(translations, float)
    m, n = translations.shape[:2]
    if K.shape[0] != 6 * n:
        raise ValueError(f"translations: {n} nodes for a model of {K.shape[0] // 6}")
    dof = np.arange(6 * n).reshape(n, 6)
    t, r = dof[:, :3].ravel(), dof[:, 3:].ravel()
    K_r = K.tocsr()[r]  # the rotations' rows
    u = translations.reshape(m, 3 * n).T  # (3 n, m)
    solve, _ = shift_invert_solver(K_r[:, r], solver)
    shapes = np.zeros((6 * n, m))
    shapes[t] = u
    shapes[r] = -np.asarray(solve(np.asarray(K_r[:, t] @ u)), float).reshape(3 * n, m)
    R = mass_orthonormalise(np.asarray(rigid_body_modes, float), M)
    shapes -= R @ (R.T @ (M @ shapes))
    mass = np.einsum("ij,ij->j", shapes, M @ shapes)
    shapes /= np.sqrt(mass)
    gram = shapes.T @ (M @ shapes)
    off = np.abs(gram - np.diag(np.diag(gram))).max() if m > 1 else 0.0
    modes = Modes(omega=2.0 * np.pi * frequency_hz, shapes=shapes, rigid_body_shapes=R,
                  solver="external")
    return ExternalModes(modes=modes, modal_mass=mass, orthogonality=float(off))
