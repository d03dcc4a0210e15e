"""YAML configuration of a carbody study, read into frozen dataclasses (SI units).

A config file is read with :func:`yaml.safe_load` and checked by :func:`parse_config`, which fills
every omitted key with the default of the built-in Khadanga and Lee body (``studies/defaults/
khadanga_beam.yaml``). Every problem is one :class:`ConfigError` whose message names the key path,
what is wrong and the offending value, e.g. ``carbody.beam.EI_vertical: must be > 0, got -1``.

Validation is table driven: ``SPECS`` lists, per dataclass, each YAML key with its kind and its
range check; one walker (``_build``) applies the table at every level, and ``_check_across``
applies the few rules that relate two keys (stations within the length, increasing stations,
number of modes against the number of DOFs). See docs/config.md for every key.

Number fields accept an int, a float or a string that parses as a finite float, because PyYAML
(YAML 1.1) reads ``1e9`` and ``2.18e9`` as strings; write ``2.18e+9`` to get a YAML float.
"""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Mapping
from dataclasses import MISSING, dataclass, fields, is_dataclass
from pathlib import Path
from typing import Any

import yaml

from fem.carbody import THEORIES, PointMass

from .reduction_config import REDUCTION_SPECS, ReductionConfig
from .schema import (
    CONVERTERS,
    Check,
    ConfigError,
    Field,
    between,
    config_path,
    fail,
    join_key,
    nonnegative,
    one_of,
    positive,
)
from .shell_config import SHELL_SPECS, MeshConfig, ShellConfig
from .sweep_config import SWEEP_SPECS, SweepConfig
from .tuning_config import TUNING_SPECS, TuningConfig
from .vehicle_config import (
    VEHICLE_SPECS,
    ResponseConfig,
    TrackConfig,
    VehicleConfig,
)

__all__ = [
    "BUILTIN_BODIES", "DEFAULT_CONFIG_PATH", "PROPERTY_KEYS", "AnalysisConfig", "BeamConfig",
    "CarbodyConfig", "Config", "ConfigError", "PointMass", "SectionStation", "builtin_config",
    "check_vehicle", "config_path", "config_to_dict", "default_config", "load_config",
    "parse_config", "source_label",
]

DEFAULTS_DIR = Path(__file__).parent / "defaults"
DEFAULT_CONFIG_PATH = DEFAULTS_DIR / "khadanga_beam.yaml"
BUILTIN_BODIES: dict[str, Path] = {p.stem: p for p in sorted(DEFAULTS_DIR.glob("*.yaml"))}
BUILTIN_BODIES.setdefault("khadanga_beam", DEFAULT_CONFIG_PATH)

PROPERTY_KEYS = ("EI_vertical", "EI_lateral", "GJ", "EA", "mass_per_length",
                 "shear_stiffness_vertical", "shear_stiffness_lateral",
                 "rotary_inertia_vertical", "rotary_inertia_lateral", "polar_inertia")
MODELS = ("beam", "shell", "mesh")
PLANNED_MODELS = ()
MAX_ELEMENTS = 2_000_000
MAX_MODES = 1000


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
    model: str = "beam"                          # "shell" and "mesh" are planned
    beam: BeamConfig = BeamConfig()
    shell: ShellConfig = ShellConfig()
    mesh: MeshConfig = MeshConfig()
    point_masses: tuple[PointMass, ...] = ()
    reduction: ReductionConfig = ReductionConfig()


@dataclass(frozen=True)
class AnalysisConfig:
    """What to compute: ``n_modes`` elastic modes in addition to the 6 rigid-body modes."""

    n_modes: int = 20                            # 1 .. 1000 and <= 6*(elements+1) - 6


@dataclass(frozen=True)
class Config:
    """A whole study configuration; ``source`` is where it came from (not a YAML key)."""

    carbody: CarbodyConfig = CarbodyConfig()
    analysis: AnalysisConfig = AnalysisConfig()
    vehicle: VehicleConfig = VehicleConfig()
    track: TrackConfig = TrackConfig()
    response: ResponseConfig = ResponseConfig()
    sweep: SweepConfig = SweepConfig()
    tuning: TuningConfig = TuningConfig()
    source: str = "<built-in default>"


# ---------------------------------------------------------------- the table
_PROPERTY_CHECKS: dict[str, Check] = {
    key: (nonnegative if key.startswith("rotary") else positive) for key in PROPERTY_KEYS
}
_BOX_DEFAULT = ("rotary_inertia_vertical", "rotary_inertia_lateral", "polar_inertia")

