"""Reproduction of the papers' tables: Wang et al. 2022, Khadanga and Lee.

``wang2022`` runs the four underframe devices of Wang et al. 2022 over 200-350 km/h: passive
traditional (PT), passive inerter-based (PIB), and both with the LQR-controlled force of
Wang et al. 2022 section 3 (SAT, SAIB), with the paper's own weights (Tables 2 and 4) in the LQR
form chosen (``paper``: no cross term, as printed; ``correct``: with it), or tuned by particle
swarm.
``khadanga`` compares the passive vehicle of Khadanga and Lee with its LQG active secondary
suspension, on the physical track or (``paper``) evaluated the way that reproduces the paper's
Table III.
What reproduces and what does not is in docs/papers.md.
"""

from dataclasses import replace

import numpy as np

from coupling.control import (
    ControlError,
    lqg,
    output_weights,
    power_injection_share,
)
from coupling.device_lqr import (
    LQR_OUTPUTS,
    DeviceDesign,
    lqr_device_design,
    lqr_device_gain,
    lqr_device_plant,
)
from coupling.lqr_tuning import tune_device_weights
from coupling.parameters import Device
from coupling.simulate import simulate, simulate_clipped, wheelset_inputs
from coupling.state_space import (
    acceleration,
    controller_gain,
    device_acceleration,
    device_stroke,
    device_stroke_rate,
    modal_acceleration,
    pitch_acceleration,
    secondary_deflection,
    secondary_deflection_rate,
    vehicle_state_space,
    with_controller_states,
    with_state_feedback,
)
from coupling.track import fra_spectrum, track_realisation, track_spectrum
from coupling.track_model import augment_with_track, stationary_rms, track_model
from coupling.vehicle import vehicle_matrices

from .config import builtin_config
from .ride import ride_study
from .vehicle_model import build_vehicle

__all__ = [
    "KHADANGA",
    "KHADANGA_TABLE3_SPEED",
    "LQR_OUTPUTS",
    "WANG2022",
    "DeviceDesign",
    "coupled_frequencies_hz",
    "format_reproduction",
    "khadanga",
    "khadanga_lqg",
    "khadanga_plant",
    "lqg_outputs",
    "lqr_device_design",
    "lqr_device_gain",
    "realisability",
    "lqr_device_plant",
    "modal_controllability",
    "wang2022",
]

SPEEDS = [200.0, 230.0, 260.0, 290.0, 320.0, 350.0]
# Wang et al. 2022, Tables 2-5 (Table 2: SAIB weights, Table 4: SAT weights, q1 q2 q3)
WANG2022 = {
    "speeds_kmh": SPEEDS,
    "rms_mps2": {  # Table 3
        "PT": [0.2261, 0.2053, 0.1889, 0.1870, 0.1956, 0.2076],
        "SAT": [0.2122, 0.1928, 0.1716, 0.1700, 0.1788, 0.1915],
        "PIB": [0.1847, 0.1704, 0.1782, 0.1802, 0.1929, 0.2021],
        "SAIB": [0.1721, 0.1634, 0.1594, 0.1584, 0.1645, 0.1706],
    },
    "sperling": {  # Table 5
        "PT": [1.8830, 2.0044, 2.2797, 2.1948, 2.1948, 2.3400],
        "SAT": [1.8608, 1.9119, 1.8669, 1.9004, 1.9691, 2.0380],
        "PIB": [1.8400, 1.8341, 1.8868, 1.9687, 2.0418, 2.0967],
        "SAIB": [1.8357, 1.8155, 1.8393, 1.8923, 1.9598, 2.0133],
    },
    "weights": {
        "SAIB": [[1e-6, 5.8941e4, 1e-6], [1e-6, 1e6, 1e-6], [3.8552e5, 9.9986e5, 3.6232e4],
                 [8.9998e5, 1e6, 6.1877e4], [4.8230e5, 8.1902e5, 2.5334e4],
                 [9.9971e5, 1e6, 3.0070e4]],
        "SAT": [[1e-6, 1e6, 3.2153], [1e-6, 1e6, 23.4131], [1e-6, 1e-6, 117.0833],
                [1e-6, 1e-6, 55.2893], [1e-6, 1e-6, 30.0229], [1e-6, 1e-6, 20.7305]],
    },
}
PT_DEVICE = dict(stiffness=1.5e6, damping=1.0e5, inertance=0.0)  # Wang et al. 2022, section 4


def coupled_frequencies_hz(matrices):
    """Undamped natural frequencies (Hz, ascending) of a passive vehicle, eig(M^-1 K)."""
    omega2 = np.linalg.eigvals(np.linalg.solve(matrices.M, matrices.K)).real
    return np.sort(np.sqrt(np.abs(omega2))) / (2 * np.pi)


