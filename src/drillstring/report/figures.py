"""Interactive (plotly) figures of the HTML report: pure functions of results, shown in display units.

Every function takes SI results and a :class:`~drillstring.display_units.DisplayUnits` and
returns a ``plotly.graph_objects.Figure``. Conventions as in the matplotlib figures: depth down
(MD on a reversed vertical axis) wherever a quantity is plotted along the string, equal scales
where geometry is drawn.
"""
from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from ..display_units import DisplayUnits

__all__ = ["trajectory_figure", "tnd_figure", "broomstick_figure", "static_figure", "campbell_figure",
           "transient_surface_figure", "transient_spin_figure", "transient_orbits_figure",
           "transient_monitor_figure", "transient_profile_figure"]

TEMPLATE = "plotly_white"
# load cases in the order engineers read them, each with one colour across every figure
CASE_COLOURS = {"pick_up": "#1f77b4", "slack_off": "#d62728", "rotating_off_bottom": "#2ca02c",
                "rotary_drilling": "#9467bd", "sliding": "#ff7f0e", "back_reaming": "#8c564b"}
MAX_POINTS = 4000     # time series are decimated to this many samples (the browser stays responsive)


def _pretty(name: str) -> str:
    return {"wob": "WOB", "tob": "TOB"}.get(name, name.replace("_", " "))


def _colour(name: str, k: int) -> str:
    palette = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f"]
    return CASE_COLOURS.get(name, palette[k % len(palette)])


def _every(n: int) -> int:
    return max(1, int(np.ceil(n / MAX_POINTS)))


def _depth_axis(fig, u: DisplayUnits, name: str = "MD", **where):
    fig.update_yaxes(title_text=u.label(name, "depth"), autorange="reversed", **where)


# ---------------------------------------------------------------- well
def trajectory_figure(traj, u: DisplayUnits, string_md=None, title: str = "") -> go.Figure:
    """3-D well path (north, east, TVD down) with equal scales, coloured by dogleg severity.

    Axes get a common span (the largest extent of the path, at least 10 % of its TVD) so a
    vertical or planar well is a line in a box rather than a line on a ±0.04 m axis.
    """
    n, e, z = (u(a, "depth") for a in (traj.north, traj.east, traj.tvd))
    dls = u(traj.dls, "dls")
    md = u(traj.md, "depth")
    span = max(np.ptp(n), np.ptp(e), np.ptp(z), 0.1 * max(abs(z).max(), 1.0))
    centre = [0.5 * (a.min() + a.max()) for a in (n, e, z)]
    rng = [[c - 0.55 * span, c + 0.55 * span] for c in centre]
    hover = (f"MD %{{customdata[0]:.1f}} {u.unit('depth')}<br>N %{{x:.1f}}, E %{{y:.1f}}, TVD %{{z:.1f}} "
             f"{u.unit('depth')}<br>DLS %{{customdata[1]:.2f}} {u.unit('dls')}<extra></extra>")
    fig = go.Figure(go.Scatter3d(
        x=n, y=e, z=z, mode="lines", customdata=np.column_stack([md, dls]), hovertemplate=hover,
        # plain lists: plotly.js reads a typed array as a colour here, not as values on the scale
        line=dict(width=6, color=dls.tolist(), colorscale="Viridis", colorbar=dict(title=u.unit("dls")),
                  cmin=0.0, cmax=max(float(dls.max()), 1.0)),    # a straight well: 0 on a 0–1 scale
        name="well path", showlegend=False))    # a legend entry of a colour-scaled 3-D line: plotly.js warns
    if string_md is not None:     # the BHA (below the drill pipe) drawn thicker in red
        pts = traj.at(np.asarray(string_md, float))
        fig.add_trace(go.Scatter3d(x=u(pts.xyz[:, 0], "depth"), y=u(pts.xyz[:, 1], "depth"),
                                   z=u(pts.xyz[:, 2], "depth"), mode="lines", line=dict(width=12, color="red"),
                                   name="BHA", hoverinfo="skip"))
    # look across the well's departure (from the side), not along it
    dn, de = n[-1] - n[0], e[-1] - e[0]
    h = float(np.hypot(dn, de))
    if h > 0.01 * span:
        camera = dict(eye=dict(x=-1.9 * de / h, y=1.9 * dn / h, z=0.5))
    else:   # a vertical well: the usual oblique view, so north and east both read
        camera = dict(eye=dict(x=1.35, y=1.35, z=0.6))
    fig.update_layout(template=TEMPLATE, title=f"{title}: well path (equal scales)", height=620,
                      scene_camera=camera,
                      scene=dict(xaxis=dict(title=u.label("north", "depth"), range=rng[0]),
                                 yaxis=dict(title=u.label("east", "depth"), range=rng[1]),
                                 zaxis=dict(title=u.label("TVD", "depth"), range=rng[2][::-1]),
                                 aspectmode="cube"),
                      legend=dict(x=0, y=1))
    return fig


