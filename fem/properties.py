"""Beam section properties: stiffnesses and inertias per unit length.

A :class:`BeamSection` holds either scalars (a uniform beam) or arrays of one value per element.
"Vertical" refers to bending in the local x-z plane (about local y), "lateral" to bending in the
local x-y plane (about local z); see :mod:`fem.frames`.
"""

from dataclasses import dataclass, fields

import numpy as np

__all__ = [
    "BeamSection",
    "ShellSection",
    "box_frame_section",
    "general_beam_section",
    "interpolate_sections",
    "plate_section",
    "thin_walled_box_inertias",
]


@dataclass(frozen=True)
class BeamSection:
    """Rigidities and inertias of a beam section (scalars or one value per element).

    Attributes
    ----------
    EA : float or (n_elements,), N
        Axial rigidity.
    EI_vertical, EI_lateral : float or (n_elements,), N m^2
        Bending rigidities in the x-z and x-y planes.
    GJ : float or (n_elements,), N m^2
        Torsional rigidity.
    mass_per_length : float or (n_elements,), kg/m
    polar_inertia : float or (n_elements,), kg m
        Mass moment of inertia per unit length about the beam axis.
    shear_stiffness_vertical, shear_stiffness_lateral : float or (n_elements,), N
        Shear rigidities kappa G A for shear in the x-z and x-y planes (Timoshenko only);
        ``inf`` means no shear deformation.
    rotary_inertia_vertical, rotary_inertia_lateral : float or (n_elements,), kg m
        Mass moments of inertia per unit length about local y and local z (Timoshenko only).
    """

    EA: np.ndarray
    EI_vertical: np.ndarray
    EI_lateral: np.ndarray
    GJ: np.ndarray
    mass_per_length: np.ndarray
    polar_inertia: np.ndarray
    shear_stiffness_vertical: np.ndarray = np.inf
    shear_stiffness_lateral: np.ndarray = np.inf
    rotary_inertia_vertical: np.ndarray = 0.0
    rotary_inertia_lateral: np.ndarray = 0.0

    def broadcast(self, n_elements):
        """Return a copy with every property an array of length ``n_elements``."""
        values = {
            f.name: np.broadcast_to(np.asarray(getattr(self, f.name), float), (n_elements,)).copy()
            for f in fields(self)
        }
        return BeamSection(**values)


def thin_walled_box_inertias(mass_per_length, width, height):
    r"""Mass moments of inertia per length of a thin-walled rectangular tube of uniform wall.

    The mass is spread evenly along the perimeter of a ``width`` x ``height`` rectangle.

    .. math::
        J_x = \frac{m}{w+h}\left[\frac{w^3+h^3}{12} + \frac{w h (w+h)}{4}\right],\quad
        J_y = \frac{m}{2(w+h)}\left(\frac{w h^2}{2} + \frac{h^3}{6}\right),\quad
        J_z = \frac{m}{2(w+h)}\left(\frac{h w^2}{2} + \frac{w^3}{6}\right)

    Parameters
    ----------
    mass_per_length : float or array, kg/m
    width, height : float, m
        Mid-wall width (along y) and height (along z).

    Returns
    -------
    polar, vertical, lateral : float or array, kg m
        About the beam axis (x), about y (vertical bending), about z (lateral bending).
    """
    m, w, h = mass_per_length, width, height
    polar = m / (w + h) * ((w**3 + h**3) / 12.0 + w * h * (w + h) / 4.0)
    vertical = m / (2.0 * (w + h)) * (w * h**2 / 2.0 + h**3 / 6.0)
    lateral = m / (2.0 * (w + h)) * (h * w**2 / 2.0 + w**3 / 6.0)
    return polar, vertical, lateral


def interpolate_sections(x_stations, stations, x):
    """Evaluate a table of sections at given axial positions.

    Properties vary linearly between stations and are constant beyond the first and last one.

    Parameters
    ----------
    x_stations : (n_stations,) float, m
        Strictly increasing axial positions of the table rows.
    stations : BeamSection
        Properties with arrays of length ``n_stations``.
    x : (n,) float, m
        Where to evaluate, e.g. the element midpoints.

    Returns
    -------
    BeamSection
        Properties with arrays of length ``n``.
    """
    x_stations = np.asarray(x_stations, float)
    if np.any(np.diff(x_stations) <= 0.0):
        raise ValueError("section stations must be strictly increasing in x")
    table = stations.broadcast(len(x_stations))
    x = np.asarray(x, float)

    def evaluate(values):
        if np.all(values == values[0]):  # also keeps a uniform inf (no shear deformation) exact
            return np.full(x.shape, values[0])
        return np.interp(x, x_stations, values)

    return BeamSection(**{f.name: evaluate(getattr(table, f.name)) for f in fields(table)})


