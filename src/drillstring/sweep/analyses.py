"""The analyses a sweep can run on each case: a registry of name → :class:`Analysis`.

An analysis runs one case, writes the case's full result file and returns its metrics (the
record of :mod:`drillstring.sweep.summaries`). Built in: ``tnd`` (soft-string torque and drag,
result: the T&D Dataset in netCDF), ``static`` (FE statics, netCDF), ``modal`` (modes and critical
speeds, netCDF), ``run`` (transient of an FE case, the netCDF of ``drillstring run``).

``stability`` and ``steer`` come from post-processing packages (:mod:`drillstring.post.stability`,
:mod:`drillstring.post.steering`). They are registered by name and resolved when used: the
module must provide ``sweep_analysis() -> Analysis``; when it does not exist (or lacks that
hook) :func:`get_analysis` raises :class:`AnalysisUnavailable` naming what is missing. Other
packages add their own with :func:`register_analysis`.
"""
from __future__ import annotations

import importlib
import importlib.util
import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..errors import CaseError
from . import summaries

log = logging.getLogger(__name__)

__all__ = ["Analysis", "AnalysisUnavailable", "register_analysis", "get_analysis", "analysis_names",
           "PLUGINS"]

RPM = 2 * 3.141592653589793 / 60


class AnalysisUnavailable(CaseError):
    """An analysis named for a sweep whose implementing module is not installed (or incomplete)."""


@dataclass(frozen=True)
class Analysis:
    """One per-case analysis.

    ``run(case, path, options) -> metrics``: run ``case``, write its full result to ``path``
    (whose suffix is ``suffix``) and return ``{metric: float}`` with exactly the keys of
    ``metrics`` (name → (unit, meaning)). ``options``: keyword options of this analysis
    (e.g. ``duration`` for ``run``), plain JSON values, part of each record's key.
    """

    name: str
    run: Callable[..., dict]
    metrics: dict[str, tuple[str, str]]
    suffix: str = ".nc"
    options: tuple[str, ...] = field(default_factory=tuple)
    description: str = ""


_REGISTRY: dict[str, Analysis] = {}

#: Analyses provided by other packages, resolved on first use: name → module.
PLUGINS = {"stability": "drillstring.post.stability", "steer": "drillstring.post.steering"}


def register_analysis(analysis: Analysis) -> None:
    """Add (or replace) an analysis by its name."""
    _REGISTRY[analysis.name] = analysis


def analysis_names() -> tuple[str, ...]:
    return tuple(_REGISTRY) + tuple(k for k in PLUGINS if k not in _REGISTRY)


def get_analysis(name: str) -> Analysis:
    """The analysis called ``name`` (raises :class:`AnalysisUnavailable` / :class:`CaseError`)."""
    if name in _REGISTRY:
        return _REGISTRY[name]
    if name in PLUGINS:
        module = PLUGINS[name]
        try:
            found = importlib.util.find_spec(module) is not None
        except ModuleNotFoundError:   # a parent package is missing
            found = False
        if not found:
            raise AnalysisUnavailable("--analysis", name, f"needs the module {module}, which is not installed "
                                      "in this version of drillstring")
        mod = importlib.import_module(module)
        adapter = _ADAPTERS.get(name)
        analysis = adapter(mod) if adapter is not None else None
        hook = getattr(mod, "sweep_analysis", None)
        if analysis is None and hook is not None:
            analysis = hook()
        if analysis is None:
            raise AnalysisUnavailable("--analysis", name, f"{module} has neither the functions this sweep "
                                      "adapter uses nor a sweep_analysis() hook returning a drillstring.sweep.Analysis")
        register_analysis(analysis)
        return analysis
    raise CaseError("--analysis", name, f"one of {', '.join(analysis_names())}")


def check_options(analysis: Analysis, options: dict) -> dict:
    unknown = sorted(set(options) - set(analysis.options))
    if unknown:
        raise CaseError("sweep option", unknown[0],
                        f"not an option of the {analysis.name} analysis (its options: {', '.join(analysis.options) or 'none'})")
    return dict(options)


# ------------------------------------------------------------------------ built-in analyses
def _tnd(case, path: Path, options: dict) -> dict:
    from ..tnd import evaluate_case
    res = evaluate_case(case, spacing=float(options.get("spacing", 1.0)))
    res.to_dataset().to_netcdf(path, engine="h5netcdf")   # the tnd CLI's CSV content, 50x faster to write
    return summaries.tnd_metrics(res)


def _static(case, path: Path, options: dict) -> dict:
    from ..fem.analysis import static_analysis
    res = static_analysis(case)
    res.save(path)
    return summaries.static_metrics(res)


def _modal(case, path: Path, options: dict) -> dict:
    from ..fem.analysis import modal_analysis
    res = modal_analysis(case, n_modes=int(options.get("modes", 10)))
    res.save(path)
    from ..operations import case_rpm
    rpm = case_rpm(case) / RPM
    return summaries.modal_metrics(res, rpm)


def _run(case, path: Path, options: dict) -> dict:
    if case.model != "fem":
        raise CaseError("model", case.model, "a sweep's 'run' analysis runs the FE transient (model = 'fem')")
    import xarray as xr

    from ..transient import prepare, run_transient
    duration = options.get("duration")
    duration = None if duration is None else float(duration)
    if getattr(case, "riser", None) is not None:   # the string inside the moving riser (as drillstring run does)
        from ..riser.coupled import prepare_coupled
        prep, observers = prepare_coupled(case, duration=duration)
    else:
        prep, observers = prepare(case, duration=duration), []
    out = run_transient(case, path, prepared=prep, observers=observers)
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        t_end = float(ds["time"].values[-1]) if ds.sizes.get("time", 0) else 0.0
        discard = float(options.get("discard", 0.2))
        return summaries.run_metrics(ds.load(), t_from=discard * t_end, bha_top_md=_bha_top(case))


