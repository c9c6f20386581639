"""Results of a transient run, written to disk while the run goes.

One netCDF-4 (HDF5) file through h5netcdf, readable with ``xarray.open_dataset``:

* dimensions ``time`` and ``snapshot`` are unlimited and grow as samples are flushed (every
  ``output.flush_every`` samples), so memory does not grow with simulated time and a run that
  is killed keeps everything flushed before;
* ``monitor`` (monitor nodes) and ``node`` (all nodes) are fixed;
* global attributes: ``case_json`` (the case, as validated, in JSON), ``simulation_json``
  (the validated ``[simulation]`` table), ``drillstring_version``, ``units_convention``,
  ``frame_convention``; every variable has ``units`` and ``long_name``.

Checkpoints go to a separate ``<results>.ckpt.npz`` written atomically (temporary file +
rename), so a kill during a checkpoint leaves the previous one intact.
"""
from __future__ import annotations

import json
import logging
import os
from pathlib import Path

import h5netcdf
import numpy as np

log = logging.getLogger(__name__)

# name: (dims kind, units, long name)
SERIES = {
    "hook_load": ("N", "hook load (tension of the first element, seed 000 eq. 9)"),
    "surface_torque": ("N m", "torque in the first element (+ drive torque carried down-hole)"),
    "top_drive_torque": ("N m", "motor torque of the PI top drive (0 when the spin is imposed)"),
    "wob": ("N", "weight on bit (compressive)"),
    "tob": ("N m", "torque on bit (resisting)"),
    "bit_spin": ("rad/s", "spin speed of the bit"),
    "top_spin": ("rad/s", "spin speed of the top"),
    "bit_axial_velocity": ("m/s", "axial velocity of the bit (+ down-hole)"),
    "hook_position": ("m", "axial displacement of the top node (+ down-hole)"),
    "newton_iterations": ("1", "Newton iterations of the step"),
    "substeps": ("1", "substeps of the step (> 1 after a rejection)"),
}
MONITOR = {
    "u": ("m", "axial displacement (+ down-hole)"),
    "v": ("m", "lateral displacement towards the high side, relative to the hole axis"),
    "w": ("m", "lateral displacement towards the right side, relative to the hole axis"),
    "radial": ("m", "radial displacement from the hole axis"),
    "whirl_angle": ("rad", "whirl angle, from the high side towards the right side"),
    "whirl_speed": ("rad/s", "whirl speed (+ in the sense of the spin: forward whirl)"),
    "whirl_direction": ("1", "+1 forward whirl, -1 backward whirl, 0 none (|whirl speed| < 0.1 rad/s)"),
    "spin": ("rad/s", "spin speed"),
    "acc_lateral_g": ("g", "radial (lateral) acceleration"),
    "acc_tangential_g": ("g", "tangential (circumferential) acceleration"),
    "acc_axial_g": ("g", "axial acceleration"),
    "contact_force": ("N", "wall contact (normal) force"),
    "friction_force": ("N", "wall friction force (magnitude)"),
    "friction_torque": ("N m", "wall friction torque resisting the spin"),
    "axial_force": ("N", "axial force of the element above the node (tension +)"),
    "torque": ("N m", "torque of the element above the node (+ drive torque carried down-hole)"),
    "stress_eq": ("Pa", "von Mises equivalent stress at the outer fibre of the element above"),
}
SNAPSHOT = {
    "snap_u": ("m", "axial displacement"),
    "snap_v": ("m", "lateral displacement, high side"),
    "snap_w": ("m", "lateral displacement, right side"),
    "snap_spin": ("rad/s", "spin speed"),
    "snap_contact_force": ("N", "wall contact force"),
    "snap_axial_force": ("N", "axial force (element above, tension +)"),
    "snap_torque": ("N m", "torque (element above)"),
}
# a sample row (ResultWriter.add_row): these scalars, then each MONITOR quantity over the monitors
TIME_VARS = ("time",) + tuple(SERIES)

PROFILE = {
    "contact_force_mean": ("N", "mean wall contact force"),
    "contact_force_max": ("N", "maximum wall contact force"),
    "friction_force_mean": ("N", "mean wall friction force"),
    "friction_force_max": ("N", "maximum wall friction force"),
    "friction_torque_mean": ("N m", "mean wall friction torque"),
    "friction_torque_max": ("N m", "maximum wall friction torque"),
    "impacts": ("1", "number of contact onsets"),
    "impacts_per_m": ("1/m", "contact onsets per metre of string"),
}


