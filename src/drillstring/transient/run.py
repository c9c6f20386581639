"""The transient driver: static equilibrium, then time integration with streamed results.

::

    from drillstring.transient import run_transient
    path = run_transient(case, "out/run.nc", progress=print)

1. :func:`prepare` validates ``case.simulation``, meshes the string, builds the static model
   (top held, WOB and the steady torque on bit applied at the bit, wall friction from the
   run's motion) and solves its equilibrium, then builds the transient model (top condition,
   top drive, bit–rock law, Rayleigh damping) and maps the static state onto it. A run that
   starts in steady motion (``top_drive.start_rotating``, a hook speed without ramp) starts with
   the rigid-body velocity of that motion, so it starts near its steady state.
2. :func:`run_transient` integrates with fixed requested steps (the generalized-α solver
   subdivides a step it cannot converge and grows back), hands each accepted step to the
   stateful terms (the RGD history), accumulates the profiles along MD every step, writes
   monitor samples, snapshots and checkpoints at their intervals, and reports progress
   (simulated time, real-time factor, Newton iterations per step) to a callback.

At a checkpoint the factorization cache is dropped (the next step refactorizes), both in a
run that goes on and in one resumed from it, so a resumed run repeats the uninterrupted one.
"""
from __future__ import annotations

import json
import logging
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable

import numpy as np
from numba import njit

from .. import __version__
from ..errors import CaseError, ConvergenceError
from ..fem import static as fem_static
from ..integrators import CentralDifference, GeneralizedAlpha, NewtonOptions
from ..integrators.base import IntegratorState
from .bitrock import RateIndependentBit, RGDBit, weakening
from ..fem.build import sections_of, wall_contact_of
from ..fem.model import FEModel
from .build import TopBottom, mesh_of, monitor_nodes, point_masses_top, supports_of
from .output import MONITOR, TIME_VARS, ResultWriter, checkpoint_path, load_checkpoint, save_checkpoint
from .problem import FEProblem
from .spec import SimulationSpec, simulation_spec
from .static import solve_static
from .topdrive import PITopDrive, ramp_motion

log = logging.getLogger(__name__)
G_ACC = 9.80665


@dataclass
class Prepared:
    """Everything a run needs, built by :func:`prepare`."""

    case: object
    spec: SimulationSpec
    mesh: object
    model: object
    static_model: object
    problem: FEProblem
    solver: object
    bit: object
    top_drive: object
    monitors: np.ndarray
    labels: list
    q0: np.ndarray
    v0: np.ndarray
    info: dict = field(default_factory=dict)

    @property
    def terms(self):
        return [t for t in (self.bit, self.top_drive) if t is not None]


def _solver(spec: SimulationSpec):
    newton = NewtonOptions(max_iter=spec.newton_max_iter, rtol_q=spec.newton_tol * 1e-2, atol_q=1e-10,
                           rtol_r=spec.newton_tol, atol_r=1e-6)
    # the string's motion is smooth at the run's steps: an extrapolated Newton start saves iterations
    opts = dict(newton=newton, predictor="extrapolated")
    if spec.integrator == "generalized_alpha":
        return GeneralizedAlpha.chung_hulbert(spec.rho_inf, **opts)
    if spec.integrator == "newmark":
        return GeneralizedAlpha.newmark(**opts)
    if spec.integrator == "hht":
        return GeneralizedAlpha.hht(rho_inf=spec.rho_inf, **opts)
    return CentralDifference(safety=0.9, check_stability=True)


