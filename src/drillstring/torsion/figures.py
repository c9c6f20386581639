"""Figures of a torsional run: surface torque and speeds in time, speed along MD."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plots.style import plt, save

__all__ = ["plot_torsion"]


def plot_torsion(ds, outdir: Path) -> list[Path]:
    """Write ``torque_speed.png`` and ``speed_profile.png`` into ``outdir``."""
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
    paths = [save(fig, outdir / "torque_speed.png")]
    fig, ax = plt.subplots(figsize=(8, 4))
    pt = ds["profile_time"].values
    im = ax.pcolormesh(pt, ds["node_md"].values, ds["speed"].values.T * 30 / np.pi, shading="auto", cmap="viridis")
    ax.invert_yaxis()
    ax.set_xlabel("time (s)")
    ax.set_ylabel("MD (m)")
    fig.colorbar(im, ax=ax, label="speed (rpm)")
    paths.append(save(fig, outdir / "speed_profile.png"))
    return paths
