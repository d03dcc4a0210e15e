"""Shell meshes from surface-mesh files: STL, OBJ, PLY.

One shell element per face of the file, triangles and quads (any other polygon is an error);
nodes in file order, not merged unless asked. Coordinates are taken as metres.

How each format is read:

- STL and PLY through trimesh (``trimesh.load(path, process=False, force="mesh")``).
  trimesh splits quads into triangles and puts a mixed PLY file's triangles first, so a PLY
  file's faces come from the raw face list trimesh keeps (``metadata["_ply_raw"]``); if that
  is missing or unreadable, trimesh's triangles are used, with a warning.
- STL stores three vertices per facet and no connectivity: the mesh of an STL file is
  disconnected (every triangle on its own nodes, zero stiffness across edges) unless it is
  read with ``merge_vertices=True``.
- OBJ by the small reader here: trimesh would split quads, drop unreferenced vertices or
  duplicate those whose faces also index texture coordinates or normals, and expose groups
  only by splitting the mesh. ``v`` and ``f`` lines (``f 1/2/3 ...``: the vertex index
  before the first slash; negative indices count back from the last vertex so far) and
  ``g`` lines (face groups; ``o`` object names if the file has no ``g``) are read; other
  lines (textures, normals, materials, lines, points) are ignored.

Faces outside any group, and every face of STL and PLY files, are in the group "all".
Quads and triangles are kept in their file order within their arrays.
"""

import logging
from pathlib import Path

import numpy as np

from .shell_mesh import ShellMesh, merge_coincident

__all__ = ["FORMATS", "read_surface_mesh"]

FORMATS = (".stl", ".obj", ".ply")
NO_GROUP = "all"

log = logging.getLogger(__name__)


def _read_obj(path):
    """Vertices (n, 3), faces (list of index lists), group name per face, from an OBJ file."""
    vertices, faces, g_names, o_names = [], [], [], []
    group = obj = None
    has_g = False
    with open(path, encoding="utf-8", errors="replace") as file:
        for number, line in enumerate(file, 1):
            parts = line.split()
            if not parts:
                continue
            tag = parts[0]
            if tag == "v":
                if len(parts) < 4:
                    raise ValueError(f"{path}, line {number}: a vertex needs x y z")
                vertices.append(parts[1:4])
            elif tag == "f":
                try:
                    index = [int(token.split("/")[0]) for token in parts[1:]]
                except ValueError:
                    raise ValueError(f"{path}, line {number}: bad face {line.strip()!r}") from None
                n = len(vertices)
                index = [i - 1 if i > 0 else n + i for i in index]
                if any(not 0 <= i < n for i in index):
                    raise ValueError(f"{path}, line {number}: face refers to a vertex not "
                                     f"defined yet ({n} so far)")
                if len(index) not in (3, 4):
                    raise ValueError(f"{path}, line {number}: a face with {len(index)} "
                                     "vertices; only triangles and quads make shell elements")
                faces.append(index)
                g_names.append(group)
                o_names.append(obj)
            elif tag == "g":
                has_g, group = True, " ".join(parts[1:]) or None
            elif tag == "o":
                obj = " ".join(parts[1:]) or None
    try:
        vertices = np.array(vertices, dtype=float).reshape(-1, 3)
    except ValueError as error:
        raise ValueError(f"{path}: unreadable vertex coordinates ({error})") from None
    return vertices, faces, g_names if has_g else o_names


def _ply_faces(mesh):
    """The faces of a PLY file as written (list of index arrays), or None."""
    try:
        face = mesh.metadata["_ply_raw"]["face"]["data"]  # dict (ascii) or records (binary)
        keys = face.dtype.names if isinstance(face, np.ndarray) else tuple(face)
        data = face[next(k for k in ("vertex_indices", "vertex_index") if k in keys)]
        if data.dtype.names:  # binary: (count, indices) records
            data = data[data.dtype.names[-1]]
        faces = [np.asarray(f, dtype=np.intp) for f in data]
    except (KeyError, TypeError, AttributeError, IndexError, ValueError, StopIteration):
        return None
    n_triangles = sum(len(f) - 2 for f in faces)
    if n_triangles != len(mesh.faces):  # not what trimesh triangulated: do not trust it
        return None
    return faces


