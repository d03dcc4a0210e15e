"""YAML configuration of a parameter sweep: key ``sweep`` (``carbody sweep``).

One scalar parameter, named by its key path (``vehicle.devices[0].inertance``,
``vehicle.bogies.secondary_stiffness``), takes each of ``values``; every value runs at every
speed of ``track.speeds_kmh`` for every device variant of ``devices`` (studies.devices). Points
run on an executor: local processes, or a Dask cluster (``executor: dask`` and ``scheduler``).
"""

from __future__ import annotations

from dataclasses import dataclass

from .schema import _between, _Field, _one_of, _rule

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
        _Field("path", "str", _rule(bool, "must not be empty"), optional=True),
        _Field("values", "floats", optional=True),
        _Field("devices", "strs", _rule(bool, "must name at least one variant")),
        _Field("executor", "str", _one_of(EXECUTORS)),
        _Field("scheduler", "str", _rule(bool, "must not be empty"), optional=True),
        _Field("workers", "int", _between(1, 512)),
        _Field("cache_dir", "str", _rule(bool, "must not be empty")),
    ),
}
