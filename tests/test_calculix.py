"""CalculiX cross-check: the same shell meshes solved here and by ``ccx`` from the exported deck.

CalculiX 2.20 has no true shell element: it expands every S4 into one layer of C3D8I solids
(incompatible modes) through the thickness, and joins the layers at folds sharper than
20 degrees by rigid knots (docs/validation.md). The two codes therefore discretise the same
plate with different elements, and their frequencies agree only up to both discretisation
errors. Measured on FV12 (both codes, 16, 32, 64 elements per side; docs/validation.md):

- ours is within 0.35-0.75 % of the fine-mesh plate on modes 1-5 and 2.3 % on mode 6;
- ccx's one-layer solids are stiff in the twisting modes (1, 4, 5) when the element is much
  wider than thick, h / t = 12.5 here: 1.1 % and 4.9 % above the fine-mesh plate, against
  0.3-0.4 % on the bending modes 2, 3. That error grows with h / t (16 x 16 mesh, modes 4-5,
  relative to the same code at 64 x 64: 0.7 % at h / t = 3.1, 4.8 % at 12.5, 53 % at 50),
  while ours does not (0.6-0.9 %);
- at 64 x 64 (h / t = 3.1) the two agree to 0.09 %: the same limit.

The FV12 reference of the shear-deformable plate (tests/references.py) is itself a CalculiX
computation, with S8R elements (20-node bricks once expanded, quadratic through the
thickness) on a 64 x 64 mesh; the 32 x 32 version of that deck is recomputed here. "Fine-mesh
plate" below means that reference.

Runs ``ccx`` with OMP_NUM_THREADS=2 CCX_NPROC_EQUATION_SOLVER=1 (its multi-threaded SPOOLES
back-substitutions were slower on 2 cores). About 40 s on 2 cores.
"""

import os
import shutil
import subprocess

import numpy as np
import pytest
from numpy.testing import assert_allclose
from references import (
    FV12_THICK,
    PLATE_SIDE,
    PLATE_THICKNESS,
    STEEL_E,
    STEEL_NU,
    STEEL_RHO,
)

from fem.eigen import free_free_modes
from fem.inp_reader import read_inp
from fem.plate_meshes import rectangle_quads
from fem.properties import plate_section
from fem.shell import shell_model
from fem.shell_carbody import extruded_carbody
from fem.shell_mesh import ShellMesh
from studies.report.inp_deck import read_ccx_frequencies, write_inp

needs_ccx = pytest.mark.skipif(
    shutil.which("ccx") is None,
    reason="CalculiX not installed (ccx not on PATH): apt-get install calculix-ccx",
)

# NAFEMS FV12: free 10 m x 10 m x 0.05 m steel plate; the CalculiX S8R fine-mesh reference.
FV12_STEEL = plate_section(STEEL_E, STEEL_NU, STEEL_RHO, PLATE_THICKNESS)
FV12_FINE = FV12_THICK[:6]  # Hz, CalculiX 64 x 64 S8R, tests/references.py
# Aluminium box tube 6 m x 1 m x 1 m, 10 mm walls, end walls: its first ten modes are the
# wall panels' plate modes (about 25-47 Hz), which bend across the folds at the corners.
TUBE_ALUMINIUM = plate_section(70e9, 0.33, 2700.0, 0.010)
TUBE_ELEMENT = 1.0 / 16  # m: h / t = 6.25, 39 948 DOF here, 100 360 equations in ccx

# The eigenvalue table of ccx 2.20's .dat for FV12 at 16 x 16 (the run below), verbatim but
# for trailing blanks and the last columns of the participation factors (line length).
FV12_DAT_EXCERPT = """
     E I G E N V A L U E   O U T P U T

 MODE NO    EIGENVALUE                       FREQUENCY
                                     REAL PART            IMAGINARY PART
                           (RAD/TIME)      (CYCLES/TIME     (RAD/TIME)

      1  -0.2703893E-05   0.0000000E+00   0.0000000E+00   0.1644352E-02
      2  -0.1989221E-05   0.0000000E+00   0.0000000E+00   0.1410397E-02
      3  -0.1794983E-05   0.0000000E+00   0.0000000E+00   0.1339770E-02
      4  -0.2005713E-06   0.0000000E+00   0.0000000E+00   0.4478518E-03
      5  -0.1467210E-06   0.0000000E+00   0.0000000E+00   0.3830417E-03
      6  -0.1074780E-06   0.0000000E+00   0.0000000E+00   0.3278383E-03
      7   0.1057271E+03   0.1028237E+02   0.1636490E+01   0.0000000E+00
      8   0.2210289E+03   0.1486704E+02   0.2366163E+01   0.0000000E+00
      9   0.3399554E+03   0.1843788E+02   0.2934479E+01   0.0000000E+00

     P A R T I C I P A T I O N   F A C T O R S

MODE NO.   X-COMPONENT     Y-COMPONENT     Z-COMPONENT     X-ROTATION      Y-ROTATION

      1  -0.2299689E+00   0.5350272E+01   0.4298041E+03   0.9574028E+03  -0.2330045E+04
"""


