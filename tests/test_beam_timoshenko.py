"""Timoshenko beam elements against the free-free Timoshenko frequency equation.

Theory of the convergence order: the interdependent-interpolation element solves the static
Timoshenko equations exactly, so its shear strain is constant along an element. Under the
distributed inertia load of a vibration mode the exact shear strain varies linearly, so the
shear part of the energy is approximated to O(h^2): the frequency error is O(h^2), with a
constant proportional to rho A omega^2 h^2 / (kappa G A) that vanishes in the Euler-Bernoulli
limit, where the element becomes the cubic Hermite element and the order is 4 again.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from fem.beam_euler_bernoulli import hermite_bending_matrices
from fem.beam_timoshenko import timoshenko_bending_matrices
from fem.carbody import beam_carbody
from fem.closed_forms import euler_bernoulli_frequencies
from fem.eigen import free_free_modes
from fem.labels import mode_labels
from fem.properties import BeamSection
from fem.timoshenko_closed_forms import timoshenko_frequencies

# A stocky steel beam of rectangular section: L / r = 10 with r = sqrt(I / A) = 0.1 m.
E, G, KAPPA, RHO = 210e9, 210e9 / 2.6, 5.0 / 6.0, 7850.0
AREA, LENGTH = 0.01, 1.0


def steel_section(radius_of_gyration):
    inertia = AREA * radius_of_gyration**2
    stiff = 100.0  # other directions far stiffer, so the first modes are vertical bending
    return BeamSection(
        EA=E * AREA, EI_vertical=E * inertia, EI_lateral=stiff * E * inertia,
        GJ=stiff * G * inertia, mass_per_length=RHO * AREA, polar_inertia=RHO * inertia,
        shear_stiffness_vertical=KAPPA * G * AREA, shear_stiffness_lateral=KAPPA * G * AREA,
        rotary_inertia_vertical=RHO * inertia, rotary_inertia_lateral=stiff * RHO * inertia,
    )


def vertical_omega(section, n_elements, n_wanted, theory="timoshenko"):
    model = beam_carbody(LENGTH, n_elements, section, theory=theory)
    modes = free_free_modes(model.K, model.M, model.rigid_body_modes(), n_modes=3 * n_wanted)
    labels = mode_labels(model.K, modes.shapes)
    pick = [i for i, label in enumerate(labels) if "vertical bending" in label][:n_wanted]
    assert len(pick) == n_wanted
    return modes.omega[pick]


def closed_form(section, n):
    return timoshenko_frequencies(
        n, LENGTH, section.EI_vertical, section.shear_stiffness_vertical,
        section.mass_per_length, section.rotary_inertia_vertical,
    )


def test_stocky_beam_matches_the_timoshenko_frequency_equation():
    section = steel_section(0.1)
    exact = closed_form(section, 5)
    # shear matters here: the fifth frequency is a quarter of its Euler-Bernoulli value
    eb = euler_bernoulli_frequencies(5, LENGTH, section.EI_vertical, section.mass_per_length)
    assert exact[4] / eb[4] < 0.3
    # Tolerance 1e-4. Measured at 320 elements: 3e-6 .. 4.7e-5 (O(h^2), see above).
    assert_allclose(vertical_omega(section, 320, 5), exact, rtol=1e-4)


def test_observed_order_of_the_frequency_error_is_two():
    section = steel_section(0.1)
    exact = closed_form(section, 3)
    n_elements = np.array([20, 40, 80, 160])
    errors = np.array([vertical_omega(section, n, 3) / exact - 1 for n in n_elements])
    assert np.all(errors > 0), "consistent mass: the FE frequencies are upper bounds"
    for mode in range(3):
        rate = np.polyfit(np.log(LENGTH / n_elements), np.log(errors[:, mode]), 1)[0]
        assert abs(rate - 2.0) < 0.1, f"mode {mode + 1}: observed order {rate:.3f}, theory 2"


def test_slender_beam_tends_to_euler_bernoulli():
    # L / r = 1e4: shear and rotary inertia lower the frequencies by about
    # (lambda r / L)^2 (1 + E / (kappa G)) / 2, at most 6e-6 for the fifth mode.
    section = steel_section(1e-4)
    fe = vertical_omega(section, 200, 5)
    eb = euler_bernoulli_frequencies(5, LENGTH, section.EI_vertical, section.mass_per_length)
    timoshenko = closed_form(section, 5)
    assert_allclose(fe, eb, rtol=1e-5)
    # and the remaining difference is the Timoshenko effect itself, not an element error:
    # the FE error of 200 elements is below 4e-8 here (Hermite-like, O(h^4), as in
    # tests/test_beam_euler_bernoulli.py), so 1e-7.
    assert_allclose(fe / eb - 1, timoshenko / eb - 1, atol=1e-7)


def test_without_shear_flexibility_or_rotary_inertia_it_is_the_hermite_element():
    length = np.array([0.7, 1.3])
    EI, m = np.array([2.0, 5.0]), np.array([3.0, 1.0])
    K, M = timoshenko_bending_matrices(length, EI, np.full(2, np.inf), m, np.zeros(2))
    K_h, M_h = hermite_bending_matrices(length, EI, m)
    assert_allclose(K, K_h, rtol=1e-13, atol=1e-13)
    assert_allclose(M, M_h, rtol=1e-13, atol=1e-15)


def test_stiffness_is_the_exact_timoshenko_element_stiffness():
    # Przemieniecki's closed-form stiffness with Phi = 12 EI / (kappa G A L^2)
    L, EI, kGA = 0.5, 2.0, 10.0
    phi = 12 * EI / (kGA * L**2)
    expected = EI / ((1 + phi) * L**3) * np.array([
        [12, 6 * L, -12, 6 * L],
        [6 * L, (4 + phi) * L**2, -6 * L, (2 - phi) * L**2],
        [-12, -6 * L, 12, -6 * L],
        [6 * L, (2 - phi) * L**2, -6 * L, (4 + phi) * L**2],
    ])
    K, _ = timoshenko_bending_matrices(np.array([L]), np.array([EI]), np.array([kGA]),
                                       np.array([1.0]), np.array([0.1]))
    assert_allclose(K[0], expected, rtol=1e-13)
    # a cantilever tip deflection: bending plus shear, P L^3 / (3 EI) + P L / (kappa G A)
    tip = np.linalg.solve(K[0][2:, 2:], [1.0, 0.0])[0]
    assert tip == pytest.approx(L**3 / (3 * EI) + L / kGA, rel=1e-13)
