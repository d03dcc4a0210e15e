"""Building blocks of the YAML validation: value converters, range checks, fields.

Shared by :mod:`studies.config` (the carbody) and :mod:`studies.config.vehicle` (the vehicle,
track and response); one walker in :mod:`studies.config` applies them.
"""

from __future__ import annotations

import difflib
import math
import numbers
import reprlib
from collections.abc import Callable, Mapping
from dataclasses import MISSING, dataclass, fields
from pathlib import Path
from typing import Any

from ..errors import ConfigError

__all__ = ["CONVERTERS", "Check", "ConfigError", "Field", "between", "config_path", "fail",
           "join_key", "nonnegative", "one_of", "positive", "rule"]


def config_path(config, name: str) -> Path:
    """A file named in a config: relative to the config file's folder (or the working one).

    ``config`` is a studies.config.Config (only its ``source`` is read).
    """
    if Path(name).is_absolute():
        return Path(name)
    base = Path(config.source).parent if Path(config.source).is_file() else Path.cwd()
    return base / name


# ---------------------------------------------------------------- messages and value converters
_repr = reprlib.Repr()
_repr.maxstring = _repr.maxother = 60


class _Whole(str):
    """A check message that is complete and must not get ``, got <value>`` appended."""


def fail(path: str, problem: str, value: Any = MISSING) -> ConfigError:
    """The one-line error ``<path>: <problem>, got <value>`` (no value: no ``got``)."""
    got = "" if value is MISSING or isinstance(problem, _Whole) else f", got {_repr.repr(value)}"
    return ConfigError(f"{path}: {problem}{got}")


def join_key(path: str, key: object) -> str:
    """The key path of ``key`` below ``path``: ``carbody.beam`` from ``carbody`` and ``beam``."""
    text = str(key)
    if not text.isprintable() or not text:  # a key with a newline or a control character
        text = repr(text)
    return f"{path}.{text}" if path else text


def _to_float(raw: Any, path: str) -> float:
    if isinstance(raw, bool) or not isinstance(raw, str | numbers.Real):
        raise fail(path, "must be a number", raw)
    try:
        value = float(raw)
    except ValueError:
        raise fail(path, "must be a number", raw) from None
    except OverflowError:  # an int beyond the float range
        value = math.inf
    if not math.isfinite(value):
        raise fail(path, "must be a finite number", raw)
    return value


def _to_int(raw: Any, path: str) -> int:
    if isinstance(raw, bool):
        raise fail(path, "must be an integer", raw)
    if isinstance(raw, numbers.Integral):
        return int(raw)
    value = _to_float(raw, path)
    if not value.is_integer():
        raise fail(path, "must be an integer", raw)
    return int(value)


def _to_str(raw: Any, path: str) -> str:
    if not isinstance(raw, str):
        raise fail(path, "must be a string", raw)
    return raw


def _to_triple(raw: Any, path: str) -> tuple[float, float, float]:
    if not isinstance(raw, list | tuple) or len(raw) != 3:
        raise fail(path, "must be a list of 3 numbers [Ixx, Iyy, Izz]", raw)
    values = tuple(_to_float(v, f"{path}[{i}]") for i, v in enumerate(raw))
    negative = [i for i, v in enumerate(values) if v < 0]
    if negative:
        raise fail(f"{path}[{negative[0]}]", "must be >= 0", raw[negative[0]])
    return values


def _to_floats(raw: Any, path: str) -> tuple[float, ...]:
    if not isinstance(raw, list | tuple) or not raw:
        raise fail(path, "must be a non-empty list of numbers", raw)
    return tuple(_to_float(v, f"{path}[{i}]") for i, v in enumerate(raw))


def _to_strs(raw: Any, path: str) -> tuple[str, ...]:
    if raw is None:
        return ()
    if not isinstance(raw, list | tuple):
        raise fail(path, "must be a list of strings", raw)
    return tuple(_to_str(v, f"{path}[{i}]") for i, v in enumerate(raw))


def _to_bool(raw: Any, path: str) -> bool:
    if not isinstance(raw, bool):
        raise fail(path, "must be true or false", raw)
    return raw


CONVERTERS: dict[str, Callable[[Any, str], Any]] = {
    "float": _to_float, "int": _to_int, "str": _to_str, "triple": _to_triple,
    "floats": _to_floats, "bool": _to_bool, "strs": _to_strs,
}


