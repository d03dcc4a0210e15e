"""One carbody description, one call: fem.description.carbody_model against its parts.

The beam body must be the very matrices of fem.carbody.beam_carbody (the same call, so exact);
a shell body with a total mass must weigh that mass by its assembled mass matrix (the rigid
translation u^T M u, independent of the formula that set the added mass), and refuse a total
below its structure.
"""

import numpy as np
import pytest

from fem.carbody import PointMass, beam_carbody
from fem.description import (
    BeamDescription,
    MeshDescription,
    ShellDescription,
    TotalMassError,
    carbody_model,
    shell_total_mass,
)
from fem.properties import BeamSection, plate_section
from fem.shell_carbody import extruded_carbody

STEEL = dict(E=2.1e11, nu=0.3, rho=7850.0)
SECTION = BeamSection(EI_vertical=2.18e9, EI_lateral=6e9, GJ=3e9, EA=5e9,
                      mass_per_length=1061.0, polar_inertia=2000.0)


def _panels(thickness=0.004, nonstructural=0.0):
    return {g: plate_section(**STEEL, thickness=thickness,
                             nonstructural_mass_per_area=nonstructural)
            for g in ("floor", "side", "roof", "end")}


def _shell(**extra):
    return ShellDescription(length=6.0, width=2.0, height=2.0, sections=_panels(),
                            element_size=0.5, end_walls=True, **extra)


def test_a_beam_description_builds_the_beam_carbody():
    masses = (PointMass(x=3.0, mass=500.0),)
    model = carbody_model(BeamDescription(24.5, 40, SECTION, "timoshenko", masses))
    reference = beam_carbody(24.5, 40, SECTION, theory="timoshenko", point_masses=masses)
    assert (model.K != reference.K).nnz == 0 and (model.M != reference.M).nnz == 0


def test_a_shell_with_a_total_mass_weighs_it():
    # the assembled M, moved rigidly by 1 m along z, gives the total mass (kg): the added
    # non-structural mass was spread by area, the check reads the mass matrix; rounding only
    equipment = (PointMass(x=2.0, mass=600.0, patch_radius=0.5),)
    model = carbody_model(_shell(point_masses=equipment, total_mass=3000.0))
    u = np.zeros(model.K.shape[0])
    u[2::6] = 1.0
    assert u @ (model.M @ u) == pytest.approx(3000.0, rel=1e-12)


def test_shell_total_mass_adds_panels_and_equipment():
    # a closed 6 x 2 x 2 m box of 4 mm steel: area 2 (6 * 2) * 2 + 2 * 4 = 56 m^2, so
    # 56 * 0.004 * 7850 = 1758.4 kg, plus 600 kg of equipment; exact to rounding
    mesh = extruded_carbody(6.0, 2.0, 2.0, element_size=0.5, end_walls=True)
    mass, area = shell_total_mass(mesh, _panels(), point_masses=(PointMass(x=2.0, mass=600.0),))
    assert area == pytest.approx(56.0, rel=1e-12)
    assert mass == pytest.approx(1758.4 + 600.0, rel=1e-12)


def test_a_total_mass_below_the_structure_is_refused():
    with pytest.raises(TotalMassError, match="total_mass: the structure alone weighs 1758 kg"):
        carbody_model(_shell(total_mass=1000.0))


def test_a_mesh_description_builds_its_shell_model():
    mesh = extruded_carbody(6.0, 2.0, 2.0, element_size=0.5)
    model = carbody_model(MeshDescription(mesh, {g: _panels()["side"] for g in mesh.group_names}))
    assert model.K.shape == (6 * len(mesh.nodes),) * 2


def test_anything_else_is_not_a_description():
    with pytest.raises(ValueError, match="not a carbody description: dict"):
        carbody_model({"length": 24.5})
