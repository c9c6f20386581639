"""Figures of the well and the string: vertical section, plan view, 3-D path, DLS, schematic.

Geometry at equal scale (a vertical well is a straight line in a square window, never noise on
a ±0.04 m axis), depth down everywhere (:mod:`drillstring.plots.style`).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.patches import Patch, Rectangle

from .bha import bha_length, bha_window
from .style import depth_axis, equal_extent, no_data, plain_ticks, plt, save, show_units, unique_legend

__all__ = ["well_figures", "string_schematic", "bha_length"]

_COLOURS = {"bit": "k", "drill_collar": "tab:brown", "nonmag_collar": "tab:olive",
            "heavy_weight": "tab:purple", "drill_pipe": "tab:blue", "stabilizer": "tab:red",
            "mwd": "tab:green", "motor": "tab:orange", "sub": "tab:gray", "pipe": "tab:gray"}
# hole sections: open hole in a formation colour, cased and riser sections as a steel wall
_HOLE = {"open_hole": ("#e8dcc0", "open hole"), "casing": ("#9aa5b1", "casing"),
         "riser": ("#6f8fb0", "riser")}


def _min_half(traj) -> float:
    """Smallest half-extent of a geometry window: 5 % of the TVD, at least 10 m."""
    return max(0.05 * float(np.ptp(traj.tvd)), 10.0)


def well_figures(case, outdir: Path, units=None) -> list[Path]:
    """Write ``vertical_section.png``, ``plan_view.png``, ``path_3d.png``, ``dls.png``, ``string_schematic.png``.

    ``units``: a :class:`~drillstring.display_units.DisplayUnits` (None: SI) for the axes and labels.
    """
    outdir = Path(outdir)
    from ..display_units import DisplayUnits
    u = units or DisplayUnits("si")
    traj = case.trajectory()
    pts = traj.at(np.linspace(traj.top, traj.td, 600))
    n, e, z = pts.xyz.T
    dep = np.hypot(traj.east[-1] - traj.east[0], traj.north[-1] - traj.north[0])
    vs_azi = float(np.arctan2(traj.east[-1] - traj.east[0], traj.north[-1] - traj.north[0])) if dep > 1e-6 else 0.0
    vs = (n - n[0]) * np.cos(vs_azi) + (e - e[0]) * np.sin(vs_azi)
    ds = case.drillstring()
    mh = _min_half(traj)
    out = []

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(vs, z, "k-", lw=1, label="well path")
    s = (pts.md >= ds.top_md) & (pts.md <= ds.bit_md)
    ax.plot(vs[s], z[s], color="tab:blue", lw=3, alpha=0.4, label="string")
    ax.plot(vs[-1], z[-1], "rs", ms=5, label=f"TD {u.format(traj.td, 'depth', 0)} MD")
    ax.invert_yaxis()
    equal_extent(ax, vs, z, mh)
    ax.set_xlabel(f"vertical section along {np.degrees(vs_azi) % 360:.1f}° (m)")
    ax.set_ylabel("TVD (m)")
    show_units(ax, "x", units, "depth")
    show_units(ax, "y", units, "depth")
    ax.set_title(f"{case.name}: vertical section")
    ax.grid(alpha=0.3)
    unique_legend(ax, loc="best", fontsize=8)
    out.append(save(fig, outdir / "vertical_section.png"))

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(e, n, "k-", lw=1)
    ax.plot(e[0], n[0], "go", label="wellhead")
    ax.plot(e[-1], n[-1], "rs", label="TD")
    equal_extent(ax, e, n, mh)
    if dep < 0.01 * mh:
        ax.text(0.5, 0.1, f"vertical well: departure at TD {u.format(dep, 'depth', 2)}", transform=ax.transAxes,
                ha="center", fontsize=9, color="0.3")
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    show_units(ax, "x", units, "depth")
    show_units(ax, "y", units, "depth")
    ax.set_title(f"{case.name}: plan view")
    ax.grid(alpha=0.3)
    unique_legend(ax, fontsize=8)
    out.append(save(fig, outdir / "plan_view.png"))

    fig = plt.figure(figsize=(6.5, 6.5))
    ax = fig.add_subplot(projection="3d")
    ax.plot(e, n, z, "k-", lw=1)
    ax.plot(e[s], n[s], z[s], color="tab:blue", lw=3, alpha=0.4)
    # equal scale on all three axes: one half-extent, centred on the path
    half = max(0.5 * float(max(np.ptp(e), np.ptp(n), np.ptp(z))), mh) * 1.05
    ce, cn, cz = (0.5 * (a.min() + a.max()) for a in (e, n, z))
    ax.set_xlim(ce - half, ce + half)
    ax.set_ylim(cn - half, cn + half)
    ax.set_zlim(cz + half, cz - half)   # TVD down
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_zlabel("TVD (m)")
    for which in "xyz":
        show_units(ax, which, units, "depth")
    ax.set_title(f"{case.name}: 3-D path (equal scale)")
    out.append(save(fig, outdir / "path_3d.png"))

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8, 6), sharey=True)
    dls = traj.dls_deg_per_30m
    # dls[i] belongs to the interval md[i-1]..md[i]: a constant over each interval, depth down
    a1.plot(np.repeat(dls[1:], 2), np.column_stack([traj.md[:-1], traj.md[1:]]).ravel(), color="k", lw=1)
    a1.set_xlim(0, max(1.0, 1.15 * float(np.max(dls))))
    a1.set_xlabel("DLS (°/30 m)")
    if np.max(dls) < 1e-6:
        no_data(a1, "straight hole:\nDLS = 0")
    show_units(a1, "x", units, "dls")
    a2.plot(np.degrees(traj.inc), traj.md, color="tab:blue", lw=1)
    inc_max = float(np.degrees(traj.inc.max()))
    a2.set_xlim(0, max(5.0, 1.1 * inc_max))
    a2.set_xlabel("inclination (°)")
    if inc_max < 0.1:   # the line lies on the axis: say it
        no_data(a2, "vertical hole:\ninclination 0°")
    depth_axis(a1, "MD (m)", traj.top, traj.td)
    for a in (a1, a2):
        a.grid(alpha=0.3)
        plain_ticks(a)
    show_units(a1, "y", units, "depth")
    fig.suptitle(f"{case.name}: dogleg severity and inclination")
    out.append(save(fig, outdir / "dls.png"))
    out.append(string_schematic(case, outdir / "string_schematic.png", units))
    return out


def string_schematic(case, path: Path, units=None) -> Path:
    """Side view of the string in the hole (whole string and the BHA magnified).

    Components too short to see at the scale of a panel (a bit, a stabilizer's blades) are
    drawn at a minimum height of 0.6 % of the panel, so none disappears; hole sections are
    coloured by kind (open hole, casing, riser).
    """
    ds = case.drillstring()
    hole = case.hole()
    fig, axes = plt.subplots(1, 2, figsize=(9, 7), gridspec_kw={"width_ratios": [1, 2]})
    bha_top = bha_window(ds)[0]
    rmax = 0.0
    for ax, (lo, hi), title in ((axes[0], (ds.top_md, ds.bit_md), "whole string"),
                                (axes[1], (bha_top, ds.bit_md), "bottom-hole assembly")):
        hmin = 0.006 * (hi - lo)   # smallest drawn height (m) of a component in this panel
        for sec in hole.sections:
            a, b = max(sec.md_top, lo), min(sec.md_bottom, hi)
            if b <= a:
                continue
            colour, word = _HOLE.get(sec.kind, ("0.85", sec.kind.replace("_", " ")))
            r = sec.diameter / 2 * 1e3
            rmax = max(rmax, r)
            ax.add_patch(Rectangle((-r * 1.25, a), 0.25 * r, b - a, color=colour, lw=0))
            dia = (f"{sec.diameter * 1e3:.1f} mm" if units is None or units.system == "si"
                   else units.format(sec.diameter, "diameter", 3))
            ax.add_patch(Rectangle((r, a), 0.25 * r, b - a, color=colour, lw=0, label=f"{word} Ø{dia}"))
            if sec.kind != "open_hole":   # a steel wall: draw its inner face
                ax.plot([-r, -r], [a, b], color="0.25", lw=1.5)
                ax.plot([r, r], [a, b], color="0.25", lw=1.5)
        for p in ds.components:
            a, b = max(p.md_top, lo), min(p.md_bottom, hi)
            if b <= a:
                continue
            if b - a < hmin:   # too short to see: centre it on its place at the minimum height
                m = min(max(0.5 * (a + b), lo + hmin / 2), hi - hmin / 2)   # kept inside the panel
                a, b = m - hmin / 2, m + hmin / 2
            c = _COLOURS.get(p.kind, "tab:gray")
            ro = p.spec.contact_od / 2 * 1e3 if p.kind == "stabilizer" else p.od / 2 * 1e3
            ax.add_patch(Rectangle((-ro, a), 2 * ro, b - a, color=c, alpha=0.85, lw=0, label=p.label()))
            if p.id > 0 and p.kind != "stabilizer":
                ax.add_patch(Rectangle((-p.id / 2e-3, a), p.id / 1e-3, b - a, color="white", lw=0))
        ax.axvline(0.0, color="0.5", lw=0.5, ls="-.")
        ax.set_xlabel("radius (mm)")
        ax.set_title(title)
        depth_axis(ax, "MD (m)" if ax is axes[0] else "", lo, hi)
    for ax in axes:
        ax.set_xlim(-1.3 * rmax, 1.3 * rmax)
        show_units(ax, "x", units, "diameter")
        show_units(ax, "y", units, "depth")
    # one legend for both panels: every hole section and component once
    handles, seen = [], set()
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in seen:
                seen.add(lab)
                handles.append(Patch(color=h.get_facecolor(), label=lab))
    axes[1].legend(handles=handles, fontsize=7, loc="upper left", framealpha=0.9)
    fig.suptitle(f"{case.name}: string in the hole (radii to scale across, lengths along MD; "
                 "short parts drawn at a minimum height)", fontsize=9)
    return save(fig, path)
