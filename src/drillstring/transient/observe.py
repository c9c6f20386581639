"""Observers of a transient run: the protocol, the state they see, and the standard monitors.

An observer declares the variables it owns (:class:`~.output.Variable`: name, dimensions,
units), sees every accepted state, and writes its own output through the results writer;
the run loop (:func:`~.run.run_transient`) knows none of them. It talks to one
:class:`Observers` set, which fetches the wall contact of the state once and hands every
observer the same :class:`StepState`::

    class Peak(Observer):
        name = "peak"
        def variables(self):
            return [Variable("peak_contact_force", ("node",), "N", "largest wall contact force")]
        def __init__(self, prep):
            self.peak = np.zeros(prep.mesh.n_nodes)
        def step(self, s, writer):
            np.maximum(self.peak, s.contact_force, out=self.peak)
        def write(self, writer):
            writer.put("peak_contact_force", self.peak)
        def state_dict(self):
            return {"peak": self.peak}
        def load_state(self, d):
            self.peak[:] = d["peak"]

    run_transient(case, "run.nc", observers=[Peak(prep)], prepared=prep)

The standard set (:func:`default_observers`): :class:`Monitors` (the ``time`` group: the
scalar series and the monitor-node quantities, one compiled call per sample),
:class:`Snapshots` (the whole string at ``output.snapshot_interval``) and :class:`Profiles`
(means, maxima and contact onsets along MD from ``output.profile_start``) and
:class:`CollisionObserver` (collision events with a hysteresis, seed 002).

Every observer that runs each step does its work in compiled loops over arrays it holds;
the per-step Python cost is one method call and a few attribute reads. A batch of steps
(:meth:`Observer.observe_batch`) is one compiled call per observer: the standard ones read
the batch's buffers directly (the contact kernel's forces, not a scattered C), and the
run's results are those of one step at a time, bit for bit.
"""
from __future__ import annotations

import json
import logging

import numpy as np
from numba import njit

from ..post import collisions as col
from .output import Variable

log = logging.getLogger(__name__)
G_ACC = 9.80665


# ---- the state an observer sees --------------------------------------------------------------
class _LazyWallForces:
    """The wall forces C of a state or batch, built on first read when ``_C`` is a callable."""

    __slots__ = ()

    @property
    def C(self) -> np.ndarray:
        if callable(self._C):
            self._C = self._C()
        return self._C


class StepState(_LazyWallForces):
    """One accepted state of the run (arrays are the run's buffers: read them, copy what you keep).

    k: step number (0: the initial state); t: time (s); qf, vf, af: full displacement,
    velocity, acceleration vectors (6 per node: u, v, w, θx, θy, θz; m, rad and their rates);
    C (3, nn): wall normal force (N), friction force magnitude (N) and friction torque
    resisting the spin (N·m) at every node (0 off the wall), also as ``contact_force``,
    ``friction_force``, ``friction_torque``; n_iter, n_substeps: Newton iterations and
    substeps of the step; terms: (top-drive torque N·m, WOB N, TOB N·m) of the step when it
    comes from a batch (None: read them from the run's terms, which are at this step); fc
    (nc, 4), fn (nc,): what C is made of, the contact kernel's forces at
    :func:`contact_slots`' nodes (:func:`_contact_values`). C is built on first use (``C``
    may be given as a callable returning it; the standard observers read fc and fn).
    """

    __slots__ = ("k", "t", "qf", "vf", "af", "_C", "n_iter", "n_substeps", "terms", "fc", "fn")

    def __init__(self, k, t, qf, vf, af, C, n_iter=0, n_substeps=1, terms=None, fc=None, fn=None):
        self.k, self.t, self.qf, self.vf, self.af, self._C = k, t, qf, vf, af, C
        self.n_iter, self.n_substeps, self.terms, self.fc, self.fn = n_iter, n_substeps, terms, fc, fn


    @property
    def contact_force(self):
        return self.C[0]

    @property
    def friction_force(self):
        return self.C[1]

    @property
    def friction_torque(self):
        return self.C[2]


class BatchState(_LazyWallForces):
    """A batch of consecutive accepted steps, leading axis the step (arrays are the run's
    buffers: read them, copy what you keep).

    k (B,): step numbers; t (B,): times (s); qf, vf, af (B, 6 nn): full displacement, velocity
    and acceleration vectors; C (B, 3, nn): wall normal force, friction force (N) and friction
    torque (N·m) at every node; n_iter, n_substeps (B,); terms (B, 3): top-drive torque (N·m),
    WOB (N), TOB (N·m) of each step (0 without a top drive / bit law); fc (B, nc, 4), fn (B,
    nc): what C is made of, the contact kernel's forces at :func:`contact_slots`' nodes
    (:func:`_contact_values`; the standard observers read these, not the whole C).

    C is built on first use (``C`` may be given as a callable returning it): an observer that
    reads only some nodes' forces need not pay for the whole (B, 3, nn) array.
    """

    __slots__ = ("k", "t", "qf", "vf", "af", "_C", "n_iter", "n_substeps", "terms", "fc", "fn")

    def __init__(self, k, t, qf, vf, af, C, n_iter, n_substeps, terms, fc, fn):
        self.k, self.t, self.qf, self.vf, self.af, self._C = k, t, qf, vf, af, C
        self.n_iter, self.n_substeps, self.terms, self.fc, self.fn = n_iter, n_substeps, terms, fc, fn


    def __len__(self):
        return len(self.t)

    def state(self, i: int) -> StepState:
        """Step i of the batch as a :class:`StepState` (views into the batch; its C, a view of the
        batch's, built on first use)."""
        return StepState(int(self.k[i]), float(self.t[i]), self.qf[i], self.vf[i], self.af[i], lambda: self.C[i],
                         int(self.n_iter[i]), int(self.n_substeps[i]), self.terms[i], self.fc[i], self.fn[i])


