"""Modal basis selection and modal damping: counts, bands, labels; constant, bands, Rayleigh."""

import numpy as np
import pytest

from reduction.basis import modal_damping, select_modes

F = np.array([8.5, 14.1, 19.8, 23.4, 38.9, 45.9])
LABELS = ("1st vertical bending", "1st lateral bending", "1st torsion", "2nd vertical bending",
          "2nd lateral bending", "3rd vertical bending")


def test_count_keeps_the_lowest():
    assert select_modes(F, n_modes=3).tolist() == [0, 1, 2]
    assert select_modes(F, n_modes=0).tolist() == []
    assert select_modes(F, n_modes=99).tolist() == list(range(6))


def test_band_and_labels_filter_before_the_count():
    assert select_modes(F, band_hz=(10.0, 40.0)).tolist() == [1, 2, 3, 4]
    assert select_modes(F, LABELS, label_contains=("Vertical Bending",)).tolist() == [0, 3, 5]
    assert select_modes(F, LABELS, n_modes=2, band_hz=(10.0, 50.0),
                        label_contains=("vertical",)).tolist() == [3, 5]


def test_selection_by_label_needs_one_label_per_mode():
    with pytest.raises(ValueError, match="one label per mode"):
        select_modes(F, LABELS[:2], label_contains=("torsion",))


def test_rayleigh_damping_is_alpha_over_two_omega_plus_beta_omega_over_two():
    # textbook: C = alpha M + beta K gives 2 zeta omega = alpha + beta omega^2
    omega = 2 * np.pi * F
    zeta = modal_damping(omega, "rayleigh", alpha=0.5, beta=2e-4)
    np.testing.assert_allclose(2 * zeta * omega, 0.5 + 2e-4 * omega**2, rtol=1e-14)


def test_band_table_takes_the_first_row_at_or_above_the_frequency():
    zeta = modal_damping(2 * np.pi * F, "bands", bands=((15.0, 0.01), (30.0, 0.02)))
    assert zeta.tolist() == [0.01, 0.01, 0.02, 0.02, 0.02, 0.02]


def test_constant_and_bad_kinds():
    assert modal_damping(np.ones(3), "constant", 0.03).tolist() == [0.03] * 3
    with pytest.raises(ValueError, match="must be one of"):
        modal_damping(np.ones(3), "hysteretic")
    with pytest.raises(ValueError, match="must increase"):
        modal_damping(np.ones(3), "bands", bands=((20.0, 0.01), (10.0, 0.02)))
