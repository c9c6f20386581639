"""Measure what tests/field checks, with more trials and finer grids than the suite can afford.

    python examples/field_calibration/study_calibration.py [--trials 50]

Prints: the share of seeded trials whose 95 % intervals hold the true factors at three noise
levels (clean signals at 10 m stations and a 10 m depth grid, fits at 10 m stations and the
default 30 m depth grid), the classification accuracy and the artefacts left after filtering
on that trip, the bias of the command's default 5 m stations against 1 m (the bundled log), and
the time of a two-section calibration on 3000 samples (median of 3; the machine may be shared).
"""
import argparse
import time

import numpy as np

from drillstring.case import load_case
from drillstring.field import calibrate, classify, read_log
from drillstring.field.synthetic import synthetic_trip_log

from make_synthetic_log import HERE


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=50)
    args = ap.parse_args()
    case = load_case(HERE / "case.toml")
    syn = synthetic_trip_log(case, start_depth=1500.0, dt=1.0, seed=11, spacing=10.0, grid_step=10.0)
    cls = classify(syn.log)
    names = cls.names()
    print(f"trip of {syn.log.n} samples: classification {np.mean(names == syn.truth):.4f} right; kept "
          f"{cls.keep.sum()} samples, {np.sum(cls.keep & syn.artefact) / cls.keep.sum():.4f} of them with an artefact; "
          f"{np.mean(~cls.keep[syn.artefact]):.4f} of the artefact samples dropped")
    model = None
    for hook_noise, torque_noise in ((1e3, 0.1e3), (3e3, 0.3e3), (10e3, 1e3)):
        inside, z = [], []
        for seed in range(args.trials):
            lg = syn.with_noise(seed, hook_noise=hook_noise, torque_noise=torque_noise)
            cal = calibrate(case, lg, spacing=10.0, grid_step=30.0, model=model)
            model = cal.model
            for p in cal.parameters:
                inside.append(p.lo95 <= syn.frictions[p.name] <= p.hi95)
                z.append((p.value - syn.frictions[p.name]) / p.std)
        print(f"noise {hook_noise / 1e3:g} kN / {torque_noise / 1e3:g} kN·m: {np.mean(inside):.3f} of {len(inside)} "
              f"intervals hold the true factor; rms error {np.sqrt(np.mean(np.square(z))):.2f} standard errors; "
              f"std {[round(p.std, 5) for p in cal.parameters]}")
    lg = read_log(HERE / "field_log_synthetic.csv")
    for spacing in (10.0, 5.0, 1.0):
        cal = calibrate(case, lg, spacing=spacing)
        print(f"bundled log at {spacing:g} m stations: " + ", ".join(
            f"{p.name} {p.value:.5f} [{p.lo95:.5f}, {p.hi95:.5f}] (true {0.2 if p.name == 'cased' else 0.3})"
            for p in cal.parameters) + f"; {cal.elapsed_s:.2f} s")
    short = syn.with_noise(0, hook_noise=3e3, torque_noise=0.3e3)
    short = short.select(np.arange(short.n) < 3000)
    for spacing in (10.0, 5.0):
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            cal = calibrate(case, short, spacing=spacing, grid_step=30.0)
            times.append(time.perf_counter() - t0)
        kept = sum(v[1] for v in cal.classification.counts().values())
        print(f"3000 samples ({kept} kept), {spacing:g} m stations: median {np.median(times):.2f} s of "
              f"{[round(t, 2) for t in times]}, {cal.n_evaluations} evaluations of {cal.grid['depth'].size} depths")


if __name__ == "__main__":
    main()