class Observer:
    """Base class of the observer protocol (every method has a do-nothing default).

    ``name``: the owner of its variables in the file (unique in a run). The writer calls:
    :meth:`dimensions` and :meth:`variables` (and :meth:`coordinates`, :meth:`attributes`)
    once, to create the file; :meth:`start` at the initial state of a fresh run; :meth:`step`
    after every accepted step, or :meth:`observe_batch` after a batch of them (a loop that
    runs many steps per call: the same result as :meth:`step` on each, in order);
    :meth:`write` at every checkpoint and at the end (the accumulated outputs, e.g. profiles
    along MD); :meth:`state_dict` / :meth:`load_state` carry what it accumulated through a
    checkpoint, so a resumed run repeats the uninterrupted one.
    """

    name = "observer"

    def dimensions(self) -> dict:
        """Dimensions it needs: name -> size (None: unlimited, grows with the samples)."""
        return {}

    def variables(self) -> list[Variable]:
        return []

    def coordinates(self) -> list[tuple[Variable, np.ndarray]]:
        """Variables written once when the file is created (e.g. MD of the monitor nodes)."""
        return []

    def attributes(self) -> dict:
        return {}

    def start(self, s: StepState, writer) -> None:
        pass

    def step(self, s: StepState, writer) -> None:
        pass

    def observe_batch(self, b: BatchState, writer) -> None:
        """A batch of accepted steps (:class:`BatchState`). By default :meth:`step` on each in
        turn; the standard observers reduce a batch in one compiled call."""
        for i in range(len(b)):
            self.step(b.state(i), writer)

    def write(self, writer) -> None:
        pass

    def state_dict(self) -> dict:
        return {}

    def load_state(self, d: dict) -> None:
        pass


# ---- compiled helpers --------------------------------------------------------------------------
def contact_slots(model) -> tuple[np.ndarray, np.ndarray]:
    """The contact kernel's nodes (``FEModel.contact_nodes``: unique, increasing) and the contact
    radius (m) at each (0 where none): the slots of its forces fc (nc, 4), F_n (nc,)."""
    idx = np.ascontiguousarray(model.contact_nodes, np.int64)
    radius = np.zeros(idx.size)
    if model.contact is not None:
        radius = np.ascontiguousarray((np.asarray(model.contact.radius, float) * np.ones(model.n_nodes))[idx])
    return idx, radius


@njit(cache=True)
def _contact_values(fn, fc0, fc3, radius):
    """F_n, |friction force| (axial and tangential parts, N) and friction torque (N·m) of a
    contact node from the kernel's F_n and its fc[0] (axial force), fc[3] (torque) and the
    contact radius (0: none): (0, 0, 0) off the wall (F_n ≤ 0), where the kernel's forces are
    zero. The one definition of the values in C (scalars only: a call per node passes no
    arrays, whose reference counts would cost more than the work)."""
    if fn > 0.0:
        return fn, np.hypot(fc0, fc3 / radius if radius > 0.0 else 0.0), -fc3
    return 0.0, 0.0, 0.0


@njit(cache=True)
def _scatter_contact(fc, fn, idx, radius, C):
    """C (3, nn): :func:`_contact_values` at the contact nodes idx, zero elsewhere. radius (nc,):
    contact radius, 0 where none."""
    C[:, :] = 0.0
    for k in range(idx.size):
        if fn[k] > 0.0:             # off the wall the kernel's forces are zero
            i = idx[k]
            C[0, i], C[1, i], C[2, i] = _contact_values(fn[k], fc[k, 0], fc[k, 3], radius[k])


@njit(cache=True)
def _scatter_contact_batch(fc, fn, idx, radius, C):
    """:func:`_scatter_contact` for a batch: fc (B, nc, 4), fn (B, nc) -> C (B, 3, nn)."""
    for b in range(fn.shape[0]):
        _scatter_contact(fc[b], fn[b], idx, radius, C[b])


# rows of the profile accumulator (Profiles.acc)
ACC_ROWS = ("sum_fn", "max_fn", "sum_ff", "max_ff", "sum_tf", "max_tf", "impacts", "in_contact")


@njit(cache=True)
def _accumulate(fc, fn, idx, radius, acc):
    """Add one step's wall forces to the profiles acc (ACC_ROWS, nn) in place, from the contact
    kernel's fc (nc, 4), F_n (nc,) at the nodes idx (unique; C = 0 at the others, which it
    therefore skips) through :func:`_contact_values`; a contact onset counts as an impact."""
    for k in range(idx.size):
        i = idx[k]
        if not fn[k] > 0.0 and acc[7, i] == 0.0:
            continue                # off the wall (C = 0) and was: adding zeros changes nothing
        fnk, ff, tf = _contact_values(fn[k], fc[k, 0], fc[k, 3], radius[k])
        tf = abs(tf)
        on = fnk > 0.0
        if on and acc[7, i] == 0.0:
            acc[6, i] += 1.0
        acc[7, i] = 1.0 if on else 0.0
        acc[0, i] += fnk
        acc[2, i] += ff
        acc[4, i] += tf
        acc[1, i] = max(acc[1, i], fnk)
        acc[3, i] = max(acc[3, i], ff)
        acc[5, i] = max(acc[5, i], tf)


@njit(cache=True)
def _accumulate_batch(t, fc, fn, idx, radius, acc, start_time):
    """:func:`_accumulate` over a batch (fc (B, nc, 4), fn (B, nc)) for the steps from
    ``start_time`` on; returns how many it added."""
    n = 0
    for b in range(t.size):
        if t[b] < start_time - 1e-12:
            continue
        _accumulate(fc[b], fn[b], idx, radius, acc)
        n += 1
    return n