def survey_figure(traj, u: DisplayUnits, title: str = "") -> go.Figure:
    """Inclination, azimuth and DLS along MD (depth down)."""
    fig = make_subplots(rows=1, cols=3, shared_yaxes=True, horizontal_spacing=0.04,
                        subplot_titles=("inclination", "azimuth", "dogleg severity"))
    md = u(traj.md, "depth")
    for col, (vals, q, name) in enumerate([(traj.inc, "angle", "inc"), (traj.azi, "angle", "azi"),
                                           (traj.dls, "dls", "DLS")], start=1):
        fig.add_trace(go.Scatter(x=u(vals, q), y=md, mode="lines", name=name, showlegend=False,
                                 line=dict(shape="hv") if name == "DLS" else None), row=1, col=col)
        fig.update_xaxes(title_text=u.label(name, q), row=1, col=col)
    _depth_axis(fig, u, row=1, col=1)
    fig.update_layout(template=TEMPLATE, title=f"{title}: survey", height=480)
    return fig


# ---------------------------------------------------------------- torque and drag
def tnd_figure(res, u: DisplayUnits, title: str = "") -> go.Figure:
    """Axial force and torque along MD per load case, with the sinusoidal and helical buckling
    limits (compression, drawn as negative forces) as open lines."""
    fig = make_subplots(rows=1, cols=3, shared_yaxes=True, horizontal_spacing=0.04,
                        subplot_titles=("axial force (tension +)", "torque", "wall force per length"))
    md = u(res.md, "depth")
    for k, name in enumerate(res.names):
        c = res[name]
        col = _colour(name, k)
        common = dict(legendgroup=name, line=dict(color=col, width=1.6))
        fig.add_trace(go.Scatter(x=u(c.force, "force"), y=md, name=_pretty(name), **common), row=1, col=1)
        fig.add_trace(go.Scatter(x=u(c.torque, "torque"), y=md, name=_pretty(name), showlegend=False, **common),
                      row=1, col=2)
        fig.add_trace(go.Scatter(x=u(res.normal_per_length(name), "force_per_length"), y=md, name=_pretty(name),
                                 showlegend=False, **common), row=1, col=3)
    for lim, name, dash in ((res.sinusoidal_limit, "sinusoidal buckling limit", "dash"),
                            (res.helical_limit, "helical buckling limit", "dot")):
        x = -u(lim, "force")
        x = np.where(np.isfinite(x), x, np.nan)
        fig.add_trace(go.Scatter(x=x, y=md, name=name, line=dict(color="black", dash=dash, width=1.2)),
                      row=1, col=1)
    # the limits run to large compressions where the string is stiff or the hole tight: keep
    # the forces readable and let the limits leave the chart there
    fmin = min(float(np.nanmin(u(res[n].force, "force"))) for n in res.names)
    fmax = max(float(np.nanmax(u(res[n].force, "force"))) for n in res.names)
    pad = 0.1 * (fmax - min(fmin, 0.0)) + 1e-9
    lo = min(fmin, 0.0) - max(pad, 0.5 * abs(min(fmin, 0.0)))
    fig.update_xaxes(title_text=u.label("axial force", "force"), range=[lo, fmax + pad], row=1, col=1)
    fig.update_xaxes(title_text=u.label("torque", "torque"), row=1, col=2)
    fig.update_xaxes(title_text=u.label("wall force", "force_per_length"), row=1, col=3)
    _depth_axis(fig, u, row=1, col=1)
    fig.update_layout(template=TEMPLATE, title=f"{title}: soft-string torque and drag", height=620)
    return fig


