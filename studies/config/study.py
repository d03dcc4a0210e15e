"""YAML configuration of a carbody study, read into frozen dataclasses (SI units).

A config file is read with :func:`yaml.safe_load` and checked by :func:`parse_config`, which fills
every omitted key with the default of the built-in Khadanga and Lee body (``studies/config/
defaults/khadanga_beam.yaml``). Every problem is one :class:`ConfigError` whose message names the
key path, what is wrong and the offending value, e.g. ``carbody.beam.EI_vertical: must be > 0, got
-1``.

Validation is table driven: ``SPECS`` lists, per dataclass, each YAML key with its kind and its
range check (one table per section, in this package's modules); one walker
(:func:`studies.config.schema.build_dataclass`) applies the table at every level, and
:func:`studies.config.carbody.check_carbody` applies the few rules that relate two keys
(stations within the length, increasing stations, number of modes against the number of DOFs). See
docs/config.md for every key.

Number fields accept an int, a float or a string that parses as a finite float, because PyYAML
(YAML 1.1) reads ``1e9`` and ``2.18e9`` as strings; write ``2.18e+9`` to get a YAML float.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, is_dataclass
from pathlib import Path
from typing import Any

import yaml

from ..errors import ConfigError
from .carbody import CARBODY_SPECS, AnalysisConfig, CarbodyConfig, check_carbody
from .deck_file import deck_body_length
from .limits import check_limits
from .mesh_file import mesh_body_length
from .reduction import REDUCTION_SPECS
from .schema import Field, build_dataclass, did_you_mean, fail
from .shell import SHELL_SPECS
from .sweep import SWEEP_SPECS, SweepConfig
from .tuning import TUNING_SPECS, TuningConfig
from .vehicle import VEHICLE_SPECS, ResponseConfig, TrackConfig, VehicleConfig

__all__ = [
    "BUILTIN_BODIES", "DEFAULTS_DIR", "DEFAULT_CONFIG_PATH", "SPECS", "Config", "builtin_config",
    "check_vehicle", "config_to_dict", "default_config", "load_config", "parse_config",
    "source_label",
]

DEFAULTS_DIR = Path(__file__).parent / "defaults"
DEFAULT_CONFIG_PATH = DEFAULTS_DIR / "khadanga_beam.yaml"
BUILTIN_BODIES: dict[str, Path] = {p.stem: p for p in sorted(DEFAULTS_DIR.glob("*.yaml"))}
BUILTIN_BODIES.setdefault("khadanga_beam", DEFAULT_CONFIG_PATH)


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
SPECS: dict[type, tuple[Field, ...]] = {
    **CARBODY_SPECS,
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


def bolsters_at_bogies(config: Config) -> Config:
    """The config with ``carbody.shell.underframe.bolster.x`` set to the bogie centres if omitted.

    The bolsters are where the bogies are; setting the stations in the config (rather than
    when the mesh is built) keeps every carbody input inside ``carbody``, where the cache keys
    and the reduced body's ``carbody_sha256`` look.
    """
    shell = config.carbody.shell
    if config.carbody.model != "shell" or shell.underframe is None:
        return config
    bolster = shell.underframe.bolster
    if bolster is None or bolster.x is not None:
        return config
    x = tuple(float(v) for v in config.vehicle.bogies.positions(config.carbody.length))
    underframe = dataclasses.replace(shell.underframe, bolster=dataclasses.replace(bolster, x=x))
    shell = dataclasses.replace(shell, underframe=underframe)
    return dataclasses.replace(config, carbody=dataclasses.replace(config.carbody, shell=shell))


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
    config = dataclasses.replace(build_dataclass(Config, data, "", SPECS), source=str(source))
    carbody = data.get("carbody")
    length_given = isinstance(carbody, Mapping) and "length" in carbody
    if config.carbody.model == "mesh":  # the length is the mesh's extent along x
        config = mesh_body_length(config, length_given)
    elif config.carbody.model == "deck":  # the same for a deck
        config = deck_body_length(config, length_given)
    config = bolsters_at_bogies(config)
    check_carbody(config)
    check_limits(config)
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
    except RecursionError:
        raise ConfigError(f"{name}: nested too deeply to be a configuration (a configuration "
                          "is a few levels of mappings and lists)") from None
    if data is None:
        raise ConfigError(f"{name}: the file is empty; expected a mapping with keys carbody, "
                          "analysis")
    try:
        return parse_config(data, source=name)
    except RecursionError:
        raise ConfigError(f"{name}: nested too deeply to be a configuration") from None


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
