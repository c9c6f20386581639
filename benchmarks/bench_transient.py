"""Benchmark of the transient FE run: the Jinqian 511-7-H1 case (seed 000), dt = 1.5 ms.

    PYTHONPATH=src python benchmarks/bench_transient.py [--duration 10] [--no-profile] [--repeat 3]
    python benchmarks/bench_transient.py --save-reference ref.npz      # states of the first 1000 steps
    python benchmarks/bench_transient.py --compare-reference ref.npz   # this code's against them

Prints the mesh size, the time to prepare (mesh + static equilibrium), the real-time factor
(simulated seconds per wall second) of the whole ``run_transient`` call (results file created,
written and closed) and of its time-stepping loop alone, the cost per step and per Newton
iteration, the share of the model's residual / tangent evaluations, and a cProfile summary of
where the time goes. Runs on one core (set OMP/MKL/OPENBLAS threads to 1 before numpy loads).
``--repeat N`` runs N times and reports each and the best: shared machines are noisy (±10 %
from run to run here), and the best run is the one least disturbed.
"""
from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import cProfile  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import pstats  # noqa: E402
import resource  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from numba import njit  # noqa: E402

from drillstring.case import load_case  # noqa: E402
from drillstring.transient import prepare, run_transient  # noqa: E402
from drillstring.integrators.linalg import Factorization, _bt_factor6, _bt_solve6  # noqa: E402
from drillstring.transient.build import mesh_of  # noqa: E402
from drillstring.fem.kernels import forces_workspace  # noqa: E402
from drillstring.transient.fused import _balance_into, _refactor  # noqa: E402
from drillstring.transient.observe import Observer  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "examples" / "jinqian_511_7_h1" / "case.toml"


def bench_case(duration, dt, elements=None):
    """The Jinqian case with the benchmark's [simulation] table; ``elements``: about that many
    elements (every element length of the case's mesh scaled by one factor)."""
    sim = {"run": "drilling", "duration": duration, "dt": dt, "unbalance": "2 mm",
           "monitor": {"md": [1360, 1730, 1900, 2330, 2690]}, "output": {"snapshot_interval": "0.5 s"}}
    case = load_case(CASE).replace(simulation=sim)
    if elements:
        f = 1.0
        for _ in range(6):     # the count is not quite proportional (zone ends, BHA components)
            ms = case.mesh
            mesh = {"element_length": ms.element_length * f, "bha_element_length": ms.bha_element_length * f,
                    "zone": [{"md_top": z.md_top, "md_bottom": z.md_bottom, "element_length": z.element_length * f}
                             for z in ms.zone]}
            trial = case.replace(mesh=mesh)
            n = mesh_of(trial).n_nodes - 1
            if abs(n - elements) <= 0.02 * elements:
                return trial
            f *= n / elements
        return trial
    return case


class Recorder(Observer):
    """Keeps the full q and v of every ``every``-th accepted step (the reference comparison's samples)."""

    name = "reference_recorder"

    def __init__(self, every=1):
        self.t, self.q, self.v, self.every = [], [], [], int(every)

    def step(self, s, writer):
        if s.k % self.every == 0:
            self.t.append(s.t)
            self.q.append(s.qf.copy())
            self.v.append(s.vf.copy())


def recorded_states(n_steps, dt, every=1, batches=True):
    """(t, q, v) (m,), (m, 6 nn) of every ``every``-th of the first ``n_steps`` accepted steps of the benchmark run."""
    case = bench_case(n_steps * dt, dt)
    rec = Recorder(every)
    with tempfile.TemporaryDirectory() as tmp:
        run_transient(case, Path(tmp) / "ref.nc", observers=[rec], **({} if batches else {"batches": False}))
    return np.array(rec.t), np.array(rec.q), np.array(rec.v)


