"""Vehicles for the coupling tests: Wang et al. 2022's (its Table 1) built by hand."""

import functools

from coupling.parameters import Bogie, Device, Suspension, Vehicle, beam_modal_carbody

PT = Device(x=12.25, mass=4500.0, stiffness=1.5e6, damping=1.0e5)
PIB = Device(x=12.25, mass=4500.0, stiffness=160798.0, damping=8000.0, inertance=2080.0)


def wang2022_vehicle(device=PIB, n_modes=2, normalisation="paper", primary_stiffness=2.0e6,
                     frequencies_hz=(12.3, 17.0)):
    """Wang et al. 2022's vehicle: 29 t body, 12.3 and 17 Hz bending, bogies at 12.25 -/+ 8.75 m."""
    body = beam_modal_carbody(
        29000.0, 1.42e6, 24.5, n_modes, frequencies_hz=frequencies_hz[:n_modes],
        damping_ratios=0.015, normalisation=normalisation,
    )
    bogies = tuple(
        Bogie(x=12.25 + s * 8.75, mass=2200.0, pitch_inertia=1200.0, half_wheelbase=1.25,
              primary=Suspension(primary_stiffness, 2.0e4), secondary=Suspension(2.6e5, 2.0e4))
        for s in (-1.0, 1.0)
    )
    return Vehicle(body, bogies, () if device is None else (device,))


@functools.lru_cache
def saib_loop():
    """Wang et al. 2022's SAIB at 350 km/h: vehicle, open loop, LQR gain and stroke-rate row.

    The open loop has the mid-body acceleration, the device stroke and its rate as outputs and
    the force across the device as input; the gain is the paper's Table 2 design (350 km/h);
    ``V`` is the state row of the stroke rate (the actuator's relative velocity).
    """
    from coupling.device_lqr import lqr_device_gain
    from coupling.state_space import (
        acceleration,
        device_stroke,
        device_stroke_rate,
        vehicle_state_space,
    )
    from coupling.vehicle import vehicle_matrices
    from studies.papers import WANG2022

    v = wang2022_vehicle(PIB)
    m = vehicle_matrices(v)
    system = vehicle_state_space(m, [acceleration(12.25), device_stroke(0), device_stroke_rate(0)],
                                 m.actuator_matrix("device", [0]))
    gain = lqr_device_gain(m, WANG2022["weights"]["SAIB"][-1])
    return v, system, gain, system.C[[2]]
