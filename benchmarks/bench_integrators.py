"""Cost of the time integrators: per step and per Newton iteration, and the real-time factor of the
off-bottom torsional model (Well B, Aarsnes & Shor 2018).

    PYTHONPATH=src python benchmarks/bench_integrators.py [--quick]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from drillstring.integrators import CentralDifference, GeneralizedAlpha, LinearProblem, NewtonOptions
from drillstring.torsion import PITopDrive, SoftStringFriction, SpeedRamp, model_from_segments, simulate
from drillstring.torsion.analysis import breakoff_torque_estimate, first_breakoff

ROOT = Path(__file__).resolve().parents[1]


def chain(n, k=1e6, m=1.0):
    main = np.full(n, 2 * k)
    main[-1] = k
    K = sp.diags([np.full(n - 1, -k), main, np.full(n - 1, -k)], [-1, 0, 1], format="csc")
    return K, sp.diags(np.full(n, m), format="csc")


class CubicChain:
    """Chain of springs with force k d + k3 d^3 per spring (d = stretch): a nonlinear banded model."""

    def __init__(self, n, k=1e6, k3=1e10, c=50.0):
        self.n_dof, self.k, self.k3, self.c = n, k, k3, c
        self._M = sp.diags(np.ones(n), format="csc")

    def mass(self):
        return self._M

    def _stretch(self, q):
        return np.diff(np.concatenate(([0.0], q)))

    def force(self, t, q, v):
        d = self._stretch(q)
        f = self.k * d + self.k3 * d ** 3
        g = f.copy()
        g[:-1] -= f[1:]
        return g + self.c * v - np.where(np.arange(self.n_dof) == self.n_dof - 1, 1e3 * np.sin(20 * t), 0.0)

    def tangent_stiffness(self, t, q, v):
        kk = self.k + 3 * self.k3 * self._stretch(q) ** 2
        main = kk.copy()
        main[:-1] += kk[1:]
        return sp.diags([-kk[1:], main, -kk[1:]], [-1, 0, 1], format="csc")

    def tangent_damping(self, t, q, v):
        return sp.diags(np.full(self.n_dof, self.c), format="csc")


def bench(label, solver, problem, q0, v0, dt, n_steps):
    """Time init (a0, and for central differences the stable-step estimate) and the steps apart."""
    t0 = time.perf_counter()
    state = solver.init(problem, 0.0, q0, v0)
    t_init = time.perf_counter() - t0
    n_it = n_fac = n_rej = 0
    t0 = time.perf_counter()
    for _ in range(n_steps):
        state, st = solver.step(problem, state, dt)
        n_it, n_fac, n_rej = n_it + st.n_iter, n_fac + st.n_factorizations, n_rej + st.n_rejected
    wall = time.perf_counter() - t0
    per_it = f"{1e3 * wall / n_it:9.3f}" if n_it else f"{'-':>9s}"
    print(f"{label:44s} {problem.n_dof:6d} {n_steps:7d} {1e3 * t_init:8.1f} {1e3 * wall / n_steps:9.3f} "
          f"{n_it / n_steps:8.2f} {per_it} {n_fac:7d} {n_rej:5d}")


def well_b(f_rat=0.65, rpm=40.0):
    d = json.loads((ROOT / "tests" / "data" / "torsion_well_b.json").read_text())
    b = d["bha"]
    s = b["total_length"] / sum(b["lengths"])
    lengths = [d["md"] - b["total_length"]] + [L * s for L in b["lengths"]]
    friction = SoftStringFriction(d["mu"], f_rat, d["omega_c"])
    top = PITopDrive(d["top_drive_inertia"], d["pi_kp"], d["pi_ki"],
                     SpeedRamp(rpm * np.pi / 30, d["setpoint_time_constant"]))
    return model_from_segments(lengths, [d["pipe"]["od"]] + b["od"], [d["pipe"]["id"]] + b["id"],
                               [d["pipe"]["G"]] + [b["G"]] * 4, d["rho"], d["inclination_md"],
                               np.radians(d["inclination_deg"]), friction, top, max_element=25.0,
                               viscous_rate=d["viscous_rate"])


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="fewer steps")
    args = ap.parse_args()
    n_steps = 200 if args.quick else 1000
    print(f"{'case':44s} {'dofs':>6s} {'steps':>7s} {'init ms':>8s} {'ms/step':>9s} {'it/step':>8s} "
          f"{'ms/iter':>9s} {'LUs':>7s} {'rej':>5s}")
    rng = np.random.default_rng(0)
    for n in (2400, 24000):
        K, M = chain(n)
        lin = LinearProblem(M, K)
        q0 = 1e-4 * rng.standard_normal(n)
        bench("linear chain, Newmark, modified Newton", GeneralizedAlpha.newmark(), lin, q0,
              0 * q0, 1e-3, n_steps)
        bench("linear chain, central difference", CentralDifference(), lin, q0, 0 * q0,
              0.9 * 2 / np.sqrt(4e6), n_steps)
        nl = CubicChain(n)
        bench("cubic chain, gen-alpha 0.8, modified Newton", GeneralizedAlpha.chung_hulbert(0.8),
              nl, q0, 0 * q0, 1e-3, n_steps)
        bench("cubic chain, gen-alpha 0.8, full Newton",
              GeneralizedAlpha.chung_hulbert(0.8, newton=NewtonOptions(reuse_factorization=False)),
              nl, q0, 0 * q0, 1e-3, n_steps)

    print()
    t_end = 20.0 if args.quick else 60.0
    m = well_b()
    r = simulate(m, t_end, 0.01)
    tau_m = breakoff_torque_estimate(m.string)
    b = first_breakoff(r.t, r.surface_torque, r.bit_speed, 1.5, 2500 / np.sqrt(61e9 / 7850))
    print(f"Well B torsion (PI top drive, 40 rpm, f_rat 0.65): {m.n_dof} dofs, {r.n_steps} steps "
          f"of 10 ms, {t_end:.0f} s simulated")
    print(f"  wall {r.wall_time:.2f} s = {t_end / r.wall_time:.1f} x real time; "
          f"{1e3 * r.wall_time / r.n_steps:.3f} ms/step, {r.n_iter / r.n_steps:.2f} Newton it/step, "
          f"{1e3 * r.wall_time / r.n_iter:.3f} ms/iteration, {r.n_rejected} rejected substeps")
    print(f"  tau_m {tau_m / 1e3:.2f} kN*m; break-off {b.torque_max / 1e3:.2f} kN*m "
          f"({b.torque_max / tau_m - 1:+.1%}); minimum after it {b.torque_min / 1e3:.2f} kN*m "
          f"(estimate {tau_m * (1 - 2 * 0.35) / 1e3:.2f})")


if __name__ == "__main__":
    main()