def reference(args) -> None:
    """--save-reference / --compare-reference: the states of the first --reference-steps steps."""
    t, q, v = recorded_states(args.reference_steps, args.dt, args.reference_every, not args.no_batches)
    if args.save_reference:
        np.savez_compressed(args.save_reference, t=t, q=q, v=v, dt=args.dt)
        print(f"saved the states of {len(t)} steps (t = {t[0]:.4g}..{t[-1]:.4g} s) to {args.save_reference}")
        return
    ref = np.load(args.compare_reference)
    n = min(len(t), len(ref["t"]))
    if n < len(ref["t"]):
        print(f"note: comparing the first {n} of the reference's {len(ref['t'])} steps")
    worst = {}
    for name in ("q", "v"):
        a, b = locals()[name][:n], ref[name][:n]
        # relative to the largest entry of each DOF kind (u, v, w, θx, θy, θz) in each step: the
        # lateral DOFs measured against lateral motion, not against the spin angle
        a6, b6 = a.reshape(n, -1, 6), b.reshape(n, -1, 6)
        scale = np.maximum(np.abs(b6).max(axis=1), 1e-300)
        dev = (np.abs(a6 - b6).max(axis=1) / scale).max(axis=1)
        kk = np.arange(1, n + 1) * args.reference_every
        k = int(np.argmax(dev))
        worst[name] = float(dev[k])
        marks = [j for j in (99, 499, 999, 1999, 3999) if j < n - 1] + [n - 1]
        print(f"{name}: max deviation {dev[k]:.3e} relative (step {kk[k]}, t = {ref['t'][k]:.4f} s); at steps "
              + ", ".join(f"{kk[j]}: {dev[j]:.2e}" for j in marks))
    ok = max(worst.values()) <= 1e-10
    print(f"{'EQUAL' if ok else 'DIFFERENT'} to the reference to 1e-10 relative over {n} steps")
    raise SystemExit(0 if ok else 1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=10.0, help="simulated time (s)")
    ap.add_argument("--dt", type=float, default=1.5e-3)
    ap.add_argument("--no-profile", action="store_true")
    ap.add_argument("--repeat", type=int, default=1, help="runs (without the profiler after the first)")
    ap.add_argument("--elements", type=int, nargs="*", help="also the cost per step at about these element counts")
    ap.add_argument("--memory", action="store_true", help="sample the resident memory along the run (slope)")
    ap.add_argument("--save-reference", metavar="FILE", help="save the states of the first steps (.npz)")
    ap.add_argument("--compare-reference", metavar="FILE", help="compare this code's first steps to FILE")
    ap.add_argument("--reference-steps", type=int, default=1000)
    ap.add_argument("--reference-every", type=int, default=1, help="keep every N-th step's state (long runs)")
    ap.add_argument("--no-batches", action="store_true",
                    help="every step through the solver's Python step (the path the compiled batches repeat)")
    args = ap.parse_args()
    if args.save_reference or args.compare_reference:
        return reference(args)
    if args.elements:
        return scaling(args)
    runs = []
    for k in range(max(1, args.repeat)):
        res = run_once(args, profile=not args.no_profile and k == 0, verbose=k == 0)
        runs.append(res)
        print(f"run {k + 1}: real-time factor {res['rtf']:.2f}x ({res['rtf_loop']:.2f}x in the stepping loop), "
              f"{res['ms_step']:.3f} ms per step, {res['solves_per_step_cost']:.2f} banded solves' worth per step "
              f"(one solve {res['t_solve'] * 1e6:.1f} µs), {res['solves_per_step_cpu']:.2f} in CPU time")
        print(f"run {k + 1}: {res['lapack_solves_per_step_cpu']:.2f} LAPACK banded solves (dgbtrs) per step in CPU time "
              f"(one {res['c_lapack'] * 1e6:.1f} µs CPU)")
    if args.repeat > 1:
        med = {k: float(np.median([r[k] for r in runs])) for k in runs[0]}
        print(f"median of {args.repeat}: real-time factor {med['rtf']:.2f}x ({med['rtf_loop']:.2f}x in the stepping "
              f"loop), {med['ms_step']:.3f} ms per step, {med['solves_per_step_cost']:.2f} solves' worth per step, "
              f"{med['solves_per_step_cpu']:.2f} in CPU time")
        print(f"median of {args.repeat}: {med['lapack_solves_per_step_cpu']:.2f} LAPACK banded solves (dgbtrs) per step "
              f"in CPU time")


def _median_time(f, n=200):
    """Median wall time (s) of n calls of f() (after one warm-up call)."""
    f()
    ts = np.empty(n)
    for i in range(n):
        t0 = time.perf_counter()
        f()
        ts[i] = time.perf_counter() - t0
    return float(np.median(ts))


def _cpu_time(f, n=200, blocks=5):
    """CPU time (s) per call of f(), the median of ``blocks`` blocks of n calls (process time is
    not inflated by waiting for a core on a shared machine; its resolution needs the blocks)."""
    f()
    ts = []
    for _ in range(blocks):
        c0 = time.process_time()
        for _ in range(n):
            f()
        ts.append((time.process_time() - c0) / n)
    return float(np.median(ts))


@njit
def _solve_loop(n, G, H, Pinv, index, b):
    """n block solves in one compiled call (what the stepping loop pays: no Python between them)."""
    s = 0.0
    for _ in range(n):
        s += _bt_solve6(G, H, Pinv, index, b)[0]
    return s


def banded_lapack(S):
    """LAPACK's banded LU (dgbtrf, partial pivoting) of the sparse matrix S in band storage,
    kl and ku its lower and upper bandwidths: (lu, piv, kl, ku)."""
    from scipy.linalg.lapack import dgbtrf
    A = S.tocoo()
    A.sum_duplicates()
    kl, ku = int(max(0, (A.row - A.col).max())), int(max(0, (A.col - A.row).max()))
    ab = np.zeros((2 * kl + ku + 1, A.shape[0]), order="F")    # kl more rows for the pivoting's fill
    ab[kl + ku + A.row - A.col, A.col] = A.data
    lu, piv, info = dgbtrf(ab, kl, ku)
    if info != 0:
        raise RuntimeError(f"dgbtrf: info = {info}")
    return lu, piv, kl, ku


