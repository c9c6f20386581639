"""Figures of a torsional run: surface torque and speeds in time, speed along MD."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plots.style import RPM, depth_axis, flat_span, plain_ticks, plt, save, show_units, unique_legend

__all__ = ["plot_torsion", "plot_speed_profile"]


def plot_torsion(ds, outdir: Path, units=None) -> list[Path]:
    """Write ``torque_speed.png`` and ``speed_profile.png`` into ``outdir`` (``units``: display
    units of the torque and depth axes, None = SI)."""
    outdir = Path(outdir)
    t = ds["time"].values
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a1.plot(t, ds["surface_torque"].values / 1e3, "k-", lw=0.8)
    for key, style, label in (("tau_m_estimate_N_m", "--", "τ_m (static friction)"),
                              ("min_torque_estimate_N_m", ":", "τ_m (1 − 2(1 − f_rat))")):
        if key in ds.attrs:
            a1.axhline(ds.attrs[key] / 1e3, ls=style, color="tab:red", label=label)
    a1.set_ylabel("surface torque (kN·m)")
    a1.legend(loc="lower right", fontsize=8)
    a2.plot(t, ds["top_speed"].values * 30 / np.pi, label="top")
    a2.plot(t, ds["bit_speed"].values * 30 / np.pi, label="bit", lw=0.8)
    a2.set_ylabel("speed (rpm)")
    a2.set_xlabel("time (s)")
    a2.legend()
    a1.set_title(ds.attrs.get("case_name", "torsional run"))
    for a in (a1, a2):
        a.grid(alpha=0.3)
        plain_ticks(a)
        flat_span(a)
    if t.size > 1:
        a2.set_xlim(t[0], t[-1])
    show_units(a1, "y", units, "torque")
    paths = [save(fig, outdir / "torque_speed.png")]
    paths.append(save(plot_speed_profile(ds, units), outdir / "speed_profile.png"))
    return paths


def plot_speed_profile(ds, units=None):
    """Spin speed along the string (MD down): one line per snapshot when there are few, else a
    time-MD map with cells centred on the snapshot times (no axis past the run)."""
    pt = ds["profile_time"].values
    md = ds["node_md"].values
    speed = ds["speed"].values * RPM
    name = ds.attrs.get("case_name", "torsional run")
    if pt.size < 12:
        fig, ax = plt.subplots(figsize=(6, 6))
        cmap = plt.get_cmap("viridis")
        for k, tk in enumerate(pt):
            ax.plot(speed[k], md, color=cmap(k / max(pt.size - 1, 1)), lw=1, label=f"t = {tk:.3g} s")
        ax.set_xlabel("spin speed (rpm)")
        depth_axis(ax, "MD (m)", float(md[0]), float(md[-1]))
        ax.grid(alpha=0.3)
        unique_legend(ax, fontsize=7)
        ax.set_title(f"{name}: speed along the string ({pt.size} snapshots)", fontsize=10)
    else:
        fig, ax = plt.subplots(figsize=(9, 5))
        im = ax.pcolormesh(pt, md, speed.T, shading="nearest", cmap="viridis")
        ax.set_xlim(pt[0], pt[-1])
        ax.set_xlabel("time (s)")
        depth_axis(ax, "MD (m)", float(md[0]), float(md[-1]))
        fig.colorbar(im, ax=ax, label="spin speed (rpm)")
        ax.set_title(f"{name}: speed along the string", fontsize=10)
    plain_ticks(ax)
    show_units(ax, "y", units, "depth")
    return fig
