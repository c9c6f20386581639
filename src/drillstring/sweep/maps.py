"""Operating-window maps of a sweep: a heatmap per metric over two swept fields, and the safe window.

A limit is ``METRIC<=VALUE`` (or ``METRIC=VALUE``, the same) or ``METRIC>=VALUE``; VALUE is in
the metric's own unit (the suffix of its name: N, Pa, g, 1 …), or a quantity with a unit for
force, torque, stress and length metrics (``impact_force_max_N<=20kN``). A case is inside the
safe window when it finished and meets every limit; the window figure marks each case green
(inside) or red with the letters of the limits it breaks.

Default limits (engineering choices, overridden by the case's ``[sweep] limits`` table and by
the command line): transient runs ``stick_slip_severity<=0.5`` (downhole spin within ±50 % of
its mean) and ``lateral_acc_mean_g<=3`` (sustained lateral vibration under 3 g, a common
"high" level of downhole vibration severity); any ``instability_coefficient*`` metric ``<1``
(seed 002: n = F/F_N ≥ 1 damages the wall). Impact-force limits depend on the tool and the
formation and have no default.
"""
from __future__ import annotations

import json
import logging
import math
import re
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import CaseError

log = logging.getLogger(__name__)

__all__ = ["Limit", "parse_limit", "default_limits", "safe_window", "plot_maps"]

_LIMIT = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_.]*)\s*(<=|>=|<|>|=)\s*(.+?)\s*$")
_KIND_OF_UNIT = {"N": "force", "N_m": "torque", "Pa": "pressure", "m": "length"}


@dataclass(frozen=True)
class Limit:
    """``metric`` must be ≤ ``value`` (``upper``) or ≥ ``value`` (not ``upper``)."""

    metric: str
    value: float
    upper: bool = True
    text: str = ""

    def ok(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, float)
        return np.where(np.isfinite(x), x <= self.value if self.upper else x >= self.value, False)

    @property
    def label(self) -> str:
        return self.text or f"{self.metric} {'≤' if self.upper else '≥'} {self.value:g}"


def _metric_unit(metric: str) -> str:
    for suffix in ("N_m", "N", "Pa", "m"):
        if metric.endswith("_" + suffix):
            return suffix
    return ""


def parse_limit(text: str, metrics=None) -> Limit:
    """A :class:`Limit` from ``METRIC<=VALUE`` / ``METRIC>=VALUE`` (``metrics``: names allowed)."""
    m = _LIMIT.match(str(text))
    if not m:
        raise CaseError("--limit", text, "METRIC<=VALUE or METRIC>=VALUE, e.g. stick_slip_severity<=0.5")
    name, op, value = m.groups()
    if metrics is not None and name not in metrics:
        raise CaseError("--limit", text, f"no metric {name!r} in this sweep (it has: {', '.join(sorted(metrics))})")
    try:
        v = float(value)
    except ValueError:
        kind = _KIND_OF_UNIT.get(_metric_unit(name))
        if kind is None:
            raise CaseError("--limit", text, f"{name} is compared as a plain number in its own unit") from None
        from ..units import parse_quantity
        v = parse_quantity(value, kind, field="--limit")
    return Limit(name, v, upper=op in ("<=", "<", "="), text=f"{name} {'≤' if op in ('<=', '<', '=') else '≥'} {value}")


def default_limits(metrics) -> list[Limit]:
    out = []
    if "stick_slip_severity" in metrics:
        out.append(Limit("stick_slip_severity", 0.5, True, "stick-slip severity ≤ 0.5"))
    if "lateral_acc_mean_g" in metrics:
        out.append(Limit("lateral_acc_mean_g", 3.0, True, "mean lateral acceleration ≤ 3 g"))
    for k in metrics:
        if k.startswith("instability_coefficient"):
            out.append(Limit(k, 1.0, True, "instability coefficient n < 1"))
    return out


