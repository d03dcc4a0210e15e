"""YAML configuration of the carbody: key ``carbody`` (length, model, beam, point masses).

Also ``analysis`` (how many elastic modes) and the rules that relate them: stations and point
masses within the length, modes within the number of degrees of freedom. See docs/config.md.
"""

from __future__ import annotations

from dataclasses import dataclass

from fem.carbody import THEORIES, PointMass

from ..errors import ConfigError
from .reduction import ReductionConfig
from .schema import Check, Field, between, fail, nonnegative, one_of, positive
from .shell import UNDERFRAME_MEMBERS, DeckConfig, MeshConfig, ShellConfig, layout_arguments

__all__ = [
    "CARBODY_SPECS", "MAX_ELEMENTS", "MAX_MODES", "MODELS", "PROPERTY_KEYS", "AnalysisConfig",
    "BeamConfig", "CarbodyConfig", "SectionStation", "check_carbody", "check_shell_layout"
]

PROPERTY_KEYS = ("EI_vertical", "EI_lateral", "GJ", "EA", "mass_per_length",
                 "shear_stiffness_vertical", "shear_stiffness_lateral",
                 "rotary_inertia_vertical", "rotary_inertia_lateral", "polar_inertia")
MODELS = ("beam", "shell", "mesh", "deck")
PLANNED_MODELS = ()
MAX_ELEMENTS = 2_000_000
MAX_MODES = 1000
MAX_FLOOR_POINTS = 10_000  # output points along the floor line (carbody.reduction.floor_spacing)


@dataclass(frozen=True)
class SectionStation:
    """One row of ``carbody.beam.sections``; a property left None inherits the beam's value.

    Units as in :class:`BeamConfig`; ``x`` is the station position, m, within [0, length].
    """

    x: float
    EI_vertical: float | None = None
    EI_lateral: float | None = None
    GJ: float | None = None
    EA: float | None = None
    mass_per_length: float | None = None
    shear_stiffness_vertical: float | None = None
    shear_stiffness_lateral: float | None = None
    rotary_inertia_vertical: float | None = None
    rotary_inertia_lateral: float | None = None
    polar_inertia: float | None = None


@dataclass(frozen=True)
class BeamConfig:
    """Beam model of the carbody: uniform properties, optionally varied along x by ``sections``.

    Inertias left None come from a thin-walled box ``section_width`` x ``section_height``
    (formulas in docs/config.md); shear stiffness and bending rotary inertia are used by the
    Timoshenko theory only.
    """

    theory: str = "euler-bernoulli"              # or "timoshenko"
    elements: int = 100                          # 1 .. 2 000 000
    EI_vertical: float = 2.18e9                  # N m^2, bending in the vertical x-z plane
    EI_lateral: float = 6.0e9                    # N m^2, bending in the lateral x-y plane
    GJ: float = 3.0e9                            # N m^2, torsion
    EA: float = 5.0e9                            # N, axial
    mass_per_length: float = 26000.0 / 24.5      # kg/m
    shear_stiffness_vertical: float = 1.0e9      # N, kappa G A for shear in z
    shear_stiffness_lateral: float = 1.0e9       # N, kappa G A for shear in y
    rotary_inertia_vertical: float | None = None  # kg m, about y (rotation in x-z); >= 0
    rotary_inertia_lateral: float | None = None   # kg m, about z (rotation in x-y); >= 0
    polar_inertia: float | None = None            # kg m, about the beam axis; > 0
    section_width: float = 3.0                   # m, box envelope along y
    section_height: float = 3.0                  # m, box envelope along z
    sections: tuple[SectionStation, ...] = ()    # x strictly increasing; () = uniform


@dataclass(frozen=True)
class CarbodyConfig:
    """The carbody: length (m), model kind, beam properties and point masses."""

    length: float = 24.5
    model: str = "beam"                          # beam, shell, mesh or deck
    beam: BeamConfig = BeamConfig()
    shell: ShellConfig = ShellConfig()
    mesh: MeshConfig = MeshConfig()
    deck: DeckConfig = DeckConfig()
    modes_file: str = ""                         # CalculiX .frd: modes computed elsewhere
    point_masses: tuple[PointMass, ...] = ()
    reduction: ReductionConfig = ReductionConfig()


@dataclass(frozen=True)
class AnalysisConfig:
    """What to compute: ``n_modes`` elastic modes in addition to the 6 rigid-body modes."""

    n_modes: int = 20                            # 1 .. 1000 and <= 6*(elements+1) - 6


_PROPERTY_CHECKS: dict[str, Check] = {
    key: (nonnegative if key.startswith("rotary") else positive) for key in PROPERTY_KEYS
}
_BOX_DEFAULT = ("rotary_inertia_vertical", "rotary_inertia_lateral", "polar_inertia")

