"""From a validated configuration to the carbody's description and its finite-element model.

:func:`carbody_description` translates ``carbody`` (beam sections from the configured
properties, shell panel sections, the imported mesh) into one frozen description;
:func:`build_model` hands it to :func:`fem.description.carbody_model`.
"""

import math

import numpy as np

from fem.description import BeamDescription, TotalMassError, carbody_model
from fem.eigen import available_solver
from fem.memory import SolveMemoryError, check_solve_memory, largest_solve
from fem.properties import BeamSection, thin_walled_box_inertias

from ..config.carbody import PROPERTY_KEYS, check_shell_layout
from ..errors import ConfigError

__all__ = ["beam_section", "build_model", "carbody_description"]

_DERIVED_INERTIAS = ("polar_inertia", "rotary_inertia_vertical", "rotary_inertia_lateral")


def _resolved(values, width, height):
    """Fill the inertias left as None from a thin-walled box of the section envelope."""
    derived = dict(
        zip(
            _DERIVED_INERTIAS,
            thin_walled_box_inertias(values["mass_per_length"], width, height),
            strict=True,
        )
    )
    return {k: derived[k] if v is None else v for k, v in values.items()}


def beam_section(beam):
    """Section properties of a beam configuration.

    Parameters
    ----------
    beam : studies.config.BeamConfig

    Returns
    -------
    section : BeamSection
        Scalars for a uniform beam; arrays over the stations when ``beam.sections`` is given.
    station_x : (n_stations,) float, m, or None
    """
    uniform = {name: getattr(beam, name) for name in PROPERTY_KEYS}
    if not beam.sections:
        values = _resolved(uniform, beam.section_width, beam.section_height)
        return BeamSection(**values), None
    rows = []
    for station in beam.sections:
        given = {n: getattr(station, n) for n in PROPERTY_KEYS}
        row = {n: uniform[n] if given[n] is None else given[n] for n in PROPERTY_KEYS}
        # an inertia derives from the station's own mass unless given here or on the beam
        rows.append(_resolved(row, beam.section_width, beam.section_height))
    section = BeamSection(**{n: np.array([r[n] for r in rows]) for n in PROPERTY_KEYS})
    return section, np.array([s.x for s in beam.sections])


def carbody_description(config):
    """The description of a configuration's carbody, for :func:`fem.description.carbody_model`.

    Parameters
    ----------
    config : studies.config.Config

    Returns
    -------
    fem.description.BeamDescription, ShellDescription or MeshDescription
    """
    body = config.carbody
    if body.model == "shell":
        from .shell import shell_description

        return shell_description(config)
    if body.model == "mesh":
        from .shell import mesh_description

        return mesh_description(config)
    if body.model == "deck":
        from .shell import deck_description

        return deck_description(config)
    section, station_x = beam_section(body.beam)
    return BeamDescription(body.length, body.beam.elements, section, theory=body.beam.theory,
                           point_masses=body.point_masses, station_x=station_x)


def build_model(config):
    """The finite-element carbody of a configuration (beam, shell or mesh).

    One description (:func:`carbody_description`) handed to fem in one call.

    Parameters
    ----------
    config : studies.config.Config

    Returns
    -------
    fem.carbody.BeamModel or fem.shell.ShellModel

    Raises
    ------
    ConfigError
        ``carbody.shell.total_mass`` lighter than the structure and its equipment, or a shell
        or mesh body whose free-free solve would not fit in the machine's memory (refused
        before assembly, with the estimate and what would fit).
    """
    if config.carbody.model == "shell":  # the size from the layout, before meshing
        n_dof = check_shell_layout(config)
        try:
            check_solve_memory(n_dof, available_solver("auto"), config.analysis.n_modes)
        except SolveMemoryError as e:
            raise ConfigError(_memory_message(config, e)) from None
    description = carbody_description(config)
    try:
        return carbody_model(description, n_modes=config.analysis.n_modes)
    except TotalMassError as e:
        raise ConfigError(f"carbody.shell.{e}") from None
    except SolveMemoryError as e:
        raise ConfigError(_memory_message(config, e)) from None


def _memory_message(config, error):
    """The refusal of a solve too large for the machine, with the size that would fit."""
    fits = largest_solve(error.available, error.solver, config.analysis.n_modes)
    if config.carbody.model == "shell":
        size = config.carbody.shell.element_size
        # one node per element_size^2 of surface: DOF scale as 1 / element_size^2
        coarser = size * (error.n_dof / max(fits, 1)) ** 0.5
        step = 10.0 ** (math.floor(math.log10(coarser)) - 2)
        coarser = math.ceil(coarser / step) * step  # three digits, rounded up: it fits
        return (f"carbody.shell.element_size: {error}; allowed here: at least {coarser:.3g} m "
                f"(about {fits} DOF), got {size:g}")
    return (f"carbody.mesh: {error}; allowed here: a mesh of at most about {fits} DOF, "
            f"got {error.n_dof}")