def prepare(case, spec: SimulationSpec | None = None, duration: float | None = None) -> Prepared:
    """Validate, mesh, solve the static state and build the transient model (module docstring)."""
    spec = simulation_spec(case) if spec is None else spec
    if duration is not None:
        if not duration > 0:
            raise CaseError("simulation.duration", duration, "> 0 s")
        spec = spec.model_copy(update={"duration": float(duration)})
    mesh = mesh_of(case)
    nn = mesh.n_nodes
    td = spec.top_drive
    omega = case.operation.rpm if td.rpm is None else td.rpm
    omega0 = omega if td.start_rotating else 0.0
    v_hook = spec.hook_velocity
    v_hook0 = v_hook if spec.axial.speed_ramp_time == 0 else 0.0
    drilling = spec.run == "drilling" and spec.bit.law != "none"
    wob = (case.operation.wob if spec.wob is None else spec.wob) if drilling else 0.0
    bitc = case.drillstring().bit
    radius = 0.5 * (bitc.od if bitc is not None else case.hole().sections[-1].diameter)

    sec = sections_of(case, mesh, spec.unbalance)
    contact = wall_contact_of(mesh, v_reg=spec.friction_v_reg, delta_s=None,  # sharp onset
                              static_ratio=spec.friction_static_ratio, stribeck_speed=spec.friction_stribeck_speed)
    b = spec.bit
    bit = None
    tob0 = 0.0
    if drilling and b.law == "rate_independent":
        tob0 = b.mu_bit * radius * wob * weakening(omega0, b.weakening_ratio, b.omega_c, b.omega_reg)[0]
    elif drilling and b.law == "rgd":
        bit = RGDBit(nn, b.blades, radius, b.epsilon, b.zeta, b.sigma, b.wear_flat, b.mu_gamma, b.omega_reg,
                     b.d_smooth, b.history, spec.dt)
        depth0 = bit.depth_for(wob)
        tob0 = bit.wob_tob(depth0, omega0)[1]
    lumped = spec.integrator == "central_difference"

    # ---- static equilibrium: top held, bit loaded, friction from the run's motion -------------
    st = FEModel(mesh.node_xyz, mesh.node_frames, sec,
                  supports_of(nn, TopBottom("fixed", "fixed", wob=wob, tob=tob0)),
                  contact=contact, node_md=mesh.node_md, lumped=lumped)
    v_kin = np.zeros(6 * nn)
    v_kin[0::6] = v_hook0
    v_kin[3::6] = omega0
    try:   # the FE engineer's solver (soft-string first guess, fast); ours as the fallback
        q_s = fem_static.solve_static(st, v_kin).q
    except ConvergenceError as exc:
        log.warning("fem.static failed (%s); trying the spring-continuation solver", exc)
        q_s = solve_static(st, v_kin)
    qf_s, _, _ = st.expand(q_s)
    fint, _, _ = st.internal_force(qf_s)
    fc = st.contact_force(qf_s, v_kin)[0]
    reac = fint - st.gravity_full - st.loads_full - fc
    hook_static = -reac[0]
    torque_static = reac[3]

    # ---- transient model --------------------------------------------------------------------
    top_axial = spec.top_axial
    hook_load = hook_static if spec.axial.hook_load is None else spec.axial.hook_load
    if top_axial == "hook_load":
        tb_ax = dict(top_axial="load", hook_load=hook_load)
    else:
        tb_ax = dict(top_axial="prescribed", axial_motion=ramp_motion(v_hook0, v_hook, spec.axial.speed_ramp_time))
    pms = []
    topdrive = None
    if td.model == "imposed":
        tb_to = dict(top_torsion="prescribed", spin_motion=ramp_motion(omega0, omega, td.ramp_time))
    else:
        tb_to = dict(top_torsion="free")
        pms = point_masses_top(td.inertia)
        topdrive = PITopDrive(nn, omega0, omega, td.ramp_time, td.kp, td.ki, td.torque_limit, tau0=torque_static)
    if drilling and b.law == "rate_independent":
        delta0 = RateIndependentBit.penetration_for(wob, b.rock_stiffness, b.contact_smoothing)
        bit = RateIndependentBit(nn, b.rock_stiffness, b.rock_damping, b.rop, qf_s[6 * (nn - 1)] - delta0,
                                 b.mu_bit, radius, b.weakening_ratio, b.omega_c, b.omega_reg, b.contact_smoothing)
    elif bit is not None:
        bit.seed_history(0.0, qf_s[6 * (nn - 1)], qf_s[6 * (nn - 1) + 3], omega0, depth0)
    terms = [t for t in (bit, topdrive) if t is not None]
    model = FEModel(mesh.node_xyz, mesh.node_frames, sec, supports_of(nn, TopBottom(**tb_ax, **tb_to)),
                     contact=contact, node_md=mesh.node_md, point_masses=pms,
                     rayleigh=(spec.damping.alpha, spec.damping.beta), extra_terms=terms, lumped=lumped)
    q0 = qf_s[model.free]
    v0 = v_kin[model.free]
    problem = FEProblem(model)
    solver = _solver(spec)
    if isinstance(solver, CentralDifference):
        h0 = solver.stable_step(problem, 0.0, q0, v0)
        # Rayleigh damping shrinks the explicit limit: h ≤ (2/ω)(√(1 + ξ²) − ξ), ξ = α/(2ω) + βω/2
        w = 2.0 / h0
        xi = spec.damping.alpha / (2 * w) + spec.damping.beta * w / 2
        h = h0 * (np.sqrt(1.0 + xi * xi) - xi)
        if spec.dt > solver.safety * h:
            raise CaseError("simulation.dt", spec.dt,
                            f"<= {solver.safety * h:.3g} s for the central-difference integrator "
                            f"({solver.safety} × its stability limit {h:.3g} s: 2/ω_max = {h0:.3g} s, "
                            f"reduced by the Rayleigh damping ξ = {xi:.3g} at ω_max); use a smaller dt, "
                            "less damping.beta or integrator = 'generalized_alpha'")
    mon, labels = monitor_nodes(mesh, spec)
    info = {"hook_load_static": float(hook_static), "surface_torque_static": float(torque_static),
            "wob_target": float(wob), "tob_static": float(tob0), "omega": float(omega),
            "hook_velocity": float(v_hook), "bit_radius": float(radius), "n_dof": int(model.n),
            "n_nodes": int(nn), "top_axial": top_axial}
    log.info("prepared: %d nodes, %d unknowns; static hook load %.1f kN, surface torque %.2f kN·m",
             nn, model.n, hook_static / 1e3, torque_static / 1e3)
    return Prepared(case, spec, mesh, model, st, problem, solver, bit, topdrive, mon, labels, q0, v0, info)


