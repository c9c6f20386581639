"""Static, modal and time response of the riser in the sea.

``riser_from_case(case)`` builds the riser of a case's ``[riser]`` and ``[sea]`` tables with
its sea load (physical Morison or the paper's F = A sin ωt) and structural damping (a modal
ratio ``riser.damping_ratio`` at the first lateral mode and at the mode nearest the wave
frequency); ``riser_static`` is its equilibrium under tension, weight, buoyancy, vessel offset
and the steady current and wind; ``riser_modes`` its lateral natural frequencies about that
state; ``riser_transient`` its motion in time (generalized-α, the project's integrator), with
the envelopes and angles seed 003's riser study reports.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from ..fem.boundary import TY, TZ, U
from ..fem.static import StaticOptions, solve_static
from ..integrators import GeneralizedAlpha, NewtonOptions
from ..sea.environment import sea_from_spec
from ..sea.spec import SeaSpec
from ..transient.problem import FEProblem
from .loads import MorisonLoad, PaperLoad, TensionerHeave, static_current_loads
from .model import Riser, build_riser, plane_modes, rayleigh_for
from .spec import RiserSpec, riser_setup

log = logging.getLogger(__name__)


def _load_terms(riser: Riser, sea_spec: SeaSpec):
    terms = [PaperLoad(riser, sea_spec) if sea_spec.loads == "paper" else MorisonLoad(riser, sea_spec)]
    v = riser.spec.vessel
    if riser.spec.tensioner_stiffness > 0 and v.heave_amplitude > 0:
        terms.append(TensionerHeave(riser.spec.tensioner_stiffness, v.heave_amplitude, v.heave_period))
    return terms


def excitation_frequency(riser_spec: RiserSpec, sea_spec: SeaSpec) -> float | None:
    """ω (rad/s) of the wave (paper or physical) or, in a calm sea, of the vessel's surge."""
    if sea_spec.wave.model != "none" and sea_spec.wave.height > 0:
        return 2 * np.pi / sea_spec.wave.period
    if riser_spec.vessel.surge_amplitude > 0:
        return 2 * np.pi / riser_spec.vessel.surge_period
    return None


def build_case_riser(riser_spec: RiserSpec, sea_spec: SeaSpec, mud_density: float, g: float,
                     damping: bool = True) -> Riser:
    """The riser with its sea-load terms; Rayleigh damping fitted about its static state."""
    sea = sea_from_spec(sea_spec, g)
    bare = build_riser(riser_spec, sea, mud_density, g)
    rayleigh = (0.0, 0.0)
    if damping and riser_spec.damping_ratio > 0:
        st = riser_static(bare, sea_spec)
        w1 = plane_modes(bare, st.q_full, 1)[0][0]
        wx = excitation_frequency(riser_spec, sea_spec)
        rayleigh = rayleigh_for(bare, st.q_full, [w1] if wx is None else [w1, wx], riser_spec.damping_ratio)
    r = build_riser(riser_spec, sea, mud_density, g, rayleigh=rayleigh)
    r.model = build_riser(riser_spec, sea, mud_density, g, rayleigh=rayleigh, extra_terms=_load_terms(r, sea_spec)).model
    return r


def riser_from_case(case, damping: bool = True) -> tuple[Riser, SeaSpec]:
    """The riser of ``case`` (``[riser]`` and ``[sea]``) and its validated sea table."""
    riser_spec, sea_spec = riser_setup(case)
    return build_case_riser(riser_spec, sea_spec, case.mud.density, case.g, damping), sea_spec


def riser_static(riser: Riser, sea_spec: SeaSpec, options: StaticOptions = StaticOptions()):
    """Equilibrium (:class:`~drillstring.fem.static.StaticState`): tension, weight and buoyancy,
    the vessel offset, and in the physical mode the steady current and wind on the riser at rest
    (the paper's load has zero mean)."""
    model = riser.model
    loads = {U: -riser.top_tension}
    if sea_spec.loads == "physical":
        for k, v in static_current_loads(riser, sea_spec).items():
            loads[k] = loads.get(k, 0.0) + v
    model.set_loads(loads)
    return solve_static(model, options=options)


def riser_modes(riser: Riser, q_full, n_modes: int = 10):
    """Lateral natural frequencies (Hz) of the riser about ``q_full``."""
    return plane_modes(riser, q_full, n_modes)[0] / (2 * np.pi)