@dataclass(frozen=True)
class ShellSection:
    """Properties of shell elements (scalars, or one value per element).

    A solid plate has all thicknesses equal. A double-skin extruded panel (two skins of
    thickness ``t_s`` at distance ``h``, a light core) is modelled by choosing them apart:
    membrane ``2 t_s``, bending ``t_b`` with ``t_b^3 / 12 = 2 t_s (h/2)^2`` (the skins' own
    bending neglected), shear as the core's webs carry it.

    Attributes
    ----------
    E : float or (n_elements,), Pa
    nu : float or (n_elements,)
    membrane_thickness : float or (n_elements,), m
        In-plane rigidity ``E t / (1 - nu^2)``.
    bending_thickness : float or (n_elements,), m
        Bending rigidity ``E t_b^3 / (12 (1 - nu^2))``.
    shear_thickness : float or (n_elements,), m
        Transverse shear rigidity ``kappa G t_s`` with kappa = 5/6.
    mass_per_area : float or (n_elements,), kg/m^2
        Structural plus non-structural mass.
    rotary_inertia_per_area : float or (n_elements,), kg
        Mass moment of inertia per area for the rotations (``rho t^3 / 12`` for a plate).
    """

    E: np.ndarray
    nu: np.ndarray
    membrane_thickness: np.ndarray
    bending_thickness: np.ndarray
    shear_thickness: np.ndarray
    mass_per_area: np.ndarray
    rotary_inertia_per_area: np.ndarray

    def broadcast(self, n_elements):
        """Return a copy with every property an array of length ``n_elements``."""
        values = {
            f.name: np.broadcast_to(np.asarray(getattr(self, f.name), float), (n_elements,)).copy()
            for f in fields(self)
        }
        return ShellSection(**values)


def box_frame_section(E, nu, rho, depth, width, thickness):
    r"""Beam section of a ring frame: a thin-walled rectangular tube.

    ``depth`` (m) lies in the ring plane, normal to the skin; ``width`` (m) along the body
    axis; ``thickness`` (m) the wall. For a frame element whose local z axis is the body axis
    (fem.frames with ``v_ref`` along x), bending in the ring plane (the frame resisting
    racking) is the "lateral" bending of :class:`BeamSection`, bending along the body the
    "vertical" one. Shear deformation is neglected (Euler-Bernoulli frames).

    .. math:: A = 2 t (b + d),\quad I_{ring} = \frac{t d^2 (d + 3 b)}{6},\quad
              I_{axial} = \frac{t b^2 (b + 3 d)}{6},\quad J = \frac{2 t b^2 d^2}{b + d}

    Returns
    -------
    BeamSection
    """
    d, b, t = depth, width, thickness
    area = 2.0 * t * (b + d)
    i_ring = t * d**2 * (d + 3.0 * b) / 6.0
    i_axial = t * b**2 * (b + 3.0 * d) / 6.0
    torsion = 2.0 * t * b**2 * d**2 / (b + d)
    G = E / (2.0 * (1.0 + nu))
    return BeamSection(
        EA=E * area, EI_vertical=E * i_axial, EI_lateral=E * i_ring, GJ=G * torsion,
        mass_per_length=rho * area, polar_inertia=rho * (i_ring + i_axial),
    )


def general_beam_section(E, G, rho, area, I_vertical, I_lateral, torsion,
                         nonstructural_mass_per_length=0.0):
    """Beam section from its area (m^2), second moments (m^4) and torsion constant (m^4).

    ``I_vertical`` is about the local y axis (bending in the local x-z plane), ``I_lateral``
    about local z; the polar mass inertia is ``rho (I_vertical + I_lateral)`` (the section's
    polar moment about its centroid). ``nonstructural_mass_per_length`` (kg/m) adds to the mass.
    """
    return BeamSection(
        EA=E * area, EI_vertical=E * I_vertical, EI_lateral=E * I_lateral, GJ=G * torsion,
        mass_per_length=rho * area + nonstructural_mass_per_length,
        polar_inertia=rho * (I_vertical + I_lateral),
    )


def plate_section(E, nu, rho, thickness, nonstructural_mass_per_area=0.0):
    """Section of a homogeneous plate of one thickness (m), with optional added mass (kg/m^2)."""
    return ShellSection(
        E=E,
        nu=nu,
        membrane_thickness=thickness,
        bending_thickness=thickness,
        shear_thickness=thickness,
        mass_per_area=rho * thickness + nonstructural_mass_per_area,
        rotary_inertia_per_area=rho * thickness**3 / 12.0,
    )
