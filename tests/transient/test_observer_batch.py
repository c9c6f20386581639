"""Observers fed a batch of steps (``Observers.step_batch``, what a compiled stepping loop calls
after each batch) give exactly what they give one step at a time, at any split of the steps
into batches; collision events carry their state (and the ±h hysteresis) across batches."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.post import collisions as col
from drillstring.transient import prepare, run_transient
from drillstring.transient.observe import Observer, Observers, default_observers

from transient_cases import short_well

# 60 steps of 1.5 ms; monitors every 2nd step, snapshots every 10th, profiles and collisions from
# step 7 on (so the batches cross every "is it sampled / observed yet" boundary); the unbalance
# makes the collars whirl onto the wall
SIM = {"run": "drilling", "duration": "0.09 s", "unbalance": "2 mm", "monitor": {"md": [120, 400]},
       "output": {"monitor_interval": "3 ms", "snapshot_interval": "0.015 s", "profile_start": "0.01 s"}}


class Recorder(Observer):
    """Keeps every accepted state of the run and what the loop would hand a batch."""

    name = "recorder"

    def __init__(self, prep, obs_terms):
        self.m, self.terms_now = prep.model, obs_terms
        self.rec = {k: [] for k in ("k", "t", "qf", "vf", "af", "n_iter", "n_sub", "terms", "fc", "fn")}

    def step(self, s, writer):
        r = self.rec
        fc, fn = self.m.contact_node_forces(s.qf, s.vf)       # the converged residual's, copied
        for key, val in (("k", s.k), ("t", s.t), ("qf", s.qf.copy()), ("vf", s.vf.copy()), ("af", s.af.copy()),
                         ("n_iter", s.n_iter), ("n_sub", s.n_substeps),
                         ("terms", self.terms_now() if s.terms is None else np.array(s.terms)),   # (a batch's)
                         ("fc", fc), ("fn", fn)):
            r[key].append(val)


class MemoryWriter:
    """The writer interface the observers use, in memory."""

    def __init__(self):
        self.rows, self.puts = {}, {}

    def append(self, owner, dim, row):
        self.rows.setdefault((owner, dim), []).append(np.array(row if not isinstance(row, dict) else
                                                               np.concatenate([np.ravel(v) for v in row.values()])))

    def append_rows(self, owner, dim, rows):
        for r in rows:
            self.append(owner, dim, r)

    def put(self, name, values):
        self.puts[name] = np.array(values, float)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    case = short_well(SIM)
    prep = prepare(case)
    holder = Observers(prep, [])
    rec = Recorder(prep, holder.terms_now)
    out = run_transient(case, tmp_path_factory.mktemp("batch") / "run.nc", prepared=prep, observers=[rec])
    return prep, {k: np.array(v) for k, v in rec.rec.items()}, out


def _replay(prep, r, splits, contact=True):
    """The standard observers over the recorded steps, in batches ending at ``splits``
    (None: one step at a time through Observers.step); their rows and whole variables."""
    obs = Observers(prep, default_observers(prep))
    w = MemoryWriter()
    n = r["t"].size
    if splits is None:
        for i in range(n):
            prep.model.note_contact(r["qf"][i], r["vf"][i], r["fc"][i], r["fn"][i])   # as after its residual
            obs.step(w, int(r["k"][i]), float(r["t"][i]), r["qf"][i], r["vf"][i], r["af"][i], int(r["n_iter"][i]),
                     int(r["n_sub"][i]), terms=r["terms"][i])
    else:
        a = 0
        for b in list(splits) + [n]:
            if b <= a:
                continue
            sl = slice(a, b)
            obs.step_batch(w, r["k"][sl], r["t"][sl], r["qf"][sl], r["vf"][sl], r["af"][sl], r["n_iter"][sl],
                           r["n_sub"][sl], r["terms"][sl], (r["fc"][sl], r["fn"][sl]) if contact else None)
            a = b
    obs.write(w)
    return w


def _same(a, b):
    assert a.rows.keys() == b.rows.keys()
    for key in a.rows:
        np.testing.assert_array_equal(np.array(a.rows[key]), np.array(b.rows[key]), err_msg=str(key))
    assert a.puts.keys() == b.puts.keys()
    for key in a.puts:
        np.testing.assert_array_equal(a.puts[key], b.puts[key], err_msg=key)


def test_batched_observers_equal_per_step_at_any_split(recorded):
    prep, r, _ = recorded
    n = r["t"].size
    assert n == 60
    one = _replay(prep, r, None)
    # the case exercises what is compared: wall contact, collisions, sampled rows of both groups
    assert one.puts["collision_count"].sum() > 0 and one.puts["contact_force_max"].max() > 0
    assert len(one.rows[("monitors", "time")]) == 30 and len(one.rows[("snapshots", "snapshot")]) == 6
    rng = np.random.default_rng(7)
    layouts = [[], list(range(1, n)), [7, 8], [6, 10, 11, 50]] + [sorted(rng.choice(np.arange(1, n), 5, replace=False))
                                                                 for _ in range(3)]
    for splits in layouts:
        _same(one, _replay(prep, r, splits))
    # the forces computed by the observers from the states equal the residuals' (same kernel)
    _same(one, _replay(prep, r, [13, 29], contact=False))


def test_the_run_file_equals_the_per_step_replay(recorded):
    """The replay is the run: its rows equal what the run wrote (so the batches above are
    compared against the real thing)."""
    import xarray as xr
    prep, r, out = recorded
    one = _replay(prep, r, None)
    with xr.open_dataset(out) as ds:
        rows = np.array(one.rows[("monitors", "time")])
        # row 0 is the initial state (Observers.start); then every 2nd step, bit for bit
        for j, name in enumerate(("time", "hook_load", "surface_torque", "top_drive_torque", "wob", "tob")):
            np.testing.assert_array_equal(ds[name].values[1:], rows[:, j], err_msg=name)
        for name in ("collision_count", "collision_force_max", "contact_force_mean", "impacts"):
            np.testing.assert_array_equal(ds[name].values, one.puts[name], err_msg=name)


def _synthetic(nt=400, seed=3):
    """Lateral displacements of 3 contact nodes: one with impacts, one resting on the wall with
    1e-9 m chatter, one with chatter of 0.9 h around the wall (below the hysteresis)."""
    rng = np.random.default_rng(seed)
    c = np.array([0.01, 0.01, 0.01])          # clearance (m)
    h = col.DEFAULT_HYSTERESIS
    t = np.arange(1, nt + 1) * 1e-3
    rho = np.empty((nt, 3))
    rho[:, 0] = c[0] + 5e-6 * np.sin(2 * np.pi * 13 * t)                       # 5 µm in and out: impacts
    rho[:, 1] = c[1] + 2e-6 + 1e-9 * rng.standard_normal(nt)                   # resting, 1 nm chatter
    rho[:, 2] = c[2] + 0.9 * h * np.sign(np.sin(2 * np.pi * 50 * t))           # ±0.9 h: no event after the first
    nn = 4
    qf = np.zeros((nt, 6 * nn))
    idx = np.array([1, 2, 3])
    qf[:, 6 * idx + 1] = rho               # all of it in v
    C = np.zeros((nt, 3, nn))
    C[:, 0, idx] = np.where(rho > c, 2e8 * (rho - c), 0.0)
    return t, qf, idx, c, C, h


def _collide(t, qf, idx, c, C, h, splits, batch=col.collision_batch_nodes):
    """(event state, histogram, clock) after the steps in batches cut at ``splits``; C is the
    wall forces ``batch`` takes (collision_batch_nodes: C (B, 3, nn); collision_batch_contact:
    the normal forces at the contact slots, (B, nc))."""
    st = col.new_state(idx.size)
    hist = np.zeros((idx.size, col.FORCE_BIN_EDGES.size - 1))
    clock = np.array([0.0, 0.0, 0.0])
    d, f = np.zeros(idx.size), np.zeros(idx.size)
    a = 0
    for b in list(splits) + [t.size]:
        batch(t[a:b], qf[a:b], idx, c, C[a:b], h, st, hist, col.FORCE_BIN_EDGES, d, f, clock, 0.0)
        a = b
    return st, hist, clock


def test_collision_events_identical_at_every_split():
    t, qf, idx, c, C, h = _synthetic()
    ref = _collide(t, qf, idx, c, C, h, list(range(1, t.size)))       # one step per batch
    # the history has what the hysteresis is for: impacts counted, 1 nm chatter not, ±0.9 h not
    count = ref[0][col.COUNT]
    assert count[0] == 6 and count[1] == 1 and count[2] == 0      # 6 lobes of 5 µm > h in 5.2 periods
    # and the per-step kernel (the observer's step) gives the same
    st = col.new_state(idx.size)
    hist = np.zeros_like(ref[1])
    d, f = np.zeros(idx.size), np.zeros(idx.size)
    prev = 0.0
    for i in range(t.size):
        col.collision_step_nodes(t[i], t[i] - prev, qf[i], idx, c, C[i], h, st, hist, col.FORCE_BIN_EDGES, d, f)
        prev = t[i]
    np.testing.assert_array_equal(st, ref[0])
    for k in range(1, t.size):                  # every split into two batches
        got = _collide(t, qf, idx, c, C, h, [k])
        for a, b in zip(got, ref):
            np.testing.assert_array_equal(a, b)
    got = _collide(t, qf, idx, c, C, h, [])     # all in one batch
    for a, b in zip(got, ref):
        np.testing.assert_array_equal(a, b)


class WallForces(Observer):
    """An observer with the default observe_batch (its step on each state of a batch): keeps C."""

    name = "wall_forces"

    def __init__(self):
        self.C = []

    def step(self, s, writer):
        self.C.append(s.C.copy())


def test_a_batch_builds_the_wall_forces_only_for_an_observer_that_reads_them(recorded):
    """The standard observers read the contact kernel's forces (BatchState.fc, fn), not the
    (B, 3, nn) wall forces C; an observer that reads C gets, in a batch, what it gets step by
    step (built once per batch on first use)."""
    prep, r, _ = recorded
    w = MemoryWriter()
    sl = slice(0, 40)
    args = (r["k"][sl], r["t"][sl], r["qf"][sl], r["vf"][sl], r["af"][sl], r["n_iter"][sl], r["n_sub"][sl],
            r["terms"][sl], (r["fc"][sl], r["fn"][sl]))
    std = Observers(prep, default_observers(prep))
    std.step_batch(w, *args)
    assert std._Cb.shape[0] == 0             # no C (B, 3, nn) was made for the standard set
    batched, one = WallForces(), WallForces()
    Observers(prep, [batched]).step_batch(w, *args)
    obs = Observers(prep, [one])
    for i in range(40):
        prep.model.note_contact(r["qf"][i], r["vf"][i], r["fc"][i], r["fn"][i])
        obs.step(w, int(r["k"][i]), float(r["t"][i]), r["qf"][i], r["vf"][i], r["af"][i], 1, 1, terms=r["terms"][i])
    np.testing.assert_array_equal(np.array(batched.C), np.array(one.C))
    assert np.array(one.C)[:, 0].max() > 0 and np.array(one.C)[:, 1].max() > 0     # wall and friction forces


def test_profiles_are_the_wall_forces_reduced(recorded):
    """The profiles (accumulated from the contact kernel's forces) equal the reductions of the
    per-step wall forces C over the steps from profile_start: mean and max of F_n, friction
    force and |friction torque|, and the contact onsets (F_n > 0 after a step with F_n = 0)."""
    prep, r, _ = recorded
    one = _replay(prep, r, [17, 40])
    obs = Observers(prep, [])
    C = []
    for i in range(r["t"].size):
        prep.model.note_contact(r["qf"][i], r["vf"][i], r["fc"][i], r["fn"][i])
        C.append(obs.state(int(r["k"][i]), float(r["t"][i]), r["qf"][i], r["vf"][i], r["af"][i]).C.copy())
    C = np.array(C)[r["t"] >= prep.spec.output.profile_start - 1e-12]
    assert 0 < len(C) < r["t"].size            # the start cuts the run
    on = C[:, 0] > 0
    onsets = on[0] + (on[1:] & ~on[:-1]).sum(axis=0)
    # sums of the same values in the same order: equal to round-off of n additions (1e-12)
    np.testing.assert_allclose(one.puts["contact_force_mean"], C[:, 0].mean(axis=0), rtol=1e-12, atol=0)
    np.testing.assert_allclose(one.puts["friction_force_mean"], C[:, 1].mean(axis=0), rtol=1e-12, atol=0)
    np.testing.assert_allclose(one.puts["friction_torque_mean"], np.abs(C[:, 2]).mean(axis=0), rtol=1e-12, atol=0)
    np.testing.assert_array_equal(one.puts["contact_force_max"], C[:, 0].max(axis=0))
    np.testing.assert_array_equal(one.puts["friction_force_max"], C[:, 1].max(axis=0))
    np.testing.assert_array_equal(one.puts["friction_torque_max"], np.abs(C[:, 2]).max(axis=0))
    np.testing.assert_array_equal(one.puts["impacts"], onsets)
    assert onsets.sum() > 0 and C[:, 1].max() > 0


def test_collision_events_from_the_kernel_forces_equal_those_from_C():
    """collision_batch_contact (the observer's batch: the normal forces at the contact slots,
    the square root skipped where a node is armed, off the wall and in no event) gives the
    state of collision_batch_nodes (C scattered over the nodes) at every split, through impacts,
    rests on the wall and chatter below the hysteresis."""
    t, qf, idx, c, C, h = _synthetic()
    fn = np.ascontiguousarray(C[:, 0, idx])
    fn[fn == 0.0] = -1.0           # the kernel's F_n off the wall may be <= 0: C holds 0 there

    for splits in ([], list(range(1, t.size)), [1, 57, 200, 201]):
        ref = _collide(t, qf, idx, c, C, h, splits)
        assert ref[0][col.COUNT].sum() == 7       # the events the history has (the test above)
        for a, b in zip(_collide(t, qf, idx, c, fn, h, splits, col.collision_batch_contact), ref):
            np.testing.assert_array_equal(a, b)


def test_the_initial_rows_equal_a_step_s_rows(recorded):
    """Observers.start writes the monitors' row through the batches' compiled call (a batch of
    one) and the snapshot with the wall forces from F_n: the same rows as the per-step path
    (Monitors.row) and as C (the snapshot's wall force is C[0])."""
    prep, r, _ = recorded
    i = 31                                   # a state with the collars on the wall
    args = (float(r["t"][i]), r["qf"][i], r["vf"][i], r["af"][i])
    prep.model.note_contact(r["qf"][i], r["vf"][i], r["fc"][i], r["fn"][i])
    obs = Observers(prep, default_observers(prep))
    w = MemoryWriter()
    obs.start(w, 0, *args)
    s = obs.state(0, *args)
    np.testing.assert_array_equal(w.rows[("monitors", "time")][0], obs["monitors"].row(s))
    snap = w.rows[("snapshots", "snapshot")][0]
    nn = prep.model.n_nodes
    wall = snap[1 + 4 * nn:1 + 5 * nn]
    np.testing.assert_array_equal(wall, s.C[0])
    assert wall.max() > 0 and (wall == 0).any()
