"""One small record of scalar metrics per case and analysis (pure functions of a result).

Each analysis declares its metrics (name → unit, meaning) so a sweep's Dataset has the same
variables for every case, failed cases included (NaN). Names end in their SI unit where they
have one. Definitions:

tnd / static (per standard load case, ``<lc>`` in pick_up, slack_off, rotating_off_bottom,
rotary_drilling, sliding, back_reaming): ``hook_load_<lc>_N`` (tension at surface),
``surface_torque_<lc>_N_m``; tnd adds ``drag_<lc>_N`` (see :mod:`drillstring.tnd.result`) and the
longest buckled lengths over all load cases; static adds the largest wall contact force and von
Mises stress over all load cases.

modal: the first three natural frequencies at the first Campbell speed (Hz), the lowest critical
speed (rpm, first order) and the margin of the case's rpm to the nearest critical speed,
``|rpm - rpm_crit| / rpm`` (0: on a critical speed).

run (transient, after the start-up window ``t_from``; BHA = the components below the lowest
drill pipe or heavy-weight pipe; riser metrics only for a run coupled to a moving riser): stick-slip severity of the bit
(max − min)/(2 mean) of its spin; whirl at the monitor nearest the bit (net direction
= forward fraction − backward fraction, +1 all forward whirl; whirl frequency = mean |whirl
speed| / 2π); lateral acceleration in g (max and mean over time of the monitors, max over
monitors); the largest wall contact (impact) force of any node over the run; contact onsets
per metre of string; the largest von Mises equivalent stress at the monitors (the result file
keeps the equivalent stress, of which bending is the part that varies with whirl); mean hook
load, mean and max surface torque, fraction of time the bit is off bottom.
"""
from __future__ import annotations

import math

import numpy as np

from ..transient.postprocess import stick_slip_severity

__all__ = ["TND_METRICS", "STATIC_METRICS", "MODAL_METRICS", "RUN_METRICS", "tnd_metrics",
           "static_metrics", "modal_metrics", "run_metrics", "LOAD_CASES"]

LOAD_CASES = ("pick_up", "slack_off", "rotating_off_bottom", "rotary_drilling", "sliding", "back_reaming")

TND_METRICS: dict[str, tuple[str, str]] = {}
for _lc in LOAD_CASES:
    TND_METRICS[f"hook_load_{_lc}_N"] = ("N", f"hook load, {_lc.replace('_', ' ')} (soft string)")
    TND_METRICS[f"surface_torque_{_lc}_N_m"] = ("N m", f"surface torque, {_lc.replace('_', ' ')} (soft string)")
    TND_METRICS[f"drag_{_lc}_N"] = ("N", f"drag, {_lc.replace('_', ' ')} (soft string)")
TND_METRICS.update({
    "sinusoidal_buckled_max_m": ("m", "longest sinusoidally buckled length over the load cases"),
    "helical_buckled_max_m": ("m", "longest helically buckled length over the load cases"),
    "lockup_any": ("1", "1 if any load case locks up"),
})

STATIC_METRICS: dict[str, tuple[str, str]] = {}
for _lc in LOAD_CASES:
    STATIC_METRICS[f"hook_load_{_lc}_N"] = ("N", f"hook load, {_lc.replace('_', ' ')} (FE static)")
    STATIC_METRICS[f"surface_torque_{_lc}_N_m"] = ("N m", f"surface torque, {_lc.replace('_', ' ')} (FE static)")
STATIC_METRICS.update({
    "contact_force_max_N": ("N", "largest wall contact force of any node and load case (FE static)"),
    "von_mises_max_Pa": ("Pa", "largest von Mises stress of any element and load case (FE static)"),
    "bending_stress_max_Pa": ("Pa", "largest bending stress of any element and load case (FE static)"),
})