@njit(cache=True)
def _end_forces(qf, dofs, T, K0, off, feq, P, Tq, Mb):
    """Tension, torque (+ drive torque carried down-hole) and bending moment of a few elements:
    rows 6, 9, 10, 11 of K₀ (T q_e + offset) − f_eq (see FEModel.end_force_operator).

    Each sum is taken term by term in the order j = 0..11 (the same rounding as the row-by-row
    dot products); the loops run j outside so the twelve (four) sums advance together instead
    of one serial chain after the other."""
    d = np.empty(12)
    for k in range(dofs.shape[0]):
        Tk, Kk = T[k], K0[k]
        for i in range(12):
            d[i] = off[k, i]
        for j in range(12):
            qj = qf[dofs[k, j]]
            for i in range(12):
                d[i] += Tk[i, j] * qj
        r0, r1, r2, r3 = -feq[k, 6], -feq[k, 9], -feq[k, 10], -feq[k, 11]
        for j in range(12):
            dj = d[j]
            r0 += Kk[6, j] * dj
            r1 += Kk[9, j] * dj
            r2 += Kk[10, j] * dj
            r3 += Kk[11, j] * dj
        P[k] = r0
        Tq[k] = -r1
        Mb[k] = np.hypot(r2, r3)


# ---- the monitors: scalar series and monitor-node quantities along ``time`` ---------------------
# name: (units, long name)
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
#: UDUNITS (CF) spelling of one standard gravity g0: the accelerations are written in g0
G0_UNITS = "9.80665 m s-2"
MONITOR = {
    "u": ("m", "axial displacement (+ down-hole)"),
    "v": ("m", "lateral displacement towards the high side, relative to the hole axis"),
    "w": ("m", "lateral displacement towards the right side, relative to the hole axis"),
    "radial": ("m", "radial displacement from the hole axis"),
    "whirl_angle": ("rad", "whirl angle, from the high side towards the right side"),
    "whirl_speed": ("rad/s", "whirl speed (+ in the sense of the spin: forward whirl)"),
    "whirl_direction": ("1", "+1 forward whirl, -1 backward whirl, 0 none (|whirl speed| < 0.1 rad/s)"),
    "spin": ("rad/s", "spin speed"),
    "acc_lateral_g": (G0_UNITS, "radial (lateral) acceleration, in standard gravities"),
    "acc_tangential_g": (G0_UNITS, "tangential (circumferential) acceleration, in standard gravities"),
    "acc_axial_g": (G0_UNITS, "axial acceleration, in standard gravities"),
    "contact_force": ("N", "wall contact (normal) force"),
    "friction_force": ("N", "wall friction force (magnitude)"),
    "friction_torque": ("N m", "wall friction torque resisting the spin"),
    "axial_force": ("N", "axial force of the element above the node (tension +)"),
    "torque": ("N m", "torque of the element above the node (+ drive torque carried down-hole)"),
    "stress_eq": ("Pa", "von Mises equivalent stress at the outer fibre of the element above"),
}
# a sample row: time, the SERIES scalars, then each MONITOR quantity over the monitor nodes
TIME_VARS = ("time",) + tuple(SERIES)
MONITOR_ROWS = tuple(MONITOR)


@njit(cache=True)
def _monitor_rows(out, qf, vf, af, mon, cm, PTM, ms, A, c, I, J):
    """The monitor quantities into out (rows in MONITOR_ROWS order, one column per monitor
    node) in one pass; PTM[:, ms[i]]: tension, torque and bending moment of monitor i's element;
    cm (3, nm): wall force, friction force and friction torque at the monitor nodes (C[:, mon]).

    Whirl from the lateral displacement (v, w); its direction relative to the spin's sense
    (+1 forward, −1 backward, 0 below 0.1 rad/s); radial and tangential accelerations in the
    whirl frame; von Mises stress at the outer fibre from tension, bending and torque.
    """
    P, T, Mb = PTM[0], PTM[1], PTM[2]
    for i in range(mon.size):
        e = ms[i]
        n = mon[i]
        b = 6 * n
        v, w = qf[b + 1], qf[b + 2]
        r = np.hypot(v, w)
        ang = np.arctan2(w, v)
        wspeed = (v * vf[b + 2] - w * vf[b + 1]) / (r * r + 1e-12)
        spin = vf[b + 3]
        wsig = -wspeed if spin < 0.0 else wspeed
        co, si = np.cos(ang), np.sin(ang)
        sig = abs(P[e]) / A[i] + Mb[e] * c[i] / I[i]
        tau = abs(T[e]) * c[i] / J[i]
        out[0, i] = qf[b]
        out[1, i] = v
        out[2, i] = w
        out[3, i] = r
        out[4, i] = ang
        out[5, i] = wspeed
        out[6, i] = 0.0 if abs(wsig) < 0.1 else np.sign(wsig)
        out[7, i] = spin
        out[8, i] = (co * af[b + 1] + si * af[b + 2]) / G_ACC
        out[9, i] = (-si * af[b + 1] + co * af[b + 2]) / G_ACC
        out[10, i] = af[b] / G_ACC
        out[11, i] = cm[0, i]
        out[12, i] = cm[1, i]
        out[13, i] = cm[2, i]
        out[14, i] = P[e]
        out[15, i] = T[e]
        out[16, i] = np.sqrt(sig * sig + 3.0 * tau * tau)
    return out


