"""Atomic writing of result files: a temporary file in the same folder, then a rename."""

import json

import numpy as np

from reduction.export import write_bytes_atomic

__all__ = ["write_text_atomic", "write_json_atomic"]


def write_text_atomic(path, text):
    """Write ``text`` (UTF-8) to ``path`` so that readers see the old file or the whole new one.

    Parameters
    ----------
    path : str or Path
    text : str
    """
    write_bytes_atomic(path, text.encode("utf-8"))


def _numpy_to_python(value):
    """JSON for numpy values: arrays as lists, scalars as numbers."""
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def write_json_atomic(path, data):
    """Write ``data`` as indented JSON (numpy values as numbers and lists), atomically."""
    write_text_atomic(path, json.dumps(data, indent=2, default=_numpy_to_python) + "\n")