def broomstick_figure(b, u: DisplayUnits, title: str = "", measured: dict | None = None) -> go.Figure:
    """Hook load and surface torque vs bit depth (depth down) per friction coefficient; ``measured``:
    a rig log's samples by load case (``{name: (bit depth m, hook load N, torque N*m)}``) as dots."""
    fig = make_subplots(rows=1, cols=2, shared_yaxes=True, horizontal_spacing=0.05,
                        subplot_titles=("hook load", "surface torque"))
    depth = u(b.bit_depth, "depth")
    dashes = ["solid", "dash", "dot", "dashdot", "longdash", "longdashdot"]
    has_torque = [bool(np.nanmax(np.abs(b.surface_torque[:, j, :]), initial=0.0) > 0) for j in range(len(b.cases))]
    for j, name in enumerate(b.cases):
        col = _colour(name, j)
        for i, mu in enumerate(b.friction):
            common = dict(legendgroup=name, line=dict(color=col, dash=dashes[i % len(dashes)], width=1.4),
                          name=f"{_pretty(name)}, μ = {mu:g}",
                          hovertemplate=f"{_pretty(name)}, μ = {mu:g}<br>%{{x:.1f}} at %{{y:.0f}} "
                                        f"{u.unit('depth')}<extra></extra>")
            fig.add_trace(go.Scatter(x=u(b.hook_load[i, j], "force"), y=depth, **common), row=1, col=1)
            if has_torque[j]:
                fig.add_trace(go.Scatter(x=u(b.surface_torque[i, j], "torque"), y=depth, showlegend=False,
                                         **common), row=1, col=2)
    for k, (name, (md, hook, torque)) in enumerate((measured or {}).items()):
        col = _colour(name, len(b.cases) + k if name not in b.cases else list(b.cases).index(name))
        every = _every(len(md))
        dots = dict(mode="markers", marker=dict(color=col, size=3, opacity=0.6), legendgroup=f"log {name}",
                    name=f"{_pretty(name)}, measured", hovertemplate=f"{_pretty(name)}, measured<br>%{{x:.1f}} at "
                                                                     f"%{{y:.0f}} {u.unit('depth')}<extra></extra>")
        y = u(np.asarray(md)[::every], "depth")
        fig.add_trace(go.Scatter(x=u(np.asarray(hook)[::every], "force"), y=y, **dots), row=1, col=1)
        t = np.asarray(torque, dtype=float)[::every]
        if name in ("rotating_off_bottom", "back_reaming") and np.any(np.isfinite(t)):
            fig.add_trace(go.Scatter(x=u(t, "torque"), y=y, showlegend=False, **dots), row=1, col=2)
    fig.update_xaxes(title_text=u.label("hook load", "force"), row=1, col=1)
    fig.update_xaxes(title_text=u.label("surface torque", "torque"), row=1, col=2)
    _depth_axis(fig, u, "bit depth", row=1, col=1)
    fig.update_layout(template=TEMPLATE, title=f"{title}: broomstick chart (line style: friction coefficient)",
                      height=620)
    return fig


# ---------------------------------------------------------------- FE statics
def node_tributary_length(node_md: np.ndarray) -> np.ndarray:
    """Length of string each node stands for (m): half of each adjacent element."""
    el = np.diff(node_md)
    trib = np.zeros(node_md.size)
    trib[:-1] += 0.5 * el
    trib[1:] += 0.5 * el
    return trib


def static_figure(st, u: DisplayUnits, bha_md: float | None = None, title: str = "") -> go.Figure:
    """FE wall contact force per length (N/m, independent of the element length) and lateral
    offset along MD per load case; a second row zooms on the BHA."""
    md = st.node_md
    trib = node_tributary_length(md)
    rows = 2 if bha_md is not None else 1
    titles = ["wall contact force per length", "lateral offset from the hole axis"]
    if rows == 2:
        titles += ["BHA: wall contact force per length", "BHA: lateral offset"]
    fig = make_subplots(rows=rows, cols=2, horizontal_spacing=0.06, vertical_spacing=0.1, subplot_titles=titles)
    for k, name in enumerate(st.load_cases):
        col = _colour(name, k)
        q = st.node["contact_force"][k] / np.maximum(trib, 1e-12)
        off = st.node["radial_offset"][k]
        for r in range(1, rows + 1):
            sel = slice(None) if r == 1 else md >= bha_md - 1e-9
            common = dict(legendgroup=name, name=_pretty(name), line=dict(color=col, width=1.3),
                          showlegend=r == 1)
            fig.add_trace(go.Scatter(x=u(q[sel], "force_per_length"), y=u(md[sel], "depth"), **common), row=r, col=1)
            fig.add_trace(go.Scatter(x=u(off[sel], "displacement"), y=u(md[sel], "depth"),
                                     **{**common, "showlegend": False}), row=r, col=2)
    clear = st.node["clearance"][0]
    for r in range(1, rows + 1):
        sel = slice(None) if r == 1 else md >= bha_md - 1e-9
        fig.add_trace(go.Scatter(x=u(clear[sel], "displacement"), y=u(md[sel], "depth"), name="radial clearance",
                                 line=dict(color="black", dash="dash", width=1), showlegend=r == 1,
                                 legendgroup="clearance"), row=r, col=2)
        fig.update_xaxes(title_text=u.label("contact force", "force_per_length"), row=r, col=1)
        fig.update_xaxes(title_text=u.label("offset", "displacement"), row=r, col=2)
        for c in (1, 2):
            _depth_axis(fig, u, row=r, col=c)
    fig.update_layout(template=TEMPLATE, title=f"{title}: FE static equilibrium with wall contact",
                      height=520 * rows)
    return fig


