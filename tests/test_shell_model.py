"""Shell carbody models: the assembled box tube against its equivalent beam; mixed meshes.

A long thin-walled box tube bends and twists like a beam; the shorter it is, the more shear
lag and section distortion separate it from the beam. Reference: the Timoshenko frequency
equation (fem.closed_forms) with the thin-walled section's EI, kappa G A, mass and rotary
inertia (fem.section_properties), and Saint-Venant torsion f = (1 / 2L) sqrt(GJ / I_p) with
Bredt's GJ. Open tubes (no end walls, whose mass at the ends would lower the bending
frequencies by a few per cent), free warping.

Mixed quad/triangle meshes: both elements carry the same drilling penalty
``alpha G t_m int (rz - omega)^2 dA / 2`` (fem/shell_quad.py, fem/shell_triangle.py), so a
drilling rotation without displacement stores the same energy per unit area in either; a
mixed mesh keeps the rigid-body modes, and its frequencies lie between those of the all-quad
and the all-triangle meshes of the same nodes and converge with them.
"""

from dataclasses import replace

import numpy as np
import pytest

from fem.eigen import free_free_modes
from fem.plate_meshes import rectangle_quads
from fem.properties import plate_section
from fem.section_properties import thin_walled_section
from fem.shell import shell_model
from fem.shell_carbody import extruded_carbody
from fem.shell_labels import SHELL_KINDS, shell_energy_shares, shell_mode_labels
from fem.shell_mesh import ShellMesh, mesh_area, split_quads
from fem.timoshenko_closed_forms import timoshenko_frequencies

E, NU, RHO, T = 70e9, 0.33, 2700.0, 0.02
WIDTH, HEIGHT = 0.5, 0.7


def tube(length, element_size=0.1):
    mesh = extruded_carbody(length, WIDTH, HEIGHT, element_size=element_size)
    section = plate_section(E, NU, RHO, T)
    return shell_model(mesh, {g: section for g in mesh.group_names})


def equivalent_beam():
    corners = [(-WIDTH / 2, -HEIGHT / 2), (WIDTH / 2, -HEIGHT / 2), (WIDTH / 2, HEIGHT / 2),
               (-WIDTH / 2, HEIGHT / 2)]
    return thin_walled_section(np.array(corners), T, E, NU, RHO)


def first_of_kind(model, modes, kind, share=0.8):
    shares = shell_energy_shares(model.nodes, modes.shapes, model.M.diagonal()[0::6])
    column = shares[:, SHELL_KINDS.index(kind)]
    assert np.any(column > share), f"no {kind} mode among the {len(modes.omega)} computed"
    return modes.frequency_hz[int(np.argmax(column > share))]


def test_rigid_body_modes_and_mass_of_the_assembled_tube():
    model = tube(3.0)
    R = model.rigid_body_modes()
    K = model.K
    assert np.linalg.norm(K @ R) <= 1e-10 * np.sqrt((K.data**2).sum()) * np.linalg.norm(R)
    mass, centre, _ = model.mass_properties()
    # the consistent mass integrates rho t over the surface exactly
    assert mass == pytest.approx(RHO * T * sum(mesh_area(model.mesh).values()), rel=1e-12)
    np.testing.assert_allclose(centre, [1.5, 0.0, HEIGHT / 2], atol=1e-9)  # floor at z = 0


def test_long_tubes_bend_like_their_equivalent_timoshenko_beam():
    beam = equivalent_beam()
    errors = []
    for length in (5.0, 10.0, 20.0):
        model = tube(length)
        modes = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=12)
        f_shell = first_of_kind(model, modes, "vertical bending")
        f_beam = timoshenko_frequencies(
            1, length, beam.EI_vertical, beam.shear_stiffness_vertical, beam.mass_per_length,
            beam.rotary_inertia_vertical)[0] / (2 * np.pi)
        errors.append(abs(f_shell / f_beam - 1))
    # measured 4.7 %, 0.19 %, 0.03 %: shear lag and section distortion fade with length
    assert errors[0] > errors[1] > errors[2], errors
    assert errors[2] < 1e-3, errors


