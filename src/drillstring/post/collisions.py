"""Collision events of the string with the wall, counted with a hysteresis (seed 002 §2.2, §4).

A node's *collision* is one episode of wall contact: it starts when the node presses into the
wall (wall force F_n > 0 and penetration δ = ρ − c ≥ h) after having been clear of it by at
least h (δ ≤ −h) since the previous collision, and it ends when the node is clear by h again.
The band ±h (``hysteresis``, m; 1 µm by default) is what keeps numerical chatter — a node that
rests on the wall and wobbles by 1e-9 m in and out of it — from counting as thousands of
impacts, and makes a sustained contact one event. h is far below the penetration of a real
impact (a 1 kN impact on a 2e8 N/m wall penetrates 5 µm; the seed-002 impacts are 10–100 kN).

Per event: its peak force (N) and duration (s, from the first to the last step in contact,
plus one step: ± one step). Per node: count, counts per metre of string (over the node's
tributary length) and per second of the observed window, largest and mean peak force, the
largest peak per metre of string (N/m: a node's force is the wall's reaction on the string
length it stands for, so N per node depends on the element length and N/m does not), mean and
longest duration, the fraction of time on the wall, and a histogram of the peak forces.

The same compiled step (:func:`collision_step`) runs in the transient's observer
(``transient.observe.CollisionObserver``: one step, or a batch of steps through
:func:`collision_batch_nodes` or :func:`collision_batch_contact`, whose state carries across
batches) and in
:func:`count_collisions` on a recorded history (tests, results files).
"""
from __future__ import annotations

import numpy as np
from numba import njit

DEFAULT_HYSTERESIS = 1e-6     # m (module docstring)
# histogram of the peak force per event: [0, 1 N), then log-spaced to 1 MN, then ≥ 1 MN
FORCE_BIN_EDGES = np.concatenate([[0.0], np.logspace(0.0, 6.0, 25), [np.inf]])

# rows of the per-node state array
IN_EVENT, ARMED, PEAK, START, LAST, COUNT, PEAK_MAX, PEAK_SUM, DUR_SUM, DUR_MAX, CONTACT_TIME, CLOSED = range(12)
N_STATE = 12


def new_state(n: int) -> np.ndarray:
    """State of n nodes before the first step: no event, armed (clear of the wall)."""
    s = np.zeros((N_STATE, n))
    s[ARMED] = 1.0
    return s


@njit(cache=True)
def _bin(edges, f):
    lo, hi = 0, edges.size - 1           # edges[lo] <= f < edges[hi]
    while hi - lo > 1:
        m = (lo + hi) // 2
        if f >= edges[m]:
            lo = m
        else:
            hi = m
    return lo


@njit(cache=True)
def _close(st, hist, edges, i, dt):
    d = st[LAST, i] - st[START, i] + dt
    st[DUR_SUM, i] += d
    st[DUR_MAX, i] = max(st[DUR_MAX, i], d)
    st[PEAK_SUM, i] += st[PEAK, i]
    st[CLOSED, i] += 1.0
    hist[i, _bin(edges, st[PEAK, i])] += 1.0
    st[IN_EVENT, i] = 0.0


