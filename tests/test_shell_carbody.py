"""Parametric shell carbody mesh: counts, areas, conformity, normals, openings, frames.

References: the node-count formula of a structured tube, exact areas (perimeter x length minus
the openings; the chord polygon of the arcs for rounded corners), the Euler characteristic of
a closed surface with holes (V - E + F = 2 - n_holes, and 0 - n_holes for an open tube), and
convexity of the section (every outward normal points away from the section centre).
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.spatial import cKDTree

from fem.shell_carbody import END, GROUP_NAMES, extruded_carbody, section_ring, wang2022_default
from fem.shell_mesh import (
    ShellMesh,
    boundary_edges,
    check_conforming,
    check_mesh_quality,
    face_normals,
    mesh_area,
)


def n_edges(mesh):
    edges = np.concatenate([f[:, [i, (i + 1) % f.shape[1]]] for f in (mesh.quads, mesh.triangles)
                            for i in range(f.shape[1])])
    return len(np.unique(np.sort(edges, axis=1), axis=0))


def euler_characteristic(mesh):
    used = np.unique(np.concatenate([mesh.quads.ravel(), mesh.triangles.ravel()]))
    return len(used) - n_edges(mesh) + len(mesh.quads) + len(mesh.triangles)


def total_area(mesh):
    return sum(mesh_area(mesh).values())


def ring_perimeter(points):
    return np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1).sum()


def test_plain_sharp_tube_node_count_and_exact_areas():
    L, W, H, h = 2.0, 1.0, 0.8, 0.25
    mesh = extruded_carbody(L, W, H, element_size=h)
    n_x, n_floor, n_wall = 8, 4, 4  # ceil(2 / 0.25), ceil(1 / 0.25), ceil(0.8 / 0.25)
    n_ring = 2 * n_floor + 2 * n_wall
    assert len(mesh.nodes) == (n_x + 1) * n_ring
    assert len(mesh.quads) == n_x * n_ring and len(mesh.triangles) == 0
    area = mesh_area(mesh)
    assert area["floor"] == pytest.approx(W * L, rel=1e-13)
    assert area["roof"] == pytest.approx(W * L, rel=1e-13)
    assert area["side"] == pytest.approx(2 * H * L, rel=1e-13)
    assert area["end"] == 0.0
    check_conforming(mesh)
    assert euler_characteristic(mesh) == 0  # a cylinder


def test_rounded_tube_node_count_and_chord_polygon_area():
    L, W, H, r, h = 3.0, 2.0, 2.4, 0.5, 0.2
    mesh = extruded_carbody(L, W, H, corner_radius=r, element_size=h)
    n_x, n_floor, n_wall = 15, 5, 7  # ceil(3 / 0.2), ceil(1 / 0.2), ceil(1.4 / 0.2)
    n_arc = 2 * int(np.ceil(np.pi * r / (4 * h)))  # even, segments about h long: 2 x 2
    n_ring = 2 * n_floor + 2 * n_wall + 4 * n_arc
    assert len(mesh.nodes) == (n_x + 1) * n_ring
    chord = 2 * r * np.sin(np.pi / (4 * n_arc))  # every arc segment's chord
    exact_polygon = L * (2 * (W - 2 * r) + 2 * (H - 2 * r) + 4 * n_arc * chord)
    assert total_area(mesh) == pytest.approx(exact_polygon, rel=1e-13)
    analytic = L * (2 * (W - 2 * r) + 2 * (H - 2 * r) + 2 * np.pi * r)
    theta = np.pi / (2 * n_arc)
    deficit = analytic - total_area(mesh)
    assert 0 < deficit <= L * 2 * np.pi * r * theta**2 / 24  # chord = r theta (1 - theta^2/24..)
    check_conforming(mesh)


def test_arcs_belong_to_side_below_and_roof_above():
    L, W, H, r = 1.0, 2.0, 2.0, 0.5
    mesh = extruded_carbody(L, W, H, corner_radius=r, element_size=0.1)
    centroid_z = mesh.nodes[mesh.quads].mean(axis=1)[:, 2]
    side, roof = GROUP_NAMES.index("side"), GROUP_NAMES.index("roof")
    assert np.all(centroid_z[mesh.quad_groups == side] < H - r)
    assert np.all(centroid_z[(mesh.quad_groups == roof)] > H - r)
    assert np.any((mesh.quad_groups == side) & (centroid_z < r))  # the lower arcs


@pytest.mark.parametrize("radius", [0.0, 0.3, 0.6])
def test_normals_point_out_of_the_body(radius):
    L, W, H = 2.0, 1.2, 1.6
    mesh = extruded_carbody(L, W, H, corner_radius=radius, element_size=0.1, end_walls=True,
                            windows={"count": 2, "width": 0.4, "height": 0.3, "sill": 0.65})
    normals, _ = face_normals(mesh)
    centroids = mesh.nodes[mesh.quads].mean(axis=1)
    away = centroids - np.array([L / 2, 0.0, H / 2])  # a convex body: from its centre
    tube = mesh.quad_groups != END
    away[tube, 0] = 0.0  # tube faces: from the axis
    assert np.all(np.einsum("ij,ij->i", normals, away) > 0)


@pytest.mark.parametrize(("width", "height", "radius"),
                         [(1.2, 1.0, 0.0), (1.2, 1.0, 0.3), (1.0, 1.0, 0.5), (1.0, 1.6, 0.5),
                          (3.1, 3.5, 0.1)])
def test_end_walls_close_the_tube_conformingly(width, height, radius):
    mesh = extruded_carbody(2.0, width, height, corner_radius=radius, element_size=0.1,
                            end_walls=True)
    check_conforming(mesh)
    assert len(boundary_edges(mesh)) == 0
    assert euler_characteristic(mesh) == 2  # a sphere
    ring, _ = section_ring(width, height, radius, 0.1)
    y, z = ring.T
    polygon = 0.5 * np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z)
    assert mesh_area(mesh)["end"] == pytest.approx(2 * polygon, rel=1e-12)
    normals, _ = face_normals(mesh)
    end = mesh.quad_groups == END
    assert_allclose(np.abs(normals[end, 0]), 1.0, rtol=0, atol=1e-12)  # plane walls


def test_openings_cut_exact_areas_and_leave_only_their_edges_free():
    L, W, H, r, tol = 6.0, 2.0, 2.2, 0.3, 1e-12
    windows = {"count": 3, "width": 0.8, "height": 0.5, "sill": 0.9, "sides": "both"}
    doors = {"count": 1, "width": 0.9, "height": 1.5, "sides": "left", "first_x": 2.0}
    mesh = extruded_carbody(L, W, H, corner_radius=r, element_size=0.15, windows=windows,
                            doors=doors)
    check_conforming(mesh)
    door_height = 1.5 - r  # the door is clipped to the flat wall, above the lower arc
    plain = extruded_carbody(L, W, H, corner_radius=r, element_size=0.15)
    assert total_area(mesh) == pytest.approx(
        total_area(plain) - 6 * 0.8 * 0.5 - 0.9 * door_height, rel=1e-12)
    assert euler_characteristic(mesh) == -7  # a cylinder with 7 holes
    # windows spread evenly: centres 1, 3, 5 m; both sides. The door on the left (+y) wall.
    rectangles = [(x - 0.4, x + 0.4, 0.9, 1.4, s) for x in (1.0, 3.0, 5.0) for s in (1, -1)]
    rectangles.append((1.55, 2.45, r, 1.5, 1))
    edges = boundary_edges(mesh)
    a, b = mesh.nodes[edges[:, 0]], mesh.nodes[edges[:, 1]]

    def along(c, value):
        return (np.abs(a[:, c] - value) < tol) & (np.abs(b[:, c] - value) < tol)

    def within(c, low, high):
        return (np.minimum(a[:, c], b[:, c]) > low - tol) & (np.maximum(a[:, c], b[:, c])
                                                             < high + tol)

    on_end = along(0, 0.0) | along(0, L)
    on_outline = [along(1, s * W / 2) & within(0, x0, x1) & within(2, z0, z1)
                  & (along(0, x0) | along(0, x1) | along(2, z0) | along(2, z1))
                  for x0, x1, z0, z1, s in rectangles]
    assert np.all(on_end | np.any(on_outline, axis=0))  # no other free edge: no crack
    length = np.linalg.norm(b - a, axis=1)
    for outline, (x0, x1, z0, z1, _) in zip(on_outline, rectangles, strict=True):
        assert length[outline].sum() == pytest.approx(2 * (x1 - x0 + z1 - z0), rel=1e-12)
    ring, _ = section_ring(W, H, r, 0.15)
    assert length[on_end].sum() == pytest.approx(2 * ring_perimeter(ring), rel=1e-12)


def test_openings_on_one_side_only_and_unused_nodes_removed():
    windows = {"count": 2, "width": 0.5, "height": 0.6, "sill": 0.2, "sides": "right"}
    mesh = extruded_carbody(3.0, 1.0, 1.0, element_size=0.1, windows=windows)
    used = np.unique(mesh.quads)
    assert_array_equal(used, np.arange(len(mesh.nodes)))
    centroids = mesh.nodes[mesh.quads].mean(axis=1)
    left_wall = np.abs(centroids[:, 1] - 0.5) < 1e-12
    assert mesh_area(extruded_carbody(3.0, 1.0, 1.0, element_size=0.1))["side"] - mesh_area(
        mesh)["side"] == pytest.approx(2 * 0.5 * 0.6, rel=1e-12)
    assert left_wall.sum() == 30 * 10  # the +y (left) wall is whole


def test_frames_are_ring_beams_on_mesh_edges():
    L, W, H, r = 4.0, 1.5, 1.5, 0.3
    mesh = extruded_carbody(L, W, H, corner_radius=r, element_size=0.2,
                            frames={"spacing": 0.7})
    stations = 0.25 + 0.7 * np.arange(6)  # centred: (4 - 5 x 0.7) / 2 = 0.25 to 3.75
    x = mesh.nodes[mesh.beams].mean(axis=1)[:, 0]
    assert_allclose(np.unique(np.round(x, 12)), stations, rtol=0, atol=1e-12)
    ring, groups = section_ring(W, H, r, 0.2)
    assert len(mesh.beams) == 6 * len(ring)
    lengths = np.linalg.norm(np.diff(mesh.nodes[mesh.beams], axis=1)[:, 0], axis=1)
    assert lengths.sum() == pytest.approx(6 * ring_perimeter(ring), rel=1e-12)
    assert_array_equal(np.bincount(mesh.beam_groups, minlength=4),
                       6 * np.bincount(groups, minlength=4))
    face_edges = {tuple(sorted(e)) for q in mesh.quads for e in zip(q, np.roll(q, -1), strict=True)}
    assert all(tuple(sorted(b)) in face_edges for b in mesh.beams)


def test_frames_inside_openings_are_dropped():
    windows = {"count": 1, "width": 1.0, "height": 0.4, "sill": 0.3, "sides": "both"}
    mesh = extruded_carbody(2.0, 1.0, 1.0, element_size=0.1, windows=windows,
                            frames={"spacing": 0.5, "first_x": 0.0})
    plain = extruded_carbody(2.0, 1.0, 1.0, element_size=0.1, frames={"spacing": 0.5,
                                                                      "first_x": 0.0})
    # the station x = 1.0 crosses both windows (0.5 to 1.5); 0.5 and 1.5 are their edges
    assert len(plain.beams) - len(mesh.beams) == 2 * 4
    check_conforming(mesh)


def test_default_body_counts():
    # Regression: the counts of this generator at two element sizes (generation time:
    # benchmarks/shell_assembly.py).
    fine = extruded_carbody(**wang2022_default(0.05))
    coarse = extruded_carbody(**wang2022_default(0.25))
    assert (len(coarse.nodes), len(coarse.quads)) == (6870, 6624)
    assert (len(fine.nodes), len(fine.quads)) == (122182, 120992)
    for mesh in (coarse, fine):
        check_conforming(mesh)
        assert euler_characteristic(mesh) == 2 - 2 * (12 + 2)  # closed, 28 openings


def test_inputs_are_not_changed():
    windows = {"count": 2, "width": 0.4, "height": 0.3, "sill": 0.4, "first_x": None,
               "pitch": None}
    copy = dict(windows)
    extruded_carbody(2.0, 1.0, 1.0, element_size=0.1, windows=windows)
    assert windows == copy


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"windows": {"count": 2, "width": 0.4, "height": 0.3, "sil": 0.4}}, "did you mean 'sill'"),
    ({"windows": {"count": 2, "width": 0.4}}, "missing key"),
    ({"windows": {"count": 2, "width": 0.4, "height": 0.3, "sill": 0.4, "sides": "up"}},
     "sides must be one of"),
    ({"windows": {"count": 3, "width": 0.8, "height": 0.3, "sill": 0.4, "pitch": 0.5}},
     "overlap"),
    ({"doors": {"count": 1, "width": 0.8, "height": 0.5, "first_x": 0.1}}, "leave the body"),
    ({"windows": {"count": 1, "width": 0.4, "height": 0.1, "sill": 1.0}},
     "top at z = 1.1 m is above the flat side wall"),
    ({"corner_radius": 0.3, "windows": {"count": 1, "width": 0.4, "height": 0.1}},
     "misses the flat"),
    ({"corner_radius": 0.6}, "corner_radius"),
    ({"frames": {"spacing": -1.0}}, "spacing"),
    ({"frames": {"spacng": 1.0}}, "did you mean 'spacing'"),
])
def test_bad_inputs_raise_value_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        extruded_carbody(2.0, 1.0, 1.0, element_size=0.1, **kwargs)


def square(nodes_per_side=3):
    """A flat n x n quad patch in the x-y plane, normals +z."""
    n = nodes_per_side
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    nodes = np.column_stack([i.ravel(), j.ravel(), np.zeros(n * n)]).astype(float)
    a = (np.arange(n - 1)[:, None] * n + np.arange(n - 1)).ravel()
    quads = np.column_stack([a, a + n, a + n + 1, a + 1])
    return nodes, quads


def shell(nodes, quads):
    return ShellMesh(nodes, quads, np.zeros((0, 3), int), np.zeros(len(quads), int),
                     np.zeros(0, int), ("all",))


def test_check_conforming_accepts_a_patch_and_finds_its_boundary():
    nodes, quads = square()
    mesh = shell(nodes, quads)
    check_conforming(mesh)
    assert len(boundary_edges(mesh)) == 8


def test_check_conforming_finds_a_t_junction():
    # left: one quad 0..2 x 0..2 (corners 0, 1, 2, 3); right: two quads sharing only a
    # hanging node at (2, 1)
    nodes = np.array([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0], [2, 1, 0], [3, 0, 0],
                      [3, 1, 0], [3, 2, 0]], float)
    quads = np.array([[0, 1, 2, 3], [1, 5, 6, 4], [4, 6, 7, 2]])
    with pytest.raises(ValueError, match="T-junction"):
        check_conforming(shell(nodes, quads))


def test_check_conforming_finds_duplicate_nodes_flipped_faces_and_fins():
    nodes, quads = square()
    split = np.vstack([nodes, nodes[4]])
    cracked = quads.copy()
    cracked[3][cracked[3] == 4] = 9  # one quad on its own copy of the centre node
    with pytest.raises(ValueError, match="coincide"):
        check_conforming(shell(split, cracked))
    flipped = quads.copy()
    flipped[0] = flipped[0][::-1]
    with pytest.raises(ValueError, match="opposite normals"):
        check_conforming(shell(nodes, flipped))
    fin = np.vstack([nodes, [[1.0, 1.0, 1.0], [0.0, 1.0, 1.0]]])
    with pytest.raises(ValueError, match="shared by 3 faces"):
        check_conforming(shell(fin, np.vstack([quads, [[3, 4, 9, 10]]])))
    with pytest.raises(ValueError, match="repeat a node"):
        check_conforming(shell(nodes, np.array([[0, 1, 1, 3]])))


def test_shell_mesh_rejects_bad_shapes_and_indices():
    nodes, quads = square()
    with pytest.raises(ValueError, match="quads must have shape"):
        shell(nodes, quads[:, :3])
    with pytest.raises(ValueError, match="outside"):
        shell(nodes, quads + 5)
    with pytest.raises(ValueError, match="quad_groups has"):
        ShellMesh(nodes, quads, np.zeros((0, 3), int), [0], [], ("all",))


UNDERFRAME = {"sole_bar": {"eccentricity": 0.16},
              "bolster": {"x": [1.0, 5.0], "eccentricity": 0.2},
              "cross_members": {"pitch": 1.0, "first_x": 0.0, "eccentricity": 0.1},
              "stringers": {"y": [-0.3, 0.3], "eccentricity": 0.08}}


def test_underframe_members_lie_under_the_floor_where_the_layout_puts_them():
    L, W, r = 6.0, 2.0, 0.3
    mesh = extruded_carbody(L, W, 2.0, corner_radius=r, element_size=0.2,
                            underframe=UNDERFRAME)
    check_conforming(mesh)
    ends = mesh.nodes[mesh.beams]
    lengths = np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1)
    name = np.array(mesh.member_names)[mesh.beam_members]
    assert np.all(ends[:, :, 2] == 0.0)  # every member hangs from floor nodes
    half_floor = 0.5 * W - r
    sole = name == "sole_bar"  # both floor edges, the whole length
    assert_allclose(np.unique(np.abs(ends[sole][:, :, 1])), [half_floor], rtol=0, atol=1e-12)
    assert lengths[sole].sum() == pytest.approx(2 * L, rel=1e-12)
    for member, stations in (("bolster", [1.0, 5.0]), ("cross_member", [0.0, 2.0, 3.0, 4.0, 6.0])):
        at = name == member  # across the floor from sole bar to sole bar; none at a bolster
        assert_allclose(np.unique(np.round(ends[at][:, :, 0], 12)), stations, atol=1e-12)
        assert lengths[at].sum() == pytest.approx(len(stations) * 2 * half_floor, rel=1e-12)
    stringer = name == "stringer"
    assert_allclose(np.unique(np.round(ends[stringer][:, :, 1], 12)), [-0.3, 0.3], atol=1e-12)
    assert lengths[stringer].sum() == pytest.approx(2 * L, rel=1e-12)
    expected = {"sole_bar": 0.16, "bolster": 0.2, "cross_member": 0.1, "stringer": 0.08}
    for member, e in expected.items():  # straight down from the floor nodes
        assert_allclose(mesh.beam_offsets[name == member], [[0.0, 0.0, -e]] * np.sum(
            name == member), rtol=0, atol=1e-15)
    face_edges = {tuple(sorted(e)) for q in mesh.quads for e in zip(q, np.roll(q, -1), strict=True)}
    assert all(tuple(sorted(b)) in face_edges for b in mesh.beams)


def test_plate_members_hang_their_webs_below_the_floor_and_weld_where_they_cross():
    L, W, r = 6.0, 2.0, 0.3
    underframe = {"sole_bar": {"model": "plates", "web_height": 0.3},
                  "bolster": {"x": [1.0, 5.0], "model": "plates", "web_height": 0.4},
                  "cross_members": {"pitch": 1.0, "first_x": 0.0, "eccentricity": 0.1}}
    mesh = extruded_carbody(L, W, 2.0, corner_radius=r, element_size=0.2,
                            underframe=underframe)
    assert mesh.group_names[4:] == ("sole_bar", "bolster")
    check_mesh_quality(mesh)  # (webs meet the floor in edges of three faces: not two-sided)
    area = mesh_area(mesh)
    half_floor = 0.5 * W - r
    assert area["sole_bar"] == pytest.approx(2 * L * 0.3, rel=1e-12)  # two webs, full length
    assert area["bolster"] == pytest.approx(2 * 2 * half_floor * 0.4, rel=1e-12)
    # no two nodes coincide: the webs share the vertical line where a bolster meets a sole bar
    assert len(cKDTree(mesh.nodes).query_pairs(1e-9)) == 0
    corner = np.flatnonzero(np.all(np.isclose(mesh.nodes, [1.0, -half_floor, -0.15]), axis=1))
    assert len(corner) == 1
    groups = {mesh.group_names[g] for g in mesh.quad_groups[np.any(mesh.quads == corner, 1)]}
    assert groups == {"sole_bar", "bolster"}
    # the flanges are beam caps along each web's lower edge; the cross-members stay beams
    name = np.array(mesh.member_names)[mesh.beam_members]
    for member, depth in (("sole_bar", 0.3), ("bolster", 0.4)):
        assert_allclose(mesh.nodes[mesh.beams[name == member], 2], -depth, atol=1e-12)
        assert_allclose(mesh.beam_offsets[name == member], 0.0, atol=0)
    assert_allclose(mesh.nodes[mesh.beams[name == "cross_member"], 2], 0.0, atol=0)
    with pytest.raises(ValueError, match="web_height must be > 0 m"):
        extruded_carbody(L, W, 2.0, underframe={"sole_bar": {"model": "plates"}})
    with pytest.raises(ValueError, match="model must be one of beam, plates"):
        extruded_carbody(L, W, 2.0, underframe={"sole_bar": {"model": "plate",
                                                             "web_height": 0.1}})


def test_ring_frames_lie_inside_the_skin_at_their_eccentricity():
    mesh = extruded_carbody(2.0, 1.5, 1.5, corner_radius=0.3, element_size=0.2,
                            frames={"spacing": 1.0, "eccentricity": 0.05})
    mid = mesh.nodes[mesh.beams].mean(axis=1)
    axis = mid + mesh.beam_offsets
    # every offset is normal to its segment, 0.05 m long, and points into the section
    # (toward the centre line y = 0, z = 0.75 of the body)
    assert_allclose(np.linalg.norm(mesh.beam_offsets, axis=1), 0.05, rtol=1e-12)
    tangent = np.diff(mesh.nodes[mesh.beams], axis=1)[:, 0]
    assert_allclose(np.einsum("ij,ij->i", tangent, mesh.beam_offsets), 0.0, atol=1e-15)
    centre = np.array([0.0, 0.75])
    assert np.all(np.linalg.norm(axis[:, 1:] - centre, axis=1)
                  < np.linalg.norm(mid[:, 1:] - centre, axis=1))


def test_underframe_layouts_that_do_not_fit_are_refused():
    with pytest.raises(ValueError, match="stringers.y"):
        extruded_carbody(6.0, 2.0, 2.0, corner_radius=0.3, underframe={
            "stringers": {"y": [0.8], "eccentricity": 0.1}})
    with pytest.raises(ValueError, match="bolster.x"):
        extruded_carbody(6.0, 2.0, 2.0, underframe={"bolster": {"x": [7.0],
                                                                "eccentricity": 0.1}})
    with pytest.raises(ValueError, match="did you mean 'eccentricity'"):
        extruded_carbody(6.0, 2.0, 2.0, underframe={"sole_bar": {"eccentricty": 0.1}})
