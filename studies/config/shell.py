"""YAML configuration of the shell carbody: ``carbody.shell`` (SI units).

Used when ``carbody.model: shell`` (``carbody.mesh`` when ``carbody.model: mesh``);
docs/config.md lists every key. The defaults are a plain aluminium box tube, 3 m x 3 m with
10 mm walls; the built-in default vehicle body comes in its own file (studies/config/defaults/).
"""

from __future__ import annotations

from dataclasses import dataclass

from fem.shell_underframe import MODELS as MEMBER_MODELS

from .schema import Field, between, fail, nonnegative, one_of, positive

__all__ = [
    "UNDERFRAME_MEMBERS",
    "layout_arguments",
    "DECK_FORMATS",
    "DECK_UNITS",
    "DeckConfig",
    "MeshConfig",
    "MeshGroupConfig",
    "MaterialConfig",
    "ThicknessConfig",
    "OpeningsConfig",
    "DoubleSkinConfig",
    "FramesConfig",
    "MemberConfig",
    "SectionPropertiesConfig",
    "BolsterConfig",
    "CrossMembersConfig",
    "StringersConfig",
    "UnderframeConfig",
    "ShellConfig",
    "SHELL_SPECS",
    "PANEL_GROUPS",
]

PANEL_GROUPS = ("floor", "side", "roof", "end")
SIDES = ("both", "left", "right")


@dataclass(frozen=True)
class MaterialConfig:
    """Isotropic linear-elastic material: Pa, -, kg/m^3 (default aluminium)."""

    E: float = 70.0e9
    nu: float = 0.33
    rho: float = 2700.0


@dataclass(frozen=True)
class ThicknessConfig:
    """Panel thickness per group, m; one number in the file sets all four."""

    floor: float = 0.010
    side: float = 0.010
    roof: float = 0.010
    end: float = 0.010

    @classmethod
    def from_number(cls, value, path):
        """All panels of one thickness (``thickness: 0.01``)."""
        if not value > 0:
            raise fail(path, "must be > 0", value)
        return cls(value, value, value, value)


@dataclass(frozen=True)
class OpeningsConfig:
    """Rectangular openings in the side walls (windows, or doors from the floor up).

    ``count`` openings per side, ``width`` x ``height`` m, lower edge at ``sill`` m above the
    floor (0 for doors), spread evenly along the body unless ``first_x`` and ``pitch`` are
    given (m).
    """

    count: int
    width: float
    height: float
    sill: float = 0.0
    sides: str = "both"
    first_x: float | None = None
    pitch: float | None = None


@dataclass(frozen=True)
class DoubleSkinConfig:
    """Double-skin extruded panels: two skins of ``skin_thickness`` m, ``core_depth`` m apart.

    Replaces the solid thickness: membrane 2 t_s, bending t_b with t_b^3 / 12 = 2 t_s (d/2)^2
    (skins' own bending neglected), shear ``web_fraction`` of the membrane thickness, mass
    ``2 t_s rho`` plus ``web_fraction`` of it for the core webs.
    """

    skin_thickness: float = 0.003
    core_depth: float = 0.06
    web_fraction: float = 0.3


@dataclass(frozen=True)
class FramesConfig:
    """Transverse ring frames: thin-walled box beams around the section every ``spacing`` m.

    ``depth`` (m, in the ring plane), ``width`` (m, along the body) and wall ``thickness``
    (m) of the frame section, of the shell's material; stations from ``first_x`` (default:
    centred on the body). Frames are Euler-Bernoulli beams sharing the shell nodes; they
    stop at openings.
    """

    spacing: float
    depth: float = 0.1
    width: float = 0.05
    thickness: float = 0.003
    first_x: float | None = None
    eccentricity: float | None = None               # m inside the skin; None: see below


@dataclass(frozen=True)
class SectionPropertiesConfig:
    """A member's section given by its properties instead of its box sizes (m^2, m^4)."""

    area: float
    I_vertical: float
    I_lateral: float
    J: float
    shear_area_vertical: float
    shear_area_lateral: float


@dataclass(frozen=True)
class MemberConfig:
    """An underframe member, as a beam (``model: beam``) or as plates (``model: plates``).

    A beam is an extruded box ``depth`` x ``width`` (m, mid-line sizes) hanging below the
    floor, its axis ``eccentricity`` m below the floor's mid-surface. Without
    ``eccentricity`` the member hangs under the floor panel: half the panel's depth (half the
    double-skin core plus a skin, or half the floor thickness) plus half the member's depth.
    ``properties`` replaces the box's area, second moments, torsion constant and shear areas
    (fem.shell_underframe.box_member_section); ``depth`` still sets the default
    eccentricity.

    As plates the member is one web of ``web_thickness`` (shell quads) from the floor's
    mid-surface down to the member's lower face (``eccentricity + depth / 2`` below it, so
    the same as the beam's) and a flange ``width`` x ``flange_thickness`` along the web's
    lower edge (fem.shell_underframe.flange_cap_section): with the floor, an open I section.
    """

    depth: float = 0.2
    width: float = 0.1
    web_thickness: float = 0.005
    flange_thickness: float = 0.005
    eccentricity: float | None = None
    properties: SectionPropertiesConfig | None = None
    model: str = "beam"                             # beam | plates


