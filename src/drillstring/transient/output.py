"""Results of a transient run, written to disk while the run goes.

One netCDF-4 (HDF5) file through h5netcdf, readable with ``xarray.open_dataset``:

* dimensions ``time`` and ``snapshot`` are unlimited and grow as samples are flushed (every
  ``output.flush_every`` samples), so memory does not grow with simulated time and a run that
  is killed keeps everything flushed before;
* ``monitor`` (monitor nodes) and ``node`` (all nodes) are fixed;
* the variables are declared by the run's observers (:mod:`.observe`): each owns its
  variables and appends its own samples (:meth:`ResultWriter.append`) or writes them whole
  (:meth:`ResultWriter.put`); the writer knows no drilling quantity;
* global attributes: ``case_json`` (the case, as validated, in JSON), ``simulation_json``
  (the validated ``[simulation]`` table), ``drillstring_version``, ``units_convention``,
  ``frame_convention``; every variable has ``units`` and ``long_name``.

Checkpoints go to a separate ``<results>.ckpt.npz`` written atomically (temporary file +
rename), so a kill during a checkpoint leaves the previous one intact.
"""
from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from pathlib import Path

import h5netcdf
import numpy as np

log = logging.getLogger(__name__)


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


class ResultWriter:
    """Streams the observers' samples into the results file (see the module docstring).

    ``dims``: name -> size (None: unlimited). ``variables``: (owner, Variable) pairs, in file
    order; the variables an owner has along one unlimited dimension form its *group*, appended
    one flat row at a time (:meth:`append`: the variables' values, each flattened, in the order
    declared). Groups along the same unlimited dimension must be appended at the same samples.
    ``constants``: (Variable, values) written once when the file is created (coordinates).
    ``resume_counts``: dimension -> samples kept, to reopen a file at a checkpoint.
    """

    def __init__(self, path, *, dims=None, variables=(), constants=(), attrs=None, flush_every=1000,
                 resume_counts=None):
        self.path = Path(path)
        self.flush_every = int(flush_every)
        variables = list(variables)
        self._unlimited = [d for d, n in (dims or {}).items() if n is None]
        # groups: (owner, dim) -> [names], widths; buffers filled in place and written in chunks
        self._groups: dict[tuple, list] = {}
        shapes = {d: n for d, n in (dims or {}).items()}
        for owner, v in variables:
            if v.dims and v.dims[0] in self._unlimited:
                self._groups.setdefault((owner, v.dims[0]), []).append(v)
        self._layout = {}
        for key, vs in self._groups.items():
            o, cols = 0, []
            for v in vs:
                shape = tuple(shapes[d] for d in v.dims[1:])
                size = int(np.prod(shape)) if shape else 1
                cols.append((v.name, o, o + size, shape))
                o += size
            cap = max(1, min(self.flush_every, 2 ** 17 // max(o, 1)))
            self._layout[key] = (cols, o, cap)
        self._rows = {key: None for key in self._groups}
        self._k = {key: 0 for key in self._groups}
        if resume_counts is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            f = h5netcdf.File(self.path, "w")
            f.dimensions = dict(dims or {})
            for owner, v in variables:
                grows = v.dims[0] in self._unlimited if v.dims else False
                var = self._var(f, v, shapes, grows)
                if not grows:
                    var[...] = 0.0
            for v, values in constants:
                values = np.asarray(values)
                var = f.create_variable(v.name, v.dims, values.dtype)
                var[...] = values
                var.attrs.update(long_name=v.long_name, **({"units": v.units} if v.units else {}))
            for k, val in (attrs or {}).items():
                f.attrs[k] = val
            f.attrs["complete"] = 0
            self.counts = {d: 0 for d in self._unlimited}
        else:
            f = h5netcdf.File(self.path, "r+")
            self.counts = {d: int(resume_counts.get(d, 0)) for d in self._unlimited}
            for d, n in self.counts.items():
                if f.dimensions[d].size > n:
                    f.resize_dimension(d, n)
            f.attrs["complete"] = 0
        self.f = f
        self._vars = {}     # name -> the h5py dataset behind the variable
        self._along = {}    # unlimited dimension -> the h5py datasets that grow with it
        f.flush()

    @property
    def n_time(self) -> int:
        return self.counts.get("time", 0)

    @property
    def n_snap(self) -> int:
        return self.counts.get("snapshot", 0)

    @staticmethod
    def _var(f, v: Variable, shapes, grows):
        kw = {}
        if grows:
            rest = int(np.prod([shapes[d] for d in v.dims[1:]])) if len(v.dims) > 1 else 1
            rows = 1024 if rest == 1 else max(1, min(256, 4096 // rest))
            kw["chunks"] = (rows,) + tuple(shapes[d] for d in v.dims[1:])
        var = f.create_variable(v.name, v.dims, float, fillvalue=np.nan if grows else None, **kw)
        var.attrs.update(units=v.units, long_name=v.long_name)
        return var

    def append(self, owner: str, dim: str, row):
        """Buffer one sample of ``owner``'s group along ``dim``: a flat row (its variables in the
        order declared, each flattened) or a dict name -> value."""
        key = (owner, dim)
        cols, width, cap = self._layout[key]
        buf = self._rows[key]
        if buf is None:
            buf = self._rows[key] = np.empty((cap, width))
        k = self._k[key]
        if isinstance(row, dict):
            for name, a, b, _ in cols:
                buf[k, a:b] = np.ravel(row[name])
        else:
            buf[k] = row
        self._k[key] = k + 1
        if k + 1 >= cap:
            self.flush()

    def put(self, name: str, values):
        """Write a variable without an unlimited dimension whole (e.g. a profile along MD)."""
        self.f.variables[name][...] = values

    def set_attrs(self, attrs: dict):
        for k, val in attrs.items():
            self.f.attrs[k] = val

    def _h5_datasets(self, dim):
        """The h5py datasets that grow with ``dim`` (its scale, then each variable along it).

        Resizing them directly is ~4× faster than h5netcdf's ``resize_dimension`` (which walks
        every variable in Python on each call), but ``_h5ds`` is h5netcdf's private handle:
        when a version lacks it, [] makes the writer use the public API instead.
        """
        try:
            return [self.f.dimensions[dim]._h5ds] + [
                v._h5ds for name, v in self.f.variables.items() if name != dim and v.dimensions[:1] == (dim,)]
        except AttributeError:
            return []

    def _resize(self, dim, n):
        along = self._along.get(dim)
        if along is None:   # what h5netcdf's resize_dimension resizes (its scale, then each variable), found once
            along = self._along[dim] = self._h5_datasets(dim)
        if along:
            for ds in along:
                ds.resize(n, axis=0)
        else:
            self.f.resize_dimension(dim, n)

    def flush(self):
        for dim in self._unlimited:
            keys = [key for key in self._groups if key[1] == dim and self._k[key] > 0]
            if not keys:
                continue
            n0 = self.counts[dim]
            k = max(self._k[key] for key in keys)
            self._resize(dim, n0 + k)
            for key in keys:
                cols, _, _ = self._layout[key]
                rows, kk = self._rows[key], self._k[key]
                for name, a, b, shape in cols:
                    ds = self._vars.get(name)
                    if ds is None:
                        v = self.f.variables[name]
                        ds = self._vars[name] = getattr(v, "_h5ds", v)
                    ds[n0:n0 + kk, ...] = rows[:kk, a:b].reshape((kk,) + shape)
                self._k[key] = 0
            self.counts[dim] = n0 + k
        self.f.flush()

    def close(self, complete=False):
        self.flush()
        self.f.attrs["complete"] = int(bool(complete))
        self.f.close()


def checkpoint_path(results: Path) -> Path:
    results = Path(results)
    return results.with_name(results.name + ".ckpt.npz")


def save_checkpoint(results: Path, data: dict) -> Path:
    """Atomically write the checkpoint of ``results``; nested dicts are flattened with '/'."""
    flat = {}

    def put(prefix, d):
        for k, v in d.items():
            if isinstance(v, dict):
                put(f"{prefix}{k}/", v)
            else:
                flat[f"{prefix}{k}"] = np.asarray(v)

    put("", data)
    path = checkpoint_path(results)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, **flat)
    os.replace(tmp, path)
    return path


def load_checkpoint(results: Path) -> dict:
    path = checkpoint_path(results)
    out: dict = {}
    with np.load(path, allow_pickle=False) as z:
        for k in z.files:
            parts = k.split("/")
            d = out
            for p in parts[:-1]:
                d = d.setdefault(p, {})
            val = z[k]
            d[parts[-1]] = val.item() if val.ndim == 0 else val
    return out


__all__ = ["Variable", "ResultWriter", "save_checkpoint", "load_checkpoint", "checkpoint_path"]
