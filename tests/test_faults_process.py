"""Faults around the process: kills, two runs at once, edited cache entries, full disks.

- ``carbody sweep`` and ``carbody run`` killed by SIGTERM or SIGKILL leave no process behind
  (workers, forkserver, resource tracker), and SIGTERM ends them in one line;
- a second run or sweep into a folder that another one is writing is refused at once;
- an edited cache entry or sweep point is recomputed, and equals a fresh one;
- a full disk, a folder that cannot be written and a cache folder that is a file are
  one-line errors, exit status 2;
- a writer killed in the middle of a file leaves the old file whole under its name.
"""

import contextlib
import copy
import errno
import json
import logging
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

import reduction.export as export
import studies.files as files
from reduction.export import ReducedBody, read_reduced, write_reduced
from studies.analyses.sweep import sweep, sweep_folder
from studies.cli import main
from studies.config import parse_config
from studies.errors import UserError
from studies.files import LOCK_NAME, folder_lock, write_text_atomic
from studies.models.cache import cached_modal_analysis, cached_reduced_body
from studies.models.reduced_body import reduce_config

LINUX = pytest.mark.skipif(not sys.platform.startswith("linux"),
                           reason="finds the processes of a session in /proc")
DEVICE = {"x": 12.25, "mass": 4500.0, "stiffness": 1.6e5, "damping": 8e3, "inertance": 2000.0}
SWEEP = {  # two closed-form points: one for each of two workers
    "carbody": {"beam": {"elements": 30}},
    "vehicle": {"devices": [DEVICE]},
    "track": {"spectrum": "german_low", "speeds_kmh": [200.0]},
    "response": {"lines": 200},
    "sweep": {"path": "vehicle.devices[0].inertance", "values": [0.0, 2000.0],
              "devices": ["PT"]},
}
FE_SWEEP = {
    **SWEEP,
    "carbody": {"beam": {"elements": 30}, "reduction": {"n_modes": 6}},
    "analysis": {"n_modes": 8},
    "vehicle": {"carbody": {"modes": "fe"}, "devices": [DEVICE]},
}
RUN = {  # a run of a few seconds: a 30-element beam, no device, one speed
    "carbody": {"beam": {"elements": 30}, "reduction": {"n_modes": 4}},
    "track": {"speeds_kmh": [250.0]},
    "response": {"lines": 300, "band_hz": [0.3, 40.0]},  # no residual mode in the band
}
BEAM = {key: FE_SWEEP[key] for key in ("carbody", "analysis", "vehicle", "track", "response")}
TESTS = Path(__file__).parent
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(
    [str(TESTS), str(TESTS.parent), os.environ.get("PYTHONPATH", "")])}
EXIT_WAIT_S = 10.0  # how long the processes may take to end after a kill
START_WAIT_S = 90.0  # how long the workers may take to start (a loaded machine is slow)


def config_file(tmp_path, data, name="config.yaml", **sweep_keys):
    """``data`` as a YAML file, with the sweep's cache in ``tmp_path/cache``."""
    data = copy.deepcopy(data)
    if "sweep" in data:
        data["sweep"].update(cache_dir=str(tmp_path / "cache"), **sweep_keys)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def one_line(text):
    """The single line of ``text`` (an error that takes more lines fails the test)."""
    lines = text.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in text, text
    return lines[0]


# ---------------------------------------------------------------- processes
def blocked_task(*args):
    """A task that says it runs (a file named by its process) and then waits for a kill."""
    hold = Path(os.environ["CARBODY_TEST_HOLD"])
    (hold / f"worker-{os.getpid()}").touch()
    deadline = time.monotonic() + 60
    while hold.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    raise RuntimeError("the test did not kill this task")


DRIVER = """
import sys
import studies.analyses.sweep, studies.run, test_faults_process as test
studies.analyses.sweep._point_task = test.blocked_task
studies.run._mode_counts = test.blocked_task
from studies.cli import main
sys.exit(main(sys.argv[1:]))
"""