@dataclass(frozen=True)
class BolsterConfig(MemberConfig):
    """Bolster beams across the floor, one at each ``x`` (m; default the bogie centres)."""

    x: tuple[float, ...] | None = None


@dataclass(frozen=True)
class CrossMembersConfig(MemberConfig):
    """Cross-members under the floor every ``pitch`` m, from ``first_x`` (default: centred)."""

    pitch: float = 1.0
    first_x: float | None = None


@dataclass(frozen=True)
class StringersConfig(MemberConfig):
    """Longitudinal floor stringers along the floor lines ``y`` (m)."""

    y: tuple[float, ...] = ()


@dataclass(frozen=True)
class UnderframeConfig:
    """Underframe members of the parametric body (fem.shell_underframe); each optional."""

    sole_bar: MemberConfig | None = None
    bolster: BolsterConfig | None = None
    cross_members: CrossMembersConfig | None = None
    stringers: StringersConfig | None = None


@dataclass(frozen=True)
class ShellConfig:
    """The parametric shell carbody (an extruded section; docs/config.md)."""

    width: float = 3.0                              # m, mid-surface
    height: float = 3.0                             # m, mid-surface, floor to roof
    corner_radius: float = 0.0                      # m; 0 = sharp box corners
    thickness: ThicknessConfig = ThicknessConfig()  # m, or one number for all panels
    material: MaterialConfig = MaterialConfig()
    end_walls: bool = False
    element_size: float = 0.25                      # m
    double_skin: DoubleSkinConfig | None = None
    nonstructural_mass: float = 0.0                 # kg/m^2 over every panel
    total_mass: float | None = None                 # kg; sets the non-structural mass per area
    windows: OpeningsConfig | None = None
    doors: OpeningsConfig | None = None
    frames: FramesConfig | None = None
    underframe: UnderframeConfig | None = None


@dataclass(frozen=True)
class MeshGroupConfig:
    """Section of one face group of an imported mesh (m, kg/m^2)."""

    name: str
    thickness: float
    nonstructural_mass: float = 0.0


DECK_FORMATS = ("inp", "bdf")
DECK_UNITS = ("m", "mm")


@dataclass(frozen=True)
class DeckConfig:
    """An FE deck of the carbody (``carbody.model: deck``): nodes, shells, sections, masses.

    ``file`` is relative to the config file's folder; ``format`` is the deck's (``inp``:
    Abaqus / CalculiX; ``bdf``: Nastran bulk data; empty: from the file's suffix, ``.inp`` or
    ``.bdf``, ``.dat``, ``.nas``); ``units`` its unit system, ``m`` (m, kg, s, N, Pa) or ``mm``
    (mm, t, s, N, MPa). What the deck holds and carbody reads: fem.inp_reader, fem.bdf_reader.
    Like an imported mesh, the body's axis is x and ``carbody.length`` is the deck's extent
    along x.
    """

    file: str = ""
    format: str = ""
    units: str = "m"


@dataclass(frozen=True)
class MeshConfig:
    """An imported surface mesh (``carbody.model: mesh``): one shell element per face.

    ``file`` is relative to the config file's folder. Faces take ``thickness`` and
    ``nonstructural_mass`` unless their group is listed in ``groups``. The body's axis is x:
    the mesh is shifted to start at x = 0 and ``carbody.length`` is its extent along x
    (studies.config.mesh_file.mesh_body_length).
    """

    file: str = ""
    merge_vertices: bool = False
    thickness: float = 0.010
    nonstructural_mass: float = 0.0
    material: MaterialConfig = MaterialConfig()
    groups: tuple[MeshGroupConfig, ...] = ()


_MEMBER_FIELDS = (
    Field("depth", "float", positive),
    Field("width", "float", positive),
    Field("web_thickness", "float", positive),
    Field("flange_thickness", "float", positive),
    Field("eccentricity", "float", nonnegative, optional=True),
    Field("properties", SectionPropertiesConfig, optional=True),
    Field("model", "str", one_of(MEMBER_MODELS)),
)

