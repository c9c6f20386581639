"""Micro-benchmark of one dynamic residual of the Jinqian case (seed 000), piece by piece.

    python benchmarks/bench_residual.py [--state-time 0.6] [--n 400] [--blocks 12]

Runs the benchmark case of ``bench_transient.py`` for ``--state-time`` simulated seconds (a
state with nodes on and off the wall), then times, in compiled loops (no Python between calls),
each piece of one residual: the element pass, the node pass (contact, unbalance, drag, point
masses), the contact sweep alone, kinematics-free expand/reduce, the whole ``dynamic_forces``,
the batches' one-pass forces (``reduced_forces_into``), ``residual_kernel``, the batches' whole
Newton iterate (kinematics, forces, balance into their scratch), the tangent into node blocks,
and one banded solve of the same size as the unit. CPU time (``time.process_time``) per call: the median of ``--blocks`` blocks of
``--n`` calls (a shared machine's waiting for a core is not counted). Runs on one core.
"""
from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from drillstring.fem import kernels as K  # noqa: E402
from drillstring.fem.contact import contact_pass  # noqa: E402
from drillstring.integrators.linalg import Factorization  # noqa: E402
from drillstring.transient import prepare, run_transient  # noqa: E402
from drillstring.transient.observe import Observer  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_transient import _iterate_loop, _solve_loop, bench_case  # noqa: E402


class _Last(Observer):
    name = "bench_last"

    def __init__(self):
        self.s = None

    def step(self, s, writer):
        self.s = (s.t, s.qf.copy(), s.vf.copy(), s.af.copy())


@njit
def _loop_elements(n, qf, vf, af, md, f, fm, P):
    for _ in range(n):
        K.dynamic_element_pass(qf, vf, af, md.geo, md.Pfix, md.Tb, md.dmis, md.EAL, md.rp, md.col, md.ev, md.grp,
                               md.gcol, md.gv, md.lanes, md.ray_a, md.ray_b, f, fm, P)


@njit
def _loop_nodes(n, qf, vf, af, md, f, fm, fc, Fn):
    for _ in range(n):
        K.node_pass(qf, vf, af, True, f, fm, md.cidx, md.cpar, md.me, md.ub, md.dcoef, md.sdof, md.sk, md.bnode,
                    md.bM, md.bG, md.ray_a, md.ray_b, fc, Fn)


@njit
def _loop_contact(n, qf, vf, md, f, fc, Fn):
    for _ in range(n):
        contact_pass(qf, vf, md.cidx, md.cpar, fc, Fn, f)


@njit
def _loop_forces(n, qf, vf, af, md):
    s = 0.0
    for _ in range(n):
        f, fm, P, fc, Fn = K.dynamic_forces(qf, vf, af, md)
        s += f[0]
    return s


@njit
def _loop_residual(n, q, v, a, free, pdof, pq, pv, pa, md):
    s = 0.0
    for _ in range(n):
        r, ma, qf, vf, P, fc, Fn = K.residual_kernel(q, v, a, free, pdof, pq, pv, pa, md)
        s += r[0]
    return s


@njit
def _loop_expand_reduce(n, q, v, a, free, pdof, pq, pv, pa, md, qf, vf, af, f, fm, r, ma):
    for _ in range(n):
        K.expand_free(q, v, a, md.runs, pdof, pq, pv, qf, vf, af)
        K.reduce_forces(f, fm, md.grav, md.loads, md.Mfp, pa, md.runs, r, ma)


@njit
def _loop_reduced(n, qf, vf, af, md, pa, g, Ma, fc, Fn, ws):
    for _ in range(n):
        K.reduced_forces_into(qf, vf, af, md, pa, g, Ma, fc, Fn, ws)


