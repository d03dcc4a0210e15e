"""The parameter sweep: one scalar of the config x device variants x speeds (``carbody sweep``).

``sweep: {path: vehicle.devices[0].inertance, values: [...], devices: [PT, PIB]}`` runs, for
every value, the config with that number at ``path`` (re-validated, so an out-of-range value
is a ConfigError naming the path), for every device variant of
:mod:`studies.analyses.device_variants`, at every speed of ``track.speeds_kmh``. One (value, device)
pair is one *point*: a task on an executor (:mod:`studies.analyses.executor`) returning
:func:`studies.analyses.device_variants.device_ride`.

Caching and resuming: the distinct FE carbodies (``vehicle.carbody.modes: fe``) are solved
once, in this process, through the cache (:mod:`studies.models.cache`), and the reduced bodies are
shipped to the workers. Each finished point is written at once, atomically, to
``CACHE/sweeps/SWEEP/KEY.json``, KEY the sha256 of the point's whole config (without
``sweep``), its device, the FE body it runs on and the package's code. A sweep that is run
again (after Ctrl-C, a kill, a crash, or with values added) reads the points it has and runs
only the others. Every point runs with one BLAS thread, so the numbers are bit-identical in
this process, in local processes and on Dask workers (of one machine type and library build).
"""

import dataclasses
import hashlib
import json
import logging
import re
import time
from pathlib import Path

from .. import __version__
from ..config import ConfigError, config_to_dict, load_config, parse_config, source_label
from ..config.schema import did_you_mean
from ..config.study import SPECS
from ..errors import UserError
from ..files import write_json_atomic
from ..models.cache import body_digest, cached_reduced_body
from ..models.vehicle import build_vehicle
from .device_variants import VARIANTS, device_ride
from .executor import executor

__all__ = ["SCHEMA", "resolve_path", "sweep", "sweep_command", "sweep_configs", "sweep_folder"]

SCHEMA = "carbody.sweep/1"
POINT_SCHEMA = "carbody.sweep-point/1"
NEEDS_DEVICE = ("PT", "PIB", "SAT", "SAIB")
log = logging.getLogger(__name__)
_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")


# ---------------------------------------------------------------- the swept key
def _tokens(path):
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
    for token in _tokens(path):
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


def _set(data, tokens, value):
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
    tokens = _tokens(s.path)
    base = config_to_dict(config)
    base.pop("sweep")
    configs = []
    for i, value in enumerate(s.values):
        if kind == "int" and not float(value).is_integer():
            raise ConfigError(f"sweep.values[{i}]: {s.path} is an integer, got {value!r}")
        data = json.loads(json.dumps(base))
        _set(data, tokens, int(value) if kind == "int" else float(value))
        try:
            configs.append(parse_config(data, source=config.source))
        except ConfigError as e:
            raise ConfigError(f"sweep.values[{i}] = {value!r}: {e}") from None
    return configs


def _check_devices(config, devices):
    for i, name in enumerate(devices):
        if name not in VARIANTS:
            raise ConfigError(f"sweep.devices[{i}]: unknown variant {name!r}; "
                              f"{did_you_mean(name, list(VARIANTS))}"
                              f"allowed: {', '.join(VARIANTS)}")
        if name in NEEDS_DEVICE and not config.vehicle.devices:
            raise ConfigError(f"sweep.devices[{i}]: {name} varies the underframe device, but "
                              "the vehicle has none (vehicle.devices)")


