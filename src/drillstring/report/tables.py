"""Summary tables of the HTML report (rows of ``{header: value}``), in display units.

The same numbers the CLI prints, taken from the typed results; headers carry their unit.
"""
from __future__ import annotations

import numpy as np

from ..display_units import DisplayUnits
from ..operations import case_rpm

__all__ = ["case_rows", "hole_rows", "string_rows", "tnd_rows", "static_rows", "modal_rows",
           "critical_rows", "bha_rows", "transient_rows", "derived_warnings"]


def case_rows(case, u: DisplayUnits) -> list[dict]:
    """One row per headline property of the case: well, operation, mud, model."""
    traj, ds, op = case.trajectory(), case.drillstring(), case.operation
    rows = [
        ("TD (MD)", u.format(traj.td, "depth")),
        ("TVD at TD", u.format(traj.tvd[-1], "depth")),
        ("max inclination", u.format(traj.inc.max(), "angle", 2)),
        ("max DLS", u.format(traj.dls.max(), "dls", 2)),
        ("bit depth", u.format(ds.bit_md, "depth")),
        ("string length", u.format(ds.length, "depth")),
        ("WOB", u.format(op.wob, "force")),
        ("rotary speed", u.format(op.rpm, "rotary_speed", 0)),
        ("hook speed", u.format(op.hook_speed, "velocity", 2)),
        ("torque on bit", u.format(op.torque_on_bit, "torque", 2)),
        ("operation mode", op.mode),
        ("default friction (operation.friction)", f"{op.friction:g}"),
        ("mud density", u.format(case.mud.density, "density", 2)),
        ("model", case.model),
    ]
    return [{"quantity": k, "value": v} for k, v in rows]


def hole_rows(case, u: DisplayUnits) -> list[dict]:
    return [{"kind": s.kind, "name": s.name, u.label("top", "depth"): round(u(s.md_top, "depth"), 1),
             u.label("bottom", "depth"): round(u(s.md_bottom, "depth"), 1),
             u.label("diameter", "diameter"): round(u(s.diameter, "diameter"), 3),
             "friction": s.friction} for s in case.hole().sections]


def string_rows(case, u: DisplayUnits) -> list[dict]:
    rows = []
    for c in case.drillstring().components:
        rows.append({"kind": c.kind, "name": c.name, u.label("OD", "diameter"): round(u(c.od, "diameter"), 3),
                     u.label("ID", "diameter"): round(u(c.id, "diameter"), 3),
                     u.label("contact OD", "diameter"): round(u(c.contact_od, "diameter"), 3),
                     u.label("length", "length"): round(u(c.length, "length"), 2),
                     u.label("top MD", "depth"): round(u(c.md_top, "depth"), 1),
                     u.label("bottom MD", "depth"): round(u(c.md_bottom, "depth"), 1)})
    return rows


def tnd_rows(res, u: DisplayUnits) -> list[dict]:
    rows = []
    for r in res.summary_rows():
        rows.append({"load case": r["load_case"].replace("_", " "),
                     u.label("WOB", "force"): round(u(r["wob_N"], "force"), 2),
                     u.label("hook load", "force"): round(u(r["hook_load_N"], "force"), 2),
                     u.label("surface torque", "torque"): round(u(r["surface_torque_N_m"], "torque"), 2),
                     u.label("drag", "force"): round(u(r["drag_N"], "force"), 2),
                     u.label("sinusoidally buckled", "depth"): round(u(r["sinusoidal_buckled_m"], "depth"), 0),
                     u.label("helically buckled", "depth"): round(u(r["helical_buckled_m"], "depth"), 0),
                     "lock-up": "yes" if r["lockup"] else ""})
    return rows


def static_rows(st, u: DisplayUnits, soft=None) -> list[dict]:
    from .figures import node_tributary_length
    trib = np.maximum(node_tributary_length(st.node_md), 1e-12)
    rows = []
    for i, name in enumerate(st.load_cases):
        row = {"load case": name.replace("_", " "),
               u.label("FE hook load", "force"): round(u(st.hook_load[i], "force"), 2),
               u.label("FE surface torque", "torque"): round(u(st.surface_torque[i], "torque"), 2)}
        if soft is not None and name in soft.cases:
            row[u.label("soft-string hook load", "force")] = round(u(soft[name].hook_load, "force"), 2)
            row[u.label("soft-string torque", "torque")] = round(u(soft[name].surface_torque, "torque"), 2)
        row[u.label("max contact force per length", "force_per_length")] = round(
            u(float(np.max(st.node["contact_force"][i] / trib)), "force_per_length"), 1)
        row[u.label("max von Mises", "stress")] = round(u(float(st.elem["von_mises"][i].max()), "stress"), 2)
        rows.append(row)
    return rows


def modal_rows(md) -> list[dict]:
    bha = getattr(md, "bha_energy", None)
    rows = []
    for j in range(md.frequency.shape[1]):
        row = {"mode": j + 1, "kind": str(md.kind[0, j]),
               f"frequency at {md.rpm[0]:g} rpm (Hz)": round(float(md.frequency[0, j]), 4),
               f"frequency at {md.rpm[-1]:g} rpm (Hz)": round(float(md.frequency[-1, j]), 4),
               f"whirl at {md.rpm[-1]:g} rpm": str(md.whirl[-1, j])}
        if bha is not None:
            row["energy in the BHA (%)"] = round(100 * float(bha[j]), 1)
        rows.append(row)
    return rows


