"""The two FE analyses of a case: static equilibrium per load case, and modes / Campbell / critical speeds.

    from drillstring.case import load_case
    from drillstring.fem.analysis import static_analysis, modal_analysis
    case = load_case("examples/jinqian_511_7_h1/case.toml")
    st = static_analysis(case)                 # StaticResult: pick-up, slack-off, rotating, drilling …
    md = modal_analysis(case, n_modes=20)      # ModalResult about the rotating static state

Load cases are the shared ones of :mod:`drillstring.operations` (the soft string reads the
same): the WOB and TOB load the bit, the hook speed (+ up; the pipe's down-hole velocity is
``LoadCase.axial_speed`` = −hook speed) and rpm set the friction direction.
"""
from __future__ import annotations

import logging
import time

import numpy as np

from ..errors import CaseError
from ..operations import LoadCase, case_load_cases, rotating_case, rotating_rpm
from .build import FEOptions, bit_loads, fe_model
from .buckling import contact_springs
from ..plots.bha import bha_window
from .modal import campbell, critical_speeds, dof_labels, energy_share, negative_eigenvalues, solve_modes
from .model import FEModel
from .profiles import section_forces, stresses
from .results import ModalResult, StaticResult
from .static import StaticOptions, StaticState, kinematic_velocity, solve_static

log = logging.getLogger(__name__)

RPM = 2 * np.pi / 60


def default_load_cases(case) -> tuple[LoadCase, ...]:
    """The six standard load cases of the case (:func:`drillstring.operations.case_load_cases`)."""
    return case_load_cases(case)


def _solve_case(model: FEModel, lc: LoadCase, q0, options: StaticOptions) -> StaticState:
    model.set_loads(bit_loads(model, lc.wob, lc.tob))
    v = kinematic_velocity(model, lc.axial_speed, lc.rpm)    # + down-hole (operations' convention)
    return solve_static(model, v, q0=q0, options=options)


def bit_reaction(model: FEModel, st: StaticState, face_only: bool = False) -> np.ndarray:
    """Force of the hole and rock on the bit (N), hole frame at the bit [t, h, r]: the support
    reaction on the face node plus the loads applied there (the WOB is the rock's push), plus
    the wall contact (normal and friction) on the bit's other nodes (``model.bit_nodes``, e.g.
    the top of a full-gauge bit body), unless ``face_only``. A bit whose gauge touches above
    its face is held against tilting by a couple: the face reaction alone is then one half of it.
    (Node frames differ by less than the hole's turn over the bit's length, ~1e-4 rad: added as is.)"""
    b = 6 * (model.n_nodes - 1)
    f = st.reactions[b:b + 3] + model.loads_full[b:b + 3]
    others = [n for n in getattr(model, "bit_nodes", ()) if n != model.n_nodes - 1]
    if others and not face_only and model.contact is not None:
        fc = model.contact_force(st.q_full, st.v_kin)[0].reshape(-1, 6)
        f = f + fc[others, :3].sum(axis=0)
    return f


def _profiles(model: FEModel, st: StaticState):
    qn = st.q_full.reshape(-1, 6)
    fc, _, _, Fn = model.contact_force(st.q_full, st.v_kin)
    fcn = fc.reshape(-1, 6)
    normal = model.contact_normal(st.q_full, st.v_kin)
    n = qn[:, 1:3]
    rad = np.linalg.norm(n, axis=1)
    # friction = contact force less its normal part: axial drag and circumferential force
    nn = np.where(rad[:, None] > 0, n / np.maximum(rad, 1e-300)[:, None], 0.0)
    lat = fcn[:, 1:3] + normal[:, None] * nn
    fr = np.sqrt(fcn[:, 0] ** 2 + np.sum(lat**2, axis=1))
    clearance = np.zeros(model.n_nodes)
    if model.contact is not None:
        clearance[:] = np.nan
        clearance[model.contact_nodes] = model.contact_clearance
    sf = section_forces(model, st.q_full)
    ss = stresses(model, sf)
    node = {"offset_h": qn[:, 1], "offset_r": qn[:, 2], "radial_offset": rad, "clearance": clearance,
            "contact_force": normal, "friction_force": fr, "friction_torque": -fcn[:, 3]}
    elem = {"axial_force": sf["axial_force"], "torque": sf["torque"], "bending_moment": sf["bending_moment"],
            "bending_stress": ss["bending_stress"], "von_mises": ss["von_mises"]}
    return node, elem