# rows of :func:`_monitor_rows`, in order
MONITOR_ROWS = tuple(MONITOR)


@njit(cache=True)
def _monitor_rows(qf, vf, af, mon, Fn, Ff, Tf, P, T, Mb, A, c, I, J):
    """The monitor quantities (rows in MONITOR_ROWS order, one column per monitor node) in one pass.

    Whirl from the lateral displacement (v, w); its direction relative to the spin's sense
    (+1 forward, −1 backward, 0 below 0.1 rad/s); radial and tangential accelerations in the
    whirl frame; von Mises stress at the outer fibre from tension, bending and torque.
    """
    out = np.empty((len(MONITOR_ROWS), mon.size))
    for i in range(mon.size):
        n = mon[i]
        b = 6 * n
        v, w = qf[b + 1], qf[b + 2]
        r = np.hypot(v, w)
        ang = np.arctan2(w, v)
        wspeed = (v * vf[b + 2] - w * vf[b + 1]) / (r * r + 1e-12)
        spin = vf[b + 3]
        wsig = -wspeed if spin < 0.0 else wspeed
        co, si = np.cos(ang), np.sin(ang)
        sig = abs(P[i]) / A[i] + Mb[i] * c[i] / I[i]
        tau = abs(T[i]) * c[i] / J[i]
        out[0, i] = qf[b]
        out[1, i] = v
        out[2, i] = w
        out[3, i] = r
        out[4, i] = ang
        out[5, i] = wspeed
        out[6, i] = 0.0 if abs(wsig) < 0.1 else np.sign(wsig)
        out[7, i] = spin
        out[8, i] = (co * af[b + 1] + si * af[b + 2]) / G_ACC
        out[9, i] = (-si * af[b + 1] + co * af[b + 2]) / G_ACC
        out[10, i] = af[b] / G_ACC
        out[11, i] = Fn[n]
        out[12, i] = Ff[n]
        out[13, i] = Tf[n]
        out[14, i] = P[i]
        out[15, i] = T[i]
        out[16, i] = np.sqrt(sig * sig + 3.0 * tau * tau)
    return out


