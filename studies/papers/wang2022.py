"""Reproduction of Wang et al. 2022's tables (``carbody reproduce wang2022``).

:func:`wang2022` runs the four underframe devices over 200-350 km/h: passive traditional (PT),
passive inerter-based (PIB), and both with the LQR-controlled force of its section 3 (SAT,
SAIB), with the paper's own weights (Tables 2 and 4) in the LQR form chosen (``paper``: no
cross term, as printed; ``correct``: with it), or tuned by particle swarm. What reproduces and
what does not is in docs/papers.md.
"""



from coupling.checks import ControlError
from coupling.device_lqr import (
    lqr_device_design,
)
from coupling.lqr_swarm_tuning import tune_device_weights
from coupling.parameters import Device
from coupling.ride import ride_study
from coupling.state_space import (
    acceleration,
    device_acceleration,
    device_stroke,
    device_stroke_rate,
    pitch_acceleration,
    vehicle_state_space,
    with_state_feedback,
)
from coupling.track import track_spectrum
from coupling.vehicle import vehicle_matrices

from ..config import builtin_config
from ..models.vehicle import build_vehicle
from .reproduction import coupled_frequencies_hz, modal_controllability, realisability

__all__ = ["CORRECT_FORM_INPUT_WEIGHT", "PT_DEVICE", "SPEEDS", "WANG2022", "wang2022"]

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


CORRECT_FORM_INPUT_WEIGHT = 1e-12  # 1/N^2: removes the invariant zero at s = 0 (docs/control.md)


def _controlled_speed(entry, matrices, open_loop, kmh, weights, form, input_weight, track,
                      time_domain, n_outputs):
    """Append one speed's LQR design, ride and realisability to a controlled device's entry."""
    spectrum, band, lines, convention = track
    try:
        design = lqr_device_design(matrices, weights, form, input_weight)
    except ControlError as e:
        for key in ("rms_mps2", "sperling", "device_stroke_rms_m", "control_force_rms_n",
                    "realisability", "lqr_R", "riccati_residual",
                    "closed_loop_max_real_1_per_s"):
            entry[key].append(None)
        entry["errors"].append(str(e))
        return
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
        realisability(open_loop, gain, [n_outputs], spectrum,
                      matrices.vehicle.wheelset_x, kmh) if time_domain else None
    )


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
            _controlled_speed(entry, matrices, open_loop, kmh, weights, form, input_weight,
                              (spectrum, band, lines, convention), time_domain, len(outputs))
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
