"""Seed 000's friction claims in soft-string form, for the Jinqian 511-7-H1 case.

Run from the repository root::

    PYTHONPATH=src python examples/jinqian_511_7_h1/study_tnd.py [--out DIR]

Writes CSV tables and figures into ``examples/jinqian_511_7_h1/tnd_study/`` (default) and
prints the numbers that ``TND.md`` quotes next to the paper's.

Definitions (soft-string, 1 m stations):

* drag ("friction resistance") of a load case = ``|hook load + WOB - static hook load|``, the
  axial friction the hook feels; the static hook load is that of rotating off bottom;
* lifting = pick-up (tripping out, bit off bottom); lowering = slack-off (tripping in, bit off
  bottom) and, as a second reading, sliding with the case's WOB (string lowered while drilling);
* rotating wall friction = ``sum(mu N)`` over the string while rotating off bottom (N), all of it
  tangential: the whole-well friction force when the string turns.

Curvature sweep: the deflecting section's build rate is replaced (1..12 deg/30 m) with
:func:`drillstring.well.plan.replace_build_rate` semantics through ``Case.replace``: kick-off at
1400 m, the same target inclination, hold to TD 2844 m. Below ~1.65 deg/30 m the target is not
reached before TD, so the well ends in the build.
"""
from __future__ import annotations

import argparse
import csv
import logging
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from drillstring.case import load_case  # noqa: E402
from drillstring.tnd import broomstick_case, evaluate_case, plot_broomstick, plot_force_torque  # noqa: E402

HERE = Path(__file__).resolve().parent
DEG30 = np.radians(1.0) / 30.0  # 1 deg/30 m in rad/m
RATES = np.arange(1, 13)         # deg/30 m
FRICTIONS = np.array([0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5])
log = logging.getLogger("study_tnd")

# Seed 000, sections 4.2-4.3 (finite-element, dynamic; kN)
PAPER = {
    "whole_well_1deg": 125.0, "whole_well_10deg": 170.0,
    "lifting_12deg": 225.0, "lowering_12deg": 283.0,
    "increase_mu_0.2_0.3": 17.0, "increase_mu_0.4_0.5": 26.0,
    "average_mu_0.15": 259.0, "average_mu_0.4": 302.0,
}


def measures(res) -> dict[str, float]:
    """Drag measures of one result (N)."""
    rot = res["rotating_off_bottom"]
    return {
        "pick_up_drag_N": res.drag("pick_up"),
        "slack_off_drag_N": res.drag("slack_off"),
        "sliding_drag_N": res.drag("sliding"),
        "rotating_wall_friction_N": res.wall_friction("rotating_off_bottom"),
        "hook_load_static_N": rot.hook_load,
        "surface_torque_N_m": rot.surface_torque,
    }


def build_index(case) -> int:
    return next(i for i, s in enumerate(case.well.plan.segment) if s.kind == "build")


def curvature_sweep(case):
    k = build_index(case)
    rows, results = [], {}
    for rate in RATES:
        c = case.replace(**{f"well.plan.segment.{k}.build_rate": float(rate * DEG30)})
        res = evaluate_case(c)
        traj = c.trajectory()
        row = {"build_deg_per_30m": int(rate), "tvd_td_m": float(traj.tvd[-1]),
               "inc_td_deg": float(np.degrees(traj.inc[-1]))}
        row.update(measures(res))
        rows.append(row)
        results[int(rate)] = res
    return rows, results


def friction_sweep(case):
    rows = []
    for mu in FRICTIONS:
        res = evaluate_case(case, friction=float(mu))
        row = {"friction": float(mu)}
        row.update(measures(res))
        rows.append(row)
    return rows


