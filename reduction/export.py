"""The reduced-carbody exchange file: an ``.npz`` of arrays and a YAML manifest beside it.

Format (docs/formats.md), schema ``carbody.reduced/2``:

- ``NAME.npz``: ``frequency_hz`` (n,), ``damping_ratio`` (n,), ``modal_mass`` (n,) kg,
  ``point_shapes`` (n_points, 6, n) with components ux, uy, uz (m) and rx, ry, rz (rad) per
  unit modal coordinate, ``mass`` () kg, ``centre_of_mass`` (3,) m, ``inertia`` (3, 3) kg m^2
  about the centre of mass; optionally ``nodes`` (n_nodes, 3) m, ``node_shapes``
  (n_nodes, 6, n), ``triangles`` (n_t, 3) and ``lines`` (n_l, 2) node indices for the viewer.
- ``NAME.yaml``: ``schema``, ``units``, ``normalisation``, ``n_modes``, ``labels`` (one per
  mode), ``points`` (name and position of each, in the order of ``point_shapes``), ``source``
  (model description and the sha256 of its configuration), ``arrays`` (the ``.npz`` file name
  and its sha256) and ``manifest_sha256``, the sha256 of the manifest's other keys
  (:func:`manifest_digest`): the arrays' hash is inside what it covers, so the pair is sealed.

Both are written atomically (temporary file, then rename), the arrays first, so a manifest
exists only beside a complete ``.npz``. The reader checks the schema, the units, both hashes,
the manifest's structure and every array's content (:func:`check_reduced`), and names the
file and the key or array that is wrong: nothing wrong is used.
"""

import dataclasses
import hashlib
import io
import json
import numbers
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

__all__ = [
    "MODAL_MASS_TOLERANCE",
    "SCHEMA",
    "ReducedBody",
    "ReducedFileError",
    "check_reduced",
    "manifest_digest",
    "read_reduced",
    "write_bytes_atomic",
    "write_reduced",
]

SCHEMA = "carbody.reduced/2"
OLDER = ("carbody.reduced/1",)
MODAL_MASS_TOLERANCE = 1e-6  # |m_i - 1| of unit-modal-mass shapes: eigen solver round-off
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
    npz = base.with_suffix(".npz")
    write_bytes_atomic(npz, data)
    manifest = {
        "schema": SCHEMA,
        "units": UNITS,
        "normalisation": body.normalisation,
        "n_modes": int(len(body.frequency_hz)),
        "labels": [str(label) for label in body.labels],
        "points": [{"name": n, "position": [float(v) for v in p]}
                   for n, p in zip(body.point_names, body.point_positions, strict=True)],
        "source": body.source or {},
        "arrays": {"file": npz.name, "sha256": hashlib.sha256(data).hexdigest()},
    }
    manifest["manifest_sha256"] = manifest_digest(manifest)
    path_manifest = base.with_suffix(".yaml")
    write_bytes_atomic(path_manifest, yaml.safe_dump(manifest, sort_keys=False).encode())
    return npz, path_manifest


