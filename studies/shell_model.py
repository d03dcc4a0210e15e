"""From a validated configuration to the shell carbody model (``carbody.model: shell``, ``mesh``).

Body axis: every shell body lies along x from 0 to ``carbody.length`` (x = 0 leads), as the
vehicle, its attachment points and the point masses expect. The parametric body is generated
that way. An imported mesh is shifted along x so that its smallest x is 0 (y and z are kept),
and its length is its extent along x: :func:`mesh_body_length` sets ``carbody.length`` to it
when the configuration is read, and refuses a ``carbody.length`` given in the file that
differs from it.
"""

import dataclasses
import functools
import logging
from pathlib import Path

import numpy as np

from fem.properties import ShellSection, box_frame_section, plate_section

from .schema import ConfigError, config_path
from .shell_config import PANEL_GROUPS

__all__ = ["shell_sections", "build_shell_model", "build_mesh_model", "mesh_body_length",
           "LENGTH_TOLERANCE"]

log = logging.getLogger(__name__)

# Relative agreement asked of a carbody.length given for a mesh body with the mesh's extent:
# coordinates printed to 7 significant digits (float32 STL, many OBJ writers) are exact to
# about 5e-8 of their size, so 1e-6 accepts a length copied from the mesh and refuses any other.
LENGTH_TOLERANCE = 1e-6


def _panel_section(shell, group, nonstructural):
    material = shell.material
    t = getattr(shell.thickness, group)
    if shell.double_skin is None:
        return plate_section(material.E, material.nu, material.rho, t, nonstructural)
    ds = shell.double_skin
    membrane = 2.0 * ds.skin_thickness
    bending = (12.0 * 2.0 * ds.skin_thickness * (ds.core_depth / 2.0) ** 2) ** (1.0 / 3.0)
    mass = material.rho * membrane * (1.0 + ds.web_fraction) + nonstructural
    return ShellSection(
        E=material.E,
        nu=material.nu,
        membrane_thickness=membrane,
        bending_thickness=bending,
        shear_thickness=ds.web_fraction * membrane,
        mass_per_area=mass,
        rotary_inertia_per_area=material.rho * membrane * (ds.core_depth / 2.0) ** 2,
    )


def shell_sections(shell, nonstructural_mass_per_area=None):
    """One :class:`ShellSection` per panel group (floor, side, roof, end).

    Parameters
    ----------
    shell : studies.shell_config.ShellConfig
    nonstructural_mass_per_area : float, kg/m^2, optional
        Overrides ``shell.nonstructural_mass``.
    """
    nsm = shell.nonstructural_mass if nonstructural_mass_per_area is None else (
        nonstructural_mass_per_area)
    return {g: _panel_section(shell, g, nsm) for g in PANEL_GROUPS}


def _openings(o):
    if o is None:
        return None
    return {"count": o.count, "width": o.width, "height": o.height, "sill": o.sill,
            "sides": o.sides, "first_x": o.first_x, "pitch": o.pitch}


def build_shell_model(config):
    """The shell carbody of a configuration: mesh, sections, K and M.

    With ``total_mass`` the non-structural mass per area is set so that the body, its
    equipment (``carbody.point_masses``, on patches of nodes) included, weighs that much
    (error if the structure and equipment alone are heavier).

    Returns
    -------
    fem.shell.ShellModel
    """
    from fem.shell import shell_model
    from fem.shell_carbody import extruded_carbody, mesh_area

    body, shell = config.carbody, config.carbody.shell
    mesh = extruded_carbody(
        body.length, shell.width, shell.height, corner_radius=shell.corner_radius,
        element_size=shell.element_size, end_walls=shell.end_walls,
        windows=_openings(shell.windows), doors=_openings(shell.doors),
        frames=None if shell.frames is None else {"spacing": shell.frames.spacing,
                                                  "first_x": shell.frames.first_x},
    )
    frame = None
    if shell.frames is not None:
        f, m = shell.frames, shell.material
        frame = box_frame_section(m.E, m.nu, m.rho, f.depth, f.width, f.thickness)
    sections = shell_sections(shell)
    if shell.total_mass is not None:
        area = mesh_area(mesh)
        structural = sum(
            sections[g].mass_per_area * a for g, a in area.items()
        ) - shell.nonstructural_mass * sum(area.values())
        structural += sum(p.mass for p in body.point_masses)  # equipment counts too
        if frame is not None:
            structural += frame.mass_per_length * np.sum(
                np.linalg.norm(np.diff(mesh.nodes[mesh.beams], axis=1)[:, 0], axis=1))
        nsm = (shell.total_mass - structural) / sum(area.values())
        if nsm < 0:
            raise ConfigError(
                f"carbody.shell.total_mass: the structure alone weighs {structural:.0f} kg, "
                f"more than {shell.total_mass:.0f} kg"
            )
        sections = shell_sections(shell, nsm)
    return shell_model(mesh, sections, _equipment(mesh, body.point_masses),
                       frame_section=frame)


