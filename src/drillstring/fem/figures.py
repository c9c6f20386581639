"""Figures of the FE static and modal results (matplotlib, Agg; pure functions of a result)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plots.style import plt, save
from .results import ModalResult, StaticResult


def static_figures(res: StaticResult, out: Path, soft=None, title: str = "") -> list[Path]:
    """deflection.png, contact_force.png, force_torque.png (FE beside the soft string if given)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    md, emd = res.node_md, res.elem_md

    fig, ax = plt.subplots(figsize=(10, 4))
    for i, name in enumerate(res.load_cases):
        ax.plot(md, res.node["radial_offset"][i] * 1e3, lw=1, label=name)
    ax.plot(md, res.node["clearance"][0] * 1e3, "k--", lw=1, label="radial clearance")
    ax.set(xlabel="MD (m)", ylabel="lateral offset from hole axis (mm)", title=f"{title} deflected shape")
    ax.legend(fontsize=7)
    written.append(_save(fig, out / "deflection.png"))

    fig, ax = plt.subplots(figsize=(10, 4))
    for i, name in enumerate(res.load_cases):
        ax.plot(md, res.node["contact_force"][i] / 1e3, lw=1, label=name)
    ax.set(xlabel="MD (m)", ylabel="contact force per node (kN)", title=f"{title} wall contact")
    ax.legend(fontsize=7)
    written.append(_save(fig, out / "contact_force.png"))

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 5), sharey=True)
    for i, name in enumerate(res.load_cases):
        l, = a1.plot(res.elem["axial_force"][i] / 1e3, emd, lw=1.2, label=f"FE {name}")
        a2.plot(res.elem["torque"][i] / 1e3, emd, lw=1.2, color=l.get_color())
        if soft is not None and name in soft.cases:
            c = soft[name]
            a1.plot(c.force / 1e3, soft.md, ":", color=l.get_color(), lw=1)
            a2.plot(c.torque / 1e3, soft.md, ":", color=l.get_color(), lw=1)
    a1.set(xlabel="axial force (kN, tension +)", ylabel="MD (m)")
    a2.set(xlabel="torque (kN·m)")
    a1.invert_yaxis()
    a1.legend(fontsize=7)
    fig.suptitle(f"{title} axial force and torque (solid FE, dotted soft string)")
    written.append(_save(fig, out / "force_torque.png"))
    return written


def modal_figures(res: ModalResult, out: Path, title: str = "", n_shapes: int = 6) -> list[Path]:
    """campbell.png (natural frequencies vs rpm with 1× and user orders) and mode_shapes.png."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    fig, ax = plt.subplots(figsize=(7, 5))
    style = {"forward": "-", "backward": "--", "planar": "-"}
    colors = {"lateral": "C0", "torsional": "C3", "axial": "C2"}
    for j in range(res.frequency.shape[1]):
        kind = res.kind[-1, j]
        wh = res.whirl[-1, j]
        ax.plot(res.rpm, res.frequency[:, j], style.get(wh, "-"), color=colors.get(kind, "C0"), lw=1)
    for k in res.attrs.get("orders", [1.0]):
        ax.plot(res.rpm, k * res.rpm / 60, "k:", lw=1)
        ax.annotate(f"{k:g}×", (res.rpm[-1], k * res.rpm[-1] / 60), fontsize=8)
    for c in res.critical:
        ax.plot(c["rpm"], c["frequency_hz"], "ko", ms=3)
    ax.set(xlabel="spin speed (rpm)", ylabel="natural frequency (Hz)",
           ylim=(0, 1.05 * float(np.nanmax(res.frequency))),
           title=f"{title} Campbell diagram (blue lateral, red torsional, green axial; -- backward)")
    written.append(_save(fig, out / "campbell.png"))

    n = min(n_shapes, res.shapes.shape[0])
    fig, axes = plt.subplots(n, 1, figsize=(10, 1.6 * n), sharex=True)
    axes = np.atleast_1d(axes)
    for j, ax in enumerate(axes):
        s = res.shapes[j]
        for c, lab in enumerate(["u", "v", "w", "θx"]):
            ax.plot(res.node_md, s[:, c], lw=1, label=lab)
        ax.set_ylabel(f"{res.frequency[0, j]:.3g} Hz", fontsize=8)
        ax.text(0.01, 0.8, res.kind[0, j], transform=ax.transAxes, fontsize=8)
    axes[0].legend(fontsize=7, ncol=4)
    axes[-1].set_xlabel("MD (m)")
    fig.suptitle(f"{title} mode shapes at {res.rpm[0]:g} rpm (amplitude, scaled)")
    written.append(_save(fig, out / "mode_shapes.png"))
    return written


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    return save(fig, path)