def session_processes(session):
    """The live processes of ``session`` (a zombie has ended: only its status is left)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue  # ended while we looked
        state, _parent, _group, sid = stat.rsplit(")", 1)[1].split()[:4]
        if int(sid) == session and state != "Z":
            found.append(int(entry.name))
    return found


def wait_for(condition, seconds):
    """Poll ``condition`` until it holds or ``seconds`` have passed; its last value."""
    deadline = time.monotonic() + seconds
    while not (value := condition()) and time.monotonic() < deadline:
        time.sleep(0.05)
    return value


@pytest.fixture
def command(tmp_path):
    """Start ``carbody ARGS`` in a new session, its tasks blocked; kill what is left after."""
    hold = tmp_path / "hold"
    hold.mkdir()
    started = []

    def start(*args):
        process = subprocess.Popen(
            [sys.executable, "-c", DRIVER, *map(str, args)], start_new_session=True,
            env={**ENV, "CARBODY_TEST_HOLD": str(hold)}, stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, text=True)
        started.append(process)
        return process, hold

    yield start
    for process in started:
        for pid in [process.pid, *session_processes(process.pid)]:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
        process.wait()


def workers_running(hold, session, count):
    """The process ids of ``count`` workers inside a blocked task, members of ``session``."""
    found = wait_for(lambda: len(list(hold.glob("worker-*"))) >= count, START_WAIT_S)
    assert found, f"fewer than {count} workers started a task"
    workers = [int(p.name.split("-")[1]) for p in hold.glob("worker-*")]
    assert set(workers) <= set(session_processes(session))
    return workers


def kill_and_collect(process, signum):
    """Send ``signum`` to the parent only; its stdout and stderr once every writer closed them."""
    os.kill(process.pid, signum)
    return process.communicate(timeout=EXIT_WAIT_S)  # EOF: no process holds the pipes


@LINUX
def test_sigterm_stops_a_sweep_like_ctrl_c_and_leaves_no_process(tmp_path, command):
    process, hold = command("sweep", config_file(tmp_path, SWEEP), "--json",
                            tmp_path / "o.json", "--workers", 2)
    workers_running(hold, process.pid, 2)
    assert len(session_processes(process.pid)) >= 5  # + forkserver, resource tracker
    _, err = kill_and_collect(process, signal.SIGTERM)
    assert process.returncode == 143
    assert one_line(err).startswith("terminated (SIGTERM); the finished points are saved in ")
    assert wait_for(lambda: not session_processes(process.pid), EXIT_WAIT_S), \
        session_processes(process.pid)


@LINUX
def test_sigkill_of_a_sweep_leaves_no_process(tmp_path, command):
    process, hold = command("sweep", config_file(tmp_path, SWEEP), "--json",
                            tmp_path / "o.json", "--workers", 2)
    workers_running(hold, process.pid, 2)
    kill_and_collect(process, signal.SIGKILL)
    assert process.returncode == -signal.SIGKILL
    assert wait_for(lambda: not session_processes(process.pid), EXIT_WAIT_S), \
        session_processes(process.pid)
    (points,) = (tmp_path / "cache" / "sweeps").iterdir()
    assert [p.name for p in points.iterdir()] == [LOCK_NAME]  # no point, no partial file


def parent_of(pid):
    return int((Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()[1])


@LINUX
def test_workers_die_with_the_forkserver_that_forked_them(tmp_path, command):
    process, hold = command("sweep", config_file(tmp_path, SWEEP), "--json",
                            tmp_path / "o.json", "--workers", 2)
    workers = workers_running(hold, process.pid, 2)
    (forkserver,) = {parent_of(pid) for pid in workers}
    assert forkserver != process.pid
    os.kill(process.pid, signal.SIGSTOP)  # the parent lives on but cannot stop its pool
    os.kill(forkserver, signal.SIGKILL)  # so only the kernel tells the workers
    assert wait_for(lambda: not set(workers) & set(session_processes(process.pid)),
                    EXIT_WAIT_S)


@LINUX
def test_sigterm_stops_a_run_and_leaves_no_process(tmp_path, command):
    process, hold = command("run", config_file(tmp_path, RUN), "--out", tmp_path / "report",
                            "--designs", "paper")
    workers_running(hold, process.pid, 1)  # the mode-count study, blocked
    _, err = kill_and_collect(process, signal.SIGTERM)
    assert process.returncode == 143
    assert one_line(err).startswith("carbody run terminated (SIGTERM): the report in ")
    assert wait_for(lambda: not session_processes(process.pid), EXIT_WAIT_S)
    assert not (tmp_path / "report" / LOCK_NAME).exists()


# ---------------------------------------------------------------- one writer per folder
HOLDER = """
import sys, time
from pathlib import Path
from studies.files import folder_lock
with folder_lock(Path(sys.argv[1]), "folder", "test", "wait"):
    print("held", flush=True)
    time.sleep(60)
"""


@pytest.fixture
def held(tmp_path):
    """Hold a folder's lock in another process, as a command writing it does."""
    holders = []

    def hold(folder):
        folder.mkdir(parents=True, exist_ok=True)
        holder = subprocess.Popen([sys.executable, "-c", HOLDER, str(folder)], env=ENV,
                                  stdout=subprocess.PIPE, text=True)
        holders.append(holder)
        assert holder.stdout.readline() == "held\n"
        return holder

    yield hold
    for holder in holders:
        holder.kill()
        holder.wait()