def _lapack_solver():
    """LAPACK's dgbtrs called from compiled code (scipy's cython_lapack entry, Fortran calling
    convention: every argument by reference), so that the unit is LAPACK's own cost without a
    Python call per solve: ``loop(n, lu, piv, b, x)`` solves n times (x = b, then dgbtrs on x)."""
    import ctypes

    from numba import njit
    from numba.extending import get_cython_function_address
    ptr = ctypes.c_void_p
    fn = ctypes.CFUNCTYPE(None, *([ptr] * 11))(get_cython_function_address("scipy.linalg.cython_lapack", "dgbtrs"))

    @njit
    def loop(n, lu, piv, b, x, ints, trans):
        # ints: n, kl, ku, nrhs, ldab, ldb, info (int32, Fortran INTEGER)
        for _ in range(n):
            x[:] = b
            fn(trans.ctypes.data, ints[0:].ctypes.data, ints[1:].ctypes.data, ints[2:].ctypes.data,
               ints[3:].ctypes.data, lu.ctypes.data, ints[4:].ctypes.data, piv.ctypes.data, x.ctypes.data,
               ints[5:].ctypes.data, ints[6:].ctypes.data)
        return ints[6]
    return loop


def _interleaved(fns, blocks):
    """Per function f of ``fns`` = [(f, n), ...] (f(n) runs n calls): (median wall s, median CPU s,
    CPU interquartile range / median) per call over ``blocks`` blocks, the functions taking turns
    block by block (a slow spell of a shared machine falls on all of them alike); one warm-up
    block each first (compiled code, the factorization's memory in cache)."""
    for f, n in fns:
        f(n)
    wall, cpu = [[] for _ in fns], [[] for _ in fns]
    for _ in range(blocks):
        for k, (f, n) in enumerate(fns):
            t0, c0 = time.perf_counter(), time.process_time()
            f(n)
            c1, t1 = time.process_time(), time.perf_counter()
            wall[k].append((t1 - t0) / n)
            cpu[k].append((c1 - c0) / n)
    out = []
    for w, c in zip(wall, cpu):
        q1, med, q3 = np.percentile(c, [25, 50, 75])
        out.append((float(np.median(w)), float(med), float((q3 - q1) / med)))
    return out


def solve_units(prep, q, v, blocks=25):
    """The two units of the cost per step, at the state (q, v) (free DOFs) of this model: one
    solve of the iteration matrix by our block LU (``Factorization.solve``; in a compiled loop
    for the block kind) and one by LAPACK's banded solve (dgbtrs of dgbtrf's LU of the same
    matrix, kl = ku = its bandwidth, called from compiled code as the block solve is), timed in
    interleaved blocks. Returns {"ours": (wall, cpu, iqr), "lapack": (wall, cpu, iqr), "kl", "ku"}."""
    from scipy.linalg.lapack import dgbtrs
    pb, solver = prep.problem, prep.solver
    h = prep.spec.dt
    am, af, beta, gamma = solver.alpha_m, solver.alpha_f, solver.beta, solver.gamma
    cM, cC, cK = (1 - am) / (beta * h * h), (1 - af) * gamma / (beta * h), 1 - af
    A = pb.iteration_matrix(0.5, q, v, cM, cC, cK)
    fact = Factorization(A)
    b = np.random.default_rng(0).standard_normal(q.size)
    if fact._kind == "block" and fact._lu[2].shape[1] == 6:
        G, H, Pinv, index = fact._lu
        ours = (lambda n: _solve_loop(n, G, H, Pinv, index, b), 200)
    else:
        ours = (lambda n: [fact.solve(b) for _ in range(n)], 200)
    S = A.tocsc() if hasattr(A, "tocsc") else A
    lu, piv, kl, ku = banded_lapack(S)
    x_lapack, info = dgbtrs(lu, kl, ku, b, piv)
    x_ours = fact.solve(b)
    # the same system: the two solutions agree to round-off (else the unit would time another one)
    if info != 0 or np.abs(x_lapack - x_ours).max() > 1e-8 * np.abs(x_ours).max():
        raise RuntimeError("LAPACK's banded solve and the block solve disagree")
    # the timed LAPACK solve: dgbtrs from compiled code (no Python call per solve), checked to
    # give scipy's answer bit for bit
    loop = _lapack_solver()
    lu_f = np.asfortranarray(lu)
    piv_f = np.ascontiguousarray(piv + 1, dtype=np.int32)        # scipy returns 0-based pivots
    ints = np.array([lu.shape[1], kl, ku, 1, lu.shape[0], lu.shape[1], 0], dtype=np.int32)
    trans = np.frombuffer(b"N", dtype=np.uint8).copy()
    x_c = np.empty_like(b)
    if loop(1, lu_f, piv_f, b, x_c, ints, trans) != 0 or not np.array_equal(x_c, x_lapack):
        raise RuntimeError("the compiled dgbtrs call does not reproduce scipy's")
    lapack = (lambda n: loop(n, lu_f, piv_f, b, x_c, ints, trans), 200)
    (w_o, c_o, r_o), (w_l, c_l, r_l) = _interleaved([ours, lapack], blocks)
    return {"ours": (w_o, c_o, r_o), "lapack": (w_l, c_l, r_l), "kl": kl, "ku": ku, "blocks": blocks}


