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

__all__ = ["BitSideForceObserver", "revolutions", "summarize_run"]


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
