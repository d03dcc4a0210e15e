"""``carbody sweep``: points equal direct device_ride calls, FE solved once, resume, errors.

Every number is checked against :func:`studies.analyses.device_variants.device_ride` on the point's
own config, bit for bit: the sweep only distributes and stores that call.
"""

import copy
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

import studies.analyses.sweep as sweep_module
import studies.models.cache as cache
from studies.analyses.device_variants import device_ride
from studies.analyses.sweep import resolve_path, sweep, sweep_configs
from studies.cli import main
from studies.config import ConfigError, parse_config
from studies.models.modes import modal_analysis
from studies.models.reduced_body import reduce_config

DEVICE = {"x": 12.25, "mass": 4500.0, "stiffness": 1.6e5, "damping": 8e3, "inertance": 2000.0}
CLOSED = {
    "carbody": {"beam": {"elements": 30}},
    "vehicle": {"devices": [DEVICE]},
    "track": {"spectrum": "german_low", "speeds_kmh": [200.0, 300.0]},
    "response": {"lines": 200},
    "sweep": {"path": "vehicle.devices[0].inertance", "values": [0.0, 2000.0],
              "devices": ["PT", "PIB", "SAT"]},
}
FE = {
    "carbody": {"beam": {"elements": 30}, "reduction": {"n_modes": 6}},
    "analysis": {"n_modes": 8},
    "vehicle": {"carbody": {"modes": "fe"}, "devices": [DEVICE]},
    "track": {"speeds_kmh": [250.0]},
    "response": {"lines": 200},
    "sweep": {"path": "vehicle.bogies.secondary_stiffness", "values": [3.0e5, 4.0e5],
              "devices": ["PIB", "configured"]},
}
TIMING = ("executor", "seconds", "resumed_points")
REAL_POINT_TASK = sweep_module._point_task


def config_of(data, tmp_path, **sweep_keys):
    data = copy.deepcopy(data)
    data["sweep"].update(cache_dir=str(tmp_path / "cache"), **sweep_keys)
    return parse_config(data)


def same(a, b):
    """Two sweep results equal in every number and name (not in timing)."""
    return {k: v for k, v in a.to_json().items() if k not in TIMING} == \
        {k: v for k, v in b.to_json().items() if k not in TIMING}


@pytest.fixture
def solves(monkeypatch):
    calls = []

    def counting(config):
        calls.append(config.carbody.beam.EI_vertical)
        return modal_analysis(config)

    monkeypatch.setattr(cache, "modal_analysis", counting)
    return calls


def test_closed_form_points_are_device_ride_calls(tmp_path):
    config = config_of(CLOSED, tmp_path, workers=1)
    result = sweep(config)
    assert result.values == [0.0, 2000.0] and result.devices == ["PT", "PIB", "SAT"]
    assert result.speeds_kmh == [200.0, 300.0] and result.resumed_points == 0
    points = iter(result.points)
    for i, value_config in enumerate(sweep_configs(config)):
        assert value_config.vehicle.devices[0].inertance == CLOSED["sweep"]["values"][i]
        for j, device in enumerate(CLOSED["sweep"]["devices"]):
            point = next(points)
            direct = device_ride(value_config, device).to_json()
            assert {k: point[k] for k in direct} == direct  # bit for bit
            assert point["value"] == CLOSED["sweep"]["values"][i]
            assert result.rms_centre_mps2[i][j] == [row[0] for row in direct["rms_mps2"]]
            assert result.sperling_centre[i][j] == [row[0] for row in direct["sperling"]]
            assert result.errors[i][j] == direct["errors"] == [None, None]
    # PT and SAT replace the configured device by Wang et al. 2022's PT: the inertance cannot matter
    assert result.rms_centre_mps2[0][0] == result.rms_centre_mps2[1][0]
    assert result.rms_centre_mps2[0][1] != result.rms_centre_mps2[1][1]


