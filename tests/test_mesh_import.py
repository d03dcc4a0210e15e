"""Surface-mesh import: round trips through trimesh's writers and hand-written files.

References: the arrays written are the arrays read (node order, faces); STL's unshared
vertices (three per facet) and their merge; quads, groups and negative indices of OBJ files
written by hand; the generated carbody written as OBJ and read back, still conforming.
"""

import logging

import numpy as np
import pytest
import trimesh
from numpy.testing import assert_array_equal

from fem.mesh_import import read_surface_mesh
from fem.shell_carbody import extruded_carbody
from fem.shell_mesh import check_conforming, mesh_area

VERTICES = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0.5], [2, 1, 0.5]],
                    float)
TRIANGLES = np.array([[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]])


@pytest.fixture
def triangle_mesh():
    return trimesh.Trimesh(vertices=VERTICES, faces=TRIANGLES, process=False)


@pytest.mark.parametrize(("name", "options"), [
    ("mesh.obj", {}), ("mesh.ply", {}), ("mesh.ply", {"encoding": "ascii"}),
])
def test_round_trip_keeps_node_order_and_faces(tmp_path, triangle_mesh, name, options):
    path = tmp_path / name
    triangle_mesh.export(path, **options)
    mesh = read_surface_mesh(path)
    assert_array_equal(mesh.nodes, VERTICES)
    assert_array_equal(mesh.triangles, TRIANGLES)
    assert mesh.quads.shape == (0, 4)
    assert mesh.group_names == ("all",)
    assert_array_equal(mesh.triangle_groups, 0)


@pytest.mark.parametrize("file_type", ["stl", "stl_ascii"])
def test_stl_is_disconnected_unless_merged(tmp_path, triangle_mesh, file_type):
    path = tmp_path / "mesh.stl"
    triangle_mesh.export(path, file_type=file_type)
    loose = read_surface_mesh(path)
    assert len(loose.nodes) == 3 * len(TRIANGLES)  # three vertices stored per facet
    assert_array_equal(loose.triangles, np.arange(12).reshape(4, 3))
    merged = read_surface_mesh(path, merge_vertices=True)
    assert len(merged.nodes) == len(VERTICES)
    assert_array_equal(merged.nodes[merged.triangles], VERTICES[TRIANGLES])  # same facets
    check_conforming(merged)
    with pytest.raises(ValueError, match="coincide"):
        check_conforming(loose)


def test_obj_quads_groups_and_index_forms(tmp_path):
    path = tmp_path / "panel.obj"
    path.write_text(
        "# two quads and two triangles\n"
        "o body\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 9 9 9\n"
        "vt 0 0\nvn 0 0 1\n"
        "f 1 2 3 4\n"  # before any group: "all"
        "g right wall\n"
        "f 2/1 5/1 6/1\n"
        "f -6//1 -2//1 -5//1\n"  # negative: from the last vertex (7); = 2 6 3
        "g roof\n"
        "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
        "l 1 2\n"
    )
    mesh = read_surface_mesh(path)
    assert len(mesh.nodes) == 7  # the unreferenced vertex 7 is kept: file order
    assert_array_equal(mesh.quads, [[0, 1, 2, 3], [0, 1, 2, 3]])
    assert_array_equal(mesh.triangles, [[1, 4, 5], [1, 5, 2]])
    assert mesh.group_names == ("all", "right wall", "roof")
    assert_array_equal(mesh.quad_groups, [0, 2])
    assert_array_equal(mesh.triangle_groups, [1, 1])


def test_obj_objects_group_faces_when_there_are_no_groups(tmp_path):
    path = tmp_path / "objects.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                    "o first\nf 1 2 3\no second\nf 1 3 4\n")
    mesh = read_surface_mesh(path)
    assert mesh.group_names == ("first", "second")
    assert_array_equal(mesh.triangle_groups, [0, 1])


PLY_HEADER = ("ply\nformat {fmt} 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
              "property float z\nelement face 3\nproperty list uchar int vertex_indices\n"
              "end_header\n")


