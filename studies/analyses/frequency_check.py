"""Frequency regression checks of a user's carbody against a stored golden file.

``carbody check CONFIG --golden FILE`` solves the configured carbody and compares each stored
mode with the mode of the model that it matches by MAC (fem.mac.match_modes), not by its
place in the list: two close modes that change order are reported as a swap, and pass when
their frequencies and shapes still agree. ``--update`` writes the file from the model, with
its provenance. The file (YAML, docs/regression.md) holds per mode the label, the frequency
and the shape at up to :data:`SAMPLE_NODES` sample nodes, and the tolerances, global or per
mode.

Shapes are compared on the six DOF of the sample nodes, the rotations multiplied by the
samples' radius of gyration about their centroid so that they count in metres like the
translations (a beam's torsion mode has no translation on its axis); they are stored to seven
significant digits, which moves a MAC by less than 1e-12. The sample nodes are
found in the model by position (the nearest node); the largest distance is reported, so a
changed mesh is visible and still compared.
"""

import dataclasses
import datetime
from pathlib import Path

import numpy as np
import yaml
from scipy.spatial import cKDTree

from fem.mac import match_modes

from .. import __version__
from ..errors import ConfigError
from ..files import write_text_atomic
from ..models.modes import modal_analysis
from ..models.reduced_body import carbody_digest

__all__ = ["FREQUENCY_RTOL", "MAC_MIN", "SAMPLE_NODES", "SCHEMA", "CheckResult", "check_modes",
           "format_check", "golden_record", "read_golden", "write_golden"]

SCHEMA = "carbody.golden/1"
SAMPLE_NODES = 400  # most nodes whose shapes are stored
FREQUENCY_RTOL = 1e-6  # default relative frequency tolerance: rounding across platforms
MAC_MIN = 0.99  # default least MAC of a matched pair
EXTRA_MODES = 2  # modes solved beyond the stored ones, so a swap at the last one is found


@dataclasses.dataclass(frozen=True)
class CheckRow:
    """One stored mode against the model.

    ``status``: ``ok``; ``swap`` (agrees, but matched a mode at another place); ``frequency``,
    ``shape`` (MAC below the minimum) or ``missing`` (no mode left to match): regressions.
    """

    number: int
    label: str
    frequency_hz: float
    matched: int | None
    matched_label: str | None
    matched_frequency_hz: float | None
    change: float | None
    mac: float | None
    frequency_rtol: float
    mac_min: float
    status: str


@dataclasses.dataclass(frozen=True)
class CheckResult:
    """The check of a model against a golden file.

    Attributes
    ----------
    rows : tuple of CheckRow
        One per stored mode, in the file's order.
    node_distance : float, m
        Largest distance between a stored sample node and the model node it was found at.
    golden : dict
        The file's provenance.
    """

    rows: tuple
    node_distance: float
    golden: dict

    @property
    def passed(self):
        """True when no stored mode regressed (swaps pass)."""
        return all(row.status in ("ok", "swap") for row in self.rows)


def _sample(nodes, count=SAMPLE_NODES):
    """Indices of up to ``count`` nodes spread evenly over the numbering."""
    return np.unique(np.linspace(0, len(nodes) - 1, min(count, len(nodes))).round().astype(int))


def _sampled_shapes(shapes, nodes, sample, radius):
    """(6 n_sample, n_modes): the six DOF of the sample nodes, rotations times ``radius``."""
    blocks = shapes.reshape(len(nodes), 6, -1)[sample]
    blocks = blocks * np.array([1.0, 1.0, 1.0, radius, radius, radius])[None, :, None]
    return blocks.reshape(6 * len(sample), -1)


def _radius(points):
    return float(np.sqrt(np.mean(np.sum((points - points.mean(axis=0)) ** 2, axis=1)))) or 1.0


