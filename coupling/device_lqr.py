"""Wang et al. 2022's LQR of the underframe device force: plant, design and its checks.

The force acts across device 1 (up on the carbody, down on the device); the regulator weighs
the outputs of its eq. (26), :data:`LQR_OUTPUTS`: the rigid-body bounce z_b'', the pitch
theta_b'' and the device's z_3''. :func:`lqr_device_design` accepts a design when the Riccati
residual and the closed loop pass their checks (docs/control.md); the functions take vehicle
matrices (coupling.vehicle.vehicle_matrices), no configuration.
"""

from dataclasses import dataclass

import numpy as np

from .control import lqr, output_weights, riccati_residual
from .state_space import (
    bounce_acceleration,
    device_acceleration,
    pitch_acceleration,
    vehicle_state_space,
)

__all__ = ["LQR_OUTPUTS", "DeviceDesign", "lqr_device_design", "lqr_device_gain",
           "lqr_device_plant"]

# Wang et al. 2022 eq. (26): y = [z_b'', theta_b'', z_3''], z_b'' the rigid-body bounce (eq. (8))
LQR_OUTPUTS = (bounce_acceleration(), pitch_acceleration(), device_acceleration(0))


def lqr_device_plant(matrices):
    """Wang et al. 2022's LQR plant: force across device 1, the outputs of its eq. (26).

    The outputs are ``LQR_OUTPUTS``: the rigid-body bounce acceleration z_b'' (the rigid-body-mode
    coordinate at the centre of mass, no elastic modes, on a beam or an FE carbody alike), the
    pitch acceleration theta_b'' and the device acceleration z_3''.
    """
    return vehicle_state_space(matrices, LQR_OUTPUTS, matrices.actuator_matrix("device", [0]))


@dataclass(frozen=True)
class DeviceDesign:
    """An LQR design of the device force and the checks it passed.

    Attributes
    ----------
    gain : (1, n) float, N per state unit
        ``F = -gain x`` (F up on the carbody, down on the device).
    riccati_residual : float
        Relative residual of the Riccati equation (:func:`coupling.control.riccati_residual`),
        accepted up to 1e-8.
    max_real_eigenvalue : float, 1/s
        Largest real part of the closed-loop eigenvalues, negative.
    R : float, 1/N^2
        The input weight of the design.
    """

    gain: np.ndarray
    riccati_residual: float
    max_real_eigenvalue: float
    R: float


def lqr_device_design(matrices, weights, form="paper", input_weight=0.0, plant=None):
    """LQR design of Wang et al. 2022's force across device 1 for output weights (q1, q2, q3).

    The design is accepted when the Riccati residual is at most 1e-8 (relative) and the closed
    loop is stable, and refused otherwise, however small R is: Table 2's weights at 200 and
    230 km/h give R ~ 2e-14 1/N^2 and designs that pass both checks (docs/control.md). The
    generic estimate of the gain's rounding error (``gain_rtol`` of :func:`coupling.control.lqr`)
    is not applied: it is dominated by the block of S of the pitch weight, which the force at
    mid-body cannot move, and is invariant to scaling the force or normalising R.

    Parameters
    ----------
    matrices : VehicleMatrices
    weights : (3,) float
        ``(q1, q2, q3)`` of eqs. (28)-(30).
    form : {"paper", "correct"}
        Without (as printed) or with the cross term (coupling.control.output_weights).
    input_weight : float, 1/N^2
        Added to R; 0 for none.
    plant : StateSpace, optional
        :func:`lqr_device_plant` of ``matrices``, built if not given.

    Returns
    -------
    DeviceDesign

    Raises
    ------
    ControlError
        Naming the failed check and its value: the Riccati residual, a closed-loop eigenvalue
        not in the open left half plane, or no stabilising solution at all (e.g. the correct
        form without an input weight: an invariant zero at s = 0).
    """
    plant = lqr_device_plant(matrices) if plant is None else plant
    Q, R, N = output_weights(plant.C, plant.D_control, np.asarray(weights, float), form=form,
                             input_weight=input_weight or None)
    K, S, E = lqr(plant.A, plant.B_control, Q, R, N, gain_rtol=np.inf)
    return DeviceDesign(K, riccati_residual(plant.A, plant.B_control, Q, R, N, S),
                        float(E.real.max()), float(R[0, 0]))


def lqr_device_gain(matrices, weights, form="paper", input_weight=0.0, plant=None):
    """The (1, n) gain of :func:`lqr_device_design` (same arguments and errors)."""
    return lqr_device_design(matrices, weights, form, input_weight, plant).gain