SPECS: dict[type, tuple[Field, ...]] = {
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
        Field("point_masses", ("list", PointMass)),
        Field("reduction", ReductionConfig),
    ),
    AnalysisConfig: (Field("n_modes", "int", between(1, MAX_MODES)),),
    Config: (
        Field("carbody", CarbodyConfig),
        Field("analysis", AnalysisConfig),
        Field("vehicle", VehicleConfig),
        Field("track", TrackConfig),
        Field("response", ResponseConfig),
        Field("sweep", SweepConfig),
        Field("tuning", TuningConfig),
    ),
    **VEHICLE_SPECS,
    **SHELL_SPECS,
    **REDUCTION_SPECS,
    **SWEEP_SPECS,
    **TUNING_SPECS,
}


# ---------------------------------------------------------------- the walker
def did_you_mean(word: object, choices: list[str]) -> str:
    """``"did you mean 'X'? "`` for the closest choice (case-insensitive), else ``""``."""
    lower = {c.lower(): c for c in choices}
    close = difflib.get_close_matches(str(word).lower(), list(lower), n=1)
    return f"did you mean {lower[close[0]]!r}? " if close else ""


def _unknown_key(path: str, key: object, allowed: list[str]) -> ConfigError:
    hint = did_you_mean(key, allowed)
    return ConfigError(f"{join_key(path, key)}: unknown key; {hint}allowed: {', '.join(allowed)}")


def _value(spec: Field, raw: Any, path: str) -> Any:
    if raw is None and spec.optional:
        return None
    kind = spec.kind
    if isinstance(kind, tuple):  # ("list", dataclass); a null list is an empty list
        if raw is None:
            return ()
        if not isinstance(raw, list | tuple):
            raise fail(path, "must be a list", raw)
        return tuple(_build(kind[1], item, f"{path}[{i}]") for i, item in enumerate(raw))
    if isinstance(kind, type):
        if hasattr(kind, "from_number") and not isinstance(raw, Mapping | type(None)):
            return kind.from_number(CONVERTERS["float"](raw, path), path)
        return _build(kind, raw, path)
    value = CONVERTERS[kind](raw, path)
    problem = spec.check(value) if spec.check else None
    if problem:
        raise fail(path, problem, raw)
    return value


def _build(cls: type, raw: Any, path: str) -> Any:
    """Check the mapping ``raw`` against ``SPECS[cls]`` and return a ``cls`` instance."""
    if raw is None:  # ``beam:`` with every line commented out means "all defaults"
        raw = {}
    if not isinstance(raw, Mapping):
        raise fail(path, "must be a mapping", raw)
    specs = SPECS[cls]
    allowed = [s.name for s in specs]
    for key in raw:
        if key not in allowed:
            raise _unknown_key(path, key, allowed)
    defaults = {f.name: f for f in fields(cls)}
    values = {}
    for spec in specs:
        key_path = join_key(path, spec.name)
        if spec.name in raw:
            values[spec.name] = _value(spec, raw[spec.name], key_path)
        elif defaults[spec.name].default is MISSING:
            raise fail(key_path, "required key is missing", dict(raw))
    return cls(**values)


def _check_across(config: Config) -> None:
    """Rules that relate two keys: positions within the length, modes within the DOF count."""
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
    elements = body.beam.elements
    n_max = 6 * (elements + 1) - 6
    if config.analysis.n_modes > n_max:
        raise fail("analysis.n_modes", f"must be <= 6*(elements+1) - 6 = {n_max} "
                    f"for carbody.beam.elements = {elements}", config.analysis.n_modes)


def check_vehicle(config: Config) -> None:
    """Vehicle rules, checked when a vehicle study runs (a carbody-only study skips them).

    Bogies and devices on the body, one frequency per mode, a uniform beam for closed-form
    modes.
    """
    length = config.carbody.length
    within = f"must be within [0, {length!r}] (carbody.length)"
    vehicle = config.vehicle
    for i, x in enumerate(vehicle.bogies.positions(length)):
        if not 0.0 <= x <= length:
            path = "vehicle.bogies.x" if vehicle.bogies.x else "vehicle.bogies.semi_spacing"
            raise fail(f"{path}[{i}]" if vehicle.bogies.x else path, within, x)
    for i, device in enumerate(vehicle.devices):
        if not 0.0 <= device.x <= length:
            raise fail(f"vehicle.devices[{i}].x", within, device.x)
    modes = vehicle.carbody
    if modes.frequencies_hz is not None and len(modes.frequencies_hz) != modes.n_modes:
        raise fail("vehicle.carbody.frequencies_hz",
                    f"must have one value per mode (vehicle.carbody.n_modes = {modes.n_modes})",
                    list(modes.frequencies_hz))
    if modes.modes == "closed_form" and modes.n_modes and config.carbody.beam.sections:
        raise fail("vehicle.carbody.modes", "closed_form needs a uniform beam, but "
                    "carbody.beam.sections is given; use 'rigid' or a uniform beam", modes.modes)


