"""Beams of a user's deck (B31 with *BEAM SECTION; CBAR with PBAR): a free-free rectangular
bar along x in each format against the closed forms of its modes.

Euler-Bernoulli bending, free-free: f_1 = 4.7300407449^2 / (2 pi L^2) sqrt(E I / (rho A)), in the
plane each second moment bends (I11 = a b^3 / 12 in the t-n2 plane for Abaqus' RECT a x b;
Nastran's I1 in plane 1, the plane of the orientation vector). Torsion, free-free bar:
f_1 = 1 / (2 L) sqrt(G J / (rho I_p)), J of the rectangle by Saint-Venant's series, I_p the
polar moment. 100 elements: Hermite bending converges as h^4 (error 3.5e-9 measured), the
linear torsion bar as h^2 (4.1e-5 measured); tolerances 1e-6 and 3e-4.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from fem.bdf_reader import read_bdf
from fem.deck import DeckError
from fem.eigen import free_free_modes
from fem.inp_reader import beam_shape, read_inp
from fem.shell import shell_model

L, N, A_SIDE, B_SIDE = 10.0, 100, 0.1, 0.2  # m: a along y (n1), b along z (n2)
E, NU, RHO = 210e9, 0.3, 7850.0


def inp_text(n1="0., 1., 0."):
    lines = ["*NODE"] + [f"{i + 1}, {L * i / N:.12g}, 0, 0" for i in range(N + 1)]
    lines += ["*ELEMENT, TYPE=B31, ELSET=BAR"] + [f"{i + 1}, {i + 1}, {i + 2}" for i in range(N)]
    lines += ["*MATERIAL, NAME=STEEL", "*ELASTIC", f"{E:.10g}, {NU}", "*DENSITY", f"{RHO}",
              "*BEAM SECTION, ELSET=BAR, MATERIAL=STEEL, SECTION=RECT", f"{A_SIDE}, {B_SIDE}",
              n1, "*STEP", "*FREQUENCY", "12", "*END STEP"]
    return "\n".join(lines) + "\n"


def bdf_text():
    area, i11, i22, torsion = beam_shape("RECT", (A_SIDE, B_SIDE))
    lines = ["BEGIN BULK"] + [f"GRID,{i + 1},,{L * i / N:.12g},0.,0." for i in range(N + 1)]
    lines += [f"CBAR,{i + 1},7,{i + 1},{i + 2},0.,0.,1." for i in range(N)]
    lines += [f"PBAR,7,1,{area:.12g},{i11:.12g},{i22:.12g},{torsion:.12g}",
              f"MAT1,1,{E:.10g},,{NU},{RHO}", "ENDDATA"]
    return "\n".join(lines) + "\n"


def frequencies(deck):
    model = shell_model(deck.mesh, deck.sections, deck.node_masses,
                        frame_section=deck.beam_section, beam_orientation=deck.beam_orientation)
    return free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=16).frequency_hz


def closed_forms():
    area, i11, i22, torsion = beam_shape("RECT", (A_SIDE, B_SIDE))
    beta = 4.730040744862704  # first root of cos(x) cosh(x) = 1
    bending = beta**2 / (2 * np.pi * L**2) * np.sqrt(E * np.array([i11, i22]) / (RHO * area))
    G = E / (2 * (1 + NU))
    twist = 1 / (2 * L) * np.sqrt(G * torsion / (RHO * (i11 + i22)))
    return bending, twist


@pytest.mark.parametrize("kind", ["inp", "bdf"])
def test_a_rectangular_bar_has_the_closed_form_frequencies(kind, tmp_path):
    path = tmp_path / f"bar.{kind}"
    path.write_text(inp_text() if kind == "inp" else bdf_text())
    deck = (read_inp if kind == "inp" else read_bdf)(path)
    f = frequencies(deck)
    (vertical, lateral), twist = closed_forms()
    for expected in (vertical, lateral):  # first bending in the x-z and the x-y plane
        assert np.min(np.abs(f / expected - 1)) < 1e-6, (expected, f)
    assert np.min(np.abs(f / twist - 1)) < 3e-4, (twist, f)


def test_the_section_turns_with_its_n1_direction(tmp_path):
    # n1 along z instead of y: a (0.1 m) now lies along z, so the x-z plane bends with
    # I22 = b a^3 / 12 and the x-y plane with I11; the frequencies are the same pair, but the
    # lower one now moves the bar along z
    path = tmp_path / "bar.inp"
    path.write_text(inp_text("0., 0., 1."))
    deck = read_inp(path)
    model = shell_model(deck.mesh, deck.sections, deck.node_masses,
                        frame_section=deck.beam_section, beam_orientation=deck.beam_orientation)
    modes = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=8)
    (vertical, lateral), _ = closed_forms()
    first = int(np.argmin(np.abs(modes.frequency_hz / lateral - 1)))  # the softer bending
    shape = modes.shapes[:, first].reshape(-1, 6)
    assert np.abs(shape[:, 2]).max() > 1e3 * np.abs(shape[:, 1]).max()  # along z, not y
    assert_allclose(modes.frequency_hz[first], lateral, rtol=1e-6)


def test_a_beam_section_carbody_cannot_model_is_refused_with_its_line(tmp_path):
    path = tmp_path / "bar.inp"
    path.write_text(inp_text().replace("SECTION=RECT", "SECTION=HEX"))
    with pytest.raises(DeckError, match=r"line 209: \*BEAM SECTION, SECTION=HEX"):
        read_inp(path)
    path.write_text(inp_text("1., 0., 0."))
    with pytest.raises(DeckError, match=r"n1 = \[1.0, 0.0, 0.0\] is along beam element 1"):
        read_inp(path)
    path = tmp_path / "bar.bdf"
    path.write_text(bdf_text().replace("CBAR,1,7,1,2,0.,0.,1.", "CBAR,1,7,1,2,0.,0.,1.,,1"))
    with pytest.raises(DeckError, match=r"CBAR 1: pin flags, offsets or warping"):
        read_bdf(path)