def bha_rows(md) -> list[dict]:
    """The BHA's own modes (clamped at the top of its window) and their critical speeds per order."""
    bha = getattr(md, "bha_modes", None)
    if bha is None:
        return []
    orders = [float(k) for k in np.atleast_1d(md.attrs.get("orders", 1.0))]
    return [{"BHA mode": i + 1, "kind": str(kd), "frequency (Hz)": round(float(f), 4),
             **{f"critical speed at {k:g}× (rpm)": round(60 * float(f) / k, 1) for k in orders}}
            for i, (f, kd) in enumerate(zip(bha["frequency"], bha["kind"]))]


def critical_rows(md) -> list[dict]:
    return [{"order": f"{c['order']:g}×", "critical speed (rpm)": round(float(c["rpm"]), 2),
             "frequency (Hz)": round(float(c["frequency_hz"]), 4), "mode": int(c["mode"]) + 1,
             "kind": c.get("kind", ""), "whirl": c.get("whirl", "")} for c in md.critical]


def transient_rows(ds, u: DisplayUnits, t_from: float) -> list[dict]:
    """Headline numbers of a transient run (after ``t_from``)."""
    t = ds["time"].values
    sel = t >= t_from - 1e-12
    rows = [("simulated time", f"{t[0]:.3f}–{t[-1]:.3f} s ({t.size} samples; statistics from {t_from:g} s)")]

    def stat(name, q, label):
        if name in ds:
            x = ds[name].values[sel]
            rows.append((label, f"mean {u(float(np.mean(x)), q):.2f}, min {u(float(np.min(x)), q):.2f}, "
                                f"max {u(float(np.max(x)), q):.2f} {u.unit(q)}"))

    stat("hook_load", "force", "hook load")
    stat("surface_torque", "torque", "surface torque")
    stat("wob", "force", "WOB")
    stat("tob", "torque", "TOB")
    stat("bit_spin", "rotary_speed", "bit spin")
    if "bit_spin" in ds:
        from ..transient.postprocess import stick_slip_severity
        rows.append(("bit stick-slip severity (max − min)/(2 mean)",
                     f"{stick_slip_severity(ds['bit_spin'].values[sel]):.3f}"))
    if "wob" in ds:
        rows.append(("bit off bottom (WOB ≤ 0)", f"{100 * float(np.mean(ds['wob'].values[sel] <= 0)):.1f} % of the time"))
    if "impacts" in ds:
        rows.append(("contact onsets (impacts) along the string", f"{int(np.nansum(ds['impacts'].values))}"))
    if "friction_force_mean" in ds:
        rows.append(("whole-string wall friction (sum of mean friction forces)",
                     u.format(float(np.nansum(ds["friction_force_mean"].values)), "force", 2)))
    return [{"quantity": k, "value": v} for k, v in rows]


def derived_warnings(case, u: DisplayUnits, tnd=None, modal=None, transient=None, t_from: float = 0.0) -> list[str]:
    """Warnings the report draws from the results themselves (beside the logged ones)."""
    out = []
    if tnd is not None:
        for r in tnd.summary_rows():
            name = r["load_case"].replace("_", " ")
            if r["lockup"]:
                out.append(f"T&D {name}: lock-up — the string cannot be pushed in or the WOB is not delivered")
            if r["helical_buckled_m"] > 0:
                out.append(f"T&D {name}: {u.format(r['helical_buckled_m'], 'depth', 0)} of the string helically buckled")
            elif r["sinusoidal_buckled_m"] > 0:
                out.append(f"T&D {name}: {u.format(r['sinusoidal_buckled_m'], 'depth', 0)} of the string "
                           "sinusoidally buckled")
    if modal is not None:
        n_unstable = int(modal.attrs.get("unstable_modes", 0) or 0)
        if n_unstable:
            out.append(f"modal: {n_unstable} mode(s) with ω² < 0 — the static state is past buckling; the modes and "
                       "critical speeds about it are not physical")
        rpm_op = case_rpm(case) * 60 / (2 * np.pi)
        for c in modal.critical:
            if rpm_op > 0 and abs(c["rpm"] - rpm_op) <= 0.1 * rpm_op:
                out.append(f"modal: critical speed {c['rpm']:.1f} rpm (order {c['order']:g}, mode {int(c['mode']) + 1}) "
                           f"within 10 % of the operating {rpm_op:g} rpm")
    if transient is not None and "bit_spin" in transient:
        from ..transient.postprocess import stick_slip_severity
        t = transient["time"].values
        sev = stick_slip_severity(transient["bit_spin"].values[t >= t_from - 1e-12])
        if np.isfinite(sev) and sev >= 1.0:
            out.append(f"transient: severe stick-slip at the bit (severity {sev:.2f} ≥ 1: the bit stops)")
    return out
