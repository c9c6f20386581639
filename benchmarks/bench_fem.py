"""Benchmark of the FE model on the Jinqian 511-7-H1 case (seed 000, ≈ 420 nodes, 2 500 unknowns).

Prints the cost of one residual and one tangent evaluation (the integrator's hot path), of the
linear-stiffness assembly alone, of the static solve per load case, and of the first 20 modes.

    PYTHONPATH=src python benchmarks/bench_fem.py
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from drillstring.case import load_case
from drillstring.fem.analysis import default_load_cases, static_analysis
from drillstring.fem.build import fe_model
from drillstring.fem.modal import dof_labels, solve_modes
from drillstring.fem.buckling import contact_springs
from drillstring.fem.static import initial_guess, kinematic_velocity, solve_static

CASE = Path(__file__).resolve().parents[1] / "examples" / "jinqian_511_7_h1" / "case.toml"


def best(fn, n=200):
    fn()   # compile / warm caches
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main():
    case = load_case(CASE)
    t0 = time.perf_counter()
    model, mesh, _ = fe_model(case)
    t_build = time.perf_counter() - t0
    print(f"Jinqian 511-7-H1: {model.n_nodes} nodes, {model.n_elements} elements, {model.n} unknowns, "
          f"{model.asm.nnz} nonzeros; model built in {t_build * 1e3:.0f} ms")
    rng = np.random.default_rng(0)
    q = initial_guess(model)[model.free] + rng.normal(scale=1e-4, size=model.n)
    v = rng.normal(scale=0.1, size=model.n)
    v[3::6] += 6.28
    t_res = best(lambda: model.residual(0.0, q, v))
    t_tan = best(lambda: model.tangent(0.0, q, v))
    t_k = best(lambda: model.linear_stiffness(np.ones(model.n_elements)))
    print(f"residual(t, q, v):         {t_res * 1e3:7.3f} ms")
    print(f"tangent(t, q, v) (K, C):   {t_tan * 1e3:7.3f} ms")
    print(f"K₀ + P K_G assembly only:  {t_k * 1e3:7.3f} ms")
    t0 = time.perf_counter()
    res = static_analysis(case)
    t_static = time.perf_counter() - t0
    print(f"static, {len(res.load_cases)} load cases:    {t_static:6.2f} s")
    for name, it, h in zip(res.load_cases, res.iterations, res.hook_load):
        print(f"    {name:20s} {it:4d} Newton iterations, hook load {h / 1e3:7.1f} kN")
    # modes about the rotating off-bottom equilibrium (axial force and contact springs from it)
    lc = [c for c in default_load_cases(case) if c.name == "rotating_off_bottom"][0]
    model.set_loads({})
    st = solve_static(model, kinematic_velocity(model, 0.0, lc.rpm))
    K = model.linear_stiffness(model.axial_forces(st.q_full), contact_springs(model, st.q_full))
    kinds, vi, wi = dof_labels(model)
    t0 = time.perf_counter()
    m = solve_modes(K, model.mass(), 20, dof_kind=kinds, v_idx=vi, w_idx=wi)
    t_modes = time.perf_counter() - t0
    t0 = time.perf_counter()
    solve_modes(K, model.mass(), 20, G=model.gyroscopic_matrix(), spin=2 * np.pi, dof_kind=kinds, v_idx=vi, w_idx=wi)
    t_gyro = time.perf_counter() - t0
    print(f"first 20 modes (0 rpm):    {t_modes:6.3f} s  ({m.frequency_hz[0]:.4f}–{m.frequency_hz[-1]:.4f} Hz)")
    print(f"first 20 modes (60 rpm, gyroscopic): {t_gyro:6.3f} s")


if __name__ == "__main__":
    main()