def cpu_per_call(f, n, blocks):
    """Median over ``blocks`` of the CPU time per call of f(n) (which runs n calls)."""
    f(1)
    ts = []
    for _ in range(blocks):
        c0 = time.process_time()
        f(n)
        ts.append((time.process_time() - c0) / n)
    return float(np.median(ts))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--state-time", type=float, default=0.6, help="simulated s before the timed state")
    ap.add_argument("--n", type=int, default=400, help="calls per block")
    ap.add_argument("--blocks", type=int, default=12, help="blocks (the median is reported)")
    ap.add_argument("--dt", type=float, default=1.5e-3)
    args = ap.parse_args()
    case = bench_case(args.state_time, args.dt)
    prep = prepare(case)
    last = _Last()
    with tempfile.TemporaryDirectory() as tmp:
        run_transient(case, Path(tmp) / "r.nc", prepared=prep, observers=[last])
    model = prep.model
    md = model.kernel_args
    t, qf, vf, af = last.s
    free = model._free_idx
    pdof = model._pdof
    pq, pv, pa = model.prescribed_at(t)
    q, v, a = qf[free].copy(), vf[free].copy(), af[free].copy()
    nf, ne, nc = qf.size, md.Tb.shape[1], md.cidx.shape[0]
    f, fm, P = np.zeros(nf), np.zeros(nf), np.empty(ne)
    fc, Fn = np.zeros((nc, 4)), np.zeros(nc)
    _, _, _, _, Fn0 = K.dynamic_forces(qf, vf, af, md)
    print(f"state at t = {t:.4f} s: {ne} elements, {model.n} unknowns, {nc} contact nodes, "
          f"{int((Fn0 > 0).sum())} on the wall; unbalance {'on' if md.me.size else 'off'}, "
          f"drag {'on' if md.dcoef.size else 'off'}; load {os.getloadavg()[0]:.2f}")

    h = prep.spec.dt
    s = prep.solver
    cM, cC, cK = (1 - s.alpha_m) / (s.beta * h * h), (1 - s.alpha_f) * s.gamma / (s.beta * h), 1 - s.alpha_f
    fact = Factorization(prep.problem.iteration_matrix(t, q, v, cM, cC, cK))
    G, H, Pinv, index = fact._lu
    b = np.random.default_rng(0).standard_normal(model.n)
    ws = K.forces_workspace(md, nf, True)      # the scratch a batch allocates once
    hook = prep.problem._balance
    hook._at(t)
    x, c0 = 1e-6 * b, np.zeros(model.n)        # an increment near the state (the iterate's kinematics)
    n, nb = args.n, args.blocks
    rows = [
        ("banded solve (unit)", lambda k: _solve_loop(k, G, H, Pinv, index, b)),
        ("element pass", lambda k: _loop_elements(k, qf, vf, af, md, f, fm, P)),
        ("node pass", lambda k: _loop_nodes(k, qf, vf, af, md, f, fm, fc, Fn)),
        ("  of it contact sweep", lambda k: _loop_contact(k, qf, vf, md, f, fc, Fn)),
        ("expand + reduce", lambda k: _loop_expand_reduce(k, q, v, a, free, pdof, pq, pv, pa, md, qf.copy(),
                                                          vf.copy(), af.copy(), f, fm, np.empty(model.n),
                                                          np.empty(model.n))),
        ("dynamic_forces (both passes)", lambda k: _loop_forces(k, qf, vf, af, md)),
        ("one-pass forces g, M a", lambda k: _loop_reduced(k, qf, vf, af, md, pa, np.empty(model.n),
                                                                  np.empty(model.n), fc, Fn, ws)),
        ("residual_kernel (whole)", lambda k: _loop_residual(k, q, v, a, free, pdof, pq, pv, pa, md)),
        ("Newton iterate (_balance_into)", lambda k: _iterate_loop(
            k, x, c0, q, v, s.beta * h * h, s.gamma * h, c0, c0, 1 - s.alpha_m, 1 - s.alpha_f, hook.pdof, pq, pv,
            pa, hook.red, hook.kind, hook.dofs, hook.par, md, np.empty((6, model.n)), np.empty((3, nf)), fc, Fn, ws)),
        ("iteration matrix (Python call)", lambda k: [prep.problem.iteration_matrix(t, q, v, cM, cC, cK)
                                                     for _ in range(k)]),
    ]
    unit = None
    for name, fn in rows:
        c = cpu_per_call(fn, n if "iteration" not in name else max(n // 20, 5), nb)
        unit = unit or c
        print(f"{name:32s} {c * 1e6:8.2f} µs CPU  {c / unit:6.2f} solves")


if __name__ == "__main__":
    main()
