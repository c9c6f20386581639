"""Figures of a torque-and-drag result.

Built on :class:`matplotlib.figure.Figure` directly (not pyplot), so they need no display and
leave the user's backend alone. Engineering units on the axes (kN, kN*m, m; ``units``: a
:class:`~drillstring.display_units.DisplayUnits` for field units, klbf, ft·lbf, ft); depth runs down.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..plots.style import depth_axis, no_data, plain_ticks, pretty, show_units, unique_legend

from .broomstick import Broomstick
from .result import TndResult

__all__ = ["plot_force_torque", "plot_side_force", "plot_broomstick", "save_all"]

_STYLE = {"pick_up": "C0", "slack_off": "C1", "rotating_off_bottom": "C2", "rotary_drilling": "C3",
          "sliding": "C4", "back_reaming": "C5"}


def _colour(name: str, k: int) -> str:
    return _STYLE.get(name, f"C{k % 10}")


def _limit_line(limit: np.ndarray, lo: float) -> np.ndarray:
    """A buckling limit (N, compression) as a compressive force (kN) for plotting.

    Left out (NaN) where it lies beyond the visible compression side ``lo`` (kN) or is not
    finite, and broken at every jump between sections (a jump of more than 5 % of the visible
    range): the limit is drawn only where it can be compared with the loads, never as a
    closed box running off the chart.
    """
    y = np.where(np.isfinite(limit), -limit / 1e3, np.nan)
    y[y < lo] = np.nan
    jump = np.abs(np.diff(y)) > 0.05 * abs(lo)
    y = y.copy()
    y[1:][jump] = np.nan
    return y


def plot_force_torque(res: TndResult, title: str = "", units=None):
    """Axial force (with the buckling limits as compression) and torque vs MD (depth down)."""
    fig = Figure(figsize=(11, 6))
    ax1, ax2 = fig.subplots(1, 2, sharey=True)
    forces = np.concatenate([r.force[np.isfinite(r.force)] for r in res.cases.values()])
    lo, hi = min(float(forces.min()), 0.0), max(float(forces.max()), 0.0)
    # show the compression side far enough to see the limits near the loads, not to infinity
    xlo = min(1.3 * lo, -0.4 * hi) / 1e3
    rotating = 0
    for k, (name, r) in enumerate(res.cases.items()):
        ax1.plot(r.force / 1e3, res.md, color=_colour(name, k), label=pretty(name))
        if np.any(np.abs(r.torque) > 0):
            ax2.plot(r.torque / 1e3, res.md, color=_colour(name, k), label=pretty(name))
            rotating += 1
        hel = r.buckling == 2
        if np.any(hel):
            ax1.plot(np.where(hel, r.force, np.nan) / 1e3, res.md, color=_colour(name, k), lw=4, alpha=0.4,
                     label="helically buckled (thick)")
    off = []
    for lim, style, lw, lab in ((res.sinusoidal_limit, "k--", 1.0, "sinusoidal buckling limit"),
                                (res.helical_limit, "k:", 1.2,
                                 f"helical buckling limit ({res.attrs.get('helical_model', '')})")):
        y = _limit_line(lim, xlo)
        if np.any(np.isfinite(y)):
            ax1.plot(y, res.md, style, lw=lw, label=lab)
        else:   # nowhere within the chart: say so rather than list an invisible line
            fin = lim[np.isfinite(lim)]
            lim_txt = (f"{fin.min() / 1e3:.0f} kN" if units is None or units.system == "si"
                       else units.format(fin.min(), "force", 0)) if fin.size else ""
            off.append(f"{lab.split(' (')[0]}: beyond the chart"
                       + (f" (≥ {lim_txt} compression)" if fin.size else " (none)"))
    if off:
        ax1.text(0.02, 0.02, "\n".join(off), transform=ax1.transAxes, fontsize=7, color="0.3", va="bottom",
                 bbox={"fc": "white", "ec": "none", "alpha": 0.8})
    ax1.axvline(0.0, color="0.6", lw=0.8)
    ax1.set_xlim(xlo, 1.05 * hi / 1e3)
    ax1.set_xlabel("axial force (kN, tension +)")
    ax2.set_xlabel("torque (kN·m)")
    if not rotating:
        no_data(ax2, "no rotating load case:\nsurface torque is zero")
    depth_axis(ax1, "measured depth (m)")
    unique_legend(ax1, fontsize=7, loc="upper left")
    unique_legend(ax2, fontsize=7, loc="lower right")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        plain_ticks(ax)
    show_units(ax1, "x", units, "force")
    show_units(ax2, "x", units, "torque")
    show_units(ax1, "y", units, "depth")
    fig.suptitle(title or "Soft-string torque and drag")
    fig.tight_layout()
    return fig


def plot_side_force(res: TndResult, title: str = "", units=None):
    """Wall contact force per length vs MD (depth down) for every load case."""
    fig = Figure(figsize=(6, 6))
    ax = fig.subplots()
    peak = 0.0
    for k, name in enumerate(res.cases):
        q = res.normal_per_length(name)
        peak = max(peak, float(np.nanmax(np.abs(q))))
        ax.plot(q, res.md, color=_colour(name, k), label=pretty(name))
    ax.set_xlabel("side force (N/m)")
    depth_axis(ax, "measured depth (m)")
    ax.grid(alpha=0.3)
    plain_ticks(ax)
    show_units(ax, "x", units, "force_per_length")
    show_units(ax, "y", units, "depth")
    if peak <= 0.0:
        ax.set_xlim(-1, 10)
        why = ("straight vertical hole and no buckling: the string hangs free of the wall"
               if np.degrees(np.max(res.inc)) < 0.1 else "no wall contact in any load case")
        no_data(ax, f"side force is zero everywhere:\n{why}")
    else:
        unique_legend(ax, fontsize=7)
    ax.set_title(title or "Wall contact force per length")
    fig.tight_layout()
    return fig


def _measured_points(ax_hook, ax_torque, measured: dict, cases: list) -> None:
    """A rig log's samples over the model's curves, as dots coloured by their load case:
    ``measured`` is ``{load case: (bit depth m, hook load N, surface torque N*m)}``
    (:func:`drillstring.field.figures.measured_points`)."""
    for k, (name, (depth, hook, torque)) in enumerate(measured.items()):
        col = _colour(name, cases.index(name) if name in cases else len(cases) + k)
        ax_hook.plot(np.asarray(hook) / 1e3, depth, ".", ms=2, color=col, alpha=0.5, zorder=1)
        t = np.asarray(torque, dtype=float)
        if ax_torque is not None and name in ("rotating_off_bottom", "back_reaming") and np.any(np.isfinite(t)):
            ax_torque.plot(t / 1e3, depth, ".", ms=2, color=col, alpha=0.5, zorder=1)


def plot_broomstick(b: Broomstick, title: str = "", units=None, measured=None):
    """Hook load and surface torque vs bit depth: colour = load case, line style = friction;
    ``measured``: a rig log's samples by load case, drawn as dots (:func:`_measured_points`)."""
    rotating = [j for j in range(len(b.cases)) if np.any(np.abs(np.nan_to_num(b.surface_torque[:, j])) > 0)]
    fig = Figure(figsize=(11 if rotating else 6.5, 6))
    axes = fig.subplots(1, 2 if rotating else 1, sharey=True, squeeze=False)[0]
    ax1 = axes[0]
    styles = ["-", "--", "-.", ":"]
    for j, name in enumerate(b.cases):
        for i, mu in enumerate(b.friction):
            ax1.plot(b.hook_load[i, j] / 1e3, b.bit_depth, styles[i % 4], color=_colour(name, j))
            if j in rotating:
                axes[1].plot(b.surface_torque[i, j] / 1e3, b.bit_depth, styles[i % 4], color=_colour(name, j))
    if measured:
        _measured_points(ax1, axes[1] if rotating else None, measured, list(b.cases))
    ax1.set_xlabel("hook load (kN)")
    depth_axis(ax1, "bit depth, MD (m)")
    if rotating:
        axes[1].set_xlabel("surface torque (kN·m)")
    # two short legends instead of one entry per (case, friction): colours and line styles
    cases = [Line2D([], [], color=_colour(n, j), label=pretty(n)) for j, n in enumerate(b.cases)]
    if measured:
        cases.append(Line2D([], [], color="0.3", marker=".", ls="", label="measured (rig log)"))
    mus = [Line2D([], [], color="k", ls=styles[i % 4], label=f"μ = {mu:g}") for i, mu in enumerate(b.friction)]
    leg = ax1.legend(handles=cases, fontsize=7, loc="lower left", title="load case", title_fontsize=7)
    ax1.add_artist(leg)
    (axes[1] if rotating else ax1).legend(handles=mus, fontsize=7, loc="lower right", title="friction",
                                         title_fontsize=7)
    notes = []
    spread = np.nanmax(b.hook_load, axis=0) - np.nanmin(b.hook_load, axis=0)
    if np.all(np.nan_to_num(spread) < 1e-3 * np.nanmax(np.abs(b.hook_load))):
        notes.append("friction changes nothing: no wall contact (straight vertical hole);\n"
                     "pick-up, slack-off and rotating coincide")
    if not rotating:
        notes.append("surface torque is zero in every load case")
    if notes:
        ax1.text(0.98, 0.98, "\n".join(notes), transform=ax1.transAxes, ha="right", va="top", fontsize=8,
                 color="0.3", bbox={"boxstyle": "round", "fc": "0.95", "ec": "0.7"})
    for ax in axes:
        ax.grid(alpha=0.3)
        plain_ticks(ax)
    show_units(ax1, "x", units, "force")
    show_units(ax1, "y", units, "depth")
    if rotating:
        show_units(axes[1], "x", units, "torque")
    fig.suptitle(title or "Broomstick chart")
    fig.tight_layout()
    return fig


def save_all(res: TndResult, out: str | Path, broom: Broomstick | None = None, title: str = "",
             units=None, measured: dict | None = None) -> list[Path]:
    """Write ``force_torque.png``, ``side_force.png`` (and ``broomstick.png``, with a rig log's
    ``measured`` samples when given) into ``out``
    (``units``: display units of the axes, None = SI)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    figs = [("force_torque.png", plot_force_torque(res, title, units)),
            ("side_force.png", plot_side_force(res, title, units))]
    if broom is not None:
        figs.append(("broomstick.png", plot_broomstick(broom, title, units, measured=measured)))
    for name, fig in figs:
        p = out / name
        fig.savefig(p, dpi=120)
        paths.append(p)
    return paths
