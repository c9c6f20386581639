"""The self-contained HTML report of a case: every quick analysis and, where given, a transient run.

    from drillstring.case import load_case
    from drillstring.report import html_report
    path = html_report(load_case("examples/jinqian_511_7_h1/case.toml"), "out/jinqian/report.html",
                       transient="out/jinqian/transient.nc", units="field")

Sections: case summary (well, hole, string, operation), every warning (those the analyses logged
while the report was made, and those drawn from the results: lock-up, buckling, modes past
buckling, critical speeds near the operating speed, stick-slip), the well in 3-D, soft-string
torque and drag with buckling limits, the broomstick chart, the FE static contact, the Campbell
diagram with its orders and the operating speed, and the transient run (hook load, torque, WOB,
TOB, spin / stick-slip, whirl orbits, contact and friction torque at the monitors, profiles along
MD). Results not given are computed (``tnd``, ``broomstick``, ``static``, ``modal``); a section
is left out only when its analysis does not apply (no broomstick for a BHA-only string).
"""
from __future__ import annotations

import contextlib
import datetime as _dt
import json
import logging
import warnings as _warnings
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from .. import __version__
from ..display_units import display_units
from ..errors import CaseError, DrillstringError
from ..operations import case_rpm
from . import figures as F
from . import tables as T
from .html import Section, render_page

__all__ = ["html_report", "capture_warnings", "open_results", "STEPS"]

log = logging.getLogger(__name__)

STEPS = ("torque and drag", "broomstick", "FE statics", "modes", "transient", "page")


class _Collector(logging.Handler):
    def __init__(self):
        super().__init__(level=logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record):
        msg = f"{record.name.removeprefix('drillstring.')}: {record.getMessage()}"
        if msg not in self.messages:
            self.messages.append(msg)


@contextlib.contextmanager
def capture_warnings():
    """Collect every warning the package logs (``drillstring.*`` loggers) and every Python
    warning raised inside the block; yields the list, filled as they come."""
    handler = _Collector()
    logger = logging.getLogger("drillstring")
    logger.addHandler(handler)
    with _warnings.catch_warnings(record=True) as caught:
        _warnings.simplefilter("always")
        try:
            yield handler.messages
        finally:
            logger.removeHandler(handler)
            for w in caught:
                msg = f"{w.category.__name__}: {w.message}"
                if msg not in handler.messages:
                    handler.messages.append(msg)


def open_results(transient):
    """A transient results file (path) as a loaded Dataset; a Dataset or None passes through."""
    import xarray as xr
    if transient is None or isinstance(transient, xr.Dataset):
        return transient
    path = Path(transient)
    if not path.is_file():
        raise CaseError("--results", str(path), "no such results file")
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return ds.load()
    except (OSError, ValueError) as exc:
        raise CaseError("--results", str(path), f"not a readable netCDF results file ({exc})") from None


def _clearance_at_monitors(case, ds):
    """Radial clearance (m) at the monitor nodes, from the case's wall; None when not known."""
    if "monitor_node" not in ds:
        return None
    try:
        from ..fem.build import wall_contact_of
        from ..transient.build import mesh_of
        return wall_contact_of(mesh_of(case), delta_s=None).clearance[ds["monitor_node"].values]
    except (DrillstringError, OSError, IndexError, AttributeError, TypeError) as exc:
        log.info("report: no clearance circle on the orbits (%s)", exc)
        return None


def html_report(case, path, *, units: Optional[str] = None, tnd=None, broomstick=None, static=None, modal=None,
                transient=None, t_from: Optional[float] = None, warnings: Optional[list[str]] = None,
                progress: Optional[Callable[[str], None]] = None, measured: Optional[dict] = None) -> Path:
    """Write the HTML report of ``case`` to ``path`` and return the path.

    ``units``: ``"si"``, ``"field"`` or None (the case's ``display_units``). ``tnd``,
    ``broomstick``, ``static``, ``modal``: results already computed (computed here when None).
    ``transient``: a results file of ``drillstring run`` (path or opened Dataset), or None.
    ``t_from``: start of the transient statistics (s; default: a fifth of the run, the start-up
    transient). ``warnings``: messages gathered before (e.g. by :func:`capture_warnings` around
    the analyses) — shown with those logged while the report is made. ``progress(step)`` is
    called before each step of :data:`STEPS`. ``measured``: a rig log's samples by load case
    (:func:`drillstring.field.figures.measured_points`), drawn on the broomstick chart.
    """
    u = display_units(units, case)
    step = progress or (lambda s: None)
    title = case.name
    given = list(warnings or [])
    with capture_warnings() as logged:
        if tnd is None:
            step("torque and drag")
            from ..tnd import evaluate_case
            tnd = evaluate_case(case)
        if broomstick is None and case.string.reaches_surface:
            step("broomstick")
            from ..tnd import broomstick_case
            broomstick = broomstick_case(case)
        if static is None:
            step("FE statics")
            from ..fem.analysis import static_analysis
            static = static_analysis(case)
        if modal is None:
            step("modes")
            from ..fem.analysis import modal_analysis
            modal = modal_analysis(case)
        ds = None
        if transient is not None:
            step("transient")
            ds = open_results(transient)
        step("page")
        t_end = float(ds["time"].values[-1]) if ds is not None and ds.sizes.get("time", 0) else 0.0
        t0 = (0.2 * t_end if t_from is None else float(t_from)) if ds is not None else 0.0
        sections = _sections(case, u, tnd, broomstick, static, modal, ds, t0, title, measured=measured)
    all_warnings = []
    derived = T.derived_warnings(case, u, tnd, modal, ds, t0)
    if any("ω² < 0" in w for w in given + logged):    # the modal analysis said it already
        derived = [w for w in derived if "ω² < 0" not in w]
    for w in given + logged + derived:
        if w not in all_warnings:
            all_warnings.append(w)
    sections[1].warnings(all_warnings)
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    subtitle = f"{case.source or ''} · drillstring {__version__} · {stamp} · units: {u.system}"
    return render_page(f"{title} — drill-string report", subtitle, sections, Path(path))


