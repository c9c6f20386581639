"""How much a tight spot pulls the friction factors, with least squares and with robust losses.

    python examples/field_calibration/study_robust.py [--trials 20]

On the study's trip (clean signals at 10 m stations and a 10 m depth grid, 3 kN / 0.3 kN·m
noise, half of it correlated over 5 s), fits at 10 m stations and the 30 m grid with
``loss`` = linear, soft_l1 and huber (f_scale 1.5 noise standard deviations): without a tight
spot, and with one of 25 kN over 2400–2460 m and one of 50 kN over 2300–2450 m (overpull on
pick-up, set-down on slack-off: ``synthetic_trip_log(tight_spot=...)``). Prints per case and loss
the mean error of each factor, the share of 95 % intervals that hold the true factor and the RMS
error in standard errors. The machine may be shared: the times are indicative only.
"""
import argparse
import time

import numpy as np

from drillstring.case import load_case
from drillstring.field import calibrate
from drillstring.field.synthetic import synthetic_trip_log

from make_synthetic_log import HERE

LOSSES = ("linear", "soft_l1", "huber")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=20)
    args = ap.parse_args()
    case = load_case(HERE / "case.toml")
    spots = {"no tight spot": None, "25 kN, 2400-2460 m": (2400.0, 2460.0, 25e3),
             "50 kN, 2300-2450 m": (2300.0, 2450.0, 50e3)}
    print(f"{'case':22s} {'loss':8s} {'cased err':>10s} {'open err':>10s} {'inside':>7s} {'rms z':>6s} {'s/fit':>6s}")
    for label, spot in spots.items():
        syn = synthetic_trip_log(case, start_depth=1500.0, dt=1.0, seed=11, spacing=10.0, grid_step=10.0,
                                 tight_spot=spot)
        model = None
        for loss in LOSSES:
            err, inside, z, secs = {"cased": [], "open": []}, [], [], []
            for seed in range(args.trials):
                lg = syn.with_noise(seed, hook_noise=3e3, torque_noise=0.3e3)
                t0 = time.perf_counter()
                cal = calibrate(case, lg, spacing=10.0, grid_step=30.0, model=model, loss=loss)
                secs.append(time.perf_counter() - t0)
                model = cal.model
                for p in cal.parameters:
                    true = syn.frictions[p.name]
                    err[p.name].append(p.value - true)
                    inside.append(p.lo95 <= true <= p.hi95)
                    z.append((p.value - true) / p.std)
            print(f"{label:22s} {loss:8s} {np.mean(err['cased']):+10.5f} {np.mean(err['open']):+10.5f} "
                  f"{np.mean(inside):7.3f} {np.sqrt(np.mean(np.square(z))):6.2f} {np.median(secs):6.2f}")


if __name__ == "__main__":
    main()