def plate_mesh(n):
    nodes, quads = rectangle_quads(PLATE_SIDE, PLATE_SIDE, n, n)
    return ShellMesh(nodes, quads, np.zeros((0, 3), int), np.zeros(len(quads), int),
                     np.zeros(0, int), ("plate",))


def s8r_plate_deck(n, n_modes=8):
    """A CalculiX deck of FV12 with n x n 8-node shells (S8R), free, ``n_modes`` + 6 modes."""
    x = np.linspace(0.0, PLATE_SIDE, 2 * n + 1)  # corner and mid-side stations
    number = np.zeros((2 * n + 1, 2 * n + 1), int)  # node number at (j, i); 0: cell centre
    lines = ["*HEADING", "NAFEMS FV12, S8R", "*NODE"]
    for j in range(2 * n + 1):
        for i in range(2 * n + 1):
            if i % 2 and j % 2:
                continue
            number[j, i] = len(lines) - 2
            lines.append(f"{number[j, i]}, {x[i]:.12g}, {x[j]:.12g}, 0")
    lines.append("*ELEMENT, TYPE=S8R, ELSET=PLATE")
    for e, (j, i) in enumerate(np.ndindex(n, n)):
        r, c = 2 * j, 2 * i  # corners counter-clockwise, then the mid-sides 1-2, 2-3, 3-4, 4-1
        corners = [number[r, c], number[r, c + 2], number[r + 2, c + 2], number[r + 2, c],
                   number[r, c + 1], number[r + 1, c + 2], number[r + 2, c + 1], number[r + 1, c]]
        lines.append(f"{e + 1}, " + ", ".join(map(str, corners)))
    lines += ["*MATERIAL, NAME=STEEL", "*ELASTIC", f"{STEEL_E:.10g}, {STEEL_NU:.10g}",
              "*DENSITY", f"{STEEL_RHO:.10g}", "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL",
              f"{PLATE_THICKNESS:.10g}", "*STEP", "*FREQUENCY", f"{n_modes + 6}", "*END STEP", ""]
    return "\n".join(lines)


def run_ccx(folder):
    """Run ``ccx -i body`` in ``folder``; all frequencies of its ``body.dat``, Hz."""
    env = dict(os.environ, OMP_NUM_THREADS="2", CCX_NPROC_EQUATION_SOLVER="1")
    done = subprocess.run(["ccx", "-i", "body"], cwd=folder, env=env, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:]
    assert "*ERROR" not in done.stdout, done.stdout[-2000:]
    return read_ccx_frequencies((folder / "body.dat").read_text())


def both_codes(mesh, sections, n_modes, folder, shapes=False):
    """Elastic frequencies (Hz) here, and all of ccx's (rigid-body modes first) from the deck."""
    model = shell_model(mesh, sections)
    ours = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=n_modes)
    folder.mkdir(parents=True, exist_ok=True)
    write_inp(folder / "body.inp", mesh, sections, n_modes, shapes=shapes)
    return ours.frequency_hz, run_ccx(folder)


@pytest.fixture(scope="module")
def fv12(tmp_path_factory):
    """FV12 at n x n quads, both codes, cached per n."""
    cache = {}

    def solve(n):
        if n not in cache:
            folder = tmp_path_factory.mktemp(f"fv12_{n}")
            cache[n] = both_codes(plate_mesh(n), {"plate": FV12_STEEL}, 6, folder)
        return cache[n]

    return solve


# ----------------------------------------------------------------------------- the parser