@njit(cache=True)
def _end_forces(qf, dofs, T, K0, off, feq, P, Tq, Mb):
    """Tension, torque (+ drive torque carried down-hole) and bending moment of a few elements:
    rows 6, 9, 10, 11 of K₀ (T q_e + offset) − f_eq (see FEModel.end_force_operator)."""
    d = np.empty(12)
    for k in range(dofs.shape[0]):
        for i in range(12):
            s = off[k, i]
            for j in range(12):
                s += T[k, i, j] * qf[dofs[k, j]]
            d[i] = s
        r = np.empty(4)
        for m, i in enumerate((6, 9, 10, 11)):
            s = -feq[k, i]
            for j in range(12):
                s += K0[k, i, j] * d[j]
            r[m] = s
        P[k] = r[0]
        Tq[k] = -r[1]
        Mb[k] = np.hypot(r[2], r[3])


@njit(cache=True)
def _fill_row(row, t, qf, vf, af, mon, Fn, Ff, Tf, P, T, Mb, top, sel, A, c, I, J, axial_top, extra):
    """A sample row in place: time, the series of :data:`~.output.SERIES` (their order), then the
    monitor block (rows of :func:`_monitor_rows`, flattened row by row)."""
    nn = qf.shape[0] // 6
    bitu = 6 * (nn - 1)
    h = 0.0
    for j in range(12):
        h += axial_top[j] * qf[j]
    row[0] = t
    row[1] = h                    # hook_load
    row[2] = T[top]               # surface_torque
    row[3] = extra[0]             # top_drive_torque
    row[4] = extra[1]             # wob
    row[5] = extra[2]             # tob
    row[6] = vf[bitu + 3]         # bit_spin
    row[7] = vf[3]                # top_spin
    row[8] = vf[bitu]             # bit_axial_velocity
    row[9] = qf[0]                # hook_position
    row[10] = extra[3]            # newton_iterations
    row[11] = extra[4]            # substeps
    m = _monitor_rows(qf, vf, af, mon, Fn, Ff, Tf, P[sel], T[sel], Mb[sel], A, c, I, J)
    o = 12
    for i in range(m.shape[0]):
        for k in range(m.shape[1]):
            row[o] = m[i, k]
            o += 1


@njit(cache=True)
def _scatter_contact(fc, fn, idx, has_radius, radius, Fn, Ff, Tf):
    """F_n, |friction force| (axial and tangential parts) and friction torque at the contact nodes
    (zero elsewhere)."""
    Fn[:] = 0.0
    Ff[:] = 0.0
    Tf[:] = 0.0
    for k in range(idx.size):
        i = idx[k]
        Fn[i] = fn[k]
        Ff[i] = np.hypot(fc[k, 0], fc[k, 3] / radius[k] if has_radius[k] else 0.0)
        Tf[i] = -fc[k, 3]


