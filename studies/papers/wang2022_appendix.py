r"""Wang et al. 2022's model as its authors built it: the appendix matrices and the printed gains.

The pipeline (coupling.vehicle) assembles the vehicle from its components, so the typos of the
paper's appendix do not enter it. This module transcribes instead the paper's own 9-DOF model,
``Z = [z_b, theta_b, q_3, q_4, z_1, theta_1, z_2, theta_2, z_3]``, to reproduce the feedback
gains it prints (appendix, eq. (A5)):

- the mode-shape constants ``Y_i(l_j)`` of eq. (2) with the approximate roots
  :math:`\lambda = (2n + 1)\pi/2` of eq. (6), n = 1, 2 (3 pi / 2 and 5 pi / 2, not the exact
  4.7300 and 7.8532), at :math:`l_1 = L/2 - l_b`, :math:`l_2 = L/2 + l_b`, :math:`l_3 = L/2`;
- M, C, K of eqs. (A1)-(A3) with the printed entries (:data:`MISPRINTS`);
- eq. (25): :math:`A = [0, I; -M^{-1} K, -M^{-1} C]`, :math:`B = [0; -M^{-1} B_1]` (the
  printed minus), :math:`B_1 = [1, 0, Y_3(l_3)/m_b, Y_4(l_3)/m_b, 0, 0, 0, 0, -1]^T`;
- eq. (26): y = the rows of z_b'' (rigid-body bounce), theta_b'' and z_3'' of
  :math:`A X + B U`; eqs. (29)-(32) with no cross term: :math:`Q = C_y^T Q_0 C_y`,
  :math:`R = D_y^T Q_0 D_y`, :math:`\bar K = R^{-1} B^T P`.

With Table 2's 350 km/h weights this gives the printed vector (A5) to 0.97 % or better in its ten
significant elements (docs/papers.md); the eight others are effectively zero
(:data:`EFFECTIVELY_ZERO`). Parameters: Table 1 (through the built-in ``wang2022``
configuration) and the device of section 3.
"""

from dataclasses import dataclass

import numpy as np

from coupling.control import lqr, output_weights
from coupling.state_space import StateSpace

from ..config import builtin_config
from ..models.vehicle import build_vehicle

__all__ = [
    "EFFECTIVELY_ZERO",
    "MISPRINTS",
    "PRINTED_GAIN_350",
    "STATES",
    "AppendixModel",
    "appendix_gain",
    "appendix_model",
    "mode_shape_constants",
]

STATES = ("z_b", "theta_b", "q_3", "q_4", "z_1", "theta_1", "z_2", "theta_2", "z_3")
# Wang et al. 2022, appendix eq. (A5), 350 km/h: the gain of F = -K X, X = [Z, Z']
PRINTED_GAIN_350 = np.array([
    -339416, -20.10, 2321958, 22692, -7845.81, 5.46e-13, -9317.41, -1.32e-12, 66604.88,
    -53674.12, 89.61, 172432.21, 60.58, -2439.07, 2.21e-15, -2454.62, -8.29e-15, 31107.24])
# Gains whose share of the RMS control force is below 1e-3 (on the vehicle at 350 km/h, 2e-4 at
# most, tests/test_wang2022_appendix.py): theta_b, q_4 and the bogie pitches, and their rates
EFFECTIVELY_ZERO = (1, 3, 5, 7, 10, 12, 14, 16)
# The appendix's entries that differ from the equations of motion (7)-(16), as the computation
# had them; each maps to its description (docs/papers.md, "The appendix gains")
MISPRINTS = {
    "mass_row_3": "(A1) row 3: b/m_b, 1 + b/m_b, 0, -b/m_b for b Y3/m_b, 1 + b Y3^2/m_b, "
                  "b Y3 Y4/m_b, -b Y3/m_b",
    "mass_row_4": "(A1) row 4: [0 0 0 1 0 0 0 0 0], without the inerter terms",
    "mass_row_9": "(A1) row 9, column 4: +b Y4(l3) for -b Y4(l3)",
    "modal_row_4": "(A2), (A3) row 4, columns 1-2: Y3 for Y4",
    "bogie_rows": "(A2), (A3) rows 5 and 7, columns 3-4: [Y3(l1), Y3(l2)] and [Y4(l1), Y4(l2)] "
                  "for [Y3(l1), Y4(l1)] and [Y3(l2), Y4(l2)]; (A3) row 7, column 3 with c_s "
                  "for k_s",
    "pitch_row_4": "(A3) row 2, column 4: (Y4(l1) + Y4(l2)) k_s + Y4(l3) k_3 for "
                   "(Y4(l1) - Y4(l2)) k_s l_b",
}