class ResultWriter:
    """Streams samples into the results file (see the module docstring)."""

    def __init__(self, path, *, attrs=None, node_md=None, monitor_nodes=None, monitor_md=None,
                 monitor_labels=None, flush_every=1000, resume_counts=None):
        self.path = Path(path)
        self.flush_every = int(flush_every)
        # sample rows (TIME_VARS, then the MONITOR blocks) and per-quantity snapshot buffers,
        # filled in place and written in chunks
        self._rows: np.ndarray | None = None
        self._buf_s: dict[str, np.ndarray] = {}
        self._cap_t = self.flush_every
        self._cap_s = max(1, self.flush_every // 20)
        self._k_t = self._k_s = 0
        if resume_counts is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            f = h5netcdf.File(self.path, "w")
            nn, nm = len(node_md), len(monitor_nodes)
            f.dimensions = {"time": None, "snapshot": None, "monitor": nm, "node": nn}
            self._var(f, "time", ("time",), "s", "simulated time")
            self._var(f, "snapshot_time", ("snapshot",), "s", "time of the whole-string snapshot")
            for k, (u, ln) in SERIES.items():
                self._var(f, k, ("time",), u, ln)
            for k, (u, ln) in MONITOR.items():
                self._var(f, k, ("time", "monitor"), u, ln, chunks=(256, nm))
            for k, (u, ln) in SNAPSHOT.items():
                self._var(f, k, ("snapshot", "node"), u, ln, chunks=(4, nn))
            for k, (u, ln) in PROFILE.items():
                self._var(f, k, ("node",), u, ln)[...] = 0.0
            v = f.create_variable("node_md", ("node",), float)
            v[...] = node_md
            v.attrs.update(units="m", long_name="measured depth of the node")
            v = f.create_variable("monitor_node", ("monitor",), np.int64)
            v[...] = np.asarray(monitor_nodes, np.int64)
            v.attrs.update(long_name="node number (0 = top)")
            v = f.create_variable("monitor_md", ("monitor",), float)
            v[...] = monitor_md
            v.attrs.update(units="m", long_name="measured depth of the monitor node")
            f.attrs["monitor_labels"] = json.dumps(list(monitor_labels))
            for k, val in (attrs or {}).items():
                f.attrs[k] = val
            f.attrs["complete"] = 0
            self.n_time = self.n_snap = 0
        else:
            f = h5netcdf.File(self.path, "r+")
            self.n_time, self.n_snap = (int(x) for x in resume_counts)
            if f.dimensions["time"].size > self.n_time:
                f.resize_dimension("time", self.n_time)
            if f.dimensions["snapshot"].size > self.n_snap:
                f.resize_dimension("snapshot", self.n_snap)
            f.attrs["complete"] = 0
        self.f = f
        self._vars = {}     # name -> the h5py dataset behind the variable
        self._along = {}    # unlimited dimension -> the h5py datasets that grow with it
        f.flush()

    @staticmethod
    def _var(f, name, dims, units, long_name, chunks=None):
        kw = {"chunks": chunks} if chunks else {"chunks": (1024,) if dims[0] in ("time", "snapshot") else None}
        if kw["chunks"] is None:
            kw = {}
        v = f.create_variable(name, dims, float, fillvalue=np.nan if dims[0] in ("time", "snapshot") else None, **kw)
        v.attrs.update(units=units, long_name=long_name)
        return v

    def add_row(self, row: np.ndarray):
        """Buffer one sample row: the TIME_VARS scalars, then each MONITOR quantity over the
        monitor nodes (the layout of ``Observer.sample_row``)."""
        if self._rows is None:
            self._rows = np.empty((self._cap_t, row.size))
        self._rows[self._k_t] = row
        self._k_t += 1
        if self._k_t >= self._cap_t:
            self.flush()

    def _time_buffers(self):
        """The buffered rows as name -> (rows, ...) views, in the layout of :meth:`add_row`."""
        if self._rows is None:
            return {}
        rows = self._rows
        nv = len(TIME_VARS)
        nm = (rows.shape[1] - nv) // len(MONITOR)
        out = {name: rows[:, i] for i, name in enumerate(TIME_VARS)}
        for j, name in enumerate(MONITOR):
            out[name] = rows[:, nv + j * nm:nv + (j + 1) * nm]
        return out

    def add_snapshot(self, snap: dict):
        self._k_s = self._put(self._buf_s, self._k_s, self._cap_s, snap)
        if self._k_s >= self._cap_s:
            self.flush()

    @staticmethod
    def _put(buf, k, cap, sample):
        """Copy ``sample`` into row k of the buffers (allocated at the first sample); k + 1."""
        if not buf:
            for name, val in sample.items():
                buf[name] = np.empty((cap,) + np.shape(val))
        for name, val in sample.items():
            buf[name][k] = val
        return k + 1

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

    def _write(self, buf, k, dim, count_attr):
        if k == 0:
            return
        n0 = getattr(self, count_attr)
        along = self._along.get(dim)
        if along is None:   # what h5netcdf's resize_dimension resizes (its scale, then each variable), found once
            along = self._along[dim] = self._h5_datasets(dim)
        if along:
            for ds in along:
                ds.resize(n0 + k, axis=0)
        else:
            self.f.resize_dimension(dim, n0 + k)
        for name, vals in buf.items():
            ds = self._vars.get(name)
            if ds is None:
                v = self.f.variables[name]
                ds = self._vars[name] = getattr(v, "_h5ds", v)
            ds[n0:n0 + k, ...] = vals[:k]
        setattr(self, count_attr, n0 + k)

    def flush(self):
        self._write(self._time_buffers(), self._k_t, "time", "n_time")
        self._write(self._buf_s, self._k_s, "snapshot", "n_snap")
        self._k_t = self._k_s = 0
        self.f.flush()

    def write_profiles(self, profiles: dict, attrs: dict | None = None):
        for k, val in profiles.items():
            self.f.variables[k][...] = val
        for k, val in (attrs or {}).items():
            self.f.attrs[k] = val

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


__all__ = ["ResultWriter", "save_checkpoint", "load_checkpoint", "checkpoint_path",
           "TIME_VARS", "SERIES", "MONITOR", "SNAPSHOT", "PROFILE"]
