"""Bit side force over whole revolutions of a transient run (seed 004 §2.4 with the dynamics).

:class:`BitSideForceObserver` samples, every ``every`` steps, the force of the bit on the
formation in the hole frame at the bit and the bend's toolface (its toolface in the case plus
the housing's spin angle at the bend). The force is the support reaction that holds the bit on
the hole axis, from the last element's balance at the bit node (elastic and geometric forces
less its own weight, plus its inertia, Rayleigh damping and gyroscopic forces: the row of
M a + C v + f_int − f_gravity at the bit's lateral DOFs), plus the wall contact on the bit's
other nodes (a full-gauge bit's top); no unbalance acts at the bit. :func:`revolutions`
keeps the samples of the last whole housing revolutions and :func:`summarize_run` applies
eqs. 10–14 to them (time-uniform samples, so each is one of the n of eq. 11).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import CaseError
from ..fem.build import bit_nodes_of
from ..transient.observe import Observer
from ..transient.output import Variable
from .steering import SideForces, summarize

__all__ = ["BitSideForceObserver", "BitFootageObserver", "revolutions", "summarize_run", "dominant_period",
           "footage_of_run"]


class BitSideForceObserver(Observer):
    """Samples ``bit_time`` (s), ``bit_build_force``, ``bit_walk_force``, ``bit_axial_force`` (N, the
    bit on the formation, hole frame at the bit) and ``bend_toolface`` (rad, unwrapped)."""

    name = "steering"

    def __init__(self, prep, every: int = 1):
        m = prep.model
        if not m.bends:
            raise CaseError("string.component", "no bent housing", "a motor with bend_angle > 0 for steering")
        self.m, self.every = m, max(1, int(every))
        ne = m.n_elements
        self.e = ne - 1
        self.dofs = np.arange(6 * self.e, 6 * self.e + 12)
        a, b = m._rayleigh
        self.M = m.Mn[self.e]
        self.C = a * m.Mn[self.e] + b * m.K0n[self.e]
        self.G = m.Gn[self.e]
        self.T = m.T[self.e]
        nodes = bit_nodes_of(prep.case, prep.mesh)
        self.gauge = np.array([n for n in nodes if n != m.n_nodes - 1], dtype=np.int64)
        self.bend = m.bends[0]
        self._row = np.zeros(5)

    def dimensions(self):
        return {"bit_sample": None}

    def variables(self):
        return [Variable("bit_time", ("bit_sample",), "s", "time of the bit side-force sample"),
                Variable("bit_build_force", ("bit_sample",), "N", "force of the bit on the formation, high side"),
                Variable("bit_walk_force", ("bit_sample",), "N", "force of the bit on the formation, right side"),
                Variable("bit_axial_force", ("bit_sample",), "N", "force of the rock on the bit along the hole"),
                Variable("bend_toolface", ("bit_sample",), "rad", "bend toolface from the high side (unwrapped)")]

    def force(self, qf, vf, af) -> np.ndarray:
        """Force of the hole and the rock on the bit (N), hole frame at the bit [t, h, r]."""
        m, e = self.m, self.e
        s = m.element_end_forces(qf, geometric=True, elements=np.array([e]))[0]
        d = self.dofs
        spin = 0.5 * (vf[6 * e + 3] + vf[6 * e + 9])
        f = self.T.T @ s + self.M @ af[d] + self.C @ vf[d] + spin * (self.G @ vf[d])
        out = f[6:9].copy()                       # the bit node's u, v, w rows
        out[0] -= m.loads_full[6 * (m.n_nodes - 1)]
        if self.gauge.size:
            fc = m.contact_force(qf, vf)[0].reshape(-1, 6)
            out += fc[self.gauge, :3].sum(axis=0)
        # the residual row is the support's force on the bit minus the applied load; the hole
        # and rock push the bit with the reaction (+ load), the bit the formation the other way
        return out

    def sample(self, s):
        f = self.force(s.qf, s.vf, s.af)
        b = self.bend
        r = self._row
        r[0], r[1], r[2], r[3] = s.t, -f[1], -f[2], f[0]
        r[4] = b.toolface + s.qf[6 * (b.element + 1) + 3]
        return r

    def start(self, s, writer):
        writer.append(self.name, "bit_sample", self.sample(s))

    def step(self, s, writer):
        if s.k % self.every == 0:
            writer.append(self.name, "bit_sample", self.sample(s))


def revolutions(toolface: np.ndarray, t0_frac: float = 0.0):
    """Indices of the samples in the last whole housing revolutions (toolface unwrapped, rad),
    leaving out the first ``t0_frac`` of the run (start-up); empty when less than one revolution."""
    tf = np.asarray(toolface, float)
    i0 = int(t0_frac * tf.size)
    tf = tf[i0:]
    if tf.size < 2:
        return np.zeros(0, int)
    turns = np.floor((tf - tf[0]) / (2 * np.pi) * np.sign(tf[-1] - tf[0] or 1.0))
    n = int(turns.max())
    if n < 1:
        return np.zeros(0, int)
    return i0 + np.nonzero(turns < n)[0]


def summarize_run(path, t0_frac: float = 0.2):
    """(SideForces of the samples over whole revolutions, SteeringSummary, revolutions) of a results file."""
    import xarray as xr
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        if "bit_build_force" not in ds:
            raise CaseError("results", str(path), "a run with the steering observer (drillstring steer --transient)")
        tf = ds["bend_toolface"].values
        b, w, a = ds["bit_build_force"].values, ds["bit_walk_force"].values, ds["bit_axial_force"].values
    idx = revolutions(tf, t0_frac)
    if idx.size == 0:
        raise CaseError("simulation.duration", f"{(tf[-1] - tf[0]) / (2 * math.pi):.2f} revolutions",
                        "a run of at least one whole revolution of the housing after the start-up")
    f = SideForces(np.mod(tf[idx], 2 * np.pi), b[idx], w[idx], a[idx])
    n_rev = int(round((tf[idx[-1]] - tf[idx[0]]) / (2 * np.pi)))
    return f, summarize(f), n_rev


class BitFootageObserver(Observer):
    """Samples the drilling footage every ``every`` steps: ``footage_time`` (s), ``bit_advance`` (m,
    the bit node's axial displacement from its start, + down-hole), ``bit_angle`` (rad, the bit's
    own angle: string + rotor with a motor, as the bit law sees it), ``depth_of_cut`` (m per
    revolution, the RGD law's N·(u − u(t*)); NaN for a law without one) and ``bit_wob`` (N)."""

    name = "footage"

    def __init__(self, prep, every: int = 1):
        self.bit, self.every = prep.bit, max(1, int(every))
        if self.bit is None:
            raise CaseError("simulation.bit.law", "none", "a drilling run with a bit law for the footage")
        nn = prep.model.n_nodes
        self.iu, self.ith = 6 * (nn - 1), 6 * (nn - 1) + 3
        self.u0 = None
        self._row = np.zeros(5)

    def dimensions(self):
        return {"footage_sample": None}

    def variables(self):
        return [Variable("footage_time", ("footage_sample",), "s", "time of the footage sample"),
                Variable("bit_advance", ("footage_sample",), "m", "axial advance of the bit from its start"),
                Variable("bit_angle", ("footage_sample",), "rad", "angle of the bit (string + rotor)"),
                Variable("depth_of_cut", ("footage_sample",), "m", "depth of cut per revolution (RGD law)"),
                Variable("bit_wob", ("footage_sample",), "N", "weight on bit of the bit law")]

    def sample(self, s):
        if self.u0 is None:
            self.u0 = float(s.qf[self.iu])
        bit, r = self.bit, self._row
        _, (mw, _) = bit.force_entries(s.t, s.qf, s.vf)      # W and, for RGD, the depth of cut now
        angle = bit.bit_angle(s.t, s.qf) if hasattr(bit, "bit_angle") else float(s.qf[self.ith])
        r[0], r[1], r[2] = s.t, s.qf[self.iu] - self.u0, angle
        r[3] = bit.last_depth if hasattr(bit, "last_depth") else np.nan
        r[4] = -mw
        return r

    def start(self, s, writer):
        writer.append(self.name, "footage_sample", self.sample(s))

    def step(self, s, writer):
        if s.k % self.every == 0:
            writer.append(self.name, "footage_sample", self.sample(s))

    def state_dict(self):
        return {"u0": self.u0}

    def load_state(self, d):
        self.u0 = d.get("u0")


def dominant_period(t, y, f_min: float = 0.5):
    """Period (s) of the strongest spectral line of ``y`` (uniform samples at times ``t``), above
    ``f_min`` Hz (the start-up drift and the mean left out): a Hann-windowed FFT with the peak
    refined by a parabola through its log-amplitude neighbours; NaN with too few samples."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    if t.size < 16:
        return math.nan
    dt = float(np.median(np.diff(t)))
    y = y - np.polyval(np.polyfit(t, y, 1), t)           # a trend (the ROP) is no line
    a = np.abs(np.fft.rfft(y * np.hanning(y.size)))
    f = np.fft.rfftfreq(y.size, dt)
    ok = np.nonzero(f >= f_min)[0]
    if ok.size < 3:
        return math.nan
    k = ok[int(np.argmax(a[ok]))]
    if 0 < k < a.size - 1 and min(a[k - 1], a[k], a[k + 1]) > 0:
        la, lb, lc = np.log(a[k - 1:k + 2])
        den = la - 2 * lb + lc
        k = k + (0.5 * (la - lc) / den if den != 0 else 0.0)
    return 1.0 / (k / (dt * y.size))


def footage_of_run(path, t0: float = 0.0):
    """Footage of a results file with :class:`BitFootageObserver` after ``t0`` s: dict of the
    samples (time, advance, angle, depth, wob) and ROP (m/s, mean slope), the dominant periods of
    the WOB and of the bit's axial velocity (s), the bit's mean speed (rad/s) and the advance per
    WOB period (m)."""
    import xarray as xr
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        if "bit_advance" not in ds:
            raise CaseError("results", str(path), "a run with the footage observer")
        t, x, ang = ds["footage_time"].values, ds["bit_advance"].values, ds["bit_angle"].values
        d, w = ds["depth_of_cut"].values, ds["bit_wob"].values
    keep = t >= t0
    t, x, ang, d, w = t[keep], x[keep], ang[keep], d[keep], w[keep]
    if t.size < 16:
        raise CaseError("simulation.duration", f"{t.size} samples after {t0:g} s", "a longer run for the footage")
    rop = float(np.polyfit(t, x, 1)[0])
    v = np.gradient(x, t)
    p_w, p_v = dominant_period(t, w), dominant_period(t, v)
    return {"time": t, "advance": x, "angle": ang, "depth": d, "wob": w, "rop": rop,
            "period_wob": p_w, "period_velocity": p_v, "bit_speed": float(np.polyfit(t, ang, 1)[0]),
            "step": rop * p_w}
