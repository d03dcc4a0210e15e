"""Shell carbody models: assembly of quadrilateral and triangular shell elements.

A :class:`ShellModel` is built from a surface mesh (fem.shell_mesh.ShellMesh: nodes, quads,
triangles, group per element) and one :class:`fem.properties.ShellSection` per group, plus
optional lumped masses. Every node carries six DOF (fem.dofs). The element matrices come
from fem.shell_quad (24 x 24) and fem.shell_triangle (18 x 18), in the global frame; both take
the same ``drilling`` factor with the same meaning (a penalty ``alpha G t_m`` per unit area on
the drilling rotation minus the membrane rotation), so quads and triangles mix in one mesh.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .assembly import assemble
from .dofs import dof_map
from .properties import ShellSection
from .rigid_body import rigid_body_mass_properties, rigid_body_modes

__all__ = ["ShellModel", "shell_model", "group_sections", "patch_masses"]


@dataclass(frozen=True)
class ShellModel:
    """A discretised shell carbody.

    Attributes
    ----------
    mesh : ShellMesh
    K, M : (n_dof, n_dof) scipy.sparse.csr_array
        Stiffness (N/m) and mass (kg) matrices.
    sections : dict of str -> ShellSection
        The section of each group.
    """

    mesh: object
    K: object
    M: object
    sections: dict = None

    @property
    def nodes(self):
        """(n_nodes, 3) node coordinates, m."""
        return self.mesh.nodes

    def mass_properties(self):
        """Total mass (kg), centre of mass (3,) m and inertia tensor (3, 3) kg m^2."""
        return rigid_body_mass_properties(self.M, self.mesh.nodes)

    def rigid_body_modes(self):
        """(n_dof, 6): translations and rotations about the centre of mass."""
        _, centre, _ = self.mass_properties()
        return rigid_body_modes(self.mesh.nodes, centre)


def group_sections(groups, sections, group_names):
    """Per-element section from one section per group name.

    Parameters
    ----------
    groups : (n_e,) int
        Group index of each element, into ``group_names``.
    sections : dict of str -> ShellSection
        Scalar sections by group name.
    group_names : sequence of str

    Returns
    -------
    ShellSection
        Arrays of length n_e.
    """
    missing = [name for name in group_names if name not in sections]
    if missing:
        raise ValueError(f"no shell section for group(s) {missing}")
    fields = ShellSection.__dataclass_fields__
    table = {
        f: np.array([float(getattr(sections[name], f)) for name in group_names])
        for f in fields
    }
    groups = np.asarray(groups, int)
    return ShellSection(**{f: table[f][groups] for f in fields})


def patch_masses(nodes, point_masses):
    """Lumped nodal masses (kg) of equipment attached to the nodes of a patch.

    Each mass is shared equally by the nodes within its ``patch_radius`` of its position
    (the nearest node when the patch holds none). The offset of the mass centre from the
    shell and the equipment's own inertia are not represented (a rigid or RBE3 link would
    be); the total mass and its centre along the body are kept.

    Parameters
    ----------
    nodes : (n_nodes, 3) float, m
    point_masses : sequence of fem.carbody.PointMass

    Returns
    -------
    (n_nodes,) float, kg
    """
    nodes = np.asarray(nodes, float)
    lumped = np.zeros(len(nodes))
    for p in point_masses:
        distance = np.linalg.norm(nodes - np.array([p.x, p.y, p.z]), axis=1)
        patch = np.flatnonzero(distance <= p.patch_radius)
        if len(patch) == 0:
            patch = np.array([np.argmin(distance)])
        lumped[patch] += p.mass / len(patch)
    return lumped


def shell_model(mesh, sections, lumped_masses=None, drilling=1e-3, frame_section=None):
    """Assemble the stiffness and mass matrices of a shell mesh.

    Parameters
    ----------
    mesh : ShellMesh
        ``nodes``, ``quads``, ``triangles``, ``quad_groups``, ``triangle_groups``,
        ``group_names``.
    sections : dict of str -> ShellSection
        One scalar section per group name.
    lumped_masses : (n_nodes,) float, kg, optional
        Extra translational mass at the nodes (equipment spread over a patch, end masses).
    drilling : float
        Drilling penalty factor alpha >= 0 (dimensionless), the same for quads and
        triangles: stiffness ``alpha G t_m int (rz - omega)^2 dA`` with
        ``G = E / (2 (1 + nu))``, so both store ``alpha G t_m rz^2 / 2`` per unit area under
        a drilling rotation without displacement (fem.shell_quad, fem.shell_triangle).
    frame_section : BeamSection, optional
        Section of the ring-frame beams ``mesh.beams`` (Euler-Bernoulli elements sharing the
        shell nodes, local z along the body axis; the frame's offset from the skin is not
        modelled). Required when the mesh has beams.

    Returns
    -------
    ShellModel
    """
    from .shell_quad import shell_quad_matrices
    from .shell_triangle import shell_triangle_matrices

    nodes = np.asarray(mesh.nodes, float)
    n_dof = 6 * len(nodes)
    K = sp.csr_array((n_dof, n_dof))
    M = sp.csr_array((n_dof, n_dof))
    for faces, groups, element in (
        (mesh.quads, mesh.quad_groups, shell_quad_matrices),
        (mesh.triangles, mesh.triangle_groups, shell_triangle_matrices),
    ):
        faces = np.asarray(faces, int)
        if len(faces) == 0:
            continue
        section = group_sections(groups, sections, mesh.group_names)
        Ke, Me = element(nodes[faces], section, drilling=drilling)
        dofs = dof_map(faces)
        K = K + assemble(Ke, dofs, n_dof)
        M = M + assemble(Me, dofs, n_dof)
    beams = np.asarray(getattr(mesh, "beams", np.zeros((0, 2))), int).reshape(-1, 2)
    if len(beams):
        if frame_section is None:
            raise ValueError(f"the mesh has {len(beams)} frame beams but no frame_section")
        from .beam_euler_bernoulli import euler_bernoulli_matrices

        Ke, Me = euler_bernoulli_matrices(nodes[beams[:, 0]], nodes[beams[:, 1]],
                                          np.array([1.0, 0.0, 0.0]), frame_section)
        dofs = dof_map(beams)
        K = K + assemble(Ke, dofs, n_dof)
        M = M + assemble(Me, dofs, n_dof)
    if lumped_masses is not None:
        m = np.zeros(n_dof)
        for c in range(3):
            m[c::6] = lumped_masses
        M = M + sp.diags_array(m)
    return ShellModel(mesh=mesh, K=sp.csr_array(K), M=sp.csr_array(M), sections=dict(sections))
