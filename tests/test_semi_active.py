"""Semi-active limits: power injection share, clipped-optimal force, realisable force.

Sign convention as in coupling/semi_active.py: force on body 1 in +z, v_rel = v_1 - v_2, so a
passive damper is F = -c v_rel. Expected values are computed by hand in each test.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from coupling.checks import ControlError
from coupling.semi_active import clip_semi_active, power_injection_share, realisable_force


def test_power_injection_share_conventions():
    rng = np.random.default_rng(9)
    v = rng.standard_normal(1000)
    assert power_injection_share(-2e4 * v, v) == 0.0  # passive damper F = -c v_rel
    assert power_injection_share(+2e4 * v, v) == 1.0  # "anti-damper"
    n = 400  # one period, random sampling phase: each of the 4 sign changes of F v moves the
    t = (np.arange(n) + rng.random()) / n  # count by at most one sample, so |share - 1/2| <= 2/n
    share = power_injection_share(np.sin(2 * np.pi * t), np.cos(2 * np.pi * t))
    assert abs(share - 0.5) <= 2 / n
    with pytest.raises(ControlError, match=r"relative_velocity: expected shape \(3,\)"):
        power_injection_share(np.zeros(3), np.zeros(4))


def test_clip_semi_active_keeps_dissipative_parts():
    t = np.linspace(0, 1, 101)
    F, v = np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)
    Fc = clip_semi_active(F, v)
    keep = F * v <= 0
    assert np.array_equal(Fc[keep], F[keep])
    assert not Fc[~keep].any()
    assert power_injection_share(Fc, v) == 0.0


def test_realisable_force_of_adjustable_damper_and_inerter():
    v, a = np.array([1.0, -1.0, 0.0, 2.0]), np.array([0.0, 0.0, 1.0, -1.0])
    F = np.array([-5.0, -5.0, 3.0, -1.0])
    # damper c in [1, 4]: at v = 1 the force lies in [-4, -1]; at v = -1 in [1, 4]; v = 0 -> 0
    assert_allclose(realisable_force(F, v, damping_range=(1.0, 4.0)), [-4.0, 1.0, 0.0, -2.0])
    # plus inerter b in [0, 2]: at v = 0, a = 1 the force lies in [-2, 0]
    out = realisable_force(F, v, a, damping_range=(1.0, 4.0), inertance_range=(0.0, 2.0))
    assert_allclose(out, [-4.0, 1.0, 0.0, -1.0])
    assert power_injection_share(realisable_force(F, v), v) == 0.0  # default: any damper c >= 0
    with pytest.raises(ControlError, match="relative_acceleration is required"):
        realisable_force(F, v, inertance_range=(0.0, 1.0))


def test_solved_loop_is_a_fixed_point_and_the_corners_bound_it():
    from coupling.semi_active import reachable_force_interval, solve_realisable_force

    v, a0 = np.array([1.0, 0.0, -0.5]), np.array([0.0, 2.0, 1.0])
    g, c, b = 0.1, (1.0, 4.0), (0.0, 2.0)
    # by hand, F = (-c v - b a0) / (1 + b g): at v = 1, a0 = 0 the corners are -1, -4 (b = 0)
    # and -1/1.2, -4/1.2; at v = 0, a0 = 2: 0 and -4/1.2
    low, high = reachable_force_interval(v, a0, g, c, b)
    assert_allclose(low[:2], [-4.0, -4.0 / 1.2], rtol=1e-15)
    assert_allclose(high[:2], [-1.0 / 1.2, 0.0], rtol=1e-15)
    F = solve_realisable_force([-10.0, 10.0, 3.0], v, a0, g, c, b)
    # consistency of the loop: F is the realisable force at its own a = a0 + g F
    assert_allclose(F, realisable_force([-10.0, 10.0, 3.0], v, a0 + g * F, c, b), rtol=1e-15)
    # without the loop (g = 0) it is realisable_force itself
    assert_allclose(solve_realisable_force([-10.0, 10.0, 3.0], v, a0, 0.0, c, b),
                    realisable_force([-10.0, 10.0, 3.0], v, a0, c, b), rtol=0)
    with pytest.raises(ControlError, match="damping_range must be"):
        realisable_force(F, v, damping_range=(np.nan, 1.0))
    with pytest.raises(ControlError, match="acceleration_per_force"):
        solve_realisable_force(F, v, a0, -1.0, c, b)
