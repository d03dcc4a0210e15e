"""The surface mesh of ``carbody.model: mesh``: read once, its extent along x is the body length.

An imported mesh lies along x; :func:`mesh_body_length` sets ``carbody.length`` to its extent
when the configuration is read, and refuses a ``carbody.length`` given in the file that differs
from it. The model builder (:mod:`studies.models.shell`) reads the mesh through the same cache.
"""

import dataclasses
import functools
import logging
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from .schema import config_path

__all__ = ["LENGTH_TOLERANCE", "body_length_from_extent", "configured_mesh", "mesh_body_length",
           "mesh_extent", "warn_parts"]

log = logging.getLogger(__name__)

# Relative agreement asked of a carbody.length given for a mesh body with the mesh's extent:
# coordinates printed to 7 significant digits (float32 STL, many OBJ writers) are exact to
# about 5e-8 of their size, so 1e-6 accepts a length copied from the mesh and refuses any other.
LENGTH_TOLERANCE = 1e-6


@functools.lru_cache(maxsize=4)
def _read_mesh(path, merge_vertices, _stamp):
    """The mesh of a file without its unused vertices (cached on path, options, mtime, size)."""
    from fem.mesh_import import read_surface_mesh
    from fem.shell_mesh import check_mesh_quality, remove_unused_nodes

    try:
        mesh = remove_unused_nodes(read_surface_mesh(path, merge_vertices=merge_vertices))[0]
        check_mesh_quality(mesh, Path(path).name)
    except ValueError as e:
        raise ConfigError(f"carbody.mesh.file: {e}") from e
    warn_parts(mesh, Path(path).name, "" if merge_vertices else
               "; an STL needs carbody.mesh.merge_vertices: true")
    return mesh


def warn_parts(mesh, name, hint=""):
    """Log one warning if the mesh falls into several parts (the body is then a mechanism)."""
    from fem.shell_mesh import connected_parts

    n_parts, sizes = connected_parts(mesh)
    if n_parts > 1:
        log.warning("%s: %d parts that share no node (elements per part: %s%s): modes reports "
                    "their zero-frequency modes, the coupling studies refuse the body%s", name,
                    n_parts, ", ".join(map(str, sizes[:5])), ", ..." if n_parts > 5 else "",
                    hint)


def configured_mesh(config):
    """The mesh of ``carbody.mesh.file`` as read (unused vertices dropped) and its path.

    Parameters
    ----------
    config : studies.config.Config

    Returns
    -------
    mesh : fem.shell_mesh.ShellMesh
    path : pathlib.Path

    Raises
    ------
    ConfigError
        If no file is given or it cannot be read as a surface mesh.
    """
    mc = config.carbody.mesh
    if not mc.file:
        raise ConfigError("carbody.mesh.file: required for carbody.model: mesh, got ''")
    path = Path(config_path(config, mc.file))
    try:
        stat = path.stat()
        stamp = (stat.st_mtime_ns, stat.st_size)
    except OSError:
        stamp = None  # read_surface_mesh reports the missing file
    return _read_mesh(str(path), mc.merge_vertices, stamp), path


def mesh_extent(mesh):
    """Smallest and largest x of the mesh's nodes, m."""
    x = np.asarray(mesh.nodes, float)[:, 0]
    return float(x.min()), float(x.max())


def mesh_body_length(config, length_given):
    """The configuration of a mesh body with ``carbody.length`` set to the mesh's x extent.

    Parameters
    ----------
    config : studies.config.Config
        With ``carbody.model: mesh``.
    length_given : bool
        Whether the file sets ``carbody.length``; if so it must equal the extent to
        :data:`LENGTH_TOLERANCE` (relative).

    Returns
    -------
    studies.config.Config

    Raises
    ------
    ConfigError
        If the mesh cannot be read, or the given length is not the mesh's.
    """
    mesh, path = configured_mesh(config)
    return body_length_from_extent(config, length_given, mesh, f"the mesh in {path.name}",
                                   "mesh")


def body_length_from_extent(config, length_given, mesh, what, model):
    """``config`` with ``carbody.length`` set to the x extent of an imported ``mesh``.

    ``what`` names the mesh in messages (``"the mesh in plate.obj"``), ``model`` is the
    ``carbody.model`` whose file it is (``mesh`` or ``deck``).
    """
    x_min, x_max = mesh_extent(mesh)
    extent = x_max - x_min
    if not extent > 0.0:
        raise ConfigError(f"carbody.{model}.file: {what} has no extent along x "
                          f"(every node at x = {x_min:g} m); the body axis is x")
    given = config.carbody.length
    if length_given and abs(given - extent) > LENGTH_TOLERANCE * extent:
        raise ConfigError(
            f"carbody.length: {given!r} m, but {what} spans {extent:.9g} m "
            f"along x (x = {x_min:.9g} to {x_max:.9g} m); leave carbody.length out for "
            f"carbody.model: {model} (it is the {model}'s extent) or give {extent:.9g}")
    body = dataclasses.replace(config.carbody, length=extent)
    return dataclasses.replace(config, carbody=body)
