"""From a configuration to the description of a shell carbody (``carbody.model: shell``, ``mesh``).

Body axis: every shell body lies along x from 0 to ``carbody.length`` (x = 0 leads), as the
vehicle, its attachment points and the point masses expect. The parametric body is generated
that way. An imported mesh is shifted along x so that its smallest x is 0 (y and z are kept),
and its length is its extent along x, which
:func:`studies.config.mesh_file.mesh_body_length` sets as ``carbody.length`` when the
configuration is read.
"""

import dataclasses
import logging

import numpy as np

from fem.description import MeshDescription, ShellDescription
from fem.properties import ShellSection, box_frame_section, plate_section
from fem.shell_underframe import box_member_section, flange_cap_section
from fem.shell_underframe import member_section as fem_member_section

from ..config.mesh_file import LENGTH_TOLERANCE, configured_mesh, mesh_extent
from ..config.shell import PANEL_GROUPS, UNDERFRAME_MEMBERS, layout_arguments
from ..errors import ConfigError

__all__ = ["deck_description", "member_section", "mesh_description", "panel_half_depth",
           "shell_description", "shell_sections", "underframe_spec"]

log = logging.getLogger(__name__)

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


def panel_half_depth(shell, group):
    """Distance (m) from a panel's mid-surface to its faces: where a stiffener's flange sits.

    Half the double-skin depth (``core_depth / 2 + skin_thickness / 2``: the skins'
    mid-planes are ``core_depth`` apart), or half the solid thickness.
    """
    if shell.double_skin is None:
        return 0.5 * getattr(shell.thickness, group)
    return 0.5 * (shell.double_skin.core_depth + shell.double_skin.skin_thickness)


def member_section(shell, member):
    """The BeamSection of an underframe member (studies.config.shell.MemberConfig).

    A ``plates`` member's beams are its flange (fem.shell_underframe.flange_cap_section).
    """
    m = shell.material
    if member.model == "plates":
        return flange_cap_section(m.E, m.nu, m.rho, member.width, member.flange_thickness)
    if member.properties is None:
        return box_member_section(m.E, m.nu, m.rho, member.depth, member.width,
                                  member.web_thickness, member.flange_thickness)
    p = member.properties
    return fem_member_section(m.E, m.nu, m.rho, p.area, p.I_vertical, p.I_lateral, p.J,
                              p.shear_area_vertical, p.shear_area_lateral)


def member_eccentricity(shell, member):
    """The member's ``eccentricity``, or half the floor's depth plus half its own (m)."""
    if member.eccentricity is not None:
        return member.eccentricity
    return panel_half_depth(shell, "floor") + 0.5 * member.depth


def underframe_spec(shell, layout):
    """The underframe of a shell config as fem.shell_underframe takes it, and its sections.

    Parameters
    ----------
    shell : studies.config.shell.ShellConfig
    layout : dict or None
        ``layout_arguments(shell, length)["underframe"]``: placement and models.

    Returns
    -------
    spec : dict or None
        ``layout`` with each member's eccentricity (or web height) resolved.
    sections : dict of str to fem.properties.BeamSection
        By member name (fem.shell_underframe.MEMBER_NAMES).
    webs : dict of str to fem.properties.ShellSection
        The web of each ``plates`` member, by member name (its face group).
    """
    if layout is None:
        return None, {}, {}
    spec, sections, webs = {}, {}, {}
    m = shell.material
    for key, entry in layout.items():
        member, name = getattr(shell.underframe, key), UNDERFRAME_MEMBERS[key]
        e = member_eccentricity(shell, member)
        if member.model == "plates":
            spec[key] = {**entry, "web_height": e + 0.5 * member.depth}
            webs[name] = plate_section(m.E, m.nu, m.rho, member.web_thickness)
        else:
            spec[key] = {**entry, "eccentricity": e}
        sections[name] = member_section(shell, member)
    return spec, sections, webs