@njit(cache=True)
def _accumulate(Fn, Ff, Tf, sum_fn, max_fn, sum_ff, max_ff, sum_tf, max_tf, impacts, in_contact):
    """Add one step to the profiles in place; a contact onset counts as an impact."""
    for i in range(Fn.size):
        on = Fn[i] > 0.0
        if on and in_contact[i] == 0.0:
            impacts[i] += 1.0
        in_contact[i] = 1.0 if on else 0.0
        sum_fn[i] += Fn[i]
        sum_ff[i] += Ff[i]
        sum_tf[i] += abs(Tf[i])
        max_fn[i] = max(max_fn[i], Fn[i])
        max_ff[i] = max(max_ff[i], Ff[i])
        max_tf[i] = max(max_tf[i], abs(Tf[i]))


@njit(cache=True)
def _scatter_accumulate(fc, fn, idx, has_radius, radius, Fn, Ff, Tf, sum_fn, max_fn, sum_ff, max_ff, sum_tf, max_tf,
                        impacts, in_contact):
    """:func:`_scatter_contact` then :func:`_accumulate`."""
    _scatter_contact(fc, fn, idx, has_radius, radius, Fn, Ff, Tf)
    _accumulate(Fn, Ff, Tf, sum_fn, max_fn, sum_ff, max_ff, sum_tf, max_tf, impacts, in_contact)