def case_limits(ds) -> list[Limit]:
    """Limits from the base case's ``[sweep] limits`` table (``{metric = "<= value"}``)."""
    case = json.loads(ds.attrs.get("base_case_json", "{}") or "{}")
    table = ((case.get("sweep") or {}).get("limits") or {})
    return [parse_limit(f"{k}{v if str(v).lstrip()[:1] in '<>=' else '<=' + str(v)}", ds.data_vars)
            for k, v in table.items()]


def safe_window(ds, limits: list[Limit]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(inside, per-limit ok) over the sweep's grid; failed or missing cases are outside."""
    ok_all = (ds["status"].values == "ok")
    per = {}
    for lim in limits:
        per[lim.label] = lim.ok(ds[lim.metric].values)
        ok_all = ok_all & per[lim.label]
    return ok_all, per


def _edges(c: np.ndarray) -> np.ndarray:
    """Cell edges around the grid values (midpoints; half a step beyond the ends)."""
    c = np.asarray(c, float)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5]) if c[0] == 0 else np.array([c[0] * 0.9, c[0] * 1.1])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def _fmt(v: float) -> str:
    if not math.isfinite(v):
        return "–"
    a = abs(v)
    if a >= 1e5 or (0 < a < 1e-2):
        return f"{v:.2e}"
    return f"{v:.3g}"


#: metric units (UDUNITS) → display quantity (drillstring.display_units) of the colour bar
_QUANTITY = {"N": "force", "N m": "torque", "Pa": "stress", "m": "depth"}


def _scale_of(unit: str, units=None) -> tuple[float, str]:
    """(factor from the metric's SI value to the shown one, shown unit): kN, kN·m, MPa, m in SI,
    klbf, ft·lbf, ksi, ft in field units (``units``: a DisplayUnits or None = SI)."""
    q = _QUANTITY.get(unit)
    if q is None:
        return 1.0, unit
    from ..display_units import DisplayUnits
    u = units or DisplayUnits("si")
    return u.factor(q), u.unit(q)


def _scaled(metric: str, unit: str, values: np.ndarray, units=None) -> tuple[np.ndarray, str]:
    """Values in a readable unit for the colour bar (kN, kN·m, MPa; field: klbf, ft·lbf, ksi)."""
    f, shown = _scale_of(unit, units)
    return values * f, shown


def _axes_2d(ds):
    from .dataset import display_values
    dims = list(ds["status"].dims)
    if ds.attrs.get("zip"):
        raise CaseError("SWEEP_DIR", ds.attrs.get("sweep_dir"), "a zipped sweep has one case dimension: "
                        "maps need a full grid over two fields")
    if len(dims) > 2:
        raise CaseError("SWEEP_DIR", ds.attrs.get("sweep_dir"), f"the sweep varies {len(dims)} fields ({', '.join(dims)}); "
                        "a map shows two: give --at FIELD=VALUE for the others")
    x = dims[-1]
    y = dims[0] if len(dims) == 2 else None
    xv = display_values(ds, x)
    yv = display_values(ds, y) if y else np.array([0.0])
    lab = lambda f: f"{f} ({ds[f].attrs.get('display_unit')})" if ds[f].attrs.get("display_unit") else f  # noqa: E731
    return x, y, xv, yv, lab(x), (lab(y) if y else "")


def _grid_values(ds, name, y):
    v = np.asarray(ds[name].values)
    v = v if v.dtype.kind in "US" else v.astype(float)
    return v if y else v[None, :]


def _wrapped(fig, fontsize: float, *lines: str) -> str:
    """Title lines wrapped to the figure's width (a narrow grid of two columns would clip them)."""
    chars = max(20, int(fig.get_figwidth() * 72 / (0.6 * fontsize)))   # ~0.6 em per character
    return "\n".join(textwrap.fill(line, chars) for line in lines)


def _label_grid(ax, xv, yv, xl, yl, y) -> None:
    """Ticks at the swept values and the axis labels; no y axis for a one-parameter sweep."""
    ax.set_xticks(xv)
    ax.set_xlabel(xl)
    if y:
        ax.set_yticks(yv)
        ax.set_ylabel(yl)
    else:
        ax.set_yticks([])