# ---------------------------------------------------------------- points
def _point_task(config, device, reduced):
    """One point: the ride of ``device`` at every speed, with one BLAS thread (bit-identical)."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        return device_ride(config, device, reduced=reduced).to_json()


def _digest(payload):
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def _point_key(config, device, body):
    data = config_to_dict(config)
    data.pop("sweep")
    return _digest({"schema": POINT_SCHEMA, "version": __version__, "config": data,
                    "device": device, "body": None if body is None else body_digest(body)})


def _read_point(path, key, n_speeds):
    """The ride of a finished point, or None if its file is absent or unusable."""
    try:
        point = json.loads(path.read_text())
        if point.get("schema") == POINT_SCHEMA and point.get("key") == key:
            result = point["result"]
            if all(len(result[k]) == n_speeds for k in ("rms_mps2", "sperling", "errors")):
                return result
    except FileNotFoundError:
        return None
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as e:
        log.warning("sweep point %s is unreadable (%s); running it again", path, e)
        return None
    log.warning("sweep point %s does not match its name; running it again", path)
    return None


def _fe_bodies(configs, cache_dir, progress=None):
    """Per value, the reduced body it runs on (None for non-FE carbodies), each solved once."""
    bodies, known = [], {}
    fe = [c.vehicle.carbody.modes == "fe" for c in configs]
    with _bar(sum(fe), 0, progress if any(fe) else False, "FE carbodies", "body") as bar:
        for config, is_fe in zip(configs, fe, strict=True):
            if not is_fe:
                bodies.append(None)
                continue
            body = cached_reduced_body(config, cache_dir)
            # the ride needs the modes at the points only: ship no node shapes
            body = dataclasses.replace(body, nodes=None, node_shapes=None, triangles=None,
                                       lines=None)
            bodies.append(known.setdefault(body_digest(body), body))
            bar.update()
    return bodies


def sweep_folder(config, cache_dir=None):
    """The folder of the finished points of ``config.sweep``: ``CACHE/sweeps/ID``.

    ID hashes the swept path and the config without ``sweep`` and without the swept value,
    so a sweep with values added finds the points it has.
    """
    base = config_to_dict(config)
    base.pop("sweep")
    _set(base, _tokens(config.sweep.path), None)
    cache = Path(cache_dir or config.sweep.cache_dir)
    return cache / "sweeps" / _digest({"path": config.sweep.path, "config": base})[:16]


def _centre(ride, key):
    return [None if row is None else row[0] for row in ride[key]]


def sweep(config, kind=None, scheduler=None, workers=None, cache_dir=None, progress=None):
    """Run (or resume) the sweep of ``config.sweep``.

    Parameters
    ----------
    config : studies.config.Config
        With a ``sweep:`` section.
    kind : {"local", "dask"}, optional
        Default ``sweep.executor``, or ``dask`` when a scheduler is given (here or in the
        config).
    scheduler : str, optional
        Dask scheduler address; default ``sweep.scheduler``.
    workers : int, optional
        Local processes (or local Dask workers); default ``sweep.workers``.
    cache_dir : str or Path, optional
        Default ``sweep.cache_dir``.
    progress : bool, optional
        Progress bar on stderr; None shows it on a terminal only.

    Returns
    -------
    dict
        JSON-ready: ``path``, ``values``, ``devices``, ``speeds_kmh``, ``points`` (value-major,
        each ``value``, ``device``, ``key`` and the
        :func:`studies.analyses.device_variants.device_ride` dict), ``rms_centre_mps2``,
        ``sperling_centre`` and ``errors`` (value x device x speed, null where a design failed),
        ``executor``, ``seconds`` and ``resumed_points``.
    """
    start = time.perf_counter()
    s = config.sweep
    configs = sweep_configs(config)
    _check_devices(config, s.devices)
    scheduler = scheduler or s.scheduler
    kind = kind or ("dask" if scheduler else s.executor)
    workers = workers or s.workers
    cache = Path(cache_dir or s.cache_dir)
    bodies = _fe_bodies(configs, cache, progress)
    for value_config, body in zip(configs, bodies, strict=True):
        build_vehicle(value_config, reduced=body)  # vehicle rules checked here, not in a worker
    solved = time.perf_counter()

    folder = sweep_folder(config, cache)
    keys, results, pending = _plan(configs, bodies, s.devices, folder,
                                   len(config.track.speeds_kmh))
    resumed = sum(1 for k in keys.values() if k in results)
    description = "none (every point resumed)"
    if pending:
        local = min(workers, len(pending)) if kind == "local" else workers
        with executor(kind, scheduler if kind == "dask" else None, local) as ex:
            description = ex.description
            with _bar(len(keys), resumed, progress) as bar:
                for key, result in _run(ex, configs, bodies, pending):
                    i, device = pending[key]
                    write_json_atomic(folder / f"{key}.json", {
                        "schema": POINT_SCHEMA, "key": key, "path": s.path,
                        "value": s.values[i], "device": device, "result": result})
                    results[key] = result
                    bar.update(sum(1 for k in keys.values() if k == key))
    return _assemble(config, keys, results, description,
                     {"fe": solved - start, "total": time.perf_counter() - start}, resumed)


def _plan(configs, bodies, devices, folder, n_speeds):
    """Point keys per (value, device), the finished points' rides, the points to run."""
    folder.mkdir(parents=True, exist_ok=True)
    keys, results, pending = {}, {}, {}
    for i, (config, body) in enumerate(zip(configs, bodies, strict=True)):
        for j, device in enumerate(devices):
            key = keys[i, j] = _point_key(config, device, body)
            if key in results or key in pending:  # a repeated value
                continue
            found = _read_point(folder / f"{key}.json", key, n_speeds)
            if found is not None:
                results[key] = found
            else:
                pending[key] = (i, device)
    return keys, results, pending


