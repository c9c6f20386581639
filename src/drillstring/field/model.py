"""The soft-string model on a grid of bit depths, evaluated for friction factors per hole-section group.

A calibration evaluates the model many times for different friction factors. Station geometry,
buoyed weight, buckling limits and the friction split depend only on the bit depth and the load
case, so they are built once per grid depth (:func:`drillstring.tnd.adapter.case_stations`,
:func:`drillstring.tnd.buckling.limits`, :func:`drillstring.tnd.softstring.friction_split`);
per parameter vector only the friction of each element changes and the kernel
(:func:`drillstring.tnd.softstring.integrate_cases`: all load cases in one compiled call, the
recursion :func:`drillstring.tnd.evaluate` runs, Mitchell's helical contact included) runs once
per grid depth. Samples are then
interpolated linearly in bit depth (:meth:`ModelGrid.at`), never evaluated one by one.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..errors import CaseError
from ..tnd.adapter import case_stations
from ..tnd.buckling import HelicalModel, limits
from ..tnd.loadcases import LoadCase
from ..tnd import softstring

__all__ = ["SectionGroup", "resolve_sections", "ModelGrid", "CASED_KINDS"]

CASED_KINDS = ("casing", "liner", "riser")
# every load case in one compiled call where the soft-string module offers it (issue 16), else one call each
_BATCH = hasattr(softstring, "integrate_cases") and hasattr(softstring, "element_geometry")


@dataclass(frozen=True)
class SectionGroup:
    """Hole sections sharing one friction factor: ``name`` and the sections' indices in the
    case file's ``[[hole]]`` order (``file_index``)."""

    name: str
    file_index: tuple[int, ...]


def resolve_sections(case, spec: str | Sequence[str] = ("cased", "open")) -> list[SectionGroup]:
    """Groups of hole sections from ``--sections``: ``cased`` (casing, liner, riser), ``open``
    (open hole), ``all``, ``hole.N`` (the N-th ``[[hole]]``) or a section's name; comma-separated.

    A group that matches no section of the case is left out when it is one of the kinds
    (``cased`` in a well with no casing) and refused otherwise.
    """
    tokens = [t.strip() for t in (spec.split(",") if isinstance(spec, str) else spec) if str(t).strip()]
    if not tokens:
        raise CaseError("--sections", spec, "one or more of cased, open, all, hole.N or a hole section's name")
    secs = list(case.hole_sections)
    groups, used = [], {}
    for tok in tokens:
        low = tok.lower()
        if low == "cased":
            idx = [k for k, h in enumerate(secs) if h.kind in CASED_KINDS]
        elif low in ("open", "open_hole"):
            idx = [k for k, h in enumerate(secs) if h.kind == "open_hole"]
        elif low == "all":
            idx = list(range(len(secs)))
        elif low.startswith("hole.") and low[5:].isdigit():
            k = int(low[5:])
            if k >= len(secs):
                raise CaseError("--sections", tok, f"the case has hole.0–hole.{len(secs) - 1}")
            idx = [k]
        else:
            idx = [k for k, h in enumerate(secs) if h.name and h.name.lower() == low]
            if not idx:
                names = ", ".join(f"hole.{k} ({h.name or h.kind})" for k, h in enumerate(secs))
                raise CaseError("--sections", tok, f"cased, open, all, hole.N or a section's name; the case has {names}")
        if not idx:
            continue
        for k in idx:
            if k in used:
                raise CaseError("--sections", tok, f"hole.{k} is already in group {used[k]!r}: each section in one group")
            used[k] = tok
        groups.append(SectionGroup(low if low in ("cased", "open", "all") else tok, tuple(idx)))
    if not groups:
        raise CaseError("--sections", spec, "matches no hole section of the case")
    return groups


@dataclass
class _Depth:
    """What one grid depth needs per evaluation."""

    tangent: np.ndarray
    md: np.ndarray
    tvd: np.ndarray
    geometry: tuple | None
    seg_len: np.ndarray
    dtvd: np.ndarray
    w: np.ndarray
    r_torque: np.ndarray
    helical: np.ndarray
    clearance: np.ndarray
    ei: np.ndarray
    base_mu: np.ndarray
    group: np.ndarray          # group index per element, -1: keeps the case's friction
    split: list                # (s_ax, c_tq) per load case (the per-case path)


