"""Per-case records of a sweep, written atomically, found again by their key.

A sweep directory holds::

    sweep.json               the manifest: base case, grid, analysis and its options
    cases/<key>.json         one record per case (written when the case finishes or fails)
    cases/<key>.nc          the case's full result file (netCDF)
    summary.nc, summary.csv  the gathered Dataset and its tidy table

``key`` = the first 20 hex digits of SHA-256 over (case hash, analysis name, its options), so
the same case run by the same analysis always lands in the same files, whichever grid it came
from (a grown grid reuses what is done). Every file is written to a temporary name in the same
folder, flushed and fsynced, then renamed over the target (``os.replace`` is atomic on POSIX),
and the folder is fsynced: a kill at any instant leaves either the old file or the new one.
A record carries the full case hash; :func:`load_record` ignores a record whose hash differs
from the case it is asked for.
"""
from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
from pathlib import Path

from ..files import fsync_dir as _fsync_dir

log = logging.getLogger(__name__)

__all__ = ["record_key", "atomic_write_bytes", "atomic_write_json", "load_record", "record_path",
           "result_path", "CASES_DIR", "MANIFEST"]

CASES_DIR = "cases"
_UMASK = os.umask(0o022)
os.umask(_UMASK)
MANIFEST = "sweep.json"


def record_key(case_hash: str, analysis: str, options: dict) -> str:
    text = json.dumps({"case": case_hash, "analysis": analysis, "options": options}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def record_path(sweep_dir: Path, key: str) -> Path:
    return Path(sweep_dir) / CASES_DIR / f"{key}.json"


def result_path(sweep_dir: Path, key: str, suffix: str) -> Path:
    return Path(sweep_dir) / CASES_DIR / f"{key}{suffix}"


def atomic_write_bytes(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file + fsync + rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_UMASK)   # mkstemp makes 0600; a record is an ordinary file
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    _fsync_dir(path.parent)
    return path


def atomic_write_json(path: Path, obj) -> Path:
    return atomic_write_bytes(path, json.dumps(obj, indent=1, sort_keys=True, allow_nan=True).encode())




def load_record(sweep_dir: Path, key: str, case_hash: str | None = None) -> dict | None:
    """The record of ``key`` if it exists, is readable and (when given) carries ``case_hash``."""
    p = record_path(sweep_dir, key)
    try:
        rec = json.loads(p.read_text())
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as exc:   # unreadable: treat as not done (it is rewritten)
        log.warning("ignoring unreadable record %s (%s)", p, exc)
        return None
    if case_hash is not None and rec.get("case_hash") != case_hash:
        log.warning("record %s belongs to another case (hash %s, expected %s): rerunning",
                    p, str(rec.get("case_hash"))[:12], case_hash[:12])
        return None
    return rec
