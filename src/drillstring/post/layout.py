"""BHA layouts for centralizer studies (seed 002 §4.2): the same string with its centralizers
moved, resized, added or removed, as validated cases.

A centralizer is a ``stabilizer`` component (the host collar's body with blades of the
centralizer's OD) of ``length`` (0.2 m, seed 002 Table 1) centred ``distance_from_bit`` above
the bit face, cut into the drill collars. :func:`with_centralizers` removes the case's own
stabilizers first, so a layout is exactly the list it is given.
"""
from __future__ import annotations

from ..errors import CaseError

CENTRALIZER_LENGTH = 0.2      # m, seed 002 Table 1


def with_centralizers(case, centralizers, length: float = CENTRALIZER_LENGTH):
    """A copy of ``case`` whose collars carry the centralizers ``[(distance_from_bit m, od m), ...]``.

    Typed errors name ``centralizer[k].distance_from_bit`` when a centralizer is not on a
    drill collar of the string (or overlaps another one) and ``centralizer[k].od`` when it is
    larger than the hole or smaller than the collar.
    """
    ds = case.drillstring()
    comps = case.model_dump(by_alias=True, exclude_none=True)["string"]["component"]
    # placed lengths (a "fill" component has its length only once placed), bit first
    rows = []
    for spec, p in zip(comps, ds.components):
        if p.kind == "stabilizer":               # the case's own centralizers: back to the collar body
            spec = {k: v for k, v in spec.items() if k not in ("blade_od", "name")} | {"kind": "drill_collar"}
        spec = dict(spec, length=float(p.length))
        if rows and rows[-1]["kind"] == spec["kind"] == "drill_collar" and all(
                rows[-1].get(k) == spec.get(k) for k in ("od", "id", "catalogue", "material")):
            rows[-1]["length"] += spec["length"]     # merge the collar split by a removed stabilizer
        else:
            rows.append(spec)
    hole_d = float(case.hole().at([ds.bit_md]).diameter[0])
    cents = sorted(((float(d), float(od), k) for k, (d, od) in enumerate(centralizers)), key=lambda c: c[0])
    prev_top = -1.0
    for d, od, k in cents:
        lo, hi = d - length / 2, d + length / 2
        if lo < prev_top - 1e-9:
            raise CaseError(f"centralizer[{k}].distance_from_bit", d, "apart from the other centralizers by "
                            f"at least their length ({length:g} m)")
        prev_top = hi
        z, host = 0.0, None
        for i, r in enumerate(rows):
            if r["kind"] == "drill_collar" and z + 1e-9 <= lo and hi <= z + r["length"] + 1e-9:
                host = i
                break
            z += r["length"]
        if host is None:
            spans = []
            z = 0.0
            for r in rows:
                if r["kind"] == "drill_collar":
                    spans.append(f"{z + length / 2:.2f}–{z + r['length'] - length / 2:.2f} m")
                z += r["length"]
            raise CaseError(f"centralizer[{k}].distance_from_bit", d,
                            "on a drill collar of the string: " + (", ".join(spans) or "the string has no collars")
                            + " from the bit")
        r = rows[host]
        if not r["od"] <= od <= hole_d + 1e-9:
            raise CaseError(f"centralizer[{k}].od", f"{od * 1e3:g} mm",
                            f"between the collar ({r['od'] * 1e3:g} mm) and the hole ({hole_d * 1e3:g} mm)")
        below = dict(r, length=lo - z)
        cent = dict(r, kind="stabilizer", name=f"{od * 1e3:g} mm centralizer", blade_od=od, length=length)
        above = dict(r, length=z + r["length"] - hi)
        rows[host:host + 1] = [x for x in (below, cent, above) if x["length"] > 1e-9]
    d = case.model_dump(by_alias=True, exclude_none=True)
    d["string"]["component"] = rows
    return case.replace(**{"string": d["string"]})


__all__ = ["with_centralizers", "CENTRALIZER_LENGTH"]