@njit
def _iterate_loop(n, x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, pdof, pq, pv, pa, red_idx, kind, dofs, par, md,
                  red, full, fc, Fn, ws):
    """n residuals as the compiled batches pay them (fused._balance_into into arrays allocated
    once, as run_steps does); returns the sum of the norms (kept, so nothing is optimized away)."""
    s = 0.0
    for _ in range(n):
        s += _balance_into(x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, pdof, pq, pv, pa, red_idx, kind, dofs,
                           par, md, red, full, fc, Fn, ws)[0]
    return s


def residual_timer(prep, q, v, t=0.5):
    """A callable f(k) evaluating k residuals at the state (q, v) (free DOFs) the way the stepping
    loop does: the compiled batches' evaluation into preallocated arrays where the model has the
    fused path (its Python hook, ``balance``, allocates and boxes its results: 30-40 % more per
    call, which the batches do not pay), else the model's residual through Python."""
    pb, solver = prep.problem, prep.solver
    h = prep.spec.dt
    am, af, beta, gamma = solver.alpha_m, solver.alpha_f, solver.beta, solver.gamma
    z = np.zeros(q.size)
    x = 1e-6 * np.random.default_rng(0).standard_normal(q.size)
    bal = pb._balance
    if bal is None:
        def f(k):
            for _ in range(k):
                prep.model.residual_inertia(t, q, v, z)
        return f
    pq, pv, pa = bal._at(t)
    md = prep.model.kernel_args
    nf, nc = md.grav.shape[0], md.cidx.shape[0]
    bufs = (np.empty((6, q.size)), np.empty((3, nf)), np.empty((nc, 4)), np.empty(nc), forces_workspace(md, nf, True))
    args = (x, z, q, v, beta * h * h, gamma * h, z, z, 1.0 - am, 1.0 - af, bal.pdof, pq, pv, pa, bal.red, bal.kind,
            bal.dofs, bal.par, md, *bufs)
    return lambda k: _iterate_loop(k, *args)


def unit_costs(prep, q, v):
    """Median times (s) of one banded solve, one residual (the Newton iterate's whole compiled
    evaluation) and one tangent + factorization, at the state (q, v) (free DOFs) of this model;
    the solve (ours and LAPACK's) from :func:`solve_units`."""
    pb, solver = prep.problem, prep.solver
    h = prep.spec.dt
    am, af, beta, gamma = solver.alpha_m, solver.alpha_f, solver.beta, solver.gamma
    cM, cC, cK = (1 - am) / (beta * h * h), (1 - af) * gamma / (beta * h), 1 - af
    t = 0.5

    def factor():
        return Factorization(pb.iteration_matrix(t, q, v, cM, cC, cK))

    units = solve_units(prep, q, v)
    t_solve, c_solve = units["ours"][:2]
    res = residual_timer(prep, q, v, t)
    t_res = _median_time(lambda: res(10), 20) / 10
    if pb._balance is not None:     # as the compiled batches refactorize
        args = _refactor_args(prep, q, v, t)
        t_fac = _median_time(lambda: _refactor_loop(5, *args), 10) / 5
    else:
        t_fac = _median_time(factor, 50)
    return t_solve, t_res, t_fac, c_solve, units


def unit_cpu_costs(prep, q, v):
    """CPU time (s) of one residual (:func:`residual_timer`) and one tangent + factorization at
    the state (q, v), each as the stepping loop pays it: with the fused path, the compiled
    refactorization of the batches (:func:`unit_cpu_parts`), else the Python path's."""
    pb, solver = prep.problem, prep.solver
    if pb._balance is not None:
        c_res, c_tan, c_lu, _ = unit_cpu_parts(prep, q, v)
        return c_res, c_tan + c_lu
    h = prep.spec.dt
    am, af, beta, gamma = solver.alpha_m, solver.alpha_f, solver.beta, solver.gamma
    cM, cC, cK = (1 - am) / (beta * h * h), (1 - af) * gamma / (beta * h), 1 - af
    res = residual_timer(prep, q, v)
    c_res = _cpu_time(lambda: res(100), 1, 9) / 100
    c_fac = _cpu_time(lambda: Factorization(pb.iteration_matrix(0.5, q, v, cM, cC, cK)), 20, 7)
    return c_res, c_fac


