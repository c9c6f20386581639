"""Samples of a rig log mapped to load cases by the operation, with rules the user can see and change.

Each sample gets one **operation** label from its hook load, block speed, rpm and WOB:

=================== ============================================================================
label               rule (thresholds of :class:`Rules`, all visible in :meth:`Rules.describe`)
=================== ============================================================================
in_slips            hook load < ``slips_hook_load`` (the block carries only itself)
rotary_drilling     WOB > ``on_bottom_wob`` and rpm > ``rotating_rpm``
sliding             WOB > ``on_bottom_wob``, not rotating
back_reaming        block moving up (speed > ``moving_speed``) and rotating
reaming_in          block moving down and rotating
pick_up             block moving up, not rotating (tripping out)
slack_off           block moving down, not rotating (tripping in)
rotating_off_bottom block still (speed <= ``moving_speed``), rotating, off bottom
stationary          block still, not rotating, off slips (static friction: no load case)
missing             no bit depth or no hook load
=================== ============================================================================

Block speed is the log's ``block_speed`` column, or else the rate of change of the bit depth
(time needed). A label's run shorter than ``min_run`` samples inside another operation is
noise on a threshold and takes its neighbours' label.

Then the **filter** drops samples a load case does not describe, each with its reason:
``settling`` (within ``settle_time`` after the operation changed: break-out of static
friction, pipe stretch, slips), ``accelerating`` (|d(speed)/dt| > ``max_acceleration``: the
string's inertia is in the hook load) and ``gap`` (a channel the load case needs is empty).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, fields, replace

import numpy as np

from ..errors import CaseError
from ..units import parse_quantity
from .log import FieldLog

__all__ = ["Rules", "Classification", "classify", "LABELS", "FITTED_DEFAULT"]

LABELS = ("in_slips", "pick_up", "slack_off", "rotating_off_bottom", "rotary_drilling", "sliding", "back_reaming",
          "reaming_in", "stationary", "missing")
#: load cases the soft-string model is fitted to by default (what a trip and an off-bottom check measure)
FITTED_DEFAULT = ("pick_up", "slack_off", "rotating_off_bottom")

_KINDS = {"slips_hook_load": "force", "moving_speed": "velocity", "rotating_rpm": "angular_velocity",
          "on_bottom_wob": "force", "max_acceleration": None, "settle_time": "time", "min_run": None}


@dataclass(frozen=True)
class Rules:
    """Thresholds of the classification and the filter (SI).

    ``slips_hook_load`` N (default 50 kN: a zeroed hook load reads the stand or less in slips),
    ``moving_speed`` m/s (0.05), ``rotating_rpm`` rad/s (5 rpm), ``on_bottom_wob`` N (5 kN),
    ``max_acceleration`` m/s² (0.05), ``settle_time`` s (10 s after an operation starts),
    ``min_run`` samples (2).
    """

    slips_hook_load: float = 50e3
    moving_speed: float = 0.05
    rotating_rpm: float = 5 * 2 * np.pi / 60
    on_bottom_wob: float = 5e3
    max_acceleration: float = 0.05
    settle_time: float = 10.0
    min_run: int = 2

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not np.isfinite(v) or v < 0:
                raise CaseError(f"rules.{f.name}", v, "a finite number >= 0")

    @classmethod
    def from_mapping(cls, values: dict, base: "Rules | None" = None, where: str = "rules") -> "Rules":
        """Rules with some thresholds replaced: ``{"slips_hook_load": "20 klbf", "settle_time": "5 s"}``
        (numbers are SI; ``max_acceleration`` in m/s² and ``min_run`` a count)."""
        base = base or cls()
        changes = {}
        for key, value in values.items():
            if key not in _KINDS:
                raise CaseError(f"{where}.{key}", value, f"rules are {', '.join(_KINDS)}")
            kind = _KINDS[key]
            if key == "max_acceleration" and isinstance(value, str):
                value = float(value) if _plain(value) else _acceleration(value, f"{where}.{key}")
            elif key == "min_run":
                try:
                    value = int(value)
                except (TypeError, ValueError):
                    raise CaseError(f"{where}.{key}", value, "a whole number of samples") from None
            elif kind is not None:
                value = parse_quantity(value, kind, f"{where}.{key}")
            changes[key] = value
        return replace(base, **changes)

    def describe(self) -> list[tuple[str, str, str]]:
        """(rule, value in engineering units, what it decides) for printing."""
        d = asdict(self)
        return [("slips_hook_load", f"{d['slips_hook_load'] / 1e3:g} kN", "hook load below: in slips"),
                ("moving_speed", f"{d['moving_speed']:g} m/s", "|block speed| above: moving (up: pick_up, down: "
                                                              "slack_off)"),
                ("rotating_rpm", f"{d['rotating_rpm'] * 60 / (2 * np.pi):g} rpm", "rpm above: rotating"),
                ("on_bottom_wob", f"{d['on_bottom_wob'] / 1e3:g} kN", "WOB above: on bottom (drilling, sliding)"),
                ("max_acceleration", f"{d['max_acceleration']:g} m/s2", "|d speed/dt| above: dropped (inertia)"),
                ("settle_time", f"{d['settle_time']:g} s", "after an operation starts: dropped (break-out, "
                                                          "stretch)"),
                ("min_run", f"{d['min_run']:d} samples", "shorter runs of a label take their neighbours' label")]


def _plain(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def _acceleration(text: str, where: str) -> float:
    """An acceleration such as ``"0.1 m/s2"`` or ``"1 ft/s^2"`` in m/s²."""
    from ..units import ureg
    t = text.replace("m/s2", "m/s**2").replace("^", "**").replace("ft/s2", "ft/s**2")
    try:
        q = ureg.Quantity(t)
        return float(q.to("m/s**2").magnitude)
    except Exception:   # pint raises many kinds on user text
        raise CaseError(where, text, "an acceleration such as '0.05 m/s2'") from None


@dataclass(frozen=True)
class Classification:
    """Per sample: ``label`` (index into :data:`LABELS`), ``keep`` (used by a load-case fit),
    ``reason`` ("" when kept, else settling / accelerating / gap / the label's name),
    ``speed`` (block speed used, m/s, + up) and the ``rules``."""

    label: np.ndarray
    keep: np.ndarray
    reason: np.ndarray
    speed: np.ndarray
    rules: Rules

    def names(self) -> np.ndarray:
        return np.asarray(LABELS, dtype=object)[self.label]

    def mask(self, name: str, kept: bool = True) -> np.ndarray:
        m = self.label == LABELS.index(name)
        return m & self.keep if kept else m

    def counts(self) -> dict[str, tuple[int, int]]:
        """label -> (samples, samples kept)."""
        return {n: (int(np.sum(self.label == k)), int(np.sum((self.label == k) & self.keep)))
                for k, n in enumerate(LABELS) if np.any(self.label == k)}


def _block_speed(lg: FieldLog) -> np.ndarray:
    if lg.block_speed is not None:
        return np.nan_to_num(lg.block_speed, nan=0.0)
    if lg.time is None:
        raise CaseError(f"{lg.source}: columns", sorted(lg.headers.values()),
                        "classifying needs a block speed column or a time column (to take the bit depth's rate)")
    d = lg.bit_depth.copy()
    ok = np.isfinite(d)
    d = np.interp(lg.time, lg.time[ok], d[ok])
    # bit depth grows going down; block speed is positive up
    return -np.gradient(d, lg.time)


def _smooth_runs(label: np.ndarray, min_run: int) -> np.ndarray:
    """Runs shorter than ``min_run`` between two runs take the longer neighbour's label."""
    if min_run <= 1 or label.size == 0:
        return label
    out = label.copy()
    edges = np.flatnonzero(np.diff(out)) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [out.size]])
    for k, (s, e) in enumerate(zip(starts, ends)):
        if e - s >= min_run or k == 0 or k == len(starts) - 1:
            continue
        prev_len = starts[k] - starts[k - 1]
        next_len = ends[k + 1] - starts[k + 1]
        out[s:e] = out[s - 1] if prev_len >= next_len else out[e]
    return out


