"""Figures of the FE static and modal results (matplotlib, Agg; pure functions of a result).

Depth runs down in every profile, each with a BHA panel beside the whole string; contact force
is drawn per length of string (N/m), which does not depend on the element length. ``units`` (a
:class:`~drillstring.display_units.DisplayUnits`, None = SI) puts the axes in field units.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.lines import Line2D

from ..plots.style import depth_axis, no_data, plain_ticks, plt, pretty, save, show_units, unique_legend
from .results import ModalResult, StaticResult

__all__ = ["static_figures", "modal_figures"]


def _bha_top(res) -> float:
    top = res.attrs.get("bha_top_md")
    md = res.node_md
    return float(top) if top is not None else float(md[-1] - 0.1 * (md[-1] - md[0]))


def _profile_pair(title: str, xlabel: str, md, curves, bha_top, extra=None, units=None, quantity=None):
    """Whole string and BHA panels of one nodal quantity: ``curves`` = [(label, values)]."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 6.5), gridspec_kw={"width_ratios": [1, 1]})
    bha = md >= bha_top
    for ax, sel, sub in ((axes[0], slice(None), "whole string"), (axes[1], bha, "BHA")):
        for i, (lab, y) in enumerate(curves):
            ax.plot(y[sel], md[sel], lw=1, color=f"C{i}", label=lab)
        if extra is not None:
            extra(ax, sel)
        ax.set_xlabel(xlabel)
        ax.set_title(sub, fontsize=10)
        ax.grid(alpha=0.3)
        depth_axis(ax, "MD (m)", float(md[sel][0]), float(md[sel][-1]))
        show_units(ax, "y", units, "depth")
        if quantity:
            show_units(ax, "x", units, quantity)
    above = md < bha_top
    if above.any() and curves:   # whole string on the scale of the string above the BHA
        ref = max(float(np.nanmax(np.abs(y[above]))) for _, y in curves)
        peak = max(float(np.nanmax(np.abs(y))) for _, y in curves)
        # zoom only to a real scale: round-off (1e-12 of the peak) above the BHA is no scale
        if ref > 1e-3 * peak and peak > 1.5 * ref:
            axes[0].set_xlim(0, 1.3 * ref)
            to = (f"{peak:.0f}" if units is None or units.system == "si" or not quantity
                  else f"{peak * units.factor(quantity) / _drawn_factor(quantity):.0f} {units.unit(quantity)}")
            axes[0].text(0.97, 0.02, f"BHA off scale (to {to}):\nsee the BHA panel", transform=axes[0].transAxes,
                         ha="right", fontsize=7, color="0.3")
    axes[0].axhspan(bha_top, md[-1], color="0.85", alpha=0.5, lw=0, label="BHA (right panel)")
    unique_legend(axes[0], fontsize=7, loc="best")
    fig.suptitle(title)
    return fig, axes


def _drawn_factor(quantity: str) -> float:
    """SI value → the number drawn (the SI display unit of the figures, plots.style.DRAWN)."""
    from ..display_units import QUANTITIES, _factor
    from ..plots.style import DRAWN
    return _factor(QUANTITIES[quantity][0], DRAWN.get(quantity, QUANTITIES[quantity][0]))


