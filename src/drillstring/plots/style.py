"""Shared figure helpers (matplotlib, non-interactive backend) and the house conventions.

Every figure of the package follows the same rules, written once here:

* depth runs down: anything along the string is drawn with MD (or TVD) on a vertical axis that
  increases downwards (:func:`depth_axis`), as engineers read logs;
* geometry (plan view, vertical section, orbits) is drawn at equal scale with a sensible minimum
  extent, so a straight hole is a straight line on a readable axis, not noise on ±0.04 m
  (:func:`equal_extent`);
* tick labels are plain numbers: no offset or multiplier text (``+4.304e2``);
* legends have one entry per label (:func:`unique_legend`); load-case names are printed as
  words (:func:`pretty`);
* engineering units: mm for lateral motion, kN and kN·m for forces and torques, N/m for
  distributed contact force, rpm for speeds; in field units (``--units field``) ft, in, klbf,
  ft·lbf, lbf/ft, °/100 ft (:func:`show_units`).

Display units: figures draw their numbers in the SI display units above; :func:`show_units`
then gives an axis ticks at round values of the field unit (a locator and formatter that scale
by the exact factor of :mod:`drillstring.display_units`) and swaps the unit in its label, so
geometry stays at equal scale and every figure follows ``--units`` with one call per axis.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# no offset text ("+4.304e2") and no "1e5" multipliers above the axes: plain numbers
matplotlib.rcParams["axes.formatter.useoffset"] = False
matplotlib.rcParams["axes.formatter.limits"] = (-5, 7)

__all__ = ["plt", "save", "depth_axis", "equal_extent", "unique_legend", "pretty", "plain_ticks",
           "RPM", "no_data", "flat_span", "show_units", "field_text", "scale_axis"]

RPM = 30.0 / np.pi   # rad/s -> rev/min

_PRETTY = {"pick_up": "pick-up", "slack_off": "slack-off", "rotating_off_bottom": "rotating off bottom",
           "rotary_drilling": "rotary drilling", "sliding": "sliding", "back_reaming": "back-reaming"}


def pretty(name: str) -> str:
    """A load-case (or other snake_case) name as words: ``rotating_off_bottom`` -> ``rotating off bottom``."""
    return _PRETTY.get(name, str(name).replace("_", " "))


def save(fig, path: Path, dpi: int = 130) -> Path:
    """Save ``fig`` as PNG at ``path`` (folders created) and close it (pyplot figures)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return path


def plain_ticks(ax) -> None:
    """Plain tick labels on every axis of ``ax`` (no offset, no scientific multiplier)."""
    for axis in (ax.xaxis, ax.yaxis):
        fmt = axis.get_major_formatter()
        if isinstance(fmt, matplotlib.ticker.ScalarFormatter):
            fmt.set_useOffset(False)
            fmt.set_scientific(False)


def depth_axis(ax, label: str = "MD (m)", lo: float | None = None, hi: float | None = None) -> None:
    """Make the y axis of ``ax`` a depth axis: increasing downwards, labelled, optionally limited."""
    if lo is not None and hi is not None:
        ax.set_ylim(hi, lo)
    elif not ax.yaxis_inverted():
        ax.invert_yaxis()
    ax.set_ylabel(label)
    plain_ticks(ax)


def equal_extent(ax, x, y, min_half: float = 1.0, pad: float = 0.08) -> None:
    """Equal scale on x and y, limits covering the data with at least ``min_half`` each side.

    The larger of the two data spans sets both extents, so a line along one axis is shown
    straight in a square window of that size, centred on the data.
    """
    x = np.asarray(x, float)[np.isfinite(x)]
    y = np.asarray(y, float)[np.isfinite(y)]
    if x.size == 0 or y.size == 0:
        x = y = np.zeros(1)
    cx, cy = 0.5 * (x.min() + x.max()), 0.5 * (y.min() + y.max())
    half = max(0.5 * (x.max() - x.min()), 0.5 * (y.max() - y.min()), min_half) * (1 + pad)
    ax.set_xlim(cx - half, cx + half)
    if ax.yaxis_inverted():
        ax.set_ylim(cy + half, cy - half)
    else:
        ax.set_ylim(cy - half, cy + half)
    ax.set_aspect("equal", adjustable="box")
    plain_ticks(ax)


def unique_legend(ax, **kw):
    """A legend with one entry per label (the first artist of each), or none if nothing is labelled."""
    handles, labels = ax.get_legend_handles_labels()
    seen: dict[str, object] = {}
    for h, lab in zip(handles, labels):
        if lab and not lab.startswith("_") and lab not in seen:
            seen[lab] = h
    if not seen:
        return None
    return ax.legend(list(seen.values()), list(seen.keys()), **kw)


