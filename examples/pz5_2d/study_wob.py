"""Parameter studies of seed 001 with the lumped model: WOB (Figs. 5-6), inclination,
top-drive speed and bit type, from the base case of Table 1 (60 deg, 60 rpm, 40 kN).

    PYTHONPATH=src python examples/pz5_2d/study_wob.py [--study wob|inclination|rpm|bit|all]
        [--t-end 20] [--out examples/pz5_2d/out]

Writes one netCDF result per run, the study figures (``<study>_string.png``,
``<study>_bha.png``), the base-case figures (Figs. 3-4) and prints a summary table
(indicators after 7 s, see :func:`drillstring.lumped.summary`) in Markdown.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from drillstring.lumped import LumpedParameters, plot_lumped, plot_study, run_lumped, save, summary

STUDIES = {
    "wob": ("wob", ["40 kN", "60 kN", "80 kN", "100 kN"]),
    "inclination": ("inclination", ["30 deg", "45 deg", "60 deg", "75 deg"]),
    "rpm": ("top_drive_speed", ["40 rpm", "60 rpm", "80 rpm", "100 rpm"]),
    "bit": ("bit_coefficient", [1, 3]),  # n_bit: 1 lobe (PDC-like), 3 lobes (tricone)
}
COLUMNS = [("whirl_p01_string", "whirl str p1"), ("whirl_p99_string", "whirl str p99"),
           ("whirl_p01_bha", "whirl BHA p1"), ("whirl_p99_bha", "whirl BHA p99"),
           ("r_mean_string", "r str"), ("r_mean_bha", "r BHA"),
           ("theta_mean_deg_string", "theta str"), ("theta_mean_deg_bha", "theta BHA"),
           ("speed_mean_string", "speed str"), ("speed_mean_bha", "speed BHA"),
           ("stick_fraction_bha", "stick BHA"), ("bounce_fraction", "bounce")]


def run_study(name: str, t_end: float, out: Path) -> None:
    field, values = STUDIES[name]
    base = LumpedParameters()
    results, labels = [], []
    print(f"\n### {name}\n")
    print("| " + " | ".join([field] + [c[1] for c in COLUMNS] + ["wall s"]) + " |")
    print("|" + "---|" * (len(COLUMNS) + 2))
    for v in values:
        ds = run_lumped(base.replace(**{field: v}), t_end)
        label = f"n_bit = {v}" if name == "bit" else str(v)
        save(ds, out / f"{name}_{str(v).replace(' ', '')}.nc")
        s = summary(ds)
        print("| " + " | ".join([label] + [f"{s[k]:.4g}" for k, _ in COLUMNS]
                                + [f"{ds.attrs['wall_time_s']:.1f}"]) + " |")
        results.append(ds)
        labels.append(label)
        if name == "wob" and v == "40 kN":
            plot_lumped(ds, out, prefix="base")
    plot_study(results, labels, out, name=name)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", choices=[*STUDIES, "all"], default="wob")
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "out")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name in (STUDIES if args.study == "all" else [args.study]):
        run_study(name, args.t_end, args.out)
    print(f"\nfigures and results in {args.out}")


if __name__ == "__main__":
    main()