@njit(cache=True)
def _fill_row(row, qf, vf, af, mon, fc, fn, pos, radius, cm, sel, props, axial_top, extra, dofs, TK, OF, PTM):
    """A sample row in place: time, the series of :data:`SERIES` (their order), then the
    monitor block (rows of :func:`_monitor_rows`, flattened row by row).

    fc (nc, 4), fn (nc,): the contact kernel's forces, pos (nm,): each monitor node's contact
    slot (−1: none), radius (nc,): C[:, mon] into the scratch cm (3, nm) by
    :func:`_contact_at_nodes`; sel: the sampled elements' rows for the top
    element, then each monitor's; props (4, nm):
    area, outer radius, I, J of the monitors' elements; extra: (t, top-drive torque, WOB, TOB,
    Newton iterations, substeps); dofs, TK = (T, K₀), OF = (offset, f_eq): the sampled
    elements' end-force operator (:func:`_end_forces`), or no rows when PTM (3, k) already holds
    their tension, torque and bending moment.
    """
    _contact_at_nodes(fc, fn, pos, radius, cm)
    if dofs.shape[0] > 0:
        _end_forces(qf, dofs, TK[0], TK[1], OF[0], OF[1], PTM[0], PTM[1], PTM[2])
    nn = qf.shape[0] // 6
    bitu = 6 * (nn - 1)
    h = 0.0
    for j in range(12):
        h += axial_top[j] * qf[j]
    row[0] = extra[0]             # time
    row[1] = h                    # hook_load
    row[2] = PTM[1, sel[0]]       # surface_torque
    row[3] = extra[1]             # top_drive_torque
    row[4] = extra[2]             # wob
    row[5] = extra[3]             # tob
    row[6] = vf[bitu + 3]         # bit_spin
    row[7] = vf[3]                # top_spin
    row[8] = vf[bitu]             # bit_axial_velocity
    row[9] = qf[0]                # hook_position
    row[10] = extra[4]            # newton_iterations
    row[11] = extra[5]            # substeps
    # the monitor block in place: row[12:] viewed as (MONITOR_ROWS, monitors), row by row
    _monitor_rows(row[12:].reshape((len(MONITOR_ROWS), mon.size)), qf, vf, af, mon, cm, PTM, sel[1:], props[0],
                  props[1], props[2], props[3])


@njit(cache=True)
def _contact_at_nodes(fc, fn, pos, radius, cm):
    """cm (3, m): C[:, nodes] of one step from the contact kernel's fc (nc, 4), F_n (nc,); pos
    (m,): each node's contact slot (−1: none, C = 0)."""
    for i in range(pos.size):
        p = pos[i]
        if p >= 0:
            cm[0, i], cm[1, i], cm[2, i] = _contact_values(fn[p], fc[p, 0], fc[p, 3], radius[p])
        else:
            cm[0, i] = cm[1, i] = cm[2, i] = 0.0


@njit(cache=True)
def _touch(k, every, qf, vf, af, fc, fn, cq, cv, ca, pos):
    """Sum of every value :func:`_fill_rows` will read of the sampled steps (qf[:, cq], vf[:, cv],
    af[:, ca], the contact forces at the slots pos): loads that depend on nothing, so the
    processor has many of their cache misses in flight at once. The batch was written step by
    step long before and is mostly out of cache; the rows' arithmetic, waiting on one miss after
    the other, took twice as long (1.9 → 4.3 µs per step in the run)."""
    s = 0.0
    for b in range(k.size):
        if k[b] % every != 0:
            continue
        for c in cq:
            s += qf[b, c]
        for c in cv:
            s += vf[b, c]
        for c in ca:
            s += af[b, c]
        for p in pos:
            if p >= 0:
                s += fn[b, p] + fc[b, p, 0] + fc[b, p, 3]
    return s


@njit(cache=True)
def _fill_rows(rows, k, every, t, qf, vf, af, mon, fc, fn, pos, radius, sel, props, axial_top, terms, n_iter, n_sub,
               dofs, TK, OF, PTM, touch):
    """:func:`_fill_row` for the steps of a batch whose number k is a multiple of ``every``:
    rows (≥ their count, width) filled from the top; returns their count and the sum of
    :func:`_touch` (returned so that its loads are kept). fc (B, nc, 4), fn (B, nc): the
    contact kernel's forces, pos (nm,): each monitor node's contact slot (−1: none; C = 0
    there), radius (nc,) (:func:`_contact_values`); terms (B, 3): top-drive torque, WOB, TOB;
    n_iter, n_sub (B,); touch: the columns of qf, vf, af the rows read (:func:`_touch`)."""
    sink = _touch(k, every, qf, vf, af, fc, fn, touch[0], touch[1], touch[2], pos)
    extra = np.empty(6)
    cm = np.zeros((3, mon.size))
    j = 0
    for b in range(t.size):
        if k[b] % every != 0:
            continue
        extra[0] = t[b]
        extra[1] = terms[b, 0]
        extra[2] = terms[b, 1]
        extra[3] = terms[b, 2]
        extra[4] = n_iter[b]
        extra[5] = n_sub[b]
        _fill_row(rows[j], qf[b], vf[b], af[b], mon, fc[b], fn[b], pos, radius, cm, sel, props, axial_top, extra,
                  dofs, TK, OF, PTM)
        j += 1
    return j, sink


def _line_columns(cols) -> np.ndarray:
    """Of the columns cols (float64), one at least every 4 (32 bytes): one load in every cache
    line (64 bytes, whatever the row's alignment) that holds one of them."""
    keep = []
    for c in np.unique(np.asarray(cols, np.int64)):
        if not keep or c >= keep[-1] + 4:
            keep.append(c)
    return np.array(keep, np.int64)


def element_forces(model, qf, elems=None):
    """Tension, torque and bending moment (N, N·m) of the elements (all by default).

    Torque positive when the upper end leads (the string carries drive torque down-hole):
    the element's end force at its lower node is −T about the chord axis.
    """
    s = model.element_end_forces(qf, elements=elems)
    return s[:, 6], -s[:, 9], np.hypot(s[:, 10], s[:, 11])