def test_fe_carbody_is_solved_once_and_points_match_a_fresh_solve(tmp_path, solves):
    config = config_of(FE, tmp_path, workers=1)
    result = sweep(config)
    assert len(solves) == 1  # a vehicle parameter: one carbody for both values
    points = iter(result.points)
    for value_config in sweep_configs(config):
        body, _ = reduce_config(value_config)  # solved from scratch, with node shapes
        for device in FE["sweep"]["devices"]:
            direct = device_ride(value_config, device, reduced=body).to_json()
            point = next(points)
            assert {k: point[k] for k in direct} == direct
    again = sweep(config)
    assert len(solves) == 1 and again.resumed_points == 4 and same(again, result)


def test_a_carbody_sweep_solves_each_body_once_and_the_cache_serves_the_rerun(tmp_path, solves):
    data = copy.deepcopy(FE)
    data["sweep"] = {"path": "carbody.beam.EI_vertical", "values": [4.0e9, 5.0e9, 4.0e9],
                     "devices": ["PIB"]}
    config = config_of(data, tmp_path, workers=1)
    result = sweep(config)
    assert solves == [4.0e9, 5.0e9]  # the repeated value is the same body
    assert result.points[0] == result.points[2]
    first = sweep_configs(config)[1]
    assert {k: result.points[1][k] for k in ("rms_mps2", "sperling")} == {
        k: getattr(device_ride(first, "PIB", reduced=reduce_config(first)[0]), k)
        for k in ("rms_mps2", "sperling")}
    # the point files gone, the FE cache kept: the rerun computes the points, solves nothing
    for path in (tmp_path / "cache" / "sweeps").rglob("*.json"):
        path.unlink()
    again = sweep(config)
    assert solves == [4.0e9, 5.0e9] and again.resumed_points == 0 and same(again, result)


def test_an_int_key_takes_integer_values(tmp_path):
    data = copy.deepcopy(CLOSED)
    data["sweep"] = {"path": "response.lines", "values": [100.0, 150.0], "devices": ["PIB"]}
    config = config_of(data, tmp_path, workers=1)
    assert resolve_path(config, "response.lines") == "int"
    configs = sweep_configs(config)
    assert [c.response.lines for c in configs] == [100, 150]
    assert all(isinstance(c.response.lines, int) for c in configs)
    result = sweep(config)
    assert result.points[1]["rms_mps2"] == device_ride(configs[1], "PIB").rms_mps2


@pytest.mark.parametrize(("path", "kind"), [
    ("response.band_hz[1]", "float"), ("carbody.beam.elements", "int"),
    ("vehicle.carbody.mass", "float"),  # null here: the beam's mass, but a number key
    ("vehicle.devices[0].stiffness", "float"),
])
def test_number_keys_of_every_kind_resolve(path, kind, tmp_path):
    config = config_of(CLOSED, tmp_path)
    assert resolve_path(config, path) == kind


def test_resume_after_an_interruption_runs_only_the_rest(tmp_path, monkeypatch):
    reference = sweep(config_of(CLOSED, tmp_path / "reference", workers=1))
    config = config_of(CLOSED, tmp_path, workers=1)
    calls = []

    def interrupted_after_2(*args):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append(args[1])
        return REAL_POINT_TASK(*args)

    monkeypatch.setattr(sweep_module, "_point_task", interrupted_after_2)
    with pytest.raises(KeyboardInterrupt):
        sweep(config)
    saved = list((tmp_path / "cache" / "sweeps").rglob("*.json"))
    assert len(saved) == 2 and not list((tmp_path / "cache").rglob("*.tmp"))
    calls.clear()

    def counted(*args):
        calls.append(args[1])
        return REAL_POINT_TASK(*args)

    monkeypatch.setattr(sweep_module, "_point_task", counted)
    resumed = sweep(config)
    assert len(calls) == 6 - 2 and resumed.resumed_points == 2
    assert same(resumed, reference)