def _equipment(mesh, point_masses):
    from fem.shell import patch_masses

    return patch_masses(mesh.nodes, point_masses) if point_masses else None


@functools.lru_cache(maxsize=4)
def _read_mesh(path, merge_vertices, _stamp):
    """The mesh of a file without its unused vertices (cached on path, options, mtime, size)."""
    from fem.mesh_import import read_surface_mesh
    from fem.shell_mesh import remove_unused_nodes

    try:
        mesh = read_surface_mesh(path, merge_vertices=merge_vertices)
    except ValueError as e:
        raise ConfigError(f"carbody.mesh.file: {e}") from e
    return remove_unused_nodes(mesh)[0]


def _mesh_of(config):
    """The mesh of ``carbody.mesh.file`` as read (unused vertices dropped) and its path."""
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


def _extent(mesh):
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
    mesh, path = _mesh_of(config)
    x_min, x_max = _extent(mesh)
    extent = x_max - x_min
    if not extent > 0.0:
        raise ConfigError(f"carbody.mesh.file: the mesh in {path.name} has no extent along x "
                          f"(every node at x = {x_min:g} m); the body axis is x")
    given = config.carbody.length
    if length_given and abs(given - extent) > LENGTH_TOLERANCE * extent:
        raise ConfigError(
            f"carbody.length: {given!r} m, but the mesh in {path.name} spans {extent:.9g} m "
            f"along x (x = {x_min:.9g} to {x_max:.9g} m); leave carbody.length out for "
            f"carbody.model: mesh (it is the mesh's extent) or give {extent:.9g}")
    body = dataclasses.replace(config.carbody, length=extent)
    return dataclasses.replace(config, carbody=body)


def build_mesh_model(config):
    """The shell model of an imported surface mesh (``carbody.model: mesh``).

    Nodes keep the file's order; vertices no face uses are dropped (they would carry no
    stiffness), which keeps the order of the others. The mesh is shifted along x so that it
    starts at x = 0 (module docstring); ``carbody.length`` must be its extent (it is, for a
    configuration read by :func:`studies.config.parse_config`, unless the file changed since).

    Returns
    -------
    fem.shell.ShellModel
    """
    from fem.shell import shell_model

    mc = config.carbody.mesh
    mesh, path = _mesh_of(config)
    x_min, x_max = _extent(mesh)
    length = config.carbody.length
    if abs((x_max - x_min) - length) > LENGTH_TOLERANCE * length:
        raise ConfigError(f"carbody.length: {length!r} m, but the mesh in {path.name} spans "
                          f"{x_max - x_min:.9g} m along x; a mesh body's length is its extent "
                          "(parse_config sets it; the file may have changed since)")
    if x_min != 0.0:
        log.info("%s: mesh shifted by %g m along x to start at x = 0", path.name, -x_min)
        mesh = dataclasses.replace(mesh, nodes=mesh.nodes - np.array([x_min, 0.0, 0.0]))
    listed = {g.name: g for g in mc.groups}
    unknown = sorted(set(listed) - set(mesh.group_names))
    if unknown:
        raise ConfigError(f"carbody.mesh.groups: no face group {unknown[0]!r} in {path.name}; "
                          f"groups: {', '.join(mesh.group_names)}")
    m = mc.material
    sections = {}
    for name in mesh.group_names:
        g = listed.get(name)
        t = g.thickness if g else mc.thickness
        nsm = g.nonstructural_mass if g else mc.nonstructural_mass
        sections[name] = plate_section(m.E, m.nu, m.rho, t, nsm)
    return shell_model(mesh, sections, _equipment(mesh, config.carbody.point_masses))