class Observer:
    """Derived quantities from a full state: monitors, snapshots, profiles (compiled per-node loops).

    Uses the FE model's public API only (``contact_node_forces``, ``element_end_forces``,
    ``axial_row``, ``contact``) and the mesh's section properties. A sample is taken every step
    by default, so it evaluates the monitored elements only.
    """

    def __init__(self, prep: Prepared):
        m = prep.model
        self.m = m
        self.mesh = prep.mesh
        self.mon = prep.monitors
        nn = m.n_nodes
        self.nn = nn
        self.idx = m.contact_nodes
        if m.contact is not None:
            R = (np.asarray(m.contact.radius, float) * np.ones(nn))[self.idx]
            self.has_radius, self.radius = R > 0, np.where(R > 0, R, 1.0)
        # element above each node (element 0 for the top node)
        self.elem_above = np.maximum(np.arange(nn) - 1, 0)
        e = self.elem_above[self.mon]
        el = prep.mesh.elem
        # elements a sample needs: the monitors' and the top one (surface torque), once each
        self.sample_elems, inv = np.unique(np.concatenate([[0], e]), return_inverse=True)
        self.sample_top, self.sample_mon = inv[0], inv[1:]
        # compiled end forces of the sampled elements (None with a bent housing among them)
        self._ef = m.end_force_operator(self.sample_elems)
        self._P, self._T, self._M = (np.empty(self.sample_elems.size) for _ in range(3))
        self._axial_top = np.ascontiguousarray(m.axial_row[0], float)
        self._row = np.empty(len(TIME_VARS) + len(MONITOR_ROWS) * self.mon.size)
        self.mon_c = el.od[e] / 2
        self.mon_A, self.mon_I, self.mon_J = el.area[e], el.inertia[e], el.polar[e]
        self._contact = (np.zeros(nn), np.zeros(nn), np.zeros(nn))
        self.prof_start = prep.spec.output.profile_start
        self.reset_profiles()
        md = prep.mesh.node_md
        trib = np.zeros(nn)
        trib[:-1] += 0.5 * np.diff(md)
        trib[1:] += 0.5 * np.diff(md)
        self.ltrib = trib

    def reset_profiles(self):
        nn = self.nn
        self.p = {"sum_fn": np.zeros(nn), "max_fn": np.zeros(nn), "sum_ff": np.zeros(nn), "max_ff": np.zeros(nn),
                  "sum_tf": np.zeros(nn), "max_tf": np.zeros(nn), "impacts": np.zeros(nn),
                  "in_contact": np.zeros(nn), "n": np.zeros(1)}

    def contact(self, qf, vf):
        """F_n, |friction force|, resisting friction torque at every node (the observer's
        buffers: valid until the next call)."""
        Fn, Ff, Tf = self._contact
        if self.idx.size == 0:
            return Fn, Ff, Tf
        fc, fn = self.m.contact_node_forces(qf, vf, copy=False)
        _scatter_contact(fc, fn, self.idx, self.has_radius, self.radius, Fn, Ff, Tf)
        return Fn, Ff, Tf

    def _in_profiles(self, t):
        return t >= self.prof_start - 1e-12

    def update_profiles(self, t, contact):
        if not self._in_profiles(t):
            return
        p = self.p
        _accumulate(*contact, p["sum_fn"], p["max_fn"], p["sum_ff"], p["max_ff"], p["sum_tf"], p["max_tf"],
                    p["impacts"], p["in_contact"])
        p["n"] += 1

    def observe(self, t, qf, vf):
        """The contact at an accepted state, added to the profiles: :meth:`contact` then
        :meth:`update_profiles`, in one compiled call."""
        if self.idx.size == 0 or not self._in_profiles(t):
            con = self.contact(qf, vf)
            self.update_profiles(t, con)
            return con
        fc, fn = self.m.contact_node_forces(qf, vf, copy=False)
        Fn, Ff, Tf = self._contact
        p = self.p
        _scatter_accumulate(fc, fn, self.idx, self.has_radius, self.radius, Fn, Ff, Tf, p["sum_fn"], p["max_fn"],
                            p["sum_ff"], p["max_ff"], p["sum_tf"], p["max_tf"], p["impacts"], p["in_contact"])
        p["n"] += 1
        return Fn, Ff, Tf

    def profiles(self):
        p = self.p
        n = max(p["n"][0], 1.0)
        return {"contact_force_mean": p["sum_fn"] / n, "contact_force_max": p["max_fn"],
                "friction_force_mean": p["sum_ff"] / n, "friction_force_max": p["max_ff"],
                "friction_torque_mean": p["sum_tf"] / n, "friction_torque_max": p["max_tf"],
                "impacts": p["impacts"], "impacts_per_m": p["impacts"] / self.ltrib}

    def element_forces(self, qf, elems=None):
        """Tension, torque and bending moment (N, N·m) of the elements (all by default).

        Torque positive when the upper end leads (the string carries drive torque down-hole):
        the element's end force at its lower node is −T about the chord axis.
        """
        s = self.m.element_end_forces(qf, elements=elems)
        return s[:, 6], -s[:, 9], np.hypot(s[:, 10], s[:, 11])

    def sample_row(self, t, qf, vf, af, contact, extra):
        """One row of the results file's time group (layout :data:`~.output.TIME_VARS`, then the
        monitor quantities in :data:`MONITOR_ROWS` order, one block of monitor nodes each).

        ``extra``: (top-drive torque, WOB, TOB, Newton iterations, substeps) of the step.
        """
        Fn, Ff, Tf = contact
        if self._ef is not None:
            _end_forces(qf, *self._ef, self._P, self._T, self._M)
            Pall, Tall, Mall = self._P, self._T, self._M
        else:
            Pall, Tall, Mall = self.element_forces(qf, self.sample_elems)
        row = self._row
        _fill_row(row, t, qf, vf, af, self.mon, Fn, Ff, Tf, Pall, Tall, Mall, self.sample_top, self.sample_mon,
                  self.mon_A, self.mon_c, self.mon_I, self.mon_J, self._axial_top, np.asarray(extra, float))
        return row

    def snapshot(self, t, qf, vf, contact):
        qn, vn = qf.reshape(-1, 6), vf.reshape(-1, 6)
        P, T, _ = self.element_forces(qf, self.elem_above)
        return {"snapshot_time": t, "snap_u": qn[:, 0], "snap_v": qn[:, 1], "snap_w": qn[:, 2],
                "snap_spin": vn[:, 3], "snap_contact_force": contact[0], "snap_axial_force": P, "snap_torque": T}


