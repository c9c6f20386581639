"""A transient run of the string inside the moving riser: the run's model, solver and observer.

:func:`prepare_coupled` takes the string's own preparation (:func:`drillstring.transient.run.
prepare`: mesh, static state, transient model, solver) and the riser of the case's ``[riser]``
and ``[sea]`` tables, and returns the same :class:`~drillstring.transient.run.Prepared` with

* the string's contact at the nodes inside the riser moved to a :class:`~.coupling.
  MovingWallContact` against the riser's bore (the model's other nodes keep their fixed wall),
* the solver replaced by a :class:`~.coupling.CoupledSolver` that steps the riser with it and
  iterates within each step,

plus a :class:`RiserObserver` that writes the riser's motion along its length, the string's
contact force on it, the coupling iterations, and the envelopes. ``run_transient(case, out,
prepared=prep, observers=[obs])`` then runs it like any other run (results streamed,
checkpoints: the observer carries the riser's state through them).

Assumptions stated: the riser section of the well is vertical (its node frames and the
riser's coincide: h north, r east); the wall has no axial velocity (riser stretch and heave
are not seen by the string's axial friction); the string's top is held at the rotary table
while the riser's top follows the vessel (a vessel surge moves one and not the other: left for
a case with surge); in the physical mode the string starts from its static state in the
straight bore shifted by the riser's static deflection (not re-solved in the deflected bore).
"""
from __future__ import annotations

import logging
from dataclasses import replace

import numpy as np

from ..errors import CaseError
from ..fem.boundary import U
from ..fem.model import FEModel
from ..integrators import GeneralizedAlpha, NewtonOptions
from ..transient.build import point_masses_top
from ..transient.observe import Observer
from ..transient.output import Variable
from ..transient.problem import FEProblem
from ..transient.run import prepare
from .analysis import bending_stress, joint_angles, riser_from_case, riser_static
from .coupling import ContactReaction, CoupledSolver, MovingWallContact, RiserWall, contact_params, interpolation_matrix
from ..integrators.base import IntegratorState

log = logging.getLogger(__name__)


def prepare_coupled(case, duration: float | None = None, tol: float = 1e-6, sample_interval: float = 0.02):
    """(Prepared, [RiserObserver]) of a coupled run of ``case`` (module docstring)."""
    prep = prepare(case, duration=duration)
    spec = prep.spec
    if spec.integrator == "central_difference":
        raise CaseError("simulation.integrator", spec.integrator,
                        "an implicit integrator (generalized_alpha, newmark, hht) for a run in a moving riser")
    r, sea_spec = riser_from_case(case)
    st_r = riser_static(r, sea_spec)
    r.model.set_loads({U: -r.top_tension})     # in time the sea loads come from the riser's load term
    reaction = ContactReaction(r.n_nodes)
    r.model.extra_terms = r.model.extra_terms + (reaction,)

    m0, mesh = prep.model, prep.mesh
    inside = np.array([i for i in m0.contact_nodes if mesh.node_md[i] < r.spec.length - 1e-9], np.int64)
    if inside.size == 0:
        raise CaseError("riser.length", r.spec.length, "a riser around some of the string (string nodes above its bottom)")
    Fr = mesh.node_frames[inside]
    vertical = (np.abs(Fr[:, 0, 2] - 1.0) < 1e-9) & (np.abs(Fr[:, 1, 0] - 1.0) < 1e-9)
    if not np.all(vertical):
        k = int(inside[~vertical][0])
        raise CaseError("well.survey", f"MD {mesh.node_md[k]:g} m",
                        "a vertical well over the riser's length (the riser model is vertical)")
    params = contact_params(m0, inside)
    wall = RiserWall(r.md)
    moving = MovingWallContact(inside, mesh.node_md[inside], params, wall)
    active = np.ones(m0.n_nodes, bool) if m0.contact.active is None else np.asarray(m0.contact.active, bool).copy()
    active[inside] = False
    pms = point_masses_top(spec.top_drive.inertia) if spec.top_drive.model == "pi" else []
    model = FEModel(mesh.node_xyz, mesh.node_frames, m0.sec, m0.supports, contact=replace(m0.contact, active=active),
                    node_md=mesh.node_md, point_masses=pms, rayleigh=(spec.damping.alpha, spec.damping.beta),
                    extra_terms=tuple(m0.extra_terms) + (moving,))
    W = interpolation_matrix(r.md, mesh.node_md[inside])
    q0 = prep.q0.copy()
    d_static = st_r.q_full.reshape(-1, 6)[:, 1:3]
    if np.any(d_static):
        qf0, _, _ = model.expand(q0, 0.0)
        qf0.reshape(-1, 6)[inside, 1:3] += W @ d_static
        q0 = qf0[model.free]
    riser_problem = FEProblem(r.model, fused=False)
    newton = NewtonOptions(rtol_q=1e-8, atol_q=1e-10, atol_r=1e-9 * r.top_tension)
    riser_solver = GeneralizedAlpha.chung_hulbert(spec.rho_inf, newton=newton)
    rstate = riser_solver.init(riser_problem, 0.0, st_r.q, np.zeros(r.model.n))
    solver = CoupledSolver(prep.solver, riser_solver, riser_problem, rstate, moving, reaction, W, tol=tol)
    problem = FEProblem(model)
    info = {**prep.info, "riser_nodes": int(r.n_nodes), "riser_string_nodes": int(inside.size),
            "riser_top_tension": float(r.top_tension), "riser_loads": sea_spec.loads}
    prep2 = replace(prep, model=model, problem=problem, solver=solver, q0=q0, info=info)
    every = max(1, int(round(sample_interval / spec.dt)))
    log.info("coupled run: %d string nodes in the riser (%d riser nodes), riser sampled every %d steps",
             inside.size, r.n_nodes, every)
    return prep2, [RiserObserver(r, solver, every)]


