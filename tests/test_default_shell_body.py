"""The built-in shell body (Wang et al. 2022's carbody): its design targets and mesh convergence.

Design targets of the built-in body: Wang et al. 2022 uses a first vertical bending frequency
of 12.3 Hz, so the shell body is built to have it within 10-14 Hz, with a total mass of
29 000 kg. Mesh convergence: the global modes change by less and less as the mesh is refined
(first vertical bending 11.95, 11.80, 11.73 Hz at 0.5, 0.35, 0.25 m). The rate is slower than
the O(h^2) of the elements on smooth plates (tests/test_shell_quad.py) because the window and
door corners are re-entrant: plane-stress fields there are singular like r^(lambda - 1),
lambda = 0.544 for a 270 degree corner, which limits eigenvalue convergence to about
O(h^1.1) (docs/validation.md).
"""

import dataclasses

import pytest

from studies.config import builtin_config
from studies.models.modes import modal_analysis

KINDS = ("1st vertical bending", "1st lateral bending", "1st torsion", "1st racking")


def global_modes(element_size):
    config = builtin_config("wang2022_shell")
    shell = dataclasses.replace(config.carbody.shell, element_size=element_size)
    config = dataclasses.replace(config, carbody=dataclasses.replace(config.carbody, shell=shell),
                                 analysis=dataclasses.replace(config.analysis, n_modes=12))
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
    # 29 000 kg exactly (total_mass sets the non-structural mass; round-off only) and the
    # first vertical bending frequency in 10-14 Hz, around Wang et al. 2022's 12.3 Hz.
    result, found = default_mesh
    assert result.model.mass_properties()[0] == pytest.approx(29000.0, rel=1e-12)
    assert result.modes.n_rigid == 6
    assert 10.0 <= found["1st vertical bending"] <= 14.0, found


def test_global_modes_converge_under_mesh_refinement(default_mesh):
    coarse, medium = global_modes(0.5)[1], global_modes(0.35)[1]
    fine = default_mesh[1]
    for kind in ("1st vertical bending", "1st torsion", "1st racking"):
        # each refinement lowers these (measured)
        assert coarse[kind] > medium[kind] > fine[kind], (kind, coarse, medium, fine)
    for kind in KINDS:
        # the 0.35 -> 0.25 m change: torsion 1.5 %, bending 0.6 %, racking 0.9 %, lateral
        # bending 0.1 % (already converged to that level, not monotone); bounded by 2 %
        assert abs(medium[kind] - fine[kind]) / fine[kind] < 0.02, kind
