"""Results of a transient run, written to disk while the run goes, so that nothing is lost.

Two forms, both read with xarray (:func:`open_results`):

* **the store** ``<out>.store/`` while the run goes: ``header.nc`` (the fixed coordinates),
  then one HDF5 *segment* ``seg-NNNNNN.h5`` per flush holding the rows appended since the
  previous one (and the current whole variables, e.g. the profiles), and ``manifest.json``
  listing the segments with their row counts and SHA-256. A segment is written under a
  temporary name, fsynced and renamed; then the manifest is rewritten the same way. A run
  killed at any instant (SIGKILL included) leaves every segment the manifest names complete
  and checked: everything up to the last flush is readable. A damaged segment is detected by
  its SHA-256, checked before every read of it, never read as zeros.
* **the results file** ``<out>`` (one netCDF-4 file, ``xarray.open_dataset(out)``), written from
  the store (temporary name, fsync, rename) whenever the run ends: complete, stopped by
  SIGTERM/SIGINT, by ``max_steps`` or by a typed error. The store stays beside it (a resume
  with a longer ``--duration`` extends a complete run). ``drillstring export OUT --to netcdf`` writes it from the store of a killed run.

Why segments rather than one growing HDF5 file or Zarr: HDF5 updates its metadata in place, so a
kill during a write leaves a file that does not open (the bug this replaces); Zarr writes each
chunk as its own object but updates each array's shape separately, so a kill between two arrays
leaves variables of different lengths, and its checksums are an optional codec. Closed segments
renamed into place are atomic per flush with the library already used (h5py), and
the manifest's checksums cover every byte.

Segments are written by the writer's own thread while the run goes on (:class:`ResultWriter`):
one per checkpoint by default (or when a group's buffer is full), in order, each before the
checkpoint that counts it. Format 2 holds one dataset per group of rows and one for the whole
variables (a few datasets per segment instead of one per variable: HDF5's per-dataset cost
dominated the write); format-1 stores are still read.

Dimensions ``time`` and ``snapshot`` (and any an observer declares with size None) are
unlimited; variables are declared by the run's observers (:mod:`.observe`), each appending its
own rows (:meth:`ResultWriter.append`) or writing whole variables (:meth:`ResultWriter.put`).
Global attributes: ``case_json``, ``simulation_json``, ``drillstring_version``, ``run_id``,
``units_convention``, ``frame_convention``, ``complete``; every variable has ``units`` and
``long_name``.

Checkpoints (``<out>.ckpt.npz``) are written to a temporary name, fsynced and renamed; zip's
CRC-32 of each member detects a damaged one.
"""
from __future__ import annotations

import functools
import hashlib
import json
import logging
import os
import queue
import shutil
import threading
import zipfile
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from ..errors import CaseError
from ..files import commit_file, fsync_dir as _fsync_dir
from ..output_guard import STORE_MARKER, lock_output

log = logging.getLogger(__name__)

MANIFEST = STORE_MARKER          # the store's manifest is also its marker (output_guard)
FORMAT = "drillstring-segments-2"
FORMATS = ("drillstring-segments-1", FORMAT)    # format 1: one dataset per variable (read still)


class StoreError(CaseError):
    """A results store or checkpoint that is damaged or does not belong to the run."""


@dataclass(frozen=True)
class Variable:
    """A variable of the results file: its name, dimensions, units and long name.

    A variable whose first dimension is unlimited (``time``, ``snapshot``, ...) grows with the
    samples its owner appends; any other is written whole with :meth:`ResultWriter.put`.
    """

    name: str
    dims: tuple
    units: str
    long_name: str


def _cf_globals(attrs: dict) -> dict:
    """CF global attributes of a transient results file (Conventions, title, source, history)."""
    from ..cf import global_attrs
    try:
        name = json.loads(attrs.get("case_json", "{}")).get("name", "")
    except (TypeError, ValueError):
        name = ""
    return global_attrs("whole-string finite-element transient run", "transient", str(name))


