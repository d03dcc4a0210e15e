"""Ride comfort of the underframe-device and suspension variants on any configured carbody.

The variants of the papers, on the vehicle of a configuration (whatever its carbody: the
closed-form beam or the reduced FE body of ``vehicle.carbody.modes: fe``):

- ``PT``: the passive traditional device, Wang et al. 2022's k = 1.5e6 N/m, c = 1e5 N s/m;
- ``PIB``: the configured device (the passive inerter-based device of Wang et al. 2022);
- ``SAT``, ``SAIB``: PT and PIB with Wang et al. 2022's LQR force across the device, the paper's
  weights of the nearest of its speeds (Tables 2 and 4) on the outputs of its eq. (26) (the
  rigid-body bounce z_b'', the rigid-body-mode coordinate at the centre of mass on any carbody,
  theta_b'' and z_3''; coupling.device_lqr.lqr_device_plant), in the LQR form with the cross term
  and a force weight of 1e-9 1/N^2 (the LQG's: 1 m/s^2 is worth about 30 kN); the weights were
  tuned for the paper's two-mode body, so on another carbody they are a starting point, not an
  optimum (a design that fails the Riccati-residual or stability check of
  coupling.device_lqr.lqr_device_design is reported as failed);
- ``LQG``: Khadanga and Lee's active secondary suspension (LQG, the weights of
  studies.papers.khadanga) on the passive PIB vehicle, designed on the configured track (an
  FRA spectrum with Khadanga and Lee's Omega_r = 0.0206 rad/m, as its shaping filter needs);
- ``configured``: the vehicle exactly as configured.

Outputs at the body centre and over each bogie; a design that cannot be solved is reported
(``errors``) with null values, not raised.
"""

import dataclasses

import numpy as np

from coupling.control import ControlError
from coupling.device_lqr import lqr_device_gain
from coupling.lqg_suspension import LqgSuspension
from coupling.parameters import Device
from coupling.pseudo_excitation import output_covariance, transmissibility
from coupling.realisation import realised_ride_to_error
from coupling.semi_active import gaussian_power_statistics
from coupling.spectral import frequency_grid
from coupling.state_space import (
    acceleration,
    device_stroke_rate,
    vehicle_state_space,
    with_state_feedback,
)
from coupling.track import track_spectrum
from coupling.vehicle import vehicle_matrices

from .config import ConfigError
from .papers import (
    KHADANGA_FORCE_WEIGHT,
    KHADANGA_Q0,
    PT_DEVICE,
    WANG2022,
    lqg_outputs,
)
from .ride import ride_study
from .vehicle_model import build_vehicle, configured_devices

__all__ = ["DEVICES", "KINDS", "at_nearest_speed", "lqg_suspension", "device_ride",
           "device_systems", "output_points", "paper_weights", "semi_active_loops",
           "semi_active_ranges", "variant_device"]

DEVICES = ("PT", "PIB", "SAT", "SAIB", "LQG")
FORCE_WEIGHT = KHADANGA_FORCE_WEIGHT  # 1/N^2 on the LQR device force, as the LQG
# LQG sensor noise intensities: accelerometers 1e-2 m/s^2, deflection sensors 1 mm (Khadanga and Lee
# gives none; its reproduction takes 0.1 mm, which leaves V too small for a Kalman gain of
# rounding-level accuracy once the carbody has tens of FE modes)
LQG_SENSOR_NOISE = np.array([1e-2, 1e-2, 1e-3, 1e-3]) ** 2
FRA_DESIGN_OMEGA_R = 0.0206  # rad/m: Khadanga and Lee's stable shaping filter of the FRA spectrum
VARIANTS = (*DEVICES, "configured")


def output_points(config, vehicle):
    """``(name, x)`` of the rated points: the body centre, then over each bogie (m)."""
    length = config.carbody.length
    return [("centre", 0.5 * length)] + [(f"over bogie {j + 1}", b.x)
                                         for j, b in enumerate(vehicle.bogies)]


def paper_weights(name, kmh):
    """Wang et al. 2022's weights (Table 2 for SAIB, Table 4 for SAT) at its nearest speed."""
    speeds = np.array(WANG2022["speeds_kmh"])
    return list(WANG2022["weights"][name][int(np.argmin(np.abs(speeds - kmh)))])


