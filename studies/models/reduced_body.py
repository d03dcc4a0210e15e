"""The reduction study: the configured carbody reduced to its attachment points.

From a configuration: the attachment points (two secondary seats per bogie, four hangers per
device, the floor centreline, the user's points), the kept modes (``carbody.reduction``), their
damping and, if asked, the residual-flexibility modes; the result is a
:class:`reduction.export.ReducedBody`, written by ``carbody reduce CONFIG --out FILE`` and read
back when ``carbody.reduction.file`` is given.
"""

import dataclasses
import hashlib
import json
import logging

import numpy as np

from fem.eigen import ZERO_FREQUENCY_HZ, mechanism_count
from reduction.attachment import AttachmentPoint, suspension_points
from reduction.basis import modal_damping, select_modes
from reduction.export import ReducedFileError, read_reduced
from reduction.reduce import floor_line_points, reduce_body, residual_basis

from ..config import ConfigError, config_to_dict
from ..config.deck_file import configured_deck
from ..config.mesh_file import mesh_extent
from ..config.schema import config_path
from ..config.study import check_vehicle

__all__ = ["attachment_points", "check_reduced_for", "damping_function", "fe_reduced_body",
           "kept_modes",
           "carbody_digest", "reduce_config", "reduction_file", "reduction_source", "solve_config",
           "with_fe_carbody", "format_reduction_table"]

log = logging.getLogger(__name__)


def attachment_points(config, device_x=None):
    """The attachment points of a configuration's vehicle on its carbody.

    Parameters
    ----------
    config : studies.config.Config
    device_x : sequence of float, m, optional
        Device positions (default: those of ``vehicle.devices``).

    Returns
    -------
    tuple of reduction.attachment.AttachmentPoint
        Seats, hangers, user points, then the floor line.
    """
    check_vehicle(config)  # the bogies and devices on the body
    r, length = config.carbody.reduction, config.carbody.length
    bogie_x = config.vehicle.bogies.positions(length)
    if device_x is None:
        device_x = tuple(d.x for d in config.vehicle.devices)
    seat_member, hanger_member = standard_point_members(config)
    points = suspension_points(bogie_x, r.seat_y, r.seat_z, device_x, r.hanger_dx, r.hanger_y,
                               r.hanger_z, r.radius, seat_member, hanger_member)
    points += tuple(_user_point(config, p) for p in r.points)
    stations = (0.5 * length, *bogie_x, *device_x)
    points += floor_line_points(length, stations, r.floor_spacing, r.seat_z, r.radius)
    names = [p.name for p in points]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ConfigError(f"carbody.reduction.points: names must be unique, {twice} repeat "
                          "a name (the seats, hangers and floor_ points are named for you)")
    return points


def standard_point_members(config):
    """The members the seats and the hangers attach to: ("bolster", "cross_member") or "".

    On a parametric shell body with an underframe (and ``carbody.reduction.attach:
    members``), the seats are rigidly linked to the bolster's nearest node and the hangers to
    the nearest cross-member node; elsewhere both are patches of ``carbody.reduction.radius``.
    """
    body = config.carbody
    underframe = body.shell.underframe if body.model == "shell" else None
    if underframe is None or body.reduction.attach != "members":
        return "", ""
    return ("bolster" if underframe.bolster is not None else "",
            "cross_member" if underframe.cross_members is not None else "")


def _user_point(config, p):
    """The attachment point of an entry of ``carbody.reduction.points``."""
    key = f"carbody.reduction.points[{p.name}]"
    if not p.set:
        if p.position is None:
            raise ConfigError(f"{key}: needs a position [x, y, z] (or, on a deck body, a set)")
        return AttachmentPoint(p.name, tuple(p.position), p.radius)
    if config.carbody.model != "deck":
        raise ConfigError(f"{key}.set: {p.set!r} names a set of an FE deck; the carbody is "
                          f"carbody.model: {config.carbody.model}, give a position instead")
    deck, path = configured_deck(config)
    name = p.set.upper()
    shift = np.array([mesh_extent(deck.mesh)[0], 0.0, 0.0])  # the body starts at x = 0
    if name in deck.couplings:
        coupling = deck.couplings[name]
        nodes, at = coupling.nodes, coupling.reference
    elif name in deck.node_sets:
        nodes = deck.node_sets[name]
        at = deck.mesh.nodes[nodes].mean(axis=0) if len(nodes) else None
    else:
        names = sorted(deck.couplings) + sorted(deck.node_sets)
        raise ConfigError(f"{key}.set: {p.set!r} is no node set or coupling of {path.name}; "
                          f"it has {', '.join(names) if names else 'none'}")
    if len(nodes) == 0:
        raise ConfigError(f"{key}.set: {p.set!r} holds no node of a shell element")
    position = tuple(p.position) if p.position is not None else tuple(np.asarray(at) - shift)
    return AttachmentPoint(p.name, tuple(float(v) for v in position), p.radius,
                           tuple(int(n) for n in nodes))