class Monitors(Observer):
    """The ``time`` group: the run's scalar series (:data:`SERIES`) and the monitor-node
    quantities (:data:`MONITOR`), sampled every ``output.monitor_interval`` (every step by
    default) by one compiled call on the monitored elements only."""

    name = "monitors"

    def __init__(self, prep):
        m = self.m = prep.model
        self.prep = prep
        self.mon = prep.monitors
        self.labels = list(prep.labels)
        self.node_md = prep.mesh.node_md
        self.every = max(1, int(round(prep.spec.output.monitor_interval / prep.spec.dt)))
        nn = m.n_nodes
        # element above each monitor node (element 0 for the top node)
        e = np.maximum(self.mon - 1, 0)
        el = prep.mesh.elem
        # elements a sample needs: the monitors' and the top one (surface torque), once each
        self.sample_elems, inv = np.unique(np.concatenate([[0], e]), return_inverse=True)
        self.sample_top, self.sample_mon = int(inv[0]), inv[1:]
        self.sel = np.ascontiguousarray(np.concatenate([[inv[0]], inv[1:]]), np.int64)
        # compiled end forces of the sampled elements (None with a bent housing among them)
        ef = m.end_force_operator(self.sample_elems)
        if ef is not None:
            dofs, T, K0, off, feq = ef
            self._ef = (np.ascontiguousarray(dofs, np.int64), np.ascontiguousarray(np.stack([T, K0])),
                        np.ascontiguousarray(np.stack([off, feq])))
        else:
            self._ef = None
        self._none = (np.zeros((0, 12), np.int64), np.zeros((2, 0, 12, 12)), np.zeros((2, 0, 12)))
        self._PTM = np.zeros((3, self.sample_elems.size))
        self._axial_top = np.ascontiguousarray(m.axial_row[0], float)
        self._row = np.empty(len(TIME_VARS) + len(MONITOR_ROWS) * self.mon.size)
        self._extra = np.zeros(6)
        self._rows = None         # rows of a batch (observe_batch)
        # each monitor node's slot among the contact kernel's nodes (-1: none), C[:, mon] of a step
        idx, self._radius = contact_slots(m)
        slot = {int(n): k for k, n in enumerate(idx)}
        self._pos = np.array([slot.get(int(n), -1) for n in self.mon], np.int64)
        self._cm = np.zeros((3, self.mon.size))
        # the columns of qf, vf, af a row reads (_fill_row, _monitor_rows): touched first (_touch)
        n6 = 6 * self.mon.astype(np.int64)
        bitu = 6 * (nn - 1)
        cq = np.concatenate([np.ravel(self._ef[0]) if self._ef is not None else np.arange(12), np.arange(12),
                             (n6[:, None] + np.arange(3)).ravel()])
        cv = np.concatenate([(n6[:, None] + np.arange(1, 4)).ravel(), [3, bitu, bitu + 3]])
        ca = (n6[:, None] + np.arange(3)).ravel()
        self._touch = tuple(_line_columns(c) for c in (cq, cv, ca))
        self.props = np.ascontiguousarray(np.stack([el.area[e], el.od[e] / 2, el.inertia[e], el.polar[e]]), float)
        self.nn = nn

    def dimensions(self):
        return {"time": None, "monitor": int(self.mon.size), "node": int(self.nn)}

    def variables(self):
        out = [Variable("time", ("time",), "s", "simulated time")]
        out += [Variable(k, ("time",), u, ln) for k, (u, ln) in SERIES.items()]
        out += [Variable(k, ("time", "monitor"), u, ln) for k, (u, ln) in MONITOR.items()]
        return out

    def coordinates(self):
        return [(Variable("node_md", ("node",), "m", "measured depth of the node"), self.node_md),
                (Variable("monitor_node", ("monitor",), "1", "node number (0 = top)"), self.mon.astype(np.int64)),
                (Variable("monitor_md", ("monitor",), "m", "measured depth of the monitor node"),
                 self.node_md[self.mon])]

    def attributes(self):
        return {"monitor_labels": json.dumps(self.labels)}

    def _terms(self, s: StepState, x: np.ndarray) -> np.ndarray:
        """x (3,) := (top-drive torque, WOB, TOB) of the step: the batch's, or the run's terms
        (which are at this step)."""
        prep = self.prep
        if s.terms is not None:
            x[0], x[1], x[2] = s.terms
        else:
            x[0] = prep.top_drive.last if prep.top_drive is not None else 0.0
            x[1], x[2] = prep.bit.last if prep.bit is not None else (0.0, 0.0)
        return x

    def row(self, s: StepState) -> np.ndarray:
        """One row of the ``time`` group (:data:`TIME_VARS`, then the :data:`MONITOR` blocks)."""
        x = self._extra
        x[0] = s.t
        self._terms(s, x[1:4])
        x[4], x[5] = s.n_iter, s.n_substeps
        ef = self._ef
        if ef is None:      # a bent housing among the sampled elements: the general path
            self._PTM[:] = element_forces(self.m, s.qf, self.sample_elems)
            ef = self._none
        _fill_row(self._row, s.qf, s.vf, s.af, self.mon, s.fc, s.fn, self._pos, self._radius, self._cm, self.sel,
                  self.props, self._axial_top, x, *ef, self._PTM)
        return self._row

    def start(self, s, writer):
        if self._ef is None:
            writer.append(self.name, "time", self.row(s))
            return
        # the initial row through the batches' compiled call (a batch of one; row(s) would be
        # another compiled function to load, a few ms, in every run that then goes in batches)
        one = BatchState(np.zeros(1, np.int64), np.array([s.t], float), s.qf[None], s.vf[None], s.af[None], None,
                         np.array([s.n_iter], float), np.array([s.n_substeps], float), self._terms(s, np.empty(3))[None],
                         s.fc[None], s.fn[None])
        self.observe_batch(one, writer, every=1)

    def step(self, s, writer):
        if s.k % self.every == 0:
            writer.append(self.name, "time", self.row(s))

    def observe_batch(self, b, writer, every=None):
        if self._ef is None:      # a bent housing among the sampled elements: the general path per step
            return super().observe_batch(b, writer)
        n = len(b)
        if self._rows is None or self._rows.shape[0] < n:
            self._rows = np.empty((n, self._row.size))
        m, _ = _fill_rows(self._rows, b.k, self.every if every is None else every, b.t, b.qf, b.vf, b.af, self.mon, b.fc, b.fn, self._pos,
                          self._radius, self.sel, self.props, self._axial_top, b.terms, b.n_iter, b.n_substeps,
                          *self._ef, self._PTM, self._touch)
        if m:
            writer.append_rows(self.name, "time", self._rows[:m])