class _Final(Observer):
    """Keeps the last accepted state (free DOFs) for the unit costs."""

    name = "bench_final"

    def __init__(self, model):
        self.model, self.qf, self.vf = model, None, None

    def step(self, s, writer):
        self.qf, self.vf = s.qf, s.vf

    def state(self):
        f = self.model.free
        return self.qf[f].copy(), self.vf[f].copy()


def _rss_mib():
    """Resident memory now (MiB), from /proc (ru_maxrss is the peak, not the current size)."""
    try:
        with open("/proc/self/statm") as fh:
            return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except OSError:
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def run_once(args, profile, verbose, elements=None, observers=()):
    """One benchmark run; returns its figures (dict); ``observers``: more observers of the run."""
    case = bench_case(args.duration, args.dt, elements)
    t0 = time.perf_counter()
    prep = prepare(case)
    t_prep = time.perf_counter() - t0
    if verbose:
        print(f"case: {case.name}; {prep.model.n_nodes} nodes, {prep.model.n_elements} elements, "
              f"{prep.model.n} unknowns; dt = {args.dt * 1e3:g} ms, {args.duration:g} s simulated")
        print(f"prepare (mesh, static equilibrium, models): {t_prep:.2f} s")
    final = _Final(prep.model)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.nc"
        prof = cProfile.Profile()
        rss = []     # (simulated t, resident MiB, traced MiB) as the run goes: flat if nothing accumulates

        def progress(info):
            traced_now = tracemalloc.get_traced_memory()[0] / 2**20 if tracemalloc.is_tracing() else np.nan
            rss.append((info["t"], _rss_mib(), traced_now))

        kw = {"batches": False} if args.no_batches else {}   # (the code before the batches has no such argument)
        if args.memory:
            tracemalloc.start()
        t0, c0 = time.perf_counter(), time.process_time()
        if not profile:
            run_transient(case, out, prepared=prep, progress=progress, observers=[final, *observers], **kw)
        else:
            prof.enable()
            run_transient(case, out, prepared=prep, progress=progress, observers=[final], **kw)
            prof.disable()
        wall, call_cpu = time.perf_counter() - t0, time.process_time() - c0
        traced = tracemalloc.get_traced_memory() if args.memory else None
        if args.memory:
            tracemalloc.stop()
        with xr.open_dataset(out) as ds:
            summ = json.loads(ds.attrs["run_summary_json"])
    steps = summ["steps"]
    nit = summ["newton_iterations"]
    nfac = summ["factorizations"]
    pb = prep.problem
    loop = args.duration / summ["real_time_factor"]     # wall time of the stepping loop (s)
    t_solve, t_res, t_fac, c_solve, units = unit_costs(prep, *final.state())
    c_lapack = units["lapack"][1]
    res = {"rtf": args.duration / wall, "rtf_loop": summ["real_time_factor"], "ms_step": loop / steps * 1e3,
           "ms_step_call": wall / steps * 1e3, "t_solve": t_solve,
           "solves_per_step_cost": loop / steps / t_solve, "newton_per_step": nit / steps,
           "solves_per_step_cpu": summ["loop_cpu_s"] / steps / c_solve, "c_lapack": c_lapack,
           "lapack_solves_per_step_cpu": summ["loop_cpu_s"] / steps / c_lapack}
    if elements:     # what --elements' table reads besides (counts per step, the run's state)
        res.update(steps=steps, fac_per_step=nfac / steps, c_solve=c_solve,
                   res_per_step=(pb.n_force + summ.get("compiled_residuals", 0)) / steps,
                   loop_cpu_step=summ["loop_cpu_s"] / steps, obs_cpu_step=(summ.get("observer_cpu_s") or 0.0) / steps,
                   prep=prep, state=final.state())
    if not verbose:
        return res
    per = loop / steps
    n_res = (pb.n_force + summ.get("compiled_residuals", 0)) / steps
    print(f"wall {wall:.2f} s for {steps} steps: real-time factor {args.duration / wall:.2f}x, "
          f"{summ['real_time_factor']:.2f}x in the stepping loop ({'with' if profile else 'without'} the profiler)")
    print(f"per step: {per * 1e3:.3f} ms in the stepping loop ({wall / steps * 1e3:.3f} ms for the whole call); "
          f"Newton iterations {nit / steps:.3f}, factorizations {nfac / steps:.4f}, banded solves {nit / steps:.3f}, "
          f"residuals {n_res:.3f}; {summ['rejected_substeps']:.0f} rejected substeps; "
          f"{summ.get('compiled_steps', 0) / steps * 100:.1f} % of the steps in compiled batches")
    print(f"units timed in this run (median): one banded solve of the {prep.model.n} unknowns {t_solve * 1e6:.1f} µs, "
          f"one residual {t_res * 1e6:.1f} µs ({t_res / t_solve:.2f} solves), one tangent + factorization "
          f"{t_fac * 1e6:.1f} µs ({t_fac / t_solve:.2f} solves)")
    print(f"COST PER STEP: {per / t_solve:.2f} banded solves in the stepping loop "
          f"({wall / steps / t_solve:.2f} for the whole call); real-time factor {summ['real_time_factor']:.2f}x")
    print(f"COST PER STEP in CPU time: {summ['loop_cpu_s'] / steps / c_solve:.2f} banded solves "
          f"(loop {summ['loop_cpu_s'] / steps * 1e6:.0f} µs CPU per step, one solve {c_solve * 1e6:.1f} µs CPU)")
    kl, ku, nbk = units["kl"], units["ku"], units["blocks"]
    print(f"COST PER STEP in LAPACK banded solves (dgbtrs of the same {prep.model.n} unknowns, kl = {kl}, ku = {ku}; "
          f"CPU time): {summ['loop_cpu_s'] / steps / c_lapack:.2f} (one LAPACK solve {c_lapack * 1e6:.1f} µs CPU, "
          f"our block solve {c_solve * 1e6:.1f} µs CPU = {c_solve / c_lapack:.3f} of it; medians of {nbk} interleaved "
          f"blocks, interquartile range {units['lapack'][2] * 100:.1f} % and {units['ours'][2] * 100:.1f} %)")
    if "python_step_cpu_s" in summ:    # CPU pieces of the loop (run_transient's summary) and the call
        c_res, c_fac = unit_cpu_costs(prep, *final.state())
        cpu = [("residuals", n_res * c_res), ("solves", nit / steps * c_solve),
               ("tangent + factorization", nfac / steps * c_fac)]
        loop_cpu = summ["loop_cpu_s"] / steps
        measured = [("observers", summ["observer_cpu_s"] / steps),
                    (f"Python steps ({summ['python_steps']})", summ["python_step_cpu_s"] / steps)]
        rest_cpu = loop_cpu - sum(v for _, v in cpu) - sum(v for _, v in measured)
        print("CPU breakdown per step (µs | solves; units timed alone: residual "
              f"{c_res * 1e6:.1f} µs, tangent + factorization {c_fac * 1e6:.0f} µs): "
              + ", ".join(f"{k} {v * 1e6:.0f} | {v / c_solve:.2f}" for k, v in cpu + measured)
              + f", rest {rest_cpu * 1e6:.0f} | {rest_cpu / c_solve:.2f}; the batches "
              f"{summ['batch_cpu_s'] / steps * 1e6:.0f} µs per step in all")
        print(f"whole call in CPU time: {call_cpu / steps * 1e6:.0f} µs per step, {call_cpu - summ['loop_cpu_s']:.3f} s "
              f"outside the loop (results file, writer, start); real-time factor by CPU time: loop "
              f"{args.duration / summ['loop_cpu_s']:.2f}x, whole call {args.duration / call_cpu:.2f}x")
    obs = summ.get("observer_wall_s") or 0.0
    parts = [("residuals", n_res * t_res), ("solves", nit / steps * t_solve), ("tangent + factorization", nfac / steps * t_fac),
             ("observers", obs / steps)]
    rest = per - sum(v for _, v in parts)
    print("breakdown per step (µs | solves): " + ", ".join(f"{k} {v * 1e6:.0f} | {v / t_solve:.2f}" for k, v in parts)
          + f", rest (Python of the integrator and loop, file) {rest * 1e6:.0f} | {rest / t_solve:.2f}")
    if summ.get("observer_cpu_s") is not None:   # CPU time: not inflated by other processes on a shared machine
        print(f"observers (CPU time): {summ['observer_cpu_s'] / steps * 1e3:.3f} ms per step, "
              f"{summ['observer_cpu_s'] / summ['loop_cpu_s'] * 100:.1f} % of the stepping loop's CPU time; "
              f"the loop's CPU time {summ['loop_cpu_s'] / steps * 1e3:.3f} ms per step "
              f"({summ['loop_cpu_s'] / loop * 100:.0f} % of its wall time: the rest waited for a core)")
    if len(rss) >= 4:
        t_s, m_s, tr_s = np.array(rss).T
        at = [min(int(q * len(t_s)), len(t_s) - 1) for q in (0.0, 0.1, 0.25, 0.5, 0.75, 1.0)]
        print("resident memory (MiB at simulated s): " + ", ".join(f"{m_s[i]:.1f} at {t_s[i]:.1f}" for i in at)
              + ("" if np.isnan(tr_s).all() else "; tracemalloc: " + ", ".join(f"{tr_s[i]:.2f} at {t_s[i]:.1f}"
                                                                            for i in at)))
        # after the warm-up: the writer's two row buffers are filled by the second checkpoint
        # (output.ResultWriter), the compiled code is loaded in the first batch
        warm = 2 * prep.spec.output.checkpoint_interval
        for label, sel in ((f"after the warm-up (t >= {warm:g} s)", t_s >= warm), ("over the second half",
                                                                                   t_s >= 0.5 * t_s[-1])):
            if sel.sum() >= 3 and np.ptp(t_s[sel]) > 0:
                slope = np.polyfit(t_s[sel], m_s[sel], 1)[0]
                tr = "" if np.isnan(tr_s).all() else f", tracemalloc {np.polyfit(t_s[sel], tr_s[sel], 1)[0]:+.4f}"
                print(f"memory slope {label}: resident {slope:+.4f} MiB per simulated s{tr}")
    if traced is not None:
        print(f"tracemalloc: {traced[0] / 2**20:.2f} MiB held at the end, peak {traced[1] / 2**20:.2f} MiB")
    if profile:
        s = io.StringIO()
        pstats.Stats(prof, stream=s).sort_stats("tottime").print_stats(18)
        print("\ncProfile, sorted by own time (top 18):")
        print("\n".join(s.getvalue().splitlines()[4:]))
    return res


