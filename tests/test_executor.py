"""Executors: this process, a process pool and a real Dask LocalCluster on loopback give the
same answers; a sweep and a particle swarm on Dask equal their local runs bit for bit."""

import copy
import math
import sys

import numpy as np
import pytest
from test_swarm import LOWER, UPPER, shifted_sphere
from test_sweep import FE, config_of, same

from coupling.swarm import particle_swarm
from studies.analyses.executor import executor
from studies.analyses.sweep import sweep
from studies.config import ConfigError

ITEMS = [0.0, 1.0, 2.0, 9.0, 16.0]


@pytest.mark.parametrize("workers", [1, 2])
def test_local_map_submit_and_as_completed(workers):
    with executor("local", workers=workers) as ex:
        assert ex.kind == "local"
        assert ex.map(math.sqrt, ITEMS) == [math.sqrt(v) for v in ITEMS]
        futures = {ex.submit(math.sqrt, v): v for v in ITEMS}
        done = {futures[f]: f.result() for f in ex.as_completed(futures)}
        assert done == {v: math.sqrt(v) for v in ITEMS}
        failing = ex.submit(math.sqrt, -1.0)
        assert list(ex.as_completed([failing])) == [failing]
        with pytest.raises(ValueError, match="math domain error"):
            failing.result()
        with pytest.raises(ValueError, match="math domain error"):
            ex.map(math.sqrt, [1.0, -1.0])


def test_one_worker_runs_in_this_process_when_asked():
    calls = []
    with executor("local", workers=1) as ex:
        future = ex.submit(calls.append, 1)  # run when its result is asked for
        assert calls == []
        future.result()
        future.result()
        assert calls == [1] and ex.description == "local (in this process)"


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(kind="ray"), "sweep.executor: must be one of local, dask, got 'ray'"),
    (dict(kind="local", scheduler="tcp://h:8786"), "set executor: dask"),
    (dict(workers=0), "sweep.workers: must be an integer >= 1, got 0"),
])
def test_bad_executor_arguments(kwargs, match):
    with pytest.raises(ConfigError, match=match), executor(**kwargs):
        pass


def test_missing_dask_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    with pytest.raises(ConfigError, match=r"pip install 'carbody\[dask\]'"), \
            executor("dask", "tcp://127.0.0.1:8786"):
        pass


# ---------------------------------------------------------------- a real Dask cluster
@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip(
        "distributed", reason="Dask's distributed is not installed: pip install 'carbody[dask]'")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                                  dashboard_address=None, processes=True) as local:
        yield local.scheduler_address


def test_dask_map_submit_and_as_completed(cluster):
    with executor("dask", cluster) as ex:
        assert ex.kind == "dask" and cluster in ex.description
        assert ex.map(math.sqrt, ITEMS) == [math.sqrt(v) for v in ITEMS]
        futures = {ex.submit(math.sqrt, v): v for v in ITEMS}
        assert {futures[f]: f.result() for f in ex.as_completed(futures)} == {
            v: math.sqrt(v) for v in ITEMS}
        with pytest.raises(ValueError, match="math domain error"):
            ex.submit(math.sqrt, -1.0).result()


def test_sweep_on_dask_equals_the_local_run_bit_for_bit(cluster, tmp_path):
    local = sweep(config_of(FE, tmp_path / "local", workers=2))
    on_dask = sweep(config_of(FE, tmp_path / "dask"), scheduler=cluster)
    assert on_dask.executor == f"dask ({cluster})" and same(on_dask, local)
    data = copy.deepcopy(FE)
    data["sweep"].update(scheduler=cluster)  # a scheduler in the config implies dask
    from_config = sweep(config_of(data, tmp_path / "config"))
    assert from_config.executor == f"dask ({cluster})" and same(from_config, local)


def test_dask_without_a_scheduler_starts_a_local_cluster(tmp_path):
    pytest.importorskip("distributed", reason="Dask's distributed is not installed")
    data = copy.deepcopy(FE)
    data["sweep"].update(executor="dask", workers=1)
    on_dask = sweep(config_of(data, tmp_path / "dask"))
    assert on_dask.executor == "dask (a local cluster)"
    assert same(on_dask, sweep(config_of(FE, tmp_path / "local", workers=1)))


def test_swarm_on_dask_equals_the_builtin_map(cluster):
    kwargs = dict(n_particles=8, n_iterations=6, seed=2)
    serial = particle_swarm(shifted_sphere, LOWER, UPPER, **kwargs)
    with executor("dask", cluster) as ex:
        distributed = particle_swarm(shifted_sphere, LOWER, UPPER, map=ex.map, **kwargs)
    np.testing.assert_array_equal(distributed.history, serial.history)
    np.testing.assert_array_equal(distributed.best, serial.best)


def test_unreachable_scheduler_is_a_clear_error():
    pytest.importorskip("distributed", reason="Dask's distributed is not installed")
    with pytest.raises(ConfigError, match="cannot connect to the Dask scheduler"), \
            executor("dask", "tcp://127.0.0.1:9", timeout=1.0):
        pass
