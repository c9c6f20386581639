"""Torque-and-drag analysis: a :class:`StationModel` and load cases in, a :class:`TndResult` out."""
from __future__ import annotations

import logging
from typing import Sequence

import numpy as np

from ..errors import CaseError
from .adapter import case_load_cases, case_stations
from .buckling import VERTICAL_CONDITIONS, HelicalModel, limits
from .loadcases import LoadCase
from .result import LoadCaseResult, TndResult
from .softstring import integrate_cases
from .stations import StationModel

log = logging.getLogger(__name__)

__all__ = ["evaluate", "evaluate_case", "max_wob"]


def _station_limits(elem: np.ndarray) -> np.ndarray:
    """Element limits to stations: the smaller of the two adjacent elements (conservative)."""
    out = np.empty(elem.size + 1)
    out[0], out[-1] = elem[0], elem[-1]
    out[1:-1] = np.minimum(elem[:-1], elem[1:])
    return out


def max_wob(model: StationModel) -> float:
    """Largest WOB (N) a rotating string can put on the bit: its buoyed weight along the hole axis.

    With rotation no axial friction is mobilised, so the hook load is ``sum(w dTVD) - WOB``.
    """
    return float(np.sum(model.w * np.diff(model.tvd)))


def evaluate(model: StationModel, cases: Sequence[LoadCase], *,
             helical_model: HelicalModel | str = HelicalModel.CHEN, helical_contact: bool = True,
             check_wob: bool = True, attrs: dict | None = None) -> TndResult:
    """Run the soft-string model for each load case.

    Parameters
    ----------
    model:
        Stations and element properties.
    cases:
        Load cases (names must be unique).
    helical_model:
        Straight-hole helical criterion (Chen et al. or Wu & Juvkam-Wold).
    helical_contact:
        Add Mitchell's helical-buckling wall force where compression exceeds the helical limit.
    check_wob:
        Raise :class:`CaseError` when a rotating case asks for more WOB than the string can
        deliver (see :func:`max_wob`); otherwise mark it as lock-up.
    """
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        raise CaseError("load_cases", names, "load case names must be unique")
    if np.any(model.mu < 0):
        raise CaseError("friction", float(model.mu[model.mu < 0][0]), "friction coefficient must be >= 0")
    hm = HelicalModel(helical_model)
    key = ("buckling_limits", hm)
    if key not in model.derived:    # they depend on the grid and the string only: once per grid
        lim = limits(model.ei, model.w, model.inc_mid, model.clearance, model.build, hm)
        model.derived[key] = lim, _station_limits(lim.sinusoidal), _station_limits(lim.helical)
    lim, sin_st, hel_st = model.derived[key]
    wmax = max_wob(model)
    out: dict[str, LoadCaseResult] = {}
    for case in cases:
        if check_wob and case.wob > wmax:
            raise CaseError(f"operation.wob ({case.name})", case.wob,
                            f"the string can deliver at most {wmax / 1e3:.1f} kN at the bit with the bit at "
                            f"{model.bit_md:g} m (its buoyed weight along the hole); the neutral point would lie "
                            f"above surface")
    kw = {}
    if helical_contact:
        kw = dict(helical_limit=lim.helical, clearance=np.maximum(model.clearance, 0.0), ei=model.ei)
    seg_len, dtvd, *geometry = model.kernel_geometry
    # every load case in one compiled call (the geometry of the grid is computed once per grid)
    forces, torques, normals, extras = integrate_cases(
        geometry, seg_len, dtvd, model.w, model.mu, model.r_torque, [c.bit_force for c in cases],
        [c.tob for c in cases], [c.hook_speed for c in cases], [c.rpm for c in cases], **kw)
    for case, force, torque, normal, extra in zip(cases, forces, torques, normals, extras):
        comp = -force
        state = np.where(comp > hel_st, 2, np.where(comp > sin_st, 1, 0)).astype(np.int8)
        lockup = bool(not np.isfinite(force[0]) or (case.hook_speed < 0 or case.wob > 0) and force[0] <= 0)
        if lockup:
            log.warning("load case %s: lock-up (hook load %.3g N) with the bit at %.1f m", case.name,
                        force[0], model.bit_md)
        out[case.name] = LoadCaseResult(case, force, torque, normal, extra, state, lockup)
    a = {"bit_md_m": model.bit_md, "stations": int(model.md.size), "helical_model": hm.value,
         "helical_contact": bool(helical_contact), "vertical_buckling": VERTICAL_CONDITIONS}
    a.update(attrs or {})
    return TndResult(model.md, model.tvd, model.inc, model.seg_len, model.mu.copy(), sin_st, hel_st, out, a)


def evaluate_case(case, *, spacing: float = 1.0, friction: float | None = None, bit_depth: float | None = None,
                  cases: Sequence[LoadCase] | None = None, helical_model: HelicalModel | str = HelicalModel.CHEN,
                  helical_contact: bool = True, check_wob: bool = True) -> TndResult:
    """Torque and drag of a :class:`~drillstring.case.Case` (its well, hole, string, mud, operation).

    ``friction`` overrides the hole's friction coefficients everywhere; ``bit_depth`` runs the
    string in to a shallower depth (see :func:`~drillstring.tnd.stations.build_stations`);
    ``cases`` defaults to :func:`~drillstring.tnd.loadcases.standard_load_cases` with the case's
    WOB, torque on bit, rpm and hook speed.
    """
    model = _case_stations(case, spacing, bit_depth)
    if friction is not None:
        model = model.with_friction(friction)
    if cases is None:
        cases = case_load_cases(case)
    attrs = {"case": getattr(case, "name", "") or "", "spacing_m": spacing,
             "mud_density_kg_m3": float(case.mud.density)}
    if friction is not None:
        attrs["friction"] = friction
    return evaluate(model, cases, helical_model=helical_model, helical_contact=helical_contact,
                    check_wob=check_wob, attrs=attrs)


def _case_stations(case, spacing: float, bit_depth: float | None) -> StationModel:
    """:func:`~drillstring.tnd.adapter.case_stations`, built once per (frozen) case, spacing and
    bit depth: a case's grid, geometry and buckling limits are reused by every later evaluation."""
    def build() -> StationModel:
        return case_stations(case, spacing=spacing, bit_depth=bit_depth)

    def build_shared() -> StationModel:
        model = build()
        for name in model.__dataclass_fields__:   # shared by every result of the case: read-only
            getattr(model, name).setflags(write=False)
        return model

    cached = getattr(case, "_cached", None)      # drillstring.case.Case keeps derived objects
    if cached is None:
        return build()
    return cached(("tnd.stations", float(spacing), None if bit_depth is None else float(bit_depth)), build_shared)