# ---------------------------------------------------------------- modal
def campbell_figure(md, u: DisplayUnits, operating_rpm: float, title: str = "") -> go.Figure:
    """Campbell diagram: natural frequencies vs spin speed, excitation orders k × spin (labelled),
    the operating speed and the critical speeds; the frequency axis stops a little above the
    highest order line at the top speed so order lines stay on the chart."""
    rpm = np.asarray(md.rpm, float)
    freq = np.asarray(md.frequency, float)
    # a one-element list comes back from netCDF as a scalar
    orders = [float(k) for k in np.atleast_1d(md.attrs.get("orders", 1.0))] or [1.0]
    fig = go.Figure()
    for j in range(freq.shape[1]):
        kind = str(md.kind[0, j]) if md.kind.size else ""
        fig.add_trace(go.Scatter(x=rpm, y=freq[:, j], mode="lines+markers", marker=dict(size=4),
                                 name=f"mode {j + 1} ({kind})", line=dict(width=1.2),
                                 hovertemplate=f"mode {j + 1} ({kind})<br>%{{y:.3f}} Hz at %{{x:.0f}} rpm"
                                               "<extra></extra>"))
    top = rpm.max() if rpm.size else operating_rpm
    fmax_orders = max(orders) * top / 60.0
    fmax = max(1.3 * fmax_orders, 1e-3)
    for k in orders:
        fig.add_trace(go.Scatter(x=[0, top], y=[0, k * top / 60.0], mode="lines", name=f"{k:g}× spin",
                                 line=dict(color="black", dash="dash", width=1), hoverinfo="skip"))
        fig.add_annotation(x=top, y=k * top / 60.0, text=f"{k:g}×", showarrow=False, xanchor="left",
                           font=dict(size=11))
    fig.add_vline(x=operating_rpm, line=dict(color="red", width=1.5),
                  annotation_text=f"operating {operating_rpm:g} rpm", annotation_position="top")
    bha = getattr(md, "bha_modes", None)
    if bha is not None and len(bha.get("frequency", [])):
        # BHA modes (the BHA clamped at the top of its window): spin-independent lines; their
        # crossings with the order lines are the BHA's critical speeds
        f_bha = [float(f) for f in bha["frequency"]]
        shown = [f for f in f_bha if f <= 1.5 * max(fmax, f_bha[0])][:6]
        for i, f in enumerate(shown):
            fig.add_trace(go.Scatter(x=[0, top], y=[f, f], mode="lines", line=dict(color="#444", dash="dot", width=1.5),
                                     name="BHA modes (clamped BHA)", legendgroup="bha", showlegend=i == 0,
                                     hovertemplate=f"BHA mode {i + 1}: {f:.3f} Hz<extra></extra>"))
        fmax = max(fmax, 1.15 * shown[0]) if shown else fmax
    crit = [c for c in md.critical if c.get("rpm") is not None]
    if crit:
        fig.add_trace(go.Scatter(x=[c["rpm"] for c in crit], y=[c["frequency_hz"] for c in crit], mode="markers",
                                 marker=dict(symbol="x", size=11, color="red"), name="critical speeds",
                                 hovertemplate="critical %{x:.1f} rpm, %{y:.3f} Hz<extra></extra>"))
    fig.update_layout(template=TEMPLATE, title=f"{title}: Campbell diagram", height=560,
                      xaxis=dict(title="spin speed (rpm)", range=[0, top * 1.08]),
                      yaxis=dict(title="natural frequency (Hz)", range=[0, fmax]))
    return fig


