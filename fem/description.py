"""What a carbody is, as one frozen description, and the one call that builds its FE model.

Three kinds of body, each a frozen dataclass of plain numbers, sections and arrays:

- :class:`BeamDescription`: a straight beam (Euler-Bernoulli or Timoshenko), uniform or with
  properties interpolated between stations, with point masses;
- :class:`ShellDescription`: the parametric extruded shell body of :mod:`fem.shell_carbody`
  (section, openings, end walls, ring frames), one shell section per panel group, equipment
  spread over node patches, and optionally the total mass the body must weigh;
- :class:`MeshDescription`: an imported surface mesh with one section per face group.

:func:`carbody_model` turns any of them into the model (:class:`fem.carbody.BeamModel` or
:class:`fem.shell.ShellModel`) whose ``K`` and ``M`` the eigen solver takes. A configuration
layer builds the description once; the FE code never sees a configuration.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .carbody import PointMass, beam_carbody
from .eigen import available_solver
from .memory import check_solve_memory
from .properties import BeamSection, ShellSection
from .shell_mesh import ShellMesh

__all__ = ["BeamDescription", "MeshDescription", "ShellDescription", "TotalMassError",
           "carbody_model", "member_beam_sections", "shell_total_mass"]


class TotalMassError(ValueError):
    """A shell body's ``total_mass`` below what its structure and equipment weigh."""


@dataclass(frozen=True)
class BeamDescription:
    """A beam carbody along x from 0 to ``length``.

    Attributes
    ----------
    length : float, m
    elements : int
    section : fem.properties.BeamSection
        Scalars for a uniform beam; arrays over ``station_x`` otherwise.
    theory : {"euler-bernoulli", "timoshenko"}
    point_masses : tuple of fem.carbody.PointMass
    station_x : (n_stations,) float, m, optional
    """

    length: float
    elements: int
    section: BeamSection
    theory: str = "euler-bernoulli"
    point_masses: tuple[PointMass, ...] = ()
    station_x: np.ndarray | None = None


@dataclass(frozen=True)
class ShellDescription:
    """The parametric shell carbody of :func:`fem.shell_carbody.extruded_carbody`.

    Attributes
    ----------
    length, width, height, corner_radius, element_size : float, m
    end_walls : bool
    windows, doors : dict, optional
        Opening rows (keys of ``fem.shell_carbody.OPENING_KEYS``).
    frames : dict, optional
        Ring-frame stations (``spacing``, ``first_x``) and the frames' ``eccentricity``.
    underframe : dict, optional
        Sole bars, bolsters, cross-members, stringers (fem.shell_underframe).
    sections : dict of str to fem.properties.ShellSection
        One per panel group (floor, side, roof, end), non-structural mass included, and one
        per underframe member modelled as plates (its web, named as the member).
    frame_section : fem.properties.BeamSection, optional
        Required with ``frames``.
    member_sections : dict of str to fem.properties.BeamSection
        The section of each underframe member kind present (names of
        ``fem.shell_underframe.MEMBER_NAMES``).
    point_masses : tuple of fem.carbody.PointMass
        Equipment, each spread over the nodes within its ``patch_radius``.
    total_mass : float, kg, optional
        The mass the body, equipment included, must have: the difference to the mass of
        ``sections``, frames and equipment is spread uniformly over the panels (floor, side,
        roof, end walls; not over plate webs of the underframe).
    nonstructural_mass_per_area : float, kg/m^2
        The part of every section's ``mass_per_area`` that is not structure (for the message
        when the structure alone is heavier than ``total_mass``).
    """

    length: float
    width: float
    height: float
    sections: dict[str, ShellSection]
    corner_radius: float = 0.0
    element_size: float = 0.25
    end_walls: bool = False
    windows: dict | None = None
    doors: dict | None = None
    frames: dict | None = None
    frame_section: BeamSection | None = None
    underframe: dict | None = None
    member_sections: dict[str, BeamSection] = dataclasses.field(default_factory=dict)
    point_masses: tuple[PointMass, ...] = ()
    total_mass: float | None = None
    nonstructural_mass_per_area: float = 0.0


@dataclass(frozen=True)
class MeshDescription:
    """An imported surface mesh or FE deck, along x from 0, with one shell section per group.

    Attributes
    ----------
    mesh : fem.shell_mesh.ShellMesh
    sections : dict of str to fem.properties.ShellSection
        One per name of ``mesh.group_names``.
    point_masses : tuple of fem.carbody.PointMass
    node_masses : (n_nodes,) float, kg, optional
        Lumped translational masses at the nodes (a deck's ``*MASS``).
    beam_section : fem.properties.BeamSection, optional
        Of the mesh's beams, one value per beam (a deck's beam elements).
    beam_orientation : (n_beams, 3) float, optional
        Their reference vectors (fem.shell.shell_model).
    """

    mesh: ShellMesh
    sections: dict[str, ShellSection]
    point_masses: tuple[PointMass, ...] = ()
    node_masses: np.ndarray | None = None
    beam_section: BeamSection | None = None
    beam_orientation: np.ndarray | None = None


