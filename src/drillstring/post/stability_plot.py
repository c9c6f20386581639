"""Figures of the wellbore-stability analysis (seed 002 Figs. 11–15 as depth logs).

Along the string MD runs down (the house convention); the distance from the bit, the paper's
abscissa, is the right-hand axis. Forces in kN, per metre of string where the instability
coefficient uses them; ``units`` (a :class:`~drillstring.display_units.DisplayUnits`, None = SI)
gives ft and klbf in field units.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plots.style import depth_axis, no_data, plt, save, show_units, unique_legend
from .stability import Stability


def _bit_axis(ax, bit_md, units=None):
    sec = ax.secondary_yaxis("right", functions=(lambda md: bit_md - md, lambda d: bit_md - d))
    sec.set_ylabel("distance from the bit (m)")
    show_units(sec, "y", units, "depth")


def _shade(ax, st: Stability):
    for k, r in enumerate(st.intervals):
        ax.axhspan(r["md_top_m"] - 1.5, r["md_bottom_m"] + 1.5, color="tab:red", alpha=0.18, lw=0,   # ±1.5 m: visible
                   label="n ≥ 1 (dangerous)" if k == 0 else None)


def collision_figure(st: Stability, path: Path, title: str = "", units=None) -> Path:
    """Collision force per metre of string with the damaging force F_N, and the collision counts."""
    t = st.table
    md, bit_md = t["md_m"], float(t["md_m"].max())
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 7), sharey=True)
    F = t["max_collision_force_per_m_N_per_m"] * 1.0 / 1e3
    a1.plot(F, md, "-", color="tab:blue", lw=1.0, label="largest collision force F over 1 m of string")
    a1.step(t["damaging_force_N"] / 1e3, md, where="mid", color="tab:red", lw=1.4,
            label="damaging force F_N (fatigue by predicted collisions)")
    FN0 = t["damaging_force_N"] / t["fatigue_factor"] * np.max(t["fatigue_factor"])
    a1.step(FN0 / 1e3, md, where="mid", color="tab:red", lw=0.8, ls="--", label="F_N for one collision")
    _shade(a1, st)
    a1.set_xlabel("force (kN)")
    # full-gauge nodes (bit, packed-hole centralizer) touch all round: their F_N is off scale
    part = t["contact_area_m2"] < 0.1       # m² per metre: an arc, not the whole circumference
    ref = np.concatenate([F, FN0[part] / 1e3]) if np.any(part) else F
    a1.set_xlim(0, 1.25 * max(float(np.nanmax(ref)), 1e-3))
    if not np.all(part):
        a1.text(0.98, 0.02, "F_N of full-gauge nodes (bit, packed-hole centralizer) off scale",
                transform=a1.transAxes, ha="right", va="bottom", fontsize=7, color="0.35")
    depth_axis(a1, "MD (m)", float(md.min()), bit_md)
    show_units(a1, "y", units, "depth")
    show_units(a1, "x", units, "force")
    unique_legend(a1, loc="upper right", fontsize=8)
    a1.grid(alpha=0.3)
    if not np.any(t["collisions"] > 0):
        no_data(a2, "no collisions in the simulated window")
    a2.plot(t["collisions"], md, "-", color="tab:green", lw=1.0, label="collisions in the simulated window")
    a2.plot(t["predicted_collisions"], md, "-", color="tab:purple", lw=1.0,
            label="predicted on one contact patch (eqs. 13–16)")
    for c in (100, 10_000):
        if np.nanmax(t["predicted_collisions"]) >= 0.3 * c:
            a2.axvline(c, color="0.4", lw=0.8, ls=":")
    a2.set_xlabel("collisions")
    a2.set_xlim(left=0)
    _bit_axis(a2, bit_md, units)
    unique_legend(a2, loc="lower right", fontsize=8)
    a2.grid(alpha=0.3)
    fig.suptitle(title or "collision force and count along the string", fontsize=11)
    return save(fig, path)


def instability_figure(st: Stability, path: Path, title: str = "", units=None) -> Path:
    """Instability coefficient n = F/F_N along the string, n = 1 marked, n ≥ 1 shaded (Table 8)."""
    t = st.table
    md, bit_md = t["md_m"], float(t["md_m"].max())
    fig, ax = plt.subplots(figsize=(6, 7))
    ax.plot(t["instability_coefficient"], md, "-", color="tab:blue", lw=1.0, label="n = F / F_N")
    ax.axvline(1.0, color="tab:red", lw=1.2, ls="--", label="n = 1")
    _shade(ax, st)
    ax.set_xlabel("instability coefficient n (1)")
    ax.set_xlim(0, max(1.2, float(np.nanmax(t["instability_coefficient"])) * 1.05))
    depth_axis(ax, "MD (m)", float(md.min()), bit_md)
    show_units(ax, "y", units, "depth")
    _bit_axis(ax, bit_md, units)
    unique_legend(ax, loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title(title or "wellbore instability coefficient", fontsize=11)
    return save(fig, path)


__all__ = ["collision_figure", "instability_figure"]