# ---------------------------------------------------------------- transient
def _t(ds):
    t = ds["time"].values
    return t, _every(t.size)


def transient_surface_figure(ds, u: DisplayUnits, title: str = "") -> go.Figure:
    """Hook load, surface torque, WOB and TOB vs time."""
    t, s = _t(ds)
    panels = [(n, q) for n, q in (("hook_load", "force"), ("surface_torque", "torque"), ("wob", "force"),
                                  ("tob", "torque")) if n in ds]
    fig = make_subplots(rows=len(panels), cols=1, shared_xaxes=True, vertical_spacing=0.04,
                        subplot_titles=[_pretty(n) for n, _ in panels])
    for r, (n, q) in enumerate(panels, start=1):
        y = u(ds[n].values[::s], q)
        fig.add_trace(go.Scatter(x=t[::s], y=y, name=_pretty(n), showlegend=False,
                                 line=dict(width=1)), row=r, col=1)
        fig.update_yaxes(title_text=u.label(_pretty(n), q), row=r, col=1, exponentformat="none", tickformat="~g")
        # a series steady to round-off would get ticks of 15 digits: show it flat in a ±0.1 % band
        mid = float(np.nanmean(y)) if y.size else 0.0
        half = max(1e-3 * abs(mid), 1e-9)
        if y.size and float(np.nanmax(y) - np.nanmin(y)) < 1e-2 * half:
            fig.update_yaxes(range=[mid - half, mid + half], row=r, col=1)
    fig.update_xaxes(title_text="time (s)", row=len(panels), col=1)
    fig.update_layout(template=TEMPLATE, title=f"{title}: hook load, torque, WOB and TOB", height=200 * len(panels) + 120)
    return fig


def transient_spin_figure(ds, u: DisplayUnits, title: str = "") -> go.Figure:
    """Bit and top spin speed vs time (stick-slip), with the monitors' spin."""
    t, s = _t(ds)
    fig = go.Figure()
    for n in ("top_spin", "bit_spin"):
        if n in ds:
            fig.add_trace(go.Scatter(x=t[::s], y=u(ds[n].values[::s], "rotary_speed"), name=_pretty(n),
                                     line=dict(width=1.4)))
    labels = _labels(ds, u)
    if "spin" in ds:
        for j in range(ds.sizes.get("monitor", 0)):
            fig.add_trace(go.Scatter(x=t[::s], y=u(ds["spin"].values[::s, j], "rotary_speed"),
                                     name=f"spin at {labels[j]}", line=dict(width=0.8), visible="legendonly"))
    fig.update_layout(template=TEMPLATE, title=f"{title}: spin speed (stick-slip)", height=420,
                      xaxis_title="time (s)", yaxis_title="spin speed (rpm)")
    return fig


def _labels(ds, u: DisplayUnits | None = None) -> list[str]:
    """Monitor names with their MD (in the display unit)."""
    from ..transient.postprocess import monitor_labels
    try:
        labels = monitor_labels(ds)
    except ValueError:
        labels = []
    n = ds.sizes.get("monitor", 0)
    md = ds["monitor_md"].values if "monitor_md" in ds else np.full(n, np.nan)
    u = u or DisplayUnits("si")
    out = []
    for j in range(n):
        lab = labels[j] if j < len(labels) and labels[j] else f"monitor {j + 1}"
        where = f"MD {u(md[j], 'depth'):.0f} {u.unit('depth')}"
        out.append(where if lab.startswith("MD ") else f"{lab} ({where})")
    return out


