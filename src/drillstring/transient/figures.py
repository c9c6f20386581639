"""Figures of a transient results dataset (matplotlib, Agg): what ``drillstring plot`` draws.

* ``orbits.png`` — lateral displacement at each monitor (w right side across, v high side up,
  mm, equal scale) inside the clearance circle of the wall, titled by the monitor's MD;
* ``monitors.png`` — radial displacement, whirl speed, spin speed (rpm), contact force and
  friction torque at the monitors vs time;
* ``profiles.png`` — mean and maximum contact force and friction force per length (N/m),
  friction torque per length, impacts per metre along MD (depth down); impacts only where the
  peak contact force is a real contact (:data:`IMPACT_FORCE`);
* ``surface.png`` — hook load, surface torque, WOB, TOB and bit speed vs time.

Every function takes ``units`` (a :class:`~drillstring.display_units.DisplayUnits`, None = SI):
in field units in, ft, klbf, ft·lbf, lbf/ft (:func:`drillstring.plots.style.show_units`).
"""
from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from ..case import case_from_dict  # noqa: E402
from ..fem.results import tributary_length  # noqa: E402
from ..plots.style import (RPM, depth_axis, equal_extent, flat_span, no_data, plain_ticks, scale_axis,  # noqa: E402
                           show_units, unique_legend)
from ..errors import DrillstringError  # noqa: E402
from ..fem.build import wall_contact_of  # noqa: E402
from .build import mesh_of  # noqa: E402
from .postprocess import monitor_labels  # noqa: E402


#: smallest peak contact force (N) at a node for its contact onsets to count as impacts in the
#: profile figure: below it a "contact" is round-off at the wall (a 1e-288 N touch), not an impact
IMPACT_FORCE = 1.0


def _clearances(ds):
    case = json.loads(ds.attrs["case_json"])
    try:
        c = case_from_dict(case)
        mesh = mesh_of(c)
        return wall_contact_of(mesh, delta_s=None).clearance[ds["monitor_node"].values]
    except (DrillstringError, OSError):   # the case may not rebuild (a survey file moved): no circle
        return None


def _case_name(ds) -> str:
    try:
        return str(json.loads(ds.attrs.get("case_json", "{}")).get("name", "")) or ds.attrs.get("case_name", "")
    except (TypeError, ValueError):
        return str(ds.attrs.get("case_name", ""))


def _monitor_titles(ds, units=None) -> list[str]:
    labels = monitor_labels(ds)
    md = ds["monitor_md"].values
    out = []
    for j in range(ds.sizes["monitor"]):
        lab = labels[j] if j < len(labels) else ""
        where = f"MD {md[j]:.0f} m" if units is None else f"MD {units.format(md[j], 'depth', 0)}"
        out.append(where if (not lab or lab.startswith(("node", "MD"))) else f"{lab}, {where}")
    return out


def plot_orbits(ds: xr.Dataset, units=None):
    """Orbits at the monitors inside the wall circle (mm, equal scale)."""
    titles = _monitor_titles(ds, units)
    nm = ds.sizes["monitor"]
    cl = _clearances(ds)
    ncol = min(nm, 3)
    nrow = int(np.ceil(nm / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4 * ncol, 4.2 * nrow), squeeze=False)
    a = np.linspace(0, 2 * np.pi, 200)
    for j in range(nm):
        ax = axes.flat[j]
        vv, ww = ds["v"].values[:, j] * 1e3, ds["w"].values[:, j] * 1e3
        ok = np.isfinite(vv) & np.isfinite(ww)
        c = float(cl[j] * 1e3) if cl is not None and np.isfinite(cl[j]) else None
        if c is not None and c > 0:
            ax.plot(c * np.cos(a), c * np.sin(a), "k--", lw=0.8, label="wall")
        elif c is not None:   # blades as wide as the hole: the node sits in the wall
            ax.text(0.5, 0.9, "no radial clearance (full-gauge):\nthe wall holds it", transform=ax.transAxes,
                    ha="center", fontsize=7, color="0.3")
        if ok.any():
            ax.plot(ww[ok], vv[ok], lw=0.6, color="C0")
            ax.plot(ww[ok][-1], vv[ok][-1], "o", ms=3, color="C3", label="end")
            span = max(np.ptp(vv[ok]), np.ptp(ww[ok]))
            spans = (f"{span:.2g} mm" if units is None or units.system == "si"
                     else f"{units(span / 1e3, 'displacement'):.2g} {units.unit('displacement')}")
            ax.text(0.02, 0.02, f"orbit spans {spans}", transform=ax.transAxes, fontsize=7, color="0.3")
        else:
            no_data(ax, "no lateral motion recorded")
        half = 1.1 * c if c else max(np.nanmax(np.abs(np.r_[vv[ok], ww[ok]])) if ok.any() else 1.0, 1.0)
        equal_extent(ax, [-half, half], [-half, half], half, pad=0.0)
        ax.set_title(titles[j], fontsize=9)
        ax.set_xlabel("right side w (mm)")
        ax.set_ylabel("high side v (mm)")
        show_units(ax, "x", units, "displacement")
        show_units(ax, "y", units, "displacement")
        ax.grid(alpha=0.3)
    for k in range(nm, nrow * ncol):
        axes.flat[k].axis("off")
    fig.suptitle(f"{_case_name(ds)}: orbits (looking down-hole)")
    fig.tight_layout()
    return fig


