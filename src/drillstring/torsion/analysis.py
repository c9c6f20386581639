"""Post-processing of torsional runs and the published off-bottom analytics (Aarsnes & Shor 2018).

- break-off torque tau_m = integral of the static friction torque per metre along the string;
- minimum surface torque after break-off ~ tau_m (1 - 2 (1 - f_rat));
- the stick-slip period and whether the oscillation persists.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import find_peaks

from drillstring.errors import CaseError
from drillstring.torsion.model import TorsionString


def breakoff_torque_estimate(string: TorsionString) -> float:
    """tau_m = sum over elements of capacity per metre x length (N*m)."""
    return float(np.sum(string.capacity * string.length))


def minimum_torque_estimate(tau_m: float, f_rat: float) -> float:
    """tau_m (1 - 2 (1 - f_rat)) (N*m): the kinetic level overshot by the released static excess."""
    return tau_m * (1.0 - 2.0 * (1.0 - f_rat))


@dataclass(frozen=True)
class BreakOff:
    """The first break-off from rest and the slip that follows (s, N*m).

    t_free: the bit first turns faster than omega_c; torque_max: the largest surface torque before
    that (the torque that broke the string free); t_stick: the bit next falls below omega_c (nan if
    it never does); torque_min: the lowest surface torque from t_free until a travel time after
    t_stick (the release overshoot); t_min: when it occurs.
    """

    t_free: float
    torque_max: float
    t_max: float
    t_stick: float
    torque_min: float
    t_min: float


def _first_sustained(t: np.ndarray, mask: np.ndarray, hold: float) -> int | None:
    """Index of the first sample from which ``mask`` stays true for at least ``hold`` seconds."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    for start, stop in zip(edges[::2], edges[1::2]):
        if t[stop - 1] - t[start] >= hold:
            return int(start)
    return None


def moving_average(t: np.ndarray, y: np.ndarray, window: float) -> np.ndarray:
    """Centred moving average of y over ``window`` seconds (uniform sampling assumed)."""
    dt = float(np.median(np.diff(t)))
    n = max(1, int(round(window / dt)))
    if n == 1:
        return y.copy()
    kernel = np.ones(n) / n
    pad = np.pad(y, (n // 2, n - 1 - n // 2), mode="edge")
    return np.convolve(pad, kernel, mode="valid")


def first_breakoff(t: np.ndarray, torque: np.ndarray, bit_speed: np.ndarray, omega_c: float,
                   travel_time: float, smooth: bool = True) -> BreakOff:
    """Locate the first break-off from rest in a run's surface torque and bit speed.

    travel_time: time for a torsional wave to run the length of the string (s), L / c. The bit
    counts as free once it stays above omega_c for a travel time (a torque wave reaching the free
    end doubles the speed there for an instant without breaking the string free). The release
    reaches the surface a travel time later, so the break-off torque is the largest surface torque
    up to t_free + travel_time. With ``smooth`` the torque is first averaged over one travel time:
    the quasi-static levels (tau_m, the overshoot minimum) are what the analytics predict, the
    sharper peaks on top of them are torsional waves running between drive and stick front.
    """
    k_free = _first_sustained(t, np.abs(bit_speed) > omega_c, travel_time)
    if k_free is None or k_free == 0:
        raise CaseError("bit_speed", "never above omega_c from rest",
                        "a run from rest long enough for the bit to break free")
    y = moving_average(t, torque, travel_time) if smooth else torque
    end_max = np.searchsorted(t, t[k_free] + travel_time, side="right")
    k_max = int(np.argmax(y[:end_max]))
    stuck = np.nonzero(np.abs(bit_speed[k_free:]) < omega_c)[0]
    t_stick = float(t[k_free + stuck[0]]) if stuck.size else float("nan")
    end = t.size if stuck.size == 0 else np.searchsorted(t, t_stick + travel_time, side="right")
    k_min = k_free + int(np.argmin(y[k_free:end]))
    return BreakOff(float(t[k_free]), float(y[k_max]), float(t[k_max]), t_stick,
                    float(y[k_min]), float(t[k_min]))


def stick_slip_period(t: np.ndarray, torque: np.ndarray, t_from: float, prominence: float) -> float:
    """Mean spacing (s) of surface-torque peaks after ``t_from`` with at least ``prominence`` (N*m);
    nan when fewer than two such peaks (no sustained oscillation)."""
    sel = t >= t_from
    peaks, _ = find_peaks(torque[sel], prominence=prominence)
    if peaks.size < 2:
        return float("nan")
    return float(np.mean(np.diff(t[sel][peaks])))


def oscillation_amplitude(t: np.ndarray, signal: np.ndarray, t_from: float) -> float:
    """Peak-to-peak of ``signal`` after ``t_from`` (same unit as signal)."""
    s = signal[t >= t_from]
    if s.size == 0:
        raise CaseError("t_from", t_from, f"a time within the run (ends {t[-1]:.3g} s)")
    return float(s.max() - s.min())