def mode_shape_constants(length, positions, lambdas=(1.5 * np.pi, 2.5 * np.pi)):
    r"""``Y_i(l_j)`` of Wang et al. 2022 eq. (2) for the roots ``lambdas``.

    .. math:: Y(x) = \cosh\beta x + \cos\beta x - \frac{\cosh\lambda - \cos\lambda}
              {\sinh\lambda - \sin\lambda} (\sinh\beta x + \sin\beta x),\quad \beta = \lambda / L

    (eq. (2) with the ``x`` its last bracket lacks, docs/papers.md row 3). With an approximate
    root the shape is not exactly symmetric: ``3 pi / 2`` gives ``Y_3(l_1) = 0.6920``,
    ``Y_3(l_2) = 0.6587``, where the exact root 4.7300 gives 0.6873 twice.

    Parameters
    ----------
    length : float, m
    positions : (n,) float, m
    lambdas : (n_modes,) float

    Returns
    -------
    (n_modes, n) float
    """
    lam = np.asarray(lambdas, float)[:, None]
    bx = lam / length * np.asarray(positions, float)[None, :]
    sigma = (np.cosh(lam) - np.cos(lam)) / (np.sinh(lam) - np.sin(lam))
    return np.cosh(bx) + np.cos(bx) - sigma * (np.sinh(bx) + np.sin(bx))