def shell_sections(shell, nonstructural_mass_per_area=None):
    """One :class:`ShellSection` per panel group (floor, side, roof, end).

    Parameters
    ----------
    shell : studies.config.shell.ShellConfig
    nonstructural_mass_per_area : float, kg/m^2, optional
        Overrides ``shell.nonstructural_mass``.
    """
    nsm = shell.nonstructural_mass if nonstructural_mass_per_area is None else (
        nonstructural_mass_per_area)
    return {g: _panel_section(shell, g, nsm) for g in PANEL_GROUPS}


def shell_description(config):
    """The description of a configuration's parametric shell body (``carbody.model: shell``).

    With ``total_mass`` the non-structural mass per area is set, when the model is built, so
    that the body, its equipment (``carbody.point_masses``, on patches of nodes) included,
    weighs that much.

    Returns
    -------
    fem.description.ShellDescription
    """
    body, shell = config.carbody, config.carbody.shell
    layout = layout_arguments(shell, body.length)
    frame = frames = None
    if shell.frames is not None:
        f, m = shell.frames, shell.material
        frame = box_frame_section(m.E, m.nu, m.rho, f.depth, f.width, f.thickness)
        eccentricity = f.eccentricity if f.eccentricity is not None else (
            panel_half_depth(shell, "side") + 0.5 * f.depth)
        frames = {**layout["frames"], "eccentricity": eccentricity}
    underframe, member_sections, webs = underframe_spec(shell, layout["underframe"])
    return ShellDescription(
        length=body.length, width=shell.width, height=shell.height,
        sections={**shell_sections(shell), **webs}, corner_radius=shell.corner_radius,
        element_size=shell.element_size, end_walls=shell.end_walls,
        windows=layout["windows"], doors=layout["doors"],
        frames=frames, frame_section=frame, underframe=underframe,
        member_sections=member_sections, point_masses=body.point_masses,
        total_mass=shell.total_mass,
        nonstructural_mass_per_area=shell.nonstructural_mass)


def mesh_description(config):
    """The description of an imported surface mesh body (``carbody.model: mesh``).

    Nodes keep the file's order; vertices no face uses are dropped (they would carry no
    stiffness), which keeps the order of the others. The mesh is shifted along x so that it
    starts at x = 0 (module docstring); ``carbody.length`` must be its extent (it is, for a
    configuration read by :func:`studies.config.parse_config`, unless the file changed since).

    Returns
    -------
    fem.description.MeshDescription
    """
    mc = config.carbody.mesh
    mesh, path = configured_mesh(config)
    x_min, x_max = mesh_extent(mesh)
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
    return MeshDescription(mesh, sections, config.carbody.point_masses)


def deck_description(config):
    """The description of an FE deck body (``carbody.model: deck``, fem.inp_reader).

    The deck's sections, materials and lumped masses as read; ``carbody.point_masses`` are
    added. Shifted along x to start at x = 0, like an imported mesh.

    Returns
    -------
    fem.description.MeshDescription
    """
    from ..config.deck_file import configured_deck

    deck, path = configured_deck(config)
    mesh = deck.mesh
    x_min, x_max = mesh_extent(mesh)
    length = config.carbody.length
    if abs((x_max - x_min) - length) > LENGTH_TOLERANCE * length:
        raise ConfigError(f"carbody.length: {length!r} m, but the deck {path.name} spans "
                          f"{x_max - x_min:.9g} m along x (parse_config sets it; the file may "
                          f"have changed since)")
    if x_min != 0.0:
        log.info("%s: deck shifted by %g m along x to start at x = 0", path.name, -x_min)
        mesh = dataclasses.replace(mesh, nodes=mesh.nodes - np.array([x_min, 0.0, 0.0]))
    return MeshDescription(mesh, deck.sections, config.carbody.point_masses, deck.node_masses,
                           deck.beam_section, deck.beam_orientation)