SNAPSHOT = {
    "snap_u": ("m", "axial displacement"),
    "snap_v": ("m", "lateral displacement, high side"),
    "snap_w": ("m", "lateral displacement, right side"),
    "snap_spin": ("rad/s", "spin speed"),
    "snap_contact_force": ("N", "wall contact force"),
    "snap_axial_force": ("N", "axial force (element above, tension +)"),
    "snap_torque": ("N m", "torque (element above)"),
}


@njit(cache=True)
def _snapshot_row(row, t, qf, vf, fn, idx, dofs, T, K0, off, feq, PTM, above):
    """A snapshot row in place: time, then u, v, w, spin, wall force, axial force and torque of
    every node (:data:`SNAPSHOT` order; the forces of the element above each node, by the
    compiled end-force operator of :func:`_end_forces`). The wall force C[0] from the contact
    kernel's F_n (nc,) at the nodes idx: F_n where > 0, else 0 (:func:`_contact_values`)."""
    _end_forces(qf, dofs, T, K0, off, feq, PTM[0], PTM[1], PTM[2])
    nn = above.size
    row[0] = t
    for i in range(nn):
        b = 6 * i
        row[1 + i] = qf[b]
        row[1 + nn + i] = qf[b + 1]
        row[1 + 2 * nn + i] = qf[b + 2]
        row[1 + 3 * nn + i] = vf[b + 3]
        row[1 + 4 * nn + i] = 0.0
        row[1 + 5 * nn + i] = PTM[0, above[i]]
        row[1 + 6 * nn + i] = PTM[1, above[i]]
    for k in range(idx.size):
        if fn[k] > 0.0:
            row[1 + 4 * nn + idx[k]] = fn[k]


class Snapshots(Observer):
    """The whole string every ``output.snapshot_interval`` (``snapshot`` group), one compiled
    call per snapshot (the general path with a bent housing in the string)."""

    name = "snapshots"

    def __init__(self, prep):
        self.m = prep.model
        self.nn = prep.model.n_nodes
        self.every = max(1, int(round(prep.spec.output.snapshot_interval / prep.spec.dt)))
        self.elem_above = np.maximum(np.arange(self.nn) - 1, 0)
        elems = np.arange(self.m.n_elements)
        ef = self.m.end_force_operator(elems)
        self._ef = None if ef is None else tuple(np.ascontiguousarray(x) for x in ef)
        self._PTM = np.zeros((3, elems.size))
        self._row = np.empty(1 + len(SNAPSHOT) * self.nn)
        self._above = np.ascontiguousarray(self.elem_above, np.int64)
        self._idx = contact_slots(self.m)[0]

    def dimensions(self):
        return {"snapshot": None, "node": int(self.nn)}

    def variables(self):
        return [Variable("snapshot_time", ("snapshot",), "s", "time of the whole-string snapshot")] + [
            Variable(k, ("snapshot", "node"), u, ln) for k, (u, ln) in SNAPSHOT.items()]

    def sample(self, s: StepState):
        """One snapshot: a flat row (:data:`SNAPSHOT` after the time), or a dict name -> values
        on the general path."""
        if self._ef is not None:
            _snapshot_row(self._row, s.t, s.qf, s.vf, s.fn, self._idx, *self._ef, self._PTM, self._above)
            return self._row
        qn, vn = s.qf.reshape(-1, 6), s.vf.reshape(-1, 6)
        P, T, _ = element_forces(self.m, s.qf, self.elem_above)
        return {"snapshot_time": s.t, "snap_u": qn[:, 0], "snap_v": qn[:, 1], "snap_w": qn[:, 2],
                "snap_spin": vn[:, 3], "snap_contact_force": s.contact_force, "snap_axial_force": P, "snap_torque": T}

    def start(self, s, writer):
        writer.append(self.name, "snapshot", self.sample(s))

    def step(self, s, writer):
        if s.k % self.every == 0:
            writer.append(self.name, "snapshot", self.sample(s))

    def observe_batch(self, b, writer):
        sampled = np.flatnonzero(np.asarray(b.k) % self.every == 0)   # a few per batch at most
        if self._ef is None:                         # the general path
            for i in sampled:
                self.step(b.state(int(i)), writer)
            return
        for i in sampled:
            _snapshot_row(self._row, float(b.t[i]), b.qf[i], b.vf[i], b.fn[i], self._idx, *self._ef, self._PTM,
                          self._above)
            writer.append(self.name, "snapshot", self._row)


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


def tributary_length(node_md: np.ndarray) -> np.ndarray:
    """Length of string each node stands for (m): half of each adjacent element."""
    md = np.asarray(node_md, float)
    trib = np.zeros(md.size)
    trib[:-1] += 0.5 * np.diff(md)
    trib[1:] += 0.5 * np.diff(md)
    return trib


class Profiles(Observer):
    """Means, maxima and contact onsets of the wall forces along MD, accumulated every step from
    ``output.profile_start`` on (one compiled pass over the nodes)."""

    name = "profiles"

    def __init__(self, prep):
        self.nn = prep.model.n_nodes
        self.start_time = prep.spec.output.profile_start
        self.ltrib = tributary_length(prep.mesh.node_md)
        self._idx, self._radius = contact_slots(prep.model)
        self.reset()

    def reset(self):
        self.acc = np.zeros((len(ACC_ROWS), self.nn))
        self.n = 0

    def dimensions(self):
        return {"node": int(self.nn)}

    def variables(self):
        return [Variable(k, ("node",), u, ln) for k, (u, ln) in PROFILE.items()]

    def step(self, s, writer):
        if s.t < self.start_time - 1e-12:
            return
        _accumulate(s.fc, s.fn, self._idx, self._radius, self.acc)
        self.n += 1

    def observe_batch(self, b, writer):
        self.n += _accumulate_batch(b.t, b.fc, b.fn, self._idx, self._radius, self.acc, self.start_time)

    def attributes(self):
        # readers tell "no wall contact" from "the run ended before the profiles began"
        return {"profile_start_s": float(self.start_time)}

    def profiles(self) -> dict:
        a = dict(zip(ACC_ROWS, self.acc))
        n = max(self.n, 1)
        return {"contact_force_mean": a["sum_fn"] / n, "contact_force_max": a["max_fn"].copy(),
                "friction_force_mean": a["sum_ff"] / n, "friction_force_max": a["max_ff"].copy(),
                "friction_torque_mean": a["sum_tf"] / n, "friction_torque_max": a["max_tf"].copy(),
                "impacts": a["impacts"].copy(), "impacts_per_m": a["impacts"] / self.ltrib}

    def write(self, writer):
        for k, v in self.profiles().items():
            writer.put(k, v)

    def state_dict(self):
        return {"acc": self.acc, "n": self.n}

    def load_state(self, d):
        self.acc[...] = np.asarray(d["acc"], float).reshape(self.acc.shape)
        self.n = int(d["n"])