def _read_trimesh(path):
    import trimesh

    try:
        mesh = trimesh.load(str(path), process=False, force="mesh")
    except ModuleNotFoundError as error:  # an optional module of trimesh for this file type
        raise ValueError(f"{path}: reading it needs the module {error.name!r}, which trimesh "
                         f"does not install: pip install {error.name}") from None
    except Exception as error:  # trimesh raises many types for unreadable files
        raise ValueError(f"{path}: cannot read the mesh ({type(error).__name__}: {error})") \
            from None
    vertices = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=float)
    triangles = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.intp)
    faces = _ply_faces(mesh) if path.suffix.lower() == ".ply" else None
    if faces is None:
        if path.suffix.lower() == ".ply" and len(triangles):
            log.warning("%s: raw PLY faces not available, quads are read as two triangles",
                        path)
        faces = list(triangles)
    bad = [len(f) for f in faces if len(f) not in (3, 4)]
    if bad:
        raise ValueError(f"{path}: a face with {bad[0]} vertices; only triangles and quads "
                         "make shell elements")
    return vertices, faces, [None] * len(faces)


def read_surface_mesh(path, merge_vertices=False, tolerance=1e-6):
    """Read a surface mesh file as a :class:`fem.shell_mesh.ShellMesh`.

    Parameters
    ----------
    path : str or path-like
        An ``.stl``, ``.obj`` or ``.ply`` file, coordinates in m.
    merge_vertices : bool
        Give vertices closer than ``tolerance`` one node (numbered in order of first
        appearance, at the first one's coordinates). Needed for STL files.
    tolerance : float, m
        Merging distance.

    Returns
    -------
    ShellMesh
        Without merging, node i is the file's vertex i (unreferenced vertices included: they
        carry no stiffness, see :func:`fem.shell_mesh.remove_unused_nodes`).

    Raises
    ------
    ValueError
        Missing, empty or unreadable file, unknown format, a face that is not a triangle or a
        quad, or (merging) a face whose nodes merge.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"surface mesh file not found: {path}")
    if path.suffix.lower() not in FORMATS:
        raise ValueError(f"{path}: unknown mesh format {path.suffix!r}; allowed: "
                         f"{', '.join(FORMATS)}")
    if path.stat().st_size == 0:
        raise ValueError(f"{path}: the file is empty")
    reader = _read_obj if path.suffix.lower() == ".obj" else _read_trimesh
    nodes, faces, names = reader(path)
    if not faces:
        raise ValueError(f"{path}: no faces found")
    if merge_vertices:
        inverse, first = merge_coincident(nodes, tolerance)
        nodes = nodes[first]
        faces = [inverse[np.asarray(f)] for f in faces]
        collapsed = [i for i, f in enumerate(faces) if len(set(f.tolist())) < len(f)]
        if collapsed:
            raise ValueError(f"{path}: faces {collapsed[:5]} collapse when vertices closer "
                             f"than {tolerance} m are merged")
    group_names = tuple(dict.fromkeys(NO_GROUP if n is None else n for n in names))
    group_of = {name: i for i, name in enumerate(group_names)}
    groups = np.array([group_of[NO_GROUP if n is None else n] for n in names], np.intp)
    size = np.array([len(f) for f in faces])
    quads, triangles = ([np.asarray(f) for f, s in zip(faces, size, strict=True) if s == k]
                        for k in (4, 3))
    return ShellMesh(
        nodes=nodes,
        quads=np.array(quads, np.intp).reshape(-1, 4),
        triangles=np.array(triangles, np.intp).reshape(-1, 3),
        quad_groups=groups[size == 4],
        triangle_groups=groups[size == 3],
        group_names=group_names,
    )
