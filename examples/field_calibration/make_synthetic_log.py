"""Make field_log_synthetic.csv: a rig log of this folder's case with known friction factors.

    python examples/field_calibration/make_synthetic_log.py

The case's own factors (0.20 in the 9-5/8 in casing, 0.30 in the 8-1/2 in open hole) make the
hook loads and torques of a trip in from 1200 m to bottom (stands of 28.5 m, connections in
slips, an off-bottom rotation check every third stand), two minutes of drilling and a trip out
to 1200 m, sampled at 1 Hz, with the soft-string model at 1 m stations (the tnd default) and a
10 m bit-depth grid. On top: hook-load noise 3 kN (half white, half correlated over 5 s),
torque noise 0.3 kN·m and a 5 % stick-slip oscillation, the string's inertia when the block
accelerates, static-friction break-out, slips and connection artefacts
(:mod:`drillstring.field.synthetic`). Seed 2026: the file is reproducible.
"""
from pathlib import Path

from drillstring.case import load_case
from drillstring.field.synthetic import synthetic_trip_log, write_log_csv

HERE = Path(__file__).resolve().parent


def main() -> None:
    case = load_case(HERE / "case.toml")
    syn = synthetic_trip_log(case, start_depth=1200.0, dt=1.0, hook_noise=3e3, torque_noise=0.3e3, rob_every=3,
                             seed=2026, spacing=1.0, grid_step=10.0)
    path = write_log_csv(syn.log, HERE / "field_log_synthetic.csv")
    print(f"wrote {path} ({syn.log.n} samples; true factors {syn.frictions})")


if __name__ == "__main__":
    main()