def realisability(open_loop, gain, velocity_outputs, spectrum, wheelset_x, kmh, seed=0,
                  length=1000.0, dt=2e-3):
    """Can a semi-active device give the force of a feedback law? A time-domain check.

    On a random track (``length`` m, seed ``seed``) the linear closed loop gives the demanded
    forces and the relative velocities across the actuators; the share of time in which a
    force would inject power (``F v_rel > 0``) says how far from semi-active it is. The
    clipped variant (force zero whenever it would inject power) is simulated too.

    Parameters
    ----------
    open_loop : StateSpace
        With the actuators as control inputs; output 0 is the rated acceleration.
    gain : (n_u, n) float
        ``f = -gain x``.
    velocity_outputs : sequence of int
        Output rows giving each actuator's relative velocity (carbody side minus other end).
    spectrum : TrackSpectrum
    wheelset_x : (n_w,) float, m
    kmh : float, km/h

    Returns
    -------
    dict
        ``power_injection_share`` per actuator, and the RMS of output 0 with the linear and
        the clipped force (m/s^2).
    """
    x, profile = track_realisation(spectrum, length, 0.05, seed)
    t, u, u_rate = wheelset_inputs(x, profile, kmh / 3.6, wheelset_x, dt)
    n_u = gain.shape[0]
    linear = simulate(with_state_feedback(open_loop, gain), t, u, u_rate)
    rows = list(velocity_outputs)
    clipped, _, _ = simulate_clipped(open_loop, gain, open_loop.C[rows], t, u, u_rate)
    skip = t > 2.0  # let the start-up transient pass
    forces, v_rel = linear.outputs[skip, -n_u:], linear.outputs[skip][:, rows]
    return {
        "power_injection_share": [power_injection_share(forces[:, i], v_rel[:, i])
                                  for i in range(n_u)],
        "linear_rms_mps2": float(np.sqrt(np.mean(linear.outputs[skip, 0] ** 2))),
        "clipped_rms_mps2": float(np.sqrt(np.mean(clipped.outputs[skip, 0] ** 2))),
    }


def modal_controllability(A, B, tol=1e-8):
    """Popov-Belevitch-Hautus test on each mode: ``|w^H B| / (|w| |B|)`` for left eigenvectors.

    A mode whose measure is below ``tol`` cannot be moved by the actuators. For Wang et al. 2022's
    symmetric vehicle with the device at mid-body, the antisymmetric modes (pitch, second
    bending) and the bogie pitch modes are uncontrollable: their measures are 1e-18, ten
    orders below the controllable ones. (The staircase test of coupling.control needs a rank
    tolerance of 1e-10 of |A| to see the same split here; its default 10 n eps is too tight
    for this scaling.)

    Returns
    -------
    dict
        ``controllable`` (bool), ``uncontrollable_eigenvalues`` ([re, im] pairs, 1/s),
        ``stabilisable`` (bool: every uncontrollable mode is stable).
    """
    lam, W = np.linalg.eig(np.asarray(A).T)
    B = np.asarray(B)
    measure = np.linalg.norm(W.conj().T @ B, axis=1) / (
        np.linalg.norm(W, axis=0) * np.linalg.norm(B))
    bad = lam[measure < tol]
    return {
        "controllable": bool(len(bad) == 0),
        "stabilisable": bool(np.all(bad.real < 0)),
        "uncontrollable_eigenvalues": [[float(e.real), float(e.imag)] for e in bad],
    }


CORRECT_FORM_INPUT_WEIGHT = 1e-12  # 1/N^2: removes the invariant zero at s = 0 (docs/control.md)