def classify(lg: FieldLog, rules: Rules | None = None, fitted=FITTED_DEFAULT) -> Classification:
    """Label every sample of ``lg`` by the operation and mark those a load-case fit may use.

    ``fitted``: labels whose samples can be kept (others get their label as the reason).
    """
    r = rules or Rules()
    n = lg.n
    speed = _block_speed(lg)
    rpm = np.nan_to_num(lg.rpm, nan=0.0) if lg.rpm is not None else np.zeros(n)
    wob = np.nan_to_num(lg.wob, nan=0.0) if lg.wob is not None else np.zeros(n)
    hook = lg.hook_load
    rot = rpm > r.rotating_rpm
    up, down = speed > r.moving_speed, speed < -r.moving_speed
    bottom = wob > r.on_bottom_wob
    L = {name: k for k, name in enumerate(LABELS)}
    lab = np.full(n, L["stationary"], dtype=np.int8)
    lab[rot] = L["rotating_off_bottom"]
    lab[down & ~rot] = L["slack_off"]
    lab[up & ~rot] = L["pick_up"]
    lab[down & rot] = L["reaming_in"]
    lab[up & rot] = L["back_reaming"]
    lab[bottom & ~rot] = L["sliding"]
    lab[bottom & rot] = L["rotary_drilling"]
    lab[np.nan_to_num(hook, nan=np.inf) < r.slips_hook_load] = L["in_slips"]
    lab = _smooth_runs(lab, int(r.min_run))
    lab[~(np.isfinite(hook) & np.isfinite(lg.bit_depth))] = L["missing"]

    reason = np.where(np.isin(lab, [L[f] for f in fitted]), "", np.asarray(LABELS, dtype=object)[lab]).astype(object)
    t = lg.time if lg.time is not None else np.arange(n, dtype=float)
    # settling: samples within settle_time of the start of their operation's run
    start = np.concatenate([[0], np.flatnonzero(np.diff(lab)) + 1])
    run_start = np.repeat(start, np.diff(np.concatenate([start, [n]])))
    settling = (t - t[run_start]) < r.settle_time
    if lg.time is not None:
        acc = np.abs(np.gradient(speed, t))
        accelerating = acc > r.max_acceleration
    else:
        accelerating = np.zeros(n, dtype=bool)
    gap = np.zeros(n, dtype=bool)
    if lg.surface_torque is not None:
        gap |= (lab == L["rotating_off_bottom"]) & ~np.isfinite(lg.surface_torque)
    else:
        gap |= lab == L["rotating_off_bottom"]
    free = reason == ""
    for mask, why in ((gap, "gap"), (accelerating, "accelerating"), (settling, "settling")):
        reason[free & mask] = why
        free = reason == ""
    keep = reason == ""
    return Classification(lab, keep, reason, speed, r)