def variant_device(config, name):
    """The underframe device of a device variant: the paper's PT (PT, SAT) or the configured one.

    PT and SAT put Wang et al. 2022's passive traditional device (k, c of its section 4) at the
    configured device's position and mass; PIB and SAIB use the configured device.

    Raises
    ------
    ConfigError
        If the vehicle has no underframe device.
    """
    configured = configured_devices(config)
    if not configured:
        raise ConfigError(f"device {name}: the vehicle has no underframe device "
                          "(vehicle.devices) to vary")
    first = configured[0]
    if name in ("PT", "SAT"):
        return Device(x=first.x, mass=first.mass, name="PT", **PT_DEVICE)
    return first


def _design_device(config, name, design):
    """The device of a variant with a design's passive parameters, or the variant's own.

    The design's ``parameters`` (PT, PIB) or ``base_parameters`` (SAT, SAIB) of studies.tune.
    """
    device = variant_device(config, name)
    if design is None:
        return device
    parameters = design.get("parameters") or design.get("base_parameters")
    return dataclasses.replace(device, **parameters) if parameters else device


def at_nearest_speed(by_speed, kmh):
    """The value of ``by_speed`` (speed in km/h as text -> value) at the speed nearest ``kmh``."""
    return by_speed[min(by_speed, key=lambda key: abs(float(key) - kmh))]


def _weights(name, kmh, design):
    """The LQR weights at a speed: the design's at its nearest tuned speed, else the paper's.

    None where the design found no stabilising weights at that speed.
    """
    if design is None or "weights" not in design:
        return paper_weights(name, kmh)
    return at_nearest_speed(design["weights"], kmh)


def semi_active_loops(config, name, reduced=None, speeds_kmh=None, design=None):
    """Open loop and LQR gain per speed of the SAT or SAIB variant.

    Parameters
    ----------
    config, name, reduced, speeds_kmh
        As :func:`device_systems`.
    design : dict, optional
        The variant's entry of :func:`studies.tune.tune_study` (``base_parameters``,
        ``weights`` per speed; a speed with null weights has no design); default the paper's.

    Returns
    -------
    vehicle : coupling.parameters.Vehicle
    open_loop : StateSpace
        Outputs: the accelerations at the rated points, then the device stroke rate (the
        actuator's relative velocity, m/s); one control input, the force across the device.
    gains : list of ((1, n) float or None, str or None)
        Per speed: the gain and the error of a design that failed.
    """
    if name not in ("SAT", "SAIB"):
        raise ConfigError(f"device: {name!r} is not a semi-active variant (SAT, SAIB)")
    speeds = list(speeds_kmh or config.track.speeds_kmh)
    vehicle = build_vehicle(config, devices=[_design_device(config, name, design)],
                            reduced=reduced)
    matrices = vehicle_matrices(vehicle)
    outputs = [acceleration(x) for _, x in output_points(config, vehicle)]
    open_loop = vehicle_state_space(matrices, [*outputs, device_stroke_rate(0)],
                                    matrices.actuator_matrix("device", [0]))
    gains = []
    for kmh in speeds:
        weights = _weights(name, kmh, design)
        if weights is None:
            gains.append((None, "no stabilising LQR design was found for this speed "
                                "(see the tuning errors)"))
            continue
        try:
            gains.append((lqr_device_gain(matrices, weights, "correct", FORCE_WEIGHT), None))
        except ControlError as e:
            gains.append((None, str(e)))
    return vehicle, open_loop, gains