def static_analysis(case, load_cases=None, options: FEOptions = FEOptions(),
                    static_options: StaticOptions = StaticOptions(), model=None):
    """Static equilibrium of each load case (default: the six standard ones). Returns a :class:`StaticResult`."""
    load_cases = default_load_cases(case) if load_cases is None else tuple(load_cases)
    if model is None:
        model, mesh, _ = fe_model(case, options=options)
    names, nodes, elems, hooks, torques, its, bits = [], [], [], [], [], [], []
    q = None                # each case from the soft-string guess (a neighbouring case's shape is no better start)
    t0 = time.perf_counter()
    for lc in load_cases:
        st = _solve_case(model, lc, q, static_options)
        n, e = _profiles(model, st)
        names.append(lc.name); nodes.append(n); elems.append(e)
        hooks.append(-st.reactions[0]); torques.append(st.reactions[3]); its.append(st.iterations)
        bits.append(bit_reaction(model, st))
        log.info("static %s: hook %.1f kN, torque %.2f kN·m, %d iterations", lc.name, hooks[-1] / 1e3,
                 torques[-1] / 1e3, st.iterations)
    stack = lambda ds: {k: np.stack([d[k] for d in ds]) for k in ds[0]}
    attrs = {"case": case.name, "nodes": model.n_nodes, "unknowns": model.n,
             "solve_seconds": time.perf_counter() - t0, "bha_top_md": float(bha_window(case.drillstring())[0])}
    return StaticResult(tuple(names), model.node_md, 0.5 * (model.node_md[:-1] + model.node_md[1:]),
                        stack(nodes), stack(elems), np.array(hooks), np.array(torques), np.array(its), attrs,
                        np.array(bits))