class _Iterations(Observer):
    """Histogram of the Newton iterations per accepted step (a batch in one bincount)."""

    name = "bench_iterations"

    def __init__(self):
        self.counts = np.zeros(32, np.int64)

    def step(self, s, writer):
        self.counts[min(int(s.n_iter), 31)] += 1

    def observe_batch(self, b, writer):
        self.counts += np.bincount(np.minimum(np.asarray(b.n_iter, np.int64), 31), minlength=32)


@njit
def _refactor_loop(n, qf, vf, tan, kind, dofs, par, red, cK, cC):
    """n refactorizations as the compiled stepping loop pays them (fused._refactor: the constant
    blocks copied, the tangent, the point laws' entries, the finiteness checks, the block LU)."""
    ok = True
    for _ in range(n):
        ok &= _refactor(qf, vf, tan, kind, dofs, par, red, cK, cC)[3]
    return ok


@njit
def _factor_loop(n, D, L, U):
    for _ in range(n):
        _bt_factor6(D, L, U)


def _refactor_args(prep, q, v, t=0.5):
    """The arguments of :func:`_refactor_loop` at the state (q, v) (free DOFs) of a model with
    the fused path: the refactorization as the compiled batches call it."""
    pb, solver, m = prep.problem, prep.solver, prep.model
    h = prep.spec.dt
    am, af, beta, gamma = solver.alpha_m, solver.alpha_f, solver.beta, solver.gamma
    cM, cC, cK = (1 - am) / (beta * h * h), (1 - af) * gamma / (beta * h), 1 - af
    bal = pb._balance
    bal._at(t)
    qf, vf, _ = m.expand(q, t, v)
    none = np.zeros(0)
    tan = (m._tangent_args(none, none, True, 1.0)[2:], m._tangent_node_args(True), m._fr,
           *m._constant_blocks(cM, cC, cK))
    args = (qf, vf, tan, bal.kind, bal.dofs, bal.par, bal.red, float(cK), float(cC))
    if not _refactor_loop(1, *args):
        raise RuntimeError("the state's iteration matrix does not factorize in blocks")
    return args