def test_a_second_run_into_a_folder_being_written_is_refused_at_once(tmp_path, held, capsys):
    out = tmp_path / "report"
    holder = held(out)
    assert main(["run", str(config_file(tmp_path, RUN)), "--out", str(out)]) == 2
    assert one_line(capsys.readouterr().err) == (
        f"error: --out {out}: another carbody run (pid {holder.pid}) is writing {out}; "
        "wait for it to end or choose another --out")
    assert [p.name for p in out.iterdir()] == [LOCK_NAME]  # nothing of the refused run


def test_a_second_sweep_of_the_same_points_is_refused_at_once(tmp_path, held, capsys):
    path = config_file(tmp_path, SWEEP)
    folder = sweep_folder(parse_config(yaml.safe_load(path.read_text())))
    holder = held(folder)
    assert main(["sweep", str(path), "--json", str(tmp_path / "o.json"), "--workers", "1"]) == 2
    assert one_line(capsys.readouterr().err) == (
        f"error: sweep.cache_dir: another carbody sweep of these points (pid {holder.pid}) is "
        f"writing {folder}; wait for it to end: run again, this sweep then reads its points")
    assert [p.name for p in folder.iterdir()] == [LOCK_NAME]


def test_the_lock_dies_with_its_process_and_is_removed_by_the_next_holder(tmp_path, held):
    folder = tmp_path / "report"
    held(folder).kill()  # as kill -9: the lock file stays, the kernel drops the lock
    assert (folder / LOCK_NAME).exists()
    deadline = time.monotonic() + EXIT_WAIT_S
    while True:
        try:
            with folder_lock(folder, "--out", "carbody run", "wait") as lock:
                assert lock.read_text() == f"{os.getpid()}\n"
            break
        except UserError:  # the killed holder has not ended yet
            assert time.monotonic() < deadline
            time.sleep(0.05)
    assert list(folder.iterdir()) == []


# ---------------------------------------------------------------- cache entries by content


def rewrite_npz(path, **changes):
    """Save the arrays of ``path`` again with ``changes`` (None deletes one), keeping the rest."""
    with np.load(path) as f:
        arrays = {k: f[k] for k in f.files}
    for name, value in changes.items():
        if value is None:
            del arrays[name]
        else:
            arrays[name] = value
    with path.open("wb") as f:
        np.savez(f, **arrays)


@pytest.mark.parametrize(("edit", "logged"), [
    ("number", "does not match its sha256 (edited or damaged); recomputing"),
    ("nan", "does not match its sha256 (edited or damaged); recomputing"),
    ("no hash", "has no content hash (written by an older carbody); recomputing"),
])
def test_an_edited_modes_entry_is_recomputed(tmp_path, solves, caplog, edit, logged):
    config = parse_config(BEAM)
    fresh = cached_modal_analysis(config, tmp_path)
    (entry,) = (tmp_path / "modes").glob("*.npz")
    omega = fresh.modes.omega.copy()
    if edit == "number":
        omega[2] *= 1.01
        rewrite_npz(entry, omega=omega)
    elif edit == "nan":
        omega[3] = np.nan
        rewrite_npz(entry, omega=omega)
    else:  # an entry as carbody wrote it before entries carried a hash
        rewrite_npz(entry, content_sha256=None)
    with caplog.at_level(logging.WARNING):
        again = cached_modal_analysis(config, tmp_path)
    assert solves == [8, 8] and f"cache entry {entry} {logged}" in caplog.text
    np.testing.assert_array_equal(again.modes.omega, fresh.modes.omega)
    np.testing.assert_array_equal(again.modes.shapes, fresh.modes.shapes)
    warm = cached_modal_analysis(config, tmp_path)  # the entry was written whole again
    assert solves == [8, 8]
    np.testing.assert_array_equal(warm.modes.omega, fresh.modes.omega)