@dataclass(frozen=True)
class AppendixModel:
    """Wang et al. 2022's 9-DOF model as matrices: eqs. (17), (25) and (A1)-(A3).

    Attributes
    ----------
    M, C, K : (9, 9) float
        Rows 3 and 4 (the modal equations (10)-(11)) are divided by m_b, as printed.
    B1 : (9,) float
        Generalised force of F.
    Y3, Y4 : (3,) float
        Mode-shape constants at l_1, l_2, l_3.
    length : float, m
    E_k, E_c : (9, 4) float
        Generalised forces per m of each wheelset's profile and per m/s of its rate
        (eqs. (12)-(15), the matrix D of (A4)), front first.
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    B1: np.ndarray
    Y3: np.ndarray
    Y4: np.ndarray
    length: float

    E_k: np.ndarray
    E_c: np.ndarray

    def state_space(self):
        """``(A, B)`` of eq. (25), B with the printed minus: ``B = [0; -M^-1 B1]``."""
        Mi = np.linalg.inv(self.M)
        A = np.block([[np.zeros((9, 9)), np.eye(9)], [-Mi @ self.K, -Mi @ self.C]])
        return A, np.concatenate([np.zeros(9), -Mi @ self.B1])[:, None]

    def ride_system(self):
        """The model as a :class:`coupling.state_space.StateSpace` for ``studies.analyses.ride``.

        Inputs: the four wheelset profiles and their rates (eqs. (12)-(15)) and the force F
        with the paper's sign (B of :meth:`state_space`); output: the mid-body acceleration
        :math:`z_b'' + Y_3(l_3) q_3'' + Y_4(l_3) q_4''` (Tables 3 and 5).
        """
        Mi = np.linalg.inv(self.M)
        A, B = self.state_space()
        T = np.zeros(9)
        T[[0, 2, 3]] = [1.0, self.Y3[2], self.Y4[2]]
        TM = T @ Mi
        zeros = np.zeros((9, 4))
        return StateSpace(
            A=A, B_track=np.vstack([zeros, Mi @ self.E_k]),
            B_rate=np.vstack([zeros, Mi @ self.E_c]), B_control=B,
            C=np.concatenate([-TM @ self.K, -TM @ self.C])[None],
            D_track=(TM @ self.E_k)[None], D_rate=(TM @ self.E_c)[None],
            D_control=-(TM @ self.B1).reshape(1, 1),
            outputs=(f"acceleration at x = {self.length / 2:g} m",))


def appendix_model(misprints=tuple(MISPRINTS), lambdas=(1.5 * np.pi, 2.5 * np.pi), device=None):
    """Wang et al. 2022's appendix model with the named entries of :data:`MISPRINTS` as printed.

    ``misprints=()`` gives the matrices of the equations of motion (7)-(16), symmetric after
    multiplying rows 3 and 4 by m_b. Parameters from Table 1 and section 3 (SAIB device: 4500
    kg, 160 798 N/m, 8000 N s/m, 2080 kg).

    Parameters
    ----------
    misprints : sequence of str
        Keys of :data:`MISPRINTS`; all by default.
    lambdas : (2,) float
        Roots for the two elastic shapes (:func:`mode_shape_constants`).
    device : coupling.parameters.Device, optional
        The underframe device at mid-body; the configured SAIB base device by default.

    Returns
    -------
    AppendixModel
    """
    unknown = set(misprints) - set(MISPRINTS)
    if unknown:
        raise ValueError(f"misprints: unknown {sorted(unknown)}, allowed {sorted(MISPRINTS)}")
    vehicle = build_vehicle(builtin_config("wang2022"))
    body, bogie = vehicle.carbody, vehicle.bogies[0]
    device = vehicle.devices[0] if device is None else device
    mb, Ib, L = body.mass, body.pitch_inertia, body.length
    mt, It, lw = bogie.mass, bogie.pitch_inertia, bogie.half_wheelbase
    lb = L / 2 - bogie.x
    ks, cs = bogie.secondary.stiffness, bogie.secondary.damping
    kp, cp = bogie.primary.stiffness, bogie.primary.damping
    m3, k3, c3, b = device.mass, device.stiffness, device.damping, device.inertance
    Y3, Y4 = mode_shape_constants(L, [L / 2 - lb, L / 2 + lb, L / 2], lambdas)

    def suspension(s, s3, modal_diag, bogie_diag, bogie_pitch):
        """C or K of eqs. (A2)-(A3): secondary s per bogie, device s3, modal terms."""
        X = np.zeros((9, 9))
        for j, arm, row in ((0, lb, 4), (1, -lb, 6)):  # bogie 1 at l1 (arm +l_b), bogie 2
            T = np.zeros(9)  # carbody point over bogie j minus the bogie
            T[[0, 1, 2, 3, row]] = [1.0, arm, Y3[j], Y4[j], -1.0]
            X += s * np.outer(T, T)
        T = np.zeros(9)
        T[[0, 2, 3, 8]] = [1.0, Y3[2], Y4[2], -1.0]
        X += s3 * np.outer(T, T)
        X[2:4] /= mb  # the modal rows, divided by m_b as in eqs. (10)-(11)
        X[2, 2] += modal_diag[0]
        X[3, 3] += modal_diag[1]
        X[[4, 6], [4, 6]] += bogie_diag
        X[[5, 7], [5, 7]] += bogie_pitch
        return X

    C = suspension(cs, c3, 2 * body.damping_ratios * body.omega, 2 * cp, 2 * cp * lw**2)
    K = suspension(ks, k3, body.omega**2, 2 * kp, 2 * kp * lw**2)
    T = np.zeros(9)
    T[[0, 2, 3, 8]] = [1.0, Y3[2], Y4[2], -1.0]
    M = b * np.outer(T, T)
    M[2:4] /= mb
    M += np.diag([mb, Ib, 1.0, 1.0, mt, It, mt, It, m3])
    if "mass_row_3" in misprints:
        M[2] = [b / mb, 0, 1 + b / mb, 0, 0, 0, 0, 0, -b / mb]
    if "mass_row_4" in misprints:
        M[3] = np.eye(9)[3]
    if "mass_row_9" in misprints:
        M[8, 3] = b * Y4[2]
    if "modal_row_4" in misprints:
        for X, s, s3 in ((C, cs, c3), (K, ks, k3)):
            X[3, 0] = ((Y3[0] + Y3[1]) * s + Y3[2] * s3) / mb
            X[3, 1] = (Y3[0] - Y3[1]) * s * lb / mb
    if "bogie_rows" in misprints:
        C[4, 3], C[6, 2] = -Y3[1] * cs, -Y4[0] * cs
        K[4, 3], K[6, 2] = -Y3[1] * ks, -Y4[0] * cs
    if "pitch_row_4" in misprints:
        K[1, 3] = (Y4[0] + Y4[1]) * ks + Y4[2] * k3
    B1 = np.array([1.0, 0.0, Y3[2] / mb, Y4[2] / mb, 0.0, 0.0, 0.0, 0.0, -1.0])
    # the primary suspensions, eqs. (12)-(15): bounce k_p (z_w1 + z_w2), pitch l_w k_p (z_w1 -
    # z_w2) with the pitch of the pipeline (positive when the front rises)
    E = np.zeros((9, 4))
    for row, w in ((4, 0), (6, 2)):
        E[row, w:w + 2] = 1.0
        E[row + 1, w:w + 2] = [lw, -lw]
    return AppendixModel(M, C, K, B1, Y3, Y4, L, kp * E, cp * E)


def appendix_gain(weights, model=None):
    """The LQR gain of eqs. (26)-(32) on the appendix model, as the paper computes it.

    Parameters
    ----------
    weights : (3,) float
        ``(q1, q2, q3)`` of Table 2.
    model : AppendixModel, optional
        :func:`appendix_model` (all misprints) by default.

    Returns
    -------
    (18,) float
        ``K`` of ``F = -K X``, in the paper's sign (its B carries the printed minus).
    """
    model = appendix_model() if model is None else model
    A, B = model.state_space()
    rows = [9, 10, 17]  # z_b'', theta_b'', z_3'' (eq. (26))
    Q, R, N = output_weights(A[rows], B[rows], np.asarray(weights, float), form="paper")
    K, _, _ = lqr(A, B, Q, R, N, gain_rtol=np.inf)
    return K[0]