def test_long_tubes_twist_like_saint_venant():
    beam = equivalent_beam()
    errors = []
    for length in (20.0, 40.0):
        model = tube(length)
        modes = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=10)
        f_shell = first_of_kind(model, modes, "torsion", share=0.5)
        errors.append(abs(f_shell / (np.sqrt(beam.GJ / beam.polar_inertia) / (2 * length)) - 1))
    # without diaphragms torsion couples with racking (section distortion), whose frequency
    # does not fall with length: measured 5.4 % at 20 m, 0.67 % at 40 m
    assert errors[0] > errors[1], errors
    assert errors[1] < 0.01, errors


def test_shell_labels_name_the_beam_like_modes_of_a_long_tube():
    model = tube(20.0)
    modes = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=4)
    labels = shell_mode_labels(model.nodes, modes.shapes, model.M.diagonal()[0::6])
    # the section is wider in z (0.7 m) than in y (0.5 m): lateral bending comes first
    assert labels[0].startswith("1st lateral bending")
    assert any(label.startswith("1st vertical bending") for label in labels)


# ---------------------------------------------------------------- mixed quad/triangle meshes


def with_triangles(mesh, split):
    """``mesh`` with the quads where ``split`` is true cut into two triangles each."""
    return replace(mesh, quads=mesh.quads[~split], quad_groups=mesh.quad_groups[~split],
                   triangles=np.concatenate([mesh.triangles, split_quads(mesh.quads[split])]),
                   triangle_groups=np.concatenate([mesh.triangle_groups,
                                                   np.repeat(mesh.quad_groups[split], 2)]))


def tilted_plate(split):
    """A 2 m x 1 m plate of 4 x 2 quads in a general plane; its unit normal."""
    nodes, quads = rectangle_quads(2.0, 1.0, 4, 2)
    Q, _ = np.linalg.qr(np.random.default_rng(8).standard_normal((3, 3)))
    Q *= np.sign(np.linalg.det(Q))
    mesh = ShellMesh(nodes @ Q.T + np.array([0.4, -0.3, 0.2]), quads, np.zeros((0, 3), int),
                     np.zeros(len(quads), int), np.zeros(0, int), ("plate",))
    return with_triangles(mesh, split(mesh.nodes[quads].mean(axis=1) @ Q)), Q[:, 2]


PLATE_SPLITS = {  # which quads (by their centroid in the plate's own axes) become triangles
    "quads": lambda c: np.zeros(len(c), bool),
    "triangles": lambda c: np.ones(len(c), bool),
    "mixed": lambda c: c[:, 0] > 1.0,
}


@pytest.mark.parametrize("drilling", [1e-4, 1e-3, 1e-1])
@pytest.mark.parametrize("split", list(PLATE_SPLITS))
def test_drilling_energy_per_unit_area_is_the_same_in_quads_and_triangles(split, drilling):
    mesh, normal = tilted_plate(PLATE_SPLITS[split])
    nu, t, area, rz = 0.3, 0.01, 2.0, 1e-3
    model = shell_model(mesh, {"plate": plate_section(E, nu, RHO, t)}, drilling=drilling)
    d = np.zeros((len(mesh.nodes), 6))
    d[:, 3:] = rz * normal  # the same drilling rotation at every node, no displacement
    d = d.ravel()
    # Reference: the penalty's definition. No membrane strain (u = v = 0, so omega = 0), no
    # bending, rz uniform: energy alpha G t_m rz^2 / 2 per unit area, G = E / (2 (1 + nu)),
    # for either element. Both rules integrate a constant exactly: round-off only (1e-12).
    expected = 0.5 * drilling * E / (2 * (1 + nu)) * t * rz**2 * area
    assert 0.5 * d @ (model.K @ d) == pytest.approx(expected, rel=1e-12)


