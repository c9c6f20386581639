"""Post-processing of a transient results dataset (pure functions of an ``xarray.Dataset``).

All functions take the dataset written by :func:`drillstring.transient.run_transient` (opened
with ``xarray.open_dataset``) and a start time ``t_from`` that drops the start-up transient.
"""
from __future__ import annotations

import json

import numpy as np
import xarray as xr


def _after(ds: xr.Dataset, t_from: float) -> xr.Dataset:
    return ds.isel(time=np.nonzero(ds["time"].values >= t_from - 1e-12)[0])


def monitor_labels(ds: xr.Dataset) -> list[str]:
    """Names of the monitor nodes: the ``monitor_label`` coordinate (the JSON attribute
    ``monitor_labels`` of files written before it is read too)."""
    if "monitor_label" in ds.variables:
        return [str(x) for x in ds["monitor_label"].values]
    return json.loads(ds.attrs.get("monitor_labels", "[]"))


def lateral_motion(ds: xr.Dataset, t_from: float = 0.0) -> dict[str, np.ndarray]:
    """Per monitor: range of v and w (m), maximum radial displacement (m), contact fraction."""
    d = _after(ds, t_from)
    return {"md": ds["monitor_md"].values,
            "v_range": (d["v"].max("time") - d["v"].min("time")).values,
            "w_range": (d["w"].max("time") - d["w"].min("time")).values,
            "radial_max": d["radial"].max("time").values,
            "radial_mean": d["radial"].mean("time").values,
            "v_mean": d["v"].mean("time").values,
            "contact_fraction": (d["contact_force"] > 0).mean("time").values}


def whirl(ds: xr.Dataset, t_from: float = 0.0) -> dict[str, np.ndarray]:
    """Per monitor: fractions of time in forward and backward whirl, mean and RMS whirl speed."""
    d = _after(ds, t_from)
    direction = d["whirl_direction"]
    return {"forward_fraction": (direction > 0).mean("time").values,
            "backward_fraction": (direction < 0).mean("time").values,
            "whirl_speed_mean": d["whirl_speed"].mean("time").values,
            "whirl_speed_rms": np.sqrt((d["whirl_speed"] ** 2).mean("time")).values}


def stick_slip_severity(spin: np.ndarray) -> float:
    """(max − min) / (2 · mean) of a spin-speed series (0: steady; ≥ 1: the string stops)."""
    spin = np.asarray(spin, float)
    mean = spin.mean()
    if abs(mean) < 1e-12:
        return float("nan")
    return float((spin.max() - spin.min()) / (2.0 * abs(mean)))


def stick_slip(ds: xr.Dataset, t_from: float = 0.0) -> dict[str, np.ndarray]:
    """Stick-slip severity of the bit and of each monitor node."""
    d = _after(ds, t_from)
    return {"bit": stick_slip_severity(d["bit_spin"].values),
            "monitors": np.array([stick_slip_severity(d["spin"].values[:, j]) for j in range(d.sizes["monitor"])])}


def whole_well_friction(ds: xr.Dataset) -> float:
    """Friction resistance of the whole string (N): the sum along the string of the mean
    wall friction force per node (seed 000 Fig. 5a's 'friction of the whole well section')."""
    return float(ds["friction_force_mean"].sum())


def section_friction(ds: xr.Dataset, bounds=(0.0, 1400.0, 2000.0, np.inf)) -> list[float]:
    """Sum of the mean friction force (N) per MD section (default: seed 000's vertical,
    deflecting and 'horizontal' sections)."""
    md = ds["node_md"].values
    f = ds["friction_force_mean"].values
    return [float(f[(md >= a) & (md < b)].sum()) for a, b in zip(bounds[:-1], bounds[1:])]


def mean_hook_load(ds: xr.Dataset, t_from: float = 0.0) -> float:
    return float(_after(ds, t_from)["hook_load"].mean())


def drag(hook_reference: float, hook_out: float, hook_in: float) -> dict[str, float]:
    """Lifting drag (pick-up minus reference) and lowering drag (reference minus slack-off), N."""
    return {"lifting": hook_out - hook_reference, "lowering": hook_reference - hook_in}


def friction_torque_at_monitors(ds: xr.Dataset, t_from: float = 0.0) -> dict[str, np.ndarray]:
    """Mean, maximum and fluctuation (max − min) of the friction torque at the monitors (N·m)."""
    d = _after(ds, t_from)["friction_torque"]
    return {"md": ds["monitor_md"].values, "mean": d.mean("time").values, "max": d.max("time").values,
            "range": (d.max("time") - d.min("time")).values}


def summary(ds: xr.Dataset, t_from: float = 0.0) -> dict:
    """One dict of the headline numbers of a run."""
    d = _after(ds, t_from)
    return {"hook_load_mean_N": float(d["hook_load"].mean()),
            "surface_torque_mean_Nm": float(d["surface_torque"].mean()),
            "wob_mean_N": float(d["wob"].mean()), "tob_mean_Nm": float(d["tob"].mean()),
            "whole_well_friction_N": whole_well_friction(ds),
            "bit_stick_slip": stick_slip(ds, t_from)["bit"],
            "impacts_total": float(ds["impacts"].sum()),
            "bit_off_bottom_fraction": float((d["wob"] <= 0).mean())}


__all__ = ["lateral_motion", "whirl", "stick_slip_severity", "stick_slip", "whole_well_friction",
           "section_friction", "mean_hook_load", "drag", "friction_torque_at_monitors", "summary",
           "monitor_labels"]
