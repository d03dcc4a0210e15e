"""Eccentric beam members of the shell model: an offset sole bar alone, and a beam under a plate.

Underframe members and ring frames are beams whose axis lies off the shell nodes, rigidly
linked to them (fem.shell.offset_beam_matrices). Two textbook checks:

1. A sole bar alone, a free-free beam whose nodes lie ``e`` above its axis: a rigid offset of
   every node changes neither its free-free bending frequencies, the Euler-Bernoulli closed
   form ``omega_k = lambda_k^2 / L^2 sqrt(EI / m)`` (fem.closed_forms), nor its six rigid-body
   modes.
2. A box beam welded under a plate strip (the beam's axis ``e`` below the plate's
   mid-surface): the pair bends as one composite section, with the stiffness of the
   transformed section about its neutral axis,
   ``EI = E (I_p + A_p z_p^2 + I_b + A_b z_b^2)``, ``z`` from the neutral axis
   ``z_n = -A_b e / (A_p + A_b)``. With the beam on the nodes (no offset) the section is only
   ``E (I_p + I_b)``: 2.5 times softer here.

3. The same strip with the member as plates (fem.shell_underframe.web_plates): a web of shell
   quads hanging ``d`` below the strip's centre line, its flange a beam cap on the web's
   lower edge. The strip, web and flange bend as the transformed I section, now with the
   web's shear: the reference is the Timoshenko closed form (fem.timoshenko_closed_forms)
   with ``kappa G A = G d t_w``, the web carrying the shear.

Poisson's ratio is 0 in the composite checks, so that the narrow strip's stiffness along its
length is ``E t b`` with no plate/beam ambiguity; the shear stiffnesses are infinite because
the closed forms are Euler-Bernoulli.
"""

import dataclasses

import numpy as np
import pytest

from fem.closed_forms import euler_bernoulli_frequencies
from fem.eigen import free_free_modes
from fem.plate_meshes import rectangle_quads
from fem.properties import plate_section
from fem.rigid_body import rigid_body_modes
from fem.shell import offset_beam_matrices, shell_model
from fem.shell_mesh import ShellMesh
from fem.shell_underframe import box_member_section, flange_cap_section, web_plates
from fem.timoshenko_closed_forms import timoshenko_frequencies

E, RHO = 70.0e9, 2700.0


def euler_bernoulli(section):
    """The section without shear deformation and rotary inertia (the closed forms' beam)."""
    return dataclasses.replace(section, shear_stiffness_vertical=np.inf,
                               shear_stiffness_lateral=np.inf, rotary_inertia_vertical=0.0,
                               rotary_inertia_lateral=0.0)


def beam_line(length, n, offset):
    nodes = np.column_stack([np.linspace(0.0, length, n + 1), np.zeros(n + 1), np.zeros(n + 1)])
    beams = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    return ShellMesh(nodes=nodes, quads=np.zeros((0, 4)), triangles=np.zeros((0, 3)),
                     quad_groups=[], triangle_groups=[], group_names=("floor",), beams=beams,
                     beam_groups=np.zeros(n), beam_offsets=np.tile(offset, (n, 1)))


def test_offset_matrices_move_the_beam_end_rigidly():
    # u_end = u + theta x d: a unit rotation about x of the nodes moves an end at d = -e z
    # by e along y, which is what T.T @ K @ T must store energy for
    rng = np.random.default_rng(1)
    A = rng.standard_normal((1, 12, 12))
    d = np.array([[0.1, -0.2, -0.3]])
    T = np.eye(12)
    skew = np.array([[0, -d[0, 2], d[0, 1]], [d[0, 2], 0, -d[0, 0]], [-d[0, 1], d[0, 0], 0]])
    T[0:3, 3:6] = T[6:9, 9:12] = -skew
    assert np.allclose(offset_beam_matrices(A, d)[0], T.T @ A[0] @ T, rtol=1e-14, atol=1e-14)
    assert offset_beam_matrices(A, np.zeros((1, 3))) is A


def test_an_offset_sole_bar_alone_has_the_euler_bernoulli_frequencies():
    length, n, e = 24.5, 60, 0.2
    section = euler_bernoulli(box_member_section(E, 0.33, RHO, 0.24, 0.12, 0.006, 0.008))
    mesh = beam_line(length, n, [0.0, 0.0, -e])
    model = shell_model(mesh, {}, frame_section=section, beam_orientation=[0.0, 0.0, 1.0])
    R = rigid_body_modes(mesh.nodes, model.mass_properties()[1])
    # the six rigid-body motions of the nodes store no energy through the offset links
    assert np.linalg.norm(model.K @ R) <= 1e-9 * abs(model.K).max() * np.linalg.norm(R)
    modes = free_free_modes(model.K, model.M, R, n_modes=8)
    f = np.sort(modes.frequency_hz)
    vertical = euler_bernoulli_frequencies(3, length, section.EI_vertical,
                                           section.mass_per_length) / (2 * np.pi)
    lateral = euler_bernoulli_frequencies(3, length, section.EI_lateral,
                                          section.mass_per_length) / (2 * np.pi)

    def nearest(target):
        return f[np.argmin(np.abs(f - target))]

    # cubic Hermite elements converge as h^4: 60 elements leave < 1e-7 on these modes
    for target in (*vertical, *lateral):
        assert nearest(target) == pytest.approx(target, rel=1e-6)


