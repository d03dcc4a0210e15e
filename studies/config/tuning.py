"""YAML configuration of device tuning: key ``tuning`` (``carbody tune``).

The underframe devices of ``vehicle.devices`` are tuned on the vehicle as configured (whatever
its carbody), over ``speeds_kmh`` (default: ``track.speeds_kmh``): the passive variants PT
(stiffness, damping) and PIB (stiffness, damping, inertance) within ``bounds``, the LQR variants
SAT and SAIB by their output weights per speed; ``parameters`` restricts the passive search to
some of stiffness, damping, inertance (the others keep the paper's values; a PT has no
inertance). ``objective`` names what is minimised:

- ``rms_centre``: the RMS vertical acceleration at the body centre, m/s^2;
- ``sperling_centre``: the Sperling index at the body centre;
- ``sperling_worst``: the worst Sperling index over the centre and the points over the bogies;
- ``eq37``: Wang et al. 2022's eq. (37), the sum of the design's RMS over the paper design's
  RMS on z_b'', theta_b'' and the device acceleration;

each the ``mean`` or the ``worst`` over the speeds (``over_speeds``).
"""

from __future__ import annotations

from dataclasses import dataclass

from .schema import Field, between, one_of, rule

__all__ = ["OBJECTIVES", "OVER_SPEEDS", "PASSIVE_PARAMETERS", "TUNABLE", "TuningBounds",
           "TuningConfig", "TUNING_SPECS"]

OBJECTIVES = ("rms_centre", "sperling_centre", "sperling_worst", "eq37")
OVER_SPEEDS = ("mean", "worst")
TUNABLE = ("PT", "PIB", "SAT", "SAIB", "LQG")
PASSIVE_PARAMETERS = ("stiffness", "damping", "inertance")


def _pair(v) -> bool:
    return len(v) == 2 and 0.0 < v[0] < v[1]


_PAIR = rule(_pair, "must be [low, high] with 0 < low < high")


@dataclass(frozen=True)
class TuningBounds:
    """Search bounds of the tuned parameters, [low, high], searched in log scale."""

    stiffness: tuple[float, float] = (1.0e4, 1.0e7)    # N/m
    damping: tuple[float, float] = (1.0e2, 1.0e6)      # N s/m
    inertance: tuple[float, float] = (1.0, 1.0e4)      # kg (Wang et al. 2022: up to 1e4 kg)
    weights: tuple[float, float] = (1.0e-6, 1.0e6)     # LQR output weights q1, q2, q3


@dataclass(frozen=True)
class TuningConfig:
    """Which device variants are tuned, for what, over which speeds."""

    devices: tuple[str, ...] = ("PT", "PIB")            # PT, PIB, SAT, SAIB, LQG
    parameters: tuple[str, ...] | None = None          # of PASSIVE_PARAMETERS; None: all of each
    objective: str = "rms_centre"                      # OBJECTIVES
    over_speeds: str = "mean"                          # mean | worst
    speeds_kmh: tuple[float, ...] | None = None        # km/h; None: track.speeds_kmh
    seed: int = 0                                      # of the global start of the search
    lqr_starts: int = 8                                # Sobol points of the LQR global start
    lqr_evaluations: int = 25                          # Nelder-Mead budget per LQR speed
    bounds: TuningBounds = TuningBounds()


TUNING_SPECS = {
    TuningBounds: tuple(Field(name, "floats", _PAIR)
                        for name in ("stiffness", "damping", "inertance", "weights")),
    TuningConfig: (
        Field("devices", "strs", rule(lambda v: bool(v) and set(v) <= set(TUNABLE),
                                        f"must name at least one of {', '.join(TUNABLE)}")),
        Field("parameters", "strs",
               rule(lambda v: bool(v) and set(v) <= set(PASSIVE_PARAMETERS),
                     f"must name some of {', '.join(PASSIVE_PARAMETERS)}"), optional=True),
        Field("objective", "str", one_of(OBJECTIVES)),
        Field("over_speeds", "str", one_of(OVER_SPEEDS)),
        Field("speeds_kmh", "floats", rule(lambda v: all(s > 0 for s in v),
                                             "must be speeds > 0 (km/h)"), optional=True),
        Field("seed", "int", between(0, 2**31 - 1)),
        Field("lqr_starts", "int", rule(lambda v: v == 0 or (1 <= v <= 1024 and v & (v - 1) == 0),
                                          "must be 0 or a power of 2 up to 1024")),
        Field("lqr_evaluations", "int", between(1, 10_000)),
        Field("bounds", TuningBounds),
    ),
}
