"""Wellbore stability from the collisions of a run (seed 002 §2.2, eqs. 7 and 12–16).

For every node of the string, against the rock of its hole section (``[hole.rock]``):

* contact area S per metre of string from the surround angle (:mod:`.contact_area`);
* damaging force F_N = f_k [σ] S (eq. 7 read as the force that fails the rock over S): f_0 for
  a wall hit fewer than 100 times, f_1 from 100, f_2 from 10 000 (``rock.fatigue_factors``;
  eq. 7's 0.855, 0.85 × 0.8625, 0.85 × 0.75 by default, see the example's README for how they
  compare with Table 7);
* the number of collisions the same patch of wall takes while the BHA is drilled past it,
  extrapolated from the simulated window (eqs. 13–16): N₂ collisions per metre in the window
  T₁, A = S₁/S patches per metre of wall (S₁ = π d_o × 1 m), N₁ = N₂/(T₁ A), drilling time
  T = l₁/V_h (the time to drill the BHA length l₁ at the rate of penetration V_h; eq. 15 prints
  V_h/l₁, which is not a time), N = N₁ T. Without a rate of penetration, N is the simulated
  count on one patch (N₂/A, no extrapolation);
* instability coefficient n = F/F_N (eq. 12), F the largest collision force per metre of
  string (N/m × 1 m, so that F and S belong to the same metre); n ≥ 1 dangerous (Table 8).
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from .contact_area import contact_area

log = logging.getLogger(__name__)

FATIGUE_COUNTS = (0, 100, 10_000)     # collisions at which eq. 7's factors start to apply
COLUMNS = ("md_m", "distance_from_bit_m", "component", "max_collision_force_N", "collisions", "collisions_per_m",
           "contact_area_m2", "damaging_force_N", "instability_coefficient")


@dataclass
class Stability:
    """The per-node table (column name -> array; :data:`COLUMNS` first) and the n ≥ 1 intervals."""

    table: dict
    intervals: list
    window: float
    drilling_time: float | None

    def dangerous(self) -> np.ndarray:
        return self.table["instability_coefficient"] >= 1.0


def rock_at_nodes(case, mesh):
    """Rock strength [σ] (Pa), clay thickness δ (m) and fatigue factors (3,) per node from the hole
    sections; a typed error naming the section where a node's section has no rock."""
    secs = case.hole_sections
    sec = np.asarray(mesh.node_hole.section, int)
    sigma, clay, fat = np.empty(sec.size), np.empty(sec.size), np.empty((sec.size, 3))
    for j in np.unique(sec):
        r = secs[j].rock
        if r is None:
            raise CaseError(f"hole[{j}].rock", None,
                            "a [hole.rock] table (strength, clay_thickness) for the sections the string touches")
        if not r.clay_thickness > 0:
            raise CaseError(f"hole[{j}].rock.clay_thickness", f"{r.clay_thickness * 1e3:g} mm",
                            "> 0 mm (eq. 10: without a soft layer the contact is a line of zero area)")
        m = sec == j
        sigma[m], clay[m], fat[m] = r.strength, r.clay_thickness, r.fatigue_factors
    return sigma, clay, fat


def bha_length(case) -> float:
    """l₁ (m): from the bit to the top of the BHA (below the first heavy-weight or drill pipe)."""
    ds = case.drillstring()
    top = ds.bit_md
    for p in ds.components:                    # bit first
        if p.kind in ("heavy_weight", "drill_pipe"):
            break
        top = p.md_top
    return float(ds.bit_md - top)


def damaging_force(sigma, area, factors, predicted):
    """F_N (N) = f_k [σ] S with k from the predicted collisions (0 / ≥ 100 / ≥ 10 000), and f_k."""
    k = np.searchsorted(np.asarray(FATIGUE_COUNTS[1:], float), np.asarray(predicted, float), side="right")
    f = np.take_along_axis(np.atleast_2d(factors), k[:, None], axis=1)[:, 0]
    return f * sigma * area, f