class RiserObserver(Observer):
    """The riser's motion in the run: lateral displacement along its length (every ``every``
    steps), the string's contact force on it, the coupling iterations; envelopes at the end."""

    name = "riser"

    def __init__(self, riser, solver: CoupledSolver, every: int = 10):
        self.r, self.solver, self.every = riser, solver, int(every)
        nr = riser.n_nodes
        self.env = np.zeros(nr)
        self.smax = np.zeros(nr)
        self.fmax = np.zeros(nr)
        self.impacts = np.zeros(solver.contact.nodes.size)
        self._touch = np.zeros(solver.contact.nodes.size, bool)

    def dimensions(self):
        return {"riser_sample": None, "riser_node": int(self.r.n_nodes),
                "riser_string_node": int(self.solver.contact.nodes.size)}

    def variables(self):
        V = Variable
        return [V("riser_time", ("riser_sample",), "s", "time of the riser sample"),
                V("riser_north", ("riser_sample", "riser_node"), "m", "riser lateral displacement, north"),
                V("riser_east", ("riser_sample", "riser_node"), "m", "riser lateral displacement, east"),
                V("riser_contact_force", ("riser_sample", "riser_node"), "N", "string's contact force on the riser nodes"),
                V("coupling_iterations", ("riser_sample",), "1", "riser-string iterations of the step"),
                V("coupling_change", ("riser_sample",), "m", "last change of the riser displacement in the step"),
                V("riser_top_angle", ("riser_sample",), "rad", "riser angle from the vertical at the top joint"),
                V("riser_bottom_angle", ("riser_sample",), "rad", "riser angle from the vertical at the bottom joint"),
                V("riser_envelope", ("riser_node",), "m", "largest riser lateral displacement"),
                V("riser_stress_max", ("riser_node",), "Pa", "largest riser bending stress"),
                V("riser_contact_force_max", ("riser_node",), "N", "largest string force on the riser"),
                V("riser_impacts_per_m", ("riser_string_node",), "1/m", "string-riser contact onsets per metre")]

    def coordinates(self):
        c = self.solver.contact
        return [(Variable("riser_md", ("riser_node",), "m", "riser node MD from the tensioner"), self.r.md),
                (Variable("riser_string_md", ("riser_string_node",), "m", "MD of the string nodes in the riser"), c.md)]

    def attributes(self):
        return {"riser_top_tension_N": float(self.r.top_tension), "riser_length_m": float(self.r.spec.length),
                "riser_water_depth_m": float(self.r.sea.depth)}

    def _sample(self, s, writer, k):
        rs = self.solver.riser_state
        qf, vf, _ = self.r.model.expand(rs.q, rs.t, rs.v)
        lat = qf.reshape(-1, 6)[:, 1:3]
        F = np.hypot(*self.solver.reaction.at(rs.t).T)
        np.maximum(self.env, np.hypot(lat[:, 0], lat[:, 1]), out=self.env)
        np.maximum(self.fmax, F, out=self.fmax)
        np.maximum(self.smax, bending_stress(self.r, qf), out=self.smax)
        it = self.solver.iterations[-1] if self.solver.iterations else 0
        ch = self.solver.changes[-1] if self.solver.changes else 0.0
        top, bottom = joint_angles(self.r, qf)
        writer.append(self.name, "riser_sample", {"riser_time": s.t, "riser_north": lat[:, 0], "riser_east": lat[:, 1],
                                                 "riser_contact_force": F, "coupling_iterations": float(it),
                                                 "coupling_change": ch, "riser_top_angle": top,
                                                 "riser_bottom_angle": bottom})

    def start(self, s, writer):
        self._sample(s, writer, 0)

    def step(self, s, writer):
        c = self.solver.contact
        if c.last is not None:
            touch = c.last[2] > 0.0
            self.impacts += touch & ~self._touch
            self._touch = touch
        if s.k % self.every == 0:
            self._sample(s, writer, s.k)

    def write(self, writer):
        c = self.solver.contact
        trib = np.gradient(c.md) if c.md.size > 1 else np.ones(1)
        writer.put("riser_envelope", self.env)
        writer.put("riser_stress_max", self.smax)
        writer.put("riser_contact_force_max", self.fmax)
        writer.put("riser_impacts_per_m", self.impacts / np.abs(trib))

    def state_dict(self):
        sv = self.solver
        # at a checkpoint the riser's factorization is dropped too (as the run does the string's),
        # so a run resumed from it repeats the uninterrupted one's arithmetic
        sv.riser_state = replace(sv.riser_state, cache=None)
        re = sv.reaction
        return {"riser_state": sv.riser_state.checkpoint(), "F0": re.F0, "F1": re.F1, "t0": re.t0, "t1": re.t1,
                "env": self.env, "smax": self.smax, "fmax": self.fmax, "impacts": self.impacts,
                "touch": self._touch.astype(float)}

    def load_state(self, d):
        sv = self.solver
        sv.riser_state = IntegratorState.from_checkpoint(d["riser_state"])
        sv.reaction.set(float(d["t0"]), np.asarray(d["F0"]), float(d["t1"]), np.asarray(d["F1"]))
        self.env[:], self.smax[:], self.fmax[:] = d["env"], d["smax"], d["fmax"]
        self.impacts[:] = d["impacts"]
        self._touch = np.asarray(d["touch"]) > 0.5


__all__ = ["RiserObserver", "prepare_coupled"]