def bending_stress(riser: Riser, q_full) -> np.ndarray:
    """Bending stress σ_b = M (D/2)/I (Pa) at each node (the larger of the adjacent element ends)."""
    m = riser.model
    s = m.element_end_forces(q_full)
    Ma = np.hypot(s[:, 4], s[:, 5])
    Mb = np.hypot(s[:, 10], s[:, 11])
    node = np.zeros(riser.n_nodes)
    node[:-1] = Ma
    node[1:] = np.maximum(node[1:], Mb)
    return node * (riser.spec.od / 2.0) / m.sec.I[0]


def lateral(riser: Riser, q_full) -> np.ndarray:
    """Node lateral displacements (nn, 2) (m, north/east)."""
    return q_full.reshape(-1, 6)[:, 1:3].copy()


def joint_angles(riser: Riser, q_full) -> tuple[float, float]:
    """Top and bottom rotation magnitudes (rad) from the vertical: the flex/ball-joint angles
    (zero at a fixed joint) seen against a vessel and wellhead that do not tilt."""
    r = q_full.reshape(-1, 6)
    return float(np.hypot(r[0, TY], r[0, TZ])), float(np.hypot(r[-1, TY], r[-1, TZ]))


@dataclass
class RiserResponse:
    """Time response: t (nt,), lateral displacement (nt, nn, 2) and velocity, top tension (nt,),
    joint angles (nt, 2), bending-stress envelope (nn,), the static state, timing."""

    t: np.ndarray
    md: np.ndarray
    z: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    top_tension: np.ndarray
    joint_angles: np.ndarray
    stress_max: np.ndarray
    static_displacement: np.ndarray
    static_stress: np.ndarray
    wall_time: float
    stats: dict = field(default_factory=dict)

    @property
    def envelope(self) -> np.ndarray:
        """Largest lateral displacement magnitude over the run at each node (m)."""
        return np.max(np.linalg.norm(self.displacement, axis=2), axis=0)

    @property
    def real_time_factor(self) -> float:
        return float((self.t[-1] - self.t[0]) / max(self.wall_time, 1e-12))


def riser_transient(riser: Riser, sea_spec: SeaSpec, duration: float | None = None, dt: float | None = None,
                    rho_inf: float = 0.8, save_every: int = 1) -> RiserResponse:
    """Motion of the riser from its static state over ``duration`` s with requested steps ``dt``."""
    duration = riser.spec.duration if duration is None else duration
    dt = riser.spec.time_step if dt is None else dt
    st = riser_static(riser, sea_spec)
    model = riser.model
    model.set_loads({U: -riser.top_tension})   # in time the current and wind come from the load term itself
    problem = FEProblem(model, fused=False)
    # a riser in balance has inertia and net force near zero, so the residual test needs an
    # absolute floor: round-off of forces of the size of the top tension, 1e-9 T0
    newton = NewtonOptions(rtol_q=1e-8, atol_q=1e-10, atol_r=1e-9 * riser.top_tension)
    solver = GeneralizedAlpha.chung_hulbert(rho_inf, newton=newton)
    state = solver.init(problem, 0.0, st.q, np.zeros(model.n))
    n_steps = int(np.ceil(duration / dt - 1e-9))
    ts, disp, vel, tt, ang = [], [], [], [], []
    smax = bending_stress(riser, st.q_full)

    def record(s):
        qf, vf, _ = model.expand(s.q, s.t, s.v)
        ts.append(s.t)
        disp.append(lateral(riser, qf))
        vel.append(vf.reshape(-1, 6)[:, 1:3].copy())
        # tension at the top: the load T0 plus the tensioner spring k_t (u_top − u_vessel)
        tt.append(riser.top_tension + riser.spec.tensioner_stiffness * qf[U])
        ang.append(joint_angles(riser, qf))
        return qf

    record(state)
    t0 = time.perf_counter()
    iters = 0
    for k in range(n_steps):
        state, status = solver.step(problem, state, dt)
        iters += status.n_iter
        qf, _, _ = model.expand(state.q, state.t, state.v)
        np.maximum(smax, bending_stress(riser, qf), out=smax)
        if (k + 1) % save_every == 0 or k == n_steps - 1:
            record(state)
    wall = time.perf_counter() - t0
    log.info("riser: %d steps in %.2f s (%.1f Newton iterations per step)", n_steps, wall, iters / max(n_steps, 1))
    return RiserResponse(np.array(ts), riser.md, riser.z, np.array(disp), np.array(vel), np.array(tt), np.array(ang),
                         smax, lateral(riser, st.q_full), bending_stress(riser, st.q_full), wall,
                         {"steps": n_steps, "newton_iterations": iters})


__all__ = ["RiserResponse", "bending_stress", "build_case_riser", "joint_angles", "lateral", "riser_from_case",
           "riser_modes", "riser_static", "riser_transient"]
