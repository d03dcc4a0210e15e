"""Reproduction of Khadanga and Lee's Table III (``carbody reproduce khadanga``).

:func:`khadanga` compares the passive vehicle with its LQG active secondary suspension, on the
physical track or (``paper``) evaluated the way that reproduces the paper's Table III. What
reproduces and what does not is in docs/papers.md.
"""

from dataclasses import replace

import numpy as np

from coupling.control import (
    lqg,
    output_weights,
)
from coupling.ride import ride_study
from coupling.state_space import (
    acceleration,
    controller_gain,
    modal_acceleration,
    pitch_acceleration,
    secondary_deflection,
    secondary_deflection_rate,
    vehicle_state_space,
    with_controller_states,
    with_state_feedback,
)
from coupling.track import fra_spectrum, track_spectrum
from coupling.track_model import augment_with_track, stationary_rms, track_model
from coupling.vehicle import vehicle_matrices

from ..config import builtin_config
from ..models.vehicle import build_vehicle
from .reproduction import realisability

__all__ = ["KHADANGA", "KHADANGA_FORCE_WEIGHT", "KHADANGA_Q0", "KHADANGA_SENSOR_NOISE",
           "KHADANGA_TABLE3_SPEED", "khadanga", "khadanga_lqg", "khadanga_plant", "lqg_outputs"]

# Khadanga and Lee, Table III "RMS responses" (units and speed not stated; docs/papers.md
# reads them: the paper's own design model at 219.2 m/s, times one common factor)
KHADANGA = {
    "outputs": ["vertical acceleration", "pitching acceleration", "front suspension travel",
                "rear suspension travel"],
    "passive": [2.4569, 0.2810, 0.0278, 0.0264],
    "active": [2.0696, 0.2006, 0.0165, 0.0258],
    "improvement_percent": [16.0, 28.6, 40.6, 2.0],
}
# The speed (m/s) of the design model that reproduces Table III's passive row: the minimum of
# the spread of printed / computed over the four outputs (219.21 m/s), to the 0.1 m/s that
# the 4-digit pitch value resolves (docs/papers.md, "Table III").
KHADANGA_TABLE3_SPEED = 219.2
KHADANGA_DESIGN_OMEGA_R = 0.0206  # rad/m: the German Omega_r, so that a stable filter exists
KHADANGA_CONVENTIONS = ("physical", "paper")
# Our LQG weights (the paper gives none): outputs in m/s^2, rad/s^2, m, m; forces in N.
KHADANGA_Q0 = np.array([1.0, 100.0, 1.0e3, 1.0e3])
KHADANGA_FORCE_WEIGHT = 1.0e-9  # 1/N^2: 1 m/s^2 is worth about 30 kN of actuator force
KHADANGA_SENSOR_NOISE = np.array([1e-2, 1e-2, 1e-4, 1e-4]) ** 2  # intensities, (unit)^2 s


def lqg_outputs(vehicle):
    """Khadanga and Lee's LQG outputs: (performance, measured) lists of state-space outputs.

    Performance: mid-body and pitch accelerations, both secondary deflections (the regulator's
    cost); measured: the accelerations over both bogies and both secondary deflections.
    """
    length = vehicle.carbody.length
    bogie_x = [b.x for b in vehicle.bogies]
    performance = [acceleration(length / 2), pitch_acceleration(), secondary_deflection(0),
                   secondary_deflection(1)]
    measured = [acceleration(bogie_x[0]), acceleration(bogie_x[1]), secondary_deflection(0),
                secondary_deflection(1)]
    return performance, measured


def khadanga_plant(matrices, vertical="mid-body"):
    r"""Khadanga and Lee's plant: actuators across both secondary suspensions.

    Outputs: the performance and measured outputs of :func:`lqg_outputs`, then both
    secondary deflection rates. ``vertical="bounce"`` replaces the mid-body acceleration (row
    0) by the rigid bounce acceleration :math:`\ddot z_b`, without the bending part
    :math:`\sum_i Y_i(L/2)\,\ddot q_i`: the paper's "vertical acceleration", whose state
    (its Table III of state variables) keeps the bending coordinate apart from the rigid
    displacements of the body's ends.
    """
    if vertical not in ("mid-body", "bounce"):
        raise ValueError(f"vertical must be 'mid-body' or 'bounce', got {vertical!r}")
    vehicle = matrices.vehicle
    performance, measured = lqg_outputs(vehicle)
    n_modes = vehicle.carbody.n_modes
    outputs = performance + measured + [secondary_deflection_rate(0), secondary_deflection_rate(1)]
    plant = vehicle_state_space(matrices, outputs + [modal_acceleration(i) for i in range(n_modes)],
                                matrices.actuator_matrix("secondary"))
    W = np.eye(len(outputs), plant.C.shape[0])  # keep the outputs, drop the modal rows
    if vertical == "bounce":
        shapes = matrices.carbody_row(vehicle.carbody.length / 2)[0]
        W[0, len(outputs):] = -shapes[[matrices.index(f"q_{i + 1}") for i in range(n_modes)]]
    names = ("bounce acceleration" if vertical == "bounce" else plant.outputs[0],
             *plant.outputs[1 : len(outputs)])
    return replace(plant, C=W @ plant.C, D_track=W @ plant.D_track, D_rate=W @ plant.D_rate,
                   D_control=W @ plant.D_control, outputs=names)


