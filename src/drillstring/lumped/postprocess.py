"""Post-processing of a lumped-model trajectory: whirl, radial displacement, stick-slip, bit bounce.

All functions are pure and vectorized over time samples (SI: m, rad, rad/s, s).

* Whirl angle ``theta = atan2(y, x)`` (unwrapped; x high side, so the low side is theta = pi)
  and whirl velocity ``thetadot = (x ydot - y xdot)/r^2``, evaluated from the sampled state
  (exact, no finite difference); positive = forward whirl (same sense as the rotation).
  Where ``r`` is below ``r_min`` (near the hole axis) the angle is ill-defined and the whirl
  velocity is set to 0.
* Stick-slip severity ``(max - min)/(2 mean)`` of the rotation speed over a window (the
  usual field definition), and the fraction of time the speed is below a stick threshold.
* Bit bounce: time fraction with zero bit force, and the least axial displacement of the BHA
  (negative = bit lifted above its start position on the bottom).
"""
from __future__ import annotations

import numpy as np

__all__ = ["radial", "whirl_angle", "whirl_velocity", "stick_slip_severity", "stick_fraction",
           "summary"]


def radial(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Radial displacement from the hole axis (m)."""
    return np.hypot(x, y)


def whirl_angle(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Unwrapped whirl angle (rad), 0 = high side, pi = low side."""
    return np.unwrap(np.arctan2(y, x))


def whirl_velocity(x, y, xd, yd, r_min: float = 1e-4) -> np.ndarray:
    """Whirl velocity (x ydot - y xdot)/r^2 (rad/s); 0 where r < r_min (m)."""
    r2 = x * x + y * y
    out = np.zeros_like(np.asarray(x, dtype=float))
    ok = r2 > r_min * r_min
    out[ok] = (x[ok] * yd[ok] - y[ok] * xd[ok]) / r2[ok]
    return out


def stick_slip_severity(speed: np.ndarray) -> float:
    """(max - min) / (2 mean) of a rotation speed series (-); inf if the mean is <= 0."""
    mean = float(np.mean(speed))
    if mean <= 0:
        return float("inf")
    return float((np.max(speed) - np.min(speed)) / (2 * mean))


def stick_fraction(speed: np.ndarray, nominal: float, threshold: float = 0.05) -> float:
    """Fraction of samples whose rotation speed is below ``threshold * nominal`` (-)."""
    return float(np.mean(speed < threshold * nominal))


def summary(ds, t_from: float = 7.0) -> dict[str, float]:
    """Scalar indicators of a result Dataset after ``t_from`` seconds (settled part).

    Keys: whirl velocity ranges (1st/99th percentiles, rad/s) of string and BHA, mean and
    range of the radial displacement (m), mean whirl angle (deg, 180 = low side), mean rotation
    speeds (rad/s), stick-slip severity and stick fraction of the BHA, bit-bounce time fraction
    and the least BHA axial displacement (m).
    """
    sel = ds.sel(time=slice(t_from, None))
    out: dict[str, float] = {}
    wt = float(ds.attrs["top_drive_speed"])
    for i, name in ((1, "string"), (2, "bha")):
        w = sel[f"whirl_velocity{i}"].values
        r = sel[f"r{i}"].values
        th = np.arctan2(sel[f"y{i}"].values, sel[f"x{i}"].values)
        sp = sel[f"phidot{i}"].values
        out[f"whirl_p01_{name}"] = float(np.percentile(w, 1))
        out[f"whirl_p99_{name}"] = float(np.percentile(w, 99))
        out[f"whirl_std_{name}"] = float(np.std(w))
        out[f"r_mean_{name}"] = float(np.mean(r))
        out[f"r_std_{name}"] = float(np.std(r))
        # circular mean of the whirl angle (wraps through the low side cleanly)
        out[f"theta_mean_deg_{name}"] = float(np.degrees(np.arctan2(np.mean(np.sin(th)), np.mean(np.cos(th)))) % 360)
        out[f"speed_mean_{name}"] = float(np.mean(sp))
        out[f"stick_fraction_{name}"] = stick_fraction(sp, wt)
        out[f"severity_{name}"] = stick_slip_severity(sp)
    out["bounce_fraction"] = float(np.mean(sel["bit_force"].values <= 0.0))
    out["z2_min"] = float(ds["z2"].min())
    return out
