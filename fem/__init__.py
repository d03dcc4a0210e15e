"""Finite-element models of railway carbodies and their free-free modes.

Conventions used throughout the package:

- SI units: m, kg, s, N, Pa; rotations in rad; frequencies computed in rad/s (``omega``) and
  reported in Hz (``frequency_hz``).
- Nodes are ``(n_nodes, 3)`` float arrays; connectivity ``(n_elements, k)`` int arrays.
- Every node has six DOF ``(ux, uy, uz, rx, ry, rz)``; DOF of node ``i``, component ``c`` is
  ``6 * i + c``.
- ``K`` and ``M`` are ``scipy.sparse`` CSR arrays.
- A carbody lies along global x with z up; vertical bending is bending in the x-z plane.

Layout, one job per module: the carbody as one description and the call that builds its
model (``description``); beam elements (``beam_euler_bernoulli``, ``beam_timoshenko``), their
local frames (``frames``) and interpolation (``beam_interpolation``), section properties
(``properties``, ``section_properties``), the beam body (``carbody``); shell elements
(``shell_quad``, ``shell_triangle``), their assembly (``shell``), the parametric shell body
(``shell_carbody``, its end walls ``shell_end_wall``), shell meshes (``shell_mesh``), imported
meshes (``mesh_import``), users' FE decks (``deck``, read by ``inp_reader`` for
Abaqus/CalculiX and ``bdf_reader`` for Nastran) and plate test meshes (``plate_meshes``);
shared pieces (``mesh``, ``dofs``, ``assembly``, ``rigid_body``); free-free modes (``eigen``,
with ARPACK or the block shift-invert Lanczos of ``block_lanczos``; the MKL PARDISO
factorisation ``pardiso``; the memory a solve needs, checked before assembly, ``memory``; or
another code's, read from CalculiX (``frd_reader``) and completed on the model
(``external_modes``)), their labels
(``labels``, ``shell_labels``), their comparison by the modal assurance criterion (``mac``) and
the closed forms they are validated against (``closed_forms``, ``timoshenko_closed_forms``).
"""

from .beam_euler_bernoulli import euler_bernoulli_matrices
from .beam_timoshenko import timoshenko_matrices
from .carbody import BeamModel, PointMass, beam_carbody
from .eigen import Modes, free_free_modes
from .labels import mode_labels
from .mesh import Mesh, line_mesh
from .properties import BeamSection, thin_walled_box_inertias
from .rigid_body import rigid_body_modes

__all__ = [
    "BeamModel",
    "BeamSection",
    "Mesh",
    "Modes",
    "PointMass",
    "beam_carbody",
    "euler_bernoulli_matrices",
    "free_free_modes",
    "line_mesh",
    "mode_labels",
    "rigid_body_modes",
    "thin_walled_box_inertias",
    "timoshenko_matrices",
]