def plot_monitors(ds: xr.Dataset, units=None):
    """Radial displacement, whirl speed, spin, contact force, friction torque at the monitors vs time."""
    t = ds["time"].values
    titles = _monitor_titles(ds, units)
    fig, axes = plt.subplots(5, 1, figsize=(9, 12), sharex=True)
    for j in range(ds.sizes["monitor"]):
        axes[0].plot(t, ds["radial"].values[:, j] * 1e3, lw=0.7, label=titles[j])
        axes[1].plot(t, ds["whirl_speed"].values[:, j] * RPM, lw=0.7)
        axes[2].plot(t, ds["spin"].values[:, j] * RPM, lw=0.7)
        axes[3].plot(t, ds["contact_force"].values[:, j] / 1e3, lw=0.7)
        axes[4].plot(t, ds["friction_torque"].values[:, j], lw=0.7)
    for ax, yl in zip(axes, ("radial displacement (mm)", "whirl speed (rpm, + forward)", "spin (rpm)",
                             "contact force (kN)", "friction torque (N·m)")):
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
        plain_ticks(ax)
        flat_span(ax)
    for ax, q, drawn in ((axes[0], "displacement", None), (axes[3], "force", None), (axes[4], "torque", "N*m")):
        show_units(ax, "y", units, q, drawn)
    axes[0].legend(fontsize=7, ncol=3)
    axes[-1].set_xlabel("time (s)")
    axes[-1].set_xlim(t[0], t[-1]) if t.size > 1 else None
    fig.suptitle(f"{_case_name(ds)}: monitors")
    fig.tight_layout()
    return fig


def _bha_top(ds, md) -> float:
    try:
        from ..plots.bha import bha_window
        return float(bha_window(case_from_dict(json.loads(ds.attrs["case_json"])).drillstring())[0])
    except (DrillstringError, OSError, KeyError, ValueError):
        return float(md[-1] - 0.05 * (md[-1] - md[0]))


