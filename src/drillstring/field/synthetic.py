"""A synthetic rig log from a case with known friction factors: a trip in with connections and
off-bottom rotation checks, a little drilling on bottom, and a trip out.

The hook loads and torques of every steady operation are the soft-string model's
(:class:`~drillstring.field.model.ModelGrid` on a fine depth grid, the case's own friction or
``frictions``); on top of them the artefacts a rig log has and a load case does not describe:

* connections: the string in slips (hook load: the block's reading, near zero), the block
  travelling with a stand meanwhile, a short pick-up to release the slips;
* start of motion: the string's inertia (``M a``, a trapezoidal speed profile) and the
  break-out of static friction (drag 25 % above kinetic, decaying over ~2 s), hook load ramps
  when the slips are set or released, a torque peak when rotation starts;
* noise: white sensor noise plus correlated noise (AR(1) with ``corr_time``) on hook load and
  torque, stick-slip oscillation of the torque, noisy block speed, rpm and WOB.

Returns the log and the true label of every sample (the operation the generator was doing, in
the vocabulary of :mod:`drillstring.field.classify`) and whether an artefact is in it.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..operations import case_tob, case_wob, rotating_rpm
from ..tnd.loadcases import LoadCase
from .log import FieldLog
from .model import ModelGrid, resolve_sections

__all__ = ["SyntheticLog", "synthetic_trip_log", "write_log_csv"]

G = 9.80665


@dataclass
class SyntheticLog:
    """The log, the true operation of each sample and whether an artefact is in it; ``clean``
    holds the noise-free channels so :meth:`with_noise` can draw other noise on the same trip."""

    log: FieldLog
    truth: np.ndarray          # object array of labels
    artefact: np.ndarray       # bool: hook load or torque carries a non-load-case effect
    frictions: dict            # group name -> friction factor used
    clean: dict

    def with_noise(self, seed: int, hook_noise: float = 2e3, torque_noise: float = 0.2e3, corr_time: float = 5.0,
                   corr_fraction: float = 0.5) -> FieldLog:
        """The same trip with noise drawn from ``seed`` (see :func:`synthetic_trip_log`)."""
        return _noisy(self.clean, np.random.default_rng(seed), hook_noise, torque_noise, corr_time, corr_fraction)


def _noisy(c: dict, rng, hook_noise, torque_noise, corr_time, corr_fraction) -> FieldLog:
    n, dt = c["depth"].size, c["dt"]

    def noise(sd):
        white = rng.normal(0.0, sd * np.sqrt(1 - corr_fraction), n)
        if corr_time <= 0 or corr_fraction <= 0:
            return white
        phi = np.exp(-dt / corr_time)
        e = rng.normal(0.0, sd * np.sqrt(corr_fraction) * np.sqrt(1 - phi ** 2), n)
        e[0] = rng.normal(0.0, sd * np.sqrt(corr_fraction))
        from scipy.signal import lfilter
        return white + lfilter([1.0], [1.0, -phi], e)     # AR(1): x_i = phi x_(i-1) + e_i

    rot = c["rotating"]
    hook = c["hook"] + noise(hook_noise)
    torque = np.where(rot, c["torque"] + noise(torque_noise), rng.normal(0.0, 0.02 * torque_noise + 1.0, n))
    speed = c["speed"] + rng.normal(0.0, 0.005, n)
    rpm = np.clip(c["rpm"] + rng.normal(0.0, 0.05, n) * (c["rpm"] > 0), 0.0, None)
    wob = c["wob"] + rng.normal(0.0, 0.3e3, n)
    return FieldLog.from_arrays(np.round(c["depth"], 2), hook, time=np.arange(n) * dt, surface_torque=torque,
                                block_speed=speed, rpm=rpm, wob=wob, source="synthetic")


def _trapezoid(distance: float, vmax: float, acc: float, dt: float):
    """Positions (m, from 0 to ``distance`` > 0), speeds and accelerations sampled every ``dt``."""
    t_acc = vmax / acc
    d_acc = 0.5 * acc * t_acc ** 2
    if 2 * d_acc > distance:           # triangle profile
        t_acc = np.sqrt(distance / acc)
        vmax = acc * t_acc
        d_acc = distance / 2
    t_hold = (distance - 2 * d_acc) / vmax
    total = 2 * t_acc + t_hold
    # samples strictly inside the motion (the next operation's first sample is where it stops)
    t = np.arange(dt, total - 1e-9, dt)
    if t.size == 0:
        t = np.array([0.5 * total])
    x = np.where(t < t_acc, 0.5 * acc * t ** 2,
                 np.where(t < t_acc + t_hold, d_acc + vmax * (t - t_acc),
                          distance - 0.5 * acc * np.clip(total - t, 0, None) ** 2))
    v = np.where(t < t_acc, acc * t, np.where(t < t_acc + t_hold, vmax, acc * np.clip(total - t, 0, None)))
    a = np.where(t < t_acc, acc, np.where(t < t_acc + t_hold, 0.0, -acc))
    return x, v, a


class _Recorder:
    def __init__(self, dt: float):
        self.dt = dt
        self.cols = {k: [] for k in ("depth", "speed", "acc", "rpm", "wob", "phase", "extra_hook", "extra_torque",
                                     "hook_override", "art")}

    def add(self, depth, speed, acc, rpm, wob, phase, extra_hook=0.0, extra_torque=0.0, hook_override=np.nan,
            art=False):
        n = np.size(depth)
        for k, v in (("depth", depth), ("speed", speed), ("acc", acc), ("rpm", rpm), ("wob", wob),
                     ("extra_hook", extra_hook), ("extra_torque", extra_torque), ("hook_override", hook_override),
                     ("art", art)):
            self.cols[k].append(np.broadcast_to(np.asarray(v, dtype=float), (n,)).copy())
        self.cols["phase"].append(np.full(n, phase, dtype=object))

    def arrays(self):
        return {k: np.concatenate(v) for k, v in self.cols.items()}


def synthetic_trip_log(case, *, start_depth: float = 600.0, bottom: float | None = None, stand: float = 28.5,
                       dt: float = 1.0, frictions: dict | None = None, sections: str = "cased,open",
                       hook_noise: float = 2e3, torque_noise: float = 0.2e3, corr_time: float = 5.0,
                       corr_fraction: float = 0.5, rob_every: int = 4, drill_time: float = 120.0,
                       trip_out: bool = True, seed: int = 0, spacing: float = 2.0, grid_step: float = 10.0,
                       tight_spot: tuple[float, float, float] | None = None) -> SyntheticLog:
    """A rig log of ``case`` (see the module docstring).

    Parameters
    ----------
    start_depth, bottom:
        Bit depth where the trip in starts and the bottom it reaches (m; default TD - 5 m).
    stand:
        Stand length (m). ``dt``: sample interval (s).
    frictions:
        Friction factor per group of ``sections`` (``{"cased": 0.2, "open": 0.3}``); default the case's.
    hook_noise, torque_noise:
        Standard deviation of the noise (N, N*m); a share ``corr_fraction`` of its variance is
        AR(1) with decay time ``corr_time`` (s), the rest white.
    rob_every:
        An off-bottom rotation check every this many stands of the trip in (0: none).
    drill_time:
        Seconds of rotary drilling on bottom between the trips (0: none).
    spacing, grid_step:
        Station spacing and depth grid (m) of the model that makes the clean signals.
    tight_spot:
        ``(top, bottom, force)``: while the bit is between ``top`` and ``bottom`` (m) the hole
        holds the string with ``force`` (N) more than the model: overpull on pick-up, set-down
        on slack-off (a ledge or poor hole cleaning the calibration should show as a departure).
    """
    rng = np.random.default_rng(seed)
    td = float(case.td)
    bottom = td - 5.0 if bottom is None else float(bottom)
    groups = resolve_sections(case, sections)
    base = {g.name: float(np.mean([case.hole_sections[k].friction if case.hole_sections[k].friction is not None
                                   else case.friction for k in g.file_index])) for g in groups}
    mu = dict(base, **(frictions or {}))
    rpm_drill = rotating_rpm(case)
    wob_drill = case_wob(case) or 50e3   # N: a drilling WOB for the synthetic log when the case gives none
    rec = _Recorder(dt)

    def slips(depth, duration):
        n = max(1, int(round(duration / dt)))
        # the block travels a stand's length up (trip in: to pick the next stand) while the string hangs
        tt = np.arange(n) * dt
        bs = np.where((tt > 0.2 * duration) & (tt < 0.6 * duration), 0.6, 0.0)
        stand_weight = rng.uniform(3e3, 9e3)
        rec.add(np.full(n, depth), bs, 0.0, 0.0, 0.0, "in_slips", hook_override=stand_weight * (bs > 0))

    def move(depth, distance, vmax, phase, rpm=0.0):
        """Bit moves by ``distance`` (+ down); block speed is + up."""
        x, v, a = _trapezoid(abs(distance), vmax, 0.3, dt)
        sign = 1.0 if distance > 0 else -1.0
        t = np.arange(1, x.size + 1) * dt
        breakout = 0.25 * np.exp(-t / 1.0) * (t < 4)
        rec.add(depth + sign * x, -sign * v, -sign * a, rpm, 0.0, phase, extra_hook=breakout,
                art=(a != 0) | (breakout > 0.01))   # excess drag above 1 %
        return depth + distance

    def still(depth, duration, phase="stationary"):
        n = max(1, int(round(duration / dt)))
        rec.add(np.full(n, depth), 0.0, 0.0, 0.0, 0.0, phase)

    def rotate(depth, duration, rpm):
        n = max(1, int(round(duration / dt)))
        tt = (np.arange(n) + 0.5) * dt
        ramp = np.clip(tt / 5.0, 0, 1) * np.clip((duration - tt) / 5.0, 0, 1)
        peak = 0.3 * np.exp(-np.clip(tt - 5.0, 0, None) / 1.5) * (tt >= 3) * (tt < 12)
        rec.add(np.full(n, depth), 0.0, 0.0, rpm * ramp, 0.0, "rotating_off_bottom", extra_torque=peak,
                art=(tt < 5.0) | (peak > 0.01))   # spin-up; the spin-down keeps its torque

    depth = float(start_depth)
    k = 0
    while depth + stand <= bottom + 1e-6:
        slips(depth, rng.uniform(50, 100))
        depth = move(depth, -0.6, 0.2, "pick_up")           # release the slips
        still(depth, rng.uniform(3, 6))
        depth = move(depth, stand + 0.6, rng.uniform(0.4, 0.8), "slack_off")
        k += 1
        if rob_every and k % rob_every == 0:
            still(depth, rng.uniform(3, 6))
            rotate(depth, rng.uniform(50, 80), rng.uniform(80, 120) * 2 * np.pi / 60)
            still(depth, rng.uniform(3, 6))
    # on bottom: rotary drilling (a slow ROP moves the bit down ~1 m)
    if drill_time > 0:
        still(depth, 5.0)
        rotate(depth, 40.0, rpm_drill)
        n = int(round(drill_time / dt))
        rec.add(depth + np.arange(1, n + 1) * dt * 0.008, -0.008, 0.0, rpm_drill, wob_drill, "rotary_drilling")
        depth = depth + n * dt * 0.008
        rotate(depth, 30.0, rpm_drill)
        still(depth, 5.0)
    if trip_out:
        while depth - stand >= start_depth - 1e-6:
            depth = move(depth, -stand, rng.uniform(0.4, 0.8), "pick_up")
            still(depth, rng.uniform(3, 6))
            slips(depth, rng.uniform(50, 100))
            still(depth, rng.uniform(3, 6))
    r = rec.arrays()
    n = r["depth"].size
    depth = r["depth"]

    # clean signals from the model on a fine depth grid
    cases = [LoadCase("pick_up", hook_speed=1.0), LoadCase("slack_off", hook_speed=-1.0),
             LoadCase("rotating_off_bottom", rpm=rpm_drill),
             LoadCase("rotary_drilling", wob=wob_drill, tob=case_tob(case), rpm=rpm_drill)]
    lo = max(float(depth.min()) - 1.0, float(case.trajectory().md[0]) + 1.0)
    grid = np.unique(np.concatenate([np.arange(lo, float(depth.max()), grid_step), [float(depth.max())]]))
    model = ModelGrid(case, grid, groups, cases, spacing=spacing)
    theta = np.array([mu[g.name] for g in groups])
    hook_grid, torque_grid = model.evaluate(np.tile(theta, (len(cases), 1)))
    H = {c.name: model.at(hook_grid[j], depth) for j, c in enumerate(cases)}
    T = {c.name: model.at(torque_grid[j], depth) for j, c in enumerate(cases)}
    phase = r["phase"]
    hook = np.empty(n)
    torque = np.zeros(n)
    # inertia: the string's mass (weight in air from the frictionless hook load, buoyancy undone)
    rho_steel = 7850.0
    mass = H["rotating_off_bottom"] / G / max(1.0 - float(case.mud.density) / rho_steel, 0.1)
    artefact = r["art"] > 0
    last = H["slack_off"][0]
    for i in range(n):
        ph = phase[i]
        if ph == "pick_up":
            drag = H["pick_up"][i] - H["rotating_off_bottom"][i]
            hook[i] = H["pick_up"][i] + r["extra_hook"][i] * drag + mass[i] * r["acc"][i]
        elif ph == "slack_off":
            drag = H["rotating_off_bottom"][i] - H["slack_off"][i]
            hook[i] = H["slack_off"][i] - r["extra_hook"][i] * drag + mass[i] * r["acc"][i]
        elif ph == "rotating_off_bottom":
            hook[i] = H["rotating_off_bottom"][i] if r["rpm"][i] > 0 else last
            torque[i] = T["rotating_off_bottom"][i] * (min(r["rpm"][i] / max(rpm_drill, 1e-9), 1.0) > 0) \
                * (1.0 + r["extra_torque"][i])
        elif ph == "rotary_drilling":
            hook[i] = H["rotary_drilling"][i]
            torque[i] = T["rotary_drilling"][i]
        elif ph == "in_slips":
            hook[i] = r["hook_override"][i]
        else:                                   # stationary: the last hook load holds (static friction)
            hook[i] = last
        if ph != "in_slips":
            last = hook[i]
    if tight_spot is not None:
        top, bot, force = tight_spot
        at = (depth >= top) & (depth <= bot)
        hook[at & (phase == "pick_up")] += force
        hook[at & (phase == "slack_off")] -= force
    # slips set or released within one sample interval; the block's reading settles over ~2 s
    change = np.flatnonzero((phase[1:] == "in_slips") != (phase[:-1] == "in_slips")) + 1
    for i in change:
        artefact[i:i + 2] = True
    rot = (phase == "rotating_off_bottom") | (phase == "rotary_drilling")
    # stick-slip: a 4 s torque oscillation of 5 % while rotating
    torque[rot] *= 1.0 + 0.05 * np.sin(2 * np.pi * np.arange(n)[rot] * dt / 4.0 + rng.uniform(0, 2 * np.pi))
    clean = {"depth": depth, "hook": hook, "torque": torque, "speed": r["speed"], "rpm": r["rpm"], "wob": r["wob"],
             "rotating": rot, "dt": dt}
    lg = _noisy(clean, rng, hook_noise, torque_noise, corr_time, corr_fraction)
    return SyntheticLog(lg, phase, artefact, mu, clean)


def write_log_csv(lg: FieldLog, path: str | Path) -> Path:
    """Write a log as CSV in rig units (s, m, kN, kN*m, m/s, rpm, kN), 6 significant digits."""
    path = Path(path)
    cols = [("time [s]", lg.time, 1.0), ("bit_depth [m]", lg.bit_depth, 1.0), ("hook_load [kN]", lg.hook_load, 1e3),
            ("surface_torque [kN*m]", lg.surface_torque, 1e3), ("block_speed [m/s]", lg.block_speed, 1.0),
            ("rpm [rpm]", lg.rpm, 2 * np.pi / 60), ("wob [kN]", lg.wob, 1e3)]
    cols = [c for c in cols if c[1] is not None]
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow([c[0] for c in cols])
        for i in range(lg.n):
            w.writerow([f"{c[1][i] / c[2]:.6g}" for c in cols])
    return path