class ModelGrid:
    """Hook load (N) and surface torque (N*m) on a grid of bit depths, per load case.

    Parameters
    ----------
    case:
        The :class:`~drillstring.case.Case` (well, hole, string, mud).
    depths:
        Bit depths of the grid (m), increasing.
    groups:
        :class:`SectionGroup` list; element friction of group ``g`` is the parameter the caller
        maps to it, elements outside every group keep the case's friction.
    cases:
        The :class:`~drillstring.tnd.LoadCase` of each load-case family.
    spacing:
        Station spacing (m) of the soft-string model.
    """

    def __init__(self, case, depths, groups: Sequence[SectionGroup], cases: Sequence[LoadCase], *,
                 spacing: float = 10.0, helical_model: HelicalModel | str = HelicalModel.CHEN,
                 helical_contact: bool = True):
        self.depths = np.asarray(depths, dtype=float)
        if self.depths.ndim != 1 or self.depths.size < 2 or np.any(np.diff(self.depths) <= 0):
            raise CaseError("depth grid", self.depths.tolist()[:5], "at least two increasing bit depths (m)")
        self.cases = tuple(cases)
        self.groups = tuple(groups)
        hole = case.hole()
        order = sorted(range(len(case.hole_sections)), key=lambda k: case.hole_sections[k].md_top)
        sorted_group = np.full(len(order), -1, dtype=int)   # Hole sorts its sections by md_top (stable)
        for g, grp in enumerate(self.groups):
            for s, k in enumerate(order):
                if k in grp.file_index:
                    sorted_group[s] = g
        hm = HelicalModel(helical_model)
        self._rows: list[_Depth] = []
        for d in self.depths:
            st = case_stations(case, spacing=spacing, bit_depth=float(d))
            mid = 0.5 * (st.md[:-1] + st.md[1:])
            lim = limits(st.ei, st.w, st.inc_mid, st.clearance, st.build, hm)
            hel = lim.helical if helical_contact else None
            tangent = np.ascontiguousarray(st.tangent)
            self._rows.append(_Depth(
                tangent, st.md, st.tvd, softstring.element_geometry(tangent) if _BATCH else None,
                np.ascontiguousarray(np.diff(st.md)), np.ascontiguousarray(np.diff(st.tvd)), st.w, st.r_torque, hel,
                np.maximum(st.clearance, 0.0) if helical_contact else None, st.ei if helical_contact else None,
                st.mu.copy(), sorted_group[hole.at(mid).section],
                [] if _BATCH else [softstring.friction_split(c.hook_speed, c.rpm, st.r_torque) for c in self.cases]))
        self._f_bit = np.array([c.bit_force for c in self.cases])
        self._t_bit = np.array([c.tob for c in self.cases])
        self._speed = np.array([c.hook_speed for c in self.cases])
        self._rpm = np.array([c.rpm for c in self.cases])
        self.n_evaluations = 0

    def group_in_contact(self) -> np.ndarray:
        """Whether any grid depth has an element in each group (a group the bit never reached
        beside one it did is still reached by the pipe above it; one beyond every depth is not)."""
        seen = np.zeros(len(self.groups), dtype=bool)
        for row in self._rows:
            g = row.group[row.group >= 0]
            seen[np.unique(g)] = True
        return seen

    def evaluate(self, mu_of_case: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Hook load and surface torque, each (n_cases, n_depths), for friction factors
        ``mu_of_case`` (n_cases, n_groups): the factor of every group in every load case."""
        mu_of_case = np.asarray(mu_of_case, dtype=float)
        nc, nd = len(self.cases), self.depths.size
        hook, torque = np.empty((nc, nd)), np.empty((nc, nd))
        for k, row in enumerate(self._rows):
            inside = row.group >= 0
            if _BATCH and np.all(mu_of_case == mu_of_case[0]):   # one friction for every load case
                mu = row.base_mu.copy()
                mu[inside] = mu_of_case[0, row.group[inside]]
                f, t, _, _ = softstring.integrate_cases(row.geometry, row.seg_len, row.dtvd, row.w, mu, row.r_torque,
                                                        self._f_bit, self._t_bit, self._speed, self._rpm,
                                                        row.helical, row.clearance, row.ei)
                hook[:, k], torque[:, k] = f[:, 0], t[:, 0]
                continue
            for j, c in enumerate(self.cases):
                mu = row.base_mu.copy()
                mu[inside] = mu_of_case[j, row.group[inside]]
                if _BATCH:
                    f, t, _, _ = softstring.integrate_cases(row.geometry, row.seg_len, row.dtvd, row.w, mu,
                                                            row.r_torque, self._f_bit[j:j + 1], self._t_bit[j:j + 1],
                                                            self._speed[j:j + 1], self._rpm[j:j + 1], row.helical,
                                                            row.clearance, row.ei)
                    hook[j, k], torque[j, k] = f[0, 0], t[0, 0]
                    continue
                s_ax, c_tq = row.split[j]
                f, t, _, _ = softstring.integrate(row.tangent, row.md, row.tvd, row.w, mu, row.r_torque, s_ax, c_tq,
                                                  c.bit_force, c.tob, row.helical, row.clearance, row.ei)
                hook[j, k], torque[j, k] = f[0], t[0]
        self.n_evaluations += 1
        return hook, torque

    def at(self, values: np.ndarray, depth: np.ndarray) -> np.ndarray:
        """``values`` (n_depths,) of the grid at bit depths ``depth`` (linear in depth)."""
        return np.interp(depth, self.depths, values)