CARBODY_SPECS: dict[type, tuple[Field, ...]] = {
    SectionStation: (
        Field("x", "float"),
        *(Field(k, "float", _PROPERTY_CHECKS[k], optional=True) for k in PROPERTY_KEYS),
    ),
    BeamConfig: (
        Field("theory", "str", one_of(THEORIES)),
        Field("elements", "int", between(1, MAX_ELEMENTS)),
        *(Field(k, "float", _PROPERTY_CHECKS[k], optional=k in _BOX_DEFAULT)
          for k in PROPERTY_KEYS),
        Field("section_width", "float", positive),
        Field("section_height", "float", positive),
        Field("sections", ("list", SectionStation)),
    ),
    PointMass: (
        Field("x", "float"), Field("mass", "float", positive), Field("y", "float"),
        Field("z", "float"), Field("inertia", "triple"), Field("name", "str"),
        Field("patch_radius", "float", positive),
    ),
    CarbodyConfig: (
        Field("length", "float", positive),
        Field("model", "str", one_of(MODELS, PLANNED_MODELS)),
        Field("beam", BeamConfig),
        Field("shell", ShellConfig),
        Field("mesh", MeshConfig),
        Field("deck", DeckConfig),
        Field("modes_file", "str"),
        Field("point_masses", ("list", PointMass)),
        Field("reduction", ReductionConfig),
    ),
    AnalysisConfig: (Field("n_modes", "int", between(1, MAX_MODES)),),
}


def _shell_key(message, keys):
    """``carbody.shell.<key>: ...`` for a message of fem.shell_carbody that starts with a key."""
    head = message.split(":", 1)[0].split(" ", 1)[0].split(".", 1)[0]
    return f"carbody.shell.{message}" if head in keys else f"carbody.shell: {message}"


def check_shell_layout(config) -> int:
    """Check the parametric shell body's geometry without meshing it; its estimated DOF.

    Openings, corner radius, frames and underframe must fit the body
    (fem.shell_carbody.check_layout), a ``plates`` member takes no ``properties``, and
    ``analysis.n_modes`` must be below the DOF count.

    Returns
    -------
    int
        Estimated number of DOF (six per node).
    """
    from fem.shell_carbody import check_layout

    body = config.carbody
    for key in UNDERFRAME_MEMBERS:
        member = getattr(body.shell.underframe, key, None)
        if member is not None and member.model == "plates" and member.properties is not None:
            raise fail(f"carbody.shell.underframe.{key}.properties",
                       "is for model 'beam'; a 'plates' member takes depth, width, "
                       "web_thickness and flange_thickness", "given")
    layout = layout_arguments(body.shell, body.length)
    try:
        n_nodes = check_layout(**layout)
    except ValueError as e:
        raise ConfigError(_shell_key(str(e), layout)) from None
    n_dof = 6 * n_nodes
    if config.analysis.n_modes > n_dof - 7:
        raise fail("analysis.n_modes", f"must be below the body's about {n_dof} DOF "
                   f"(carbody.shell.element_size = {body.shell.element_size!r})",
                   config.analysis.n_modes)
    return n_dof


def check_carbody(config) -> None:
    """Rules that relate two keys: positions within the length, modes within the DOF count.

    Parameters
    ----------
    config : studies.config.Config

    Raises
    ------
    ConfigError
        Naming the key of the first position or count out of range.
    """
    body = config.carbody
    within = f"must be within [0, {body.length!r}] (carbody.length)"
    previous = None
    for i, station in enumerate(body.beam.sections):
        path = f"carbody.beam.sections[{i}].x"
        if not 0.0 <= station.x <= body.length:
            raise fail(path, within, station.x)
        if previous is not None and station.x <= previous:
            raise fail(path, f"must be greater than the previous station's x ({previous!r})",
                        station.x)
        previous = station.x
    for i, mass in enumerate(body.point_masses):
        if not 0.0 <= mass.x <= body.length:
            raise fail(f"carbody.point_masses[{i}].x", within, mass.x)
    if body.model == "shell":
        check_shell_layout(config)
    spacing = body.reduction.floor_spacing
    if body.length / spacing > MAX_FLOOR_POINTS:
        raise fail("carbody.reduction.floor_spacing", f"puts {body.length / spacing:.3g} points "
                   f"on the {body.length:g} m floor line; at most {MAX_FLOOR_POINTS}", spacing)
    elements = body.beam.elements
    n_max = 6 * (elements + 1) - 6
    if config.analysis.n_modes > n_max:
        raise fail("analysis.n_modes", f"must be <= 6*(elements+1) - 6 = {n_max} "
                    f"for carbody.beam.elements = {elements}", config.analysis.n_modes)
