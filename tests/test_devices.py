"""Device variants on any carbody: the passive rows against the seed-000 reproduction."""

import numpy as np
import pytest

from studies.config import ConfigError, builtin_config, parse_config
from studies.devices import device_ride
from studies.papers import wang2022


@pytest.fixture(scope="module")
def paper():
    return wang2022(time_domain=False)


@pytest.mark.parametrize("name", ["PT", "PIB"])
def test_passive_variants_equal_the_papers_reproduction(paper, name):
    # the same vehicle (seed 000, closed-form modes at 12.3 and 17 Hz), the same band and grid
    ours = device_ride(builtin_config("wang2022"), name)
    np.testing.assert_allclose([v[0] for v in ours["rms_mps2"]],
                               paper["devices"][name]["rms_mps2"], rtol=1e-12)
    np.testing.assert_allclose([v[0] for v in ours["sperling"]],
                               paper["devices"][name]["sperling"], rtol=1e-12)


def test_pib_is_the_configured_device():
    config = builtin_config("wang2022")
    a, b = device_ride(config, "PIB"), device_ride(config, "configured")
    assert a["rms_mps2"] == b["rms_mps2"]


def test_active_variants_report_their_forces_and_lower_the_acceleration():
    config = builtin_config("wang2022")
    pib, lqg = device_ride(config, "PIB"), device_ride(config, "LQG")
    assert all(len(f) == 2 and min(f) > 0 for f in lqg["force_rms_n"])  # two actuators, N
    assert all(f == [] for f in pib["force_rms_n"])
    assert all(a[0] < b[0] for a, b in zip(lqg["rms_mps2"], pib["rms_mps2"], strict=True))


def test_spectra_integrate_to_the_rms():
    config = builtin_config("wang2022")
    r = device_ride(config, "PT", spectra=True)
    f = np.array(r["frequency_hz"])
    df = f[1] - f[0]
    for k, psd in enumerate(r["psd_centre"]):  # per Hz: sum S df = RMS^2 (Parseval)
        np.testing.assert_allclose(np.sqrt(np.sum(psd) * df), r["rms_mps2"][k][0], rtol=1e-12)
    assert r["transmissibility_kmh"] == 350.0
    t = np.array(r["transmissibility_centre"])
    # below the body bounce (about 1 Hz) the body follows the track: between 1 and its peak
    assert 1.0 < t[0] < t.max() and np.all(np.isfinite(t))


def test_bad_variants_are_config_errors():
    with pytest.raises(ConfigError, match="device: must be one of PT, PIB"):
        device_ride(builtin_config("wang2022"), "MR")
    with pytest.raises(ConfigError, match="has no underframe device"):
        device_ride(parse_config({}), "SAT")