def plot_maps(ds, outdir, limits: list[Limit], metrics=None, units=None) -> list[Path]:
    """One heatmap per metric (``map_<metric>.png``) and ``safe_window.png``; returns the paths.

    ``units`` (a :class:`~drillstring.display_units.DisplayUnits`, None = SI): the colour bars of
    force, torque, stress and length metrics in field units; the swept fields keep the units
    they were given in."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    x, y, xv, yv, xl, yl = _axes_2d(ds)
    xe, ye = _edges(xv), _edges(yv)
    title0 = f"{ds.attrs.get('case_name', '')}: {ds.attrs.get('analysis', '')} sweep"
    if metrics is None:
        metrics = [k for k in ds.data_vars if k not in ("status", "error", "case_hash", "result_file", "attempts",
                                                         "wall_time_s") and np.isfinite(ds[k].values).any()
                   and np.nanmax(ds[k].values) != np.nanmin(ds[k].values)]
    paths = []
    status = _grid_values(ds, "status", y)
    for m in metrics:
        unit = ds[m].attrs.get("units", "")
        vals, shown = _scaled(m, unit, _grid_values(ds, m, y), units)
        fig, ax = plt.subplots(figsize=(1.2 + 1.1 * len(xv), 1.2 + 0.75 * max(len(yv), 2)), constrained_layout=True)
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(vals), cmap="viridis", shading="flat")
        cb = fig.colorbar(mesh, ax=ax)
        base = m[: -len(_metric_unit(m)) - 1] if _metric_unit(m) else m   # the name without its SI suffix
        cb.set_label(f"{base} ({shown})" if shown and shown != "1" else m)
        lo, hi = np.nanmin(vals), np.nanmax(vals)
        for i, yy in enumerate(yv):
            for j, xx in enumerate(xv):
                v = vals[i, j]
                if status[i, j] != "ok":
                    txt, col = status[i, j], "red"
                else:
                    txt = _fmt(v)
                    col = "white" if (hi > lo and (v - lo) / (hi - lo) < 0.6) else "black"
                ax.text(xx, yy, txt, ha="center", va="center", fontsize=8, color=col)
        for lim in limits:   # the limit's contour where it crosses the map
            if lim.metric == m:
                f = _scale_of(unit, units)[0]
                if y and len(xv) > 1 and len(yv) > 1 and lo < lim.value * f < hi:
                    ax.contour(xv, yv, vals, levels=[lim.value * f], colors="red", linewidths=1.5)
        _label_grid(ax, xv, yv, xl, yl, y)
        ax.set_title(_wrapped(fig, 9, title0, ds[m].attrs.get("long_name", m)), fontsize=9)
        p = outdir / f"map_{m}.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)

    inside, per = safe_window(ds, limits)
    inside = inside if y else inside[None, :]
    fig, ax = plt.subplots(figsize=(1.6 + 1.1 * len(xv), 1.8 + 0.75 * max(len(yv), 2)), constrained_layout=True)
    ax.pcolormesh(xe, ye, inside.astype(float), cmap=ListedColormap(["#e8a0a0", "#9fd89f"]), vmin=0, vmax=1,
                  shading="flat", edgecolors="white", linewidth=1.0)
    letters = {lab: chr(ord("A") + k) for k, lab in enumerate(per)}
    for i, yy in enumerate(yv):
        for j, xx in enumerate(xv):
            if status[i, j] != "ok":
                txt = status[i, j]
            elif inside[i, j]:
                txt = "safe"
            else:
                txt = "".join(letters[lab] for lab, ok in per.items() if not (ok if y else ok[None, :])[i, j])
            ax.text(xx, yy, txt, ha="center", va="center", fontsize=9)
    _label_grid(ax, xv, yv, xl, yl, y)
    legend = "; ".join(f"{letters[lab]}: breaks {lab}" for lab in per) or "no limits: every finished case is safe"
    ax.set_title(_wrapped(fig, 8, f"{title0}: safe window (green)", legend), fontsize=8)
    p = outdir / "safe_window.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    paths.append(p)
    return paths
