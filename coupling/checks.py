"""Errors and input checks shared by coupling's modules (the bottom of their imports).

:class:`ControlError` is raised by every control design that is impossible or numerically
meaningless; :func:`check_shape` and :func:`check_plant` validate the arrays they are given;
:func:`positive_value` a length, speed or spacing, :func:`check_choice` a named option
(both ValueError).
"""

import numpy as np

__all__ = ["ControlError", "check_choice", "check_plant", "check_shape", "positive_value"]


class ControlError(ValueError):
    """A control design is impossible or numerically meaningless; the message says why."""


def check_shape(M, shape, name):
    """Return ``M`` as a float array after checking its shape (``None`` matches any size).

    Raises ``ControlError("B: expected shape (8, 1), got (8, 2)")``; non-finite entries are
    errors too.
    """
    M = np.asarray(M, dtype=float)
    if M.ndim != len(shape) or any(s not in (None, t) for s, t in zip(shape, M.shape, strict=True)):
        want = tuple("any" if s is None else s for s in shape)
        raise ControlError(f"{name}: expected shape {want}, got {M.shape}".replace("'", ""))
    if not np.all(np.isfinite(M)):
        raise ControlError(f"{name}: contains inf or nan")
    return M


def check_plant(A, B):
    """``(A, B)`` as float arrays: A square (n, n), B (n, m); ControlError otherwise."""
    A = check_shape(A, (None, None), "A")
    n = A.shape[0]
    return check_shape(A, (n, n), "A"), check_shape(B, (n, None), "B")


def positive_value(name, value):
    """``value`` as a float; ValueError naming it unless it is finite and > 0."""
    value = float(value)
    if not (np.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be positive and finite, got {value!r}")
    return value


def check_choice(value, allowed, name):
    """``value`` if it is one of ``allowed``; ValueError naming ``name`` and the choices."""
    if value not in allowed:
        raise ValueError(f"{name}: unknown value {value!r}; allowed: {tuple(allowed)}")
    return value
