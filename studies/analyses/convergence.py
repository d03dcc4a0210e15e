"""How many modes are enough: ride comfort against the number of FE modes kept, and mesh order.

For n = 0, 1, ... up to ``carbody.reduction.n_modes``, the vehicle is built on the FE carbody
reduced to its first n elastic modes (all kinds, ascending frequency: modes that do not move the
seats vertically simply contribute nothing), once as is and once with the residual-flexibility
modes of the seat and hanger loads added (reduction.residual). At every speed the study records
the RMS vertical acceleration and the Sperling index at the body centre and over each bogie,
and each mode's share of the centre acceleration (the RMS of its term ``phi_i(x) q_i''`` at the
full count). The converged count is the smallest n from which every result, at every speed and
point, stays within ``tolerance`` of the result with the most modes.

The mesh study solves the body at three meshes, each finer by a constant ratio r (beams:
elements n/4, n/2, n, r = 2; shells: element_size h, h/2^(1/2), h/2, r = 2^(1/2), the configured
mesh being the coarsest because shell bodies at the usual 0.25 m are not yet in the asymptotic
range) and reports the frequencies of the global modes, matched by label, with the observed
order ``log(d_12 / d_23) / log(r)``.
"""

import dataclasses
import logging
import time
from dataclasses import dataclass

import numpy as np

from coupling.pseudo_excitation import modal_form, pseudo_excitation_psd
from coupling.spectral import frequency_grid, rms_from_psd, track_input_psd
from coupling.state_space import modal_acceleration, vehicle_state_space
from coupling.track import track_spectrum
from coupling.vehicle import vehicle_matrices
from reduction.reduce import reduce_body, residual_basis

from ..config import ConfigError, source_label
from ..models.modes import modal_analysis, require_no_mechanism
from ..models.reduced_body import (
    attachment_points,
    damping_function,
    reduction_source,
    solve_config,
    warn_residual_in_band,
    with_fe_carbody,
)
from ..models.vehicle import build_vehicle
from .device_variants import device_ride

__all__ = ["SCHEMA", "ConvergenceResult", "MeshConvergence", "convergence_study",
           "converged_count", "format_convergence", "mesh_convergence", "summary_counts"]

SCHEMA = "carbody.convergence/1"
log = logging.getLogger(__name__)


@dataclass(frozen=True)
class MeshConvergence:
    """Frequencies of the global modes at three meshes and their observed order.

    Attributes
    ----------
    parameter : {"elements", "element_size"}
    values : list of float
        The parameter at each mesh, coarsest first (element size in m).
    labels : list of str
        The modes followed.
    frequencies_hz : list of list of float
        Mesh x mode, Hz.
    observed_order : list of float or None
        Per mode; None outside the asymptotic range.
    change_finest_percent : list of float
        The last refinement's change, %.
    """

    parameter: str
    values: list
    labels: list
    frequencies_hz: list
    observed_order: list
    change_finest_percent: list


@dataclass(frozen=True)
class ConvergenceResult:
    """Comfort against the number of elastic modes kept, with and without residual modes.

    Lists, JSON-ready; outer lists over ``n_modes``, inner over ``speeds_kmh`` (and bogies for
    the ``_bogie`` entries). Every quantity comes twice: plain and suffixed ``_residual`` (with
    the residual-flexibility modes). :meth:`to_json` is the ``carbody.convergence/1`` document
    of docs/validation.md.
    """

    source: str
    model: str
    n_dof: int
    tolerance: float
    n_modes: list
    speeds_kmh: list
    convention: str
    modes: list
    mode_contribution_centre_mps2: list
    rms_centre_mps2: list
    sperling_centre: list
    rms_bogie_mps2: list
    sperling_bogie: list
    converged_n_modes: int
    converged_n_modes_by_quantity: dict
    rms_centre_mps2_residual: list
    sperling_centre_residual: list
    rms_bogie_mps2_residual: list
    sperling_bogie_residual: list
    converged_n_modes_residual: int
    converged_n_modes_by_quantity_residual: dict
    residual_frequencies_hz: list
    mesh: MeshConvergence | None
    seconds: float

    def to_json(self):
        """The result as the JSON document (``schema`` first)."""
        return {"schema": SCHEMA, **dataclasses.asdict(self)}


