"""The reduced-carbody exchange file: an ``.npz`` of arrays and a YAML manifest beside it.

Format (docs/formats.md), schema ``carbody.reduced/1``:

- ``NAME.npz``: ``frequency_hz`` (n,), ``damping_ratio`` (n,), ``modal_mass`` (n,) kg,
  ``point_shapes`` (n_points, 6, n) with components ux, uy, uz (m) and rx, ry, rz (rad) per
  unit modal coordinate, ``mass`` () kg, ``centre_of_mass`` (3,) m, ``inertia`` (3, 3) kg m^2
  about the centre of mass; optionally ``nodes`` (n_nodes, 3) m, ``node_shapes``
  (n_nodes, 6, n), ``triangles`` (n_t, 3) and ``lines`` (n_l, 2) node indices for the viewer.
- ``NAME.yaml``: ``schema``, ``units``, ``normalisation``, ``n_modes``, ``labels`` (one per
  mode), ``points`` (name and position of each, in the order of ``point_shapes``), ``source``
  (model description and the sha256 of its configuration), ``arrays`` (the ``.npz`` file name
  and its sha256).

Both are written atomically (temporary file, then rename), the arrays first, so a manifest
exists only beside a complete ``.npz``; the reader checks the schema, the units, the shapes
and the hash, and names what is wrong.
"""

import dataclasses
import hashlib
import io
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

__all__ = [
    "SCHEMA",
    "ReducedBody",
    "ReducedFileError",
    "read_reduced",
    "write_bytes_atomic",
    "write_reduced",
]

SCHEMA = "carbody.reduced/1"
UNITS = {"frequency": "Hz", "length": "m", "mass": "kg", "rotation": "rad",
         "inertia": "kg m^2"}
REQUIRED = ("frequency_hz", "damping_ratio", "modal_mass", "point_shapes", "mass",
            "centre_of_mass", "inertia")
OPTIONAL = ("nodes", "node_shapes", "triangles", "lines")


class ReducedFileError(ValueError):
    """A reduced-body file that is missing, truncated, foreign or inconsistent."""


@dataclass(frozen=True)
class ReducedBody:
    """A carbody reduced to its modes at named attachment points (see the module docstring)."""

    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    modal_mass: np.ndarray
    point_names: tuple
    point_positions: np.ndarray
    point_shapes: np.ndarray
    mass: float
    centre_of_mass: np.ndarray
    inertia: np.ndarray
    normalisation: str = "unit modal mass"
    source: dict = None
    nodes: np.ndarray = None
    node_shapes: np.ndarray = None
    labels: tuple = ()
    triangles: np.ndarray = None
    lines: np.ndarray = None

    @property
    def n_modes(self):
        """Number of modes in the file."""
        return len(self.frequency_hz)

    def subset(self, modes):
        """The body with only the modes ``modes`` (indices), without the nodal shapes."""
        modes = np.asarray(modes, int)
        return dataclasses.replace(
            self, frequency_hz=self.frequency_hz[modes], damping_ratio=self.damping_ratio[modes],
            modal_mass=self.modal_mass[modes], point_shapes=self.point_shapes[:, :, modes],
            labels=tuple(self.labels[i] for i in modes) if self.labels else (),
            node_shapes=None)

    def point_index(self, name):
        """Position of the named point in ``point_shapes``."""
        try:
            return self.point_names.index(name)
        except ValueError:
            raise KeyError(f"no attachment point {name!r} in the reduced body; it has "
                           f"{', '.join(self.point_names)}") from None


