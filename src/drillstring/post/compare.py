"""Measured against simulated downhole signals (seed 002 §3.3: Pearson correlation of radial and
tangential accelerations, 0.6569 and 0.6982 in the paper).

Both signals are put on one clock (their overlap, sampled at the lower of the two rates; the
faster one low-passed at 0.4 of that rate first, then linear interpolation), filtered with the same zero-phase Butterworth band-pass (the measuring tool's
filter: ``highpass``/``lowpass`` in Hz, either may be omitted), and compared: Pearson's r at
zero lag, the largest r over lags within ``max_lag`` and that lag (a clock offset between the
tool and the model shows up here), RMS of each and of their difference, Welch spectra.

Measured files: CSV with a header naming each column with its unit, in the package's own
``name_unit`` style (``time_s, radial_g, tangential_m_per_s2``, docs/outputs.md) or as
``name [unit]`` / ``name (unit)`` (e.g. ``time [s], radial [g], tangential [m/s2]``); the first
column is time. ``g`` (or ``g0``) is the standard gravity 9.80665 m/s² (not the gram).
"""
from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import signal

from ..errors import CaseError

G = 9.80665
_HEAD = re.compile(r"^\s*(?P<name>[^\[\(]+?)\s*[\[\(]\s*(?P<unit>[^\]\)]+?)\s*[\]\)]\s*$")
_ACC = {"g": G, "g0": G, "gn": G, "m/s2": 1.0, "m/s^2": 1.0, "m/s**2": 1.0, "ft/s2": 0.3048, "ft/s^2": 0.3048}
_TIME = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0}
# the same units as name_unit tokens (drillstring.cf.unit_token spelling)
_ACC_TOKENS = {"g": G, "g0": G, "gn": G, "m_per_s2": 1.0, "ft_per_s2": 0.3048}


def _split_header(h: str, first: bool):
    """(name, unit scale) of a header ``name [unit]``, ``name (unit)`` or ``name_unit``; None if
    it names no unit."""
    m = _HEAD.match(h)
    if m is not None:
        return m["name"].strip(), m["unit"].replace(" ", "").lower()
    tokens = _TIME if first else _ACC_TOKENS
    for tok in sorted(tokens, key=len, reverse=True):
        if h.strip().lower().endswith("_" + tok.lower()) and len(h.strip()) > len(tok) + 1:
            return h.strip()[: -len(tok) - 1], tok.lower()
    return None


@dataclass
class Measured:
    """A measured record: time (s) and accelerations (m/s²) by column name (lower case)."""

    t: np.ndarray
    channels: dict


def read_measured(path) -> Measured:
    """Read a measured CSV (module docstring); typed errors name the file's column or row."""
    path = Path(path)
    if not path.is_file():
        raise CaseError("MEASURED", str(path), "an existing CSV file")
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 3:
        raise CaseError("MEASURED", str(path), "a header and at least two rows of samples")
    cols = []
    for k, h in enumerate(rows[0]):
        split = _split_header(h, k == 0)
        if split is None:
            raise CaseError(f"MEASURED column {k + 1}", h, "a header 'name_unit' or 'name [unit]' "
                            "(e.g. 'radial_g', 'radial [g]')")
        name, unit = split
        table = _TIME if k == 0 else {**_ACC, **_ACC_TOKENS}
        if unit not in table:
            raise CaseError(f"MEASURED column '{h}'", unit, "one of " + ", ".join(_TIME if k == 0 else _ACC)
                            + (" (the first column is time)" if k == 0 else " (accelerations)"))
        cols.append((name.lower(), table[unit]))
    try:
        data = np.array([[float(x) for x in r] for r in rows[1:] if r], float)
    except ValueError as exc:
        raise CaseError("MEASURED", str(path), f"numbers in every row below the header ({exc})") from None
    if data.shape[1] != len(cols) or not np.all(np.isfinite(data)):
        raise CaseError("MEASURED", str(path), f"{len(cols)} finite numbers in every row")
    t = data[:, 0] * cols[0][1]
    if not np.all(np.diff(t) > 0):
        raise CaseError("MEASURED column 1", cols[0][0], "times increasing from row to row")
    return Measured(t, {name: data[:, j] * s for j, (name, s) in enumerate(cols) if j > 0})


def common_clock(t1, y1, t2, y2, fs=None):
    """Both series on one uniform clock over their overlap (at the lower sampling rate by default)."""
    lo, hi = max(t1[0], t2[0]), min(t1[-1], t2[-1])
    if not hi > lo:
        raise CaseError("time", f"{t1[0]:g}–{t1[-1]:g} s and {t2[0]:g}–{t2[-1]:g} s",
                        "overlapping time ranges (shift the measured clock to the simulated one)")
    if fs is None:
        fs = min(1.0 / np.median(np.diff(t1)), 1.0 / np.median(np.diff(t2)))
    t = np.arange(lo, hi + 0.5 / fs, 1.0 / fs)
    t = t[t <= hi + 1e-12]
    return t, np.interp(t, t1, _antialias(t1, y1, fs)), np.interp(t, t2, _antialias(t2, y2, fs)), float(fs)