# ---------------------------------------------------------------------------- file helpers
def store_path(results: Path) -> Path:
    """The store folder of the results file ``results``."""
    results = Path(results)
    return results.with_name(results.name + ".store")


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _write_json(path: Path, data: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        # json.dumps (the C encoder) writes the same text as json.dump, whose pure-Python encoder
        # leaves reference cycles behind at every call (garbage until the next collection)
        f.write(json.dumps(data))
    commit_file(tmp, path)


def _checked(values) -> dict:
    """HDF5's Fletcher-32 checksum per chunk for an array that can be chunked (not a scalar or
    an empty one): a damaged chunk then fails to read instead of reading as garbage."""
    return {"fletcher32": True} if np.ndim(values) and np.size(values) else {}


def _json_attr(v):
    """An attribute value as JSON (numpy scalars and arrays to Python)."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    return v


# ---------------------------------------------------------------------------- the writer
#: Largest row buffer of one group (floats, 8 MiB): a group flushes when it is full even between
#: checkpoints, so the memory stays bounded however long the checkpoint interval is.
BUFFER_FLOATS = 2 ** 20
#: Jobs (segments, checkpoints) handed to the writer thread and not yet written, at most; beyond
#: that the loop waits for the thread. The compiled batches hold the GIL for a whole batch (tens
#: of ms), so the thread, which needs the GIL back after each of its I/O calls, can fall behind
#: the loop; an unbounded queue then held every segment's rows (a 1 s run with a checkpoint every
#: 10 ms grew by 300 MB). Two checkpoints' worth (segment + checkpoint each).
MAX_PENDING = 4
#: Bytes a group's row buffer starts with (at least one row; it doubles as needed up to the
#: group's cap, so it ends near what one segment needs: 3334 monitor rows, 11 snapshots)
INITIAL_BYTES = 64 * 1024


def _group_columns(variables, dims) -> dict:
    """(owner, dim) -> (columns [(name, first, end, shape)], width) of the groups of a store:
    the variables an owner has along an unlimited dimension, flattened into one row in the
    order declared. ``variables``: the manifest's records (owner, name, dims); ``dims``: sizes."""
    unlimited = {d for d, n in dims.items() if n is None}
    out: dict = {}
    for v in variables:
        vd = tuple(v["dims"])
        if not (vd and vd[0] in unlimited):
            continue
        cols, width = out.get((v["owner"], vd[0]), ([], 0))
        shape = tuple(dims[d] for d in vd[1:])
        size = int(np.prod(shape)) if shape else 1
        cols.append((v["name"], width, width + size, shape))
        out[(v["owner"], vd[0])] = (cols, width + size)
    return out


def _group_dataset(key) -> str:
    """Name of a group's row block in a segment (``rows.<owner>.<dim>``)."""
    return f"rows.{key[0]}.{key[1]}"


class ResultWriter:
    """Streams the observers' samples into the results store (see the module docstring).

    ``dims``: name -> size (None: unlimited). ``variables``: (owner, Variable) pairs, in file
    order; the variables an owner has along one unlimited dimension form its *group*, appended
    one flat row at a time (:meth:`append`: the variables' values, each flattened, in the order
    declared) or a block of rows (:meth:`append_rows`). Groups along the same unlimited
    dimension must be appended at the same samples.
    ``constants``: (Variable, values) written once when the file is created (coordinates).
    ``resume_counts``: dimension -> samples kept, to reopen a store at a checkpoint (the segments
    after it are dropped). ``run_id`` names the run (kept in the manifest and the attributes).
    The writer holds the output's lock (:func:`~drillstring.output_guard.lock_output`) until
    :meth:`close`.

    Rows are buffered (at most ``flush_every`` per group and :data:`BUFFER_FLOATS` floats) and
    written as one segment when a buffer is full, at :meth:`flush` (the run's checkpoints) and at
    :meth:`close`. With ``background`` (the default) a segment whose buffer filled up is written
    by the writer's own thread (HDF5, fsync, SHA-256, manifest) while the run goes on; the
    segments and manifests are written by that one thread in the order they were handed over.
    Each group has two row buffers for the whole run, the loop filling one while the thread
    writes the other (the loop waits for the thread when both are in its hands), and at most
    :data:`MAX_PENDING` jobs wait for the thread (the loop waits beyond that): the memory stays
    bounded however far the thread falls behind, and the run allocates no row buffer after its
    second segment (fresh blocks for every segment fragmented the C heap, which then grew).
    :meth:`flush` returns only when every segment handed over is durable and named by the
    manifest, so a checkpoint written after it never names rows that are not on disk; rows not
    yet flushed when a run is killed are recomputed from the last checkpoint on resume (the
    store is reopened at the checkpoint's counts).
    """

    def __init__(self, path, *, dims=None, variables=(), constants=(), attrs=None, flush_every=1000,
                 resume_counts=None, run_id=None, background=True):
        self.path = Path(path)
        self.store = store_path(self.path)
        self.flush_every = int(flush_every)
        variables = list(variables)
        dims = dict(dims or {})
        self._unlimited = [d for d, n in dims.items() if n is None]
        self._shapes = dict(dims)
        meta = [{"owner": o, "name": v.name, "dims": list(v.dims)} for o, v in variables]
        self._layout = {}
        for key, (cols, width) in _group_columns(meta, dims).items():
            cap = max(1, min(self.flush_every, BUFFER_FLOATS // max(width, 1)))
            self._layout[key] = (cols, width, cap)
        self._groups = list(self._layout)
        self._rows = {key: None for key in self._groups}   # the buffer each group fills
        self._spare = {key: [] for key in self._groups}    # its buffers the writer thread has written
        self._made = {key: 0 for key in self._groups}      # buffers made for the group (at most 2)
        self._put_meta = None     # (names, shapes) of the whole variables in the last segment written
        self._k = {key: 0 for key in self._groups}
        self._background = bool(background)
        self._queue: queue.Queue | None = None
        self._thread: threading.Thread | None = None
        self._error: BaseException | None = None
        self._error_raised = False
        self._lock = lock_output(self.path)
        self._lock.__enter__()
        try:
            if resume_counts is None:
                self._create(dims, variables, constants, attrs or {}, run_id)
            else:
                self._reopen(resume_counts, run_id)
        except BaseException:
            self._lock.__exit__(None, None, None)
            raise
        # from here on the manifest is written by _write_segment only (one thread, in order); the
        # loop's thread keeps the attributes and the segment numbering
        self._attrs = dict(self.manifest["attrs"])
        self._attrs_dirty = False
        self._n_seg = len(self.manifest["segments"])
        self._closed = False

    # -- creation and reopening
    def _create(self, dims, variables, constants, attrs, run_id):
        # the store is built under a temporary name and renamed once its manifest is written, so
        # a store folder always has a manifest (a kill before leaves no store: nothing written yet)
        building = self.store.with_name(self.store.name + ".tmp")
        for old in (building, self.store):   # an earlier run's store on this output (the lock is ours)
            if old.exists():
                shutil.rmtree(old)
        building.mkdir(parents=True)
        hdr_tmp = building / "header.nc.tmp"
        # the constants as a netCDF-4 file through h5py (write_netcdf4; h5netcdf took ~20 ms for
        # these four variables), read back by _read_header
        write_netcdf4(hdr_tmp, {d: n for d, n in dims.items() if n is not None},
                      [(v.name, tuple(v.dims), np.asarray(values),
                        {"long_name": v.long_name, **({"units": v.units} if v.units else {})})
                       for v, values in constants], {}, track_order=True)
        commit_file(hdr_tmp, building / "header.nc")
        self.manifest = {
            "format": FORMAT, "run_id": run_id, "dims": dims,
            "variables": [{"owner": o, "name": v.name, "dims": list(v.dims), "units": v.units,
                           "long_name": v.long_name} for o, v in variables],
            "constants": [v.name for v, _ in constants],
            "header_sha256": _sha256(building / "header.nc"),
            "attrs": {k: _json_attr(val) for k, val in {**_cf_globals(attrs), **attrs, "run_id": run_id or ""}.items()},
            "segments": [],
        }
        self.counts = {d: 0 for d in self._unlimited}
        self._puts: dict[str, np.ndarray] = {}
        self._dirty = True
        for o, v in variables:      # whole variables start at 0 (as the single file did)
            if not (v.dims and v.dims[0] in self._unlimited):
                self._puts[v.name] = np.zeros(tuple(self._shapes[d] for d in v.dims))
        _write_json(building / MANIFEST, self.manifest)
        os.replace(building, self.store)
        _fsync_dir(self.store.parent)

    def _reopen(self, resume_counts, run_id):
        self.manifest = read_manifest(self.store)
        if run_id is not None and self.manifest.get("run_id") != run_id:
            raise StoreError("--resume", str(self.path),
                             "the checkpoint belongs to another run than the results store "
                             f"(run {run_id[:8]} vs {str(self.manifest.get('run_id'))[:8]}); run without --resume")
        want = {d: int(resume_counts.get(d, 0)) for d in self._unlimited}
        kept, counts = [], {d: 0 for d in self._unlimited}
        for seg in self.manifest["segments"]:
            if counts == want:
                break
            kept.append(seg)
            for d, n in seg["rows"].items():
                counts[d] = counts.get(d, 0) + n
        if counts != want:
            raise StoreError("--resume", str(self.path),
                             f"the results store holds {counts} samples at its segment boundaries, the "
                             f"checkpoint {want}: they do not belong together; run without --resume")
        for seg in kept:
            verify_segment(self.store, seg)
        for seg in self.manifest["segments"][len(kept):]:   # written after the checkpoint: repeated now
            (self.store / seg["file"]).unlink(missing_ok=True)
        self.manifest["segments"] = kept
        self.manifest["format"] = FORMAT     # a format-1 store goes on with format-2 segments (both read)
        self.counts = counts
        self._puts = {}
        last = _last_puts(self.store, kept, self.manifest)
        self._puts.update(last)
        for v in self.manifest["variables"]:
            if v["name"] not in self._puts and not (v["dims"] and v["dims"][0] in self._unlimited):
                self._puts[v["name"]] = np.zeros(tuple(self._shapes[d] for d in v["dims"]))
        self.manifest["attrs"]["complete"] = 0
        self._dirty = True
        _write_json(self.store / MANIFEST, self.manifest)

    @property
    def n_time(self) -> int:
        return self.counts.get("time", 0)

    @property
    def n_snap(self) -> int:
        return self.counts.get("snapshot", 0)

    # -- the observers' interface
    def _buffer(self, key, need, width):
        """The row buffer of the group ``key`` with room for ``need`` rows (≤ the group's cap): the
        one being filled, else a written one back from the thread (the second is made at the
        group's first flush), else (both with the thread) one once the thread is done; grown by
        doubling (its filled rows copied), so a buffer holds about what one segment needs."""
        buf = self._rows[key]
        if buf is None:
            spare = self._spare[key]
            if not spare and self._made[key] >= 2 and self._queue is not None:
                self._queue.join()      # the thread is a whole segment behind: wait (it has the GIL then)
            if spare:
                buf = spare.pop()
            else:                       # (or the thread failed: its error is raised at the next flush)
                buf = np.empty((min(self._layout[key][2], max(need, INITIAL_BYTES // (8 * width))), width))
                self._made[key] += 1
            self._rows[key] = buf
        if buf.shape[0] < need:
            cap = self._layout[key][2]
            grown = np.empty((min(cap, max(need, 2 * buf.shape[0])), width))
            k = self._k[key]
            grown[:k] = buf[:k]
            buf = self._rows[key] = grown
        return buf

    def append(self, owner: str, dim: str, row):
        """Buffer one sample of ``owner``'s group along ``dim``: a flat row (its variables in the
        order declared, each flattened) or a dict name -> value."""
        key = (owner, dim)
        cols, width, cap = self._layout[key]
        k = self._k[key]
        buf = self._buffer(key, k + 1, width)
        if isinstance(row, dict):
            for name, a, b, _ in cols:
                buf[k, a:b] = np.ravel(row[name])
        else:
            buf[k] = row
        self._k[key] = k + 1
        if k + 1 >= cap:
            self.flush(wait=False)

    def append_rows(self, owner: str, dim: str, rows):
        """Buffer a block of samples of ``owner``'s group along ``dim`` (rows (n, width): flat
        rows as :meth:`append` takes them), the same as appending them one at a time."""
        key = (owner, dim)
        cols, width, cap = self._layout[key]
        rows = np.asarray(rows, float).reshape(-1, width)
        i = 0
        while i < rows.shape[0]:
            k = self._k[key]
            n = min(cap - k, rows.shape[0] - i)
            buf = self._buffer(key, k + n, width)
            buf[k:k + n] = rows[i:i + n]
            self._k[key] = k + n
            i += n
            if k + n >= cap:
                self.flush(wait=False)

    def put(self, name: str, values):
        """Write a variable without an unlimited dimension whole (e.g. a profile along MD); it
        goes to disk with the next flush."""
        new = np.array(values, dtype=float)
        old = self._puts.get(name)
        if old is None or old.shape != new.shape or old.tobytes() != new.tobytes():
            self._puts[name] = new
            self._dirty = True       # the next flush writes a segment even without rows

    def set_attrs(self, attrs: dict):
        self._attrs.update({k: _json_attr(v) for k, v in attrs.items()})
        self._attrs_dirty = True

    # -- writing
    def flush(self, wait: bool = True):
        """Hand what is buffered over as one new segment; with ``wait`` (the default: a
        checkpoint follows) return when every segment handed over is durable and named by the
        manifest. A segment write that failed raises here (or at the next flush)."""
        self._raise_error()
        rows = {}
        for dim in self._unlimited:
            keys = [key for key in self._groups if key[1] == dim and self._k[key] > 0]
            if keys:
                rows[dim] = (keys, max(self._k[key] for key in keys))
        if rows or self._dirty:
            self._n_seg += 1
            blocks = []
            for dim, (keys, k) in rows.items():
                for key in keys:
                    buf = self._rows[key]
                    blocks.append((key, buf, self._k[key], k))
                    self._rows[key] = None           # the buffer is the segment's until written
                    self._k[key] = 0
                    if self._made[key] < 2:          # the group's second buffer now, as large as the first
                        self._spare[key].append(np.empty_like(buf))   # (not when the thread first lags)
                        self._made[key] += 1
                self.counts[dim] += k
            job = functools.partial(self._write_segment, f"seg-{self._n_seg:06d}.h5", blocks,
                                    {d: k for d, (_, k) in rows.items()}, dict(self._puts), dict(self._attrs))
        elif self._attrs_dirty:
            # only the attributes changed (a run's end after its last checkpoint: the summary,
            # ``complete``): they live in the manifest, so no segment (HDF5 file, fsync, SHA-256)
            job = functools.partial(self._write_attrs, dict(self._attrs))
        else:
            job = None
        if job is not None:
            self._dirty = self._attrs_dirty = False
            if self._background:
                self._submit(job)
            else:
                job()
        if wait and self._queue is not None:
            self._queue.join()
        self._raise_error()

    def _submit(self, job):
        if self._thread is None:
            self._queue = queue.Queue(MAX_PENDING)    # put() waits while it is full (bounded memory)
            self._thread = threading.Thread(target=self._work, name=f"results-store:{self.path.name}", daemon=True)
            self._thread.start()
        self._queue.put(job)

    def _work(self):
        """The writer thread: segments in the order handed over; after a failure none more (the
        manifest must never name a segment after a missing one)."""
        while True:
            job = self._queue.get()
            try:
                if job is None:
                    return
                if self._error is None:
                    job()
            except BaseException as exc:   # noqa: BLE001 (raised in the loop's thread at the next flush)
                self._error = exc
            finally:
                job = None      # not held while waiting for the next: it holds a segment's rows or a checkpoint
                self._queue.task_done()

    def checkpoint(self, data: dict, save=None) -> None:
        """Flush, then write the checkpoint ``data`` (:func:`save_checkpoint`, or ``save(path,
        data)``) after every segment handed over, without waiting: the writer thread writes the
        segments, the manifest naming them and then the checkpoint, in that order, so the
        checkpoint never names rows that are not durable. ``data`` is copied now (the run goes
        on changing its arrays). A run killed before the checkpoint is on disk resumes from the
        one before, and repeats the steps since."""
        self.flush(wait=False)
        job = functools.partial(save or save_checkpoint, self.path, _copy_tree(data))
        if self._background:
            self._submit(job)
        else:
            job()

    def _raise_error(self):
        """Raise a failed segment write once (it stays recorded: the thread writes no more)."""
        if self._error is not None and not self._error_raised:
            self._error_raised = True
            raise self._error

    def _write_segment(self, name, blocks, rows, puts, attrs):
        """Write one segment (temporary name, fsync, rename), then the manifest naming it (the same
        way). Format 2: one dataset per group (``rows.<owner>.<dim>``: its rows, NaN-padded to
        the dimension's rows of the segment) and one for the whole variables (``puts``: their
        values flattened in the order the segment record lists them)."""
        tmp = self.store / (name + ".tmp")
        # plain HDF5 through h5py, one dataset per group (h5netcdf's bookkeeping costs ~17 ms per
        # variable, one h5py dataset ~0.4 ms); names, dimensions and units are the manifest's. No
        # Fletcher-32: the manifest's SHA-256 covers every byte and is checked before each read
        # (Fletcher-32 was 5 of the 9 ms CPU of a 3 MB segment); the results file keeps it
        put_names = sorted(puts)
        flat = (np.concatenate([np.ravel(puts[n]) for n in put_names]) if put_names else np.zeros(0))
        with h5py.File(tmp, "w") as f:
            for key, buf, kk, k in blocks:
                data = buf[:k] if kk == k else np.concatenate([buf[:kk], np.full((k - kk, buf.shape[1]), np.nan)])
                f.create_dataset(_group_dataset(key), data=data)
            f.create_dataset("puts", data=flat)
        commit_file(tmp, self.store / name)
        for key, buf, _, _ in blocks:
            self._spare[key].append(buf)       # written: the loop may fill it again
        shapes = [list(np.shape(puts[n])) for n in put_names]
        if self._put_meta is not None and self._put_meta == (put_names, shapes):
            put_names, shapes = self._put_meta   # the same lists as the segment before (the manifest
        else:                                    # holds one record per segment for the whole run)
            self._put_meta = (put_names, shapes)
        seg = {"file": name, "sha256": _sha256(self.store / name), "rows": rows, "layout": "group-rows",
               "groups": [list(key) for key, _, _, _ in blocks], "puts": put_names, "put_shapes": shapes}
        self.manifest["segments"].append(seg)
        self.manifest["attrs"] = attrs
        _write_json(self.store / MANIFEST, self.manifest)

    def _write_attrs(self, attrs):
        """The manifest again (temporary name, fsync, rename) with these global attributes."""
        self.manifest["attrs"] = attrs
        _write_json(self.store / MANIFEST, self.manifest)

    def _var_meta(self, name):
        for v in self.manifest["variables"]:
            if v["name"] == name:
                return v
        raise KeyError(f"variable {name!r} was not declared")

    def _stop_thread(self):
        if self._thread is not None:
            self._queue.put(None)
            self._thread.join()
            self._thread = None

    def close(self, complete=False):
        """Flush, write the results file from the store (atomically) and release the lock. The
        store and the checkpoint stay: ``--resume --duration`` may extend a complete run."""
        if self._closed:
            return
        try:
            self._attrs["complete"] = int(bool(complete))
            self._attrs_dirty = True
            try:
                self.flush()
            finally:
                self._stop_thread()
            consolidate(self.store, self.path)
        finally:
            self._closed = True
            self._lock.__exit__(None, None, None)


# ---------------------------------------------------------------------------- reading
def read_manifest(store: Path) -> dict:
    """The manifest of a store (a :class:`StoreError` if missing or unreadable)."""
    path = Path(store) / MANIFEST
    try:
        m = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise StoreError("results", str(store), f"has no readable manifest ({exc})") from None
    if m.get("format") not in FORMATS:
        raise StoreError("results", str(store), f"is not a results store of this version (format {m.get('format')!r})")
    return m


def verify_segment(store: Path, seg: dict) -> None:
    path = Path(store) / seg["file"]
    if not path.is_file():
        raise StoreError("results", str(path), "segment named by the manifest is missing")
    if _sha256(path) != seg["sha256"]:
        raise StoreError("results", str(path), "segment is damaged (SHA-256 differs from the manifest's)")


def _read_nc(path: Path) -> dict:
    """name -> array of a segment file's datasets (read after its SHA-256 was checked; format-1
    segments also carry Fletcher-32 per chunk)."""
    out = {}
    try:
        with h5py.File(path, "r") as f:
            for name, v in f.items():
                out[name] = v[()]
    except Exception as exc:   # h5py raises OSError, KeyError, RuntimeError … on damaged files
        raise StoreError("results", str(path), f"cannot be read ({type(exc).__name__}: {exc})") from None
    return out


def _read_segment(store: Path, seg: dict, m: dict) -> dict:
    """Variable name -> values of one segment: its rows of the variables along an unlimited
    dimension and the whole variables it carries (format 1: one dataset per variable; format 2:
    one per group and one for the whole variables, see :meth:`ResultWriter._write_segment`)."""
    path = Path(store) / seg["file"]
    data = _read_nc(path)
    if seg.get("layout") != "group-rows":
        return data
    out = {}
    try:
        layout = _group_columns(m["variables"], m["dims"])
        for owner, dim in seg.get("groups", []):
            block = data[_group_dataset((owner, dim))]
            for name, a, b, shape in layout[(owner, dim)][0]:
                out[name] = block[:, a:b].reshape((block.shape[0],) + shape)
        flat, o = np.asarray(data.get("puts", np.zeros(0)), float), 0
        for name, shape in zip(seg["puts"], seg["put_shapes"]):
            size = int(np.prod(shape)) if shape else 1
            out[name] = flat[o:o + size].reshape(shape)
            o += size
    except (KeyError, ValueError, IndexError) as exc:
        raise StoreError("results", str(path), f"does not match the manifest ({type(exc).__name__}: {exc})") from None
    return out


def _last_puts(store: Path, segments: list, m: dict) -> dict:
    """The whole variables as of the last segment (each segment carries their current values)."""
    if not segments:
        return {}
    seg = segments[-1]
    data = _read_segment(store, seg, m)
    return {k: np.asarray(data[k], float) for k in seg["puts"] if k in data}


#: netCDF-4's own attributes of a variable (h5netcdf hides them; write_netcdf4 writes them itself)
_NC4_ATTRS = frozenset({"DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME", "_Netcdf4Dimid", "_Netcdf4Coordinates",
                        "_nc3_strict", "_FillValue"})


def _read_header(path: Path):
    """(values, {name: (dims, attributes)}, {dimension: size}) of a store's ``header.nc``, a
    netCDF-4 file (written by h5netcdf in older stores, by :func:`write_netcdf4` now) read with
    h5py alone, as h5netcdf reads it: variables in creation order, their attributes without
    netCDF-4's own (h5netcdf took ~15 ms to open this file of four variables)."""
    values, meta, dims = {}, {}, {}
    with h5py.File(path, "r") as f:
        for name, ds in f.items():
            attrs = ds.attrs
            if attrs.get("CLASS") is not None and bytes(attrs["CLASS"]) == b"DIMENSION_SCALE":
                dims[name] = int(ds.shape[0])
                if bytes(attrs.get("NAME", b"")).startswith(_NOT_A_VARIABLE):
                    continue                       # a dimension only
                vdims = (name,)
            elif "DIMENSION_LIST" in attrs:
                vdims = tuple(f[refs[0]].name.lstrip("/") for refs in attrs["DIMENSION_LIST"])
            else:
                vdims = ()
            values[name] = ds[()]
            meta[name] = (vdims, {k: v for k, v in attrs.items() if k not in _NC4_ATTRS})
    return values, meta, dims


def _store_content(store: Path):
    """(dimension sizes, variables [(name, dims, values, attributes)], global attributes) of the
    store, every segment checked: the content of :func:`store_dataset` without xarray."""
    store = Path(store)
    m = read_manifest(store)
    if _sha256(store / "header.nc") != m["header_sha256"]:
        raise StoreError("results", str(store / "header.nc"), "is damaged (SHA-256 differs from the manifest's)")
    unlimited = [d for d, n in m["dims"].items() if n is None]
    for seg in m["segments"]:
        verify_segment(store, seg)
    counts = {d: sum(s["rows"].get(d, 0) for s in m["segments"]) for d in unlimited}
    shapes = {d: (counts[d] if n is None else n) for d, n in m["dims"].items()}
    # each variable along an unlimited dimension filled segment by segment into its whole array
    # (one segment's rows in memory besides the result; concatenating the parts of every
    # segment at the end held the results twice)
    rows: dict[str, list] = {}       # name -> [values, rows filled]
    for seg in m["segments"]:
        data = _read_segment(store, seg, m)
        for v in m["variables"]:
            d = v["dims"][0] if v["dims"] else None
            if d in unlimited and d in seg["rows"]:
                if v["name"] in data:
                    part = np.asarray(data[v["name"]])
                else:   # a group with no samples in this segment (groups along d are appended together)
                    part = np.full((seg["rows"][d],) + tuple(m["dims"][x] for x in v["dims"][1:]), np.nan)
                entry = rows.setdefault(v["name"], [None, 0])
                if entry[0] is None:
                    entry[0] = np.empty((counts[d],) + part.shape[1:], part.dtype)
                elif np.result_type(entry[0], part) != entry[0].dtype:     # as np.concatenate would
                    entry[0] = entry[0].astype(np.result_type(entry[0], part))
                k = entry[1]
                if k + part.shape[0] > entry[0].shape[0] or part.shape[1:] != entry[0].shape[1:]:
                    raise StoreError("results", str(Path(store) / seg["file"]),
                                     f"does not match the manifest (rows of {v['name']!r})")
                entry[0][k:k + part.shape[0]] = part
                entry[1] = k + part.shape[0]
        del data
    puts = _last_puts(store, m["segments"], m)
    try:
        header, const_meta, header_dims = _read_header(store / "header.nc")
    except Exception as exc:   # noqa: BLE001 (checked by its SHA-256 above; anything else is damage too)
        raise StoreError("results", str(store / "header.nc"), f"cannot be read ({type(exc).__name__})") from None
    variables = {}
    for v in m["variables"]:
        dims = tuple(v["dims"])
        shape = tuple(shapes[d] for d in dims)
        if dims and dims[0] in unlimited:
            values = rows[v["name"]][0] if v["name"] in rows else np.full(shape, np.nan)
        else:
            values = puts.get(v["name"], np.zeros(shape))
        variables[v["name"]] = (dims, np.asarray(values), {"units": v["units"], "long_name": v["long_name"]})
    for name, (dims, attrs) in const_meta.items():
        variables[name] = (dims, np.asarray(header[name]), attrs)
    attrs = dict(m["attrs"])
    attrs = {k: (json.dumps(v) if isinstance(v, (list, dict)) else ("" if v is None else v)) for k, v in attrs.items()}
    sizes = {**header_dims, **shapes}
    return sizes, [(n, d, v, a) for n, (d, v, a) in variables.items()], attrs


def store_dataset(store: Path):
    """The store's content as an :class:`xarray.Dataset` (every segment checked)."""
    import xarray as xr
    _, variables, attrs = _store_content(store)
    from ..cf import labels_coordinate   # monitor names as a coordinate, not a JSON attribute (CF)
    return labels_coordinate(xr.Dataset({n: xr.Variable(d, v, a) for n, d, v, a in variables}, attrs=attrs))


_NOT_A_VARIABLE = b"This is a netCDF dimension but not a netCDF variable."


def _labels(sizes, attrs, attr="monitor_labels", name="monitor_label", dim="monitor",
            long_name="name of the monitor node"):
    """The monitor names (JSON attribute ``attr``) as the text coordinate variable ``name`` along
    ``dim``, as :func:`drillstring.cf.labels_coordinate` makes it of a dataset (None where absent
    or not fitting; then the attribute stays)."""
    from ..cf import attribute_labels, var
    labels = attribute_labels(attrs, sizes, attr, dim)
    if labels is None:
        return None
    attrs.pop(attr)
    return (name, (dim,), np.array(labels, dtype=str), var(None, long_name))


def write_netcdf4(path: Path, sizes: dict, variables: list, attrs: dict, coords=(), track_order=False) -> None:
    """Write a netCDF-4 file with h5py alone, as xarray's ``to_netcdf(engine="h5netcdf")`` writes
    these variables: dimension scales (a variable named as its one dimension is that dimension's
    coordinate, every other dimension a bare scale), ``_Netcdf4Dimid`` / ``_Netcdf4Coordinates``,
    ``_FillValue`` NaN on floating-point variables, text as CF character arrays (``S1`` along
    ``string<N>``, ``_Encoding`` utf-8), the ``coordinates`` attribute naming ``coords`` (text
    coordinates along a variable's dimensions), Fletcher-32 checksums on every non-empty array.

    ``variables``: (name, dims, values, attributes) in order. Writing the 61 variables of a
    transient run takes a few tens of ms this way; through xarray and h5netcdf it took 0.35–0.6 s
    (h5netcdf looks every dimension and variable up by name again for each variable it creates).
    ``track_order``: the root group keeps the variables' creation order (the store's header, read
    back in that order, as h5netcdf wrote it; the results file keeps HDF5's default).
    """
    enc = []
    for name, dims, values, a in variables:
        a = dict(a)
        values = np.asarray(values)
        if values.dtype.kind in "UO":    # text: CF character array
            b = np.char.encode(values.astype(str), "utf-8")
            n = max(1, int(b.dtype.itemsize))
            values = np.asarray(b, dtype=f"S{n}").reshape(values.shape + (1,)).view("S1")
            dims = tuple(dims) + (f"string{n}",)
            a["_Encoding"] = "utf-8"
            sizes = {**sizes, f"string{n}": n}
        enc.append((name, tuple(dims), values, a))
    dimid = {}
    for _, dims, _, _ in enc:            # ids in order of first use (as xarray sets the dimensions)
        for d in dims:
            dimid.setdefault(d, len(dimid))
    own = {name for name, dims, _, _ in enc if dims == (name,)}
    coord_dims = {name: set(dims[:1]) for name, dims, _, _ in enc if name in coords}
    with h5py.File(path, "w", **({"track_order": True} if track_order else {})) as f:
        scales = {}
        for d, i in dimid.items():
            if d in own:
                continue
            ds = f.create_dataset(d, shape=(sizes[d],), dtype=">f4", track_order=True,
                                  **({"maxshape": (None,)} if sizes[d] == 0 else {}))
            ds.attrs["_Netcdf4Dimid"] = np.int32(i)
            ds.make_scale(_NOT_A_VARIABLE + bytes(f"{sizes[d]:10}", "ascii"))
            scales[d] = ds
        for name, dims, values, a in enc:
            floating = values.dtype.kind == "f"
            kw = {"fletcher32": True} if values.ndim and values.size else {}
            if floating:
                kw["fillvalue"] = np.nan
            ds = f.create_dataset(name, data=values, track_order=True, **kw)
            ids = np.array([dimid[d] for d in dims], np.int32)
            if name in own:
                ds.make_scale(name)
                scales[name] = ds
            else:
                for k, d in enumerate(dims):
                    ds.dims[k].attach_scale(scales[d])
            if len(ids):
                ds.attrs["_Netcdf4Coordinates"] = ids
                ds.attrs["_Netcdf4Dimid"] = ids[0]
            if floating:
                ds.attrs["_FillValue"] = np.array([np.nan])
            for k, v in a.items():
                ds.attrs[k] = v
            names = [c for c, cd in coord_dims.items() if c != name and cd <= set(dims)]
            if names:
                ds.attrs["coordinates"] = " ".join(names)
        for k, v in attrs.items():
            if isinstance(v, str):
                f.attrs[k] = v
            else:
                f.attrs[k] = np.atleast_1d(np.asarray(int(v) if isinstance(v, bool) else v))
        props = (f"version=2,drillstring={_version()},hdf5={h5py.version.hdf5_version},"
                 f"h5py={h5py.__version__}")
        f.attrs["_NCProperties"] = np.array(props, dtype=h5py.string_dtype("ascii", len(props)))


def _version():
    from .. import __version__
    return __version__


def consolidate(store: Path, out: Path) -> Path:
    """Write the store as one netCDF-4 file ``out`` (temporary name, fsync, rename), every
    variable with Fletcher-32 checksums so a damaged chunk raises instead of reading zeros
    (:func:`write_netcdf4`: the file xarray writes of :func:`store_dataset`, without xarray)."""
    sizes, variables, attrs = _store_content(store)
    label = _labels(sizes, attrs)
    out = Path(out)
    tmp = out.with_name(out.name + ".tmp")
    write_netcdf4(tmp, sizes, variables + ([label] if label else []), attrs, coords=[label[0]] if label else [])
    commit_file(tmp, out)
    return out


def open_results(path):
    """The results of a run as an :class:`xarray.Dataset`: from its store while one exists (a
    run that goes on or was killed), else from the results file."""
    import xarray as xr
    path = Path(path)
    store = store_path(path)
    if (store / MANIFEST).is_file():
        return store_dataset(store)
    if path.is_dir() and (path / MANIFEST).is_file():
        return store_dataset(path)
    if not path.exists():
        raise CaseError("results", str(path), "does not exist (no results file and no results store)")
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return ds.load()      # every chunk read: a damaged one fails its Fletcher-32 check here
    except Exception as exc:   # h5py raises OSError, KeyError, RuntimeError … on damaged files
        raise StoreError("results", str(path), f"cannot be read ({type(exc).__name__}: {exc})") from None


# ---------------------------------------------------------------------------- checkpoints
def checkpoint_path(results: Path) -> Path:
    results = Path(results)
    return results.with_name(results.name + ".ckpt.npz")


def _copy_tree(data: dict) -> dict:
    """A copy of a checkpoint's nested dict whose arrays the run can no longer change."""
    return {k: (_copy_tree(v) if isinstance(v, dict) else np.array(v)) for k, v in data.items()}


def _flatten(d: dict, prefix: str, flat: dict) -> dict:
    """flat[prefix + 'a/b'] = the array of d['a']['b'], in the dicts' order. (A module function:
    a recursive closure is a reference cycle that kept every checkpoint's arrays until the next
    garbage collection.)"""
    for k, v in d.items():
        if isinstance(v, dict):
            _flatten(v, f"{prefix}{k}/", flat)
        else:
            flat[f"{prefix}{k}"] = np.asarray(v)
    return flat


def save_checkpoint(results: Path, data: dict) -> Path:
    """Write the checkpoint of ``results`` to a temporary name, fsync it and rename it (a kill at
    any instant leaves the previous checkpoint or the new one, whole); nested dicts are
    flattened with '/', strings kept as 0-d unicode arrays."""
    flat = _flatten(data, "", {})
    path = checkpoint_path(results)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        np.savez(f, **flat)
    commit_file(tmp, path)
    return path


def load_checkpoint(results: Path) -> dict:
    """The checkpoint of ``results`` (a :class:`StoreError` if it is damaged: zip's CRC-32)."""
    path = checkpoint_path(results)
    out: dict = {}
    try:
        with np.load(path, allow_pickle=False) as z:
            for k in z.files:
                parts = k.split("/")
                d = out
                for p in parts[:-1]:
                    d = d.setdefault(p, {})
                val = z[k]
                d[parts[-1]] = val.item() if val.ndim == 0 else val
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as exc:
        raise StoreError("--resume", str(path), f"the checkpoint is damaged ({exc}); run without --resume") from None
    return out


__all__ = ["Variable", "ResultWriter", "save_checkpoint", "load_checkpoint", "checkpoint_path", "store_path",
           "open_results", "consolidate", "store_dataset", "read_manifest", "StoreError", "commit_file"]
