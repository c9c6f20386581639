"""Polar figure of the bit side force over one revolution, with the resultant steering force."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plots.style import plt, save
from .steering import SideForces, SteeringSummary


def polar_figure(forces: SideForces, summary: SteeringSummary, path: Path, title: str = "",
                 what: str = "toolfaces", units=None) -> Path:
    """Side-force vector tips (kN, or klbf with field ``units``, at their own angle from the high
    side, clockwise looking down-hole as a toolface dial) over the revolution, and the resultant
    F_s at α_s as an arrow, drawn magnified by a stated factor when it is too short to see at scale."""
    from ..display_units import DisplayUnits
    u = units or DisplayUnits("si")
    F = u(forces.side_force, "force")
    w = forces.direction
    fig = plt.figure(figsize=(6.4, 6.4))
    ax = fig.add_subplot(projection="polar")
    ax.set_theta_zero_location("N")        # high side up
    ax.set_theta_direction(-1)             # towards the right side clockwise (looking down-hole)
    ww, FF = np.append(w, w[0]), np.append(F, F[0])
    ax.plot(ww, FF, "-", color="tab:blue", lw=1.2, label="bit side force |F| at its direction")
    if F.size <= 120:                      # markers at the samples while they are few enough to see
        ax.plot(w, F, "o", color="tab:blue", ms=3)
    rmax = float(F.max()) * 1.15 if F.size else 1.0
    res = u(summary.resultant, "force")
    k = 1.0
    if res > 0 and res < 0.1 * rmax:
        k = 10 ** np.floor(np.log10(0.5 * rmax / res))     # a round magnification to half the plot radius
    lab = f"resultant F_s = {res:.2f} {u.unit('force')} at α_s = {np.degrees(summary.direction):.1f}°"
    if k > 1:
        lab += f" (arrow ×{k:g})"
    ax.annotate("", xy=(summary.direction, res * k), xytext=(0, 0),
                arrowprops=dict(arrowstyle="-|>", color="tab:red", lw=2.2))
    ax.plot([], [], color="tab:red", lw=2.2, label=lab)
    ax.set_rlim(0, rmax)
    ax.set_xticks(np.radians(np.arange(0, 360, 45)))
    ax.set_xticklabels(["0° high side", "45°", "90° right", "135°", "180° low side", "225°", "270° left", "315°"],
                       fontsize=8)
    ax.set_rlabel_position(112.5)
    ax.text(np.radians(100), rmax * 1.1, u.unit("force"), fontsize=8)
    ax.set_title(f"{title}\nbit side force over one revolution ({summary.n} {what})", fontsize=10)
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, -0.22), fontsize=8, frameon=False)
    return save(fig, Path(path))