def _progress(iterable, total, description):
    try:
        from tqdm import tqdm
    except ImportError:  # progress bars are a convenience
        return iterable
    return tqdm(iterable, total=total, desc=description, leave=False, disable=None)


def converged_count(counts, values, tolerance):
    """Smallest count from which every value stays within ``tolerance`` of the last count's.

    Parameters
    ----------
    counts : (n_c,) int
    values : (n_c, ...) float
        Results per count (any trailing shape: speeds, points, quantities).
    tolerance : float
        Relative.

    Returns
    -------
    int
    """
    values = np.asarray(values, float).reshape(len(counts), -1)
    reference = values[-1]
    error = np.max(np.abs(values - reference) / np.maximum(np.abs(reference), 1e-300), axis=1)
    outside = np.flatnonzero(error > tolerance)
    return int(counts[0] if outside.size == 0 else counts[min(outside[-1] + 1, len(counts) - 1)])


def _ride(fe_config, body):
    """(rms (n_s, n_p), sperling (n_s, n_p)) at the centre and over each bogie."""
    ride = device_ride(fe_config, "configured", reduced=body)
    return np.array(ride.rms_mps2), np.array(ride.sperling)


def _mode_contributions(config, vehicle):
    """(n_modes, n_speeds): RMS of each mode's term in the centre acceleration, m/s^2."""
    body = vehicle.carbody
    if body.n_modes == 0:
        return np.zeros((0, len(config.track.speeds_kmh)))
    system = vehicle_state_space(vehicle_matrices(vehicle),
                                 [modal_acceleration(i) for i in range(body.n_modes)])
    omega, _ = frequency_grid(config.response.band_hz, config.response.lines)
    x = vehicle.wheelset_x
    phi_centre = np.abs(body.shapes_at(0.5 * config.carbody.length)[:, 0])
    rows = []
    form = modal_form(system)
    for kmh in config.track.speeds_kmh:
        v = kmh / 3.6
        S = pseudo_excitation_psd(form, omega, track_input_psd(
            track_spectrum(config.track.spectrum), omega, v, config.response.convention),
            (x - x[0]) / v)
        rows.append(rms_from_psd(omega, S, config.response.convention) * phi_centre)
    return np.array(rows).T


def convergence_study(config, tolerance=0.01, mesh=True, analysis=None, progress=True):
    """Comfort against the number of elastic modes kept, with and without residual modes.

    Parameters
    ----------
    config : studies.config.Config
    tolerance : float
        Relative band of "converged" (0.01 = 1 %).
    mesh : bool
        Also run the mesh-convergence study of the frequencies.
    analysis : studies.models.modes.ModalAnalysis, optional
        A solve of this config with at least ``carbody.reduction.n_modes`` modes.
    progress : bool
        A progress bar over the mode counts (tqdm, on a terminal).

    Returns
    -------
    ConvergenceResult
    """
    if not 0.0 < tolerance < 1.0:
        raise ConfigError(f"tolerance: must be between 0 and 1, got {tolerance}")
    start = time.perf_counter()
    n_max = config.carbody.reduction.n_modes
    if analysis is None or len(analysis.modes.omega) < n_max:
        analysis = modal_analysis(solve_config(config))
    modes = analysis.modes
    require_no_mechanism(modes)
    n_max = min(n_max, len(modes.omega))
    points = attachment_points(config)
    damping = damping_function(config)
    source = reduction_source(config, analysis.model)
    try:
        residual = residual_basis(analysis.model, modes, points,
                                  shift_hz=config.carbody.reduction.residual_shift_hz)
    except ValueError as e:
        raise ConfigError(f"carbody.reduction: {e}") from e
    fe_config = with_fe_carbody(config)
    full = reduce_body(analysis.model, modes, points, np.arange(n_max), damping, source=source)

    counts = np.arange(n_max + 1)
    plain, with_residual, residual_hz = [], [], []
    for n in _progress(counts, len(counts), "mode counts") if progress else counts:
        body = full.subset(np.arange(n))
        plain.append(_ride(fe_config, body))
        body_r = residual.extend(body, modes.shapes[:, :n], damping)
        residual_hz.append(body_r.frequency_hz[n:].tolist())
        with_residual.append(_ride(fe_config, body_r))
    contributions = _mode_contributions(config, build_vehicle(fe_config, reduced=full))
    warn_residual_in_band(residual_hz[-1], config.response.band_hz)

    result = {"source": source_label(config.source),
              "model": config.carbody.model,
              "n_dof": int(analysis.model.K.shape[0]), "tolerance": tolerance,
              "n_modes": counts.tolist(),
              "speeds_kmh": [float(v) for v in config.track.speeds_kmh],
              "convention": config.response.convention,
              "modes": [{"frequency_hz": float(f), "label": str(label)}
                        for f, label in zip(modes.frequency_hz[:n_max], modes.labels,
                                            strict=False)],
              "mode_contribution_centre_mps2": contributions.tolist()}
    for suffix, runs in (("", plain), ("_residual", with_residual)):
        rms = np.array([run[0] for run in runs])        # (counts, speeds, points)
        sperling = np.array([run[1] for run in runs])
        result["rms_centre_mps2" + suffix] = rms[:, :, 0].tolist()
        result["sperling_centre" + suffix] = sperling[:, :, 0].tolist()
        result["rms_bogie_mps2" + suffix] = rms[:, :, 1:].tolist()
        result["sperling_bogie" + suffix] = sperling[:, :, 1:].tolist()
        result["converged_n_modes" + suffix] = converged_count(
            counts, np.concatenate([rms, sperling], axis=-1), tolerance)
        result["converged_n_modes_by_quantity" + suffix] = {
            name: converged_count(counts, values, tolerance) for name, values in (
                ("rms_centre", rms[:, :, 0]), ("sperling_centre", sperling[:, :, 0]),
                ("rms_bogie", rms[:, :, 1:]), ("sperling_bogie", sperling[:, :, 1:]))}
    result["residual_frequencies_hz"] = residual_hz
    result["mesh"] = mesh_convergence(config, analysis) if mesh else None
    result["seconds"] = time.perf_counter() - start
    return ConvergenceResult(**result)