def no_data(ax, text: str) -> None:
    """Say in the panel why it holds no curve (instead of leaving it blank)."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=9,
            color="0.3", wrap=True, bbox={"boxstyle": "round", "fc": "0.95", "ec": "0.7"})


def flat_span(ax, frac: float = 2e-3, floor: float = 1e-2) -> None:
    """Give a nearly constant time series a readable y range.

    Without an offset text, a series that varies by 1e-10 of its value would get ticks like
    ``430.4746742402``; when the lines of ``ax`` span less than ``frac`` of their magnitude
    (or ``floor`` in the axis unit), the range is widened to that, centred on the data.
    """
    ys = [np.asarray(l.get_ydata(), float) for l in ax.lines if len(l.get_ydata())]
    ys = [y[np.isfinite(y)] for y in ys]
    ys = [y for y in ys if y.size]
    if not ys:
        return
    y = np.concatenate(ys)
    lo, hi = float(y.min()), float(y.max())
    need = max(frac * max(abs(lo), abs(hi)), floor)
    if hi - lo < need:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - need / 2, mid + need / 2)


class _ScaledLocator(matplotlib.ticker.Locator):
    """Ticks at round numbers of a display unit: ``ratio`` × the drawn value."""

    def __init__(self, ratio: float):
        self.ratio = float(ratio)
        self._inner = matplotlib.ticker.MaxNLocator(nbins="auto", steps=[1, 2, 2.5, 5, 10])

    def set_axis(self, axis):
        super().set_axis(axis)
        self._inner.set_axis(axis)

    def __call__(self):
        vmin, vmax = self.axis.get_view_interval()
        return self.tick_values(vmin, vmax)

    def tick_values(self, vmin, vmax):
        return np.asarray(self._inner.tick_values(vmin * self.ratio, vmax * self.ratio)) / self.ratio


class _ScaledFormatter(matplotlib.ticker.ScalarFormatter):
    """Tick labels of the drawn value × ``ratio`` (plain numbers, no offset)."""

    def __init__(self, ratio: float):
        super().__init__(useOffset=False)
        self.set_scientific(False)
        self.ratio = float(ratio)

    def set_locs(self, locs):
        super().set_locs(np.asarray(locs) * self.ratio)

    def __call__(self, x, pos=None):
        return super().__call__(x * self.ratio, pos)


#: units in which the figures draw each display quantity (the SI display units)
DRAWN = {"depth": "m", "length": "m", "diameter": "mm", "displacement": "mm", "force": "kN",
         "torque": "kN*m", "force_per_length": "N/m", "torque_per_length": "N*m/m", "density": "kg/m**3", "linear_mass": "kg/m",
         "dls": "deg/(30 m)", "stress": "MPa", "velocity": "m/s", "rop": "m/hour"}


def _ratio(units, quantity: str, drawn: str | None) -> float:
    """Display value per drawn value (1 for SI figures and same-unit quantities)."""
    if units is None or getattr(units, "system", "si") == "si" and drawn is None:
        return 1.0
    from ..display_units import QUANTITIES, _factor
    si_unit = QUANTITIES[quantity][0]
    return units.factor(quantity) / _factor(si_unit, drawn or DRAWN.get(quantity, si_unit))


def scale_axis(axis, ratio: float) -> None:
    """Ticks of ``axis`` at round values of ``ratio`` × the drawn value, labelled in them."""
    if abs(ratio - 1.0) > 1e-12:
        axis.set_major_locator(_ScaledLocator(ratio))
        axis.set_major_formatter(_ScaledFormatter(ratio))


def show_units(ax, which: str, units, quantity: str, drawn: str | None = None) -> None:
    """Put the ``which`` axis (``"x"``, ``"y"``, ``"z"``) of ``ax`` in the display unit of
    ``quantity`` (``units``: a :class:`~drillstring.display_units.DisplayUnits` or None = SI).

    The data stay as drawn (in ``drawn``, default the SI display unit :data:`DRAWN`); ticks are
    placed at round values of the display unit and labelled in it, and the unit in parentheses at
    the end of the axis label is replaced. Nothing changes for SI figures drawn in SI units.
    """
    if units is None or units.system == "si":
        return
    scale_axis(getattr(ax, f"{which}axis"), _ratio(units, quantity, drawn))
    label = getattr(ax, f"get_{which}label")()
    if label:
        getattr(ax, f"set_{which}label")(field_text(label, units, quantity))


def field_text(text: str, units, quantity: str) -> str:
    """``text`` with the unit of its last ``(unit)`` or ``(unit, note)`` replaced by the display
    unit of ``quantity`` (``'axial force (kN, tension +)'`` → ``'axial force (klbf, tension +)'``);
    appended when there is none."""
    import re
    if units is None or units.system == "si":
        return text
    unit = units.unit(quantity)
    new, n = re.subn(r"\(([^(),]*)(,[^()]*)?\)\s*$", lambda m: f"({unit}{m.group(2) or ''})", text)
    return new if n else f"{text} ({unit})"