@pytest.mark.parametrize("edit", ["moved seat", "no hash"])  # the manifest's own hash
def test_an_edited_reduced_body_is_recomputed(tmp_path, solves, caplog, edit):
    config = parse_config(BEAM)
    cached_reduced_body(config, tmp_path)
    (manifest,) = (tmp_path / "reduced").glob("*.yaml")
    if edit == "moved seat":
        data = yaml.safe_load(manifest.read_text())
        data["points"][0]["position"][1] += 0.3  # the arrays still match the manifest
        manifest.write_text(yaml.safe_dump(data, sort_keys=False))
    else:
        data = yaml.safe_load(manifest.read_text())
        del data["manifest_sha256"]
        manifest.write_text(yaml.safe_dump(data, sort_keys=False))
    with caplog.at_level(logging.WARNING):
        again = cached_reduced_body(config, tmp_path)
    assert "recomputing" in caplog.text and solves == [8]  # re-reduced from the cached modes
    fresh, _ = reduce_config(config)
    np.testing.assert_array_equal(again.point_positions, fresh.point_positions)
    np.testing.assert_array_equal(again.point_shapes, fresh.point_shapes)
    caplog.clear()
    cached_reduced_body(config, tmp_path)
    assert "recomputing" not in caplog.text  # whole again


@pytest.mark.parametrize("edit", ["number", "nan", "no hash"])
def test_an_edited_sweep_point_is_run_again(tmp_path, caplog, edit):
    data = copy.deepcopy(SWEEP)
    data["sweep"].update(cache_dir=str(tmp_path / "cache"), workers=1)
    config = parse_config(data)
    first = sweep(config)
    point = sorted(sweep_folder(config).glob("*.json"))[0]
    saved = json.loads(point.read_text())
    if edit == "no hash":
        del saved["sha256"]
    else:
        saved["result"]["rms_mps2"][0][0] = float("nan") if edit == "nan" else 0.01
    point.write_text(json.dumps(saved))
    with caplog.at_level(logging.WARNING):
        again = sweep(config)
    assert again.resumed_points == 1 and f"sweep point {point}" in caplog.text
    assert again.rms_centre_mps2 == first.rms_centre_mps2
    assert again.points == first.points


# ---------------------------------------------------------------- full disks, no permission
class FileSystem:
    """``os`` or ``tempfile`` as one module sees them, with some calls failing or pausing."""

    def __init__(self, module, **calls):
        self._module, self._calls = module, calls

    def __getattr__(self, name):
        return self._calls.get(name) or getattr(self._module, name)


def fails(code):
    """A call that fails as the OS does with ``code`` (ENOSPC, EACCES)."""

    def call(*args, **kwargs):
        raise OSError(code, os.strerror(code))

    return call


@pytest.fixture
def full_disk(monkeypatch):
    """The disk fills up: the atomic writer's data cannot be flushed (ENOSPC)."""
    monkeypatch.setattr(export, "os", FileSystem(os, fsync=fails(errno.ENOSPC)))


@pytest.fixture
def read_only(monkeypatch):
    """No file can be created (EACCES), also for root, whom chmod does not stop."""
    import tempfile

    monkeypatch.setattr(files, "os", FileSystem(os, open=fails(errno.EACCES)))
    monkeypatch.setattr(export, "tempfile", FileSystem(tempfile, mkstemp=fails(errno.EACCES)))


def temporary_files(folder):
    return [p for p in folder.rglob("*") if p.name.endswith(".tmp") or p.name == LOCK_NAME]


def test_a_full_disk_during_a_run_is_one_line(tmp_path, full_disk, capsys):
    out = tmp_path / "report"
    assert main(["run", str(config_file(tmp_path, RUN)), "--out", str(out),
                 "--designs", "paper"]) == 2
    assert one_line(capsys.readouterr().err) == (
        f"error: --out {out}: cannot write the report folder (No space left on device; "
        "free some space)")
    assert temporary_files(out) == []


@pytest.mark.parametrize(("data", "what"), [(SWEEP, "the sweep point"),
                                            (FE_SWEEP, "the cache entry")])
def test_a_full_disk_during_a_sweep_is_one_line(tmp_path, full_disk, capsys, data, what):
    path = config_file(tmp_path, data)
    assert main(["sweep", str(path), "--json", str(tmp_path / "o.json"), "--workers", "1"]) == 2
    line = one_line(capsys.readouterr().err)
    assert line.startswith(f"error: cannot write {what} {tmp_path / 'cache'}")
    assert line.endswith(": No space left on device; free some space")
    assert temporary_files(tmp_path / "cache") == []


def test_a_read_only_report_folder_is_refused_before_the_run(tmp_path, read_only, capsys):
    out = tmp_path / "report"
    out.mkdir()
    assert main(["run", str(config_file(tmp_path, RUN)), "--out", str(out)]) == 2
    assert one_line(capsys.readouterr().err) == (
        f"error: --out {out}: cannot write in {out} (Permission denied; make it writable or "
        "choose another folder)")