def unit_cpu_parts(prep, q, v):
    """CPU time (s) of one residual (the Newton iterate's compiled evaluation, as the batches pay
    it: :func:`residual_timer`), one tangent (the iteration matrix's node blocks: the
    refactorization of the compiled loop, ``fused._refactor``, less its block LU) and one block
    LU of it, at the state (q, v), all in compiled loops; and the working set (bytes) of the
    residual's data (with q, v, a, f), the tangent's (K_G, G in node frames, ∂P/∂q, the blocks)
    and the factorization's."""
    m = prep.model
    res = residual_timer(prep, q, v)
    c_res = _cpu_time(lambda: res(100), 1, 9) / 100
    args = _refactor_args(prep, q, v)
    tan = args[2]
    D, L, U = (B.copy() for B in tan[3:])
    c_ref = _cpu_time(lambda: _refactor_loop(10, *args), 1, 9) / 10
    c_fac = _cpu_time(lambda: _factor_loop(10, D, L, U), 1, 9) / 10
    md = m.kernel_args
    ws_res = sum(a.nbytes for a in md if isinstance(a, np.ndarray)) + 4 * 3 * m.n_nodes * 6 * 8
    ws_tan = m.KGn.nbytes + m.Gn.nbytes + m.axial_row.nbytes + 3 * 36 * 8 * m.n_nodes
    ws_fac = 3 * 36 * 8 * m.n_nodes
    return c_res, c_ref - c_fac, c_fac, (ws_res, ws_tan, ws_fac)


