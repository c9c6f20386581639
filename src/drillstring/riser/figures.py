"""Figures of the riser: envelopes along depth, time histories at the top and joints, modes."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plots.style import depth_axis, plt, save, unique_legend
from .analysis import RiserResponse


def _waterline(ax, air_gap):
    ax.axhline(air_gap, color="tab:blue", lw=0.8, ls="--", label="still-water level")


def envelope_figure(res: RiserResponse, tension, air_gap: float, path: Path, title: str = "") -> Path:
    """Static deflection and dynamic envelope (m), bending stress (MPa), effective tension (kN) vs MD."""
    fig, ax = plt.subplots(1, 3, figsize=(11, 6), sharey=True)
    md = res.md
    ax[0].plot(np.linalg.norm(res.static_displacement, axis=1), md, label="static")
    ax[0].plot(res.envelope, md, label="envelope over the run")
    ax[0].set_xlabel("lateral displacement (m)")
    ax[1].plot(res.static_stress / 1e6, md, label="static")
    ax[1].plot(res.stress_max / 1e6, md, label="envelope over the run")
    ax[1].set_xlabel("bending stress (MPa)")
    mid = 0.5 * (md[1:] + md[:-1])
    ax[2].plot(tension / 1e3, mid, color="k", label="effective tension (static)")
    ax[2].set_xlabel("effective tension (kN)")
    ax[2].set_xlim(left=0.0)
    for a in ax:
        _waterline(a, air_gap)
        a.grid(alpha=0.3)
        unique_legend(a, fontsize=8, loc="lower right")
    depth_axis(ax[0], "MD from the tensioner (m)", md[0], md[-1])
    fig.suptitle(title + " — riser envelopes")
    return save(fig, path)


def time_figure(res: RiserResponse, path: Path, depths=(0.25, 0.5, 0.75), title: str = "") -> Path:
    """Top tension (kN), joint angles (deg) and lateral displacement at a few depths (m) vs time."""
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    ax[0].plot(res.t, res.top_tension / 1e3, color="k")
    ax[0].set_ylabel("top tension (kN)")
    ax[1].plot(res.t, np.degrees(res.joint_angles[:, 0]), label="top joint")
    ax[1].plot(res.t, np.degrees(res.joint_angles[:, 1]), label="bottom joint")
    ax[1].set_ylabel("joint angle (deg)")
    ax[1].legend(fontsize=8)
    L = res.md[-1]
    for f in depths:
        k = int(np.argmin(np.abs(res.md - f * L)))
        ax[2].plot(res.t, res.displacement[:, k, 0], label=f"north, MD {res.md[k]:.0f} m")
        ax[2].plot(res.t, res.displacement[:, k, 1], ls=":", label=f"east, MD {res.md[k]:.0f} m")
    ax[2].set_ylabel("displacement (m)")
    ax[2].set_xlabel("time (s)")
    ax[2].legend(fontsize=7, ncol=3)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(title + " — riser in time")
    return save(fig, path)


def modes_figure(md, shapes, freqs_hz, air_gap: float, path: Path, title: str = "", n: int = 4) -> Path:
    """First ``n`` lateral mode shapes (normalized to 1) vs MD."""
    fig, ax = plt.subplots(figsize=(5, 6))
    for j in range(min(n, shapes.shape[1])):
        s = shapes[:, j] / np.max(np.abs(shapes[:, j]))
        ax.plot(s, md, label=f"mode {j + 1}: {freqs_hz[j]:.4f} Hz")
    _waterline(ax, air_gap)
    ax.set_xlabel("lateral displacement (normalized)")
    depth_axis(ax, "MD from the tensioner (m)", md[0], md[-1])
    ax.grid(alpha=0.3)
    unique_legend(ax, fontsize=8)
    ax.set_title(title + " — riser modes")
    return save(fig, path)


__all__ = ["envelope_figure", "time_figure", "modes_figure"]
