"""Ratios a configuration must keep so that double precision can solve its model.

Each key is valid on its own (studies.config.schema checks ranges key by key); these rules
relate keys whose ratio sets the conditioning of the stiffness matrix or of the vehicle's
equations. The limits are wide: real carbodies and vehicles lie orders of magnitude inside
them. Listed in docs/config.md ("Limits").
"""

from __future__ import annotations

from ..errors import ConfigError
from .shell import PANEL_GROUPS

__all__ = ["MAX_MASS_RATIO", "MAX_STIFFNESS_RATIO", "MAX_THICKNESS_RATIO",
           "MIN_THICKNESS_PER_ELEMENT", "check_limits"]

# a shell panel's bending stiffness over its membrane stiffness per element is (t / h)^2 / 12:
# at t / h = 1e-4 it is 1e-9, seven digits above round-off in K
MIN_THICKNESS_PER_ELEMENT = 1e-4
# panels of one body: bending stiffness ratio (t_max / t_min)^3 = 1e9
MAX_THICKNESS_RATIO = 1e3
# springs of one vehicle (primary, secondary, device): the stiffest over the softest
MAX_STIFFNESS_RATIO = 1e9
# bodies of one vehicle (carbody, bogie, device): the heaviest over the lightest
MAX_MASS_RATIO = 1e6


def _ratio(values, limit, what, unit):
    """Raise ConfigError if the largest of ``values`` (key -> value) over the smallest > limit."""
    positive = {k: v for k, v in values.items() if v is not None and v > 0}
    if len(positive) < 2:
        return
    high, low = max(positive, key=positive.get), min(positive, key=positive.get)
    ratio = positive[high] / positive[low]
    if ratio > limit:
        raise ConfigError(f"{high}: {positive[high]:g} {unit} is {ratio:.3g} times {low} "
                          f"({positive[low]:g} {unit}); {what} may differ by at most {limit:g} "
                          "times for the model to be solvable in double precision")


def check_limits(config) -> None:
    """Raise ConfigError naming the key of the first ratio outside the limits of this module.

    Parameters
    ----------
    config : studies.config.Config
    """
    body = config.carbody
    if body.model == "shell":
        shell = body.shell
        if shell.double_skin is None:
            thickness = {f"carbody.shell.thickness.{g}": getattr(shell.thickness, g)
                         for g in PANEL_GROUPS}
        else:
            ds = shell.double_skin
            thickness = {"carbody.shell.double_skin.skin_thickness": ds.skin_thickness,
                         "carbody.shell.double_skin.core_depth": ds.core_depth}
        for key, t in thickness.items():
            if t / shell.element_size < MIN_THICKNESS_PER_ELEMENT:
                raise ConfigError(
                    f"{key}: {t!r} m is {t / shell.element_size:.3g} of carbody.shell."
                    f"element_size ({shell.element_size!r} m); at least "
                    f"{MIN_THICKNESS_PER_ELEMENT:g} for the panels' bending to be solvable")
        _ratio(thickness, MAX_THICKNESS_RATIO, "panel thicknesses", "m")
    vehicle = config.vehicle
    bogies = vehicle.bogies
    springs = {"vehicle.bogies.primary_stiffness": bogies.primary_stiffness,
               "vehicle.bogies.secondary_stiffness": bogies.secondary_stiffness}
    masses = {"vehicle.carbody.mass": vehicle.carbody.mass, "vehicle.bogies.mass": bogies.mass}
    for i, device in enumerate(vehicle.devices):
        springs[f"vehicle.devices[{i}].stiffness"] = device.stiffness
        masses[f"vehicle.devices[{i}].mass"] = device.mass
    _ratio(springs, MAX_STIFFNESS_RATIO, "the suspension's stiffnesses", "N/m")
    _ratio(masses, MAX_MASS_RATIO, "the vehicle's masses", "kg")
