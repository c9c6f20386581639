"""Figures of a calibration: measured points beside the model's curves, and residuals by depth.

Same conventions as :mod:`drillstring.tnd.figures` (matplotlib :class:`~matplotlib.figure.Figure`
without pyplot, kN and kN·m, depth down, one colour per load case; ``units``: a
:class:`~drillstring.display_units.DisplayUnits`, field units relabel the axes in klbf, ft·lbf and ft).
"""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..plots.style import depth_axis, no_data, plain_ticks, pretty, show_units
from .calibrate import Calibration

__all__ = ["plot_calibration", "measured_points"]

# the colours of the broomstick chart (tnd.figures), by load case
COLOURS = {"pick_up": "C0", "slack_off": "C1", "rotating_off_bottom": "C2", "rotary_drilling": "C3",
           "sliding": "C4", "back_reaming": "C5"}


def measured_points(classification, lg, labels=("pick_up", "slack_off", "rotating_off_bottom", "back_reaming"),
                    kept_only: bool = True) -> dict:
    """``{load case: (bit depth m, hook load N, surface torque N*m)}`` of the log's samples of
    each load case (those the filter keeps): the overlay of a broomstick chart."""
    out = {}
    torque = lg.surface_torque if lg.surface_torque is not None else np.full(lg.n, np.nan)
    for name in labels:
        m = classification.mask(name, kept=kept_only)
        if np.any(m):
            out[name] = (lg.bit_depth[m], lg.hook_load[m], torque[m])
    return out


def _fmt(p) -> str:
    return f"{p.name} μ = {p.value:.3f} ± {p.hi95 - p.value:.3f}"


def plot_calibration(cal: Calibration, title: str = "", units=None) -> Figure:
    """Hook load and torque vs bit depth: the log's kept samples (dots), the model at the fitted
    factors (solid) and at the case's factors (dashed); residuals by depth on the right."""
    fig = Figure(figsize=(16, 6.5))
    ax_h, ax_t, ax_r, ax_q = fig.subplots(1, 4, sharey=True, gridspec_kw={"width_ratios": [1.3, 1.0, 0.8, 0.8]})
    lg, cls = cal.log, cal.classification
    grid = cal.grid["depth"]
    hook_fit, torque_fit = cal.grid["fitted"]
    hook_0, torque_0 = cal.grid["initial"]
    # dropped samples of the fitted load cases, faint, so the filter is visible
    for name in cal.families:
        m = cls.mask(name, kept=False) & ~cls.keep
        if np.any(m):
            ax_h.plot(lg.hook_load[m] / 1e3, lg.bit_depth[m], ".", ms=2, color="0.75", zorder=1)
    for j, name in enumerate(cal.grid["cases"]):
        col = COLOURS.get(name, f"C{j}")
        s = cal.samples[name]
        if "hook_load" in s:
            ax_h.plot(s["hook_load"][0] / 1e3, s["depth"], ".", ms=2.5, color=col, alpha=0.5, zorder=2)
        ax_h.plot(hook_fit[j] / 1e3, grid, "-", color=col, lw=1.6, zorder=3)
        ax_h.plot(hook_0[j] / 1e3, grid, "--", color=col, lw=1.0, zorder=3)
        if name in ("rotating_off_bottom", "back_reaming"):
            ax_t.plot(s["surface_torque"][0] / 1e3, s["depth"], ".", ms=2.5, color=col, alpha=0.5)
            ax_t.plot(torque_fit[j] / 1e3, grid, "-", color=col, lw=1.6)
            ax_t.plot(torque_0[j] / 1e3, grid, "--", color=col, lw=1.0)
        for ch in ("hook_load", "surface_torque"):
            if ch not in s or (name == "rotating_off_bottom" and ch == "hook_load"):
                continue
            meas, mod = s[ch]
            (ax_r if ch == "hook_load" else ax_q).plot((meas - mod) / 1e3, s["depth"], ".", ms=2, color=col,
                                                       alpha=0.35)
    for row in cal.depth_bins():
        if row["load_case"] == "rotating_off_bottom" and row["channel"] == "hook_load":
            continue
        col = COLOURS.get(row["load_case"], "k")
        mid = 0.5 * (row["depth_top_m"] + row["depth_bottom_m"])
        (ax_r if row["channel"] == "hook_load" else ax_q).plot(row["mean_residual"] / 1e3, mid, "D" if row["departure"] else "o", ms=5 if row["departure"] else 3,
                  color=col, mec="k" if row["departure"] else col)
    for ax in (ax_r, ax_q):
        ax.axvline(0.0, color="0.5", lw=0.8)
    ax_h.set_xlabel("hook load (kN)")
    ax_t.set_xlabel("surface torque (kN·m)")
    ax_r.set_xlabel("hook-load residual, measured − model (kN)")
    ax_q.set_xlabel("torque residual, measured − model (kN·m)")
    depth_axis(ax_h, "bit depth, MD (m)")
    for ax, q in ((ax_h, "force"), (ax_t, "torque"), (ax_r, "force"), (ax_q, "torque")):
        show_units(ax, "x", units, q)        # drawn in kN, kN·m and m; ticks and labels in the display units
    show_units(ax_h, "y", units, "depth")
    cases = [Line2D([], [], color=COLOURS.get(n, f"C{j}"), marker=".", ls="-", label=pretty(n))
             for j, n in enumerate(cal.grid["cases"])]
    styles = [Line2D([], [], color="k", ls="-", label="model, fitted: " + "; ".join(_fmt(p) for p in cal.parameters
                                                                                   if p.determined)),
              Line2D([], [], color="k", ls="--", label="model, case: " + ", ".join(f"{p.name} {p.initial:g}"
                                                                                  for p in cal.parameters)),
              Line2D([], [], color="0.75", marker=".", ls="", label="dropped (slips, connections, accelerations)")]
    leg = ax_h.legend(handles=cases, fontsize=7, loc="center right", title="measured (dots)", title_fontsize=7)
    ax_h.add_artist(leg)
    ax_h.legend(handles=styles, fontsize=6.5, loc="upper right")
    ax_r.legend(handles=[Line2D([], [], color="k", marker="o", ls="", ms=3, label="bin mean"),
                         Line2D([], [], color="k", marker="D", ls="", ms=5, mfc="w",
                                label="departs (> 3 std. errors)")], fontsize=7, loc="lower right")
    if not any(n in ("rotating_off_bottom", "back_reaming") for n in cal.families):
        for ax in (ax_t, ax_q):
            no_data(ax, "no rotating load case\nin the fit")
    for ax in (ax_h, ax_t, ax_r, ax_q):
        ax.grid(alpha=0.3)
        plain_ticks(ax)
    fig.suptitle(title or "Friction calibration: measured against the soft-string model")
    fig.tight_layout()
    return fig
