"""Typed results of a torque-and-drag evaluation, and their tidy table (CSV).

One :class:`TndResult` holds the stations (MD, TVD, inclination), the buckling limits along MD
and, per load case, axial force, torque and wall contact force. The same object feeds the
Python API, the CLI table, the figures and the CSV, so they cannot disagree.

Definitions used in summaries:

* hook load: axial force in the string at surface (N), tension positive; the weight of the
  travelling block is not included;
* drag ("friction resistance"): ``|hook load + WOB - static hook load|`` (N), the axial friction
  force the hook feels; the static hook load is that of rotating off bottom, which mobilises no
  axial friction (it equals the buoyed weight integrated along TVD). With WOB on bit, the static
  reference is shifted by the WOB so that the WOB itself is not counted as drag.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .loadcases import LoadCase

__all__ = ["LoadCaseResult", "TndResult", "CSV_COLUMNS", "PROFILE_VARS", "SUMMARY_VARS", "BUCKLING_STATES"]

BUCKLING_STATES = ("none", "sinusoidal", "helical")

#: variables of the tidy table (:meth:`TndResult.to_csv`), over (load_case, md)
PROFILE_VARS = ("tvd", "inclination", "axial_force", "torque", "normal_force_per_length", "sinusoidal_limit",
                "helical_limit", "buckling")
#: variables of the summary table (:meth:`TndResult.summary_csv`), over load_case
SUMMARY_VARS = ("wob", "tob", "hook_load", "surface_torque", "drag", "sinusoidal_buckled_length",
                "helical_buckled_length", "lockup")
#: headers of the tidy table: the Dataset's names with their units (``name_unit``, drillstring.cf.header)
CSV_COLUMNS = ("load_case", "md_m", "tvd_m", "inclination_deg", "axial_force_N", "torque_N_m",
               "normal_force_per_length_N_per_m", "sinusoidal_limit_N", "helical_limit_N", "buckling")


@dataclass(frozen=True)
class LoadCaseResult:
    """One load case along the string.

    Station arrays (n,): ``force`` axial force (N, tension +), ``torque`` (N*m),
    ``buckling`` state index into :data:`BUCKLING_STATES`. Element arrays (n-1,): ``normal``
    wall force per element (N), ``helical_extra`` its helical-buckling part (N).
    ``lockup`` is True where the string cannot be pushed in (hook load <= 0 or not finite
    while the pipe moves down or the WOB is not delivered).
    """

    case: LoadCase
    force: np.ndarray
    torque: np.ndarray
    normal: np.ndarray
    helical_extra: np.ndarray
    buckling: np.ndarray
    lockup: bool

    @property
    def hook_load(self) -> float:
        return float(self.force[0])

    @property
    def surface_torque(self) -> float:
        return float(self.torque[0])


@dataclass(frozen=True)
class TndResult:
    """Torque-and-drag result: stations, buckling limits and one :class:`LoadCaseResult` per case.

    Station arrays (n,): ``md``, ``tvd`` (m), ``inc`` (rad), ``sinusoidal_limit``,
    ``helical_limit`` (N, compression). Element arrays (n-1,): ``seg_len`` (m), ``mu``.
    """

    md: np.ndarray
    tvd: np.ndarray
    inc: np.ndarray
    seg_len: np.ndarray
    mu: np.ndarray
    sinusoidal_limit: np.ndarray
    helical_limit: np.ndarray
    cases: dict[str, LoadCaseResult]
    attrs: dict = field(default_factory=dict)

    # ------------------------------------------------------------------ summaries
    def __getitem__(self, name: str) -> LoadCaseResult:
        return self.cases[name]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.cases)

    def hook_loads(self) -> dict[str, float]:
        """Hook load per load case (N)."""
        return {k: v.hook_load for k, v in self.cases.items()}

    def surface_torques(self) -> dict[str, float]:
        """Surface torque per load case (N*m)."""
        return {k: v.surface_torque for k, v in self.cases.items()}

    def drag(self, name: str, reference: str = "rotating_off_bottom") -> float:
        """``|hook load(name) + WOB(name) - hook load(reference)|`` (N); see the module docstring.

        ``reference`` must be an off-bottom case with no axial friction (rotating off bottom).
        """
        r = self.cases[name]
        return abs(r.hook_load + r.case.wob - self.cases[reference].hook_load)

    def wall_friction(self, name: str) -> float:
        """Total wall friction force ``sum(mu N)`` over the string in load case ``name`` (N).

        For pure tripping it equals the drag; while rotating it is all tangential.
        """
        return float(np.sum(self.mu * self.cases[name].normal))

    def normal_per_length(self, name: str) -> np.ndarray:
        """Wall force per length at the stations (N/m): mean of the adjacent elements."""
        q = self.cases[name].normal / self.seg_len
        out = np.empty(self.md.size)
        out[0], out[-1] = q[0], q[-1]
        out[1:-1] = 0.5 * (q[:-1] + q[1:])
        return out

    def buckled(self, name: str, state: str = "sinusoidal") -> np.ndarray:
        """Boolean mask of stations at or beyond ``state`` buckling in load case ``name``."""
        return self.cases[name].buckling >= BUCKLING_STATES.index(state)

    # ------------------------------------------------------------------ tidy table
    def rows(self):
        """Yield tidy rows (dicts keyed by :data:`CSV_COLUMNS`), one per MD per load case."""
        inc_deg = np.degrees(self.inc)
        for name, r in self.cases.items():
            q = self.normal_per_length(name)
            for i in range(self.md.size):
                yield dict(zip(CSV_COLUMNS, (
                    name, self.md[i], self.tvd[i], inc_deg[i], r.force[i], r.torque[i], q[i],
                    self.sinusoidal_limit[i], self.helical_limit[i], BUCKLING_STATES[int(r.buckling[i])])))

    def to_dataframe(self, dims=None):
        """:meth:`to_dataset` as a tidy pandas DataFrame: the variables over ``dims`` (default: the
        largest table), indexed by those dimensions (:func:`drillstring.tabular.dataframe_of`)."""
        from ..tabular import dataframe_of
        return dataframe_of(self.to_dataset(), dims)

    def to_dataset(self):
        """The result as a CF :class:`xarray.Dataset` over (load_case, md); summaries over load_case."""
        import xarray as xr

        from ..cf import global_attrs, scalar_attrs, var
        names = list(self.cases)
        stack = lambda f: np.stack([f(self.cases[n]) for n in names])
        summ = {row["load_case"]: row for row in self.summary_rows()}
        col = lambda key: np.array([summ[n][key] for n in names], float)
        flags = {"flag_values": np.arange(len(BUCKLING_STATES), dtype=np.int8),
                 "flag_meanings": " ".join(BUCKLING_STATES)}
        ds = xr.Dataset(
            {"tvd": ("md", self.tvd, var("m", "true vertical depth", "depth", positive="down")),
             "inclination": ("md", np.degrees(self.inc), var("degree", "inclination from vertical")),
             "axial_force": (("load_case", "md"), stack(lambda r: r.force),
                             var("N", "axial force in the string, tension positive")),
             "torque": (("load_case", "md"), stack(lambda r: r.torque), var("N m", "torque in the string")),
             "normal_force_per_length": (("load_case", "md"), np.stack([self.normal_per_length(n) for n in names]),
                                         var("N/m", "wall contact (side) force per length of string")),
             "sinusoidal_limit": ("md", self.sinusoidal_limit,
                                  var("N", "compressive axial force at the onset of sinusoidal buckling")),
             "helical_limit": ("md", self.helical_limit,
                               var("N", "compressive axial force at the onset of helical buckling")),
             "buckling": (("load_case", "md"), stack(lambda r: r.buckling).astype(np.int8),
                          var(None, "buckling state of the string", **flags)),
             "wob": ("load_case", col("wob_N"), var("N", "weight on bit")),
             "tob": ("load_case", col("tob_N_m"), var("N m", "torque on bit")),
             "hook_load": ("load_case", col("hook_load_N"), var("N", "hook load (axial force at surface)")),
             "surface_torque": ("load_case", col("surface_torque_N_m"), var("N m", "torque at surface")),
             "drag": ("load_case", col("drag_N"), var("N", "drag: axial friction force felt at the hook")),
             "sinusoidal_buckled_length": ("load_case", col("sinusoidal_buckled_m"),
                                           var("m", "length of string buckled sinusoidally or worse")),
             "helical_buckled_length": ("load_case", col("helical_buckled_m"),
                                        var("m", "length of string buckled helically")),
             "lockup": ("load_case", np.array([bool(summ[n]["lockup"]) for n in names], np.int8),
                        var(None, "lock-up: the string cannot be pushed in", flag_values=np.array([0, 1], np.int8),
                            flag_meanings="free locked_up"))},
            coords={"load_case": ("load_case", names, var(None, "load case")),
                    "md": ("md", self.md, var("m", "measured depth of the station"))})
        ds.attrs.update(global_attrs("soft-string torque and drag", "tnd", str(self.attrs.get("case", ""))))
        ds.attrs.update(scalar_attrs(self.attrs, "tnd_"))
        return ds

    def to_csv(self, path: str | Path) -> Path:
        """Write the tidy table (one row per MD per load case) from :meth:`to_dataset`.

        Headers ``name_unit`` as in the Dataset (:data:`CSV_COLUMNS`), floats to 6
        significant digits. The attributes (case, spacing, helical model, ...) go to a JSON
        file beside it (``path`` with suffix ``.json``).
        """
        from ..cf import dataset_csv
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.with_suffix(".json").write_text(json.dumps(self.attrs, indent=1, default=str))
        return dataset_csv(self.to_dataset(), path, PROFILE_VARS, ("load_case", "md"))

    def summary_rows(self):
        """One row per load case: hook load, surface torque, drag, buckled length, lock-up."""
        for name, r in self.cases.items():
            sl = self.seg_len
            buck = r.buckling
            hel = np.sum(sl * ((buck[:-1] == 2) & (buck[1:] == 2)))
            sin = np.sum(sl * ((buck[:-1] >= 1) & (buck[1:] >= 1)))
            yield {"load_case": name, "wob_N": r.case.wob, "tob_N_m": r.case.tob,
                   "hook_load_N": r.hook_load, "surface_torque_N_m": r.surface_torque,
                   "drag_N": self.drag(name) if "rotating_off_bottom" in self.cases else float("nan"),
                   "sinusoidal_buckled_m": float(sin), "helical_buckled_m": float(hel), "lockup": r.lockup}

    def summary_csv(self, path: str | Path) -> Path:
        """Write the per-load-case summary (:data:`SUMMARY_VARS` of :meth:`to_dataset`) as CSV."""
        from ..cf import dataset_csv
        return dataset_csv(self.to_dataset(), path, SUMMARY_VARS, ("load_case",))