def modal_analysis(case, n_modes: int = 20, rpm=None, orders=(1.0,), about: str = "static",
                   options: FEOptions = FEOptions(), static_options: StaticOptions = StaticOptions()):
    """Modes about the rotating static state (axial force and contact springs from it), Campbell, critical speeds.

    ``rpm``: spin speeds (rev/min) of the Campbell diagram (default 0 to 2× the case's rpm, 9
    points); ``about``: 'static' (linearize about the rotating off-bottom equilibrium, or
    drilling when the case has a WOB) or 'unloaded' (no axial force, no contact).
    """
    if about not in ("static", "unloaded"):
        raise CaseError("modal.about", about, "'static' or 'unloaded'")
    for k in orders:
        if not k > 0:
            raise CaseError("modal.orders", k, "> 0 (multiples of the spin speed)")
    rpm_case = rotating_rpm(case) / RPM     # the case's, 60 rpm without one (operations)
    rpms = np.linspace(0.0, 2 * rpm_case, 9) if rpm is None else np.asarray(rpm, float)
    if np.any(rpms < 0):
        raise CaseError("modal.rpm", float(rpms.min()), ">= 0 rev/min")
    model, mesh, _ = fe_model(case, options=options)
    if about == "static":
        st = _solve_case(model, rotating_case(case), None, static_options)
        P = model.axial_forces(st.q_full)
        K = model.linear_stiffness(P, contact_springs(model, st.q_full))
    else:
        K = model.linear_stiffness()
    M = model.mass()
    G = model.gyroscopic_matrix()
    kinds, vi, wi = dof_labels(model)
    t0 = time.perf_counter()
    m0 = solve_modes(K, M, n_modes, G=G, spin=rpms[0] * RPM, dof_kind=kinds, v_idx=vi, w_idx=wi)
    t_modes = time.perf_counter() - t0
    unstable = solve_modes(K, M, n_modes, dof_kind=kinds).unstable if rpms[0] else m0.unstable
    # the modes asked for may miss a divergence mode: count K's negative eigenvalues exactly
    unstable = max(unstable, negative_eigenvalues(K))
    if unstable:
        log.warning("modal: %d mode(s) with ω² < 0 — the static state is past buckling; "
                    "the modes about it are not physical", unstable)
    cd = campbell(K, M, G, rpms * RPM, n_modes, dof_kind=kinds, v_idx=vi, w_idx=wi)
    crit = critical_speeds(cd, orders) if not unstable else []   # none from a state past buckling
    for c in crit:
        c["rpm"] = c.pop("spin") / RPM
        c["frequency_hz"] = c.pop("omega") / (2 * np.pi)
    # mode shapes at the first speed: |u|, |v|, |w|, |θx| per node, each mode scaled to 1
    full = np.zeros((model.n_nodes * 6, m0.omega.size), complex)
    full[model.free] = m0.shapes
    sh = np.abs(full.reshape(model.n_nodes, 6, -1)[:, [0, 1, 2, 3], :]).transpose(2, 0, 1)
    sh /= np.maximum(sh.reshape(sh.shape[0], -1).max(axis=1), 1e-300)[:, None, None]
    # share of each mode's kinetic energy in the BHA window (the figures' BHA panel)
    bha_top, _ = bha_window(case.drillstring())
    node_of_free = np.nonzero(model.free)[0] // 6
    in_bha = model.node_md[node_of_free] >= bha_top
    bha = energy_share(m0.shapes, M.diagonal(), in_bha)
    bha_modes = _bha_modes(K, M, in_bha, kinds)
    attrs = {"case": case.name, "about": about, "unknowns": model.n, "modes_seconds": t_modes,
             "orders": list(map(float, orders)), "unstable_modes": unstable, "physical": int(not unstable),
             "operating_rpm": float(rpm_case), "bha_top_md": float(bha_top)}
    # the Campbell sweep and the first-speed solve may keep different numbers of modes (modes
    # with ω² < 0 are dropped): store the modes both have
    k = min(cd.omega.shape[1], sh.shape[0])
    return ModalResult(rpms, cd.omega[:, :k] / (2 * np.pi), cd.kind[:, :k], cd.whirl[:, :k],
                       model.node_md, sh[:k], crit, attrs, bha_energy=bha[:k], mac=cd.mac[:, :k],
                       bha_modes=bha_modes)


def _bha_modes(K, M, in_bha, kinds, n: int = 8):
    """Modes of the BHA window alone, clamped at its top (its rows and columns of K and M).

    The string's lowest modes are drill-pipe modes, dense and far below the excitations the
    BHA sees (1× to blade pass); this is the usual BHA model: the assembly from the bit to
    1.5 BHA lengths above it, held at that section, with the static state's axial force and
    contact springs. Returns {"frequency" (Hz), "kind"} in frequency order, or None.
    """
    idx = np.nonzero(in_bha)[0]
    if idx.size < 4:
        return None
    Kb, Mb = K.tocsr()[idx][:, idx], M.tocsr()[idx][:, idx]
    try:
        m = solve_modes(Kb, Mb, min(n, idx.size - 2), dof_kind=np.asarray(kinds)[idx])
    except Exception as exc:   # noqa: BLE001 - an extra, never a reason to fail the analysis
        log.warning("modal: BHA modes not computed (%s)", exc)
        return None
    unstable = max(m.unstable, negative_eigenvalues(Kb))
    if unstable:   # the BHA alone is past buckling under its load: no modes to show as physical
        log.warning("modal: the BHA window clamped at its top is past buckling (%d mode(s) with ω² < 0); "
                    "no BHA modes given", unstable)
        return None
    return {"frequency": m.omega / (2 * np.pi), "kind": np.asarray(m.kind, str)}
