"""A content-addressed cache of the FE solves: modal analyses and reduced bodies.

An entry is named by the sha256 of exactly the inputs of its solve, so an edit that cannot
change it (a vehicle parameter, a seat position, the track) finds the old entry:

- ``CACHE/modes/KEY.npz``: the free-free modes (omega, shapes, rigid-body shapes, labels,
  energy shares, solver) of :func:`studies.models.modes.modal_analysis`. KEY hashes what
  :func:`studies.models.carbody.build_model` reads (``carbody.length``, ``model``, ``point_masses``
  and the section of that model kind; the file's bytes for ``model: mesh`` or ``deck`` and of
  ``carbody.modes_file``), the number of modes solved, the cache schema, the package version
  and the source of the FE code.
- ``CACHE/reduced/KEY.npz`` and ``.yaml``: the reduced body (reduction.export's exchange file),
  KEY hashing the modal KEY, ``carbody.reduction`` (without ``file``), the attachment points
  and the resolved damping.

Every entry carries the sha256 of its content: a modes entry in its ``content_sha256`` array
(of every other array: name, dtype, shape and bytes), a reduced body in its manifest's
``manifest_sha256``, which covers the hash of ``KEY.npz`` (reduction.export; the reader also
checks every array's content). An edited entry (a number changed, a NaN put in, a seat moved) or one
written by an older carbody, without the hash, is therefore recomputed, like one that cannot
be read (truncated, corrupt, foreign, another DOF count): each is logged in one line and
overwritten; none stops a study.

Entries are written atomically (reduction.export.write_bytes_atomic): a reader sees a whole
entry or none. The temporary files that killed writes left are deleted by the next use of
their folder an hour later (a younger one may be another process's write in progress). A cache
that cannot be written (full disk, no permission, a file in its place) is a one-line
UserError naming the entry.
"""

import dataclasses
import hashlib
import io
import json
import logging
import time
from pathlib import Path

import numpy as np

from fem.eigen import Modes
from reduction.export import read_reduced, write_bytes_atomic, write_reduced

from .. import __version__
from ..config import config_to_dict
from ..config.schema import config_path
from ..files import make_folder, remove_leftovers, writing
from .carbody import build_model
from .modes import ModalAnalysis, modal_analysis
from .reduced_body import (
    attachment_points,
    fe_reduced_body,
    reduce_config,
    residual_count,
    solve_config,
    warn_residual_in_band,
)

__all__ = ["SCHEMA", "body_digest", "cached_modal_analysis", "cached_reduced_body",
           "modes_key", "reduced_key", "solve_count"]

SCHEMA = "carbody.cache/1"
LEFTOVER_AGE_S = 3600.0  # a temporary file this old is no write in progress
log = logging.getLogger(__name__)
_FE_SOURCES = ("fem/*.py", "studies/models/carbody.py", "studies/models/shell.py",
               "studies/models/modes.py", "studies/config/mesh_file.py")
_code = {}


def _code_digest():
    """sha256 of the FE code (fem/ and the model builders): an edit of it empties the cache."""
    if "fe" not in _code:
        root = Path(__file__).resolve().parents[2]
        digest = hashlib.sha256()
        for path in sorted(p for pattern in _FE_SOURCES for p in root.glob(pattern)):
            digest.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes())
        _code["fe"] = digest.hexdigest()
    return _code["fe"]


def _sha256(payload):
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def modes_key(config, n_modes):
    """The cache key of the free-free modes of ``config``'s carbody, ``n_modes`` elastic modes."""
    body = config_to_dict(config)["carbody"]
    kind = body["model"]
    inputs = {k: body[k] for k in ("length", "model", "point_masses", kind)}
    files = {"mesh_sha256": body[kind]["file"] if kind in ("mesh", "deck") else "",
             "modes_file_sha256": body["modes_file"]}
    if kind == "deck":
        files["deck_sha256"] = files.pop("mesh_sha256")
    for name, file in files.items():
        if file:
            try:
                inputs[name] = hashlib.sha256(config_path(config, file).read_bytes()).hexdigest()
            except OSError:
                pass  # build_model or modal_analysis reports the missing file, naming the key
    return _sha256({"schema": SCHEMA, "version": __version__, "code": _code_digest(),
                    "carbody": inputs, "n_modes": int(n_modes)})