def _run(ex, configs, bodies, pending):
    """Submit the pending points; yield ``(key, ride)`` as they finish."""
    shared, futures = {}, {}
    for key, (i, device) in pending.items():
        body = bodies[i]
        if body is not None:
            if id(body) not in shared:
                shared[id(body)] = ex.share(body)  # sent once to a cluster
            body = shared[id(body)]
        futures[ex.submit(_point_task, configs[i], device, body)] = key
    for future in ex.as_completed(futures):
        yield futures[future], future.result()


def _bar(total, initial, progress, description="sweep points", unit="point"):
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc=description, unit=unit,
                disable=None if progress is None else not progress)


def _assemble(config, keys, results, description, seconds, resumed):
    s = config.sweep
    points, rms, sperling, errors = [], [], [], []
    for i, value in enumerate(s.values):
        rows = [results[keys[i, j]] for j in range(len(s.devices))]
        for j, ride in enumerate(rows):
            points.append({"value": value, "key": keys[i, j], **ride})
        rms.append([_centre(r, "rms_mps2") for r in rows])
        sperling.append([_centre(r, "sperling") for r in rows])
        errors.append([list(r["errors"]) for r in rows])
    return {"schema": SCHEMA, "source": source_label(config.source), "path": s.path,
            "values": list(s.values), "devices": list(s.devices),
            "speeds_kmh": [float(v) for v in config.track.speeds_kmh], "points": points,
            "rms_centre_mps2": rms, "sperling_centre": sperling, "errors": errors,
            "executor": description, "seconds": seconds, "resumed_points": resumed}


# ---------------------------------------------------------------- command line
def sweep_command(args):
    """``carbody sweep CONFIG --json OUT [--scheduler ADDRESS] [--workers N]``."""
    if args.workers is not None and args.workers < 1:
        raise UserError(f"--workers: must be >= 1, got {args.workers}")
    config = load_config(args.config)
    try:
        result = sweep(config, scheduler=args.scheduler, workers=args.workers)
    except KeyboardInterrupt:
        where = sweep_folder(config) if config.sweep.path else config.sweep.cache_dir
        print(f"\ninterrupted; the finished points are saved in {where}: run the same "
              "command again to resume", flush=True)
        raise SystemExit(130) from None
    try:
        write_json_atomic(args.json, result)
    except OSError as e:
        raise UserError(f"cannot write {str(args.json)!r}: {e.strerror or e}") from e
    n = len(result["points"])
    print(f"{n} points ({len(result['values'])} values x {len(result['devices'])} devices) x "
          f"{len(result['speeds_kmh'])} speeds, {result['resumed_points']} resumed, in "
          f"{result['seconds']['total']:.1f} s on {result['executor']}")
    print(f"wrote {args.json}")
