"""Broomstick chart: hook load and surface torque vs bit depth while the string is run in.

For each bit depth the string is the case's string with its BHA at the bottom and the drill
pipe shortened from the top (see :func:`~drillstring.tnd.stations.build_stations`), and each
load case is evaluated for each friction coefficient of a list. Station geometry is built once
per bit depth and reused for every friction coefficient.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..errors import CaseError
from .adapter import case_load_cases, case_stations
from .analysis import evaluate, max_wob
from .buckling import HelicalModel
from .loadcases import LoadCase
from .stations import StationModel

log = logging.getLogger(__name__)

__all__ = ["Broomstick", "broomstick", "broomstick_case"]


@dataclass(frozen=True)
class Broomstick:
    """Hook loads (N) and surface torques (N*m), shape (n_friction, n_cases, n_depths).

    Entries are NaN where a load case is impossible at that depth (WOB larger than the
    string can deliver) and are flagged in ``lockup`` where the string cannot be pushed in.
    """

    bit_depth: np.ndarray
    friction: np.ndarray
    cases: tuple[str, ...]
    hook_load: np.ndarray
    surface_torque: np.ndarray
    lockup: np.ndarray

    def to_dataframe(self, dims=None):
        """:meth:`to_dataset` as a tidy pandas DataFrame: the variables over ``dims`` (default: the
        largest table), indexed by those dimensions (:func:`drillstring.tabular.dataframe_of`)."""
        from ..tabular import dataframe_of
        return dataframe_of(self.to_dataset(), dims)

    def to_dataset(self):
        """The chart as a CF :class:`xarray.Dataset` over (friction, load_case, bit_depth)."""
        import xarray as xr

        from ..cf import global_attrs, var
        dims = ("friction", "load_case", "bit_depth")
        ds = xr.Dataset(
            {"hook_load": (dims, self.hook_load, var("N", "hook load")),
             "surface_torque": (dims, self.surface_torque, var("N m", "torque at surface")),
             "lockup": (dims, self.lockup.astype(np.int8),
                        var(None, "lock-up: the string cannot be pushed in", flag_values=np.array([0, 1], np.int8),
                            flag_meanings="free locked_up"))},
            coords={"friction": ("friction", self.friction, var("1", "wall friction coefficient")),
                    "load_case": ("load_case", list(self.cases), var(None, "load case")),
                    "bit_depth": ("bit_depth", self.bit_depth, var("m", "measured depth of the bit"))})
        ds.attrs.update(global_attrs("broomstick chart: hook load and surface torque vs bit depth", "broomstick"))
        return ds

    def to_csv(self, path: str | Path) -> Path:
        """Tidy table: one row per friction, load case and bit depth (headers ``name_unit``)."""
        from ..cf import dataset_csv
        return dataset_csv(self.to_dataset(), path, ("hook_load", "surface_torque", "lockup"),
                           ("friction", "load_case", "bit_depth"))


def broomstick(stations_at: Callable[[float], StationModel], bit_depths: Sequence[float],
               frictions: Sequence[float], cases: Sequence[LoadCase], *,
               helical_model: HelicalModel | str = HelicalModel.CHEN, helical_contact: bool = True) -> Broomstick:
    """Evaluate ``cases`` at every bit depth and friction coefficient.

    ``stations_at(depth)`` returns the :class:`StationModel` with the bit at ``depth``.
    """
    depths = np.asarray(bit_depths, dtype=float)
    mus = np.asarray(frictions, dtype=float)
    if depths.ndim != 1 or depths.size == 0:
        raise CaseError("bit_depths", bit_depths, "give a non-empty list of bit depths (m)")
    if mus.ndim != 1 or mus.size == 0 or np.any(mus < 0) or not np.all(np.isfinite(mus)):
        raise CaseError("frictions", list(frictions), "give a non-empty list of friction coefficients >= 0")
    names = tuple(c.name for c in cases)
    shape = (mus.size, len(cases), depths.size)
    hl, tq = np.full(shape, np.nan), np.full(shape, np.nan)
    lock = np.zeros(shape, dtype=bool)
    for k, d in enumerate(depths):
        base = stations_at(float(d))
        wmax = max_wob(base)
        ok = [c for c in cases if c.wob <= wmax]
        if len(ok) < len(cases):
            log.info("bit at %.1f m: WOB above the %.1f kN the string can deliver; left out", d, wmax / 1e3)
        for i, mu in enumerate(mus):
            res = evaluate(base.with_friction(mu), ok, helical_model=helical_model,
                           helical_contact=helical_contact, check_wob=False)
            for c in ok:
                j = names.index(c.name)
                r = res[c.name]
                hl[i, j, k], tq[i, j, k], lock[i, j, k] = r.hook_load, r.surface_torque, r.lockup
    return Broomstick(depths, mus, names, hl, tq, lock)


def broomstick_case(case, bit_depths: Sequence[float] | None = None, frictions: Sequence[float] = (0.1, 0.2, 0.3, 0.4),
                    cases: Sequence[LoadCase] | None = None, *, spacing: float = 5.0, n_depths: int = 50,
                    **kw) -> Broomstick:
    """Broomstick chart of a case: by default ``n_depths`` bit depths from the BHA length to TD.

    Default load cases: pick-up, slack-off, rotating off bottom and rotary drilling (the
    case's WOB, torque on bit and rpm).
    """
    if cases is None:
        keep = ("pick_up", "slack_off", "rotating_off_bottom", "rotary_drilling")
        cases = [c for c in case_load_cases(case) if c.name in keep]
    if bit_depths is None:
        ds = case.drillstring()
        bha = sum(p.length for p in ds.components if p.kind != "drill_pipe")
        well_top = float(case.trajectory().md[0])
        top = min(max(bha, spacing) + well_top, ds.bit_md)
        bit_depths = np.linspace(top, ds.bit_md, n_depths)
    return broomstick(lambda d: case_stations(case, spacing=spacing, bit_depth=d), bit_depths, frictions, cases, **kw)
