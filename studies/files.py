"""Result files: atomic writes, folder locks, leftovers of killed writers, one-line errors.

A file is written atomically: a temporary ``.NAME.<8 random characters>.tmp`` in the same
folder, then a rename, so readers see the old file or the whole new one. A writer killed
before the rename (``kill -9``, a power cut) leaves that temporary file and never a partial
file under the final name; :func:`remove_leftovers` deletes such files.

A folder that one command writes from start to end (the report folder of ``carbody run``, the
points folder of a sweep) is held with :func:`folder_lock`: a second command on it is refused
at once instead of mixing its files with the first one's.
"""

import contextlib
import errno
import json
import logging
import os
import re
import time
from pathlib import Path

import numpy as np

from reduction.export import write_bytes_atomic

from .errors import UserError

try:
    import fcntl
except ImportError:  # Windows
    fcntl = None
    import msvcrt

__all__ = ["LOCK_NAME", "folder_lock", "make_folder", "os_reason", "remove_leftovers",
           "write_json_atomic", "write_text_atomic", "writing"]

LOCK_NAME = ".carbody.lock"
LEFTOVER = re.compile(r"^\.(?P<name>.+)\.[a-z0-9_]{8}\.tmp$")  # tempfile.mkstemp's names
FIXES = {errno.ENOSPC: "free some space", errno.EDQUOT: "free some space",
         errno.EACCES: "make it writable or choose another folder",
         errno.EPERM: "make it writable or choose another folder",
         errno.EROFS: "choose a folder on a writable file system"}
log = logging.getLogger(__name__)


def write_text_atomic(path, text):
    """Write ``text`` (UTF-8) to ``path`` so that readers see the old file or the whole new one.

    Parameters
    ----------
    path : str or Path
    text : str
    """
    write_bytes_atomic(path, text.encode("utf-8"))


def _numpy_to_python(value):
    """JSON for numpy values: arrays as lists, scalars as numbers."""
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def json_text(data, **options):
    """``data`` as JSON text, numpy values as numbers and lists."""
    return json.dumps(data, default=_numpy_to_python, **options)


def write_json_atomic(path, data):
    """Write ``data`` as indented JSON (numpy values as numbers and lists), atomically."""
    write_text_atomic(path, json_text(data, indent=2) + "\n")


# ---------------------------------------------------------------- errors
def os_reason(error):
    """The operating system's words for ``error`` and, where there is one, the usual fix."""
    reason = error.strerror or str(error)
    fix = FIXES.get(error.errno)
    return f"{reason}; {fix}" if fix else reason


@contextlib.contextmanager
def writing(what, path):
    """Turn an OSError of the block into a one-line UserError naming ``what`` and ``path``.

    Parameters
    ----------
    what : str
        E.g. ``"the sweep point"``.
    path : str or Path
    """
    try:
        yield
    except OSError as e:
        raise UserError(f"cannot write {what} {path}: {os_reason(e)}") from e


def make_folder(folder, message):
    """Create ``folder`` and its parents; failing, a UserError ``message (reason)``.

    Parameters
    ----------
    folder : Path
    message : str
        What could not be done, e.g. ``"--out report: cannot create the report folder"``.
    """
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        blocker = next((p for p in (folder, *folder.parents)
                        if p.exists() and not p.is_dir()), None)
        reason = f"{blocker} is a file, not a folder" if blocker else os_reason(e)
        raise UserError(f"{message} ({reason})") from e


# ---------------------------------------------------------------- leftovers of killed writers
def remove_leftovers(folder, name=None, older_than_s=0.0):
    """Delete the temporary files that killed atomic writes left in ``folder``.

    Parameters
    ----------
    folder : Path
    name : str, optional
        Only those of this file name; default every one.
    older_than_s : float, s
        Only those not modified for this long: a younger one may belong to a write in
        progress in another process (0 where this process holds the folder's lock).

    Returns
    -------
    list of Path
        The files deleted (logged).
    """
    removed = []
    now = time.time()
    with contextlib.suppress(FileNotFoundError, NotADirectoryError):
        for entry in os.scandir(folder):
            match = LEFTOVER.match(entry.name)
            if not match or (name is not None and match["name"] != name):
                continue
            try:
                if now - entry.stat().st_mtime >= older_than_s:
                    os.unlink(entry.path)
                    removed.append(Path(entry.path))
            except FileNotFoundError:
                pass  # renamed or removed by its writer meanwhile
            except OSError as e:
                log.info("cannot remove the temporary file %s (%s)", entry.path, os_reason(e))
    if removed:
        log.info("removed %d temporary file(s) left by a killed write in %s: %s", len(removed),
                 folder, ", ".join(p.name for p in removed))
    return removed


# ---------------------------------------------------------------- folder locks
def _try_lock(fd):
    """Lock ``fd`` exclusively without waiting; False if another process holds it."""
    try:
        if fcntl is not None:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        else:
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
    except (BlockingIOError, PermissionError):
        return False
    except OSError as e:
        if e.errno in (errno.EAGAIN, errno.EACCES, errno.EDEADLK):
            return False
        raise
    return True


def _holder(path):
    """`` (pid N)`` of the process that wrote the lock file, or nothing."""
    with contextlib.suppress(OSError, ValueError):
        return f" (pid {int(path.read_text().split()[0])})"
    return ""


def _acquire(path):
    """An open descriptor of the lock file ``path``, locked; None if another process has it.

    The holder deletes the file when it ends; a process that opened it just before must
    then not lock the deleted file, so the descriptor is checked to be the file at ``path``.
    """
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        if not _try_lock(fd):
            os.close(fd)
            return None
        try:
            if os.path.samestat(os.fstat(fd), os.stat(path)):
                return fd
        except FileNotFoundError:
            pass
        os.close(fd)  # deleted by the holder that just ended: lock the new file


@contextlib.contextmanager
def folder_lock(folder, key, holder, fix):
    """Hold ``folder`` for this process: no other command writes it in the block.

    The lock is ``fcntl.flock`` on ``folder/.carbody.lock``: the kernel releases it when the
    process ends, however it ends, so a crashed or killed command never blocks the next one.
    The file holds the process id and is deleted when the block ends. On entry the
    temporary files of killed writes are deleted (:func:`remove_leftovers`).

    Parameters
    ----------
    folder : Path
        Existing.
    key : str
        The option or key that names the folder, e.g. ``"--out report"``.
    holder : str
        The command that holds it, e.g. ``"carbody run"``.
    fix : str
        What to do instead, e.g. ``"wait for it to end or choose another --out"``.

    Raises
    ------
    UserError
        Another process holds the folder, or the lock file cannot be created.
    """
    path = Path(folder) / LOCK_NAME
    try:
        fd = _acquire(path)
    except OSError as e:
        raise UserError(f"{key}: cannot write in {folder} ({os_reason(e)})") from e
    if fd is None:
        raise UserError(f"{key}: another {holder}{_holder(path)} is writing {folder}; {fix}")
    try:
        with contextlib.suppress(OSError):
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()}\n".encode())
        remove_leftovers(Path(folder))
        yield path
    finally:
        with contextlib.suppress(OSError):
            os.unlink(path)  # still locked: a waiting process sees the file is gone
        os.close(fd)