def static_figures(res: StaticResult, out: Path, soft=None, title: str = "", units=None) -> list[Path]:
    """deflection.png, contact_force.png, force_torque.png (FE beside the soft string if given;
    ``units``: display units of the axes, None = SI)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    md, emd = res.node_md, res.elem_md
    top = _bha_top(res)
    names = [pretty(n) for n in res.load_cases]

    clear = res.node["clearance"][0] * 1e3

    def wall(ax, sel):
        ax.plot(clear[sel], md[sel], "k--", lw=1, label="radial clearance (wall)")

    fig, axes = _profile_pair(f"{title}: deflected shape", "radial offset from the hole axis (mm)", md,
                              [(n, res.node["radial_offset"][i] * 1e3) for i, n in enumerate(names)], top, wall,
                              units, "displacement")
    for ax in axes:
        ax.set_xlim(left=0)
    if np.nanmax(np.abs(res.node["radial_offset"])) < 1e-6:      # < 1 µm everywhere: say why the curves lie on 0
        no_data(axes[0], "the string stays on the hole axis\nin every load case (straight vertical hole)")
    written.append(_save(fig, out / "deflection.png"))

    q = res.contact_per_length()
    fig, axes = _profile_pair(f"{title}: wall contact force per length of string", "contact force (N/m)", md,
                              [(n, q[i]) for i, n in enumerate(names)], top, None, units, "force_per_length")
    for ax in axes:
        ax.set_xlim(left=0)
    if not np.any(q > 0):
        no_data(axes[0], "no wall contact in any load case")
    written.append(_save(fig, out / "contact_force.png"))

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 6), sharey=True)
    for i, name in enumerate(res.load_cases):
        l, = a1.plot(res.elem["axial_force"][i] / 1e3, emd, lw=1.2, label=pretty(name))
        a2.plot(res.elem["torque"][i] / 1e3, emd, lw=1.2, color=l.get_color())
        if soft is not None and name in soft.cases:
            c = soft[name]
            a1.plot(c.force / 1e3, soft.md, ":", color=l.get_color(), lw=1)
            a2.plot(c.torque / 1e3, soft.md, ":", color=l.get_color(), lw=1)
    a1.set_xlabel("axial force (kN, tension +)")
    a2.set_xlabel("torque (kN·m)")
    depth_axis(a1, "MD (m)")
    for a in (a1, a2):
        a.grid(alpha=0.3)
        plain_ticks(a)
    show_units(a1, "x", units, "force")
    show_units(a2, "x", units, "torque")
    show_units(a1, "y", units, "depth")
    handles = a1.get_legend_handles_labels()[0]
    if soft is not None:
        handles += [Line2D([], [], color="k", lw=1.2, label="FE (solid)"),
                    Line2D([], [], color="k", ls=":", lw=1, label="soft string (dotted)")]
    a1.legend(handles=handles, fontsize=7, loc="lower left")
    fig.suptitle(f"{title}: axial force and torque")
    written.append(_save(fig, out / "force_torque.png"))
    return written


_KIND_COLOUR = {"lateral": "C0", "torsional": "C3", "axial": "C2"}
_WHIRL_STYLE = {"forward": "-", "backward": "--", "planar": "-"}


def plot_campbell(res: ModalResult, title: str = ""):
    """Campbell diagram: tracked modes vs spin, excitation orders, operating speed, critical speeds."""
    fig, ax = plt.subplots(figsize=(8, 5.5))
    rpm = res.rpm
    for j in range(res.frequency.shape[1]):
        ax.plot(rpm, res.frequency[:, j], _WHIRL_STYLE.get(res.whirl[-1, j], "-"),
                color=_KIND_COLOUR.get(res.kind[-1, j], "C0"), lw=1)
    f_top = float(np.nanmax(res.frequency)) if res.frequency.size else 0.0
    orders = [float(k) for k in np.atleast_1d(res.attrs.get("orders", [1.0]))]
    f_exc = max(orders) * rpm[-1] / 60 if len(rpm) else 0.0
    ymax = 1.08 * max(f_top, f_exc, 1e-3)
    fb = np.asarray(res.bha_modes["frequency"], float) if res.bha_modes is not None else np.zeros(0)
    fb = fb[(fb > 0) & (fb <= ymax)]
    for f in fb:   # BHA modes (BHA clamped at the top of its window): where 1x, 2x ... meet them
        ax.axhline(f, color="tab:purple", ls="-.", lw=1)
        for k in orders:
            if rpm[0] <= 60 * f / k <= rpm[-1] and res.physical:
                ax.plot(60 * f / k, f, "D", color="tab:purple", ms=4)
    ax.set_xlim(rpm[0], rpm[-1] if rpm[-1] > rpm[0] else rpm[0] + 1)
    ax.set_ylim(0, ymax)
    if f_exc > 1.02 * f_top:
        ax.axhspan(f_top, ymax, color="0.9", lw=0)
        ax.text(0.02, (f_top + ymax) / 2, f"modes above {f_top:.3g} Hz not computed\n"
                f"({res.frequency.shape[1]} modes; more with --modes)", fontsize=8, color="0.35",
                transform=ax.get_yaxis_transform(), va="center")
    for k in orders:
        ax.plot(rpm, k * rpm / 60, "k:", lw=1)
        # label where the line leaves the chart (top edge or right edge), inside the axes
        x_end = min(rpm[-1], 60 * ymax / k)
        ax.annotate(f"{k:g}× spin" + (" (unbalance)" if k == 1 else ""), (x_end, k * x_end / 60),
                    xytext=(-4, -12), textcoords="offset points", ha="right", fontsize=8)
    op = res.attrs.get("operating_rpm")
    if op is not None:
        ax.axvline(op, color="tab:orange", lw=1.2)
        ax.annotate(f"operating {op:g} rpm", (op, 0.97 * ymax), xytext=(4, 0), textcoords="offset points",
                    fontsize=8, color="tab:orange", va="top")
    for c in res.critical:
        ax.plot(c["rpm"], c["frequency_hz"], "ko", ms=3.5)
    handles = [Line2D([], [], color="C0", label="lateral, forward whirl"),
               Line2D([], [], color="C0", ls="--", label="lateral, backward whirl"),
               Line2D([], [], color="C3", label="torsional"), Line2D([], [], color="C2", label="axial"),
               Line2D([], [], color="k", ls=":", label="excitation (order × spin)")]
    if res.critical:
        handles.append(Line2D([], [], color="k", marker="o", ls="", ms=3.5, label="critical speed"))
    if fb.size:
        handles.append(Line2D([], [], color="tab:purple", ls="-.", marker="D", ms=4,
                              label="BHA mode (clamped above the BHA)\nand its critical speed"))
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    if not res.physical:
        ax.text(0.5, 0.5, "static state past buckling:\nthese modes are NOT physical\n(no critical speeds)",
                transform=ax.transAxes, ha="center", va="center", fontsize=13, color="tab:red", alpha=0.8,
                bbox={"boxstyle": "round", "fc": "white", "ec": "tab:red"})
    ax.set_xlabel("spin speed (rpm)")
    ax.set_ylabel("natural frequency (Hz)")
    ax.grid(alpha=0.3)
    plain_ticks(ax)
    ax.set_title(f"{title}: Campbell diagram (modes tracked by shape)", fontsize=10)
    return fig


def _shown_modes(res: ModalResult, n: int) -> list[int]:
    """The lowest modes and the most BHA-dominant ones (about half each), in frequency order.

    Of a pair at the same frequency (the two planes of a lateral mode without spin) only the
    first is shown.
    """
    f = res.frequency[0]
    order = list(range(res.shapes.shape[0]))
    if res.bha_energy is not None:
        order = order[: n - n // 2] + sorted(order[n - n // 2:], key=lambda j: -res.bha_energy[j])
    chosen: list[int] = []
    for j in order:
        if len(chosen) >= n:
            break
        if all(abs(f[j] - f[i]) > 1e-3 * max(abs(f[i]), 1e-9) for i in chosen):
            chosen.append(j)
    return sorted(chosen)


def plot_mode_shapes(res: ModalResult, title: str = "", n_shapes: int = 6, units=None):
    """Mode shapes at the first speed, depth down: whole string (top row) and BHA (bottom row)."""
    modes = _shown_modes(res, n_shapes)
    n = max(len(modes), 1)
    fig, axes = plt.subplots(2, n, figsize=(2.3 * n + 1, 9), squeeze=False, sharex=True,
                             gridspec_kw={"height_ratios": [3, 2]})
    md = res.node_md
    top = _bha_top(res)
    bha = md >= top
    for c, j in enumerate(modes):
        s = res.shapes[j]
        lat = np.hypot(s[:, 1], s[:, 2])
        for r, sel in ((0, slice(None)), (1, bha)):
            ax = axes[r, c]
            ax.plot(lat[sel], md[sel], color="C0", lw=1, label="lateral |v, w|")
            ax.plot(s[sel, 0], md[sel], color="C2", lw=1, label="axial |u|")
            ax.plot(s[sel, 3], md[sel], color="C3", lw=1, label="torsion |θx|")
            depth_axis(ax, "MD (m)" if c == 0 else "", float(md[sel][0]), float(md[sel][-1]))
            show_units(ax, "y", units, "depth")
            ax.grid(alpha=0.3)
            if r == 0:
                ax.axhspan(top, md[-1], color="0.85", alpha=0.6, lw=0)
            elif max(lat[sel].max(), s[sel, 0].max(), s[sel, 3].max()) < 0.01:
                no_data(ax, "BHA at rest\nin this mode")
        share = f", {100 * res.bha_energy[j]:.0f} % in BHA" if res.bha_energy is not None else ""
        axes[0, c].set_title(f"mode {j + 1}\n{res.frequency[0, j]:.3g} Hz {res.kind[0, j]}{share}", fontsize=8)
        axes[1, c].set_xlabel("amplitude (scaled)")
        axes[1, c].set_xlim(0, 1.05)
    if not modes:
        no_data(axes[0, 0], "no modes")
    axes[1, 0].set_title("BHA (shaded above)", fontsize=8)
    unique_legend(axes[0, 0], fontsize=7, loc="lower right")
    note = "" if res.physical else "  — NOT PHYSICAL: state past buckling"
    fig.suptitle(f"{title}: mode shapes at {res.rpm[0]:g} rpm (lowest and most BHA-dominant modes){note}",
                 fontsize=10, color="k" if res.physical else "tab:red")
    return fig


def modal_figures(res: ModalResult, out: Path, title: str = "", n_shapes: int = 6, units=None) -> list[Path]:
    """campbell.png (tracked modes vs rpm with the excitation orders) and mode_shapes.png
    (``units``: display units of the depth axes, None = SI; the Campbell diagram is in rpm and Hz)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    return [_save(plot_campbell(res, title), out / "campbell.png"),
            _save(plot_mode_shapes(res, title, n_shapes, units), out / "mode_shapes.png")]


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    return save(fig, path)