def _attrs(prep: Prepared) -> dict:
    case = prep.case
    return {"title": f"drillstring transient run: {case.name}",
            "drillstring_version": __version__,
            "case_json": case.model_dump_json(by_alias=True),
            "simulation_json": prep.spec.model_dump_json(),
            "prepare_json": json.dumps(prep.info),
            "units_convention": "SI (m, kg, s, N, Pa, rad); accelerations in g = 9.80665 m/s2",
            "frame_convention": ("node frames fixed in space: t down-hole tangent, h high side, r = t x h; "
                                 "displacements relative to the hole axis; spin positive clockwise seen from above"),
            "source": case.source}


def _intervals(spec: SimulationSpec):
    dt = spec.dt
    k_mon = max(1, int(round(spec.output.monitor_interval / dt)))
    k_snap = max(1, int(round(spec.output.snapshot_interval / dt)))
    k_ck = max(1, int(round(spec.output.checkpoint_interval / dt)))
    return k_mon, k_snap, k_ck


def run_transient(case, out, *, resume: bool = False, duration: float | None = None,
                  progress: Callable[[dict], None] | None = None, max_steps: int | None = None,
                  prepared: Prepared | None = None) -> Path:
    """Run the transient simulation of ``case`` into the results file ``out`` (netCDF).

    ``resume``: continue from the checkpoint next to ``out``. ``duration`` overrides
    ``simulation.duration``. ``max_steps`` stops after that many steps in this call (the
    file and the checkpoint stay resumable; used by tests to interrupt a run). ``progress`` is
    called about twice a second with a dict: t, t_end, steps, rtf (simulated/wall time),
    newton_per_step, rejected.
    """
    out = Path(out)
    prep = prepared if prepared is not None else prepare(case, duration=duration)
    spec = prep.spec
    dt = spec.dt
    n_steps = int(round(spec.duration / dt))
    k_mon, k_snap, k_ck = _intervals(spec)
    model, solver, problem = prep.model, prep.solver, prep.problem
    obs = Observer(prep)
    stats = np.zeros(3)    # newton iterations, rejected substeps, factorizations
    if resume:
        if not checkpoint_path(out).exists() or not out.exists():
            raise CaseError("--resume", str(out), "no checkpoint next to the results file; run without --resume")
        ck = load_checkpoint(out)
        k0 = int(ck["step"])
        state = IntegratorState.from_checkpoint(ck["state"])
        for term, key in ((prep.bit, "bit"), (prep.top_drive, "top_drive")):
            if term is not None and key in ck:
                term.load_state(ck[key])
        for k in obs.p:
            obs.p[k] = np.asarray(ck["profiles"][k], float).reshape(obs.p[k].shape)
        stats = np.asarray(ck["stats"], float)
        writer = ResultWriter(out, resume_counts=(ck["n_time"], ck["n_snap"]), flush_every=spec.output.flush_every)
        if isinstance(solver, CentralDifference):
            state = replace(state, h=solver.stable_step(problem, state.t, state.q, state.v))
        log.info("resuming at t = %.4f s (step %d)", state.t, k0)
    else:
        k0 = 0
        state = solver.init(problem, 0.0, prep.q0, prep.v0)
        writer = ResultWriter(out, attrs=_attrs(prep), node_md=prep.mesh.node_md, monitor_nodes=prep.monitors,
                              monitor_md=prep.mesh.node_md[prep.monitors], monitor_labels=prep.labels,
                              flush_every=spec.output.flush_every)
        qf, vf, af = model.expand(state.q, state.t, state.v)
        af[model.free] = state.a
        con = obs.contact(qf, vf)
        writer.add_row(obs.sample_row(state.t, qf, vf, af, con, _extra(prep, 0, 1)))
        writer.add_snapshot(obs.snapshot(state.t, qf, vf, con))

    def do_checkpoint(k, state):
        writer.write_profiles(obs.profiles())
        writer.flush()
        data = {"step": k, "state": state.checkpoint(), "profiles": obs.p, "stats": stats,
                "n_time": writer.n_time, "n_snap": writer.n_snap}
        for term, key in ((prep.bit, "bit"), (prep.top_drive, "top_drive")):
            if term is not None:
                data[key] = term.state_dict()
        save_checkpoint(out, data)

    wall0 = time.perf_counter()
    last_report = wall0
    t_start = state.t
    k = k0
    complete = False
    try:
        while k < n_steps:
            if max_steps is not None and k - k0 >= max_steps:
                break
            state, status = solver.step(problem, state, dt)
            if not math.isfinite(state.q.dot(state.q) + state.v.dot(state.v)):   # any NaN/inf (or overflow)
                raise ConvergenceError(f"the state became non-finite at t = {state.t:.6g} s "
                                       f"({spec.integrator}; an explicit run needs a smaller dt)")
            k += 1
            stats += (status.n_iter, status.n_rejected, status.n_factorizations)
            qf, vf, af = problem.full_state(state.t, state.q, state.v, state.a)
            for term in prep.terms:
                term.force_entries(state.t, qf, vf)   # its ``last`` (W, T; τ) at the accepted state
                term.commit(state.t, qf, vf)
            con = obs.observe(state.t, qf, vf)
            if k % k_mon == 0:
                writer.add_row(obs.sample_row(state.t, qf, vf, af, con, _extra(prep, status.n_iter, status.n_substeps)))
            if k % k_snap == 0:
                writer.add_snapshot(obs.snapshot(state.t, qf, vf, con))
            if k % k_ck == 0 or k == n_steps:
                do_checkpoint(k, state)
                state = replace(state, cache=None)
            now = time.perf_counter()
            if progress is not None and (now - last_report > 0.5 or k == n_steps):
                last_report = now
                done = k - k0
                progress({"t": state.t, "t_end": n_steps * dt, "steps": k, "n_steps": n_steps,
                          "rtf": (state.t - t_start) / max(now - wall0, 1e-9),
                          "newton_per_step": stats[0] / max(k, 1), "rejected": int(stats[1]),
                          "wall": now - wall0, "steps_this_call": done})
        complete = k >= n_steps
    except ConvergenceError as exc:
        writer.close(complete=False)
        raise ConvergenceError(
            f"run stopped at t = {state.t:.4f} s: {exc}. The results so far are kept in {out}; "
            f"to continue from its last checkpoint (e.g. after reducing simulation.dt), run "
            f"`drillstring run CASE --out {out} --resume`") from exc
    except KeyboardInterrupt:
        writer.close(complete=False)  # keep what was computed; the checkpoint makes it resumable
        log.warning("run interrupted at t = %.4f s; continue with `drillstring run CASE --out %s --resume`",
                    state.t, out)
        raise
    wall = time.perf_counter() - wall0
    summary = {"wall_time_s": wall, "steps": k, "newton_iterations": float(stats[0]),
               "rejected_substeps": float(stats[1]), "factorizations": float(stats[2]),
               "real_time_factor": (state.t - t_start) / max(wall, 1e-9)}
    writer.write_profiles(obs.profiles(), {"run_summary_json": json.dumps(summary)})
    writer.close(complete=complete)
    log.info("run %s: t = %.3f s, %d steps, %.2f Newton/step, %.2fx real time",
             "complete" if complete else "interrupted", state.t, k, stats[0] / max(k, 1),
             summary["real_time_factor"])
    return out


def _extra(prep: Prepared, n_iter, n_sub):
    """(top-drive torque, WOB, TOB, Newton iterations, substeps) of a step, for a sample row."""
    W, T = prep.bit.last if prep.bit is not None else (0.0, 0.0)
    tau = prep.top_drive.last if prep.top_drive is not None else 0.0
    return (tau, W, T, float(n_iter), float(n_sub))


__all__ = ["prepare", "run_transient", "Prepared", "Observer"]