def scaling(args):
    """--elements: cost per step against the element count (same run, mesh scaled): per mesh the
    cost per step, the counts per step (Newton iterations with their histogram, residuals,
    factorizations, observers), each evaluation's CPU cost alone and per element, and the step's
    CPU split into them, so that the part that grows faster than the elements shows."""
    warm = argparse.Namespace(**{**vars(args), "duration": 0.05, "memory": False})
    run_once(warm, profile=False, verbose=False)     # the compiled code loaded before the first row
    rows = []
    for ne in args.elements:
        case = bench_case(args.duration, args.dt, ne)
        n_el = mesh_of(case).n_nodes - 1
        hist = _Iterations()
        r = run_once(args, profile=False, verbose=False, elements=ne, observers=[hist])
        c_res, c_tan, c_fac, ws = unit_cpu_parts(r["prep"], *r["state"])
        r.update(n_el=n_el, hist=hist.counts.copy(), c_res=c_res, c_tan=c_tan, c_fac=c_fac, ws=ws)
        del r["prep"], r["state"]
        rows.append(r)
    print(f"{'elements':>8} {'unknowns':>8} {'ms/step':>8} {'solve µs':>9} {'solves/step':>11} {'µs/element':>10} "
          f"{'Newton/step':>11} {'solves/step (CPU)':>17}")
    for r in rows:
        n_el = r["n_el"]
        print(f"{n_el:8d} {6 * (n_el + 1):8d} {r['ms_step']:8.3f} {r['t_solve'] * 1e6:9.1f} "
              f"{r['solves_per_step_cost']:11.2f} {r['ms_step'] * 1e3 / n_el:10.3f} {r['newton_per_step']:11.3f} "
              f"{r['solves_per_step_cpu']:17.2f}")
    print("\ncounts per step (Newton iterations: histogram of the steps by their iteration count)")
    print(f"{'elements':>8} {'Newton':>7} {'residuals':>9} {'factoriz.':>9} {'observers µs':>12}  histogram 1/2/3/4/5+")
    for r in rows:
        h = r["hist"]
        print(f"{r['n_el']:8d} {r['newton_per_step']:7.3f} {r['res_per_step']:9.3f} {r['fac_per_step']:9.4f} "
              f"{r['obs_cpu_step'] * 1e6:12.1f}  " + "/".join(str(int(x)) for x in (*h[1:5], h[5:].sum())))
    print("\none evaluation, CPU µs (ns per element); working set MB (residual data / tangent data / factorization; "
          "L2 2 MB per core here)")
    print(f"{'elements':>8} {'residual':>16} {'solve':>16} {'tangent':>16} {'factorization':>16}  working set")
    for r in rows:
        ne = r["n_el"]
        cells = [f"{c * 1e6:7.1f} ({c * 1e9 / ne:5.0f})" for c in (r["c_res"], r["c_solve"], r["c_tan"], r["c_fac"])]
        print(f"{ne:8d} " + " ".join(f"{c:>16}" for c in cells) + "  " + " / ".join(f"{w / 2**20:.2f}" for w in r["ws"]))
    print("\nCPU per step, µs (ns per element): counts per step × the costs alone; rest = the loop's CPU − the parts "
          "(the evaluations costing more inside the loop than alone, the loop's own work)")
    print(f"{'elements':>8} {'residuals':>14} {'solves':>14} {'tangent+fact.':>14} {'observers':>14} {'rest':>14} "
          f"{'loop':>14}")
    for r in rows:
        ne = r["n_el"]
        parts = [r["res_per_step"] * r["c_res"], r["newton_per_step"] * r["c_solve"],
                 r["fac_per_step"] * (r["c_tan"] + r["c_fac"]), r["obs_cpu_step"]]
        parts += [r["loop_cpu_step"] - sum(parts), r["loop_cpu_step"]]
        print(f"{ne:8d} " + " ".join(f"{f'{p * 1e6:6.1f} ({p * 1e9 / ne:4.0f})':>14}" for p in parts))
    r0 = rows[0]
    print(f"\nagainst the first mesh ({r0['n_el']} elements), per element: the loop's CPU per step, the residual's cost "
          "alone, the counts per step (the why: benchmarks/diag_scaling.py)")
    for r in rows:
        g = lambda k, per=True: (r[k] / r["n_el"]) / (r0[k] / r0["n_el"]) if per else r[k] / r0[k]  # noqa: E731
        print(f"{r['n_el']:8d}  loop ×{g('loop_cpu_step'):.2f}, residual ×{g('c_res'):.2f}, solve ×{g('c_solve'):.2f}, "
              f"residuals/step ×{g('res_per_step', False):.2f}, Newton/step ×{g('newton_per_step', False):.2f}, "
              f"factorizations/step ×{g('fac_per_step', False):.2f}")


if __name__ == "__main__":
    main()