def write_csv(rows, path: Path) -> None:
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def plot_sweeps(curv, fric, out: Path) -> Path:
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
    x = [r["build_deg_per_30m"] for r in curv]
    for key, lab in (("pick_up_drag_N", "lifting (pick-up)"), ("slack_off_drag_N", "lowering (slack-off)"),
                     ("sliding_drag_N", "lowering with 30 kN WOB (sliding)"),
                     ("rotating_wall_friction_N", "rotating: sum of mu N")):
        a1.plot(x, [r[key] / 1e3 for r in curv], "o-", ms=3, label=lab)
    a1.plot([1, 10], [PAPER["whole_well_1deg"], PAPER["whole_well_10deg"]], "ks", label="paper: whole well (FE)")
    a1.plot([12], [PAPER["lifting_12deg"]], "k^", label="paper: lifting, 12°/30 m")
    a1.plot([12], [PAPER["lowering_12deg"]], "kv", label="paper: lowering, 12°/30 m")
    a1.set_xlabel("build rate of the deflecting section (°/30 m)")
    a1.set_ylabel("drag / friction force (kN)")
    a1.set_title("curvature (μ = case value)")
    x = [r["friction"] for r in fric]
    for key, lab in (("pick_up_drag_N", "lifting (pick-up)"), ("slack_off_drag_N", "lowering (slack-off)"),
                     ("sliding_drag_N", "lowering with 30 kN WOB (sliding)"),
                     ("rotating_wall_friction_N", "rotating: sum of mu N")):
        a2.plot(x, [r[key] / 1e3 for r in fric], "o-", ms=3, label=lab)
    a2.plot([0.15, 0.4], [PAPER["average_mu_0.15"], PAPER["average_mu_0.4"]], "kd",
            label="paper: average friction (FE)")
    a2.set_xlabel("friction coefficient")
    a2.set_title("friction (case build rate)")
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle("Jinqian 511-7-H1, soft-string drag (1 m stations)")
    fig.tight_layout()
    p = out / "drag_sweeps.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    return p


def plot_profiles(results, out: Path) -> Path:
    fig, ax = plt.subplots(figsize=(6, 6))
    for k, rate in enumerate((1, 4, 7, 10, 12)):
        res = results[rate]
        ax.plot(res["pick_up"].force / 1e3, res.md, color=f"C{k}", label=f"{rate}°/30 m pick-up")
        ax.plot(res["slack_off"].force / 1e3, res.md, "--", color=f"C{k}", label=f"{rate}°/30 m slack-off")
    ax.invert_yaxis()
    ax.set_xlabel("axial force (kN)")
    ax.set_ylabel("measured depth (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("axial force vs build rate")
    fig.tight_layout()
    p = out / "force_vs_curvature.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    return p


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE / "tnd_study")
    args = ap.parse_args(argv)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    case = load_case(HERE / "case.toml")
    base = evaluate_case(case)
    base.summary_csv(out / "tnd_base_summary.csv")
    evaluate_case(case, spacing=10.0).to_csv(out / "tnd_base.csv")   # tidy profile; 10 m keeps it small
    plot_force_torque(base, case.name).savefig(out / "force_torque.png", dpi=120)
    broom = broomstick_case(case, frictions=(0.15, 0.3, 0.4, 0.5), n_depths=60)
    broom.to_csv(out / "broomstick.csv")
    plot_broomstick(broom, case.name).savefig(out / "broomstick.png", dpi=120)
    curv, results = curvature_sweep(case)
    fric = friction_sweep(case)
    write_csv(curv, out / "curvature_sweep.csv")
    write_csv(fric, out / "friction_sweep.csv")
    plot_sweeps(curv, fric, out)
    plot_profiles(results, out)

    def kn(v):
        return f"{v / 1e3:7.1f}"

    wob = case.operation.wob
    print(f"lifting = pick-up drag; lowering reading 1 = slack-off drag (bit off bottom); reading 2 = sliding "
          f"with {wob / 1e3:.0f} kN WOB, H_ref - H - WOB [whole shortfall H_ref - H]   (README.md)")
    print("build deg/30m  TVD m  inc@TD  lifting  lower.r1  lower.r2 [shortfall]  rot. sum(muN)   [kN]")
    for r in curv:
        print(f"{r['build_deg_per_30m']:6d} {r['tvd_td_m']:9.1f} {r['inc_td_deg']:6.1f} {kn(r['pick_up_drag_N'])} "
              f"{kn(r['slack_off_drag_N'])}  {kn(r['sliding_drag_N'])} [{kn(r['sliding_drag_N'] + wob)}]  "
              f"{kn(r['rotating_wall_friction_N'])}")
    print("friction   lifting  lower.r1  lower.r2 [shortfall]  rot. sum(muN)   [kN]")
    for r in fric:
        print(f"{r['friction']:6.2f}  {kn(r['pick_up_drag_N'])}  {kn(r['slack_off_drag_N'])}  "
              f"{kn(r['sliding_drag_N'])} [{kn(r['sliding_drag_N'] + wob)}]  {kn(r['rotating_wall_friction_N'])}")
    print(f"seed 000 at 12 deg/30 m: lifting {PAPER['lifting_12deg']:.0f}, lowering {PAPER['lowering_12deg']:.0f} "
          "(reading not stated)")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