@njit(cache=True)
def collision_step(t, dt, delta, force, h, st, hist, edges):
    """Advance the event state of every node by one step in place.

    t: time of the step (s); dt: its length (s); delta (n,): penetration ρ − c (m, < 0 clear of
    the wall); force (n,): wall normal force (N); h: hysteresis (m); st (N_STATE, n), hist
    (n, nbins), edges (nbins + 1,): state, histogram and bin edges of the peak force (N).
    """
    for i in range(delta.size):
        f = force[i]
        on = f > 0.0
        if on:
            st[CONTACT_TIME, i] += dt
        if st[IN_EVENT, i] > 0.0:
            if on:
                st[LAST, i] = t
                if f > st[PEAK, i]:
                    st[PEAK, i] = f
                    st[PEAK_MAX, i] = max(st[PEAK_MAX, i], f)
            if delta[i] <= -h:           # clear by h: the collision is over
                _close(st, hist, edges, i, dt)
                st[ARMED, i] = 1.0
        else:
            if delta[i] <= -h:
                st[ARMED, i] = 1.0
            if on and st[ARMED, i] > 0.0 and delta[i] >= h:   # a new collision
                st[IN_EVENT, i] = 1.0
                st[ARMED, i] = 0.0
                st[COUNT, i] += 1.0
                st[START, i] = t
                st[LAST, i] = t
                st[PEAK, i] = f
                st[PEAK_MAX, i] = max(st[PEAK_MAX, i], f)


@njit(cache=True)
def collision_step_nodes(t, dt, qf, idx, clearance, C, h, st, hist, edges, delta, force):
    """:func:`collision_step` at the contact nodes idx of a full state: penetration from the
    lateral displacement (v, w) of qf and the clearance, force from C[0] (N, per node)."""
    for k in range(idx.size):
        b = 6 * idx[k]
        delta[k] = np.sqrt(qf[b + 1] ** 2 + qf[b + 2] ** 2) - clearance[k]
        force[k] = C[0, idx[k]]
    collision_step(t, dt, delta, force, h, st, hist, edges)


@njit(cache=True)
def collision_batch_nodes(t, qf, idx, clearance, C, h, st, hist, edges, delta, force, clock, start_time):
    """:func:`collision_step_nodes` over a batch of accepted steps (leading axis: step), the
    event state carried in place from the batch before (so any split of the steps into
    batches gives the same events as one step at a time).

    t (B,): times (s); qf (B, 6 nn): full displacements; C (B, 3, nn): wall forces (C[:, 0]:
    normal force, N); clock (3,): time of the previous step (s), observed window (s), length
    of the last observed step (s), advanced in place; steps before ``start_time`` (s) are not
    observed (their time still advances the clock).
    """
    for b in range(t.size):
        observed, dt = _advance_clock(t[b], clock, start_time, idx.size > 0)
        if observed:
            collision_step_nodes(t[b], dt, qf[b], idx, clearance, C[b], h, st, hist, edges, delta, force)


@njit(cache=True)
def _advance_clock(t, clock, start_time, watching):
    """The batch loops' clock (see :func:`collision_batch_nodes`) advanced to the step ending at
    t (s); returns (whether the step is observed: from ``start_time`` on and with nodes to
    watch, its length dt in s)."""
    dt = t - clock[0]
    clock[0] = t
    if t < start_time - 1e-12 or not watching:
        return False, dt
    clock[1] += dt
    clock[2] = dt
    return True, dt


@njit(cache=True)
def collision_step_contact(t, dt, qf, idx, clearance, fn, h, st, hist, edges, delta, force):
    """:func:`collision_step_nodes` from the contact kernel's normal forces fn (nc,) at the
    contact nodes idx (unique) instead of a scattered C (3, nn): the force of slot k is fn if
    > 0, else 0 (what C[0] holds: ``transient.observe._contact_values``). A node clear of the
    wall, armed and in no event stays so in :func:`collision_step` whatever its penetration:
    that one is not computed (nor its row of qf read), delta[k] = 0 stands for it."""
    for k in range(idx.size):
        f = fn[k] if fn[k] > 0.0 else 0.0
        force[k] = f
        if f == 0.0 and st[IN_EVENT, k] == 0.0 and st[ARMED, k] == 1.0:
            delta[k] = 0.0           # not read: collision_step changes nothing at this node
        else:
            j = 6 * idx[k]
            delta[k] = np.sqrt(qf[j + 1] ** 2 + qf[j + 2] ** 2) - clearance[k]
    collision_step(t, dt, delta, force, h, st, hist, edges)