def predicted_collisions(per_m, window, area, d_hole, drilling_time=None):
    """N of eqs. 13–16 (module docstring): collisions on one contact patch of wall."""
    A = np.pi * np.asarray(d_hole, float) * 1.0 / np.where(area > 0, area, np.inf)     # eq. 16, S₁ = π d_o · 1 m
    if drilling_time is None:
        return per_m / A
    N1 = per_m / (window * A)                                       # eq. 14
    return N1 * drilling_time                                       # eq. 13


def intervals(dist, md, n, component):
    """Contiguous runs of nodes with n ≥ 1: dicts of from/to distance from the bit and MD, the
    largest n and the components."""
    out = []
    bad = n >= 1.0
    i = 0
    while i < n.size:
        if not bad[i]:
            i += 1
            continue
        j = i
        while j + 1 < n.size and bad[j + 1]:
            j += 1
        sl = slice(i, j + 1)
        out.append({"from_distance_m": float(dist[sl].min()), "to_distance_m": float(dist[sl].max()),
                    "md_top_m": float(md[sl].min()), "md_bottom_m": float(md[sl].max()),
                    "max_instability_coefficient": float(n[sl].max()),
                    "components": ", ".join(dict.fromkeys(component[sl]))})
        i = j + 1
    return sorted(out, key=lambda r: r["from_distance_m"])


def stability(case, mesh, stats: dict, window: float, rop: float | None = None) -> Stability:
    """The stability table of a run. ``stats``: the collision statistics per node
    (``collision_count``, ``collisions_per_m``, ``collision_force_max``,
    ``collision_force_max_per_m``; a results file's variables of those names), ``window``: the
    simulated time they were counted over (s), ``rop``: rate of penetration V_h (m/s) for the
    extrapolation of eqs. 13–16 (None: none)."""
    if not window > 0:
        raise CaseError("collision_window", window, "> 0 s (the results hold no counted collisions)")
    if rop is not None and not 0 < rop < 1.0:
        raise CaseError("--rop", f"{rop * 3600:g} m/h", "a rate of penetration within 0–3600 m/h")
    sigma, clay, fat = rock_at_nodes(case, mesh)
    d_hole = np.asarray(mesh.node_hole.diameter, float)
    d_str = np.asarray(mesh.node_contact_od, float)
    S = contact_area(d_hole, d_str, clay)
    T = bha_length(case) / rop if rop is not None else None
    per_m = np.asarray(stats["collisions_per_m"], float)
    N = predicted_collisions(per_m, window, S, d_hole, T)
    FN, f = damaging_force(sigma, S, fat, N)
    F = np.asarray(stats["collision_force_max_per_m"], float) * 1.0          # N/m over 1 m of string
    n = np.where(FN > 0, F / np.where(FN > 0, FN, 1.0), 0.0)
    ds = case.drillstring()
    md = np.asarray(mesh.node_md, float)
    comp = np.array([ds.components[int(i)].label() for i in ds.component_at(np.minimum(md, ds.bit_md))])
    dist = ds.bit_md - md
    table = {"md_m": md, "distance_from_bit_m": dist, "component": comp,
             "max_collision_force_N": np.asarray(stats["collision_force_max"], float),
             "collisions": np.asarray(stats["collision_count"], float), "collisions_per_m": per_m,
             "contact_area_m2": S, "damaging_force_N": FN, "instability_coefficient": n,
             "max_collision_force_per_m_N_per_m": F, "predicted_collisions": N, "fatigue_factor": f,
             "rock_strength_Pa": sigma, "status": np.where(n >= 1.0, "dangerous", "safe")}
    return Stability(table, intervals(dist, md, n, comp), float(window), T)


__all__ = ["COLUMNS", "FATIGUE_COUNTS", "Stability", "stability", "damaging_force", "predicted_collisions",
           "bha_length", "rock_at_nodes", "intervals"]