SHELL_SPECS = {
    FramesConfig: (
        Field("spacing", "float", positive),
        Field("depth", "float", positive),
        Field("width", "float", positive),
        Field("thickness", "float", positive),
        Field("first_x", "float", nonnegative, optional=True),
        Field("eccentricity", "float", nonnegative, optional=True),
    ),
    SectionPropertiesConfig: tuple(Field(name, "float", positive) for name in (
        "area", "I_vertical", "I_lateral", "J", "shear_area_vertical", "shear_area_lateral")),
    MemberConfig: _MEMBER_FIELDS,
    BolsterConfig: (*_MEMBER_FIELDS, Field("x", "floats", optional=True)),
    CrossMembersConfig: (*_MEMBER_FIELDS, Field("pitch", "float", positive),
                         Field("first_x", "float", nonnegative, optional=True)),
    StringersConfig: (*_MEMBER_FIELDS, Field("y", "floats")),
    UnderframeConfig: (
        Field("sole_bar", MemberConfig, optional=True),
        Field("bolster", BolsterConfig, optional=True),
        Field("cross_members", CrossMembersConfig, optional=True),
        Field("stringers", StringersConfig, optional=True),
    ),
    MeshGroupConfig: (
        Field("name", "str"),
        Field("thickness", "float", positive),
        Field("nonstructural_mass", "float", nonnegative),
    ),
    DeckConfig: (
        Field("file", "str"),
        Field("format", "str", lambda v: None if v in ("", *DECK_FORMATS) else
              f"must be one of {', '.join(DECK_FORMATS)} (or left out: from the file's "
              f"suffix)"),
        Field("units", "str", one_of(DECK_UNITS)),
    ),
    MeshConfig: (
        Field("file", "str"),
        Field("merge_vertices", "bool"),
        Field("thickness", "float", positive),
        Field("nonstructural_mass", "float", nonnegative),
        Field("material", MaterialConfig),
        Field("groups", ("list", MeshGroupConfig)),
    ),
    MaterialConfig: (
        Field("E", "float", positive),
        Field("nu", "float", lambda v: None if 0.0 <= v < 0.5 else "must be in [0, 0.5)"),
        Field("rho", "float", positive),
    ),
    ThicknessConfig: tuple(Field(g, "float", positive) for g in PANEL_GROUPS),
    OpeningsConfig: (
        Field("count", "int", between(0, 1000)),
        Field("width", "float", positive),
        Field("height", "float", positive),
        Field("sill", "float", nonnegative),
        Field("sides", "str", one_of(SIDES)),
        Field("first_x", "float", nonnegative, optional=True),
        Field("pitch", "float", positive, optional=True),
    ),
    DoubleSkinConfig: (
        Field("skin_thickness", "float", positive),
        Field("core_depth", "float", positive),
        Field("web_fraction", "float", nonnegative),
    ),
    ShellConfig: (
        Field("width", "float", positive),
        Field("height", "float", positive),
        Field("corner_radius", "float", nonnegative),
        Field("thickness", ThicknessConfig),
        Field("material", MaterialConfig),
        Field("end_walls", "bool"),
        Field("element_size", "float", positive),
        Field("double_skin", DoubleSkinConfig, optional=True),
        Field("nonstructural_mass", "float", nonnegative),
        Field("total_mass", "float", positive, optional=True),
        Field("windows", OpeningsConfig, optional=True),
        Field("doors", OpeningsConfig, optional=True),
        Field("frames", FramesConfig, optional=True),
        Field("underframe", UnderframeConfig, optional=True),
    ),
}


UNDERFRAME_MEMBERS = {"sole_bar": "sole_bar", "bolster": "bolster",
                      "cross_members": "cross_member", "stringers": "stringer"}


def _openings(o):
    if o is None:
        return None
    return {"count": o.count, "width": o.width, "height": o.height, "sill": o.sill,
            "sides": o.sides, "first_x": o.first_x, "pitch": o.pitch}


def layout_arguments(shell, length):
    """The geometry of a shell config as fem.shell_carbody.extruded_carbody takes it.

    Openings, frame stations and the underframe's layout and models; the offsets are the
    configured ones or 0 and a plate web reaches ``depth`` below the floor's mid-surface
    unless ``eccentricity`` is given (studies.models.shell resolves the defaults, which
    depend on the panels' depth). Enough for fem.shell_carbody.check_layout.

    Returns
    -------
    dict
    """
    frames = None
    if shell.frames is not None:
        f = shell.frames
        frames = {"spacing": f.spacing, "first_x": f.first_x,
                  "eccentricity": f.eccentricity or 0.0}
    underframe = None
    if shell.underframe is not None:
        underframe = {}
        for key in UNDERFRAME_MEMBERS:
            member = getattr(shell.underframe, key)
            if member is None:
                continue
            e = member.eccentricity
            entry = {"model": member.model, "eccentricity": e or 0.0}
            if member.model == "plates":
                entry = {"model": "plates",
                         "web_height": member.depth if e is None else e + 0.5 * member.depth}
            if key == "bolster":
                entry["x"] = list(member.x or ())
            elif key == "cross_members":
                entry.update(pitch=member.pitch, first_x=member.first_x)
            elif key == "stringers":
                entry["y"] = list(member.y)
            underframe[key] = entry
    return {"length": length, "width": shell.width, "height": shell.height,
            "corner_radius": shell.corner_radius, "element_size": shell.element_size,
            "end_walls": shell.end_walls, "windows": _openings(shell.windows),
            "doors": _openings(shell.doors), "frames": frames, "underframe": underframe}