def khadanga_lqg(plant, track, n_performance=4):
    """Our LQG of Khadanga and Lee's plant (:func:`khadanga_plant`) on a design track model.

    Returns ``(augmented, gain)``: the plant with the controller's states appended and the
    state-feedback gain that closes it (coupling.state_space.with_state_feedback).
    """
    p = n_performance
    A, G, B, C, D = augment_with_track(plant, track)
    Q, R, N = output_weights(C[:p], D[:p], KHADANGA_Q0, "correct",
                             input_weight=KHADANGA_FORCE_WEIGHT)
    # measurements in units of their noise (intensity 1): the same filter, better conditioned
    scale = 1.0 / np.sqrt(KHADANGA_SENSOR_NOISE)[:, None]
    controller = lqg(A, B, G, scale * C[p : 2 * p], scale * D[p : 2 * p], Q, R, N, np.eye(1),
                     np.eye(p))
    augmented = with_controller_states(plant, range(p, 2 * p), controller.A_c,
                                       controller.B_c * scale.T)
    return augmented, controller_gain(plant, controller.C_c)


def khadanga(convention="physical", pade_order=2, time_domain=True):
    """Khadanga and Lee's passive vehicle and its LQG active secondary suspension.

    The LQG design model is Khadanga and Lee's: a second-order shaping filter of the FRA class 6
    spectrum (with Omega_r = 0.0206 rad/m, so that it is stable) for the first wheelset and
    Pade delays for the others; accelerometers over both bogies and both secondary
    deflections are measured (with the noise intensities above); the regulator weighs the
    vertical and pitch accelerations and both suspension travels.

    Parameters
    ----------
    convention : {"physical", "paper"}
        ``physical``: the configured speeds, the mid-body acceleration (bending included),
        the closed loop on the exact-delay FRA class 6 track by the pseudo-excitation method
        over ``response.band_hz``. ``paper``: how Table III reproduces (docs/papers.md): the
        design model itself (shaping filter and Pade delays) by its stationary covariance
        (coupling.track_model.stationary_rms, all frequencies), the rigid bounce acceleration,
        at :data:`KHADANGA_TABLE3_SPEED`; no Sperling index, no time domain.
    pade_order : int
        Order of the design model's delays (Khadanga and Lee: 2).
    time_domain : bool
        ``physical`` only: also simulate the LQG force on a random track (realisability).

    Returns
    -------
    dict
        JSON-ready, ``{"speeds_kmh", "convention", "devices": {"passive": ..., "LQG": ...}}``;
        ``paper`` adds ``"paper_over_ours"``, the printed passive row over ours per output.
    """
    if convention not in KHADANGA_CONVENTIONS:
        raise ValueError(f"convention must be one of {KHADANGA_CONVENTIONS}, got {convention!r}")
    paper = convention == "paper"
    config = builtin_config("khadanga")
    vehicle = build_vehicle(config)
    matrices = vehicle_matrices(vehicle)
    plant = khadanga_plant(matrices, "bounce" if paper else "mid-body")
    p = len(KHADANGA["outputs"])
    spectrum = track_spectrum(config.track.spectrum)
    design_spectrum = fra_spectrum(6, Omega_r=KHADANGA_DESIGN_OMEGA_R)
    speeds = [KHADANGA_TABLE3_SPEED * 3.6] if paper else list(config.track.speeds_kmh)
    band, lines = config.response.band_hz, config.response.lines
    passive = {"rms": [], "sperling": []}
    active = {"rms": [], "sperling": [], "control_force_rms_n": [], "realisability": []}
    for kmh in speeds:
        track = track_model(design_spectrum, kmh / 3.6, vehicle.wheelset_x, pade_order)
        augmented, gain = khadanga_lqg(plant, track, p)
        closed = with_state_feedback(augmented, gain)
        if paper:
            rms = [stationary_rms(plant, track), stationary_rms(closed, track)]
            sperling = [None, None]
        else:
            results = [ride_study(system, vehicle.wheelset_x, spectrum, [kmh], band, lines)
                       for system in (plant, closed)]
            rms = [r.rms[0] for r in results]
            sperling = [float(r.sperling[0, 0]) for r in results]
        for entry, values, wz in ((passive, rms[0], sperling[0]), (active, rms[1], sperling[1])):
            entry["rms"].append(values[:p].tolist())
            entry["sperling"].append(wz)
        active["control_force_rms_n"].append(rms[1][-2:].tolist())
        active["realisability"].append(
            realisability(augmented, gain, [2 * p, 2 * p + 1], spectrum, vehicle.wheelset_x,
                          kmh) if time_domain and not paper else None
        )
    passive_rms, active_rms = np.array(passive["rms"]), np.array(active["rms"])
    result = {
        "study": "khadanga",
        "speeds_kmh": speeds,
        "convention": convention,
        "outputs": [plant.outputs[0]] + KHADANGA["outputs"][1:] if paper else KHADANGA["outputs"],
        "devices": {
            "passive": {**passive, "rms_mps2": passive_rms[:, 0].tolist()},
            "LQG": {**active, "rms_mps2": active_rms[:, 0].tolist(),
                    "improvement_percent": (100 * (1 - active_rms / passive_rms)).tolist()},
        },
        "paper": {"rms": {"passive": KHADANGA["passive"], "active": KHADANGA["active"]},
                  "improvement_percent": KHADANGA["improvement_percent"]},
        "units": {"rms": "m/s^2, rad/s^2, m, m (one per output)", "control_force_rms_n": "N"},
    }
    if paper:
        result["paper_over_ours"] = (np.array(KHADANGA["passive"]) / passive_rms[0]).tolist()
    return result