def _antialias(t, y, fs):
    """A series sampled faster than the common clock, low-passed at 0.4 fs (zero-phase) first, so
    that what lies above the new Nyquist frequency does not fold into the band compared."""
    y = np.asarray(y, float)
    f0 = 1.0 / np.median(np.diff(t))
    if f0 < 1.5 * fs or y.size < 30:
        return y
    return signal.sosfiltfilt(signal.butter(8, 0.4 * fs, "lowpass", fs=f0, output="sos"), y)


def bandpass(y, fs, highpass=None, lowpass=None, order=4):
    """Zero-phase Butterworth filter (sos, forward-backward): high-, low- or band-pass."""
    nyq = 0.5 * fs
    if lowpass is not None and not 0 < lowpass < nyq:
        raise CaseError("--lowpass", lowpass, f"within 0–{nyq:g} Hz (half the common sampling rate)")
    if highpass is not None and not 0 < highpass < (lowpass or nyq):
        raise CaseError("--highpass", highpass, f"within 0–{lowpass or nyq:g} Hz")
    if highpass and lowpass:
        sos = signal.butter(order, [highpass, lowpass], "bandpass", fs=fs, output="sos")
    elif highpass:
        sos = signal.butter(order, highpass, "highpass", fs=fs, output="sos")
    elif lowpass:
        sos = signal.butter(order, lowpass, "lowpass", fs=fs, output="sos")
    else:
        return np.asarray(y, float)
    return signal.sosfiltfilt(sos, y)


def lagged_correlation(a, b, fs, max_lag):
    """(r, lag s) with the largest Pearson r of a(t) against b(t − lag), |lag| ≤ max_lag."""
    n = a.size
    k = int(round(max_lag * fs))
    best = (-2.0, 0)
    for s in range(-min(k, n - 3), min(k, n - 3) + 1):
        x, y = (a[s:], b[:n - s]) if s >= 0 else (a[:n + s], b[-s:])
        r = np.corrcoef(x, y)[0, 1]
        if r > best[0]:
            best = (float(r), s)
    return best[0], best[1] / fs


def compare(t_sim, y_sim, t_meas, y_meas, fs=None, highpass=None, lowpass=None, max_lag=0.0):
    """Metrics of one channel (module docstring): dict with r, r_best, lag_s, rms_sim, rms_meas,
    rms_diff (input units), fs, and the filtered series and Welch spectra for figures."""
    t, a, b, fs = common_clock(np.asarray(t_sim, float), np.asarray(y_sim, float),
                               np.asarray(t_meas, float), np.asarray(y_meas, float), fs)
    if t.size < 16:
        raise CaseError("time", f"{t.size} common samples", "at least 16 samples in the overlap")
    a, b = bandpass(a, fs, highpass, lowpass), bandpass(b, fs, highpass, lowpass)
    r = float(np.corrcoef(a, b)[0, 1])
    rb, lag = lagged_correlation(a, b, fs, max_lag) if max_lag > 0 else (r, 0.0)
    nper = min(t.size, max(16, int(2 ** np.floor(np.log2(t.size / 4)))))
    f, pa = signal.welch(a, fs, nperseg=nper)
    _, pb = signal.welch(b, fs, nperseg=nper)
    return {"r": r, "r_best": rb, "lag_s": lag, "rms_sim": float(np.sqrt(np.mean(a ** 2))),
            "rms_meas": float(np.sqrt(np.mean(b ** 2))), "rms_diff": float(np.sqrt(np.mean((a - b) ** 2))),
            "fs": fs, "n": int(t.size), "t": t, "sim": a, "meas": b, "f": f, "psd_sim": pa, "psd_meas": pb}


# measured column names -> the simulated monitor variable (accelerations in g)
SIMULATED = {"radial": "acc_lateral_g", "lateral": "acc_lateral_g", "tangential": "acc_tangential_g",
             "axial": "acc_axial_g", "longitudinal": "acc_axial_g"}


def simulated_variable(name: str) -> str:
    for key, var in SIMULATED.items():
        if key in name:
            return var
    raise CaseError("MEASURED column", name, "a name containing " + ", ".join(SIMULATED))


__all__ = ["Measured", "read_measured", "common_clock", "bandpass", "lagged_correlation", "compare",
           "simulated_variable", "SIMULATED", "G"]