def member_beam_sections(mesh, member_sections):
    """Section and reference vector of every beam of a mesh, from one section per member kind.

    Ring frames (member "frame") bend with their local z along the body (fem.shell.shell_model);
    every other member (underframe) with its local z vertical, so that its ``EI_vertical`` is
    the vertical bending.

    Parameters
    ----------
    mesh : fem.shell_mesh.ShellMesh
    member_sections : dict of str to fem.properties.BeamSection
        Scalar sections by member name (``mesh.member_names``).

    Returns
    -------
    section : fem.properties.BeamSection
        One value per beam.
    orientation : (n_beams, 3) float
    """
    used = [mesh.member_names[i] for i in np.unique(mesh.beam_members)]
    missing = [name for name in used if member_sections.get(name) is None]
    if missing:
        raise ValueError(f"no beam section for member(s) {missing}")
    names = mesh.member_names
    table = {f.name: np.array([float(getattr(member_sections[n], f.name)) if n in used else 0.0
                               for n in names]) for f in dataclasses.fields(BeamSection)}
    section = BeamSection(**{k: v[mesh.beam_members] for k, v in table.items()})
    frame = np.array([n == "frame" for n in names])[mesh.beam_members]
    orientation = np.where(frame[:, None], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])
    return section, orientation


def shell_total_mass(mesh, sections, frame_section=None, point_masses=()):
    """Mass of a shell body: its panels, beams and equipment, kg.

    Parameters
    ----------
    mesh : fem.shell_mesh.ShellMesh
    sections : dict of str to fem.properties.ShellSection
    frame_section : fem.properties.BeamSection, optional
        Of the beams: scalars or one value per beam.
    point_masses : sequence of fem.carbody.PointMass

    Returns
    -------
    mass : float, kg
    area : float, m^2
        The shell area the panels cover.
    """
    from .shell_mesh import mesh_area

    area = mesh_area(mesh)
    mass = sum(sections[g].mass_per_area * a for g, a in area.items())
    mass += sum(p.mass for p in point_masses)
    if frame_section is not None and len(mesh.beams):
        lengths = np.linalg.norm(np.diff(mesh.nodes[mesh.beams], axis=1)[:, 0], axis=1)
        mass += float(np.sum(frame_section.mass_per_length * lengths))
    return mass, sum(area.values())


def _shell_mesh(d):
    from .shell_carbody import extruded_carbody

    return extruded_carbody(d.length, d.width, d.height, corner_radius=d.corner_radius,
                            element_size=d.element_size, end_walls=d.end_walls,
                            windows=d.windows, doors=d.doors, frames=d.frames,
                            underframe=d.underframe)


def _beams(d, mesh):
    """(section, orientation) of the beams of a parametric shell body, or (None, None)."""
    if len(mesh.beams) == 0:
        return None, None
    return member_beam_sections(mesh, {"frame": d.frame_section, **d.member_sections})


def _to_total_mass(d, mesh, beam_section):
    """The sections of ``d`` with the non-structural mass that gives ``d.total_mass``."""
    from .shell_carbody import GROUP_NAMES
    from .shell_mesh import mesh_area

    mass, _ = shell_total_mass(mesh, d.sections, beam_section, d.point_masses)
    area = sum(a for g, a in mesh_area(mesh).items() if g in GROUP_NAMES)
    structural = mass - d.nonstructural_mass_per_area * area
    nonstructural = (d.total_mass - structural) / area
    if nonstructural < 0:
        raise TotalMassError(f"total_mass: the structure alone weighs {structural:.0f} kg, more "
                             f"than {d.total_mass:.0f} kg")
    extra = nonstructural - d.nonstructural_mass_per_area
    return {g: dataclasses.replace(s, mass_per_area=s.mass_per_area + extra)
            if g in GROUP_NAMES else s for g, s in d.sections.items()}


def carbody_model(description, n_modes=None, solver="auto"):
    """The FE model of a carbody description: one call from description to K and M.

    Parameters
    ----------
    description : BeamDescription, ShellDescription or MeshDescription
    n_modes : int, optional
        The elastic modes that will be computed. Given, a shell model whose free-free solve
        (by ``solver``) would not fit in the memory available is refused after meshing,
        before anything is assembled (:func:`fem.memory.check_solve_memory`).
    solver : str
        See :func:`fem.eigen.available_solver`.

    Returns
    -------
    fem.carbody.BeamModel or fem.shell.ShellModel

    Raises
    ------
    TotalMassError
        A ``total_mass`` lighter than the structure and its equipment.
    fem.memory.SolveMemoryError
        With ``n_modes``: a shell model too large for the machine's memory.
    ValueError
        A description of no known kind.
    """
    from .shell import patch_masses, shell_model

    def check_memory(mesh):
        if n_modes is not None:
            check_solve_memory(6 * len(mesh.nodes), available_solver(solver), n_modes)

    d = description
    if isinstance(d, BeamDescription):
        return beam_carbody(d.length, d.elements, d.section, theory=d.theory,
                            point_masses=d.point_masses, station_x=d.station_x)
    if isinstance(d, ShellDescription):
        mesh = _shell_mesh(d)
        check_memory(mesh)
        beam_section, orientation = _beams(d, mesh)
        sections = d.sections if d.total_mass is None else _to_total_mass(d, mesh, beam_section)
        equipment = patch_masses(mesh.nodes, d.point_masses) if d.point_masses else None
        return shell_model(mesh, sections, equipment, frame_section=beam_section,
                           beam_orientation=orientation)
    if isinstance(d, MeshDescription):
        check_memory(d.mesh)
        equipment = patch_masses(d.mesh.nodes, d.point_masses) if d.point_masses else None
        if d.node_masses is not None:
            equipment = d.node_masses if equipment is None else equipment + d.node_masses
        return shell_model(d.mesh, d.sections, equipment, frame_section=d.beam_section,
                           beam_orientation=d.beam_orientation)
    raise ValueError(f"not a carbody description: {type(d).__name__}")

