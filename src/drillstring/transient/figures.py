"""Figures of a transient results dataset (matplotlib, Agg): what ``drillstring plot`` draws.

* ``orbits.png`` — lateral displacement at each monitor (v high side, w right side) with the
  clearance circle of the wall;
* ``monitors.png`` — radial displacement, whirl speed, spin speed, contact force and
  friction torque at the monitors vs time;
* ``profiles.png`` — mean and maximum contact force, friction force and friction torque
  along MD, impacts per metre;
* ``surface.png`` — hook load, surface torque, WOB and TOB vs time.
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
from ..errors import DrillstringError  # noqa: E402
from ..fem.build import wall_contact_of  # noqa: E402
from .build import mesh_of  # noqa: E402
from .postprocess import monitor_labels  # noqa: E402


def _clearances(ds):
    case = json.loads(ds.attrs["case_json"])
    try:
        c = case_from_dict(case)
        mesh = mesh_of(c)
        return wall_contact_of(mesh, delta_s=None).clearance[ds["monitor_node"].values]
    except (DrillstringError, OSError):   # the case may not rebuild (a survey file moved): no circle
        return None


def plot_transient(ds: xr.Dataset, outdir, prefix: str = "") -> list[Path]:
    """Write the figures of ``ds`` into ``outdir``; returns the paths."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    labels = monitor_labels(ds)
    t = ds["time"].values
    nm = ds.sizes["monitor"]
    paths = []
    # orbits
    cl = _clearances(ds)
    ncol = min(nm, 3)
    nrow = int(np.ceil(nm / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4 * ncol, 4 * nrow), squeeze=False)
    for j in range(nm):
        ax = axes.flat[j]
        vv, ww = ds["v"].values[:, j] * 1e3, ds["w"].values[:, j] * 1e3
        ax.plot(ww, vv, lw=0.6)
        title = f"{labels[j] if j < len(labels) else j} (node {int(ds['monitor_node'][j])})"
        span = max(np.nanmax(vv) - np.nanmin(vv), np.nanmax(ww) - np.nanmin(ww), 1e-9)
        if cl is not None and span > 0.05 * cl[j] * 1e3:
            a = np.linspace(0, 2 * np.pi, 200)
            ax.plot(cl[j] * 1e3 * np.cos(a), cl[j] * 1e3 * np.sin(a), "k--", lw=0.8)
            ax.set_aspect("equal")
        else:   # a node lying on the wall moves microns: zoom on its orbit
            ax.set_aspect("equal", adjustable="datalim")
            if cl is not None:
                title += f"\nzoomed; wall at {cl[j] * 1e3:.1f} mm"
            ax.ticklabel_format(useOffset=False)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("right side w (mm)")
        ax.set_ylabel("high side v (mm)")
    for k in range(nm, nrow * ncol):
        axes.flat[k].axis("off")
    fig.tight_layout()
    paths.append(outdir / f"{prefix}orbits.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    # monitors vs time
    fig, axes = plt.subplots(5, 1, figsize=(9, 12), sharex=True)
    for j in range(nm):
        lab = labels[j] if j < len(labels) else str(j)
        axes[0].plot(t, ds["radial"].values[:, j] * 1e3, lw=0.7, label=lab)
        axes[1].plot(t, ds["whirl_speed"].values[:, j], lw=0.7)
        axes[2].plot(t, ds["spin"].values[:, j], lw=0.7)
        axes[3].plot(t, ds["contact_force"].values[:, j] / 1e3, lw=0.7)
        axes[4].plot(t, ds["friction_torque"].values[:, j], lw=0.7)
    for ax, yl in zip(axes, ("radial (mm)", "whirl speed (rad/s)", "spin (rad/s)", "contact force (kN)",
                             "friction torque (N·m)")):
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=3)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    paths.append(outdir / f"{prefix}monitors.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    # profiles along MD
    md = ds["node_md"].values
    fig, axes = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    for ax, key, scale, yl in ((axes[0], "contact_force", 1e-3, "contact force (kN)"),
                               (axes[1], "friction_force", 1e-3, "friction force (kN)"),
                               (axes[2], "friction_torque", 1.0, "friction torque (N·m)")):
        ax.plot(md, ds[f"{key}_mean"].values * scale, label="mean")
        ax.plot(md, ds[f"{key}_max"].values * scale, label="max", lw=0.7)
        ax.set_ylabel(yl)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    axes[3].plot(md, ds["impacts_per_m"].values)
    axes[3].set_ylabel("impacts per metre")
    axes[3].set_xlabel("MD (m)")
    axes[3].grid(alpha=0.3)
    fig.tight_layout()
    paths.append(outdir / f"{prefix}profiles.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    # surface and bit
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    for ax, key, scale, yl in ((axes[0], "hook_load", 1e-3, "hook load (kN)"),
                               (axes[1], "surface_torque", 1e-3, "surface torque (kN·m)"),
                               (axes[2], "wob", 1e-3, "WOB (kN)"), (axes[3], "tob", 1e-3, "TOB (kN·m)")):
        ax.plot(t, ds[key].values * scale, lw=0.8)
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    paths.append(outdir / f"{prefix}surface.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    return paths


__all__ = ["plot_transient"]