def _refined(config, factor):
    """The config with its mesh refined by ``factor`` (> 1 finer)."""
    body = config.carbody
    if body.model == "beam":
        beam = dataclasses.replace(body.beam, elements=max(1, round(body.beam.elements * factor)))
        body = dataclasses.replace(body, beam=beam)
    elif body.model == "shell":
        shell = dataclasses.replace(body.shell, element_size=body.shell.element_size / factor)
        body = dataclasses.replace(body, shell=shell)
    else:
        return None
    return dataclasses.replace(config, carbody=body)


def mesh_convergence(config, analysis=None, n_tracked=6):
    """Frequencies of the global modes at three meshes and the observed order of convergence.

    Parameters
    ----------
    config : studies.config.Config
    analysis : studies.models.modes.ModalAnalysis, optional
        The solve at the config's own mesh (the finest for beams, the coarsest for shells).
    n_tracked : int
        How many of the lowest labelled modes to follow.

    Returns
    -------
    MeshConvergence or None
        None for an imported mesh or deck (it cannot be refined).
    """
    model = config.carbody.model
    if model in ("mesh", "deck"):
        return None
    factors = (0.25, 0.5, 1.0) if model == "beam" else (1.0, 2 ** 0.5, 2.0)
    runs = []
    for factor in factors:
        if factor == 1.0 and analysis is not None:
            runs.append(analysis)
        else:
            runs.append(modal_analysis(_refined(config, factor)))
    base = runs[factors.index(1.0)]
    # global modes first (local panel modes are many, close together and swap order)
    labels = sorted(base.modes.labels, key=lambda label: "local" in label)[:n_tracked]
    table = np.full((3, len(labels)), np.nan)
    for i, run in enumerate(runs):
        for j, label in enumerate(labels):
            if label in run.modes.labels:
                table[i, j] = run.modes.frequency_hz[run.modes.labels.index(label)]
    with np.errstate(divide="ignore", invalid="ignore"):
        d12, d23 = table[1] - table[0], table[2] - table[1]
        order = np.log(np.abs(d12 / d23)) / np.log(2.0 if model == "beam" else 2 ** 0.5)
    # an order means something only when the changes shrink with one sign (asymptotic range)
    monotone = (np.sign(d12) == np.sign(d23)) & (np.abs(d23) < np.abs(d12))
    order = np.where(monotone, order, np.nan)
    if model == "beam":
        parameter, values = "elements", [_refined(config, f).carbody.beam.elements
                                         for f in factors]
    else:
        parameter = "element_size"
        values = [config.carbody.shell.element_size / f for f in factors]
    return MeshConvergence(
        parameter=parameter, values=values, labels=labels, frequencies_hz=table.tolist(),
        observed_order=[None if not np.isfinite(p) else float(p) for p in order],
        change_finest_percent=(100 * np.abs(d23 / table[2])).tolist())