def transient_orbits_figure(ds, u: DisplayUnits, clearance=None, title: str = "") -> go.Figure:
    """Whirl orbits at the monitors: right-side (w) horizontal, high-side (v) vertical, equal
    scales, with the wall's clearance circle."""
    n = ds.sizes.get("monitor", 0)
    labels = _labels(ds, u)
    ncol = min(n, 3) or 1
    nrow = int(np.ceil(n / ncol)) or 1
    fig = make_subplots(rows=nrow, cols=ncol, subplot_titles=labels, horizontal_spacing=0.07,
                        vertical_spacing=0.12)
    t, s = _t(ds)
    a = np.linspace(0, 2 * np.pi, 181)
    for j in range(n):
        r, c = j // ncol + 1, j % ncol + 1
        v = u(ds["v"].values[::s, j], "displacement")
        w = u(ds["w"].values[::s, j], "displacement")
        fig.add_trace(go.Scatter(x=w, y=v, mode="lines", line=dict(width=0.8, color="#1f77b4"), showlegend=False,
                                 name=labels[j]), row=r, col=c)
        # the last position as a marker: an orbit that stays on the wall is otherwise a dot
        fig.add_trace(go.Scatter(x=w[-1:], y=v[-1:], mode="markers", marker=dict(color="#d62728", size=7),
                                 name="position at the end", showlegend=j == 0), row=r, col=c)
        ext = max(np.nanmax(np.abs(v), initial=0), np.nanmax(np.abs(w), initial=0))
        if clearance is not None and np.isfinite(clearance[j]):
            cl = u(clearance[j], "displacement")
            fig.add_trace(go.Scatter(x=cl * np.cos(a), y=cl * np.sin(a), mode="lines", showlegend=j == 0,
                                     name="wall (radial clearance)", line=dict(color="black", dash="dash", width=1)),
                          row=r, col=c)
            ext = max(ext, cl)
        ext = 1.1 * max(ext, 1e-3 * u(1.0, "displacement"))
        k = (r - 1) * ncol + c
        fig.update_xaxes(range=[-ext, ext], title_text=u.label("w, right side", "displacement"), row=r, col=c,
                         constrain="domain")      # keep the circle round: shrink the panel, not the range
        fig.update_yaxes(range=[-ext, ext], title_text=u.label("v, high side", "displacement"), row=r, col=c,
                         scaleanchor=f"x{'' if k == 1 else k}", scaleratio=1)
    fig.update_layout(template=TEMPLATE, title=f"{title}: whirl orbits at the monitors", height=380 * nrow + 80)
    return fig


def transient_monitor_figure(ds, u: DisplayUnits, title: str = "") -> go.Figure:
    """Contact force and friction torque at the monitors vs time."""
    t, s = _t(ds)
    labels = _labels(ds, u)
    panels = [(n, q) for n, q in (("contact_force", "force"), ("friction_torque", "torque")) if n in ds]
    fig = make_subplots(rows=len(panels), cols=1, shared_xaxes=True, vertical_spacing=0.08,
                        subplot_titles=[f"{_pretty(n)} at the monitors" for n, _ in panels])
    for r, (n, q) in enumerate(panels, start=1):
        for j in range(ds.sizes.get("monitor", 0)):
            fig.add_trace(go.Scatter(x=t[::s], y=u(ds[n].values[::s, j], q), name=labels[j], legendgroup=labels[j],
                                     showlegend=r == 1, line=dict(width=0.9, color=_colour("", j))), row=r, col=1)
        fig.update_yaxes(title_text=u.label(_pretty(n), q), row=r, col=1)
    fig.update_xaxes(title_text="time (s)", row=len(panels), col=1)
    fig.update_layout(template=TEMPLATE, title=f"{title}: contact and friction torque at the monitors",
                      height=260 * len(panels) + 140)
    return fig


def transient_profile_figure(ds, u: DisplayUnits, title: str = "") -> go.Figure:
    """Mean and maximum wall contact force per length and friction torque along MD (depth down)."""
    md = ds["node_md"].values
    trib = node_tributary_length(md)
    fig = make_subplots(rows=1, cols=2, shared_yaxes=True, horizontal_spacing=0.05,
                        subplot_titles=("wall contact force per length", "wall friction torque per length"))
    per_len = {"contact_force": u.factor("force_per_length"),
               "friction_torque": u.factor("torque") / u.factor("depth")}    # N·m/m shown as torque/length
    for n, dash in (("mean", "solid"), ("max", "dot")):
        for c, var in enumerate(("contact_force", "friction_torque"), start=1):
            name = f"{var}_{n}"
            if name not in ds:
                continue
            vals = ds[name].values / np.maximum(trib, 1e-12) * per_len[var]
            fig.add_trace(go.Scatter(x=vals, y=u(md, "depth"), name=f"{_pretty(var)} ({n})",
                                     line=dict(dash=dash, width=1.2)), row=1, col=c)
    fig.update_xaxes(title_text=u.label("contact force", "force_per_length"), row=1, col=1)
    fig.update_xaxes(title_text=f"friction torque per length ({u.unit('torque')}/{u.unit('depth')})", row=1, col=2)
    _depth_axis(fig, u, row=1, col=1)
    fig.update_layout(template=TEMPLATE, title=f"{title}: contact and friction along the string (profile window "
                      "of the run)", height=560)
    return fig
