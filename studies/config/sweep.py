"""YAML configuration of a parameter sweep: key ``sweep`` (``carbody sweep``).

One scalar parameter, named by its key path (``vehicle.devices[0].inertance``,
``vehicle.bogies.secondary_stiffness``), takes each of ``values``; every value runs at every
speed of ``track.speeds_kmh`` for every device variant of ``devices``
(studies.analyses.device_variants). Points run on an executor: local processes, or a Dask cluster
(``executor: dask`` and ``scheduler``).
"""

from __future__ import annotations

from dataclasses import dataclass

from .schema import Field, between, one_of, rule

__all__ = ["SweepConfig", "SWEEP_SPECS", "EXECUTORS"]

EXECUTORS = ("local", "dask")


@dataclass(frozen=True)
class SweepConfig:
    """A one-parameter sweep over values x device variants x speeds."""

    path: str | None = None                        # key path of a number in this config
    values: tuple[float, ...] | None = None        # the values it takes
    devices: tuple[str, ...] = ("configured",)     # PT, PIB, SAT, SAIB, LQG, configured
    executor: str = "local"                        # local | dask
    scheduler: str | None = None                   # Dask scheduler address, tcp://host:8786
    workers: int = 2                               # local processes
    cache_dir: str = ".carbody-cache"              # FE solves and finished points


SWEEP_SPECS = {
    SweepConfig: (
        Field("path", "str", rule(bool, "must not be empty"), optional=True),
        Field("values", "floats", optional=True),
        Field("devices", "strs", rule(bool, "must name at least one variant")),
        Field("executor", "str", one_of(EXECUTORS)),
        Field("scheduler", "str", rule(bool, "must not be empty"), optional=True),
        Field("workers", "int", between(1, 512)),
        Field("cache_dir", "str", rule(bool, "must not be empty")),
    ),
}
