"""Shared fixtures: small beam carbodies, and a count of the cache's FE solves."""

import pytest
from beams import KHADANGA_LENGTH, khadanga_section

import studies.models.cache as cache
from fem.carbody import beam_carbody
from studies.models.modes import modal_analysis


@pytest.fixture(scope="session")
def small_beam():
    """A 40-element Euler-Bernoulli Khadanga and Lee beam (246 DOF)."""
    return beam_carbody(KHADANGA_LENGTH, 40, khadanga_section())


@pytest.fixture
def solves(monkeypatch):
    """Counts the FE modal analyses the cache runs (its misses)."""
    calls = []

    def counting(config):
        calls.append(config.analysis.n_modes)
        return modal_analysis(config)

    monkeypatch.setattr(cache, "modal_analysis", counting)
    return calls