def test_parser_reads_the_eigenvalue_table_in_mode_order():
    freq = read_ccx_frequencies(FV12_DAT_EXCERPT)
    # The cycles/time column; negative round-off eigenvalues (rigid-body modes) print 0 there.
    assert_allclose(freq, [0, 0, 0, 0, 0, 0, 1.636490, 2.366163, 2.934479], rtol=0, atol=0)
    with pytest.raises(ValueError, match="no eigenvalue output"):
        read_ccx_frequencies("no table here")


@needs_ccx
def test_ccx_gives_the_six_rigid_body_modes_first(fv12):
    _, ccx = fv12(16)
    # Six round-off zeros (ccx: eigenvalues -3e-6 ... -1e-7 (rad/s)^2), then the first elastic
    # mode at 1.64 Hz: the deck is free-free and the parser keeps the mode order.
    assert len(ccx) == 6 + 6
    assert np.all(ccx[:6] < 1e-3), ccx[:6]
    assert ccx[6] > 1.5, ccx[6]


# ----------------------------------------------------------------------------- NAFEMS FV12


@needs_ccx
def test_fv12_at_16_by_16_agrees_with_ccx_within_both_discretisation_errors(fv12):
    ours, ccx = fv12(16)
    ccx = ccx[6:]
    # Measured ours / ccx - 1: -0.75, +0.18, +0.31, -3.96, -3.96, +1.09 %. Both codes are above
    # the fine-mesh plate; ccx's error is +1.10, +0.29, +0.43, +4.90, +4.90, +1.19 % (its one-
    # layer C3D8I stiff in twist at h / t = 12.5, see the module docstring), ours +0.35, +0.48,
    # +0.74, +0.75, +0.75, +2.30 %. The bound is the larger of the two errors per mode plus
    # 0.5 %: 1.6, 1.0, 1.3, 5.4, 5.4, 2.8 %.
    assert np.all(ccx >= FV12_FINE) and np.all(ours >= FV12_FINE)
    bound = np.maximum(ccx, ours) / FV12_FINE - 1 + 0.005
    difference = np.abs(ours / ccx - 1)
    assert np.all(difference <= bound), (difference * 100, bound * 100)
    # and the twisting pair (modes 4, 5) is the one ccx gets stiff:
    assert np.all(ccx[3:5] > ours[3:5] * 1.03), ccx[3:5] / ours[3:5]


@needs_ccx
def test_fv12_at_64_by_64_both_codes_reach_the_same_plate(fv12):
    ours, ccx = fv12(64)
    # h / t = 3.1: measured differences -0.009 ... +0.086 % (mode 6); both within 0.15 % of
    # the fine-mesh plate (ours 0.03-0.15 %, ccx 0.02-0.14 %). 0.2 %: the remaining O(h^2)
    # error of each code at 64 x 64 (the reference itself is converged to 1e-5).
    assert_allclose(ours, ccx[6:], rtol=0.002)
    assert_allclose(ours, FV12_FINE, rtol=0.002)
    assert_allclose(ccx[6:], FV12_FINE, rtol=0.002)


@needs_ccx
def test_the_thick_plate_reference_is_reproduced_by_ccx_s8r(tmp_path):
    (tmp_path / "body.inp").write_text(s8r_plate_deck(32))
    freq = run_ccx(tmp_path)
    assert np.all(freq[:6] < 1e-2), freq[:6]
    # tests/references.py stores the 64 x 64 run; 32 x 32 measured within 9.5e-6 of it
    # (mode 6), the rest of S8R's discretisation error; 3e-5 leaves margin for other BLAS.
    assert_allclose(freq[6:], FV12_THICK, rtol=3e-5)


# ----------------------------------------------------------------------------- box tube