def _sections(case, u, tnd, broom, static, modal, ds, t_from, title, measured=None) -> list[Section]:
    traj, dstr = case.trajectory(), case.drillstring()
    summary = Section("summary", "Case")
    if case.description:
        summary.pre(case.description.strip())
    summary.table("well and operation", T.case_rows(case, u))
    summary.table("hole sections", T.hole_rows(case, u))
    summary.table("string (bit first)", T.string_rows(case, u))
    warn = Section("warnings", "Warnings")
    sections = [summary, warn]

    well = Section("well", "Well")
    bha_top = _bha_top(dstr)
    well.figure(F.trajectory_figure(traj, u, string_md=np.linspace(bha_top, dstr.bit_md, 50), title=title))
    well.figure(F.survey_figure(traj, u, title=title))
    sections.append(well)

    t = Section("tnd", "Torque and drag")
    t.p("Soft-string model (Johancsik) for the standard load cases; buckling limits are compressive "
        "forces (drawn negative). Depth down.")
    t.table("load cases", T.tnd_rows(tnd, u))
    t.figure(F.tnd_figure(tnd, u, title=title))
    if broom is not None:
        t.figure(F.broomstick_figure(broom, u, title=title, measured=measured))
        if measured:
            t.p("Dots: the rig log's samples of each load case that a load case describes (slips, connections "
                "and accelerations dropped); `drillstring calibrate` fits friction factors to them.")
    else:
        t.p("No broomstick chart: the string does not reach surface (BHA-only case).")
    sections.append(t)

    s = Section("static", "FE static contact")
    s.p("Stiff-string finite-element equilibrium with wall contact and friction. Contact force per length "
        "(node force over the string length it stands for), so it does not depend on the element length.")
    s.table("load cases (FE beside the soft string)", T.static_rows(static, u, tnd))
    if not np.any(static.node["contact_force"] > 0):
        s.p("No wall contact in any load case: the string stays off the wall (in a straight vertical hole "
            "with no lateral load the static state is centred), so the contact force is zero everywhere.")
    s.figure(F.static_figure(static, u, bha_md=bha_top, title=title))
    sections.append(s)

    m = Section("modal", "Modes and Campbell diagram")
    rpm_op = case_rpm(case) * 60 / (2 * np.pi)
    unstable = int(modal.attrs.get("unstable_modes", 0) or 0)
    if not getattr(modal, "physical", True):
        unstable = max(unstable, 1)
    if unstable:
        m.p(f"{unstable} mode(s) have ω² < 0: the static state they are taken about is past buckling, so these "
            "modes and any critical speed from them are not physical.")
    m.table("modes of the whole string" + (" — NOT PHYSICAL (state past buckling)" if unstable else ""),
            T.modal_rows(modal))
    bha_rows = T.bha_rows(modal)
    if bha_rows and not unstable:
        top = modal.attrs.get("bha_top_md")
        m.table("BHA modes (the BHA clamped at " + (u.format(float(top), "depth") if top is not None else "its top")
                + ") and their critical speeds", bha_rows)
    crit = T.critical_rows(modal)
    if crit and not unstable:
        m.table("critical speeds (order × spin = natural frequency)", crit)
    elif not crit:
        m.p(f"No critical speed between {modal.rpm[0]:g} and {modal.rpm[-1]:g} rpm.")
    m.figure(F.campbell_figure(modal, u, rpm_op if rpm_op > 0 else 60.0,
                               title=title + (" — NOT PHYSICAL (state past buckling)" if unstable else "")))
    sections.append(m)

    if ds is not None:
        tr = Section("transient", "Transient run")
        tr.table("summary", T.transient_rows(ds, u, t_from))
        if "hook_load" in ds:
            tr.figure(F.transient_surface_figure(ds, u, title=title))
        if "bit_spin" in ds or "top_spin" in ds:
            tr.figure(F.transient_spin_figure(ds, u, title=title))
        if "v" in ds and "w" in ds and ds.sizes.get("monitor", 0):
            tr.figure(F.transient_orbits_figure(ds, u, _clearance_at_monitors(case, ds), title=title))
        if ("contact_force" in ds or "friction_torque" in ds) and ds.sizes.get("monitor", 0):
            tr.figure(F.transient_monitor_figure(ds, u, title=title))
        if "node_md" in ds and any(f"{v}_mean" in ds for v in ("contact_force", "friction_torque")):
            tr.figure(F.transient_profile_figure(ds, u, title=title))
        try:
            sim = json.loads(ds.attrs.get("simulation_json", "{}"))
        except ValueError:
            sim = {}
        if sim:
            tr.table("simulation settings", [{"setting": k, "value": json.dumps(v) if isinstance(v, (dict, list)) else v}
                                             for k, v in sim.items() if v is not None and not isinstance(v, dict)])
        sections.append(tr)
    return sections


def _bha_top(dstr) -> float:
    """MD of the top of the BHA: the top of the deepest drill-pipe component's lower end."""
    pipes = [c for c in dstr.components if c.kind == "drill_pipe"]
    return float(max(c.md_bottom for c in pipes)) if pipes else float(dstr.top_md)
