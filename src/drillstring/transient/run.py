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
   stateful terms (the RGD history) and then to the observers (:mod:`.observe`: monitors,
   snapshots, profiles and any the caller adds), which write their own variables; it writes
   checkpoints at their interval and reports progress (simulated time, real-time factor,
   Newton iterations per step) to a callback.

At a checkpoint the factorization cache is dropped (the next step refactorizes), both in a
run that goes on and in one resumed from it, so a resumed run repeats the uninterrupted one.
A signal (SIGTERM / SIGINT) stops the run after its step or batch with a checkpoint there,
between the regular ones: the uninterrupted run goes on from that step with the cache (the kept
factorization, M a, the predictor's previous acceleration), so that checkpoint carries the
cache and the resumed run restores it, and takes the same iterations, bit for bit.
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

from .. import __version__
from ..errors import CaseError, ConvergenceError
from ..fem import static as fem_static
from ..integrators import CentralDifference, GeneralizedAlpha, NewtonOptions
from ..integrators.base import IntegratorState
from .bitrock import RateIndependentBit, weakening
from ..fem.build import bends_of, sections_of, wall_contact_of
from ..fem.model import FEModel
from .build import RotorBit, TopBottom, rgd_bit_of, mesh_of, monitor_nodes, point_masses_top, rotor_speed_of, supports_of
from .observe import Observer, Observers, default_observers
from .observe import _end_forces  # noqa: F401 (tests/fem reach the sampler here)
from .output import (ResultWriter, StoreError, checkpoint_path, load_checkpoint, read_manifest, save_checkpoint,
                     store_path)
from .resume import RunInterrupted, StateLimitError, StopSignals, check_in_hole, check_same_run, identity
from .fused import batch_stepper
from .problem import FEProblem
from .spec import SimulationSpec, simulation_spec
from .static import solve_static
from .topdrive import PITopDrive, ramp_motion

log = logging.getLogger(__name__)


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
    from ..operations import transient_operation   # WOB, rpm, hook speeds and their signs: one module
    op = transient_operation(case, spec)
    omega, omega0, v_hook, v_hook0, drilling, wob = op.omega, op.omega0, op.v_hook, op.v_hook0, op.drilling, op.wob
    from .travel import warn_long_travel   # issue 17: the hook load drifts past ~0.003 rad / κ_max of travel
    warn_long_travel(mesh, spec)
    bitc = case.drillstring().bit
    radius = 0.5 * (bitc.od if bitc is not None else case.hole().sections[-1].diameter)

    sec = sections_of(case, mesh, spec.unbalance)
    contact = wall_contact_of(mesh, v_reg=spec.friction_v_reg, delta_s=None,  # sharp onset
                              static_ratio=spec.friction_static_ratio, stribeck_speed=spec.friction_stribeck_speed,
                              laws=[h.contact_law for h in case.hole_sections])
    b = spec.bit
    bit = None
    tob0 = 0.0
    rotor = rotor_speed_of(case)      # a motor turns the bit faster than the string (0 without one)
    if drilling and b.law == "rate_independent":
        tob0 = b.mu_bit * radius * wob * weakening(omega0 + rotor, b.weakening_ratio, b.omega_c, b.omega_reg)[0]
    elif drilling and b.law == "rgd":
        bit = rgd_bit_of(nn, b, radius, spec.dt, rotor)     # RotorRGDBit with a motor: the total angle
        depth0 = bit.depth_for(wob)
        tob0 = bit.wob_tob(depth0, omega0)[1]
    lumped = spec.integrator == "central_difference"

    # ---- static equilibrium: top held, bit loaded, friction from the run's motion -------------
    bends = bends_of(case, mesh)      # a bent housing turns with its node's spin (the housing's)
    st = FEModel(mesh.node_xyz, mesh.node_frames, sec,
                  supports_of(nn, TopBottom("fixed", "fixed", wob=wob, tob=tob0)),
                  contact=contact, node_md=mesh.node_md, lumped=lumped, bends=bends)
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
        args = (nn, b.rock_stiffness, b.rock_damping, b.rop, qf_s[6 * (nn - 1)] - delta0,
                b.mu_bit, radius, b.weakening_ratio, b.omega_c, b.omega_reg, b.contact_smoothing)
        bit = RotorBit(*args, rotor_speed=rotor) if rotor else RateIndependentBit(*args)
    elif bit is not None:
        bit.seed_history(0.0, qf_s[6 * (nn - 1)], qf_s[6 * (nn - 1) + 3], omega0, depth0)
    terms = [t for t in (bit, topdrive) if t is not None]
    model = FEModel(mesh.node_xyz, mesh.node_frames, sec, supports_of(nn, TopBottom(**tb_ax, **tb_to)),
                     contact=contact, node_md=mesh.node_md, point_masses=pms,
                     rayleigh=(spec.damping.alpha, spec.damping.beta), extra_terms=terms, lumped=lumped,
                     bends=bends)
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


def run_transient(case, out, *, resume: bool = False, duration: float | None = None,
                  progress: Callable[[dict], None] | None = None, max_steps: int | None = None,
                  prepared: Prepared | None = None, observers: list[Observer] | None = None,
                  batches: bool = True) -> Path:
    """Run the transient simulation of ``case`` into the results file ``out`` (netCDF).

    ``resume``: continue from the checkpoint next to ``out``. ``duration`` overrides
    ``simulation.duration``. ``max_steps`` stops after that many steps in this call (the
    file and the checkpoint stay resumable; used by tests to interrupt a run). ``progress`` is
    called about twice a second with a dict: t, t_end, steps, rtf (simulated/wall time),
    newton_per_step, rejected. ``observers``: more observers of the run
    (:class:`~.observe.Observer`), after the standard ones (:func:`~.observe.default_observers`).
    ``batches``: False takes every step through the solver's own (Python) step, the path the
    compiled batches (:func:`~.fused.run_steps`) repeat bit for bit (tests and benchmarks).
    """
    out = Path(out)
    prep = prepared if prepared is not None else prepare(case, duration=duration)
    spec = prep.spec
    dt = spec.dt
    n_steps = int(round(spec.duration / dt))
    k_ck = max(1, int(round(spec.output.checkpoint_interval / dt)))
    if spec.output.profile_start >= spec.duration:
        log.warning("the run ends at %.4g s, before output.profile_start = %.4g s: the profiles along MD "
                    "(contact force means and maxima, impacts) will be empty", spec.duration,
                    spec.output.profile_start)
    model, solver, problem = prep.model, prep.solver, prep.problem
    obs = Observers(prep, default_observers(prep) + list(observers or ()))
    stats = np.zeros(5)    # newton iterations, rejected substeps, factorizations, observer wall and CPU time (s)
    ident = identity(prep)
    if resume and not checkpoint_path(out).exists():
        # say so rather than guess: a rerun from t = 0 is the user's choice (run without --resume)
        raise CaseError("--resume", str(out), "no checkpoint next to this results file yet (the run stopped "
                                              "before its first checkpoint, or never ran): run without --resume "
                                              "to start from t = 0")
    if resume:
        ck = load_checkpoint(out)
        if not store_path(out).is_dir():
            raise StoreError("--resume", str(out), "the checkpoint has no results store next to it; run without --resume")
        manifest = read_manifest(store_path(out))
        try:
            saved = json.loads(ck.get("identity_json", "{}"))
        except ValueError:
            saved = {}
        check_same_run(saved, ident, manifest["attrs"].get("case_json"), case, manifest.get("run_id"), str(out))
        ident = identity(prep, saved["run_id"])
        k0 = int(ck["step"])
        # a signal's checkpoint carries the solver's cache (an older one or a regular one: none)
        state = IntegratorState.from_checkpoint(ck["state"], getattr(solver, "restore_cache", None))
        for term, key in ((prep.bit, "bit"), (prep.top_drive, "top_drive")):
            if term is not None and key in ck:
                term.load_state(ck[key])
        obs.load_state(ck.get("observers", {}))
        stats[:len(ck["stats"])] = np.asarray(ck["stats"], float)
        writer = ResultWriter(out, **obs.layout(), resume_counts=ck["counts"], flush_every=spec.output.flush_every,
                              run_id=ident["run_id"])
        if isinstance(solver, CentralDifference):
            state = replace(state, h=solver.stable_step(problem, state.t, state.q, state.v))
        log.info("resuming at t = %.4f s (step %d)", state.t, k0)
    else:
        k0 = 0
        state = solver.init(problem, 0.0, prep.q0, prep.v0)
        layout = obs.layout()
        layout["attrs"] = {**_attrs(prep), **layout["attrs"], "run_id": ident["run_id"],
                           "identity_json": json.dumps(ident)}
        writer = ResultWriter(out, **layout, flush_every=spec.output.flush_every, run_id=ident["run_id"])
        qf, vf, af = model.expand(state.q, state.t, state.v)
        af[model.free] = state.a
        obs.start(writer, 0, state.t, qf, vf, af)

    def do_checkpoint(k, state, cache=False):
        """The checkpoint at step k; ``cache``: with the solver's cache (a signal's checkpoint,
        where the run that goes on keeps it; at a regular one both runs drop it)."""
        obs.write(writer)
        writer.flush(wait=False)    # the store's thread writes the segments, the manifest, then this
        data = {"step": k, "state": state.checkpoint(cache=cache), "observers": obs.state_dict(), "stats": stats,
                "counts": dict(writer.counts), "identity_json": json.dumps(ident)}
        for term, key in ((prep.bit, "bit"), (prep.top_drive, "top_drive")):
            if term is not None:
                data[key] = term.state_dict()
        # in the store's thread, after the segments it counts (the loop goes on; ~5 us/step less):
        # a kill at any instant leaves the previous checkpoint or this one, whole
        writer.checkpoint(data, save=save_checkpoint)

    wall0 = time.perf_counter()
    cpu0 = time.process_time()    # CPU time: the observers' share without the other processes' noise
    last_report = wall0
    t_start = state.t
    k = k0
    complete = False
    def _not_accepted(st, qf):
        """Why the state of a step is not accepted (None: accepted): non-finite, or outside the hole."""
        if not math.isfinite(st.q.dot(st.q) + st.v.dot(st.v)):   # any NaN/inf (or overflow)
            return ConvergenceError(f"the state became non-finite at t = {st.t:.6g} s "
                                    f"({spec.integrator}; an explicit run needs a smaller dt)")
        try:
            check_in_hole(model, qf, st.t, prep.mesh.node_md)
        except StateLimitError as exc:
            return exc
        return None

    def accepted(k, t, qf, vf, af, n_iter, n_substeps):
        """An accepted step: the stateful terms, then the observers."""
        for term in prep.terms:
            term.force_entries(t, qf, vf)   # its ``last`` (W, T; τ) at the accepted state
            term.commit(t, qf, vf)
        t_obs, c_obs = time.perf_counter(), time.process_time()
        obs.step(writer, k, t, qf, vf, af, n_iter, n_substeps)
        stats[3] += time.perf_counter() - t_obs
        stats[4] += time.process_time() - c_obs

    def observe_batch(k, m):
        """The m accepted steps k+1..k+m of the stepper's batch: the terms at the last one (their
        ``last``; stateless point laws, whose values at each step the batch recorded in
        ``stepper.terms`` as ``obs.terms_now()`` gives them), then every observer once with the
        whole batch (``Observers.step_batch``: equal to ``step`` on each in turn)."""
        ts, qf, vf = stepper.last_t, stepper.qf, stepper.vf
        t = float(ts[m - 1])
        for term in prep.terms:
            term.force_entries(t, qf[m - 1], vf[m - 1])
            term.commit(t, qf[m - 1], vf[m - 1])
        t_obs, c_obs = time.perf_counter(), time.process_time()
        obs.step_batch(writer, np.arange(k + 1, k + m + 1), ts, qf[:m], vf[:m], stepper.af[:m],
                       stepper.n_iter[:m], np.ones(m, np.int64), stepper.terms[:m],
                       contact=(stepper.fc[:m], stepper.fn[:m]))
        stats[3] += time.perf_counter() - t_obs
        stats[4] += time.process_time() - c_obs
        # the model's cached contact is the last step's, as after a step of the Python path
        model.note_contact(qf[m - 1], vf[m - 1], stepper.fc[m - 1], stepper.fn[m - 1])

    # steps in compiled batches (fused.run_steps) where the solver's own step is not needed:
    # a batch ends at a checkpoint, at the run's end and at max_steps
    stepper = batch_stepper(prep, dt) if batches else None
    # this call's CPU time in the batches and in the solver's Python steps, and those steps (bench)
    cpu_parts = {"batch_cpu_s": 0.0, "python_step_cpu_s": 0.0, "python_steps": 0}
    stop = StopSignals().__enter__()   # SIGTERM / SIGINT: stop after the step (batch), flush, checkpoint
    try:
        while k < n_steps:
            if max_steps is not None and k - k0 >= max_steps:
                break
            m = 0
            if stepper is not None and stepper.usable(state):
                k_next = min(n_steps, (k // k_ck + 1) * k_ck, n_steps if max_steps is None else k0 + max_steps)
                c_b = time.process_time()
                m, new = stepper.advance(state, k_next - k)
                cpu_parts["batch_cpu_s"] += time.process_time() - c_b
            if m:
                state = new
                stats[0] += float(stepper.n_iter[:m].sum())
                stats[2] += float(stepper.n_fac[:m].sum())
                observe_batch(k, m)
                k += m
            else:
                prev = state
                c_p = time.process_time()
                state, status = solver.step(problem, state, dt)
                cpu_parts["python_step_cpu_s"] += time.process_time() - c_p
                cpu_parts["python_steps"] += 1
                qf, vf, af = problem.full_state(state.t, state.q, state.v, state.a)
                bad = _not_accepted(state, qf)
                if bad is not None and not isinstance(solver, CentralDifference):
                    # rejected: the step again from the accepted state, in substeps of dt/8 (the
                    # solver's own substepping, refactorized); still bad: the typed error stops the run
                    log.warning("step to t = %.6g s rejected (%s); retrying it in substeps of dt/8", state.t, bad)
                    stats[:3] += (status.n_iter, status.n_rejected + 1, status.n_factorizations)
                    state, status = solver.step(problem, replace(prev, h=dt / 8, n_ok=0, cache=None), dt)
                    qf, vf, af = problem.full_state(state.t, state.q, state.v, state.a)
                    bad = _not_accepted(state, qf)
                if bad is not None:
                    raise bad
                k += 1
                stats[:3] += (status.n_iter, status.n_rejected, status.n_factorizations)
                accepted(k, state.t, qf, vf, af, status.n_iter, status.n_substeps)
            if k % k_ck == 0 or k == n_steps:
                do_checkpoint(k, state)
                state = replace(state, cache=None)
            elif stop.signum:
                do_checkpoint(k, state, cache=True)
            if stop.signum:
                break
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
        stop.__exit__()
        writer.close(complete=False)
        hint = (f"; to continue from its last checkpoint (e.g. after reducing simulation.dt), run "
                f"`drillstring run CASE --out {out} --resume`" if checkpoint_path(out).exists() else
                " (no checkpoint was written yet: a rerun starts from t = 0)")
        msg = f"run stopped at t = {state.t:.4f} s: {exc}. The results so far are kept in {out}{hint}"
        if isinstance(exc, StateLimitError):
            raise StateLimitError(msg, exc.limit, exc.node, exc.md) from exc
        raise ConvergenceError(msg) from exc
    except KeyboardInterrupt:
        stop.__exit__()
        writer.close(complete=False)  # keep what was computed; the checkpoint makes it resumable
        log.warning("run interrupted at t = %.4f s; continue with `drillstring run CASE --out %s --resume`",
                    state.t, out)
        raise
    wall = time.perf_counter() - wall0
    summary = {"wall_time_s": wall, "steps": k, "newton_iterations": float(stats[0]),
               "rejected_substeps": float(stats[1]), "factorizations": float(stats[2]),
               "real_time_factor": (state.t - t_start) / max(wall, 1e-9),
               "observer_wall_s": float(stats[3]), "observer_cpu_s": float(stats[4]),
               "loop_cpu_s": time.process_time() - cpu0,
               # steps taken in compiled batches (fused.run_steps) and their residual evaluations
               "compiled_steps": stepper.steps if stepper is not None else 0,
               "compiled_residuals": stepper.residuals if stepper is not None else 0,
               "compiled_factorizations": stepper.factorizations if stepper is not None else 0, **cpu_parts}
    obs.write(writer)
    writer.set_attrs({"run_summary_json": json.dumps(summary)})
    writer.close(complete=complete)
    stop.__exit__()     # only now: a SIGTERM while the store's thread finishes must not kill the close
    if stop.signum and not complete:
        raise RunInterrupted(f"run stopped by signal {stop.signum} at t = {state.t:.4f} s (step {k}); the results "
                             f"so far are in {out} and checkpointed: continue with "
                             f"`drillstring run CASE --out {out} --resume`", stop.signum)
    log.info("run %s: t = %.3f s, %d steps, %.2f Newton/step, %.2fx real time",
             "complete" if complete else "interrupted", state.t, k, stats[0] / max(k, 1),
             summary["real_time_factor"])
    return out


__all__ = ["prepare", "run_transient", "Prepared", "Observer"]
