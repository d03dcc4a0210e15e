"""The swept key of a parameter sweep: its path in the configuration, one config per value.

:func:`resolve_path` checks that ``sweep.path`` (``vehicle.devices[0].inertance``,
``carbody.beam.EI_vertical``) names one number of the configuration; :func:`sweep_configs`
gives the configuration with each of ``sweep.values`` at that path, each validated again, so an
out-of-range value is a ConfigError naming the path and the value.
"""

import dataclasses
import json
import re

from ..config import ConfigError, config_to_dict, parse_config
from ..config.schema import did_you_mean
from ..config.study import SPECS

__all__ = ["path_tokens", "resolve_path", "set_value", "sweep_configs"]

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")


def path_tokens(path):
    """``"vehicle.devices[0].x"`` -> ``["vehicle", "devices", 0, "x"]``."""
    tokens = []
    for part in path.split("."):
        match = _TOKEN.match(part)
        if not match:
            raise ConfigError(f"sweep.path: cannot read {path!r}; write keys separated by dots "
                              "and list indices in brackets, e.g. vehicle.devices[0].inertance")
        tokens.append(match.group(1))
        tokens += [int(i) for i in re.findall(r"\[(\d+)\]", match.group(2))]
    return tokens


def resolve_path(config, path):
    """Check that ``path`` names a number in ``config``; return its kind, ``"float"`` or ``"int"``.

    Raises
    ------
    ConfigError
        Naming the path and what exists where it fails.
    """
    obj, kind, trail = config, type(config), ""
    for token in path_tokens(path):
        here = trail or "the config"
        if isinstance(token, int):
            if not isinstance(obj, tuple):
                raise ConfigError(f"sweep.path: {path!r}: {here} is not a list, got "
                                  f"{_short(obj)}")
            if token >= len(obj):
                raise ConfigError(f"sweep.path: {path!r}: {here} has {len(obj)} entries "
                                  f"(indices 0 to {len(obj) - 1}), got [{token}]")
            obj, kind = obj[token], kind[1] if isinstance(kind, tuple) else "float"
            trail += f"[{token}]"
            continue
        if obj is None:
            raise ConfigError(f"sweep.path: {path!r}: {here} is not set (null); give it in the "
                              "config to sweep a key inside it")
        if not dataclasses.is_dataclass(obj):
            raise ConfigError(f"sweep.path: {path!r}: {here} is {_short(obj)}, it has no key "
                              f"{token!r}")
        specs = {s.name: s for s in SPECS[type(obj)]}
        if token not in specs:
            raise ConfigError(f"sweep.path: {path!r}: {here} has no key {token!r}; "
                              f"{did_you_mean(token, list(specs))}keys there: "
                              f"{', '.join(specs)}")
        obj, kind = getattr(obj, token), specs[token].kind
        trail = f"{trail}.{token}" if trail else token
    if kind not in ("float", "int"):
        inside = ""
        if dataclasses.is_dataclass(obj):
            inside = "; numbers in it: " + ", ".join(
                s.name for s in SPECS[type(obj)] if s.kind in ("float", "int"))
        raise ConfigError(f"sweep.path: {path!r} is not a number, it holds {_short(obj)}{inside}")
    if trail.startswith("sweep."):
        raise ConfigError(f"sweep.path: {path!r} is a key of the sweep itself; sweep a key of "
                          "carbody, analysis, vehicle, track or response")
    if trail.startswith("track.speeds_kmh"):
        raise ConfigError("sweep.path: track.speeds_kmh are the speeds of every point; sweep "
                          "another key")
    return kind


def _short(obj):
    if dataclasses.is_dataclass(obj):
        return f"a mapping ({type(obj).__name__})"
    text = repr(list(obj) if isinstance(obj, tuple) else obj)
    return text if len(text) <= 60 else text[:57] + "..."


def set_value(data, tokens, value):
    """Set ``value`` at ``tokens`` (of :func:`path_tokens`) in nested dicts and lists."""
    for token in tokens[:-1]:
        data = data[token]
    data[tokens[-1]] = value


def sweep_configs(config):
    """The config of every value of ``config.sweep``, each validated.

    Returns
    -------
    list of studies.config.Config
        One per ``sweep.values``, in order, with ``sweep`` reset to its defaults.

    Raises
    ------
    ConfigError
        No ``sweep:`` section, a bad path, a value the swept key does not accept.
    """
    s = config.sweep
    if s.path is None and s.values is None:
        raise ConfigError(f"sweep: {config.source} has no sweep section; add e.g. sweep: "
                          "{path: vehicle.devices[0].inertance, values: [0, 1000, 2000]} "
                          "(docs/sweeps.md)")
    for key in ("path", "values"):
        if getattr(s, key) is None:
            raise ConfigError(f"sweep.{key}: required key is missing (docs/sweeps.md)")
    kind = resolve_path(config, s.path)
    tokens = path_tokens(s.path)
    base = config_to_dict(config)
    base.pop("sweep")
    configs = []
    for i, value in enumerate(s.values):
        if kind == "int" and not float(value).is_integer():
            raise ConfigError(f"sweep.values[{i}]: {s.path} is an integer, got {value!r}")
        data = json.loads(json.dumps(base))
        set_value(data, tokens, int(value) if kind == "int" else float(value))
        try:
            configs.append(parse_config(data, source=config.source))
        except ConfigError as e:
            raise ConfigError(f"sweep.values[{i}] = {value!r}: {e}") from None
    return configs
