"""Where independent tasks run: this process, local processes, or a Dask cluster.

:func:`executor` is a context manager; the object it yields has

- ``submit(fn, *args) -> future`` (``future.result()`` returns or raises),
- ``as_completed(futures)``: the futures in the order they finish,
- ``map(fn, items) -> list`` in the order of ``items`` (the ``map`` argument of
  :func:`coupling.swarm.particle_swarm`),
- ``share(obj)``: ``obj`` prepared for many tasks (sent once to a Dask cluster),
- ``kind`` and ``description``, e.g. ``"local (2 processes)"``.

``local`` runs ``workers`` processes (:class:`concurrent.futures.ProcessPoolExecutor`,
started by ``forkserver`` where the platform has it, else ``spawn``: never ``fork``, which
copies the parent's threads and locks); with ``workers=1`` tasks run in this process, one at
a time, when their result is asked for. ``dask`` connects a :class:`distributed.Client` to
``scheduler`` (``tcp://host:8786``), or starts a ``LocalCluster`` of ``workers`` processes on
127.0.0.1 when no scheduler is given; Dask is imported only then.

Local workers end with the process that started them. Each holds the read end of a pipe
whose only write end is in the parent: when the parent dies, even by ``kill -9``, the pipe
closes and a thread in every worker ends the worker at once (on Linux each worker also asks
the kernel for SIGKILL when the forkserver that forked it dies). The forkserver and
multiprocessing's resource tracker end by themselves once the parent and the workers are
gone, so nothing is left holding the caller's terminal or pipes. :func:`stop_on_sigterm`
makes SIGTERM stop a pool as Ctrl-C does.

``fn`` and its arguments must be picklable: module-level functions, not lambdas. Tasks run
with whatever BLAS threads their process has; callers that need bit-identical results across
executors limit them (studies.analyses.sweep runs each point with one BLAS thread).
"""

import builtins
import concurrent.futures
import contextlib
import ctypes
import logging
import multiprocessing
import os
import signal
import sys
import threading

from ..errors import ConfigError

__all__ = ["EXECUTORS", "Terminated", "executor", "stop_on_sigterm"]

EXECUTORS = ("local", "dask")
DASK_HINT = "pip install 'carbody[dask]'"
PR_SET_PDEATHSIG = 1  # linux/prctl.h
ORPHANED_EXIT = 70  # the status of a worker that ended because its parent died
log = logging.getLogger(__name__)


class Terminated(BaseException):  # noqa: N818 - named like KeyboardInterrupt, its sibling
    """SIGTERM arrived while :func:`stop_on_sigterm` was active (a BaseException, as Ctrl-C)."""


@contextlib.contextmanager
def stop_on_sigterm():
    """Within the block, SIGTERM raises :class:`Terminated` in the main thread.

    So ``kill PID`` unwinds like Ctrl-C: an open :func:`executor` terminates its workers and
    the command reports in one line. A second SIGTERM kills at once (the default action).
    Outside the main thread the block changes nothing (signals are the main thread's).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def terminated(signum, frame):
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        raise Terminated(signum)

    previous = signal.signal(signal.SIGTERM, terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


class _InlineFuture:
    """A task run in this process when its result is first asked for."""

    def __init__(self, fn, args):
        self._call, self._done, self._value, self._error = (fn, args), False, None, None

    def result(self):
        if not self._done:
            fn, args = self._call
            try:
                self._value = fn(*args)
            except Exception as e:  # noqa: BLE001 - re-raised by every result() call
                self._error = e
            self._done = True
        if self._error is not None:
            raise self._error
        return self._value


class _Inline:
    kind, description = "local", "local (in this process)"

    def submit(self, fn, *args):
        return _InlineFuture(fn, args)

    def as_completed(self, futures):
        for future in futures:
            with contextlib.suppress(Exception):
                future.result()  # run it; its error is raised again by the caller's result()
            yield future

    def map(self, fn, items):
        return list(builtins.map(fn, items))

    def share(self, obj):
        return obj


def _start_worker(parent_alive, parent_pid):
    """Initializer of a pool worker: Ctrl-C is left to the parent; the worker dies with it.

    Parameters
    ----------
    parent_alive : multiprocessing.connection.Connection
        The read end of a pipe whose write end only the parent holds.
    parent_pid : int
        The process that started the pool.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent cancels and stops the workers
    if os.getppid() != parent_pid:  # forked by the forkserver, not by a thread of the parent
        _kill_with_forkserver()
    threading.Thread(target=_exit_when_closed, args=(parent_alive,), daemon=True,
                     name="carbody-parent-watch").start()


def _kill_with_forkserver():
    """On Linux, ask for SIGKILL when the parent (the single-threaded forkserver) dies."""
    if not sys.platform.startswith("linux"):
        return
    forkserver = os.getppid()
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError):
        return  # no prctl: the pipe watch alone ends the worker
    if os.getppid() != forkserver:  # it died before the request took effect
        os._exit(ORPHANED_EXIT)