COLLISIONS = {
    "collision_count": ("1", "collisions (contact episodes, counted with the hysteresis)"),
    "collisions_per_m": ("1/m", "collisions per metre of string"),
    "collisions_per_s": ("1/s", "collisions per second of the observed window"),
    "collision_force_max": ("N", "largest peak wall force of a collision at the node"),
    "collision_force_mean": ("N", "mean peak wall force of the node's collisions"),
    "collision_force_max_per_m": ("N/m", "largest peak wall force per metre of string"),
    "collision_duration_mean": ("s", "mean duration of a collision (± one step)"),
    "collision_duration_max": ("s", "longest collision (± one step)"),
    "contact_time_fraction": ("1", "fraction of the observed window on the wall"),
}


class CollisionObserver(Observer):
    """Collision events at every contact node (:mod:`drillstring.post.collisions`), from
    ``output.profile_start`` on: one compiled call per step; statistics written at checkpoints
    and at the end (variables :data:`COLLISIONS`, ``collision_histogram`` over ``force_bin``,
    ``collision_window``; attribute ``collision_hysteresis_m``)."""

    name = "collisions"

    def __init__(self, prep, hysteresis: float = col.DEFAULT_HYSTERESIS):
        m = prep.model
        self.nn = m.n_nodes
        self.idx = np.ascontiguousarray(m.contact_nodes, np.int64)
        self.clearance = np.ascontiguousarray(m.contact_clearance, float)
        self.h = float(hysteresis)
        self.start_time = prep.spec.output.profile_start
        self.ltrib = tributary_length(prep.mesh.node_md)
        self.edges = col.FORCE_BIN_EDGES
        self.st = col.new_state(self.idx.size)
        self.hist = np.zeros((self.idx.size, self.edges.size - 1))
        self.clock = np.array([np.nan, 0.0, 0.0])     # previous time, window (s), last step (s)
        self._d, self._f = np.zeros(self.idx.size), np.zeros(self.idx.size)

    def dimensions(self):
        nb = self.edges.size - 1
        return {"node": int(self.nn), "force_bin": nb, "force_bin_edge": nb + 1}

    def variables(self):
        return ([Variable(k, ("node",), u, ln) for k, (u, ln) in COLLISIONS.items()]
                + [Variable("collision_histogram", ("node", "force_bin"), "1",
                            "collisions by peak wall force (bins: force_bin_edges)"),
                   Variable("collision_window", (), "s", "time over which collisions were counted")])

    def coordinates(self):
        return [(Variable("force_bin_edges", ("force_bin_edge",), "N", "edges of the peak-force bins"), self.edges)]

    def attributes(self):
        return {"collision_hysteresis_m": self.h}

    def start(self, s, writer):
        self.clock[0] = s.t

    def step(self, s, writer):
        c = self.clock
        dt = s.t - c[0]
        c[0] = s.t
        if s.t < self.start_time - 1e-12 or not self.idx.size:
            return
        c[1] += dt
        c[2] = dt
        # idx is the contact kernel's nodes (contact_slots): fn's slots are this observer's
        col.collision_step_contact(s.t, dt, s.qf, self.idx, self.clearance, s.fn, self.h, self.st, self.hist,
                                   self.edges, self._d, self._f)

    def observe_batch(self, b, writer):
        # idx is the contact kernel's nodes (contact_slots): fn's slots are this observer's
        col.collision_batch_contact(b.t, b.qf, self.idx, self.clearance, b.fn, self.h, self.st, self.hist,
                                    self.edges, self._d, self._f, self.clock, self.start_time)

    def write(self, writer):
        out = col.summary(self.st, self.hist, self.clock[1], self.ltrib[self.idx], self.clock[2], self.edges)
        for k, v in out.items():
            full = np.zeros((self.nn,) + v.shape[1:])
            full[self.idx] = v
            writer.put(k, full)
        writer.put("collision_window", self.clock[1])

    def state_dict(self):
        return {"st": self.st, "hist": self.hist, "clock": self.clock}

    def load_state(self, d):
        self.st[...] = np.asarray(d["st"], float).reshape(self.st.shape)
        self.hist[...] = np.asarray(d["hist"], float).reshape(self.hist.shape)
        self.clock[...] = np.asarray(d["clock"], float)


def default_observers(prep) -> list[Observer]:
    """The observers of every run: monitors, snapshots, profiles, collision statistics."""
    return [Monitors(prep), Snapshots(prep), Profiles(prep), CollisionObserver(prep)]