MODAL_METRICS = {
    "frequency_1_Hz": ("Hz", "first natural frequency"),
    "frequency_2_Hz": ("Hz", "second natural frequency"),
    "frequency_3_Hz": ("Hz", "third natural frequency"),
    "critical_speed_min_rpm": ("rpm", "lowest first-order critical speed in the Campbell range"),
    "critical_speed_margin": ("1", "|rpm - nearest critical speed| / rpm of the case"),
}

RUN_METRICS = {
    "stick_slip_severity": ("1", "bit stick-slip severity (max - min) / (2 mean) of the bit spin"),
    "whirl_direction": ("1", "forward minus backward whirl fraction at the monitor nearest the bit"),
    "whirl_frequency_Hz": ("Hz", "mean |whirl speed| / 2 pi at the monitor nearest the bit"),
    "lateral_acc_max_g": ("g", "largest lateral acceleration at the monitors"),
    "lateral_acc_mean_g": ("g", "largest time-mean lateral acceleration at a monitor"),
    "impact_force_max_N": ("N", "largest wall contact force of any node over the run"),
    "bha_impact_force_max_N": ("N", "largest wall contact force of a BHA node (below the drill pipe) over the run"),
    "riser_impact_force_max_N": ("N", "largest string force on the riser (a coupled riser run)"),
    "riser_impacts_per_m": ("1/m", "string-riser contact onsets per metre of string inside the riser"),
    "impacts_per_m": ("1/m", "contact onsets per metre of string"),
    "stress_eq_max_Pa": ("Pa", "largest von Mises equivalent stress at the monitors"),
    "hook_load_mean_N": ("N", "mean hook load"),
    "surface_torque_mean_N_m": ("N m", "mean surface torque"),
    "surface_torque_max_N_m": ("N m", "largest surface torque"),
    "bit_off_bottom_fraction": ("1", "fraction of samples with no WOB"),
}
del _lc


def _f(x) -> float:
    try:
        x = float(x)
    except (TypeError, ValueError):
        return float("nan")
    return x


def tnd_metrics(res) -> dict[str, float]:
    """Metrics of a :class:`~drillstring.tnd.TndResult`."""
    out = {k: float("nan") for k in TND_METRICS}
    sin = hel = 0.0
    lock = False
    for row in res.summary_rows():
        lc = row["load_case"]
        if lc in LOAD_CASES:
            out[f"hook_load_{lc}_N"] = _f(row["hook_load_N"])
            out[f"surface_torque_{lc}_N_m"] = _f(row["surface_torque_N_m"])
            out[f"drag_{lc}_N"] = _f(row["drag_N"])
        sin, hel = max(sin, row["sinusoidal_buckled_m"]), max(hel, row["helical_buckled_m"])
        lock = lock or bool(row["lockup"])
    out.update(sinusoidal_buckled_max_m=float(sin), helical_buckled_max_m=float(hel), lockup_any=float(lock))
    return out


def static_metrics(res) -> dict[str, float]:
    """Metrics of a :class:`~drillstring.fem.results.StaticResult`."""
    out = {k: float("nan") for k in STATIC_METRICS}
    for i, lc in enumerate(res.load_cases):
        if lc in LOAD_CASES:
            out[f"hook_load_{lc}_N"] = float(res.hook_load[i])
            out[f"surface_torque_{lc}_N_m"] = float(res.surface_torque[i])
    out["contact_force_max_N"] = float(np.nanmax(res.node["contact_force"]))
    out["von_mises_max_Pa"] = float(np.nanmax(res.elem["von_mises"]))
    out["bending_stress_max_Pa"] = float(np.nanmax(np.abs(res.elem["bending_stress"])))
    return out


