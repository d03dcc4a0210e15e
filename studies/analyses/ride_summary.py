"""``carbody ride``: RMS, Sperling and EN 12299 comfort of the configured vehicle, per speed.

:func:`comfort_summary` runs the ``configured`` variant of studies.analyses.device_variants (the FE
body reduced once where ``vehicle.carbody.modes: fe``); :func:`format_comfort` prints it.
"""

import numpy as np

from ..config import source_label

__all__ = ["comfort_summary", "format_comfort"]


def comfort_summary(config):
    """RMS, Sperling and EN 12299 comfort at the body centre and over each bogie, per speed.

    The configured vehicle (studies.analyses.device_variants, variant ``configured``); with
    ``vehicle.carbody.modes: fe`` the FE body is reduced (or read) once.

    Parameters
    ----------
    config : studies.config.Config

    Returns
    -------
    dict
        JSON-ready: ``speeds_kmh``, ``points`` (names and x), ``rms_mps2``, ``sperling``,
        ``comfort_nmv`` (speed x point), the carbody's modes.
    """
    from ..models.reduced_body import fe_reduced_body
    from ..models.vehicle import build_vehicle
    from .device_variants import device_ride

    reduced = fe_reduced_body(config) if config.vehicle.carbody.modes == "fe" else None
    body = build_vehicle(config, reduced=reduced).carbody
    ride = device_ride(config, "configured", reduced=reduced)
    return {
        "schema": "carbody.ride/1", "source": source_label(config.source),
        "carbody_modes": config.vehicle.carbody.modes, "convention": config.response.convention,
        "spectrum": config.track.spectrum,
        **{k: getattr(ride, k)
           for k in ("speeds_kmh", "points", "rms_mps2", "sperling", "comfort_nmv")},
        "modes": [{"frequency_hz": float(w / (2 * np.pi)), "damping_ratio": float(z),
                   "label": str(label)} for w, z, label in
                  zip(body.omega, body.damping_ratios, body.labels or [""] * body.n_modes,
                      strict=True)],
    }


def format_comfort(summary):
    """Plain-text table of :func:`comfort_summary`."""
    names = [p["name"] for p in summary["points"]]
    lines = [f"Ride on {summary['spectrum']} ({summary['convention']} convention), carbody "
             f"modes: {summary['carbody_modes']} ({len(summary['modes'])} elastic)",
             f"{'km/h':>6}  " + "  ".join(f"{'RMS ' + n:>18}" for n in names) + "  "
             + "  ".join(f"{'Wz ' + n:>16}" for n in names)]
    for k, v in enumerate(summary["speeds_kmh"]):
        rms = "  ".join(f"{a:18.4f}" for a in summary["rms_mps2"][k])
        wz = "  ".join(f"{w:16.3f}" for w in summary["sperling"][k])
        lines.append(f"{v:6.0f}  {rms}  {wz}")
    lines.append("RMS vertical acceleration in m/s^2; Wz: Sperling ride index")
    return "\n".join(lines)