def write_bytes_atomic(path, data):
    """Write ``data`` to ``path`` so that readers see the old file or the whole new one."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; a result file is for sharing
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_reduced(path, body):
    """Write ``NAME.npz`` and ``NAME.yaml`` for ``path`` (either suffix, or none).

    Returns
    -------
    (Path, Path)
        The arrays file and the manifest.
    """
    base = Path(path).with_suffix("")
    arrays = {k: np.asarray(getattr(body, k)) for k in REQUIRED}
    for key in OPTIONAL:
        if getattr(body, key) is not None:
            arrays[key] = np.asarray(getattr(body, key))
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    data = buffer.getvalue()
    npz, manifest = base.with_suffix(".npz"), base.with_suffix(".yaml")
    write_bytes_atomic(npz, data)
    text = yaml.safe_dump({
        "schema": SCHEMA,
        "units": UNITS,
        "normalisation": body.normalisation,
        "n_modes": int(len(body.frequency_hz)),
        "labels": [str(label) for label in body.labels],
        "points": [{"name": n, "position": [float(v) for v in p]}
                   for n, p in zip(body.point_names, body.point_positions, strict=True)],
        "source": body.source or {},
        "arrays": {"file": npz.name, "sha256": hashlib.sha256(data).hexdigest()},
    }, sort_keys=False)
    write_bytes_atomic(manifest, text.encode())
    return npz, manifest


def read_reduced(path):
    """Read and check a reduced-body file pair.

    Raises
    ------
    ReducedFileError
        Missing files, a foreign or truncated file, a hash or shape mismatch.
    """
    manifest_path = Path(path).with_suffix(".yaml")
    try:
        manifest = yaml.safe_load(manifest_path.read_text())
    except FileNotFoundError:
        raise ReducedFileError(
            f"no manifest {manifest_path.name} beside {Path(path).name}") from None
    except yaml.YAMLError as e:
        raise ReducedFileError(
            f"{manifest_path}: not a YAML manifest ({e.__class__.__name__})") from None
    if not isinstance(manifest, dict) or manifest.get("schema") != SCHEMA:
        got = manifest.get("schema") if isinstance(manifest, dict) else type(manifest).__name__
        raise ReducedFileError(f"{manifest_path}: schema must be {SCHEMA!r}, got {got!r}")
    if manifest.get("units") != UNITS:
        raise ReducedFileError(
            f"{manifest_path}: units must be {UNITS}, got {manifest.get('units')}")
    absent = [k for k in ("normalisation", "n_modes", "points", "arrays") if k not in manifest]
    if absent or not isinstance(manifest["arrays"], dict) or "sha256" not in manifest["arrays"]:
        raise ReducedFileError(
            f"{manifest_path}: incomplete manifest, missing {absent or 'sha256'}")
    npz = manifest_path.parent / manifest["arrays"]["file"]
    try:
        data = npz.read_bytes()
    except FileNotFoundError:
        raise ReducedFileError(
            f"the arrays file {npz.name} named by the manifest is missing") from None
    if hashlib.sha256(data).hexdigest() != manifest["arrays"]["sha256"]:
        raise ReducedFileError(f"{npz.name}: its sha256 does not match the manifest's "
                               "(truncated, or from another reduction)")
    with np.load(io.BytesIO(data)) as f:
        arrays = {k: f[k] for k in f.files}
    missing = [k for k in REQUIRED if k not in arrays]
    if missing:
        raise ReducedFileError(f"{npz.name}: missing arrays {missing}")
    n = manifest["n_modes"]
    points = manifest["points"]
    expected = {"frequency_hz": (n,), "damping_ratio": (n,), "modal_mass": (n,),
                "point_shapes": (len(points), 6, n), "mass": (), "centre_of_mass": (3,),
                "inertia": (3, 3)}
    if "node_shapes" in arrays:
        expected["node_shapes"] = (len(arrays.get("nodes", ())), 6, n)
    labels = tuple(manifest.get("labels") or ())
    if labels and len(labels) != n:
        raise ReducedFileError(f"{manifest_path}: {len(labels)} labels for {n} modes")
    for k, shape in expected.items():
        if arrays[k].shape != shape:
            raise ReducedFileError(f"{npz.name}: {k} has shape {arrays[k].shape}, expected {shape}")
    return ReducedBody(
        frequency_hz=arrays["frequency_hz"], damping_ratio=arrays["damping_ratio"],
        modal_mass=arrays["modal_mass"], point_names=tuple(p["name"] for p in points),
        point_positions=np.array([p["position"] for p in points], float),
        point_shapes=arrays["point_shapes"], mass=float(arrays["mass"]),
        centre_of_mass=arrays["centre_of_mass"], inertia=arrays["inertia"],
        normalisation=manifest["normalisation"], source=manifest.get("source"),
        nodes=arrays.get("nodes"), node_shapes=arrays.get("node_shapes"), labels=labels,
        triangles=arrays.get("triangles"), lines=arrays.get("lines"),
    )