@needs_ccx
def test_aluminium_box_tube_with_end_walls_agrees_with_ccx(tmp_path):
    mesh = extruded_carbody(6.0, 1.0, 1.0, element_size=TUBE_ELEMENT, end_walls=True)
    sections = {name: TUBE_ALUMINIUM for name in mesh.group_names}
    ours, ccx = both_codes(mesh, sections, 10, tmp_path, shapes=True)
    assert np.all(ccx[:6] < 1e-2) and ccx[6] > 20.0, ccx[:7]
    # Measured ours / ccx - 1 at h = 1/16 m (h / t = 6.25): +0.26, +0.11, -0.09, -0.27, +0.09,
    # +0.09, -0.41, +0.12, +0.12, +0.15 %. The largest difference falls with the mesh:
    # 3.3 (h = 0.1, one swapped pair), 1.4 (1/12), 0.71 (1/14), 0.41 (1/16), 0.18 % (1/20),
    # both codes converging from above. 1 % = 2.4 x the measured value.
    assert_allclose(ours, ccx[6:16], rtol=0.01)
    # the deck both codes solved, read back by carbody (fem.inp_reader): the same model (the
    # deck's 10 digits: 1e-8), so the same agreement with ccx on that deck
    deck = read_inp(tmp_path / "body.inp")
    model = shell_model(deck.mesh, deck.sections, deck.node_masses)
    read = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=10).frequency_hz
    assert_allclose(read, ours, rtol=1e-8)
    assert_allclose(read, ccx[6:16], rtol=0.01)
    # and ccx's own modes of that deck on carbody's model (carbody.modes_file): its
    # frequencies; its shapes, completed with the rotations and mass-normalised here, are
    # carbody's own shapes (MAC, pairs of equal frequency compared as planes); ccx's mass
    # normalisation on carbody's M is 1 within the two codes' mass difference (1.1 % measured)
    import yaml

    from fem.mac import modal_assurance_criterion
    from studies.config import load_config
    from studies.models.modes import modal_analysis

    (tmp_path / "deck.yaml").write_text(yaml.safe_dump({"carbody": {
        "model": "deck", "deck": {"file": "body.inp"}, "modes_file": "body.frd"},
        "analysis": {"n_modes": 10}}))
    external = modal_analysis(load_config(tmp_path / "deck.yaml")).modes
    assert_allclose(external.frequency_hz, ccx[6:16], rtol=1e-6)  # printed to 8 digits
    M = model.M
    assert_allclose(external.shapes.T @ (M @ external.shapes), np.eye(10), rtol=0, atol=1e-3)
    own = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=14)
    mac = modal_assurance_criterion(external.shapes, own.shapes)
    # a mode's shape lies in the span of carbody's modes within 1 % of its frequency (14 of
    # them: the order differs near the tenth); measured 0.9996-1.0000
    span = np.array([mac[i][np.abs(own.frequency_hz - f) < 0.01 * f].sum()
                     for i, f in enumerate(external.frequency_hz)])
    assert np.all(span > 0.95), span
    # a vehicle on the tube (light bogies 4 m apart, seats 0.4 m off the axis), on carbody's
    # modes and on ccx's (RMS up to 1.7 % apart, 3 % asserted): the frequencies moving to ccx's
    # explain most of it; what remains (ccx's shapes and mass normalisation) measured up to
    # 1.1 %, 2 % asserted
    import dataclasses

    from studies.analyses.device_variants import device_ride
    from studies.models.reduced_body import reduce_config

    vehicle = {"carbody": {"modes": "fe", "damping_ratio": 0.02},
               "bogies": {"semi_spacing": 2.0, "half_wheelbase": 0.6, "mass": 300.0,
                          "pitch_inertia": 100.0, "primary_stiffness": 1e6,
                          "primary_damping": 1e4, "secondary_stiffness": 1e5,
                          "secondary_damping": 5e3}}
    rides = {}
    for name, extra in (("own", {}), ("ccx", {"modes_file": "body.frd"})):
        (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump({
            "carbody": {"model": "deck", "deck": {"file": "body.inp"}, **extra,
                        "reduction": {"n_modes": 10, "seat_y": 0.4, "radius": 0.2}},
            "analysis": {"n_modes": 10}, "vehicle": vehicle,
            "track": {"speeds_kmh": [100.0, 200.0]}}))
        config = load_config(tmp_path / f"{name}.yaml")
        rides[name] = (config, reduce_config(config)[0])

    def rms(config, body):
        return np.array(device_ride(config, "configured", reduced=body).rms_mps2)

    own_config, own_body = rides["own"]
    ccx_config, ccx_body = rides["ccx"]
    shifted = dataclasses.replace(own_body, frequency_hz=ccx_body.frequency_hz)
    assert_allclose(rms(ccx_config, ccx_body), rms(own_config, shifted), rtol=0.02)
    assert_allclose(rms(ccx_config, ccx_body), rms(own_config, own_body), rtol=0.03)

