"""Building blocks of the YAML validation: value converters, range checks, fields.

Shared by :mod:`studies.config` (the carbody) and :mod:`studies.vehicle_config` (the vehicle,
track and response); one walker in :mod:`studies.config` applies them.
"""

from __future__ import annotations

import math
import numbers
import reprlib
from collections.abc import Callable
from dataclasses import MISSING, dataclass
from pathlib import Path
from typing import Any

from .errors import ConfigError

__all__ = ["ConfigError", "config_path"]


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


def _fail(path: str, problem: str, value: Any = MISSING) -> ConfigError:
    got = "" if value is MISSING or isinstance(problem, _Whole) else f", got {_repr.repr(value)}"
    return ConfigError(f"{path}: {problem}{got}")


def _join(path: str, key: object) -> str:
    return f"{path}.{key}" if path else str(key)


def _to_float(raw: Any, path: str) -> float:
    if isinstance(raw, bool) or not isinstance(raw, str | numbers.Real):
        raise _fail(path, "must be a number", raw)
    try:
        value = float(raw)
    except ValueError:
        raise _fail(path, "must be a number", raw) from None
    except OverflowError:  # an int beyond the float range
        value = math.inf
    if not math.isfinite(value):
        raise _fail(path, "must be a finite number", raw)
    return value


def _to_int(raw: Any, path: str) -> int:
    if isinstance(raw, bool):
        raise _fail(path, "must be an integer", raw)
    if isinstance(raw, numbers.Integral):
        return int(raw)
    value = _to_float(raw, path)
    if not value.is_integer():
        raise _fail(path, "must be an integer", raw)
    return int(value)


def _to_str(raw: Any, path: str) -> str:
    if not isinstance(raw, str):
        raise _fail(path, "must be a string", raw)
    return raw


def _to_triple(raw: Any, path: str) -> tuple[float, float, float]:
    if not isinstance(raw, list | tuple) or len(raw) != 3:
        raise _fail(path, "must be a list of 3 numbers [Ixx, Iyy, Izz]", raw)
    values = tuple(_to_float(v, f"{path}[{i}]") for i, v in enumerate(raw))
    negative = [i for i, v in enumerate(values) if v < 0]
    if negative:
        raise _fail(f"{path}[{negative[0]}]", "must be >= 0", raw[negative[0]])
    return values


def _to_floats(raw: Any, path: str) -> tuple[float, ...]:
    if not isinstance(raw, list | tuple) or not raw:
        raise _fail(path, "must be a non-empty list of numbers", raw)
    return tuple(_to_float(v, f"{path}[{i}]") for i, v in enumerate(raw))


def _to_strs(raw: Any, path: str) -> tuple[str, ...]:
    if raw is None:
        return ()
    if not isinstance(raw, list | tuple):
        raise _fail(path, "must be a list of strings", raw)
    return tuple(_to_str(v, f"{path}[{i}]") for i, v in enumerate(raw))


def _to_bool(raw: Any, path: str) -> bool:
    if not isinstance(raw, bool):
        raise _fail(path, "must be true or false", raw)
    return raw


_CONVERTERS: dict[str, Callable[[Any, str], Any]] = {
    "float": _to_float, "int": _to_int, "str": _to_str, "triple": _to_triple,
    "floats": _to_floats, "bool": _to_bool, "strs": _to_strs,
}


# ---------------------------------------------------------------- range checks
Check = Callable[[Any], str | None]


def _rule(ok: Callable[[Any], bool], problem: str) -> Check:
    return lambda v: None if ok(v) else problem


_positive = _rule(lambda v: v > 0, "must be > 0")
_nonnegative = _rule(lambda v: v >= 0, "must be >= 0")


def _between(lo: int, hi: int) -> Check:
    return _rule(lambda v: lo <= v <= hi, f"must be between {lo} and {hi}")


def _one_of(allowed: tuple[str, ...], planned: tuple[str, ...] = ()) -> Check:
    listed = ", ".join(repr(a) for a in allowed)

    def check(v: str) -> str | None:
        if v in allowed:
            return None
        if v in planned:
            return _Whole(f"{v!r} is not available yet (planned); allowed: {listed}")
        return f"must be one of {listed}"

    return check



@dataclass(frozen=True)
class _Field:
    """One YAML key: its kind (converter name, dataclass, or ``("list", dataclass)``) and check.

    The default is the dataclass field's default; a field without one is a required key.
    """

    name: str
    kind: Any
    check: Check | None = None
    optional: bool = False  # None is a valid value
