"""The built-in shell body (Wang et al. 2022's carbody): its design targets and mesh convergence.

Design targets of the built-in body, each against a published reference:

- total mass 29 000 kg and first vertical bending within 10-14 Hz, around the 12.3 Hz that
  Wang et al. 2022 use;
- first torsion and first breathing within 8-15 Hz, the range of the first bending, torsion
  and breathing modes of passenger carbodies in Andersson, Berg and Stichel, *Rail Vehicle
  Dynamics* (KTH Royal Institute of Technology);
- the first local panel mode above 20 Hz: local floor vibration of high-speed EMU carbodies
  is measured amplified at 20-50 Hz (Gong, Ma, Deng and Zhou, J. Tongji Univ. 45(8), 2017) and
  near 33 Hz (You, Zhou, Sun, Gong and Chen, J. Tongji Univ., 2020), above the global modes;
- the secondary seats on the bolsters and the device hangers on cross-members.

The underframe as plates (``model: plates``: one web of twice a box web's thickness, the
box's lower flange as a cap, the floor as the upper flange) is a second model of the same
body: its global modes agree with the beam underframe's within 2 % (a consistency check
between two models of ours, not a validation).

Mesh convergence: at 0.5, 0.354 and 0.25 m (ratio 2^(1/2)) the global modes fall
monotonically, with observed orders 2.2 (vertical bending), 2.1 (torsion) and 1.7
(breathing) measured: the O(h^2) of the elements (tests/test_shell_quad.py), held down a
little by the re-entrant window and door corners (plane-stress fields singular like
r^(lambda - 1), lambda = 0.544 at a 270 degree corner; docs/validation.md).
"""

import dataclasses

import numpy as np
import pytest

from reduction.attachment import on_members
from studies.config import builtin_config
from studies.models.modes import modal_analysis
from studies.models.reduced_body import attachment_points

KINDS = ("1st vertical bending", "1st lateral bending", "1st torsion", "1st racking",
         "1st breathing", "1st local panel")
SIZES = (0.5, 0.5 / 2**0.5, 0.25)


def global_modes(element_size, plates=False):
    config = builtin_config("wang2022_shell")
    shell = dataclasses.replace(config.carbody.shell, element_size=element_size)
    if plates:
        u = shell.underframe
        shell = dataclasses.replace(shell, underframe=dataclasses.replace(u, **{
            key: dataclasses.replace(getattr(u, key), model="plates",
                                     web_thickness=2 * getattr(u, key).web_thickness)
            for key in ("sole_bar", "bolster", "cross_members")}))
    config = dataclasses.replace(config, carbody=dataclasses.replace(config.carbody, shell=shell),
                                 analysis=dataclasses.replace(config.analysis, n_modes=20))
    result = modal_analysis(config)
    found = {}
    for label, f in zip(result.modes.labels, result.modes.frequency_hz, strict=True):
        for kind in KINDS:
            if label.startswith(kind):
                found.setdefault(kind, float(f))
    return result, found


@pytest.fixture(scope="module")
def default_mesh():
    return global_modes(0.25)


def test_the_default_body_meets_its_design_targets(default_mesh):
    result, found = default_mesh
    # total_mass sets the non-structural mass: 29 000 kg to round-off
    assert result.model.mass_properties()[0] == pytest.approx(29000.0, rel=1e-12)
    assert result.modes.n_rigid == 6
    assert 10.0 <= found["1st vertical bending"] <= 14.0, found
    assert 8.0 <= found["1st torsion"] <= 15.0, found
    assert 8.0 <= found["1st breathing"] <= 15.0, found
    assert found["1st local panel"] >= 20.0, found


def test_seats_sit_on_the_bolsters_and_hangers_on_cross_members(default_mesh):
    result, _ = default_mesh
    config = builtin_config("wang2022_shell")
    mesh = result.model.mesh
    name = np.array(mesh.member_names)[mesh.beam_members]
    points = {p.name: p for p in on_members(mesh, attachment_points(config))}
    bolster = set(np.unique(mesh.beams[name == "bolster"]).tolist())
    cross = set(np.unique(mesh.beams[name == "cross_member"]).tolist())
    seats = [p for n, p in points.items() if n.startswith("secondary_")]
    hangers = [p for n, p in points.items() if n.startswith("device_")]
    assert len(seats) == 4 and len(hangers) == 4
    assert all(len(p.nodes) == 1 and p.nodes[0] in bolster for p in seats)
    assert all(len(p.nodes) == 1 and p.nodes[0] in cross for p in hangers)
    # the bolsters are at the bogie centres; every hanger's cross-member at its x
    for p in (*seats, *hangers):
        assert mesh.nodes[p.nodes[0], 0] == pytest.approx(p.position[0], abs=1e-9)


def test_the_underframe_as_plates_agrees_with_the_beams(default_mesh):
    result, found = global_modes(0.25, plates=True)
    assert result.modes.n_rigid == 6
    beams = default_mesh[1]
    for kind in KINDS[:5]:  # measured -0.1 % (torsion) to -1.9 % (breathing)
        assert found[kind] == pytest.approx(beams[kind], rel=0.02), kind
    # the seats now sit on the bolsters' flanges, under the floor
    mesh = result.model.mesh
    config = builtin_config("wang2022_shell")
    name = np.array(mesh.member_names)[mesh.beam_members]
    flange = set(np.unique(mesh.beams[name == "bolster"]).tolist())
    seats = [p for p in on_members(mesh, attachment_points(config))
             if p.name.startswith("secondary_")]
    assert all(p.nodes[0] in flange for p in seats)
    assert all(mesh.nodes[p.nodes[0], 2] < -0.3 for p in seats)


def test_global_modes_converge_under_mesh_refinement(default_mesh):
    coarse, medium = global_modes(SIZES[0])[1], global_modes(SIZES[1])[1]
    fine = default_mesh[1]
    orders = {}
    for kind in ("1st vertical bending", "1st torsion", "1st breathing"):
        f = np.array([coarse[kind], medium[kind], fine[kind]])
        assert f[0] > f[1] > f[2], (kind, f)  # each refinement lowers these (measured)
        orders[kind] = np.log((f[0] - f[1]) / (f[1] - f[2])) / np.log(SIZES[0] / SIZES[1])
    # observed orders 2.17, 2.08 and 1.65; the elements' order on smooth problems is 2
    assert 1.8 <= orders["1st vertical bending"] <= 2.6, orders
    assert 1.8 <= orders["1st torsion"] <= 2.6, orders
    assert 1.3 <= orders["1st breathing"] <= 2.6, orders
    for kind in KINDS[:5]:
        # the 0.354 -> 0.25 m change stays below 1.5 % for every global mode
        assert abs(medium[kind] - fine[kind]) / fine[kind] < 0.015, kind