def summary_counts(result, rows=12):
    """A few mode counts that tell the story: doublings from 0, the converged counts, the last.

    Parameters
    ----------
    result : ConvergenceResult
    rows : int
        Most counts returned.

    Returns
    -------
    list of int, ascending
    """
    counts = result.n_modes
    keep = {counts[0], counts[-1], result.converged_n_modes,
            result.converged_n_modes_residual}
    n = 1
    while len(keep) < rows and n < counts[-1]:
        keep.add(n)
        n *= 2
    return sorted(c for c in keep if c in counts)


def format_convergence(result, counts=None):
    """Markdown: comfort against the mode count, the converged counts, the mesh study.

    Parameters
    ----------
    result : ConvergenceResult
    counts : sequence of int, optional
        The mode counts tabled (default: every count of the study).
    """
    speeds = result.speeds_kmh
    head = " | ".join(f"{v:g} km/h" for v in speeds)
    shown = set(result.n_modes if counts is None else counts)
    lines = [f"# Mode-count convergence ({result.model} carbody, {result.n_dof} DOF)", "",
             f"Source: {result.source}; tolerance {100 * result.tolerance:g} %; "
             f"convention {result.convention}.", ""]
    for title, key in (("RMS vertical acceleration at the body centre, m/s^2",
                        "rms_centre_mps2"),
                       ("Sperling index at the body centre", "sperling_centre")):
        lines += [f"## {title}", "",
                  f"| modes | {head} | with residual modes: {head} |",
                  "|---:|" + "---:|" * (2 * len(speeds))]
        for n, a, b in zip(result.n_modes, getattr(result, key), getattr(result, key + "_residual"),
                           strict=True):
            if n not in shown:
                continue
            cells = " | ".join(f"{v:.4g}" for v in a + b)
            lines.append(f"| {n} | {cells} |")
        lines.append("")
    lines += [f"Converged (all speeds, centre and bogies, RMS and Sperling within "
              f"{100 * result.tolerance:g} % of {result.n_modes[-1]} modes): "
              f"**{result.converged_n_modes} modes** without, "
              f"**{result.converged_n_modes_residual} modes** with residual modes.", "",
              "| quantity | modes | with residual modes |", "|:---|---:|---:|"]
    by, by_r = result.converged_n_modes_by_quantity, \
        result.converged_n_modes_by_quantity_residual
    lines += [f"| {name} | {by[name]} | {by_r[name]} |" for name in by] + [""]
    contributions = np.array(result.mode_contribution_centre_mps2)
    if contributions.size:
        lines += ["## Largest mode contributions to the centre acceleration (RMS, m/s^2)", "",
                  f"| mode | f (Hz) | label | {head} |", "|---:|---:|:---|" + "---:|" * len(speeds)]
        for i in np.argsort(-contributions.max(axis=1))[:8]:
            mode = result.modes[i]
            cells = " | ".join(f"{v:.3g}" for v in contributions[i])
            lines.append(f"| {i + 1} | {mode['frequency_hz']:.2f} | {mode['label']} | {cells} |")
        lines.append("")
    mesh = result.mesh
    if mesh:
        lines += ["## Mesh convergence of the frequencies (Hz)", "",
                  f"| {mesh.parameter} | " + " | ".join(mesh.labels) + " |",
                  "|---:|" + "---:|" * len(mesh.labels)]
        for value, row in zip(mesh.values, mesh.frequencies_hz, strict=True):
            lines.append(f"| {value:g} | " + " | ".join(f"{f:.5f}" for f in row) + " |")
        orders = " | ".join("-" if p is None else f"{p:.2f}" for p in mesh.observed_order)
        changes = " | ".join(f"{c:.2g} %" for c in mesh.change_finest_percent)
        lines += [f"| observed order | {orders} |", f"| last change | {changes} |", "",
                  "An order is shown only where the changes shrink with one sign (the "
                  "asymptotic range); '-' means the meshes are not yet there.", ""]
    return "\n".join(lines)