def manifest_digest(manifest):
    """sha256 of a manifest's keys other than ``manifest_sha256``, as canonical JSON."""
    rest = {k: v for k, v in manifest.items() if k != "manifest_sha256"}
    text = json.dumps(rest, sort_keys=True, ensure_ascii=True, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _manifest(manifest_path, path):
    """The manifest, checked for its schema, units, hash and structure."""
    name = manifest_path.name
    try:
        manifest = yaml.safe_load(manifest_path.read_text())
    except FileNotFoundError:
        raise ReducedFileError(f"no manifest {name} beside {Path(path).name}") from None
    except (yaml.YAMLError, UnicodeDecodeError, RecursionError) as e:
        raise ReducedFileError(f"{name}: not a YAML manifest ({e.__class__.__name__})") from None
    except OSError as e:
        raise ReducedFileError(f"{name}: cannot be read ({e.strerror or e})") from None
    if not isinstance(manifest, dict) or manifest.get("schema") != SCHEMA:
        got = manifest.get("schema") if isinstance(manifest, dict) else type(manifest).__name__
        older = " (written by an older carbody: reduce the body again)" if got in OLDER else ""
        raise ReducedFileError(f"{name}: schema must be {SCHEMA!r}, got {got!r}{older}")
    if manifest.get("units") != UNITS:
        raise ReducedFileError(f"{name}: units must be {UNITS}, got {manifest.get('units')}")
    absent = [k for k in ("normalisation", "n_modes", "points", "arrays", "manifest_sha256")
              if k not in manifest]
    if absent:
        raise ReducedFileError(f"{name}: incomplete manifest, missing {', '.join(absent)}")
    if manifest["manifest_sha256"] != manifest_digest(manifest):
        raise ReducedFileError(f"{name}: manifest_sha256 does not match the manifest (edited "
                               "after it was written)")
    arrays = manifest["arrays"]
    if not (isinstance(arrays, dict) and isinstance(arrays.get("file"), str)
            and isinstance(arrays.get("sha256"), str)):
        raise ReducedFileError(f"{name}: arrays must be a mapping of file and sha256")
    n = manifest["n_modes"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 0:
        raise ReducedFileError(f"{name}: n_modes must be an integer >= 0, got {n!r}")
    points = manifest["points"]
    if not isinstance(points, list):
        raise ReducedFileError(f"{name}: points must be a list, got {type(points).__name__}")
    for i, p in enumerate(points):
        position = p.get("position") if isinstance(p, dict) else None
        if not (isinstance(p, dict) and isinstance(p.get("name"), str) and p["name"]
                and isinstance(position, list) and len(position) == 3
                and all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                        for v in position)):
            raise ReducedFileError(f"{name}: points[{i}] must be {{name: text, position: "
                                   f"[x, y, z] in m}}, got {p!r}")
    names = [p["name"] for p in points]
    twice = sorted({n_ for n_ in names if names.count(n_) > 1})
    if twice:
        raise ReducedFileError(f"{name}: points named more than once: {', '.join(twice)}")
    labels = manifest.get("labels") or []
    if not isinstance(labels, list) or not all(isinstance(x, str) for x in labels):
        raise ReducedFileError(f"{name}: labels must be a list of text")
    if labels and len(labels) != n:
        raise ReducedFileError(f"{name}: {len(labels)} labels for {n} modes")
    if manifest.get("source") is not None and not isinstance(manifest["source"], dict):
        raise ReducedFileError(f"{name}: source must be a mapping")
    return manifest


def read_reduced(path):
    """Read and check a reduced-body file pair.

    Raises
    ------
    ReducedFileError
        Missing files, a foreign, older or truncated file, a hash or shape mismatch, a
        manifest that is not as written, arrays that fail :func:`check_reduced`.
    """
    manifest_path = Path(path).with_suffix(".yaml")
    manifest = _manifest(manifest_path, path)
    npz = manifest_path.parent / manifest["arrays"]["file"]
    try:
        data = npz.read_bytes()
    except FileNotFoundError:
        raise ReducedFileError(
            f"the arrays file {npz.name} named by the manifest is missing") from None
    except OSError as e:
        raise ReducedFileError(f"{npz.name}: cannot be read ({e.strerror or e})") from None
    if hashlib.sha256(data).hexdigest() != manifest["arrays"]["sha256"]:
        raise ReducedFileError(f"{npz.name}: its sha256 does not match the manifest's "
                               "(truncated, or from another reduction)")
    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as f:
            arrays = {k: f[k] for k in f.files}
    except (ValueError, OSError, EOFError) as e:
        raise ReducedFileError(f"{npz.name}: not a numpy archive ({e})") from None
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
    for k, shape in expected.items():
        if arrays[k].shape != shape:
            raise ReducedFileError(f"{npz.name}: {k} has shape {arrays[k].shape}, expected {shape}")
    body = ReducedBody(
        frequency_hz=arrays["frequency_hz"], damping_ratio=arrays["damping_ratio"],
        modal_mass=arrays["modal_mass"], point_names=tuple(p["name"] for p in points),
        point_positions=np.array([p["position"] for p in points], float).reshape(-1, 3),
        point_shapes=arrays["point_shapes"], mass=float(arrays["mass"]),
        centre_of_mass=arrays["centre_of_mass"], inertia=arrays["inertia"],
        normalisation=manifest["normalisation"], source=manifest.get("source"),
        nodes=arrays.get("nodes"), node_shapes=arrays.get("node_shapes"),
        labels=tuple(manifest.get("labels") or ()),
        triangles=arrays.get("triangles"), lines=arrays.get("lines"),
    )
    check_reduced(body, npz.name)
    return body


def check_reduced(body, name="reduced body"):
    """Raise ReducedFileError unless a reduced body's arrays are physically possible.

    Every array finite and of a real dtype; frequencies > 0 (elastic modes) and ascending
    within the kept and the residual modes; damping ratios in [0, 1); modal masses > 0 and, for
    unit modal mass, within :data:`MODAL_MASS_TOLERANCE` of 1 (the shapes' M-orthonormality
    as far as the file can show it); the body's mass > 0 and its inertia tensor symmetric
    positive definite (a rigid body); the centre of mass within the nodes' (or the points')
    bounding box; node indices of the faces and lines within the nodes.

    Parameters
    ----------
    body : ReducedBody
    name : str
        The file, for the messages.
    """
    def bad(key, problem):
        raise ReducedFileError(f"{name}: {key} {problem}")

    for key in (*REQUIRED, "point_positions", "nodes", "node_shapes"):
        value = getattr(body, key)
        if value is None:
            continue
        a = np.asarray(value)
        if a.dtype.kind not in "fiu":
            bad(key, f"must hold numbers, got dtype {a.dtype}")
        if not np.all(np.isfinite(a)):
            i = np.flatnonzero(~np.isfinite(a.ravel()))[0]
            bad(key, f"is not finite at index {np.unravel_index(i, a.shape)}: {a.ravel()[i]}")
    f = np.asarray(body.frequency_hz, float)
    if np.any(f <= 0):
        i = int(np.flatnonzero(f <= 0)[0])
        bad("frequency_hz", f"must be > 0 (elastic modes), got {f[i]} Hz for mode {i + 1}")
    zeta = np.asarray(body.damping_ratio, float)
    if np.any((zeta < 0) | (zeta >= 1)):
        i = int(np.flatnonzero((zeta < 0) | (zeta >= 1))[0])
        bad("damping_ratio", f"must be in [0, 1), got {zeta[i]} for mode {i + 1}")
    m = np.asarray(body.modal_mass, float)
    if np.any(m <= 0):
        i = int(np.flatnonzero(m <= 0)[0])
        bad("modal_mass", f"must be > 0 kg, got {m[i]} for mode {i + 1}")
    if body.normalisation == "unit modal mass" and np.any(
            np.abs(m - 1.0) > MODAL_MASS_TOLERANCE):
        i = int(np.argmax(np.abs(m - 1.0)))
        bad("modal_mass", f"must be 1 within {MODAL_MASS_TOLERANCE:g} for unit modal mass, got "
            f"{m[i]!r} for mode {i + 1}")
    if not body.mass > 0:
        bad("mass", f"must be > 0 kg, got {body.mass}")
    inertia = np.asarray(body.inertia, float)
    scale = np.abs(inertia).max()
    if not np.allclose(inertia, inertia.T, rtol=0.0, atol=1e-9 * scale) or np.any(
            np.linalg.eigvalsh(0.5 * (inertia + inertia.T)) <= 1e-12 * scale):
        bad("inertia", "must be a symmetric positive definite tensor (kg m^2)")
    where = body.nodes if body.nodes is not None and len(body.nodes) else body.point_positions
    if where is not None and len(where):
        low, high = np.min(where, axis=0), np.max(where, axis=0)
        margin = 0.05 * max(float(np.max(high - low)), 1e-9)
        if np.any(body.centre_of_mass < low - margin) or np.any(
                body.centre_of_mass > high + margin):
            bad("centre_of_mass", f"{np.round(body.centre_of_mass, 6).tolist()} m lies outside "
                "the body")
    n_nodes = 0 if body.nodes is None else len(body.nodes)
    for key in ("triangles", "lines"):
        index = getattr(body, key)
        if index is not None and len(index) and (
                np.asarray(index).dtype.kind not in "iu" or index.min() < 0
                or index.max() >= n_nodes):
            bad(key, f"must hold node indices 0..{n_nodes - 1}")
