"""The compiled batches of steps (transient.fused.run_steps) take the very steps of the solver's
own Python path, hand back to it what they do not do, and keep a killed run resumable."""
from __future__ import annotations

import json

import numpy as np
import xarray as xr

from drillstring.transient import prepare, run_transient
from drillstring.transient.fused import BatchStepper, batch_stepper
from drillstring.transient.observe import Observer

from transient_cases import short_well

# rate-independent bit and imposed spin: a model the compiled evaluation covers (the RGD bit's
# history is not), so most steps run in batches; 0.15 s = 100 steps, checkpoints every 0.03 s
SIM = {"run": "drilling", "duration": "0.15 s", "bit": {"law": "rate_independent"}, "unbalance": "2 mm",
       "monitor": {"md": [120, 250, 400]}, "output": {"checkpoint_interval": "0.03 s", "snapshot_interval": "0.015 s",
                                                        "flush_every": 8}}


class _Record(Observer):
    name = "record"

    def __init__(self):
        self.q, self.v, self.t, self.n_iter = [], [], [], []

    def step(self, s, writer):
        self.q.append(s.qf.copy())
        self.v.append(s.vf.copy())
        self.t.append(s.t)
        self.n_iter.append(s.n_iter)


def _run(path, **kw):
    rec = _Record()
    run_transient(short_well(SIM), path, observers=[rec], **kw)
    return rec


def test_batches_take_the_same_steps_as_the_python_path(tmp_path):
    batched = _run(tmp_path / "batched.nc")
    with xr.open_dataset(tmp_path / "batched.nc") as ds:
        summ = json.loads(ds.attrs["run_summary_json"])
    # the batches did all the work (refactorizations, the first step and those after a checkpoint,
    # where the cache is dropped, included): the Python step is left for rejections
    assert summ["compiled_steps"] == summ["steps"]
    python = _run(tmp_path / "python.nc", batches=False)
    assert batched.t == python.t and batched.n_iter == python.n_iter
    # the same arithmetic in the same order (the compiled iteration calls the same kernels):
    # equal to the last bit on this case; 1e-13 leaves room for a BLAS dot of another build
    np.testing.assert_allclose(np.array(batched.q), np.array(python.q), rtol=1e-13, atol=1e-18)
    np.testing.assert_allclose(np.array(batched.v), np.array(python.v), rtol=1e-13, atol=1e-16)
    # and every variable of the results file: the standard observers see a whole batch at once
    # (Observers.step_batch) in the batched run, each step in the Python one
    with xr.open_dataset(tmp_path / "batched.nc") as a, xr.open_dataset(tmp_path / "python.nc") as b:
        assert set(a.data_vars) == set(b.data_vars) and a.sizes == b.sizes
        for name in a.data_vars:
            if np.issubdtype(a[name].dtype, np.number):
                np.testing.assert_allclose(a[name].values, b[name].values, rtol=1e-13, atol=1e-12, err_msg=name)


def test_killed_batched_run_resumes_and_matches(tmp_path):
    full = _run(tmp_path / "full.nc")
    part = tmp_path / "part.nc"
    _run(part, max_steps=47)              # stops inside a batch's span: the batch ends at max_steps
    with xr.open_dataset(part) as ds:
        assert ds.sizes["time"] == 48
    rest = _run(part, resume=True)        # from the checkpoint at step 40
    assert len(rest.t) == 60
    np.testing.assert_array_equal(np.array(rest.t), np.array(full.t[40:]))
    # the resumed run refactorizes at the checkpoint as the uninterrupted one does: same arithmetic
    np.testing.assert_allclose(np.array(rest.q), np.array(full.q[40:]), rtol=1e-12, atol=1e-18)
    with xr.open_dataset(tmp_path / "full.nc") as a, xr.open_dataset(part) as b:
        assert b.attrs["complete"] == 1
        np.testing.assert_allclose(b["wob"].values, a["wob"].values, rtol=1e-12)


def test_batch_stops_before_a_state_it_does_not_accept():
    prep = prepare(short_well(SIM))
    dt = prep.spec.dt
    st = prep.solver.step(prep.problem, prep.solver.init(prep.problem, 0.0, prep.q0, prep.v0), dt)[0]
    stepper = batch_stepper(prep, dt)
    assert isinstance(stepper, BatchStepper) and stepper.usable(st)
    m, new = stepper.advance(st, 10)
    assert m == 10 and stepper.usable(new) and new.t == stepper.last_t[-1]
    # every contact node beyond its penetration limit: the next step is left to the run's
    # Python path (which rejects it and substeps, or stops with StateLimitError)
    idx, clearance, lim = stepper._hole
    stepper._hole = (idx, clearance, np.full_like(lim, -1.0))
    assert stepper.advance(new, 10) == (0, None)
    stepper._hole = (idx, clearance, lim)
    # a pending substep is left to the solver's step
    from dataclasses import replace
    assert not stepper.usable(replace(new, h=dt / 8))
    # a state without a cache (the run's start, after a checkpoint): the batch factorizes at the
    # predictor first, as the solver's step does; the same step to the last bit
    fresh = replace(new, cache=None)
    assert stepper.usable(fresh)
    m, b = stepper.advance(fresh, 3)
    py = prep.solver.step(prep.problem, fresh, dt)[0]
    assert m == 3 and stepper.n_fac[0] == 1
    np.testing.assert_array_equal(stepper.qf[0][prep.model.free], py.q)
    np.testing.assert_array_equal(stepper.vf[0][prep.model.free], py.v)