def composite_strip(offset_e, n_x=40, n_y=4):
    length, b, t = 8.0, 0.4, 0.01
    nodes, quads = rectangle_quads(length, b, n_x, n_y)
    centre = np.flatnonzero(np.isclose(nodes[:, 1], 0.5 * b))
    centre = centre[np.argsort(nodes[centre, 0])]
    beams = np.column_stack([centre[:-1], centre[1:]])
    mesh = ShellMesh(nodes=nodes, quads=quads, triangles=np.zeros((0, 3)),
                     quad_groups=np.zeros(len(quads)), triangle_groups=[],
                     group_names=("floor",), beams=beams, beam_groups=np.zeros(len(beams)),
                     beam_offsets=np.tile([0.0, 0.0, -offset_e], (len(beams), 1)))
    member = euler_bernoulli(box_member_section(E, 0.0, RHO, 0.1, 0.06, 0.004, 0.004))
    model = shell_model(mesh, {"floor": plate_section(E, 0.0, RHO, t)}, frame_section=member,
                        beam_orientation=[0.0, 0.0, 1.0])
    R = rigid_body_modes(nodes, model.mass_properties()[1])
    modes = free_free_modes(model.K, model.M, R, n_modes=6)
    a_p, i_p = b * t, b * t**3 / 12.0
    a_b, i_b = member.EA / E, member.EI_vertical / E
    z_n = -a_b * offset_e / (a_p + a_b)
    ei = E * (i_p + a_p * z_n**2 + i_b + a_b * (offset_e + z_n) ** 2)
    mass = RHO * a_p + member.mass_per_length
    reference = euler_bernoulli_frequencies(1, length, ei, mass)[0] / (2 * np.pi)
    return modes.frequency_hz, reference, E * (i_p + i_b), mass, length


def test_a_beam_welded_under_a_plate_bends_with_the_composite_section():
    e = 0.005 + 0.05  # half the plate plus half the box depth
    f, reference, _, _, _ = composite_strip(e)
    # the first vertical bending mode: the mode nearest to the reference; the remaining
    # difference is the rotary inertia of the deep section, which the Euler-Bernoulli closed
    # form leaves out ((lambda r / L)^2 ~ 1e-3 for r ~ 0.04 m), and the strip's lateral
    # bending modes lie far from it
    nearest = f[np.argmin(np.abs(f - reference))]
    assert nearest == pytest.approx(reference, rel=2e-3)  # measured -7.3e-4


def test_without_the_offset_the_section_is_much_softer():
    f, _, ei_centred, mass, length = composite_strip(0.0)
    centred = euler_bernoulli_frequencies(1, length, ei_centred, mass)[0] / (2 * np.pi)
    nearest = f[np.argmin(np.abs(f - centred))]
    assert nearest == pytest.approx(centred, rel=2e-3)
    composite = composite_strip(0.055)[1]
    assert (composite / centred) ** 2 > 2.5  # the stiffness ratio of the two sections


def test_a_plate_web_and_flange_under_a_plate_bend_as_the_i_section():
    length, b, t = 8.0, 0.4, 0.01  # the strip: the upper flange
    d, t_w, b_c, t_c = 0.1, 0.004, 0.06, 0.006  # web depth and thickness, lower flange
    nodes, quads = rectangle_quads(length, b, 40, 4)
    centre = np.flatnonzero(np.isclose(nodes[:, 1], 0.5 * b))
    centre = centre[np.argsort(nodes[centre, 0])]
    web_nodes, web_quads, _, caps, _ = web_plates(nodes, [centre], [d], [0.0, 0.05, d], 1e-9)
    assert len(web_nodes) == 2 * len(centre) and len(web_quads) == 2 * (len(centre) - 1)
    mesh = ShellMesh(nodes=np.concatenate([nodes, web_nodes]),
                     quads=np.concatenate([quads, web_quads]), triangles=np.zeros((0, 3)),
                     quad_groups=np.repeat([0, 1], [len(quads), len(web_quads)]),
                     triangle_groups=[], group_names=("floor", "web"), beams=caps,
                     beam_groups=np.zeros(len(caps)))
    cap = flange_cap_section(E, 0.0, RHO, b_c, t_c)
    model = shell_model(mesh, {"floor": plate_section(E, 0.0, RHO, t),
                               "web": plate_section(E, 0.0, RHO, t_w)},
                        frame_section=cap, beam_orientation=[0.0, 0.0, 1.0])
    R = rigid_body_modes(mesh.nodes, model.mass_properties()[1])
    f = free_free_modes(model.K, model.M, R, n_modes=8).frequency_hz
    # the transformed section about its neutral axis (z up, the strip at z = 0)
    parts = [(b * t, 0.0, b * t**3 / 12), (d * t_w, -d / 2, t_w * d**3 / 12),
             (b_c * t_c, -d, b_c * t_c**3 / 12)]
    area = sum(a for a, _, _ in parts)
    z_n = sum(a * z for a, z, _ in parts) / area
    inertia = sum(i + a * (z - z_n) ** 2 for a, z, i in parts)
    reference = timoshenko_frequencies(1, length, E * inertia, 0.5 * E * d * t_w, RHO * area,
                                       RHO * inertia)[0] / (2 * np.pi)
    nearest = f[np.argmin(np.abs(f - reference))]
    # left out by the reference: the web's top half-thickness counted twice where it meets
    # the strip, and the shear lag of the 0.4 m strip over 8 m; measured +2.0e-4
    assert nearest == pytest.approx(reference, rel=2e-3)