def modal_metrics(res, case_rpm: float) -> dict[str, float]:
    """Metrics of a :class:`~drillstring.fem.results.ModalResult`; ``case_rpm`` in rev/min."""
    out = {k: float("nan") for k in MODAL_METRICS}
    f = np.asarray(res.frequency[0], float)
    for j in range(min(3, f.size)):
        out[f"frequency_{j + 1}_Hz"] = float(f[j])
    crit = [c["rpm"] for c in res.critical if float(c.get("order", 1.0)) == 1.0]
    if crit:
        out["critical_speed_min_rpm"] = float(min(crit))
        if case_rpm > 0:
            out["critical_speed_margin"] = float(min(abs(case_rpm - c) for c in crit) / case_rpm)
    return out


def run_metrics(ds, t_from: float = 0.0, bha_top_md: float | None = None) -> dict[str, float]:
    """Metrics of a transient results dataset (``xarray.Dataset`` of ``drillstring run``).

    ``t_from`` (s) drops the start-up transient from the time statistics; the per-node
    profiles (maximum contact force, contact onsets) cover the whole run as written.
    ``bha_top_md`` (m): top of the BHA, for the BHA's own impact force (seed 003 Fig. 13).
    """
    out = {k: float("nan") for k in RUN_METRICS}
    t = ds["time"].values
    keep = np.nonzero(t >= t_from - 1e-12)[0]
    if keep.size < 2:   # too short a run for the window: use all samples
        keep = np.arange(t.size)
    d = ds.isel(time=keep)
    has = lambda k: k in d.variables  # noqa: E731
    if has("bit_spin"):
        spin = d["bit_spin"].values
        out["stick_slip_severity"] = stick_slip_severity(spin[np.isfinite(spin)]) if np.isfinite(spin).any() else math.nan
    if has("monitor_md") and d.sizes.get("monitor", 0):
        j = int(np.argmax(ds["monitor_md"].values))   # the monitor nearest the bit
        if has("whirl_direction"):
            wd = d["whirl_direction"].values[:, j]
            out["whirl_direction"] = float(np.mean(wd > 0) - np.mean(wd < 0))
        if has("whirl_speed"):
            out["whirl_frequency_Hz"] = float(np.nanmean(np.abs(d["whirl_speed"].values[:, j])) / (2 * math.pi))
    if has("acc_lateral_g"):
        a = np.abs(d["acc_lateral_g"].values)
        out["lateral_acc_max_g"] = float(np.nanmax(a))
        out["lateral_acc_mean_g"] = float(np.nanmax(np.nanmean(a, axis=0)))
    if has("contact_force_max"):
        out["impact_force_max_N"] = float(np.nanmax(ds["contact_force_max"].values))
        if bha_top_md is not None and has("node_md"):
            bha = ds["node_md"].values >= bha_top_md - 1e-9
            if bha.any():
                out["bha_impact_force_max_N"] = float(np.nanmax(ds["contact_force_max"].values[bha]))
    elif has("contact_force"):
        out["impact_force_max_N"] = float(np.nanmax(d["contact_force"].values))
    if has("riser_contact_force_max"):
        out["riser_impact_force_max_N"] = float(np.nanmax(ds["riser_contact_force_max"].values))
    if has("riser_impacts_per_m"):
        out["riser_impacts_per_m"] = float(np.nanmean(ds["riser_impacts_per_m"].values))
    if has("impacts") and has("node_md"):
        md = ds["node_md"].values
        length = float(md.max() - md.min())
        if length > 0:
            out["impacts_per_m"] = float(np.nansum(ds["impacts"].values) / length)
    if has("stress_eq"):
        out["stress_eq_max_Pa"] = float(np.nanmax(d["stress_eq"].values))
    if has("hook_load"):
        out["hook_load_mean_N"] = float(np.nanmean(d["hook_load"].values))
    if has("surface_torque"):
        out["surface_torque_mean_N_m"] = float(np.nanmean(d["surface_torque"].values))
        out["surface_torque_max_N_m"] = float(np.nanmax(d["surface_torque"].values))
    if has("wob"):
        out["bit_off_bottom_fraction"] = float(np.mean(d["wob"].values <= 0))
    return out