def test_in_plane_rigid_rotation_of_a_mixed_plate_has_no_energy():
    mesh, normal = tilted_plate(PLATE_SPLITS["mixed"])
    assert len(mesh.quads) and len(mesh.triangles)
    model = shell_model(mesh, {"plate": plate_section(E, NU, RHO, T)})
    theta, centre = 1e-3, mesh.nodes.mean(axis=0)
    d = np.hstack([np.cross(theta * normal, mesh.nodes - centre),
                   np.tile(theta * normal, (len(mesh.nodes), 1))]).ravel()
    K = model.K
    # Rotation about the plate's normal: rz = omega in every element, no strain; exact up to
    # round-off (measured ~1e-16 of |K| |d|).
    assert np.linalg.norm(K @ d) <= 1e-10 * np.sqrt((K.data**2).sum()) * np.linalg.norm(d)


@pytest.fixture(scope="module")
def tube_variants():
    """Elastic frequencies (Hz) of a 3 m open tube: all quads, half split, all triangles."""
    frequencies = {}
    for size in (0.1, 0.05):
        mesh = extruded_carbody(3.0, WIDTH, HEIGHT, element_size=size)
        x = mesh.nodes[mesh.quads].mean(axis=1)[:, 0]
        section = {g: plate_section(E, NU, RHO, T) for g in mesh.group_names}
        for name, split in (("quads", np.zeros(len(x), bool)), ("mixed", x > 1.5),
                            ("triangles", np.ones(len(x), bool))):
            model = shell_model(with_triangles(mesh, split), section)
            modes = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=10)
            assert modes.n_rigid == 6
            frequencies[name, size] = modes.frequency_hz
    return frequencies


def test_mixed_tube_keeps_the_rigid_body_modes():
    mesh = extruded_carbody(3.0, WIDTH, HEIGHT, element_size=0.1, end_walls=True)
    mixed = with_triangles(mesh, mesh.nodes[mesh.quads].mean(axis=1)[:, 0] > 1.5)
    model = shell_model(mixed, {g: plate_section(E, NU, RHO, T) for g in mesh.group_names})
    K, R = model.K, model.rigid_body_modes()
    # Folds (90 degree corners, end walls) couple drilling and bending of neighbours, across
    # the quad/triangle boundary too: exact up to round-off.
    assert np.linalg.norm(K @ R) <= 1e-10 * np.sqrt((K.data**2).sum()) * np.linalg.norm(R)


def test_mixed_tube_frequencies_lie_between_the_quad_and_triangle_meshes(tube_variants):
    f = tube_variants
    quads, mixed, triangles = f["quads", 0.1], f["mixed", 0.1], f["triangles", 0.1]
    # The two element families discretise the same shell with different O(h^2) errors; a
    # mesh using each on half the body has a Rayleigh quotient in between. Measured at
    # h = 0.1 m: mixed / quads - 1 = -1.07 ... +0.19 %, triangles / quads - 1 = -1.9 ...
    # +0.35 %, every mixed value between. 1e-3 of slack covers the modes (6) whose two
    # bounds lie within 0.05 % of each other.
    low, high = np.minimum(quads, triangles), np.maximum(quads, triangles)
    assert np.all((mixed >= low * (1 - 1e-3)) & (mixed <= high * (1 + 1e-3))), (
        (mixed / quads - 1) * 100, (triangles / quads - 1) * 100)
    # ... and the mixed mesh converges to the all-quad one: the largest difference falls
    # from 1.07 % (h = 0.1 m) to 0.29 % (h = 0.05 m), about 4 x for the O(h^2) of both
    # elements. Tolerance: below 1.5 % and 0.4 %, and a fall by at least 2.5 x.
    coarse = np.max(np.abs(mixed / quads - 1))
    fine = np.max(np.abs(f["mixed", 0.05] / f["quads", 0.05] - 1))
    assert coarse < 0.015 and fine < 0.004 and coarse > 2.5 * fine, (coarse, fine)