# ---------------------------------------------------------------- public functions
def parse_config(data: object, source: str = "<string>") -> Config:
    """Validate an already loaded mapping and fill omitted keys with the defaults.

    Parameters
    ----------
    data : object
        The result of ``yaml.safe_load`` (or an equivalent dict), keys ``carbody``, ``analysis``.
    source : str
        Where the data came from; stored in ``Config.source`` and used in top-level messages.

    Returns
    -------
    Config
        The fully resolved configuration, SI units.

    Raises
    ------
    ConfigError
        On the first invalid key or value, naming its key path.
    """
    if not isinstance(data, Mapping):
        raise fail(source, "the top level must be a mapping with keys carbody, analysis", data)
    config = dataclasses.replace(_build(Config, data, ""), source=str(source))
    if config.carbody.model == "mesh":  # the length is the mesh's extent along x
        from .shell_model import mesh_body_length

        carbody = data.get("carbody")
        config = mesh_body_length(config, isinstance(carbody, Mapping) and "length" in carbody)
    _check_across(config)
    return config


def load_config(path: str | Path | None = None) -> Config:
    """Read and validate a YAML config file.

    Parameters
    ----------
    path : str or Path, optional
        The file; None reads the built-in default body, :data:`DEFAULT_CONFIG_PATH`.

    Returns
    -------
    Config
        With ``source`` set to ``str(path)``.

    Raises
    ------
    ConfigError
        If the file is missing, unreadable, not UTF-8, not valid YAML, empty or invalid.
    """
    path = DEFAULT_CONFIG_PATH if path is None else Path(path)
    name = str(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        hint = (f"; {path.stem!r} is a built-in body, use builtin_config"
                if path.stem in BUILTIN_BODIES and path.suffix == "" else "")
        raise ConfigError(f"config file not found: {name!r}{hint}") from None
    except IsADirectoryError:
        raise ConfigError(f"config path is a directory, not a file: {name!r}") from None
    except (OSError, ValueError) as exc:  # ValueError: a NUL byte in the path
        reason = getattr(exc, "strerror", None) or str(exc)
        raise ConfigError(f"cannot read config file {name!r}: {reason}") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{name}: not UTF-8 text (byte {raw[exc.start]:#04x} at offset "
                          f"{exc.start})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{name}: {_yaml_message(exc)}") from None
    if data is None:
        raise ConfigError(f"{name}: the file is empty; expected a mapping with keys carbody, "
                          "analysis")
    return parse_config(data, source=name)


def _yaml_message(exc: yaml.YAMLError) -> str:
    """One line from a PyYAML error: ``YAML syntax error at line L, column C: problem``."""
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    problem = getattr(exc, "problem", None) or getattr(exc, "context", None)
    if mark is not None and problem:
        return f"YAML syntax error at line {mark.line + 1}, column {mark.column + 1}: {problem}"
    return "YAML syntax error: " + " ".join(str(exc).split())


def builtin_config(name: str) -> Config:
    """Load the built-in body ``name`` (a key of :data:`BUILTIN_BODIES`, e.g. ``khadanga_beam``).

    Raises
    ------
    ConfigError
        If there is no such built-in body; the closest name is suggested.
    """
    if name not in BUILTIN_BODIES:
        names = sorted(BUILTIN_BODIES)
        raise ConfigError(f"unknown built-in body {name!r}; {did_you_mean(name, names)}"
                          f"available: {', '.join(names)}")
    return load_config(BUILTIN_BODIES[name])


def default_config() -> Config:
    """Return the built-in Khadanga and Lee body from the dataclass defaults (no file is read)."""
    return Config()


def source_label(source: str) -> str:
    """How a config's source is named in results: ``built-in NAME`` or the file's name.

    Results and reports carry no folder of the machine that wrote them; the config itself is
    saved beside them (``carbody run``'s ``config.yaml``).
    """
    path = Path(str(source))
    if path.suffix in (".yaml", ".yml") and path.parent.resolve() == DEFAULTS_DIR.resolve():
        return f"built-in {path.stem}"
    return path.name if path.suffix else str(source)


def config_to_dict(config: Config) -> dict:
    """Return the fully resolved config as plain dicts, lists, numbers, strings and None.

    ``parse_config(config_to_dict(c), c.source) == c``; ``source`` is not included. The result
    can be written with ``yaml.safe_dump``.
    """
    return _plain(config)


def _plain(obj: Any) -> Any:
    if is_dataclass(obj):
        return {s.name: _plain(getattr(obj, s.name)) for s in SPECS[type(obj)]}
    if isinstance(obj, tuple):
        return [_plain(v) for v in obj]
    return obj
