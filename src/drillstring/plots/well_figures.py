"""Figures of the well and the string: vertical section, plan view, 3-D path, DLS, schematic."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .style import plt, save

__all__ = ["well_figures", "string_schematic"]

_COLOURS = {"bit": "k", "drill_collar": "tab:brown", "nonmag_collar": "tab:olive",
            "heavy_weight": "tab:purple", "drill_pipe": "tab:blue", "stabilizer": "tab:red",
            "mwd": "tab:green", "motor": "tab:orange", "sub": "tab:gray", "pipe": "tab:gray"}


def well_figures(case, outdir: Path) -> list[Path]:
    """Write ``vertical_section.png``, ``plan_view.png``, ``path_3d.png``, ``dls.png``."""
    traj = case.trajectory()
    pts = traj.at(np.linspace(traj.top, traj.td, 600))
    n, e, z = pts.xyz.T
    vs_azi = float(np.arctan2(traj.east[-1] - traj.east[0], traj.north[-1] - traj.north[0]))
    vs = (n - n[0]) * np.cos(vs_azi) + (e - e[0]) * np.sin(vs_azi)
    ds = case.drillstring()
    out = []

    fig, ax = plt.subplots(figsize=(6, 5))
    ax.plot(vs, z, "k-")
    bha = (pts.md >= ds.top_md) & (pts.md <= ds.bit_md)
    ax.plot(vs[bha], z[bha], color="tab:blue", lw=3, alpha=0.4, label="string")
    ax.invert_yaxis()
    ax.set_xlabel(f"vertical section along {np.degrees(vs_azi) % 360:.1f}° (m)")
    ax.set_ylabel("TVD (m)")
    ax.set_title(f"{case.name}: vertical section")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")
    out.append(save(fig, outdir / "vertical_section.png"))

    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(e, n, "k-")
    ax.plot(e[0], n[0], "go", label="top")
    ax.plot(e[-1], n[-1], "rs", label="TD")
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("plan view")
    ax.legend()
    out.append(save(fig, outdir / "plan_view.png"))

    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(e, n, z, "k-")
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_zlabel("TVD (m)")
    ax.invert_zaxis()
    ax.set_title("3-D path")
    out.append(save(fig, outdir / "path_3d.png"))

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.step(traj.md, traj.dls_deg_per_30m, where="pre", color="k")
    ax.set_xlabel("MD (m)")
    ax.set_ylabel("DLS (°/30 m)")
    ax2 = ax.twinx()
    ax2.plot(traj.md, np.degrees(traj.inc), color="tab:blue")
    ax2.set_ylabel("inclination (°)", color="tab:blue")
    ax.set_title("dogleg severity and inclination")
    out.append(save(fig, outdir / "dls.png"))
    out.append(string_schematic(case, outdir / "string_schematic.png"))
    return out


def string_schematic(case, path: Path) -> Path:
    """Side view of the string against the hole, with the BHA magnified."""
    ds = case.drillstring()
    hole = case.hole()
    fig, axes = plt.subplots(1, 2, figsize=(8, 6), gridspec_kw={"width_ratios": [1, 2]})
    below = 0.0  # length of the BHA proper: everything below the lowest HWDP or drill pipe
    for p in ds.components:
        if p.kind in ("heavy_weight", "drill_pipe"):
            break
        below += p.length
    bha_top = max(ds.top_md, ds.bit_md - max(30.0, 1.5 * below))
    for ax, (lo, hi), title in ((axes[0], (ds.top_md, ds.bit_md), "whole string"),
                                (axes[1], (bha_top, ds.bit_md), "bottom-hole assembly")):
        md = np.linspace(lo, hi, 400)
        r = hole.diameter_at(md) / 2 * 1e3
        ax.fill_betweenx(md, -r, r, color="0.9", step="mid", label="hole")
        for p in ds.components:
            a, b = max(p.md_top, lo), min(p.md_bottom, hi)
            if b <= a:
                continue
            c = _COLOURS.get(p.kind, "tab:gray")
            ro = p.spec.contact_od / 2 * 1e3 if p.kind == "stabilizer" else p.od / 2 * 1e3
            ax.fill_betweenx([a, b], -ro, ro, color=c, alpha=0.8, label=p.label())
            if p.id > 0:
                ax.fill_betweenx([a, b], -p.id / 2e-3, p.id / 2e-3, color="white")
        ax.set_ylim(hi, lo)
        ax.set_xlabel("radius (mm)")
        ax.set_title(title)
    axes[0].set_ylabel("MD (m)")
    handles, labels = axes[1].get_legend_handles_labels()
    uniq = dict(zip(labels, handles))
    axes[1].legend(uniq.values(), uniq.keys(), fontsize=7, loc="upper right")
    return save(fig, path)
