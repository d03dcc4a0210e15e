"""What the viewer draws: the nodes, triangles or lines and the shapes of the modes to show.

A :class:`ModeSet` comes from a modal analysis (:func:`mode_set_from_analysis`), from a reduced
body's exchange file with node shapes (:func:`mode_set_from_reduced`) or from a configuration
(:func:`load_mode_set`: its reduction file where it exists, else a fresh analysis);
:func:`select_modes` turns the 1-based ``--mode`` numbers into indices.
"""

import logging
from dataclasses import dataclass

import numpy as np

from ..config import source_label
from ..errors import UserError
from .geometry import split_quads

__all__ = ["ModeSet", "default_mode", "load_mode_set", "mode_set_from_analysis",
           "mode_set_from_reduced", "select_modes"]

log = logging.getLogger(__name__)


# ---------------------------------------------------------------- what to draw
@dataclass(frozen=True)
class ModeSet:
    """Mode shapes at the nodes of a body, with what to draw them on.

    Attributes
    ----------
    nodes : (n_nodes, 3) float, m
    node_shapes : (n_nodes, 6, n_modes) float
        ux, uy, uz (m) and rx, ry, rz (rad) per unit modal coordinate.
    frequency_hz : (n_modes,) float, Hz
    labels : tuple of str
        One per mode (``""`` where unknown).
    triangles : (n_triangles, 3) int
        Shell faces, quads already split; may be empty.
    lines : (n_lines, 2) int
        Beam elements, drawn as a swept box when there are no triangles; may be empty.
    section : (float, float), m
        Width and height of the box drawn along ``lines``.
    source : str
        Where the modes come from, for the page title.
    """

    nodes: np.ndarray
    node_shapes: np.ndarray
    frequency_hz: np.ndarray
    labels: tuple
    triangles: np.ndarray
    lines: np.ndarray
    section: tuple
    source: str


def _connectivity(value, k):
    return np.zeros((0, k), np.int64) if value is None else np.asarray(value, np.int64)


def _section(config):
    beam = config.carbody.beam
    return (float(beam.section_width), float(beam.section_height))


def mode_set_from_analysis(result):
    """The modes of a :func:`studies.models.modes.modal_analysis` result.

    Parameters
    ----------
    result : studies.models.modes.ModalAnalysis

    Returns
    -------
    ModeSet
        Beam models give ``lines`` (their elements), shell and mesh models ``triangles``
        (quads split); ring-frame beams of shells lie on the shell and are not drawn.
    """
    mesh, modes = result.model.mesh, result.modes
    nodes = np.asarray(mesh.nodes, float)
    n_modes = modes.shapes.shape[1]
    labels = tuple(modes.labels) or ("",) * n_modes
    if hasattr(mesh, "quads"):
        triangles = np.concatenate([split_quads(mesh.quads), _connectivity(mesh.triangles, 3)])
        lines = _connectivity(None, 2)
    else:
        triangles, lines = _connectivity(None, 3), _connectivity(mesh.elements, 2)
    return ModeSet(nodes, modes.shapes.reshape(len(nodes), 6, n_modes), modes.frequency_hz,
                   labels, triangles, lines, _section(result.config),
                   f"{source_label(result.config.source)} ({result.config.carbody.model})")


def mode_set_from_reduced(body, section, source="reduced body"):
    """The modes of a reduced-body exchange file (``reduction.export.ReducedBody``).

    Draws the file's ``triangles``, else its ``lines``; a file with neither but with collinear
    nodes (a beam body) is drawn as a chain of its nodes in order.

    Parameters
    ----------
    body : reduction.export.ReducedBody
        With ``nodes`` and ``node_shapes``.
    section : (float, float), m
        Box section drawn along lines.
    source : str

    Returns
    -------
    ModeSet

    Raises
    ------
    studies.errors.UserError
        No node shapes, or nothing to draw them on.
    """
    nodes, shapes = body.nodes, body.node_shapes
    if nodes is None or shapes is None:
        raise UserError(f"{source}: the reduced-body file has no nodes/node_shapes to draw")
    nodes, shapes = np.asarray(nodes, float), np.asarray(shapes, float)
    frequency_hz = np.asarray(body.frequency_hz, float)
    labels = tuple(body.labels or ("",) * len(frequency_hz))
    triangles = _connectivity(body.triangles, 3)
    lines = _connectivity(body.lines, 2)
    expected = (len(nodes), 6, len(frequency_hz))
    if shapes.shape != expected or len(labels) != len(frequency_hz):
        raise UserError(f"{source}: node_shapes has shape {shapes.shape}, expected "
                          f"{expected}, and {len(labels)} labels for {expected[2]} modes")
    for name, connectivity in (("triangles", triangles), ("lines", lines)):
        if len(connectivity) and not 0 <= connectivity.min() <= connectivity.max() < len(nodes):
            raise UserError(f"{source}: {name} refer to nodes outside 0 .. {len(nodes) - 1}")
    if not len(triangles) and not len(lines):
        if not _collinear(nodes):
            raise UserError(f"{source}: the reduced-body file has no triangles or lines "
                              "to draw its nodes with (write it with the mesh connectivity)")
        lines = np.column_stack([np.arange(len(nodes) - 1), np.arange(1, len(nodes))])
    return ModeSet(nodes, shapes, frequency_hz, labels, triangles, lines, tuple(section), source)


def _collinear(nodes):
    if len(nodes) < 2:
        return False
    centred = nodes - nodes.mean(axis=0)
    s = np.linalg.svd(centred, compute_uv=False)
    return bool(s[0] > 0 and s[1] <= 1e-9 * s[0])


def _reduction_file(config):
    """The configured reduction file if it exists yet (else the modes are solved)."""
    from ..models.reduced_body import reduction_file

    path = reduction_file(config)
    if path is None:
        return None
    if any((path.parent / (path.name + suffix)).is_file() for suffix in ("", ".yaml", ".npz")):
        return path
    log.info("carbody.reduction.file %s does not exist yet: solving the modes", path)
    return None


def load_mode_set(config):
    """The modes to draw: from the configured reduction file if it has node shapes, else solved.

    Parameters
    ----------
    config : studies.config.Config

    Returns
    -------
    ModeSet
    """
    path = _reduction_file(config)
    if path is not None:
        from reduction.export import ReducedFileError, read_reduced

        try:
            body = read_reduced(path)
        except ReducedFileError as e:
            raise UserError(f"carbody.reduction.file: {e}") from e
        if body.node_shapes is not None:
            return mode_set_from_reduced(body, _section(config), f"{path.name} (reduced)")
        log.warning("%s has no node shapes: solving the modes instead", path)
    from ..models.modes import modal_analysis

    return mode_set_from_analysis(modal_analysis(config))


def default_mode(labels):
    """1-based number of the first mode labelled vertical bending, else 1."""
    return next((i + 1 for i, label in enumerate(labels) if "vertical bending" in label), 1)


def select_modes(labels, requested):
    """0-based indices of the requested 1-based elastic modes, in order, without repeats.

    Raises
    ------
    studies.errors.UserError
        A number outside 1 .. ``len(labels)``.
    """
    if not requested:
        return [default_mode(labels) - 1]
    n = len(labels)
    for number in requested:
        if not 1 <= number <= n:
            raise UserError(f"--mode {number}: the body has {n} elastic modes "
                              f"(analysis.n_modes), allowed 1 to {n}")
    return list(dict.fromkeys(number - 1 for number in requested))
