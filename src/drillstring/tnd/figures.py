"""Figures of a torque-and-drag result.

Built on :class:`matplotlib.figure.Figure` directly (not pyplot), so they need no display and
leave the user's backend alone. Engineering units on the axes (kN, kN*m, m); depth runs down.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from .broomstick import Broomstick
from .result import TndResult

__all__ = ["plot_force_torque", "plot_side_force", "plot_broomstick", "save_all"]

_STYLE = {"pick_up": "C0", "slack_off": "C1", "rotating_off_bottom": "C2", "rotary_drilling": "C3",
          "sliding": "C4", "back_reaming": "C5"}


def _colour(name: str, k: int) -> str:
    return _STYLE.get(name, f"C{k % 10}")


def plot_force_torque(res: TndResult, title: str = ""):
    """Axial force (with the buckling limits as compression) and torque vs MD."""
    fig = Figure(figsize=(11, 6))
    ax1, ax2 = fig.subplots(1, 2, sharey=True)
    for k, (name, r) in enumerate(res.cases.items()):
        ax1.plot(r.force / 1e3, res.md, color=_colour(name, k), label=name)
        ax2.plot(r.torque / 1e3, res.md, color=_colour(name, k), label=name)
        hel = r.buckling == 2
        if np.any(hel):
            ax1.plot(np.where(hel, r.force, np.nan) / 1e3, res.md, color=_colour(name, k), lw=4, alpha=0.4)
    finite = np.isfinite(res.sinusoidal_limit)
    ax1.plot(np.where(finite, -res.sinusoidal_limit, np.nan) / 1e3, res.md, "k--", lw=1,
             label="sinusoidal buckling limit")
    ax1.plot(np.where(np.isfinite(res.helical_limit), -res.helical_limit, np.nan) / 1e3, res.md, "k:", lw=1,
             label=f"helical limit ({res.attrs.get('helical_model', '')})")
    ax1.axvline(0.0, color="0.6", lw=0.8)
    forces = np.concatenate([r.force[np.isfinite(r.force)] for r in res.cases.values()])
    lo, hi = min(float(forces.min()), 0.0), max(float(forces.max()), 0.0)
    # show the compression side far enough to see the limits near the loads, not to infinity
    ax1.set_xlim(min(1.3 * lo, -0.4 * hi) / 1e3, 1.05 * hi / 1e3)
    ax1.set_xlabel("axial force (kN, tension +)")
    ax2.set_xlabel("torque (kN·m)")
    ax1.set_ylabel("measured depth (m)")
    ax1.invert_yaxis()
    ax1.legend(fontsize=7, loc="upper left")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    fig.suptitle(title or "Soft-string torque and drag")
    fig.tight_layout()
    return fig


def plot_side_force(res: TndResult, title: str = ""):
    """Wall contact force per length vs MD for every load case."""
    fig = Figure(figsize=(6, 6))
    ax = fig.subplots()
    for k, name in enumerate(res.cases):
        ax.plot(res.normal_per_length(name) / 1e3, res.md, color=_colour(name, k), label=name)
    ax.set_xlabel("side force (kN/m)")
    ax.set_ylabel("measured depth (m)")
    ax.invert_yaxis()
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title or "Wall contact force per length")
    fig.tight_layout()
    return fig


def plot_broomstick(b: Broomstick, title: str = ""):
    """Hook load and surface torque vs bit depth, one line per load case and friction."""
    fig = Figure(figsize=(11, 6))
    ax1, ax2 = fig.subplots(1, 2, sharey=True)
    styles = ["-", "--", "-.", ":"]
    for j, name in enumerate(b.cases):
        for i, mu in enumerate(b.friction):
            lab = f"{name} μ={mu:g}"
            ax1.plot(b.hook_load[i, j] / 1e3, b.bit_depth, styles[i % 4], color=_colour(name, j), label=lab)
            if np.any(np.abs(np.nan_to_num(b.surface_torque[i, j])) > 0):
                ax2.plot(b.surface_torque[i, j] / 1e3, b.bit_depth, styles[i % 4], color=_colour(name, j), label=lab)
    ax1.set_xlabel("hook load (kN)")
    ax2.set_xlabel("surface torque (kN·m)")
    ax1.set_ylabel("bit depth (m)")
    ax1.invert_yaxis()
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6)
    fig.suptitle(title or "Broomstick chart")
    fig.tight_layout()
    return fig


def save_all(res: TndResult, out: str | Path, broom: Broomstick | None = None, title: str = "") -> list[Path]:
    """Write ``force_torque.png``, ``side_force.png`` (and ``broomstick.png``) into ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    figs = [("force_torque.png", plot_force_torque(res, title)), ("side_force.png", plot_side_force(res, title))]
    if broom is not None:
        figs.append(("broomstick.png", plot_broomstick(broom, title)))
    for name, fig in figs:
        p = out / name
        fig.savefig(p, dpi=120)
        paths.append(p)
    return paths