def plot_profiles(ds: xr.Dataset, units=None):
    """Contact and friction per length, friction torque per length, impacts per metre along MD.

    Depth down; the top row is the whole string on a scale set by the string above the BHA
    (the BHA's stabilizer forces, tens of times larger, would flatten it), the bottom row the BHA.
    """
    md = ds["node_md"].values
    lt = np.maximum(tributary_length(md), 1e-12)
    top = _bha_top(ds, md)
    above = md < top
    real = ds["contact_force_max"].values >= IMPACT_FORCE
    series = [("contact force (N/m)", ds["contact_force_mean"].values / lt, ds["contact_force_max"].values / lt),
              ("friction force (N/m)", ds["friction_force_mean"].values / lt, ds["friction_force_max"].values / lt),
              ("friction torque (N·m/m)", ds["friction_torque_mean"].values / lt,
               ds["friction_torque_max"].values / lt),
              ("impacts per metre", np.where(real, ds["impacts_per_m"].values, 0.0), None)]
    start = float(ds.attrs.get("profile_start_s", 0.0))
    t_end = float(ds["time"].values[-1]) if "time" in ds and ds["time"].size else 0.0
    early = start >= t_end      # the run ended before output.profile_start
    empty_why = (f"no profiles:\nthey start at {start:g} s,\nthe run ended at {t_end:.3g} s" if early else
                 "zero all along\n(no wall contact recorded)")
    fig, axes = plt.subplots(2, 4, figsize=(13, 10), gridspec_kw={"height_ratios": [3, 2]})
    for r, sel in ((0, slice(None)), (1, md >= top)):
        for c, (xl, mean, mx) in enumerate(series):
            ax = axes[r, c]
            ax.plot(mean[sel], md[sel], lw=1, color="C3" if mx is None else "C0",
                    label="count" if mx is None else "mean")
            if mx is not None:
                ax.plot(mx[sel], md[sel], lw=0.7, color="C1", label="max")
            ax.set_xlim(left=0)
            if r == 0 and above.any():   # scale of the string above the BHA
                ref = np.nanmax(np.r_[mean[above], mx[above] if mx is not None else []])
                if np.isfinite(ref) and ref > 0 and np.nanmax(mx if mx is not None else mean) > 1.5 * ref:
                    ax.set_xlim(0, 1.3 * ref)
                    ax.text(0.97, 0.02, "BHA off scale:\nsee below", transform=ax.transAxes, ha="right",
                            fontsize=7, color="0.3")
                ax.axhspan(top, md[-1], color="0.85", alpha=0.5, lw=0)
            ax.set_xlabel(xl)
            ax.grid(alpha=0.3)
            depth_axis(ax, "MD (m)" if c == 0 else "", float(md[sel][0]), float(md[sel][-1]))
            show_units(ax, "y", units, "depth")
            if c < 3:
                show_units(ax, "x", units, ("force_per_length", "force_per_length", "torque_per_length")[c])
            elif units is not None and units.system != "si":   # impacts per metre → per foot
                scale_axis(ax.xaxis, 1.0 / units.factor("depth"))
                ax.set_xlabel(f"impacts per {units.unit('depth')}")
        if not np.any(series[3][1][sel] > 0):
            no_data(axes[r, 3], empty_why if early else "no impacts")
        for c in range(3):       # a profile that is zero all along: say so rather than leave it blank
            if not np.any(np.nan_to_num(series[c][2][sel]) > 0):
                no_data(axes[r, c], empty_why)
    axes[0, 3].set_title(f"onsets where peak contact ≥ {IMPACT_FORCE:g} N", fontsize=8)
    axes[1, 0].set_title("BHA (shaded above)", fontsize=8)
    unique_legend(axes[0, 0], fontsize=8, loc="upper right")
    fig.suptitle(f"{_case_name(ds)}: profiles along the string")
    fig.tight_layout()
    return fig


def plot_surface(ds: xr.Dataset, units=None):
    """Hook load, surface torque, WOB, TOB and bit speed vs time."""
    t = ds["time"].values
    fig, axes = plt.subplots(5, 1, figsize=(9, 11), sharex=True)
    for ax, key, scale, yl in ((axes[0], "hook_load", 1e-3, "hook load (kN)"),
                               (axes[1], "surface_torque", 1e-3, "surface torque (kN·m)"),
                               (axes[2], "wob", 1e-3, "WOB (kN)"), (axes[3], "tob", 1e-3, "TOB (kN·m)"),
                               (axes[4], "bit_spin", RPM, "bit speed (rpm)")):
        ax.plot(t, ds[key].values * scale, lw=0.8)
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
        plain_ticks(ax)
        flat_span(ax)
        if key != "bit_spin":
            show_units(ax, "y", units, "torque" if key in ("surface_torque", "tob") else "force")
    axes[-1].set_xlabel("time (s)")
    if t.size > 1:
        axes[-1].set_xlim(t[0], t[-1])
    fig.suptitle(f"{_case_name(ds)}: surface and bit")
    fig.tight_layout()
    return fig


def plot_transient(ds: xr.Dataset, outdir, prefix: str = "", units=None) -> list[Path]:
    """Write orbits, monitors, profiles and surface figures of ``ds`` into ``outdir``; returns the
    paths (``units``: display units of the axes, None = SI)."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, make in (("orbits", plot_orbits), ("monitors", plot_monitors), ("profiles", plot_profiles),
                       ("surface", plot_surface)):
        fig = make(ds, units)
        paths.append(outdir / f"{prefix}{name}.png")
        fig.savefig(paths[-1], dpi=110)
        plt.close(fig)
    return paths


__all__ = ["plot_transient", "plot_orbits", "plot_monitors", "plot_profiles", "plot_surface", "IMPACT_FORCE"]
