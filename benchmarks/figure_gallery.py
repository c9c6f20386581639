"""Every figure of every bundled example, into one folder to look at.

    python benchmarks/figure_gallery.py [--out out/gallery] [--only jinqian_511_7_h1,pz5_2d]
                                        [--transient 0.3] [--lumped 5] [--torsion 10] [--units field]

For each ``examples/<name>/case.toml``: the well figures and string schematic (``well/``), the
soft-string torque and drag with its broomstick chart (``tnd/``), the FE static equilibrium
(``static/``) and the modes with the Campbell diagram (``modal/``); then the time-domain
figures of the case's own model: a short FE transient run for a case with a ``[simulation]``
table (``run/``: orbits, monitors, profiles, surface), the lumped model (``run/``) or the
torsional model (``run/``). Prints each file and the time each stage took; it is a script to
look at the figures with, not a test (a few minutes on 2 cores).
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _stage(label: str, fn):
    t0 = time.perf_counter()
    paths = fn()
    print(f"  {label:<10} {time.perf_counter() - t0:6.1f} s  " + ", ".join(Path(p).name for p in paths))
    return paths


def gallery(name: str, out: Path, t_transient: float, t_lumped: float, t_torsion: float,
            units: str = "si") -> list[Path]:
    import xarray as xr

    from drillstring.display_units import display_units

    from drillstring.case import load_case
    from drillstring.fem.analysis import modal_analysis, static_analysis
    from drillstring.fem.figures import modal_figures, static_figures
    from drillstring.plots.well_figures import well_figures
    from drillstring.tnd import broomstick_case, evaluate_case, save_all

    case = load_case(ROOT / "examples" / name / "case.toml")
    d = out / name
    print(f"{name} ({case.name}, model {case.model})")
    u = display_units(units)
    paths = _stage("well", lambda: well_figures(case, d / "well", u))
    soft = evaluate_case(case)
    broom = broomstick_case(case, n_depths=25) if case.string.reaches_surface else None
    paths += _stage("tnd", lambda: save_all(soft, d / "tnd", broom, title=case.name, units=u))
    paths += _stage("static", lambda: static_figures(static_analysis(case), d / "static", soft, title=case.name,
                                                     units=u))
    paths += _stage("modal", lambda: modal_figures(modal_analysis(case), d / "modal", title=case.name, units=u))
    if case.model == "lumped":
        from drillstring.lumped import plot_lumped, run_lumped
        from drillstring.lumped.from_case import lumped_from_case

        def lumped():
            ds = run_lumped(lumped_from_case(case), t_end=t_lumped)
            ds.attrs["case_name"] = case.name
            return plot_lumped(ds, d / "run", units=u)
        paths += _stage("lumped", lumped)
    elif case.model == "torsion":
        from drillstring.torsion import run_case
        from drillstring.torsion.figures import plot_torsion

        def torsion():
            p = run_case(case, d / "run" / "torsion.nc", duration=t_torsion)
            with xr.open_dataset(p, engine="h5netcdf") as ds:
                return plot_torsion(ds.load(), d / "run", units=u)
        paths += _stage("torsion", torsion)
    elif case.simulation is not None and t_transient > 0:
        from drillstring.transient import run_transient
        from drillstring.transient.figures import plot_transient

        def transient():
            p = run_transient(case, d / "run" / "transient.nc", duration=t_transient)
            with xr.open_dataset(p, engine="h5netcdf") as ds:
                return plot_transient(ds.load(), d / "run", units=u)
        paths += _stage("transient", transient)
    return paths


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("out/gallery"))
    ap.add_argument("--only", default="", help="comma-separated example folders (default: all)")
    ap.add_argument("--transient", type=float, default=0.3, help="simulated seconds of the FE runs (0: none)")
    ap.add_argument("--lumped", type=float, default=5.0, help="simulated seconds of the lumped run")
    ap.add_argument("--torsion", type=float, default=10.0, help="simulated seconds of the torsional run")
    ap.add_argument("--units", default="si", help="si or field (ft, in, klbf, ft·lbf, °/100 ft)")
    a = ap.parse_args(argv)
    names = [n for n in a.only.split(",") if n] or sorted(p.parent.name for p in (ROOT / "examples").glob("*/case.toml"))
    total = []
    for n in names:
        total += gallery(n, a.out, a.transient, a.lumped, a.torsion, a.units)
    print(f"{len(total)} figures under {a.out}/")


if __name__ == "__main__":
    main()