def device_systems(config, name, reduced=None, speeds_kmh=None, design=None):
    """The closed or open loop of a variant at each speed.

    Parameters
    ----------
    config : studies.config.Config
    name : str
        One of ``PT, PIB, SAT, SAIB, LQG, configured``.
    reduced : reduction.export.ReducedBody, optional
        The FE carbody (``vehicle.carbody.modes: fe``); solved once by the caller.
    speeds_kmh : sequence of float, optional
        Default ``track.speeds_kmh``.
    design : dict, optional
        PT, PIB: ``parameters`` (``stiffness``, ``damping``, ``inertance``); SAT, SAIB: as
        :func:`semi_active_loops`; LQG: the PIB design it rides on (``parameters``) and
        optionally ``lqg_weights`` per speed (studies.tuning.tune_lqg); default the papers'
        designs.

    Returns
    -------
    vehicle : coupling.parameters.Vehicle
    systems : list of (StateSpace or None, str or None)
        Per speed: the system and the error of a design that failed. Outputs: accelerations
        at the centre and over each bogie, then the actuators' relative velocities (SAT, SAIB:
        the device stroke rate; LQG: each secondary deflection rate), then the actuator forces
        (``control force i``).
    """
    if name not in VARIANTS:
        raise ConfigError(f"device: must be one of {', '.join(VARIANTS)}, got {name!r}")
    speeds = list(speeds_kmh or config.track.speeds_kmh)
    if name in ("SAT", "SAIB"):
        vehicle, open_loop, gains = semi_active_loops(config, name, reduced, speeds, design)
        return vehicle, [(None, e) if g is None else (with_state_feedback(open_loop, g), None)
                         for g, e in gains]
    devices = list(configured_devices(config))
    if name in ("PT", "PIB"):
        devices = [_design_device(config, name, design)]
    elif name == "LQG":  # on the passive PIB vehicle: the design's PIB, else the configured
        devices = [_design_device(config, "PIB", design)] if design else devices[:1]
    vehicle = build_vehicle(config, devices=devices, reduced=reduced)
    matrices = vehicle_matrices(vehicle)
    outputs = [acceleration(x) for _, x in output_points(config, vehicle)]
    if name in ("PT", "PIB", "configured"):
        system = vehicle_state_space(matrices, outputs)
        return vehicle, [(system, None)] * len(speeds)
    # LQG: Khadanga and Lee's active secondary suspension
    loop = lqg_suspension(config, vehicle)
    systems = []
    for kmh in speeds:
        try:
            systems.append((loop.closed_loop(kmh, _lqg_weights(kmh, design)), None))
        except (ControlError, ValueError) as e:
            systems.append((None, str(e)))
    return vehicle, systems


def _lqg_weights(kmh, design):
    """The LQG's performance weights at a speed: a design's (nearest speed) or Khadanga's."""
    tuned = (design or {}).get("lqg_weights")
    if not tuned:
        return KHADANGA_Q0
    return np.asarray(at_nearest_speed(tuned, kmh), float)


def lqg_suspension(config, vehicle):
    """Khadanga and Lee's LQG active secondary suspension on a vehicle of the configuration.

    coupling.lqg_suspension.LqgSuspension with the performance and measured outputs of
    studies.khadanga.lqg_outputs, the rated points of :func:`output_points`, the force weight
    1e-9 1/N^2, the sensor noise :data:`LQG_SENSOR_NOISE`, designed on the configured track's
    shaping filter (an FRA spectrum with Khadanga and Lee's Omega_r = 0.0206 rad/m).
    """
    performance, measured = lqg_outputs(vehicle)
    spectrum = track_spectrum(config.track.spectrum)
    if spectrum.kind == "fra" and spectrum.Omega_r == 0.0:  # design on a stable filter
        spectrum = dataclasses.replace(spectrum, Omega_r=FRA_DESIGN_OMEGA_R)
    return LqgSuspension(vehicle, [x for _, x in output_points(config, vehicle)], spectrum,
                         performance, measured, KHADANGA_FORCE_WEIGHT, LQG_SENSOR_NOISE)


KINDS = {"PT": "passive", "PIB": "passive", "configured": "passive", "SAT": "semi-active",
         "SAIB": "semi-active", "LQG": "active"}


def semi_active_ranges(config, name, device):
    """Adjustable ranges of the damping and inertance of a semi-active variant's device.

    The configured device's ``damping_range`` and (SAIB) ``inertance_range`` are the totals
    the device can be set to; the passive part of the model holds ``device``'s damping and
    inertance, so the adjustable parts are the totals minus those (coupling.semi_active); the
    realised totals stay within the configured ranges even where the passive part lies outside
    them. The SAT has no inerter.

    Returns
    -------
    damping : (2,) float, N s/m
    inertance : (2,) float, kg
    """
    limits = config.vehicle.devices[0]
    c_lo, c_hi = limits.damping_range
    b_lo, b_hi = limits.inertance_range if name == "SAIB" else (0.0, 0.0)
    return ((c_lo - device.damping, c_hi - device.damping),
            (b_lo - device.inertance, b_hi - device.inertance))