def test_a_corrupt_point_file_is_run_again(tmp_path, caplog):
    config = config_of(CLOSED, tmp_path, workers=1)
    first = sweep(config)
    files = sorted((tmp_path / "cache" / "sweeps").rglob("*.json"))
    files[0].write_text(files[0].read_text()[:40])
    files[1].write_text(json.dumps({"schema": "carbody.sweep-point/1", "key": "other"}))
    files[2].write_text("[1, 2]")
    again = sweep(config)
    assert again.resumed_points == 3 and same(again, first)
    assert "unreadable" in caplog.text and "does not match its name" in caplog.text


def test_process_pool_equals_this_process_bit_for_bit(tmp_path):
    inline = sweep(config_of(FE, tmp_path / "a", workers=1))
    pool = sweep(config_of(FE, tmp_path / "b", workers=2))
    assert pool.executor == "local (2 processes)" and same(pool, inline)


def test_command_writes_the_json(tmp_path, capsys):
    path = tmp_path / "sweep.yaml"
    data = copy.deepcopy(CLOSED)
    data["sweep"]["cache_dir"] = str(tmp_path / "cache")
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "out.json"
    assert main(["sweep", str(path), "--json", str(out), "--workers", "1"]) == 0
    written = json.loads(out.read_text())
    assert written["rms_centre_mps2"] == sweep(parse_config(data)).rms_centre_mps2
    assert "6 points" in capsys.readouterr().out


# ---------------------------------------------------------------- Ctrl-C on a real process
def slow_point_task(*args):
    """The first point runs; every other one waits while the hold folder exists.

    So the interrupt always lands in the middle of the sweep, however loaded the machine: the
    sweep cannot finish before it (the interrupted pool terminates the waiting workers).
    """
    hold = Path(os.environ["CARBODY_TEST_HOLD"])
    try:
        os.close(os.open(hold / "first", os.O_CREAT | os.O_EXCL))
    except FileExistsError:
        deadline = time.monotonic() + 60
        while hold.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
    return REAL_POINT_TASK(*args)