def reduced_key(config):
    """The cache key of the reduced body of ``config`` (``vehicle.carbody.modes: fe``)."""
    reduction = config_to_dict(config)["carbody"]["reduction"]
    reduction.pop("file", None)
    damping = reduction["damping"]
    if damping["ratio"] is None:
        damping["ratio"] = config.vehicle.carbody.damping_ratio
    points = [[p.name, [float(v) for v in p.position], float(p.radius), list(p.nodes), p.member]
              for p in attachment_points(config)]
    return _sha256({"schema": SCHEMA, "version": __version__,
                    "modes": modes_key(config, solve_config(config).analysis.n_modes),
                    "reduction": reduction, "points": points})


# ---------------------------------------------------------------- modal analyses
_solves = {"modal_analysis": 0}


def solve_count():
    """How many FE modal analyses this process has solved through the cache (misses)."""
    return _solves["modal_analysis"]


def _arrays_sha256(arrays):
    """sha256 of named arrays: each name, dtype, shape and C-order bytes, in name order."""
    digest = hashlib.sha256()
    for name in sorted(arrays):
        value = np.asarray(arrays[name])
        digest.update(json.dumps([name, value.dtype.str, list(value.shape)]).encode())
        digest.update(value.tobytes(order="C"))
    return digest.hexdigest()


def _entries(cache_dir, kind):
    """The folder of the ``kind`` entries, rid of the leftovers of writes killed long ago."""
    folder = Path(cache_dir) / kind
    remove_leftovers(folder, older_than_s=LEFTOVER_AGE_S)
    return folder


def _write_entry(path, data):
    """Write the cache file ``path`` atomically; an OSError is a one-line UserError."""
    make_folder(path.parent, f"cannot create the cache folder {path.parent}")
    with writing("the cache entry", path):
        write_bytes_atomic(path, data)


def _write_modes(path, key, analysis):
    modes = analysis.modes
    arrays = {
        "schema": np.array(SCHEMA), "key": np.array(key),
        "n_dof": np.array(analysis.model.K.shape[0]), "omega": modes.omega,
        "shapes": modes.shapes, "rigid_body_shapes": modes.rigid_body_shapes,
        "labels": np.array(modes.labels, dtype=str), "solver": np.array(modes.solver),
        "rigid_body_residual": np.array(modes.rigid_body_residual),
        "share_kinds": np.array(list(analysis.energy_shares), dtype=str),
        "shares": np.array(list(analysis.energy_shares.values()), float).reshape(
            len(analysis.energy_shares), len(modes.omega)),
        "eigen_seconds": np.array(analysis.seconds["eigen"]),
    }
    arrays["content_sha256"] = np.array(_arrays_sha256(arrays))
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    _write_entry(path, buffer.getvalue())


def _content_problem(recorded, actual):
    """Why an entry's content hash does not hold, or None if it does."""
    if recorded is None:
        return "has no content hash (written by an older carbody)"
    if recorded != actual:
        return "does not match its sha256 (edited or damaged)"
    return None


def _read_modes(path, key):
    """The arrays of a cache entry, or None if it is absent or unusable (logged)."""
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as f:
            entry = {k: f[k] for k in f.files}
        recorded = entry.pop("content_sha256", None)
        n_dof, n = int(entry["n_dof"]), len(entry["omega"])
        ok = (str(entry["schema"]) == SCHEMA and str(entry["key"]) == key
              and entry["shapes"].shape == (n_dof, n)
              and entry["rigid_body_shapes"].shape[0] == n_dof
              and len(entry["labels"]) in (0, n) and entry["shares"].shape[1:] == (n,)
              and len(entry["share_kinds"]) == len(entry["shares"]))
        problem = ("does not match its name or shapes" if not ok else _content_problem(
            None if recorded is None else str(recorded), _arrays_sha256(entry)))
    except Exception as e:  # noqa: BLE001 - any unreadable entry is recomputed
        log.warning("cache entry %s is unreadable (%s: %s); recomputing", path,
                    type(e).__name__, e)
        return None
    if problem is not None:
        log.warning("cache entry %s %s; recomputing", path, problem)
        return None
    return entry


