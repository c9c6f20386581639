"""Seed 002's wellbore-stability study of the dacite case: Tables 7–8 and Figs. 11–26.

    python examples/wellbore_stability_dacite/study.py [--duration 3] [--only base,rpm80]

Each run starts from the static equilibrium of case.toml (WOB 16 t, 50 rpm, single 330.2 mm
packed-hole centralizer 10.55 m above the bit) with one change:

* rotary speed 20 / 50 / 80 rpm at 16 t (Figs. 11–15);
* centralizer position 10.55 / 19.55 / 28.55 m from the bit (Figs. 16–19);
* centralizer OD 330.2 / 329.2 / 327.2 mm at 10.55 m (Figs. 20–22);
* one centralizer (10.55 m) or two (10.55 m and 19.55 m; the paper's Fig. 23 shows the layout
  only as a drawing) (Figs. 23–26);
* the base case with 1 mm and 5 mm of mass eccentricity instead of 2 mm (the excitation this
  model assumes; the paper states none): how much the answer depends on it.

Collisions are counted from ``output.profile_start`` (0.5 s) to the end of the run. Writes
``study/summary.csv`` (one row per run), ``study/table7.csv``, the per-run stability tables
and the comparison figures ``study/*.png``; README.md quotes the numbers beside the paper's.
The results files go to ``out/wellbore_stability_dacite/`` (not in git).
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "src"))

from drillstring.case import load_case  # noqa: E402
from drillstring.plots.style import depth_axis, plt, save, unique_legend  # noqa: E402
from drillstring.post.contact_area import contact_area  # noqa: E402
from drillstring.post.layout import with_centralizers  # noqa: E402
from drillstring.post.stability import damaging_force, stability  # noqa: E402
from drillstring.post.stability_plot import collision_figure, instability_figure  # noqa: E402
from drillstring.transient import prepare, run_transient  # noqa: E402
from drillstring.transient.output import open_results  # noqa: E402

OUT = HERE / "study"
RUNS = HERE.parents[1] / "out" / "wellbore_stability_dacite"
RPM = np.pi / 30

# name: (rpm, [(distance from bit m, OD m), ...]) — the base case is 50 rpm, one 330.2 mm at 10.55 m
STUDY = {
    "rpm20": (20, [(10.55, 0.3302)]),
    "base": (50, [(10.55, 0.3302)]),
    "rpm80": (80, [(10.55, 0.3302)]),
    "pos19.55": (50, [(19.55, 0.3302)]),
    "pos28.55": (50, [(28.55, 0.3302)]),
    "od329.2": (50, [(10.55, 0.3292)]),
    "od327.2": (50, [(10.55, 0.3272)]),
    "double": (50, [(10.55, 0.3302), (19.55, 0.3302)]),
}
# sensitivity of the base case to the one excitation this model assumes (the paper gives none):
# the mass eccentricity of every element (case: 2 mm)
SENSITIVITY = {"unbalance1mm": 0.001, "unbalance5mm": 0.005}
GROUPS = {
    "rpm": (["rpm20", "base", "rpm80"], ["20 rpm", "50 rpm", "80 rpm"]),
    "position": (["base", "pos19.55", "pos28.55"], ["10.55 m", "19.55 m", "28.55 m"]),
    "od": (["base", "od329.2", "od327.2"], ["330.2 mm", "329.2 mm", "327.2 mm"]),
    "single_double": (["base", "double"], ["one centralizer", "two centralizers"]),
}
# the paper's numbers (section 4), for the summary's columns
PAPER = {
    "rpm80": {"max_force_N": 113853.0, "at_m": 157.6},
    "base": {"max_force_N": 62139.0, "at_m": 60.0, "peak_count": 775, "peak_count_at_m": 105.0, "n_ge_1": 0},
    "pos19.55": {"max_force_N": 84158.0, "at_m": 90.0, "peak_count": 538, "n_ge_1": 6},
    "pos28.55": {"max_force_N": 94161.0, "at_m": 230.0, "peak_count": 452, "n_ge_1": 8},
    "od329.2": {"max_force_N": 82789.5, "at_m": 500.0, "peak_count": 645, "peak_count_at_m": 160.0, "n_ge_1": 20},
    "od327.2": {"max_force_N": 70017.0, "at_m": 425.0, "peak_count": 1592, "peak_count_at_m": 105.0, "n_ge_1": 6},
    "double": {"max_force_N": 75730.5, "at_m": 155.0, "peak_count": 667, "peak_count_at_m": 80.0, "n_ge_1": 9},
}


def case_of(base, name):
    if name in SENSITIVITY:
        sim = dict(base.simulation, unbalance=SENSITIVITY[name])
        return base.replace(simulation=sim)
    rpm, cents = STUDY[name]
    c = with_centralizers(base, cents)
    return c.replace(**{"operation.rpm": rpm * RPM})


def table7(base):
    """Contact areas and damaging forces of Table 7 with the case's rock."""
    rock = base.hole_sections[0].rock
    d = base.hole_sections[0].diameter
    rows = []
    paper = {"drill pipe": (7.31e-4, (49640, 42790, 34748)), "drill collar": (10.64e-4, (72352, 62367, 50646))}
    for name, od in (("drill pipe", 0.1492), ("drill collar", 0.2032)):
        S = float(contact_area(d, od, rock.clay_thickness))
        for k, n in enumerate((0, 100, 10000)):
            FN, _ = damaging_force(np.array([rock.strength]), np.array([S]), np.array([rock.fatigue_factors]),
                                   np.array([float(n)]))
            rows.append({"site": name, "collisions": n, "contact_area_m2": S, "paper_contact_area_m2": paper[name][0],
                         "damaging_force_N": float(FN[0]), "paper_damaging_force_N": paper[name][1][k]})
    return rows