def damping_function(config):
    """``zeta(omega)`` of ``carbody.reduction.damping`` (the ratio defaults to the vehicle's)."""
    d = config.carbody.reduction.damping
    ratio = config.vehicle.carbody.damping_ratio if d.ratio is None else d.ratio
    bands = tuple((b.up_to_hz, b.ratio) for b in d.bands)
    if d.kind == "bands" and not bands:
        raise ConfigError("carbody.reduction.damping.bands: kind 'bands' needs at least one "
                          "row {up_to_hz, ratio}")
    if d.kind == "bands" and any(b2[0] <= b1[0] for b1, b2 in zip(bands, bands[1:], strict=False)):
        raise ConfigError("carbody.reduction.damping.bands: up_to_hz must increase, got "
                          f"{[b[0] for b in bands]}")
    return lambda omega: modal_damping(omega, d.kind, ratio, bands, d.alpha, d.beta)


def kept_modes(config, modes):
    """Indices of the elastic modes ``carbody.reduction`` keeps."""
    r = config.carbody.reduction
    keep = select_modes(modes.frequency_hz, modes.labels, r.n_modes, r.band_hz, r.labels)
    if len(keep) < r.n_modes and (r.band_hz or r.labels):
        log.info("carbody.reduction keeps %d modes (band/labels), fewer than n_modes = %d",
                 len(keep), r.n_modes)
    return keep


def solve_config(config):
    """The config whose solve holds every mode the reduction may keep.

    ``analysis.n_modes`` raised to ``carbody.reduction.n_modes`` (at least 1).
    """
    n_modes = max(config.analysis.n_modes, config.carbody.reduction.n_modes, 1)
    return dataclasses.replace(config, analysis=dataclasses.replace(config.analysis,
                                                                    n_modes=n_modes))


def with_fe_carbody(config):
    """The config with ``vehicle.carbody.modes: fe`` (the FE body drives the vehicle)."""
    carbody = dataclasses.replace(config.vehicle.carbody, modes="fe")
    return dataclasses.replace(config, vehicle=dataclasses.replace(config.vehicle,
                                                                   carbody=carbody))


def carbody_digest(config):
    """sha256 of the config's ``carbody`` section without ``reduction``: what sets its modes."""
    carbody = config_to_dict(config)["carbody"]
    carbody.pop("reduction", None)
    return hashlib.sha256(json.dumps(carbody, sort_keys=True).encode()).hexdigest()


def reduction_source(config, model):
    """Provenance written to the manifest: model kind, size, length and the carbody's hash."""
    return {"model": config.carbody.model, "config": str(config.source),
            "carbody_sha256": carbody_digest(config), "length": float(config.carbody.length),
            "n_dof": int(model.K.shape[0])}


def reduce_config(config, analysis=None, device_x=None):
    """Solve (unless ``analysis`` is given) and reduce the configured carbody.

    Parameters
    ----------
    config : studies.config.Config
    analysis : studies.models.modes.ModalAnalysis, optional
        Its modes must include those that ``carbody.reduction`` keeps.
    device_x : sequence of float, m, optional

    Returns
    -------
    body : reduction.export.ReducedBody
    analysis : studies.models.modes.ModalAnalysis
    """
    # imported here: studies.models.modes imports the model
    from .modes import modal_analysis, require_no_mechanism

    r = config.carbody.reduction
    if analysis is None:
        analysis = modal_analysis(solve_config(config))
    require_no_mechanism(analysis.modes)
    points = attachment_points(config, device_x)
    try:
        residual = residual_basis(analysis.model, analysis.modes, points,
                                  shift_hz=r.residual_shift_hz) \
            if r.residual_modes else None
        body = reduce_body(analysis.model, analysis.modes, points,
                           kept_modes(config, analysis.modes), damping_function(config),
                           residual=residual, node_shapes=r.node_shapes,
                           source=reduction_source(config, analysis.model))
    except ValueError as e:  # a patch without enough nodes
        raise ConfigError(f"carbody.reduction: {e}") from e
    if residual is not None:
        warn_residual_in_band(body.frequency_hz[len(body.frequency_hz) - residual_count(body):],
                              config.response.band_hz)
    return body, analysis