def golden_record(config, analysis=None, n_modes=None):
    """The golden file's content for the configured carbody.

    Parameters
    ----------
    config : studies.config.Config
    analysis : studies.models.modes.ModalAnalysis, optional
        A solve of ``config``; solved here if not given.
    n_modes : int, optional
        Modes stored; default ``analysis.n_modes`` of the config.

    Returns
    -------
    dict
        Ready for :func:`write_golden`.
    """
    analysis = analysis or modal_analysis(config)
    modes = analysis.modes
    n = len(modes.omega) if n_modes is None else min(int(n_modes), len(modes.omega))
    nodes = np.asarray(analysis.model.mesh.nodes, float)
    sample = _sample(nodes)
    radius = _radius(nodes[sample])
    shapes = _sampled_shapes(modes.shapes[:, :n], nodes, sample, radius)
    labels = list(modes.labels) + [""] * (n - len(modes.labels))
    return {
        "schema": SCHEMA,
        "provenance": {
            "config": str(config.source),
            "carbody_sha256": carbody_digest(config),
            "carbody_version": __version__,
            "date": datetime.date.today().isoformat(),
            "n_dof": int(analysis.model.K.shape[0]),
            "solver": modes.solver,
        },
        "tolerance": {"frequency_relative": FREQUENCY_RTOL, "mac_min": MAC_MIN},
        "sample": {"radius_m": radius, "nodes": nodes[sample].tolist()},
        "modes": [{"label": labels[i], "frequency_hz": float(modes.frequency_hz[i]),
                   "shape": [float(f"{v:.7g}") for v in shapes[:, i]]} for i in range(n)],
    }


def write_golden(path, record):
    """Write a golden file atomically (YAML)."""
    text = ("# carbody golden modes: frequencies and sampled shapes (docs/regression.md).\n"
            "# Tolerances may be edited, globally (tolerance) or per mode (frequency_relative,\n"
            "# mac_min in a mode's entry). Rewrite with: carbody check CONFIG --golden FILE "
            "--update\n")
    try:
        write_text_atomic(path, text + yaml.safe_dump(record, sort_keys=False, width=100))
    except OSError as e:
        raise ConfigError(f"--golden {str(path)!r}: cannot write ({e.strerror or e})") from e


def _number(value, key, low=None, high=None):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{key}: must be a number, got {value!r}") from None
    if not np.isfinite(value) or (low is not None and value < low) or (
            high is not None and value > high):
        bounds = f"in [{low}, {high}]" if high is not None else f">= {low}"
        raise ConfigError(f"{key}: must be {bounds}, got {value!r}")
    return value


def read_golden(path):
    """A golden file, checked: every error names the file, the key and the value.

    Returns
    -------
    dict
        As :func:`golden_record` writes it, with ``shape`` arrays and per-mode tolerances.
    """
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as e:
        raise ConfigError(f"--golden {str(path)!r}: cannot read ({e.strerror or e})") from e
    except yaml.YAMLError as e:
        raise ConfigError(f"--golden {str(path)!r}: not YAML ({e})") from e
    where = f"golden file {path.name}"
    if not isinstance(data, dict) or data.get("schema") != SCHEMA:
        got = data.get("schema") if isinstance(data, dict) else type(data).__name__
        raise ConfigError(f"{where}: schema: must be {SCHEMA!r}, got {got!r}")
    unknown = sorted(set(data) - {"schema", "provenance", "tolerance", "sample", "modes"})
    if unknown:
        raise ConfigError(f"{where}: {unknown[0]}: unknown key; allowed: schema, provenance, "
                          f"tolerance, sample, modes")
    tolerance = data.get("tolerance") or {}
    rtol = _number(tolerance.get("frequency_relative", FREQUENCY_RTOL),
                   f"{where}: tolerance.frequency_relative", 0.0)
    mac_min = _number(tolerance.get("mac_min", MAC_MIN), f"{where}: tolerance.mac_min", 0.0, 1.0)
    sample = data.get("sample") or {}
    nodes = np.asarray(sample.get("nodes", []), float)
    if nodes.ndim != 2 or nodes.shape[1] != 3 or len(nodes) == 0:
        raise ConfigError(f"{where}: sample.nodes: must be a list of [x, y, z], got shape "
                          f"{nodes.shape}")
    radius = _number(sample.get("radius_m"), f"{where}: sample.radius_m", 0.0)
    modes = data.get("modes")
    if not isinstance(modes, list) or not modes:
        raise ConfigError(f"{where}: modes: must be a non-empty list, got {modes!r}")
    checked = []
    for i, mode in enumerate(modes):
        key = f"{where}: modes[{i}]"
        if not isinstance(mode, dict):
            raise ConfigError(f"{key}: must be a mapping, got {mode!r}")
        shape = np.asarray(mode.get("shape", []), float)
        if shape.shape != (6 * len(nodes),):
            raise ConfigError(f"{key}.shape: must hold {6 * len(nodes)} values (6 per sample "
                              f"node), got {shape.size}")
        checked.append({
            "label": str(mode.get("label", "")),
            "frequency_hz": _number(mode.get("frequency_hz"), f"{key}.frequency_hz", 0.0),
            "shape": shape,
            "frequency_relative": _number(mode.get("frequency_relative", rtol),
                                          f"{key}.frequency_relative", 0.0),
            "mac_min": _number(mode.get("mac_min", mac_min), f"{key}.mac_min", 0.0, 1.0),
        })
    return {"provenance": data.get("provenance") or {}, "radius": radius, "nodes": nodes,
            "modes": checked}