# ---- the set the run loop talks to ----------------------------------------------------------------
class Observers:
    """The observers of one run: the writer's layout from their declarations, the contact of each
    state fetched once, every observer called in turn.

    The contact forces come from the FE model's public API (``contact_node_forces``: at an
    accepted step, the very forces its last residual computed), or from the batch. The states
    carry them as the kernel gives them (``fc``, ``fn`` at :func:`contact_slots`' nodes); the
    wall forces C (3, nn) per node are built from them only when an observer reads ``C`` (the
    standard observers do not: in a batch of 128 steps, C is 1.3 MB written and read again).
    """

    def __init__(self, prep, observers):
        self.list = list(observers)
        names = [o.name for o in self.list]
        if len(set(names)) != len(names):
            raise ValueError(f"observer names must be unique: {names}")
        m = self.m = prep.model
        nn = m.n_nodes
        self.idx, self.radius = contact_slots(m)
        self.C = np.zeros((3, nn))
        self._s = StepState(0, 0.0, None, None, None, self.C)
        self.prep = prep
        self._Cb = np.zeros((0, 3, nn))     # the wall forces of a batch, built if an observer asks (BatchState.C)
        self._no_contact = (np.zeros((0, 4)), np.zeros(0))

    # what the writer needs to create the file
    def layout(self) -> dict:
        """dims, variables ((owner, Variable) pairs), constants and attrs for :class:`~.output.ResultWriter`."""
        dims, variables, constants, attrs, seen = {}, [], [], {}, {}
        for o in self.list:
            for d, n in o.dimensions().items():
                if d in dims and dims[d] != n:
                    raise ValueError(f"observer {o.name!r}: dimension {d!r} = {n}, another said {dims[d]}")
                dims[d] = n
            for v in o.variables():
                if v.name in seen:
                    raise ValueError(f"variable {v.name!r} declared by {seen[v.name]!r} and {o.name!r}")
                seen[v.name] = o.name
                variables.append((o.name, v))
            constants += o.coordinates()
            attrs.update(o.attributes())
        return {"dims": dims, "variables": variables, "constants": constants, "attrs": attrs}

    def state(self, k, t, qf, vf, af, n_iter=0, n_substeps=1, terms=None) -> StepState:
        fc, fn = self._no_contact
        if self.idx.size:
            fc, fn = self.m.contact_node_forces(qf, vf, copy=False)
        s = self._s     # one state object for the run, refilled (observers must not keep it)
        s.k, s.t, s.qf, s.vf, s.af, s.n_iter, s.n_substeps, s.terms = k, t, qf, vf, af, n_iter, n_substeps, terms
        s.fc, s.fn, s._C = fc, fn, self._wall_forces      # C scattered only if an observer reads it
        return s

    def _wall_forces(self) -> np.ndarray:
        """C (3, nn) of the state :meth:`state` filled last."""
        s = self._s
        if self.idx.size:
            _scatter_contact(s.fc, s.fn, self.idx, self.radius, self.C)
        else:
            self.C[...] = 0.0
        return self.C

    def start(self, writer, k, t, qf, vf, af):
        s = self.state(k, t, qf, vf, af)
        for o in self.list:
            o.start(s, writer)

    def step(self, writer, k, t, qf, vf, af, n_iter, n_substeps, terms=None):
        """One accepted step; terms: (top-drive torque, WOB, TOB) of the step (None: the run's
        terms, which are at this step)."""
        s = self.state(k, t, qf, vf, af, n_iter, n_substeps, terms)
        for o in self.list:
            o.step(s, writer)

    def terms_now(self) -> np.ndarray:
        """(top-drive torque N·m, WOB N, TOB N·m) of the run's terms at the step they last
        committed (0 without them): what a batch records per step in ``terms``."""
        p = self.prep
        td = p.top_drive.last if p.top_drive is not None else 0.0
        wob, tob = p.bit.last if p.bit is not None else (0.0, 0.0)
        return np.array([td, wob, tob], float)

    def step_batch(self, writer, k, t, qf, vf, af, n_iter, n_substeps, terms, contact=None):
        """A batch of B consecutive accepted steps, leading axis the step: k, t, n_iter,
        n_substeps (B,); qf, vf, af (B, 6 nn) full vectors; terms (B, 3) (:meth:`terms_now`
        of each step); contact: (fc (B, nc, 4), F_n (B, nc)) at :attr:`idx`, the forces the
        steps' last residuals computed (as ``FEModel.contact_node_forces``), or None to compute
        them here. Every observer gets one :class:`BatchState` (:meth:`Observer.observe_batch`);
        the result equals :meth:`step` on each step in turn."""
        t = np.ascontiguousarray(t, float)
        B = t.size
        qf, vf, af = (np.ascontiguousarray(np.reshape(x, (B, -1)), float) for x in (qf, vf, af))
        nc = self.idx.size
        if contact is None:
            fc = np.empty((B, nc, 4))
            fn = np.empty((B, nc))
            if nc:
                for i in range(B):
                    fc[i], fn[i] = self.m.contact_node_forces(qf[i], vf[i], copy=False)
        else:
            fc, fn = (np.ascontiguousarray(x, float) for x in contact)
            fc, fn = fc.reshape(B, nc, 4), fn.reshape(B, nc)

        def wall_forces():
            if self._Cb.shape[0] < B:
                self._Cb = np.zeros((B,) + self.C.shape)
            C = self._Cb[:B]
            if nc:
                _scatter_contact_batch(fc, fn, self.idx, self.radius, C)
            else:
                C[...] = 0.0
            return C

        b = BatchState(np.ascontiguousarray(k, np.int64), t, qf, vf, af, wall_forces, np.asarray(n_iter, float),
                       np.asarray(n_substeps, float), np.ascontiguousarray(np.reshape(terms, (B, 3)), float), fc, fn)
        for o in self.list:
            o.observe_batch(b, writer)

    def write(self, writer):
        for o in self.list:
            o.write(writer)

    def state_dict(self) -> dict:
        return {o.name: o.state_dict() for o in self.list}

    def load_state(self, d: dict):
        for o in self.list:
            if o.name in d:
                o.load_state(d[o.name])

    def __getitem__(self, name):
        for o in self.list:
            if o.name == name:
                return o
        raise KeyError(name)


__all__ = ["Observer", "Observers", "StepState", "BatchState", "contact_slots", "Monitors", "Snapshots", "Profiles", "CollisionObserver",
           "default_observers", "COLLISIONS",
           "Variable", "SERIES", "MONITOR", "SNAPSHOT", "PROFILE", "TIME_VARS", "tributary_length",
           "element_forces"]