# ---------------------------------------------------------------- range checks
Check = Callable[[Any], str | None]


def rule(ok: Callable[[Any], bool], problem: str) -> Check:
    """A range check: None where ``ok(value)``, else the words of ``problem``."""
    return lambda v: None if ok(v) else problem


positive = rule(lambda v: v > 0, "must be > 0")
nonnegative = rule(lambda v: v >= 0, "must be >= 0")


def between(lo: int, hi: int) -> Check:
    """The check ``lo <= value <= hi``."""
    return rule(lambda v: lo <= v <= hi, f"must be between {lo} and {hi}")


def one_of(allowed: tuple[str, ...], planned: tuple[str, ...] = ()) -> Check:
    """The check ``value in allowed``; a ``planned`` value is named as not available yet."""
    listed = ", ".join(repr(a) for a in allowed)

    def check(v: str) -> str | None:
        if v in allowed:
            return None
        if v in planned:
            return _Whole(f"{v!r} is not available yet (planned); allowed: {listed}")
        return f"must be one of {listed}"

    return check



@dataclass(frozen=True)
class Field:
    """One YAML key: its kind (converter name, dataclass, or ``("list", dataclass)``) and check.

    The default is the dataclass field's default; a field without one is a required key.
    """

    name: str
    kind: Any
    check: Check | None = None
    optional: bool = False  # None is a valid value


# ---------------------------------------------------------------- the walker
def did_you_mean(word: object, choices: list[str]) -> str:
    """``"did you mean 'X'? "`` for the closest choice (case-insensitive), else ``""``."""
    lower = {c.lower(): c for c in choices}
    close = difflib.get_close_matches(str(word).lower(), list(lower), n=1)
    return f"did you mean {lower[close[0]]!r}? " if close else ""


def _unknown_key(path: str, key: object, allowed: list[str]) -> ConfigError:
    hint = did_you_mean(key, allowed)
    return ConfigError(f"{join_key(path, key)}: unknown key; {hint}allowed: {', '.join(allowed)}")


def _value(spec: Field, raw: Any, path: str, specs: dict) -> Any:
    if raw is None and spec.optional:
        return None
    kind = spec.kind
    if isinstance(kind, tuple):  # ("list", dataclass); a null list is an empty list
        if raw is None:
            return ()
        if not isinstance(raw, list | tuple):
            raise fail(path, "must be a list", raw)
        return tuple(build_dataclass(kind[1], item, f"{path}[{i}]", specs)
                     for i, item in enumerate(raw))
    if isinstance(kind, type):
        if hasattr(kind, "from_number") and not isinstance(raw, Mapping | type(None)):
            return kind.from_number(CONVERTERS["float"](raw, path), path)
        return build_dataclass(kind, raw, path, specs)
    value = CONVERTERS[kind](raw, path)
    problem = spec.check(value) if spec.check else None
    if problem:
        raise fail(path, problem, raw)
    return value


def build_dataclass(cls: type, raw: Any, path: str, specs: dict) -> Any:
    """Check the mapping ``raw`` against ``specs[cls]`` and return a ``cls`` instance.

    Parameters
    ----------
    cls : type
        A frozen dataclass with an entry in ``specs``.
    raw : mapping or None
        The YAML value; None (every line commented out) means all defaults.
    path : str
        The key path of ``raw``, for messages (``""`` at the top).
    specs : dict of type to tuple of Field
        Every dataclass of the configuration and its keys.

    Raises
    ------
    ConfigError
        On the first unknown key, missing required key or invalid value.
    """
    if raw is None:  # ``beam:`` with every line commented out means "all defaults"
        raw = {}
    if not isinstance(raw, Mapping):
        raise fail(path, "must be a mapping", raw)
    allowed = [s.name for s in specs[cls]]
    for key in raw:
        if key not in allowed:
            raise _unknown_key(path, key, allowed)
    defaults = {f.name: f for f in fields(cls)}
    values = {}
    for spec in specs[cls]:
        key_path = join_key(path, spec.name)
        if spec.name in raw:
            values[spec.name] = _value(spec, raw[spec.name], key_path, specs)
        elif defaults[spec.name].default is MISSING:
            raise fail(key_path, "required key is missing", dict(raw))
    return cls(**values)