def _exit_when_closed(parent_alive):
    """Block on the parent's pipe; it closes (EOF) only when the parent is gone."""
    try:
        while True:
            parent_alive.recv_bytes()
    except (EOFError, OSError):
        pass
    os._exit(ORPHANED_EXIT)


class _Pool:
    kind = "local"

    def __init__(self, workers):
        methods = multiprocessing.get_all_start_methods()
        method = "forkserver" if "forkserver" in methods else "spawn"
        self.workers = workers
        self.description = f"local ({workers} processes)"
        context = multiprocessing.get_context(method)
        # the workers hold the read end; the write end stays here: it closes when we die
        self.watched_end, self.alive_end = context.Pipe(duplex=False)
        self.pool = concurrent.futures.ProcessPoolExecutor(
            workers, mp_context=context, initializer=_start_worker,
            initargs=(self.watched_end, os.getpid()))

    def submit(self, fn, *args):
        return self.pool.submit(fn, *args)

    def as_completed(self, futures):
        return concurrent.futures.as_completed(futures)

    def map(self, fn, items):
        items = list(items)
        chunk = max(1, len(items) // (4 * self.workers))
        return list(self.pool.map(fn, items, chunksize=chunk))

    def share(self, obj):
        return obj

    def close(self, failed):
        try:
            if not failed:
                self.pool.shutdown(wait=True)
                return
            # an interrupted run must not wait for the running tasks: stop the workers (the
            # pool forgets its processes on shutdown, so they are taken first)
            processes = list((getattr(self.pool, "_processes", None) or {}).values())
            self.pool.shutdown(wait=False, cancel_futures=True)
            for process in processes:
                process.terminate()
        finally:
            self.alive_end.close()  # any worker still there sees EOF and ends
            self.watched_end.close()


class _Dask:
    kind = "dask"

    def __init__(self, scheduler, workers, timeout):
        try:
            import distributed
        except ImportError:
            raise ConfigError(f"sweep.executor: 'dask' needs Dask's distributed package: "
                              f"{DASK_HINT}") from None
        self.distributed = distributed
        self.cluster = None
        if scheduler is None:
            self.cluster = distributed.LocalCluster(
                n_workers=workers, threads_per_worker=1, host="127.0.0.1",
                dashboard_address="127.0.0.1:0", processes=True)  # no fixed port to clash
            scheduler = self.cluster.scheduler_address
        try:
            self.client = distributed.Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError) as e:
            if self.cluster is not None:
                self.cluster.close()
            raise ConfigError(f"sweep.scheduler: cannot connect to the Dask scheduler "
                              f"{scheduler!r} ({e}); start one with `dask scheduler` and "
                              "`dask worker ADDRESS` (docs/sweeps.md)") from None
        where = "a local cluster" if self.cluster is not None else scheduler
        self.description = f"dask ({where})"

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)

    def as_completed(self, futures):
        return self.distributed.as_completed(list(futures))

    def map(self, fn, items):
        return self.client.gather(self.client.map(fn, list(items), pure=False))

    def share(self, obj):
        return self.client.scatter(obj, broadcast=True)

    def close(self, failed):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


@contextlib.contextmanager
def executor(kind="local", scheduler=None, workers=2, timeout=30.0):
    """Run tasks in this process, in local processes or on a Dask cluster.

    Parameters
    ----------
    kind : {"local", "dask"}
    scheduler : str, optional
        Dask scheduler address, ``tcp://host:8786`` (``dask`` only); None starts a local
        cluster of ``workers`` processes on 127.0.0.1.
    workers : int
        Local processes; 1 runs the tasks in this process.
    timeout : float, s
        How long to try to reach the scheduler.

    Yields
    ------
    object
        With ``submit``, ``as_completed``, ``map``, ``share``, ``kind`` and ``description``
        (module docstring).

    Raises
    ------
    ConfigError
        An unknown kind, a scheduler without ``dask``, Dask not installed, no scheduler at
        the address.
    """
    if kind not in EXECUTORS:
        raise ConfigError(f"sweep.executor: must be one of {', '.join(EXECUTORS)}, got {kind!r}")
    if scheduler is not None and kind != "dask":
        raise ConfigError(f"sweep.scheduler: {scheduler!r} is given but sweep.executor is "
                          f"{kind!r}; set executor: dask (or pass --scheduler)")
    if int(workers) != workers or workers < 1:
        raise ConfigError(f"sweep.workers: must be an integer >= 1, got {workers!r}")
    if kind == "local" and workers == 1:
        yield _Inline()
        return
    runner = _Pool(int(workers)) if kind == "local" else _Dask(scheduler, int(workers), timeout)
    log.info("executor: %s", runner.description)
    failed = True
    try:
        yield runner
        failed = False
    finally:
        runner.close(failed)
