"""Well B (Aarsnes & Shor 2018) off-bottom stick-slip: full-length runs, f_rat and rpm sweeps, and
a figure of surface torque and bit speed with the published analytics (tau_m, tau_min).

    PYTHONPATH=src python benchmarks/study_torsion_well_b.py [--t-end 60] [--out out/torsion_well_b.png]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bench_integrators import well_b  # noqa: E402
from drillstring.torsion import simulate  # noqa: E402
from drillstring.torsion.analysis import (breakoff_torque_estimate, first_breakoff,  # noqa: E402
                                          minimum_torque_estimate, stick_slip_period)

TRAVEL = 2500.0 / np.sqrt(61e9 / 7850.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--t-end", type=float, default=60.0)
    ap.add_argument("--out", default="out/torsion_well_b.png")
    args = ap.parse_args()
    rows = []
    fig, ax = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for f_rat, rpm in [(0.65, 40), (0.75, 40), (0.85, 40), (0.95, 40), (1.0, 40), (0.65, 60), (0.65, 80)]:
        m = well_b(f_rat, rpm)
        r = simulate(m, args.t_end, 0.01)
        tau_m = breakoff_torque_estimate(m.string)
        b = first_breakoff(r.t, r.surface_torque, r.bit_speed, 1.5, TRAVEL)
        late = r.t >= args.t_end - 10.0
        period = stick_slip_period(r.t, r.surface_torque, b.t_stick if np.isfinite(b.t_stick) else 0, 0.2 * tau_m)
        rows.append((f_rat, rpm, tau_m, b.torque_max, b.torque_min, minimum_torque_estimate(tau_m, f_rat),
                     period, np.ptp(r.surface_torque[late]), r.bit_speed[late].min(), r.wall_time))
        if rpm == 40 and f_rat in (0.65, 1.0):
            ax[0].plot(r.t, r.surface_torque / 1e3, label=f"f_rat {f_rat}")
            ax[1].plot(r.t, r.bit_speed * 30 / np.pi, label=f"f_rat {f_rat}")
            if f_rat == 0.65:
                ax[0].axhline(tau_m / 1e3, ls="--", c="k", lw=0.8)
                ax[0].axhline(minimum_torque_estimate(tau_m, f_rat) / 1e3, ls="--", c="k", lw=0.8)
    ax[0].set_ylabel("surface torque (kN m)")
    ax[1].set_ylabel("bit speed (rpm)")
    ax[1].set_xlabel("time (s)")
    ax[0].legend()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    print(f"{'f_rat':>5s} {'rpm':>4s} {'tau_m':>7s} {'brk':>7s} {'min':>7s} {'min_est':>7s} "
          f"{'period':>6s} {'p2p_last10':>10s} {'bit_min':>7s} {'wall':>5s}")
    for f_rat, rpm, tm, mx, mn, est, per, p2p, bmin, wall in rows:
        print(f"{f_rat:5.2f} {rpm:4.0f} {tm / 1e3:7.2f} {mx / 1e3:7.2f} {mn / 1e3:7.2f} "
              f"{est / 1e3:7.2f} {per:6.2f} {p2p / 1e3:10.2f} {bmin:7.2f} {wall:5.1f}")
    print(f"figure: {out}")


if __name__ == "__main__":
    main()
