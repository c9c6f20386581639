"""One writer per output, and no output written over a file that is not one of ours.

:func:`lock_output` takes an exclusive advisory lock (``flock``) on ``<out>.lock`` before a run
touches ``out``; a second run on the same output is refused with a :class:`OutputLocked` naming
the process that holds it. The kernel drops the lock when its process dies, SIGKILL included,
so a killed run never leaves a stale lock. Within one process the lock is re-entrant (the CLI
takes it, the results writer takes it again).

:func:`check_overwritable` refuses an existing ``out`` that is not a drillstring results file
(a case file, a CSV, a folder that is not a results store): ``run --out case.toml`` must not
replace the case with results.
"""
from __future__ import annotations

import contextlib
import fcntl
import json
import os
import threading
import time
from pathlib import Path

from .errors import CaseError

__all__ = ["lock_output", "check_overwritable", "OutputLocked", "lock_path", "is_results_file",
           "HDF5_MAGIC", "STORE_MARKER"]

HDF5_MAGIC = b"\x89HDF\r\n\x1a\n"
#: The file inside a results store folder (``transient.output``) that marks it as ours.
STORE_MARKER = "drillstring-store.json"

_held: dict[str, list] = {}     # resolved lock path -> [fd, depth]
_mutex = threading.Lock()


class OutputLocked(CaseError):
    """Another process is writing the same output."""


def lock_path(out: Path) -> Path:
    out = Path(out)
    return out.with_name(out.name + ".lock")


@contextlib.contextmanager
def lock_output(out: Path, field: str = "--out"):
    """Hold the exclusive lock of ``out`` for the duration of the ``with`` block."""
    path = lock_path(out)
    key = str(path.resolve())
    with _mutex:
        if key in _held:
            _held[key][1] += 1
            fd = None
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                try:
                    holder = json.loads(os.pread(fd, 4096, 0).decode() or "{}")
                except (ValueError, UnicodeDecodeError):
                    holder = {}
                os.close(fd)
                who = f" (pid {holder['pid']}, since {holder.get('since', '?')})" if "pid" in holder else ""
                raise OutputLocked(field, str(out), f"another run is writing this output{who}; wait for it "
                                                    "to finish or choose another --out") from None
            os.ftruncate(fd, 0)
            os.pwrite(fd, json.dumps({"pid": os.getpid(),
                                      "since": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}).encode(), 0)
            _held[key] = [fd, 1]
    try:
        yield path
    finally:
        with _mutex:
            entry = _held[key]
            entry[1] -= 1
            if entry[1] == 0:
                del _held[key]
                fcntl.flock(entry[0], fcntl.LOCK_UN)
                os.close(entry[0])


def is_results_file(path: Path) -> bool:
    """True if ``path`` is an HDF5/netCDF-4 file whose global attributes carry
    ``drillstring_version`` (every results file the package writes does)."""
    import h5py
    try:
        with open(path, "rb") as f:
            if f.read(8) != HDF5_MAGIC:
                return False
        with h5py.File(path, "r") as f:
            return "drillstring_version" in f.attrs
    except OSError:
        return False


def check_overwritable(out: Path, field: str = "--out") -> None:
    """Refuse an existing ``out`` that a run must not replace (see the module docstring)."""
    out = Path(out)
    if not out.exists() and not out.is_symlink():
        parent = out.parent if str(out.parent) else Path(".")
        if parent.exists() and not parent.is_dir():
            raise CaseError(field, str(out), f"its folder {parent} is a file")
        return
    if out.is_dir():
        if (out / STORE_MARKER).is_file():
            return
        raise CaseError(field, str(out), "is a folder that is not a drillstring results store; give a file "
                                         "name such as run.nc")
    if not out.is_file():
        raise CaseError(field, str(out), "is not a regular file (a device or FIFO); give a file name such as run.nc")
    if not is_results_file(out):
        raise CaseError(field, str(out), "exists and is not a drillstring results file; it is not overwritten "
                                         "(choose another --out or remove it)")
