"""Figures of the riser: envelopes along depth, time histories at the top and joints, modes.

Every function takes ``units`` (a :class:`~drillstring.display_units.DisplayUnits`, None = SI):
ft, in, klbf, ksi in field units.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..plots.style import depth_axis, plt, save, show_units, unique_legend
from ..case.loader import case_from_dict
from .analysis import RiserResponse


def _waterline(ax, air_gap):
    ax.axhline(air_gap, color="tab:blue", lw=0.8, ls="--", label="still-water level")


def _md_text(md, units) -> str:
    return f"{md:.0f} m" if units is None or units.system == "si" else units.format(md, "depth", 0)


def envelope_figure(res: RiserResponse, tension, air_gap: float, path: Path, title: str = "",
                    units=None) -> Path:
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
    for a, q, drawn in ((ax[0], "displacement", "m"), (ax[1], "stress", None), (ax[2], "force", None)):
        show_units(a, "x", units, q, drawn)
    show_units(ax[0], "y", units, "depth")
    fig.suptitle(title + " — riser envelopes")
    return save(fig, path)


def time_figure(res: RiserResponse, path: Path, depths=(0.25, 0.5, 0.75), title: str = "", units=None) -> Path:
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
        ax[2].plot(res.t, res.displacement[:, k, 0], label=f"north, MD {_md_text(res.md[k], units)}")
        ax[2].plot(res.t, res.displacement[:, k, 1], ls=":", label=f"east, MD {_md_text(res.md[k], units)}")
    ax[2].set_ylabel("displacement (m)")
    ax[2].set_xlabel("time (s)")
    ax[2].legend(fontsize=7, ncol=3)
    for a in ax:
        a.grid(alpha=0.3)
    show_units(ax[0], "y", units, "force")
    show_units(ax[2], "y", units, "displacement", "m")
    fig.suptitle(title + " — riser in time")
    return save(fig, path)


def modes_figure(md, shapes, freqs_hz, air_gap: float, path: Path, title: str = "", n: int = 4,
                 units=None) -> Path:
    """First ``n`` lateral mode shapes (normalized to 1) vs MD."""
    fig, ax = plt.subplots(figsize=(5, 6))
    for j in range(min(n, shapes.shape[1])):
        s = shapes[:, j] / np.max(np.abs(shapes[:, j]))
        ax.plot(s, md, label=f"mode {j + 1}: {freqs_hz[j]:.4f} Hz")
    _waterline(ax, air_gap)
    ax.set_xlabel("lateral displacement (normalized)")
    depth_axis(ax, "MD from the tensioner (m)", md[0], md[-1])
    ax.grid(alpha=0.3)
    show_units(ax, "y", units, "depth")
    unique_legend(ax, fontsize=8)
    ax.set_title(title + " — riser modes")
    return save(fig, path)




def _riser_at(ds, md, t):
    """Riser lateral displacement (n, 2) at MD ``md`` and times t, from the riser samples."""
    rmd = ds["riser_md"].values
    rt = ds["riser_time"].values
    out = []
    for comp in ("riser_north", "riser_east"):
        along = np.array([np.interp(md, rmd, row) for row in ds[comp].values])     # (n_samples,)
        out.append(np.interp(t, rt, along))
    return np.stack(out, axis=1)


def coupled_figures(ds, out: Path, title: str = "", inside_md: float = 100.0, below_md: float = 600.0,
                    units=None) -> list[Path]:
    """Figures of a coupled run (an xarray Dataset of ``drillstring run`` on a case with a riser):

    ``orbits.png`` — the string's orbit at a monitor inside the riser (absolute, and relative to
    the riser's axis with the bore's clearance circle) and at one below the mudline (with the
    hole's), equal scale; ``impacts.png`` — contact onsets per metre on the riser and on the
    hole along MD; ``bit_speed.png`` — bit and top spin; ``riser_angles.png`` — top and bottom
    joint angles; ``riser_motion.png`` — the riser's
    displacement along depth at the samples and its envelope.
    """
    out = Path(out)
    written = []
    t = ds["time"].values
    mmd = ds["monitor_md"].values
    L = float(ds.attrs.get("riser_length_m", np.nan))
    fig, ax = plt.subplots(1, 2, figsize=(11, 5.5))
    for a, target, where in ((ax[0], inside_md, "inside the riser"), (ax[1], below_md, "below the mudline")):
        j = int(np.argmin(np.abs(mmd - target)))
        v, w = ds["v"].values[:, j] * 1e3, ds["w"].values[:, j] * 1e3
        if mmd[j] < L:
            rz = _riser_at(ds, mmd[j], t) * 1e3
            a.plot(rz[:, 1], rz[:, 0], color="0.6", lw=0.8, label="riser axis")
            a.plot(w, v, lw=0.8, label="string (absolute)")
            a.plot(w - rz[:, 1], v - rz[:, 0], lw=0.8, label="string relative to the riser")
        else:
            a.plot(w, v, lw=0.8, label="string")
        c = _clearance(ds, mmd[j]) * 1e3
        th = np.linspace(0, 2 * np.pi, 200)
        a.plot(c * np.cos(th), c * np.sin(th), "k--", lw=0.8, label="wall (clearance)")
        a.set_aspect("equal", adjustable="datalim")
        a.set_xlabel("east (mm)")
        a.set_ylabel("north (mm)")
        a.set_title(f"MD {_md_text(mmd[j], units)}, {where}")
        show_units(a, "x", units, "displacement")
        show_units(a, "y", units, "displacement")
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc="upper right")
    fig.suptitle(title + " — orbits")
    written.append(save(fig, out / "orbits.png"))

    fig, ax = plt.subplots(figsize=(6, 6))
    nmd = ds["node_md"].values
    # the bit runs at the hole's size (no clearance): its contact chatter is not an impact site
    below = (nmd >= L) & (_clearance(ds, nmd) > 1e-3)
    ax.barh(ds["riser_string_md"].values, ds["riser_impacts_per_m"].values, height=4.0, label="on the riser")
    ax.barh(nmd[below], ds["impacts_per_m"].values[below], height=4.0, label="on the hole")
    ax.axhline(L, color="tab:blue", lw=0.8, ls="--", label="wellhead (mudline)")
    ax.set_xlabel("contact onsets per metre")
    depth_axis(ax, "MD (m)", 0.0, float(nmd[-1]))
    show_units(ax, "y", units, "depth")
    if units is not None and units.system != "si":   # onsets per metre → per foot
        from ..plots.style import scale_axis
        scale_axis(ax.xaxis, 1.0 / units.factor("depth"))
        ax.set_xlabel(f"contact onsets per {units.unit('depth')}")
    ax.grid(alpha=0.3)
    unique_legend(ax, fontsize=8)
    ax.set_title(title + " — impacts per metre")
    written.append(save(fig, out / "impacts.png"))

    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, ds["bit_spin"].values * 30 / np.pi, lw=0.8, label="bit")
    ax.plot(t, ds["top_spin"].values * 30 / np.pi, lw=0.8, label="top")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("spin (rpm)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title + " — bit speed")
    written.append(save(fig, out / "bit_speed.png"))

    if "riser_top_angle" in ds:
        fig, ax = plt.subplots(figsize=(9, 4))
        rt = ds["riser_time"].values
        ax.plot(rt, np.degrees(ds["riser_top_angle"].values), lw=0.9, label="top joint")
        ax.plot(rt, np.degrees(ds["riser_bottom_angle"].values), lw=0.9, label="bottom joint")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("riser angle from the vertical (deg)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title(title + " — riser joint angles")
        written.append(save(fig, out / "riser_angles.png"))

    fig, ax = plt.subplots(1, 2, figsize=(11, 6))
    rmd = ds["riser_md"].values
    rn = ds["riser_north"].values
    for k in np.linspace(0, rn.shape[0] - 1, 8).astype(int):
        ax[0].plot(rn[k], rmd, lw=0.8, label=f"t = {float(ds['riser_time'].values[k]):.1f} s")
    ax[0].plot(ds["riser_envelope"].values, rmd, "k", lw=1.5, label="envelope")
    ax[0].set_xlabel("riser displacement north (m)")
    depth_axis(ax[0], "MD from the tensioner (m)", rmd[0], rmd[-1])
    show_units(ax[0], "x", units, "displacement", "m")
    show_units(ax[0], "y", units, "depth")
    ax[0].legend(fontsize=7)
    ax[0].grid(alpha=0.3)
    from ..display_units import DisplayUnits
    u = units or DisplayUnits("si")    # two quantities on one axis: the values themselves converted
    ax[1].plot(u(ds["riser_stress_max"].values, "stress"), rmd,
               label=f"bending stress envelope ({u.unit('stress')})")
    ax[1].plot(u(ds["riser_contact_force_max"].values, "force"), rmd,
               label=f"largest string force on it ({u.unit('force')})")
    depth_axis(ax[1], "MD from the tensioner (m)", rmd[0], rmd[-1])
    show_units(ax[1], "y", units, "depth")
    ax[1].legend(fontsize=8)
    ax[1].grid(alpha=0.3)
    fig.suptitle(title + " — riser motion in the coupled run")
    written.append(save(fig, out / "riser_motion.png"))
    return written


def _clearance(ds, md):
    """Radial clearance (m) at MD from the case stored in the results (hole and string contact sizes)."""
    case = case_from_dict(json.loads(ds.attrs["case_json"]))
    md = np.atleast_1d(np.asarray(md, float))
    c = 0.5 * (case.hole().at(md).diameter - case.drillstring().at(md).contact_od)
    return c if c.size > 1 else float(c[0])


__all__ = ["coupled_figures", "envelope_figure", "modes_figure", "time_figure"]
