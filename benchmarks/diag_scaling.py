"""Why the Newton work per step grows with the mesh: a diagnosis of the Jinqian benchmark run.

    python benchmarks/diag_scaling.py --elements 200 400 800 1600 [--duration 0.9]
    python benchmarks/diag_scaling.py --elements 800 --newton atol_r=1e-5   # a tolerance experiment

For each mesh (``bench_transient.bench_case``: every element length scaled by one factor) the
run goes through the solver's own (Python) step, which the compiled batches repeat bit for bit,
with the problem's evaluation hooks wrapped, so that every residual and every factorization is
seen where the Newton iteration asks for it. Per step it records:

- Newton iterations, residuals, factorizations and what triggered each factorization: the
  step's start without a kept factorization (the first step, after a checkpoint), a stale
  tangent that raised ‖R‖ (the trial is thrown away and the iteration redone), or the slow
  contraction test ‖Δq_k‖ / ‖Δq_{k−1}‖ > ``refactor_ratio``;
- at every iterate that did not converge, which of the two tests failed (displacement
  ‖Δq‖ ≤ rtol_q‖q‖ + atol_q, residual ‖R‖ ≤ rtol_r R_ref + atol_r) and by how much, and the
  share of the absolute tolerances in the bounds (atol against rtol·norm: an absolute
  tolerance against a norm that grows as √N would make the test mesh-dependent);
- the wall contact: nodes with F_n > 0 after the step and the nodes whose state changed
  (on → off or off → on) during the step.

``--newton key=value`` replaces NewtonOptions fields for an experiment (results then differ from
the default path; the default path is not changed); ``--contact-scale F`` scales the wall's
contact stiffness (N/m per node) for the experiment, e.g. by the ratio of element lengths, so
that the wall's stiffness per metre (and the contact frequency √(k/m_node)) stays that of a
coarser mesh. The run's results are compared with the
default run's at the last step (max relative difference of q per DOF kind). Wall time is not the
point here: the Python path is slower than the batches.
"""
from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
from collections import Counter  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from drillstring.transient import prepare, run_transient  # noqa: E402
from drillstring.transient.observe import Observer  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_transient import bench_case  # noqa: E402


class _Contact(Observer):
    """Contact state (F_n > 0) of every contact node after each step, and the final q."""

    name = "diag_contact"

    def __init__(self):
        self.on, self.q, self.fn_sum, self.r_max = [], None, [], []

    def step(self, s, writer):
        fn = np.asarray(s.fn)
        self.on.append(fn > 0.0)
        self.fn_sum.append(float(fn.sum()))
        self.r_max.append(float(np.hypot(s.qf[1::6], s.qf[2::6]).max()))
        self.q = s.qf.copy()


class _Trace:
    """Wraps the problem's ``balance`` and ``iteration_matrix`` and classifies what the Newton
    iteration of ``GeneralizedAlpha._attempt`` does with them, step by step (keyed by t₁)."""

    def __init__(self, problem, opt, free_idx):
        self.opt, self.steps, self.kind = opt, {}, np.asarray(free_idx) % 6
        self._bal, self._mat = problem.balance, problem.iteration_matrix
        problem.balance, problem.iteration_matrix = self.balance, self.iteration_matrix

    def _step(self, t1):
        st = self.steps.get(t1)
        if st is None:
            st = self.steps[t1] = {"res": 0, "fac": Counter(), "x": None, "nR": None, "prev": None,
                                   "fail": Counter(), "q_excess": [], "r_excess": [], "atol_share": [],
                                   "ratios": [], "last": None, "refs": [], "nRs": [], "R_kind": []}
        return st

    def balance(self, t1, x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf):
        out = self._bal(t1, x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf)
        st = self._step(t1)
        st["res"] += 1
        nR, ref, q = out[1], out[2], out[6]
        st["refs"].append(ref)
        st["nRs"].append(nR)
        if st["x"] is None:                 # the predictor
            st["x"], st["nR"] = x.copy(), nR
            return out
        if nR > st["nR"]:                   # rejected trial: _attempt refactorizes (or line-searches)
            st["last"] = "rejected"
            return out
        nd = float(np.sqrt(np.dot(x - st["x"], x - st["x"])))
        o = self.opt
        bq = o.rtol_q * float(np.sqrt(q.dot(q))) + o.atol_q
        br = o.rtol_r * ref + o.atol_r
        conv = nd <= bq and nR <= br
        if not conv:
            key = ("q" if nd > bq else "") + ("R" if nR > br else "")
            st["fail"][key] += 1
            st["q_excess"].append(nd / bq)
            R2 = out[0] * out[0]
            st["R_kind"].append(np.bincount(self.kind, R2, 6) / R2.sum())
            st["r_excess"].append(nR / br)
        st["atol_share"].append((o.atol_q / bq, o.atol_r / br))
        prev = st["prev"]
        ratio = nd / prev if prev is not None and np.isfinite(prev) and prev > 0 else 0.0
        if not conv:
            st["ratios"].append(ratio)
        st["prev"] = nd
        st["x"], st["nR"] = x.copy(), nR
        st["last"] = "conv" if conv else ("slow" if ratio > o.refactor_ratio else "ok")
        return out

    def iteration_matrix(self, t1, q, v, cM, cC, cK):
        st = self._step(t1)
        kind = {None: "start", "rejected": "R increase", "slow": "slow contraction"}.get(st["last"], "other")
        st["fac"][kind] += 1
        if kind != "start":
            st["prev"] = None               # _attempt's prev = inf after a refactorization
        st["last"] = "fresh"
        return self._mat(t1, q, v, cM, cC, cK)


def run(n_el, duration, newton=None, contact_scale=1.0):
    case = bench_case(duration, 1.5e-3, n_el)
    if contact_scale != 1.0:    # every hole section's wall stiffness (N/m per node) scaled
        case = case.replace(hole_sections=[h.model_copy(update={"contact_stiffness": h.contact_stiffness * contact_scale})
                                           for h in case.hole_sections])
    prep = prepare(case)
    if newton:
        solver = prep.solver
        opt = dataclasses.replace(solver.newton, **newton)
        object.__setattr__(prep, "solver", dataclasses.replace(solver, newton=opt))
    trace = _Trace(prep.problem, prep.solver.newton, prep.model._free_idx)
    con = _Contact()
    with tempfile.TemporaryDirectory() as tmp:
        run_transient(case, Path(tmp) / "d.nc", prepared=prep, observers=[con], batches=False)
    return prep, trace, con


def report(prep, trace, con, ref_q=None):
    steps = [trace.steps[t] for t in sorted(trace.steps)]
    n = len(steps)
    on = np.array(con.on)
    model = prep.model
    iters = Counter()
    for st in steps:      # as _attempt counts them: every solve, a rejected trial's included
        iters[st["res"] - 1] += 1
    fac = Counter()
    fail = Counter()
    for st in steps:
        fac.update(st["fac"])
        fail.update(st["fail"])
    changes = (on[1:] != on[:-1]).sum(1)
    print(f"{model.n_elements} elements, {model.n} unknowns, {n} steps, {on.shape[1]} contact nodes")
    mean_it = sum(k * v for k, v in iters.items()) / n
    print(f"  Newton iterations per step {mean_it:.3f}; histogram "
          + ", ".join(f"{k}: {v}" for k, v in sorted(iters.items())))
    print(f"  residuals per step {sum(st['res'] for st in steps) / n:.3f}; factorizations per step "
          f"{sum(fac.values()) / n:.4f}: " + ", ".join(f"{k} {v / n:.4f}" for k, v in sorted(fac.items())))
    print("  failed tests at the unconverged iterates (per step): "
          + ", ".join(f"{k or 'none'} {v / n:.3f}" for k, v in sorted(fail.items()) if v))
    qx = np.concatenate([st["q_excess"] for st in steps] or [[np.nan]])
    rx = np.concatenate([st["r_excess"] for st in steps] or [[np.nan]])
    if qx.size:
        print(f"  unconverged iterates: ‖Δq‖/bound median {np.median(qx):.3g}, ‖R‖/bound median "
              f"{np.median(rx):.3g}")
    ref = np.array([st["refs"][0] for st in steps])
    r1 = np.array([st["nRs"][1] if len(st["nRs"]) > 1 else np.nan for st in steps])
    r0 = np.array([st["nRs"][0] for st in steps])
    print(f"  R_ref (predictor) median {np.median(ref):.4g} N; ‖R‖ at the predictor median {np.median(r0):.4g}, "
          f"after the first correction median {np.nanmedian(r1):.4g} (/ bound {np.nanmedian(r1 / (trace.opt.rtol_r * ref)):.3g}), "
          f"90th percentile {np.nanpercentile(r1, 90):.4g}")
    kinds = [k for st in steps for k in st["R_kind"]]
    if kinds:
        print("  unconverged iterates: share of ‖R‖² by DOF kind (u v w θx θy θz), mean: "
              + " ".join(f"{x:.3f}" for x in np.mean(kinds, 0)))
    share = np.array([a for st in steps for a in st["atol_share"]])
    print(f"  share of the absolute tolerance in the bounds (median): displacement {np.median(share[:, 0]):.3g}, "
          f"residual {np.median(share[:, 1]):.3g}")
    ratios = np.concatenate([st["ratios"] for st in steps] or [[np.nan]])
    ratios = ratios[ratios > 0]
    if ratios.size:
        print(f"  contraction ratios ‖Δq_k‖/‖Δq_k−1‖ of unconverged iterates: median {np.median(ratios):.3g}, "
              f"> {prep.solver.newton.refactor_ratio:g}: {np.mean(ratios > prep.solver.newton.refactor_ratio):.2f}")
    print(f"  contact: {on.sum(1).mean():.1f} nodes on the wall per step ({on.sum(1).mean() / on.shape[1]:.3f} of "
          f"them); state changes per step {changes.mean():.3f} (steps with a change: {np.mean(changes > 0):.3f}); "
          f"per contact node and step {changes.mean() / on.shape[1]:.2e}")
    # iterations of the steps with and without a contact change
    it_per = np.array([st["res"] - 1 for st in steps])[1:len(changes) + 1]
    if it_per.size == changes.size and np.any(changes > 0) and np.any(changes == 0):
        print(f"  Newton iterations per step: {it_per[changes > 0].mean():.3f} where the contact changed, "
              f"{it_per[changes == 0].mean():.3f} where not")
    if ref_q is not None:
        ref_q, ref_con = ref_q
        for name in ("fn_sum", "r_max"):
            a, b = np.array(getattr(con, name)), np.array(getattr(ref_con, name))
            k = min(a.size, b.size)
            print(f"  {name} (Σ F_n N / max lateral displacement m per step) against the default run: RMS difference "
                  f"{np.sqrt(np.mean((a[:k] - b[:k]) ** 2)):.4g}, RMS of the default {np.sqrt(np.mean(b[:k] ** 2)):.4g}, "
                  f"means {a.mean():.6g} / {b.mean():.6g}")
        a6, b6 = con.q.reshape(-1, 6), ref_q.reshape(-1, 6)
        dev = np.abs(a6 - b6).max(0) / np.maximum(np.abs(b6).max(0), 1e-300)
        print("  final q against the default run (max |Δ| / max |q| per DOF kind u v w θx θy θz): "
              + " ".join(f"{d:.2e}" for d in dev))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elements", type=int, nargs="+", default=[200, 400, 800, 1600])
    ap.add_argument("--duration", type=float, default=0.9)
    ap.add_argument("--newton", nargs="*", default=[], metavar="KEY=VALUE",
                    help="NewtonOptions fields for an experiment (also runs the default for comparison)")
    ap.add_argument("--contact-scale", type=float, default=1.0,
                    help="experiment: the wall's contact stiffness (per node) times this factor, e.g. the ratio of "
                         "element lengths, for a wall stiffness per metre independent of the mesh")
    args = ap.parse_args()
    newton = {k: float(v) for k, v in (kv.split("=") for kv in args.newton)}
    for ne in args.elements:
        prep, trace, con = run(ne, args.duration)
        print("default Newton options:", {k: getattr(prep.solver.newton, k) for k in
                                          ("rtol_q", "atol_q", "rtol_r", "atol_r", "refactor_ratio", "max_iter")})
        report(prep, trace, con)
        if newton or args.contact_scale != 1.0:
            print("experiment:", newton, "contact stiffness ×", args.contact_scale)
            p2, t2, c2 = run(ne, args.duration, newton, args.contact_scale)
            report(p2, t2, c2, ref_q=(con.q, con))


if __name__ == "__main__":
    main()