def test_a_chmod_read_only_report_folder_is_refused(tmp_path, capsys):
    out = tmp_path / "report"
    out.mkdir()
    out.chmod(0o500)
    try:
        if os.access(out, os.W_OK):
            pytest.skip("this user writes into read-only folders (root)")
        assert main(["run", str(config_file(tmp_path, RUN)), "--out", str(out)]) == 2
        assert f"cannot write in {out} (Permission denied" in one_line(capsys.readouterr().err)
    finally:
        out.chmod(0o700)


def test_a_cache_folder_that_is_a_file_is_one_line(tmp_path, capsys):
    path = config_file(tmp_path, SWEEP)
    (tmp_path / "cache").write_text("not a folder")
    assert main(["sweep", str(path), "--json", str(tmp_path / "o.json"), "--workers", "1"]) == 2
    line = one_line(capsys.readouterr().err)
    assert line.startswith("error: sweep.cache_dir: cannot create the points folder ")
    assert line.endswith(f"({tmp_path / 'cache'} is a file, not a folder)")


# ---------------------------------------------------------------- a writer killed mid-file
class PausingFile:
    """A file that writes half of the data, says so (a marker file), and waits to be killed."""

    def __init__(self, file, marker):
        self.file, self.marker = file, Path(marker)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.file.close()

    def write(self, data):
        self.file.write(data[: len(data) // 2])
        self.file.flush()
        self.marker.touch()
        time.sleep(60)
        self.file.write(data[len(data) // 2:])

    def flush(self):
        self.file.flush()

    def fileno(self):
        return self.file.fileno()


def body(n_nodes, seed):
    """A reduced body of random shapes in a unit cube, ``n_nodes`` viewer nodes (4 MB at 20000)."""
    rng = np.random.default_rng(seed)
    n = 4
    nodes = rng.random((n_nodes, 3))
    nodes[:2] = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]
    return ReducedBody(
        frequency_hz=1.0 + rng.random(n), damping_ratio=np.full(n, 0.02),
        modal_mass=np.ones(n), point_names=("a", "b"), point_positions=rng.random((2, 3)),
        point_shapes=rng.random((2, 6, n)), mass=1.0, centre_of_mass=np.full(3, 0.5),
        inertia=np.eye(3), nodes=nodes, node_shapes=rng.random((n_nodes, 6, n)))


def write_pausing(kind, path, marker):
    """In a process of its own: write ``path`` (a report or an exchange file), killed mid-way."""
    export.os = FileSystem(os, fdopen=lambda fd, mode: PausingFile(os.fdopen(fd, mode), marker))
    if kind == "report":
        write_text_atomic(path, "new report\n" * 800_000)
    else:
        write_reduced(path, body(20_000, seed=2))


WRITER = """
import sys, test_faults_process as test
test.write_pausing(*sys.argv[1:])
"""


@pytest.mark.parametrize(("kind", "name"), [("report", "report.md"), ("exchange", "body.npz")])
def test_a_writer_killed_mid_file_leaves_the_old_file_whole(tmp_path, kind, name):
    path = tmp_path / name
    if kind == "report":
        write_text_atomic(path, "old report\n")
    else:
        write_reduced(path, body(10, seed=1))
    old = path.read_bytes()
    marker = tmp_path / "half-written"
    writer = subprocess.Popen([sys.executable, "-c", WRITER, kind, str(path), str(marker)],
                              env=ENV)
    try:
        assert wait_for(marker.exists, START_WAIT_S), "the writer did not start"
    finally:
        writer.kill()
        writer.wait()
    assert path.read_bytes() == old  # the old file, whole, under its name
    if kind == "exchange":
        np.testing.assert_array_equal(read_reduced(path).frequency_hz,
                                      body(10, seed=1).frequency_hz)
    (leftover,) = [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    assert leftover.name.startswith(f".{name}.") and leftover.stat().st_size > 0
    with folder_lock(tmp_path, "--out", "carbody run", "wait"):  # as the next run does
        assert not leftover.exists()


def test_the_cache_removes_leftovers_an_hour_old_only(tmp_path):
    config = parse_config(BEAM)
    cached_modal_analysis(config, tmp_path)
    (entry,) = (tmp_path / "modes").glob("*.npz")
    old, young = (entry.parent / f".{entry.name}.{tag}.tmp" for tag in ("killed_1", "writing1"))
    for leftover in (old, young):
        leftover.write_bytes(b"partial")
    hours_ago = time.time() - 2 * 3600
    os.utime(old, (hours_ago, hours_ago))
    cached_modal_analysis(config, tmp_path)  # a hit: the entry itself is not written
    assert entry.exists() and not old.exists()
    assert young.exists()  # it may be another process's write in progress
