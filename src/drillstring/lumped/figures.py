"""Figures of seed 001 (Figs. 3-6) from lumped-model results.

* :func:`plot_lumped` — for one result, per body (string = Fig. 3, BHA = Fig. 4): orbit with
  the clearance circle, radial displacement vs time with the clearance drawn, axial
  displacement (bit bounce), whirl velocity, rotation speed with the top-drive speed.
* :func:`plot_study` — several results overlaid (Figs. 5-6 for the WOB study; the same for
  inclination, top-drive speed or bit type), one figure per body.

Matplotlib with the non-interactive Agg backend; files are PNG. Returns the paths written.
``units`` (a :class:`~drillstring.display_units.DisplayUnits`, None = SI): displacements in
inches and WOB in klbf for field units.
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ..plots.style import RPM, equal_extent, flat_span, plain_ticks, plt, show_units

__all__ = ["plot_lumped", "plot_study"]

_BODY = {1: "drill string below the neutral point", 2: "BHA"}
_GAP = {1: "clearance_string", 2: "clearance_bha"}


def _panels(fig, axes, ds: xr.Dataset, i: int, label: str | None, color=None, units=None) -> None:
    """Six panels of body ``i`` in the units of the FE figures (mm, rpm); orbit looking down-hole
    with the right side across and the high side up, like the FE orbits."""
    t = ds["time"].values
    s = float(ds.attrs[_GAP[i]]) * 1e3
    ax = axes[0]
    ax.plot(ds[f"y{i}"] * 1e3, ds[f"x{i}"] * 1e3, lw=0.5, color=color, label=label)
    circ = np.linspace(0, 2 * np.pi, 361)
    ax.plot(s * np.cos(circ), s * np.sin(circ), "k--", lw=0.8)
    equal_extent(ax, [-s, s], [-s, s], 1.1 * s, pad=0.0)
    ax.set_xlabel("right side y (mm)")
    ax.set_ylabel("high side x (mm)")
    ax.set_title("(a) orbit, wall dashed")
    axes[1].plot(t, ds[f"r{i}"] * 1e3, lw=0.5, color=color, label=label)
    axes[1].axhline(s, color="k", ls="--", lw=0.8)
    axes[1].set_ylabel("radial displacement (mm)")
    axes[1].set_title("(b) radial displacement (wall dashed)")
    axes[2].plot(t, ds[f"z{i}"] * 1e3, lw=0.5, color=color, label=label)
    axes[2].set_ylabel("axial displacement (mm, + down-hole)")
    axes[2].set_title("(c) axial displacement")
    axes[3].plot(t, ds[f"whirl_velocity{i}"] * RPM, lw=0.5, color=color, label=label)
    axes[3].set_ylabel("whirl speed (rpm)")
    axes[3].set_title("(d) whirl speed (+ forward)")
    axes[4].plot(t, ds[f"theta{i}"] / (2 * np.pi), lw=0.5, color=color, label=label)
    axes[4].set_ylabel("whirl angle (rev)")
    axes[4].set_title("(e) whirl angle")
    axes[5].plot(t, ds[f"phidot{i}"] * RPM, lw=0.5, color=color, label=label)
    axes[5].axhline(float(ds.attrs["top_drive_speed"]) * RPM, color="k", ls="--", lw=0.8)
    axes[5].set_ylabel("rotation speed (rpm)")
    axes[5].set_title("(f) rotation speed (top drive dashed)")
    for ax in axes[1:]:
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
        plain_ticks(ax)
        flat_span(ax)
        if t.size > 1:
            ax.set_xlim(t[0], t[-1])
    for ax, which in ((axes[0], "x"), (axes[0], "y"), (axes[1], "y"), (axes[2], "y")):
        show_units(ax, which, units, "displacement")


def _wob(ds, units) -> str:
    if units is None or units.system == "si":
        return f"{ds.attrs['wob'] / 1e3:g} kN"
    return f"{units(ds.attrs['wob'], 'force'):.3g} {units.unit('force')}"


def _name(ds) -> str:
    n = ds.attrs.get("case_name", "")
    return f"{n}: " if n else ""


def plot_lumped(ds: xr.Dataset, outdir: str | Path, prefix: str = "lumped", units=None) -> list[Path]:
    """Figs. 3 and 4 of seed 001 for one result: ``<prefix>_string.png``, ``<prefix>_bha.png``."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = []
    for i, tag in ((1, "string"), (2, "bha")):
        fig, axes = plt.subplots(2, 3, figsize=(14, 8), layout="constrained")
        _panels(fig, axes.ravel(), ds, i, None, units=units)
        fig.suptitle(f"{_name(ds)}{_BODY[i]}: WOB {_wob(ds, units)}, "
                     f"inclination {np.degrees(ds.attrs['inclination']):g} deg, "
                     f"{ds.attrs['top_drive_speed'] * RPM:.3g} rpm")
        path = outdir / f"{prefix}_{tag}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def plot_study(results: Sequence[xr.Dataset], labels: Sequence[str], outdir: str | Path,
               name: str = "study", units=None) -> list[Path]:
    """Overlay several results (Figs. 5/6 style): ``<name>_string.png`` and ``<name>_bha.png``."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    paths = []
    for i, tag in ((1, "string"), (2, "bha")):
        fig, axes = plt.subplots(2, 3, figsize=(14, 8), layout="constrained")
        for k, (ds, lab) in enumerate(zip(results, labels)):
            _panels(fig, axes.ravel(), ds, i, lab, color=colors[k % len(colors)], units=units)
        axes[0, 0].legend(loc="upper right", fontsize=8)
        fig.suptitle(f"{_name(results[0]) if results else ''}{_BODY[i]}: {name}")
        path = outdir / f"{name}_{tag}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths
