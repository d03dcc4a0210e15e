"""Device variants on any carbody: the passive rows against the Wang et al. 2022 reproduction."""

import numpy as np
import pytest

from coupling.device_lqr import lqr_device_plant
from coupling.parameters import Device
from coupling.pseudo_excitation import transmissibility
from coupling.spectral import frequency_grid
from coupling.state_space import displacement, vehicle_state_space
from coupling.vehicle import vehicle_matrices
from studies.analyses.device_variants import device_ride
from studies.config import ConfigError, builtin_config, parse_config
from studies.models.reduced_body import reduce_config
from studies.models.vehicle import build_vehicle
from studies.papers import PT_DEVICE, wang2022


@pytest.fixture(scope="module")
def paper():
    return wang2022(time_domain=False)


@pytest.mark.parametrize("name", ["PT", "PIB"])
def test_passive_variants_equal_the_papers_reproduction(paper, name):
    # the same vehicle (Wang et al. 2022, closed-form modes at 12.3 and 17 Hz), the same band and
    # grid
    ours = device_ride(builtin_config("wang2022"), name)
    np.testing.assert_allclose([v[0] for v in ours.rms_mps2],
                               paper["devices"][name]["rms_mps2"], rtol=1e-12)
    np.testing.assert_allclose([v[0] for v in ours.sperling],
                               paper["devices"][name]["sperling"], rtol=1e-12)


def test_pib_is_the_configured_device():
    config = builtin_config("wang2022")
    a, b = device_ride(config, "PIB"), device_ride(config, "configured")
    assert a.rms_mps2 == b.rms_mps2


def test_active_variants_report_their_forces_and_lower_the_acceleration():
    config = builtin_config("wang2022")
    pib, lqg = device_ride(config, "PIB"), device_ride(config, "LQG")
    assert all(len(f) == 2 and min(f) > 0 for f in lqg.force_rms_n)  # two actuators, N
    assert all(f == [] for f in pib.force_rms_n)
    assert all(a[0] < b[0] for a, b in zip(lqg.rms_mps2, pib.rms_mps2, strict=True))


def test_spectra_integrate_to_the_rms():
    config = builtin_config("wang2022")
    r = device_ride(config, "PT", spectra=True)
    f = np.array(r.frequency_hz)
    df = f[1] - f[0]
    for k, psd in enumerate(r.psd_centre):  # per Hz: sum S df = RMS^2 (Parseval)
        np.testing.assert_allclose(np.sqrt(np.sum(psd) * df), r.rms_mps2[k][0], rtol=1e-12)
    assert r.transmissibility_kmh == 350.0
    # independent computation: the transmissibility of a displacement output at the centre
    # (the report divides the acceleration response by omega^2 instead); rtol: roundoff of
    # the two routes through the eigen solution; atol: at the wheelbase-filter notches both
    # cancel to roundoff of the peak
    pib = build_vehicle(config).devices[0]
    pt = Device(x=pib.x, mass=pib.mass, name="PT", **PT_DEVICE)
    vehicle = build_vehicle(config, devices=[pt])
    system = vehicle_state_space(vehicle_matrices(vehicle), [displacement(12.25)])
    omega, _ = frequency_grid(config.response.band_hz, config.response.lines)
    x = vehicle.wheelset_x
    expected = transmissibility(system, omega, (x - x[0]) / (350.0 / 3.6), 0)
    np.testing.assert_allclose(r.transmissibility_centre, expected, rtol=1e-8,
                               atol=1e-12 * expected.max())


def test_bad_variants_are_config_errors():
    with pytest.raises(ConfigError, match="device: must be one of PT, PIB"):
        device_ride(builtin_config("wang2022"), "MR")
    with pytest.raises(ConfigError, match="has no underframe device"):
        device_ride(parse_config({}), "SAT")


def test_lqr_bounce_output_on_an_fe_body_is_its_rigid_bounce_coordinate():
    # on a reduced FE carbody the coordinate z_b is the rigid-body bounce of the centre of mass
    # (the elastic modes are mass-orthogonal to it); the LQR of SAT and SAIB weighs its
    # acceleration, built here independently from M q'' + C q' + K q = B_f F (rounding of two
    # solves with the same M: 1e-12 of the row)
    config = parse_config({
        "carbody": {"beam": {"elements": 30}, "reduction": {"n_modes": 4}},
        "vehicle": {"carbody": {"modes": "fe"}, "devices": [
            {"x": 12.25, "mass": 4500.0, "stiffness": 160798.0, "damping": 8000.0,
             "inertance": 2080.0}]}})
    body, _ = reduce_config(config)
    vehicle = build_vehicle(config, reduced=body)
    assert vehicle.carbody.x_centre == pytest.approx(body.centre_of_mass[0], abs=1e-12)
    m = vehicle_matrices(vehicle)
    plant = lqr_device_plant(m)
    row = np.linalg.solve(m.M.T, m.unit_row("z_b"))
    expected = np.concatenate([-row @ m.K, -row @ m.C])
    np.testing.assert_allclose(plant.C[0], expected, rtol=0, atol=1e-12 * np.abs(expected).max())
    np.testing.assert_allclose(plant.D_control[0], row @ m.actuator_matrix("device", [0]),
                               rtol=1e-12)
    saib = device_ride(config, "SAIB", reduced=body, speeds_kmh=[200.0, 350.0])
    assert saib.errors == [None, None] and all(f[0] > 0 for f in saib.force_rms_n)