DRIVER = """
import sys
import studies.analyses.sweep, test_sweep
studies.analyses.sweep._point_task = test_sweep.slow_point_task
from studies.cli import main
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.skipif(sys.platform == "win32", reason="process groups and SIGINT are POSIX")
def test_ctrl_c_keeps_the_finished_points_and_the_rerun_completes(tmp_path, monkeypatch):
    data = copy.deepcopy(CLOSED)
    data["sweep"].update(values=[0.0, 1000.0, 2000.0, 3000.0], cache_dir=str(tmp_path / "c"))
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    hold = tmp_path / "hold"
    hold.mkdir()
    env = {**os.environ, "CARBODY_TEST_HOLD": str(hold), "PYTHONPATH": os.pathsep.join(
        [str(Path(__file__).parent), str(Path(__file__).parents[1]),
         os.environ.get("PYTHONPATH", "")])}
    process = subprocess.Popen(
        [sys.executable, "-c", DRIVER, "sweep", str(path), "--json", str(tmp_path / "o.json"),
         "--workers", "2"], env=env, start_new_session=True, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True)
    points = tmp_path / "c" / "sweeps"
    deadline = time.monotonic() + 120
    while not list(points.rglob("*.json")) and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
    # generous margins: a loaded machine (the whole suite on 2 cores) is slow, not wrong
    out, err = process.communicate(timeout=120)
    assert process.returncode == 130, (out[-2000:], err[-2000:])
    assert "run the same command again to resume" in out
    saved = len(list(points.rglob("*.json")))
    assert saved == 1 and not list(points.rglob("*.tmp"))  # only the first point ran
    calls = []

    def counted(*args):
        calls.append(args[1])
        return REAL_POINT_TASK(*args)

    monkeypatch.setattr(sweep_module, "_point_task", counted)
    config = parse_config(data)
    result = sweep(config, workers=1)
    assert len(calls) == 12 - saved and result.resumed_points == saved
    last = sweep_configs(config)[-1]
    assert result.points[-1]["rms_mps2"] == device_ride(last, "SAT").rms_mps2
    assert same(result, sweep(config_of(data, tmp_path / "reference", workers=1)))


# ---------------------------------------------------------------- errors
def with_sweep(**keys):
    data = copy.deepcopy(CLOSED)
    data["sweep"] = keys
    return data


@pytest.mark.parametrize(("data", "match"), [
    ({k: v for k, v in CLOSED.items() if k != "sweep"}, "has no sweep section"),
    (with_sweep(path="vehicle.devices[0].inertance"), r"sweep\.values: required"),
    (with_sweep(values=[1.0]), r"sweep\.path: required"),
    (with_sweep(path="vehicle.bogie.mass", values=[1.0]),
     r"vehicle has no key 'bogie'; did you mean 'bogies'\? keys there: carbody, bogies"),
    (with_sweep(path="vehicle.devices[1].mass", values=[1.0]),
     r"vehicle\.devices has 1 entries \(indices 0 to 0\), got \[1\]"),
    (with_sweep(path="vehicle.bogies[0].mass", values=[1.0]), "vehicle.bogies is not a list"),
    (with_sweep(path="carbody.model", values=[1.0]), "is not a number, it holds 'beam'"),
    (with_sweep(path="carbody.shell.thickness", values=[1.0]),
     "is not a number.*numbers in it: floor, side, roof, end"),
    (with_sweep(path="carbody.shell.windows.count", values=[1.0]),
     r"carbody\.shell\.windows is not set \(null\)"),
    (with_sweep(path="carbody.length.x", values=[1.0]), "carbody.length is 24.5, it has no key"),
    (with_sweep(path="vehicle..mass", values=[1.0]), "cannot read 'vehicle..mass'"),
    (with_sweep(path="track.speeds_kmh[0]", values=[1.0]), "speeds of every point"),
    (with_sweep(path="sweep.workers", values=[1.0]), "a key of the sweep itself"),
    (with_sweep(path="fleet.size", values=[1.0]), "the config has no key 'fleet'"),
    (with_sweep(path="vehicle.devices[0].inertance", values=[0.0, -1.0]),
     r"sweep\.values\[1\] = -1\.0: vehicle\.devices\[0\]\.inertance: must be >= 0"),
    (with_sweep(path="response.lines", values=[100.5]), "response.lines is an integer"),
    (with_sweep(path="vehicle.devices[0].x", values=[30.0]),
     r"vehicle\.devices\[0\]\.x: must be within \[0, 24\.5\]"),
    (with_sweep(path="vehicle.devices[0].mass", values=[1.0], devices=["PT", "PIBB"]),
     r"sweep\.devices\[1\]: unknown variant 'PIBB'; did you mean 'PIB'\?"),
    ({**with_sweep(path="vehicle.bogies.mass", values=[1.0], devices=["SAT"]),
      "vehicle": {}}, r"sweep\.devices\[0\]: SAT varies the underframe device"),
])
def test_bad_sweeps_name_the_key(data, match, tmp_path):
    data = copy.deepcopy(data)
    if "sweep" in data:
        data["sweep"]["cache_dir"] = str(tmp_path)
    with pytest.raises(ConfigError, match=match):
        sweep(parse_config(data))


def test_bad_sweep_on_the_command_line_exits_2(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(with_sweep(path="vehicle.bogie.mass", values=[1.0])))
    assert main(["sweep", str(path), "--json", str(tmp_path / "o.json")]) == 2
    assert "error: sweep.path: 'vehicle.bogie.mass'" in capsys.readouterr().err
    assert main(["sweep", str(path), "--json", "o.json", "--workers", "0"]) == 2