def cached_modal_analysis(config, cache_dir, n_modes=None):
    """:func:`studies.models.modes.modal_analysis` of ``config``, from the cache when possible.

    Parameters
    ----------
    config : studies.config.Config
    cache_dir : str or Path
        The cache folder (created if needed), e.g. ``sweep.cache_dir``.
    n_modes : int, optional
        Elastic modes to solve (default ``analysis.n_modes``).

    Returns
    -------
    studies.models.modes.ModalAnalysis
        On a hit, the FE model is rebuilt (deterministic, cheap) and the modes read back
        exactly; ``seconds`` then has ``"cache_read"`` and the original ``"eigen"`` time.
    """
    n_modes = config.analysis.n_modes if n_modes is None else int(n_modes)
    config = dataclasses.replace(
        config, analysis=dataclasses.replace(config.analysis, n_modes=n_modes))
    key = modes_key(config, n_modes)
    path = _entries(cache_dir, "modes") / f"{key}.npz"
    start = time.perf_counter()
    entry = _read_modes(path, key)
    if entry is not None:
        model = build_model(config)
        if model.K.shape[0] == int(entry["n_dof"]):
            modes = Modes(omega=entry["omega"], shapes=entry["shapes"],
                          rigid_body_shapes=entry["rigid_body_shapes"],
                          labels=tuple(str(s) for s in entry["labels"]),
                          solver=str(entry["solver"]),
                          rigid_body_residual=float(entry["rigid_body_residual"]))
            shares = dict(zip((str(k) for k in entry["share_kinds"]), entry["shares"],
                              strict=True))
            log.info("FE modes from the cache: %s", path)
            return ModalAnalysis(config=config, model=model, modes=modes, energy_shares=shares,
                                 seconds={"cache_read": time.perf_counter() - start,
                                          "eigen": float(entry["eigen_seconds"])})
        log.warning("cache entry %s has %d DOF, the model %d; recomputing", path,
                    int(entry["n_dof"]), model.K.shape[0])
    _solves["modal_analysis"] += 1
    analysis = modal_analysis(config)
    _write_modes(path, key, analysis)
    return analysis


# ---------------------------------------------------------------- reduced bodies
def cached_reduced_body(config, cache_dir):
    """The reduced FE carbody of ``vehicle.carbody.modes: fe``, from the cache when possible.

    A ``carbody.reduction.file`` is read as it is; otherwise the modes come from
    :func:`cached_modal_analysis` and the reduction from the cache or
    :func:`studies.models.reduced_body.reduce_config`.

    Parameters
    ----------
    config : studies.config.Config
    cache_dir : str or Path

    Returns
    -------
    reduction.export.ReducedBody
        ``source["cache_key"]`` is the entry's key; a cold and a warm call return equal bodies.
    """
    if config.carbody.reduction.file:
        return fe_reduced_body(config)
    key = reduced_key(config)
    base = _entries(cache_dir, "reduced") / key
    body = _read_reduced_entry(base, key)
    if body is not None:
        if config.carbody.reduction.residual_modes:
            warn_residual_in_band(body.frequency_hz[body.n_modes - residual_count(body):],
                                  config.response.band_hz)
        return dataclasses.replace(body, source={**body.source, "config": str(config.source)})
    analysis = cached_modal_analysis(config, cache_dir, solve_config(config).analysis.n_modes)
    body, _ = reduce_config(config, analysis=analysis)
    body = dataclasses.replace(body, source={**(body.source or {}), "cache_key": key})
    _write_reduced_entry(base, body)
    return read_reduced(base.with_suffix(".yaml"))  # the very bytes a warm call returns


def _read_reduced_entry(base, key):
    """The reduced body of the cache entry ``base``, or None if absent or unusable (logged)."""
    manifest = base.with_suffix(".yaml")
    if not manifest.is_file():
        return None
    try:
        body = read_reduced(manifest)  # both hashes and the content (reduction.export)
    except Exception as e:  # noqa: BLE001 - any unreadable entry is recomputed
        log.warning("cache entry %s is unusable (%s: %s); recomputing", base,
                    type(e).__name__, e)
        return None
    if (body.source or {}).get("cache_key") != key:
        log.warning("cache entry %s does not match its name; recomputing", base)
        return None
    return body


def _write_reduced_entry(base, body):
    """Write the reduced body's ``.npz`` and then its ``.yaml``: the entry is whole."""
    make_folder(base.parent, f"cannot create the cache folder {base.parent}")
    with writing("the cache entry", base.with_suffix(".yaml")):
        write_reduced(base, body)


def body_digest(body):
    """sha256 of what the vehicle model reads from a reduced body (modes at the points)."""
    digest = hashlib.sha256()
    for name in ("frequency_hz", "damping_ratio", "modal_mass", "point_positions",
                 "point_shapes", "mass", "centre_of_mass", "inertia"):
        digest.update(np.ascontiguousarray(getattr(body, name), float).tobytes())
    digest.update(json.dumps([list(body.point_names), list(body.labels),
                              body.normalisation]).encode())
    return digest.hexdigest()