def wang2022(convention="physical", form="paper", time_domain=True, input_weight=None,
             tune=False, seed=0, map=None):
    """Wang et al. 2022's four devices over its six speeds.

    Parameters
    ----------
    convention : {"physical", "paper"}
    form : {"paper", "correct"}
        LQR of the output cost without (as printed) or with the cross term.
    time_domain : bool
        Also simulate each controlled case to report its realisability.
    input_weight : float, 1/N^2, optional
        Added to R; default 0 for the paper form and ``CORRECT_FORM_INPUT_WEIGHT`` for the
        correct one (whose acceleration cost has an invariant zero at s = 0 without it).
    tune : bool
        Tune the weights by particle swarm (Wang et al. 2022's settings, about 50 s per speed and
        device on 2 cores) instead of taking the paper's Tables 2 and 4.
    seed : int
        Seed of the swarm.
    map : callable, optional
        Evaluates the swarm's particles (an executor's ``map``; see tune_device_weights).

    Returns
    -------
    dict
        JSON-ready: ``{"speeds_kmh", "convention", "devices": {"PT": {"rms_mps2",
        "sperling", "coupled_frequencies_hz", ...}, ...}, "paper": ...}``.
    """
    if input_weight is None:
        input_weight = CORRECT_FORM_INPUT_WEIGHT if form == "correct" else 0.0
    config = builtin_config("wang2022")
    pib = build_vehicle(config).devices[0]
    pt = Device(x=pib.x, mass=pib.mass, name="PT", **PT_DEVICE)
    spectrum = track_spectrum(config.track.spectrum)
    length = config.carbody.length
    band, lines = config.response.band_hz, config.response.lines
    outputs = [acceleration(length / 2), pitch_acceleration(), device_acceleration(0),
               device_stroke(0)]
    devices = {}
    for name, device, controlled in (("PT", pt, False), ("SAT", pt, True),
                                     ("PIB", pib, False), ("SAIB", pib, True)):
        matrices = vehicle_matrices(build_vehicle(config, devices=[device]))
        open_loop = vehicle_state_space(matrices, outputs + [device_stroke_rate(0)],
                                        matrices.actuator_matrix("device", [0]))
        entry = {"coupled_frequencies_hz": coupled_frequencies_hz(matrices).tolist(),
                 "rms_mps2": [], "sperling": [], "device_stroke_rms_m": []}
        if not controlled:
            system = vehicle_state_space(matrices, outputs)
            result = ride_study(system, matrices.vehicle.wheelset_x, spectrum, SPEEDS, band,
                                lines, convention)
            entry["rms_mps2"] = result.rms[:, 0].tolist()
            entry["sperling"] = result.sperling[:, 0].tolist()
            entry["device_stroke_rms_m"] = result.rms[:, 3].tolist()
            devices[name] = entry
            continue
        entry["controllability"] = modal_controllability(open_loop.A, open_loop.B_control)
        entry.update({"lqr_form": form, "input_weight": input_weight,
                      "weights": WANG2022["weights"][name], "errors": [],
                      "control_force_rms_n": [], "realisability": [], "lqr_R": [],
                      "riccati_residual": [], "closed_loop_max_real_1_per_s": []})
        if tune:
            entry["weights"] = [
                tune_device_weights(matrices, kmh, form, input_weight, seed=seed,
                                    convention=convention, spectrum=spectrum,
                                    map=map).best.tolist()
                for kmh in SPEEDS
            ]
            entry["weights_source"] = f"particle swarm, 80 x 300, seed {seed}"
        else:
            entry["weights_source"] = "paper, Table 2 (SAIB) and Table 4 (SAT)"
        for kmh, weights in zip(SPEEDS, entry["weights"], strict=True):
            try:
                design = lqr_device_design(matrices, weights, form, input_weight)
            except ControlError as e:
                for key in ("rms_mps2", "sperling", "device_stroke_rms_m", "control_force_rms_n",
                            "realisability", "lqr_R", "riccati_residual",
                            "closed_loop_max_real_1_per_s"):
                    entry[key].append(None)
                entry["errors"].append(str(e))
                continue
            gain = design.gain
            entry["lqr_R"].append(design.R)
            entry["riccati_residual"].append(design.riccati_residual)
            entry["closed_loop_max_real_1_per_s"].append(design.max_real_eigenvalue)
            closed = with_state_feedback(open_loop, gain)
            result = ride_study(closed, matrices.vehicle.wheelset_x, spectrum, [kmh], band,
                                lines, convention)
            entry["rms_mps2"].append(float(result.rms[0, 0]))
            entry["sperling"].append(float(result.sperling[0, 0]))
            entry["device_stroke_rms_m"].append(float(result.rms[0, 3]))
            entry["control_force_rms_n"].append(float(result.rms[0, -1]))
            entry["errors"].append(None)
            entry["realisability"].append(
                realisability(open_loop, gain, [len(outputs)], spectrum,
                              matrices.vehicle.wheelset_x, kmh) if time_domain else None
            )
        devices[name] = entry
    return {
        "study": "wang2022",
        "speeds_kmh": SPEEDS,
        "convention": convention,
        "devices": devices,
        "paper": {"rms_mps2": WANG2022["rms_mps2"], "sperling": WANG2022["sperling"]},
        "notes": {
            "realisability": "time domain on a 1 km random track (seed 0), whole band of the "
                             "realisation: power_injection_share of the linear LQR force, and "
                             "the mid-body RMS of the linear and of the clipped semi-active "
                             "variant; compare these two with each other, not with rms_mps2",
        },
        "units": {"rms_mps2": "m/s^2", "coupled_frequencies_hz": "Hz", "device_stroke_rms_m": "m",
                  "control_force_rms_n": "N", "lqr_R": "1/N^2",
                  "closed_loop_max_real_1_per_s": "1/s"},
    }


def _cells(values, digits=4):
    return " ".join("   n/a " if v is None else f"{v:7.{digits}f}" for v in values)


def format_reproduction(result):
    """Plain-text tables of a reproduction result, ours beside the paper's."""
    lines = [f"{result['study']}: convention {result['convention']}",
             "speeds (km/h)     " + " ".join(f"{s:7.0f}" for s in result["speeds_kmh"])]
    paper = result.get("paper", {})
    for quantity, label in (("rms_mps2", "RMS (m/s^2)"), ("sperling", "Sperling")):
        lines.append("")
        lines.append(label)
        for name, entry in result["devices"].items():
            lines.append(f"  {name:<6} ours   {_cells(entry[quantity])}")
            if name in paper.get(quantity, {}):
                lines.append(f"  {name:<6} paper  {_cells(paper[quantity][name])}")
    if "paper_over_ours" in result:  # khadanga, convention paper
        lines += ["", "printed / ours, passive: " + _cells(result["paper_over_ours"])
                  + "  (" + ", ".join(result["outputs"]) + ")"]
    return "\n".join(lines)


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