@njit(cache=True)
def collision_batch_contact(t, qf, idx, clearance, fn, h, st, hist, edges, delta, force, clock, start_time):
    """:func:`collision_batch_nodes` with :func:`collision_step_contact`: fn (B, nc), the
    contact kernel's normal forces at the contact nodes idx, instead of C (B, 3, nn)."""
    for b in range(t.size):
        observed, dt = _advance_clock(t[b], clock, start_time, idx.size > 0)
        if observed:
            collision_step_contact(t[b], dt, qf[b], idx, clearance, fn[b], h, st, hist, edges, delta, force)


def summary(st: np.ndarray, hist: np.ndarray, window: float, tributary: np.ndarray, dt: float,
            edges: np.ndarray = FORCE_BIN_EDGES) -> dict:
    """Per-node statistics from the state after the last step (events still open count, with
    their duration so far). window: observed time (s); tributary: string length per node (m)."""
    st = st.copy()
    hist = hist.copy()
    if np.any(st[IN_EVENT] > 0):
        # every open event closed as a step clear of the wall closes it (penetration -inf, no
        # force: collision_step's _close with this dt), through the batch kernel that the run's
        # observer has already called (a compiled function's first call in a process loads it
        # from numba's cache, ~4 ms: one function fewer to load)
        m = st.shape[1]
        collision_batch_contact(np.array([float(dt)]), np.zeros((1, 6 * m)), np.arange(m, dtype=np.int64),
                                np.full(m, np.inf), np.zeros((1, m)), 0.0, st, hist, edges, np.zeros(m), np.zeros(m),
                                np.zeros(3), -np.inf)
    n = st[COUNT]
    with np.errstate(invalid="ignore", divide="ignore"):
        mean_peak = np.where(n > 0, st[PEAK_SUM] / np.maximum(st[CLOSED], 1), 0.0)
        mean_dur = np.where(n > 0, st[DUR_SUM] / np.maximum(st[CLOSED], 1), 0.0)
    w = max(window, 1e-300)
    return {"collision_count": n, "collisions_per_m": n / tributary, "collisions_per_s": n / w,
            "collision_force_max": st[PEAK_MAX], "collision_force_mean": mean_peak,
            "collision_force_max_per_m": st[PEAK_MAX] / tributary,
            "collision_duration_mean": mean_dur, "collision_duration_max": st[DUR_MAX],
            "contact_time_fraction": st[CONTACT_TIME] / w, "collision_histogram": hist}


def count_collisions(t, delta, force, hysteresis: float = DEFAULT_HYSTERESIS, tributary=None) -> dict:
    """Collision statistics of recorded histories: t (nt,) s; delta, force (nt, n): penetration
    (m, < 0 clear) and wall normal force (N) of n nodes. Returns :func:`summary`'s dict."""
    t = np.asarray(t, float)
    delta = np.asarray(delta, float)
    delta = delta[:, None] if delta.ndim == 1 else delta
    force = np.asarray(force, float).reshape(delta.shape)
    n = delta.shape[1]
    st = new_state(n)
    hist = np.zeros((n, FORCE_BIN_EDGES.size - 1))
    dts = np.diff(t, prepend=t[0] - (t[1] - t[0] if t.size > 1 else 1.0))
    for k in range(t.size):
        collision_step(t[k], dts[k], np.ascontiguousarray(delta[k]), np.ascontiguousarray(force[k]),
                       float(hysteresis), st, hist, FORCE_BIN_EDGES)
    trib = np.ones(n) if tributary is None else np.asarray(tributary, float)
    window = float(dts.sum())
    return summary(st, hist, window, trib, float(dts[-1]))


__all__ = ["DEFAULT_HYSTERESIS", "FORCE_BIN_EDGES", "collision_step", "collision_step_nodes", "collision_batch_nodes",
           "collision_step_contact", "collision_batch_contact",
           "count_collisions",
           "new_state", "summary"]