def _power(system, omega, psd, delays, velocity_rows, force_rows):
    """Mean power E[F v_rel] (W), injection share and mean |F v_rel| (W) of each actuator."""
    cov = output_covariance(system, omega, psd, delays, [*velocity_rows, *force_rows])
    n = len(velocity_rows)
    out = []
    for i in range(n):
        power = cov[n + i, i]
        share, absolute = gaussian_power_statistics(power, np.sqrt(cov[n + i, n + i]),
                                                    np.sqrt(cov[i, i]))
        out.append((float(power), share, absolute))
    return out


def device_ride(config, name, reduced=None, speeds_kmh=None, spectra=False,
                transmissibility_kmh=None, design=None, realise=False):
    """Comfort of one variant: RMS, Sperling and EN 12299 comfort per speed and point.

    Parameters
    ----------
    config : studies.config.Config
    name : str
        ``PT, PIB, SAT, SAIB, LQG`` or ``configured``.
    reduced : reduction.export.ReducedBody, optional
    speeds_kmh : sequence of float, optional
    spectra : bool
        Also return the centre-acceleration PSD per speed and the transmissibility.
    transmissibility_kmh : float, optional
        Speed of the transmissibility (its delays), one of the speeds; default the last.
    design : dict, optional
        The variant's design (:func:`device_systems`); default the papers'.
    realise : bool
        SAT, SAIB: also run the realisable semi-active force in the time domain
        (coupling.realisation.realised_ride) on a random track of the configured spectrum
        (seed ``response.track_seed``, length for a 2 % standard error of the linear RMS), within
        the configured device's ``damping_range`` and ``inertance_range``.

    Returns
    -------
    dict
        JSON-ready: ``device``, ``kind`` (passive, semi-active, active), ``speeds_kmh``,
        ``points``, ``rms_mps2`` and ``sperling`` and ``comfort_nmv`` (speed x point, null
        where the design failed), ``force_rms_n`` (per speed, one per actuator; empty for
        passive devices), ``mean_power_w``, ``absolute_power_w`` and ``injection_share`` (per
        speed and actuator, the linear loop by PEM in the physical convention: E[F v_rel], > 0
        injects, E|F v_rel| and the share of time F v_rel > 0), ``errors`` (per speed); with
        ``realise``: ``realisable_rms_mps2`` and ``realisable_sperling`` (speed x point: the
        linear values for passive and active variants; SAT, SAIB: the PEM value times the
        realised-to-linear ratio on the same track), ``realisation`` (per speed: the
        time-domain linear and realised RMS and Sperling, forces, shares, track length and
        errors); with ``spectra``: ``frequency_hz``, ``psd_centre`` ((m/s^2)^2/Hz, speed x
        line) and ``transmissibility_centre`` (centre displacement per track amplitude) at
        ``transmissibility_kmh``.
    """
    speeds = list(speeds_kmh or config.track.speeds_kmh)
    if name in ("SAT", "SAIB"):
        vehicle, open_loop, gains = semi_active_loops(config, name, reduced, speeds, design)
        systems = [(None, e) if g is None else (with_state_feedback(open_loop, g), None)
                   for g, e in gains]
    else:
        vehicle, systems = device_systems(config, name, reduced, speeds, design)
    r = config.response
    spectrum = track_spectrum(config.track.spectrum)
    points = output_points(config, vehicle)
    n_p = len(points)
    result = {"device": name, "kind": KINDS[name], "speeds_kmh": [float(v) for v in speeds],
              "points": [{"name": n, "x": float(x)} for n, x in points],
              "rms_mps2": [], "sperling": [], "comfort_nmv": [], "force_rms_n": [],
              "mean_power_w": [], "absolute_power_w": [], "injection_share": [], "errors": []}
    realising = realise and name in ("SAT", "SAIB")
    if realise:
        result.update(realisable_rms_mps2=[], realisable_sperling=[], realisation=[])
    if realising:
        device = vehicle.devices[0]
        damping_range, inertance_range = semi_active_ranges(config, name, device)
        result["ranges"] = {"damping_n_s_per_m": list(config.vehicle.devices[0].damping_range),
                            "inertance_kg": list(config.vehicle.devices[0].inertance_range
                                                 if name == "SAIB" else (0.0, 0.0))}
    omega, _ = frequency_grid(r.band_hz, r.lines)
    if spectra:
        result.update(frequency_hz=(omega / (2 * np.pi)).tolist(), psd_centre=[])
    x = vehicle.wheelset_x
    for k, (kmh, (system, error)) in enumerate(zip(speeds, systems, strict=True)):
        result["errors"].append(error)
        if system is None:
            for key in ("rms_mps2", "sperling", "comfort_nmv", "force_rms_n", "mean_power_w",
                        "absolute_power_w", "injection_share",
                        *(("realisable_rms_mps2", "realisable_sperling", "realisation")
                          if realise else ())):
                result[key].append(None)
            if spectra:
                result["psd_centre"].append(None)
            continue
        ride = ride_study(system, x, spectrum, [kmh], r.band_hz, r.lines, r.convention)
        forces = [i for i, o in enumerate(system.outputs) if o.startswith("control force")]
        rates = list(range(n_p, len(system.outputs) - len(forces)))
        rms, sperling = ride.rms[0, :n_p].tolist(), ride.sperling[0].tolist()
        result["rms_mps2"].append(rms)
        result["force_rms_n"].append(ride.rms[0, forces].tolist())
        result["sperling"].append(sperling)
        result["comfort_nmv"].append(ride.comfort[0].tolist())
        power = []
        if forces:
            v = kmh / 3.6
            power = _power(system, omega, spectrum.temporal_psd(omega, v), (x - x[0]) / v,
                           rates, forces)
        result["mean_power_w"].append([p[0] for p in power])
        result["injection_share"].append([p[1] for p in power])
        result["absolute_power_w"].append([p[2] for p in power])
        if spectra:  # per Hz: 2 pi times the per-rad/s density
            result["psd_centre"].append((2 * np.pi * ride.psd[0, :, 0]).tolist())
        if not realise:
            continue
        if not realising:
            result["realisable_rms_mps2"].append(rms)
            result["realisable_sperling"].append(sperling)
            result["realisation"].append(None)
            continue
        real = realised_ride_to_error(open_loop, gains[k][0], open_loop.C[[n_p]], spectrum,
                                      kmh / 3.6, x, seed=r.track_seed,
                                      damping_range=damping_range,
                                      inertance_range=inertance_range, rated=range(n_p),
                                      band_hz=r.band_hz)
        ratio = real.realised_rms[:n_p] / real.linear_rms[:n_p]
        sperling_ratio = real.realised_sperling[:n_p] / real.linear_sperling[:n_p]
        result["realisable_rms_mps2"].append((np.asarray(rms) * ratio).tolist())
        result["realisable_sperling"].append((np.asarray(sperling) * sperling_ratio).tolist())
        result["realisation"].append({
            "linear_rms_mps2": real.linear_rms[:n_p].tolist(),
            "realised_rms_mps2": real.realised_rms[:n_p].tolist(),
            "linear_sperling": real.linear_sperling[:n_p].tolist(),
            "realised_sperling": real.realised_sperling[:n_p].tolist(),
            "rms_error": real.rms_error[:n_p].tolist(),
            "batch_error": real.realised_batch_error[:n_p].tolist(),
            "ratio_error": real.ratio_batch_error[:n_p].tolist(),
            "linear_force_rms_n": real.linear_force_rms.tolist(),
            "demanded_force_rms_n": real.demanded_force_rms.tolist(),
            "realised_force_rms_n": real.realised_force_rms.tolist(),
            "power_injection_share": real.power_injection_share.tolist(),
            "clipped_share": real.clipped_share.tolist(),
            "length_m": real.length, "settle_s": real.settle, "duration_s": real.duration,
            "seed": r.track_seed})
    if spectra:
        kmh = speeds[-1] if transmissibility_kmh is None else transmissibility_kmh
        system = systems[int(np.argmin(np.abs(np.asarray(speeds) - kmh)))][0]
        result["transmissibility_kmh"] = float(kmh)
        if system is not None:  # |centre displacement| = |centre acceleration| / omega^2
            v = kmh / 3.6
            result["transmissibility_centre"] = (
                transmissibility(system, omega, (x - x[0]) / v, 0) / omega**2).tolist()
    return result