def check_modes(config, golden, analysis=None):
    """Compare the configured carbody's modes with a golden file's.

    Parameters
    ----------
    config : studies.config.Config
    golden : dict
        :func:`read_golden`.
    analysis : studies.models.modes.ModalAnalysis, optional
        A solve of ``config`` with at least as many modes as stored; by default solved here
        with :data:`EXTRA_MODES` more.

    Returns
    -------
    CheckResult
    """
    stored = golden["modes"]
    if analysis is None:
        n = len(stored) + EXTRA_MODES
        config = dataclasses.replace(config, analysis=dataclasses.replace(config.analysis,
                                                                          n_modes=n))
        analysis = modal_analysis(config)
    modes = analysis.modes
    nodes = np.asarray(analysis.model.mesh.nodes, float)
    distance, sample = cKDTree(nodes).query(golden["nodes"])
    current = _sampled_shapes(modes.shapes, nodes, sample, golden["radius"])
    reference = np.column_stack([m["shape"] for m in stored])
    partner, mac = match_modes(reference, current)
    labels = list(modes.labels) + [""] * (len(modes.omega) - len(modes.labels))
    rows = []
    for i, (mode, j) in enumerate(zip(stored, partner, strict=True)):
        common = dict(number=i + 1, label=mode["label"], frequency_hz=mode["frequency_hz"],
                      frequency_rtol=mode["frequency_relative"], mac_min=mode["mac_min"])
        if j < 0:
            rows.append(CheckRow(**common, matched=None, matched_label=None,
                                 matched_frequency_hz=None, change=None, mac=None,
                                 status="missing"))
            continue
        f = float(modes.frequency_hz[j])
        change = f / mode["frequency_hz"] - 1.0 if mode["frequency_hz"] > 0 else np.inf
        if abs(change) > mode["frequency_relative"]:
            status = "frequency"
        elif mac[i] < mode["mac_min"]:
            status = "shape"
        else:
            status = "ok" if j == i else "swap"
        rows.append(CheckRow(**common, matched=int(j) + 1, matched_label=labels[j],
                             matched_frequency_hz=f, change=float(change), mac=float(mac[i]),
                             status=status))
    return CheckResult(rows=tuple(rows), node_distance=float(np.max(distance)),
                       golden=golden["provenance"])


def format_check(result):
    """The check as a text table, then one line of verdict."""
    lines = ["| mode | label | golden Hz | model mode | model Hz | change | MAC | status |",
             "|---:|:---|---:|---:|---:|---:|---:|:---|"]
    for r in result.rows:
        if r.matched is None:
            lines.append(f"| {r.number} | {r.label} | {r.frequency_hz:.6g} | - | - | - | - | "
                         f"{r.status} |")
            continue
        lines.append(f"| {r.number} | {r.label} | {r.frequency_hz:.6g} | {r.matched} | "
                     f"{r.matched_frequency_hz:.6g} | {100 * r.change:+.2e} % | {r.mac:.4f} | "
                     f"{r.status} |")
    failed = [r for r in result.rows if r.status not in ("ok", "swap")]
    swaps = sum(r.status == "swap" for r in result.rows)
    lines.append("")
    lines.append(f"sample nodes found within {result.node_distance:.3g} m")
    if failed:
        lines.append(f"REGRESSION: {len(failed)} of {len(result.rows)} modes outside their "
                     f"tolerances ({', '.join(sorted({r.status for r in failed}))})")
    else:
        lines.append(f"ok: {len(result.rows)} modes within their tolerances"
                     + (f" ({swaps} in another order)" if swaps else ""))
    return "\n".join(lines)