def run(base, name, duration):
    case = case_of(base, name)
    path = RUNS / f"{name}.nc"
    t0 = time.perf_counter()
    prep = prepare(case, duration=duration)
    run_transient(case, path, prepared=prep)
    wall = time.perf_counter() - t0
    ds = open_results(path)
    stats = {k: np.asarray(ds[k].values, float) for k in
             ("collision_count", "collisions_per_m", "collision_force_max", "collision_force_max_per_m")}
    st = stability(case, prep.mesh, stats, float(ds["collision_window"].values))
    return case, st, wall


def summary_row(name, st, wall):
    t = st.table
    dist = t["distance_from_bit_m"]
    k = int(np.argmax(t["max_collision_force_N"]))
    j = int(np.argmax(t["collisions"]))
    i = int(np.argmax(t["instability_coefficient"]))
    # the largest forces on the collars and on the drill pipe where they touch along an arc: the
    # full-gauge nodes (bit gauge, packed-hole centralizers) press all round, their n is ~0
    arc = t["contact_area_m2"] < 0.1
    col = arc & (t["component"] == "drill collar")
    dp = arc & (t["component"] == "drill pipe")
    kc = int(np.argmax(np.where(col, t["max_collision_force_N"], -1)))
    kd = int(np.argmax(np.where(dp, t["max_collision_force_N"], -1)))
    p = PAPER.get(name, {})
    return {"run": name, "wall_s": round(wall, 1), "window_s": st.window,
            "max_collision_force_N": float(t["max_collision_force_N"][k]), "at_distance_m": float(dist[k]),
            "paper_max_force_N": p.get("max_force_N", ""), "paper_at_m": p.get("at_m", ""),
            "max_force_collars_N": float(t["max_collision_force_N"][kc]),
            "collars_at_m": float(dist[kc]) if t["max_collision_force_N"][kc] > 0 else "",
            "max_force_dp_N": float(t["max_collision_force_N"][kd]),
            "dp_at_m": float(dist[kd]) if t["max_collision_force_N"][kd] > 0 else "",
            "max_force_full_gauge_N": float(t["max_collision_force_N"][~arc].max()),
            "total_collisions": float(t["collisions"].sum()),
            "peak_collisions": float(t["collisions"][j]), "peak_at_m": float(dist[j]),
            "paper_peak_count": p.get("peak_count", ""),
            "max_n": float(t["instability_coefficient"][i]), "max_n_at_m": float(dist[i]),
            "nodes_n_ge_1": int((t["instability_coefficient"] >= 1).sum()), "intervals_n_ge_1": len(st.intervals),
            "paper_places_n_ge_1": p.get("n_ge_1", "")}


def compare_figure(results, names, labels, key, xlabel, path, scale=1.0):
    fig, ax = plt.subplots(figsize=(6, 7))
    for name, lab in zip(names, labels):
        t = results[name].table
        ax.plot(t[key] * scale, t["distance_from_bit_m"], lw=1.0, label=lab)
    ax.set_xlabel(xlabel)
    ax.set_xlim(left=0)
    depth_axis(ax, "distance from the bit (m)")
    ax.invert_yaxis()          # distance from the bit grows up-hole: the bit at the bottom
    unique_legend(ax, fontsize=8)
    ax.grid(alpha=0.3)
    return save(fig, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time of each run (s)")
    ap.add_argument("--only", default="", help="comma-separated run names (default: all)")
    args = ap.parse_args()
    base = load_case(HERE / "case.toml")
    OUT.mkdir(parents=True, exist_ok=True)
    RUNS.mkdir(parents=True, exist_ok=True)
    t7 = table7(base)
    with (OUT / "table7.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(t7[0]))
        w.writeheader()
        w.writerows(t7)
    names = [n for n in (*STUDY, *SENSITIVITY) if not args.only or n in args.only.split(",")]
    results, rows = {}, []
    for name in names:
        case, st, wall = run(base, name, args.duration)
        results[name] = st
        rows.append(summary_row(name, st, wall))
        print(json.dumps(rows[-1]), flush=True)
        with (OUT / f"stability_{name}.csv").open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["distance_from_bit_m", "component", "max_collision_force_N", "collisions",
                        "damaging_force_N", "instability_coefficient"])
            t = st.table
            for i in range(t["md_m"].size):
                w.writerow([f"{t['distance_from_bit_m'][i]:.2f}", t["component"][i], f"{t['max_collision_force_N'][i]:.1f}",
                            int(t["collisions"][i]), f"{t['damaging_force_N'][i]:.0f}",
                            f"{t['instability_coefficient'][i]:.4f}"])
        if name == "base":
            collision_figure(st, OUT / "base_collisions.png", f"{case.name}: 16 t, 50 rpm")
            instability_figure(st, OUT / "base_instability.png", "instability coefficient, 16 t, 50 rpm (Fig. 15)")
    with (OUT / "summary.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for g, (ns, labels) in GROUPS.items():
        if all(n in results for n in ns):
            compare_figure(results, ns, labels, "max_collision_force_N", "largest collision force (kN)",
                           OUT / f"{g}_force.png", 1e-3)
            compare_figure(results, ns, labels, "collisions", "collisions in the window", OUT / f"{g}_count.png")
            compare_figure(results, ns, labels, "instability_coefficient", "instability coefficient n",
                           OUT / f"{g}_instability.png")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