def _bha_top(case) -> float:
    """MD of the BHA's top: the bottom of the deepest drill pipe or heavy-weight pipe (else the string's top)."""
    ds = case.drillstring()
    for c in ds.components:   # bit first
        if c.kind in ("drill_pipe", "heavy_weight"):
            return c.md_bottom
    return ds.top_md


register_analysis(Analysis("tnd", _tnd, summaries.TND_METRICS, ".nc", ("spacing",),
                           "soft-string torque and drag, six load cases"))
register_analysis(Analysis("static", _static, summaries.STATIC_METRICS, ".nc", (),
                           "FE static equilibrium with wall contact, six load cases"))
register_analysis(Analysis("modal", _modal, summaries.MODAL_METRICS, ".nc", ("modes",),
                           "natural frequencies and critical speeds"))
register_analysis(Analysis("run", _run, summaries.RUN_METRICS, ".nc", ("duration", "discard"),
                           "FE transient: stick-slip, whirl, lateral acceleration, impacts, stress"))


# ------------------------------------------------------------------------ adapters of the plugins
STEER_METRICS = {
    "steering_resultant_N": ("N", "resultant steering force over one revolution (seed 004 eq. 13)"),
    "steering_direction_deg": ("deg", "direction of the resultant from the high side (eq. 14)"),
    "build_resultant_N": ("N", "mean build (+) or drop (-) force over the revolution"),
    "walk_resultant_N": ("N", "mean walk force (+ right) over the revolution"),
    "build_mean_N": ("N", "mean build-up force (eq. 12)"),
    "drop_mean_N": ("N", "mean drop-off force (eq. 12)"),
    "side_force_max_N": ("N", "largest bit side force over the revolution"),
}


def _steer(case, path: Path, options: dict) -> dict:
    import math

    import numpy as np
    import xarray as xr

    from ..post import steering
    forces = steering.static_sweep(case, n=int(options.get("toolfaces", 12)))
    s = steering.summarize(forces)
    ds = xr.Dataset(coords={"toolface": ("toolface", np.degrees(forces.toolface), {"units": "deg"})})
    ds["build_force"] = ("toolface", forces.build, {"units": "N", "long_name": "bit force on the formation, high side"})
    ds["walk_force"] = ("toolface", forces.walk, {"units": "N", "long_name": "bit force on the formation, right side"})
    ds["side_force"] = ("toolface", forces.side_force, {"units": "N"})
    ds.to_netcdf(path, engine="h5netcdf")
    return {"steering_resultant_N": s.resultant, "steering_direction_deg": math.degrees(s.direction),
            "build_resultant_N": s.build_resultant, "walk_resultant_N": s.walk_resultant,
            "build_mean_N": s.build_mean, "drop_mean_N": s.drop_mean, "side_force_max_N": s.side_max}


def _steer_adapter(mod):
    if not all(hasattr(mod, f) for f in ("static_sweep", "summarize")):
        return None
    return Analysis("steer", _steer, STEER_METRICS, ".nc", ("toolfaces",),
                    "steering force of a bent-housing BHA over one revolution (static FE at N toolfaces)")


STABILITY_METRICS = dict(summaries.RUN_METRICS)
STABILITY_METRICS.update({
    "instability_coefficient_max": ("1", "largest instability coefficient n = F/F_N along the string (seed 002 eq. 12)"),
    "dangerous_nodes": ("1", "nodes with n >= 1 (Table 8: dangerous)"),
    "collision_force_max_N": ("N", "largest collision force of any node"),
    "collisions_per_m_max": ("1/m", "most collisions per metre of string at a node"),
    "damaging_force_min_N": ("N", "smallest damaging force F_N where the string touches the wall"),
})


def _stability(case, path: Path, options: dict) -> dict:
    import numpy as np

    from ..post import stability as stab
    from ..transient.build import mesh_of
    from ..units import parse_quantity
    mesh = mesh_of(case)
    stab.rock_at_nodes(case, mesh)   # a case without rock fails here, before its run
    rop = options.get("rop")
    rop = None if rop is None else parse_quantity(rop, "velocity", "rop")
    run_opts = {k: v for k, v in options.items() if k in ("duration", "discard")}
    out = dict(_run(case, path, run_opts))
    from ..transient.output import open_results
    ds = open_results(path)
    stats = {k: np.asarray(ds[k].values, float) for k in ("collision_count", "collisions_per_m",
                                                             "collision_force_max", "collision_force_max_per_m")}
    st = stab.stability(case, mesh, stats, float(ds["collision_window"].values), rop)
    t = st.table
    n = np.asarray(t["instability_coefficient"], float)
    fn = np.asarray(t["damaging_force_N"], float)
    touched = np.asarray(t["collisions"], float) > 0
    out.update(instability_coefficient_max=float(np.max(n)) if n.size else float("nan"),
               dangerous_nodes=float(np.sum(n >= 1.0)),
               collision_force_max_N=float(np.max(t["max_collision_force_N"])),
               collisions_per_m_max=float(np.max(t["collisions_per_m"])),
               damaging_force_min_N=float(np.min(fn[touched])) if touched.any() else float("nan"))
    return out


def _stability_adapter(mod):
    if not all(hasattr(mod, f) for f in ("stability", "rock_at_nodes")):
        return None
    return Analysis("stability", _stability, STABILITY_METRICS, ".nc", ("duration", "discard", "rop"),
                    "FE transient, then collisions, damaging force and instability coefficient (seed 002)")


#: name → function(module) -> Analysis | None, for plugins whose public API the sweep knows.
_ADAPTERS: dict[str, Callable] = {"steer": _steer_adapter, "stability": _stability_adapter}