def test_six_by_six_block_factor_is_the_general_one_bit_for_bit():
    from drillstring.integrators.linalg import _bt_factor, _bt_factor6
    rng = np.random.default_rng(3)
    nb = 30
    D = rng.standard_normal((nb, 6, 6)) + 8.0 * np.eye(6)     # diagonally dominant: safe pivots
    L = rng.standard_normal((nb - 1, 6, 6))
    U = rng.standard_normal((nb - 1, 6, 6))
    a, b = _bt_factor(D, L, U), _bt_factor6(D, L, U)
    for x, y in zip(a[:3], b[:3]):
        np.testing.assert_array_equal(x, y.transpose(0, 2, 1))     # same operations in the same order (6×6: blocks kept transposed)
    assert a[3] == b[3]


def test_batches_with_a_pi_top_drive_and_a_ramped_hook_equal_the_python_path(tmp_path):
    # the other compiled point law (the PI top drive on the top's spin) and a prescribed axial
    # motion with an acceleration (the speed ramp: M_fp a_p enters every residual)
    sim = {**SIM, "duration": "0.09 s", "top_drive": {"model": "pi", "ramp_time": "0.5 s", "start_rotating": False},
           "axial": {"top": "position", "hook_speed": "0.2 m/s", "speed_ramp_time": "0.5 s"}}
    runs = []
    for batches in (True, False):
        rec = _Record()
        run_transient(short_well(sim), tmp_path / f"b{batches}.nc", observers=[rec], batches=batches)
        runs.append(rec)
        with xr.open_dataset(tmp_path / f"b{batches}.nc") as ds:
            summ = json.loads(ds.attrs["run_summary_json"])
        assert (summ["compiled_steps"] > 0.5 * summ["steps"]) == batches
    a, b = runs
    assert a.t == b.t and a.n_iter == b.n_iter
    np.testing.assert_allclose(np.array(a.q), np.array(b.q), rtol=1e-13, atol=1e-18)   # as above
    np.testing.assert_allclose(np.array(a.v), np.array(b.v), rtol=1e-13, atol=1e-16)
    with xr.open_dataset(tmp_path / "bTrue.nc") as x, xr.open_dataset(tmp_path / "bFalse.nc") as y:
        np.testing.assert_allclose(x["top_drive_torque"].values, y["top_drive_torque"].values, rtol=1e-13)
        assert np.ptp(x["top_drive_torque"].values) > 0     # the controller acted


def test_batches_refactorize_as_the_python_path(tmp_path):
    # a 50 mm unbalance at 3 ms steps: the string hits the wall, modified Newton contracts slowly
    # or a stale tangent raises ‖R‖, and the batches refactorize themselves (no Python step)
    sim = {**SIM, "unbalance": "50 mm", "dt": "3 ms"}
    runs, summ = [], []
    for batches in (True, False):
        rec = _Record()
        run_transient(short_well(sim), tmp_path / f"r{batches}.nc", observers=[rec], batches=batches)
        runs.append(rec)
        with xr.open_dataset(tmp_path / f"r{batches}.nc") as ds:
            summ.append(json.loads(ds.attrs["run_summary_json"]))
    # one step (t = 0.126 s) has a fresh tangent that raises ‖R‖: _attempt's line search, left to Python
    assert summ[0]["compiled_factorizations"] >= 5 and summ[0]["compiled_steps"] >= summ[0]["steps"] - 2
    assert summ[0]["rejected_substeps"] == 0
    assert summ[0]["factorizations"] == summ[1]["factorizations"]
    a, b = runs
    assert a.t == b.t and a.n_iter == b.n_iter
    np.testing.assert_allclose(np.array(a.q), np.array(b.q), rtol=1e-13, atol=1e-18)   # as above
    np.testing.assert_allclose(np.array(a.v), np.array(b.v), rtol=1e-13, atol=1e-16)
    with xr.open_dataset(tmp_path / "rTrue.nc") as x, xr.open_dataset(tmp_path / "rFalse.nc") as y:
        for name in ("wob", "tob", "newton_iterations"):
            if name in x:
                np.testing.assert_array_equal(x[name].values, y[name].values, err_msg=name)


def test_compiled_refactorization_is_the_solvers_bit_for_bit():
    # run_steps refactorizes itself where _attempt calls factorize: the same iteration matrix
    # (constant blocks, tangent kernel, the bit's and top drive's Jacobians) and block LU
    from drillstring.integrators.linalg import Factorization
    from drillstring.transient.fused import _refactor
    sim = {**SIM, "top_drive": {"model": "pi", "ramp_time": "0.5 s", "start_rotating": False}}
    prep = prepare(short_well(sim))
    dt = prep.spec.dt
    state = prep.solver.init(prep.problem, 0.0, prep.q0, prep.v0)
    for _ in range(3):
        state = prep.solver.step(prep.problem, state, dt)[0]
    stepper = batch_stepper(prep, dt)
    sv = prep.solver
    t = state.t + dt
    qf, vf, _ = prep.model.expand(state.q + 1e-7, t, state.v + 1e-4)
    q, v = qf[prep.model.free], vf[prep.model.free]
    cM = (1.0 - sv.alpha_m) / (sv.beta * dt * dt)
    py = Factorization(prep.problem.iteration_matrix(t, q, v, cM, stepper._cC, stepper._cK), tag=dt)
    kind, dofs, par = stepper.kind, stepper.dofs, np.zeros_like(stepper._PAR[0])
    for i, term in enumerate(stepper.hook.terms):
        p = term.compiled_law(t)[2]
        par[i, :len(p)] = p
    assert sorted(kind) == [1, 2]             # both point laws' Jacobians enter
    G, H, Pinv, ok = _refactor(qf, vf, stepper._tan, kind, dofs, par, stepper.red, stepper._cK, stepper._cC)
    assert ok and py._kind == "block"
    for x, y in zip((G, H, Pinv), py._lu[:3]):
        np.testing.assert_array_equal(x, y)   # same operations in the same order