def test_ply_quads_are_kept_in_file_order(tmp_path):
    path = tmp_path / "mixed.ply"
    rows = "\n".join(" ".join(f"{c:g}" for c in v) for v in VERTICES)
    path.write_text(PLY_HEADER.format(fmt="ascii") + rows + "\n3 1 4 5\n4 0 1 2 3\n3 1 5 2\n")
    mesh = read_surface_mesh(path)
    assert_array_equal(mesh.nodes, VERTICES)
    assert_array_equal(mesh.quads, [[0, 1, 2, 3]])
    assert_array_equal(mesh.triangles, [[1, 4, 5], [1, 5, 2]])


def test_binary_ply_quads(tmp_path):
    path = tmp_path / "quads.ply"
    header = PLY_HEADER.format(fmt="binary_little_endian").replace("face 3", "face 2")
    record = np.dtype([("n", "u1"), ("index", "<i4", (4,))])
    faces = np.array([(4, [0, 1, 2, 3]), (4, [1, 4, 5, 2])], dtype=record)
    path.write_bytes(header.encode() + VERTICES.astype("<f4").tobytes() + faces.tobytes())
    mesh = read_surface_mesh(path)
    assert_array_equal(mesh.quads, [[0, 1, 2, 3], [1, 4, 5, 2]])
    assert_array_equal(mesh.nodes, VERTICES)


def test_generated_carbody_survives_an_obj_round_trip(tmp_path):
    body = extruded_carbody(3.0, 1.2, 1.0, corner_radius=0.2, element_size=0.2, end_walls=True,
                            windows={"count": 2, "width": 0.4, "height": 0.3, "sill": 0.4})
    path = tmp_path / "body.obj"
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in body.nodes.tolist()]
    for g, name in enumerate(body.group_names):
        lines.append(f"g {name}")
        lines += ["f " + " ".join(str(i + 1) for i in q) for q in body.quads[body.quad_groups == g]]
    path.write_text("\n".join(lines) + "\n")
    mesh = read_surface_mesh(path)
    assert_array_equal(mesh.nodes, body.nodes)
    order = np.argsort(body.quad_groups, kind="stable")
    assert_array_equal(mesh.quads, body.quads[order])
    check_conforming(mesh)
    assert mesh_area(mesh) == pytest.approx(mesh_area(body), rel=1e-14)


def test_merge_that_collapses_a_face_is_an_error(tmp_path):
    path = tmp_path / "tiny.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1e-9 0\nf 1 2 3\n")
    with pytest.raises(ValueError, match="collapse"):
        read_surface_mesh(path, merge_vertices=True, tolerance=1e-6)


@pytest.mark.parametrize(("name", "content", "match"), [
    ("missing.obj", None, "not found"),
    ("empty.stl", "", "empty"),
    ("garbage.ply", "hello\n", "cannot read"),
    ("garbage.stl", "hello world\n", "no faces"),
    ("mesh.off", "OFF\n", "unknown mesh format"),
    ("points.obj", "v 0 0 0\nv 1 0 0\n", "no faces"),
    ("pentagon.obj", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n",
     "5 vertices"),
    ("forward.obj", "v 0 0 0\nf 1 2 3\n", "not defined yet"),
    ("badvertex.obj", "v 0 0 x\nf 1 1 1\n", "unreadable vertex"),
])
def test_bad_files_raise_value_errors(tmp_path, name, content, match):
    path = tmp_path / name
    if content is not None:
        path.write_text(content)
    with pytest.raises(ValueError, match=match):
        read_surface_mesh(path)


def test_ply_pentagon_is_an_error(tmp_path):
    path = tmp_path / "pentagon.ply"
    header = PLY_HEADER.replace("element vertex 6", "element vertex 5").replace("face 3",
                                                                              "face 1")
    path.write_text(header.format(fmt="ascii") + "0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n"
                    "5 0 1 2 3 4\n")
    with pytest.raises(ValueError, match="5 vertices"):
        read_surface_mesh(path)


def test_no_warning_for_a_plain_ply(tmp_path, triangle_mesh, caplog):
    path = tmp_path / "mesh.ply"
    triangle_mesh.export(path)
    with caplog.at_level(logging.WARNING):
        read_surface_mesh(path)
    assert not caplog.records