def residual_count(body):
    """Number of residual-flexibility modes in a reduced body (by label)."""
    return sum(1 for label in body.labels if label.startswith("residual flexibility"))


def warn_residual_in_band(frequency_hz, band_hz):
    """Log a warning when re-solved residual modes fall inside the response band."""
    inside = [f for f in frequency_hz if f <= band_hz[1]]
    if inside:
        log.warning("%d residual-flexibility mode(s) at %.1f-%.1f Hz lie inside the response band "
                    "(up to %g Hz): there they resonate like modes of their own and the static "
                    "correction becomes approximate; keep more modes or narrow "
                    "response.band_hz (docs/reduction.md)", len(inside), min(inside),
                    max(inside), band_hz[1])


def reduction_file(config):
    """``carbody.reduction.file`` resolved against the config's folder, or None."""
    name = config.carbody.reduction.file
    return config_path(config, name) if name else None


POINT_TOLERANCE = 1e-3  # m: a point of the file is the configuration's within 1 mm


def check_reduced_for(config, body, device_x=None):
    """Raise ConfigError unless a reduced body read from a file belongs to the configuration.

    Its ``source.length`` must be ``carbody.length``, its ``source.carbody_sha256`` the
    configuration's (:func:`carbody_digest`), and
    every seat, hanger and user point of the configuration must be in the file, at its
    position within :data:`POINT_TOLERANCE`.
    """
    key = "carbody.reduction.file"
    length = config.carbody.length
    got_length = (body.source or {}).get("length")
    if not isinstance(got_length, int | float) or abs(got_length - length) > 1e-9 * length:
        raise ConfigError(f"{key}: the reduced body is {got_length!r} m long, carbody.length is "
                          f"{length:g} m")
    expected, got = carbody_digest(config), (body.source or {}).get("carbody_sha256")
    if got != expected:
        raise ConfigError(f"{key}: reduced from another body (carbody_sha256 {str(got)[:12]}..., "
                          f"this configuration's {expected[:12]}...); reduce this configuration "
                          "again (carbody reduce CONFIG --out FILE)")
    n = mechanism_count(body.frequency_hz)
    if n:
        raise ConfigError(f"{key}: {n} mode(s) below {ZERO_FREQUENCY_HZ:g} Hz: the body it was "
                          "reduced from is a mechanism")
    where = dict(zip(body.point_names, body.point_positions, strict=True))
    for point in attachment_points(config, device_x):
        if point.name.startswith("floor_"):
            continue
        if point.name not in where:
            raise ConfigError(f"{key}: the file has no point {point.name!r} (it has "
                              f"{', '.join(body.point_names[:6])}...); reduce again")
        moved = float(np.linalg.norm(where[point.name] - np.asarray(point.position)))
        if moved > POINT_TOLERANCE:
            raise ConfigError(f"{key}: point {point.name!r} is at "
                              f"{np.round(where[point.name], 4).tolist()} m in the file, "
                              f"{np.round(point.position, 4).tolist()} m in the configuration "
                              f"({moved:.3g} m apart); reduce again")


def fe_reduced_body(config, device_x=None):
    """The reduced body that ``vehicle.carbody.modes: fe`` uses: read from the file or solved.

    A file is checked for belonging to the configuration (:func:`check_reduced_for`).
    """
    path = reduction_file(config)
    if path is not None:
        try:
            body = read_reduced(path)
        except ReducedFileError as e:
            raise ConfigError(f"carbody.reduction.file: {e}") from e
        check_reduced_for(config, body, device_x)
        return body
    return reduce_config(config, device_x=device_x)[0]


def format_reduction_table(body):
    """Plain-text table of the modes of a reduced body and its vertical motion at the seats."""
    seats = [k for k, n in enumerate(body.point_names) if n.startswith("secondary_")]
    head = "  ".join(f"{body.point_names[k][10:]:>9}" for k in seats)
    lines = [f"{body.n_modes} modes, {len(body.point_names)} attachment points, "
             f"mass {body.mass:.1f} kg, normalisation: {body.normalisation}",
             f"{'#':>3} {'f (Hz)':>9} {'zeta':>7}  {'label':<36}  uz at seats: {head}"]
    for i in range(body.n_modes):
        uz = "  ".join(f"{body.point_shapes[k, 2, i]:9.2e}" for k in seats)
        label = body.labels[i] if body.labels else ""
        lines.append(f"{i + 1:>3} {body.frequency_hz[i]:9.3f} {body.damping_ratio[i]:7.4f}  "
                     f"{label:<36}  {' ' * 13}{uz}")
    return "\n".join(lines)

