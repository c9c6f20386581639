"""The coupled step: a short string in a short riser whose top surges, iterated within each step."""
import numpy as np

from drillstring.fem.boundary import Supports
from drillstring.fem.geometry import straight_line
from drillstring.fem.model import FEModel, Sections, WallContact
from drillstring.integrators import GeneralizedAlpha, NewtonOptions
from drillstring.riser.analysis import build_case_riser, riser_static
from drillstring.riser.coupling import (ContactReaction, CoupledSolver, MovingWallContact, RiserWall, contact_params,
                                        interpolation_matrix)
from drillstring.riser.spec import RiserSpec
from drillstring.sea.spec import SeaSpec
from drillstring.transient.problem import FEProblem

G = 9.80665


def _setup(tol=1e-7):
    sea = SeaSpec.model_validate({"water_depth": "55 m"})
    rs = RiserSpec(length=60.0, od=0.53, id=0.48, top_tension=3e5, element_length=5.0, damping_ratio=0.0,
                   vessel={"surge_amplitude": "0.6 m", "surge_period": "4 s"})
    r = build_case_riser(rs, sea, 0.0, G, damping=False)
    st = riser_static(r, sea)
    r.model.set_loads({0: -r.top_tension})
    reaction = ContactReaction(r.n_nodes)
    r.model.extra_terms = r.model.extra_terms + (reaction,)
    md = np.linspace(0.0, 60.0, 13)
    xyz, F = straight_line(md, inc=0.0)
    od, hole = 0.146, 0.48
    sec = Sections.from_pipe(od, 0.127, 210e9, 81e9, 7850.0, n=12)
    wc = WallContact(np.full(13, (hole - od) / 2), np.full(13, od / 2), np.full(13, 1e7), np.full(13, 0.5),
                     np.full(13, 0.2), v_reg=1e-3, delta_s=3e-4)
    sup = Supports(fixed=(0, 1, 2, 3), loads={6 * 12: 5e4})       # top held, 50 kN pulling the bottom down
    base = FEModel(xyz, F, sec, sup, contact=wc, node_md=md)
    nodes = base.contact_nodes[1:]                                 # the top node is held
    wall = RiserWall(r.md)
    moving = MovingWallContact(nodes, md[nodes], contact_params(base, nodes), wall)
    string = FEModel(xyz, F, sec, sup, node_md=md, extra_terms=(moving,), rayleigh=(0.5, 0.0))
    newton = NewtonOptions(atol_r=1e-6)
    rsol = GeneralizedAlpha.chung_hulbert(0.8, newton=NewtonOptions(atol_r=1e-9 * r.top_tension))
    rprob = FEProblem(r.model, fused=False)
    rstate = rsol.init(rprob, 0.0, st.q, np.zeros(r.model.n))
    W = interpolation_matrix(r.md, md[nodes])
    cs = CoupledSolver(GeneralizedAlpha.chung_hulbert(0.8, newton=newton), rsol, rprob, rstate, moving, reaction, W,
                       tol=tol)
    return r, string, cs


def _run(tol, t_end=0.8, dt=0.02):
    r, string, cs = _setup(tol)
    prob = FEProblem(string)
    s = cs.init(prob, 0.0, np.zeros(string.n), np.zeros(string.n))
    for _ in range(int(round(t_end / dt))):
        s, _ = cs.step(prob, s, dt)
    qf, vf, _ = string.expand(s.q, s.t, s.v)
    return r, string, cs, qf, vf


def test_coupling_converges_within_the_step_and_the_riser_feels_the_string():
    r, string, cs, qf, vf = _run(1e-7)
    it = np.array(cs.iterations)
    assert it.max() > 1                       # the string touched the riser: more than one pass needed
    assert np.max(cs.changes) <= 1e-7         # every step converged to the tolerance (measured, not assumed)
    t = cs.riser_state.t
    F = cs.reaction.at(t)
    f = cs.contact.forces(t, qf, vf)[0]
    # the riser carries the reaction of the string's final state, and (W's rows sum to one)
    # action = −reaction in total
    np.testing.assert_allclose(F, -(cs.W.T @ f[:, 1:3]), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(F.sum(axis=0), -f[:, 1:3].sum(axis=0), rtol=1e-12, atol=1e-9)
    # the string is inside the riser's bore at the end (relative offset within clearance + penetration)
    o, _ = cs.contact.wall(cs.riser_state.t, cs.contact.md)
    rel = qf.reshape(-1, 6)[cs.contact.nodes, 1:3] - o
    assert np.all(np.hypot(rel[:, 0], rel[:, 1]) < (0.48 - 0.146) / 2 + 5e-3)


def test_coupled_answer_converges_with_the_tolerance():
    # a loose tolerance (one extra pass at most) against a tight one: the riser's motion agrees to
    # about the loose tolerance times the number of steps in contact (errors add up over steps)
    cs_tight = _run(1e-9, t_end=0.6)[2]
    cs_loose = _run(1e-4, t_end=0.6)[2]
    d_t = cs_tight.riser_state.q
    d_l = cs_loose.riser_state.q
    assert np.mean(cs_tight.iterations) > np.mean(cs_loose.iterations)
    assert np.max(np.abs(d_t - d_l)) < 1e-2 * np.max(np.abs(d_t))


def test_drillstring_run_of_the_example_carries_the_riser_motion(tmp_path):
    # the coupled run end to end through run_transient: a few steps, the riser's variables in the file
    import xarray as xr

    from drillstring.case import load_case
    from drillstring.riser.coupled import prepare_coupled
    from drillstring.transient import run_transient
    from pathlib import Path
    case = load_case(Path(__file__).resolve().parents[2] / "examples" / "deepwater_riser" / "case.toml")
    prep, obs = prepare_coupled(case, duration=0.045)                    # 30 steps of 1.5 ms
    path = run_transient(case, tmp_path / "run.nc", prepared=prep, observers=obs)
    with xr.open_dataset(path) as ds:
        nr = ds.sizes["riser_node"]
        assert nr == 61 and ds["riser_md"].values[-1] == 300.0
        assert ds["riser_north"].shape == (ds.sizes["riser_sample"], nr) and ds.sizes["riser_sample"] >= 3
        assert np.all(np.isfinite(ds["riser_north"].values))
        # the paper's load A sin ωt starts the riser moving north (the sea's direction) from rest
        assert ds["riser_north"].values[-1].max() > 0 and np.all(ds["riser_east"].values == 0)
        it = ds["coupling_iterations"].values
        assert it[0] == 0 and set(it[1:]) <= {1.0, 2.0, 3.0}               # the initial sample has no step
        assert "riser_top_angle" in ds and float(ds.attrs["riser_top_tension_N"]) > 9e5


def test_coupled_run_resumes_from_its_checkpoint_and_matches(tmp_path):
    import xarray as xr

    from drillstring.case import load_case
    from drillstring.riser.coupled import prepare_coupled
    from drillstring.transient import run_transient
    from pathlib import Path
    base = load_case(Path(__file__).resolve().parents[2] / "examples" / "deepwater_riser" / "case.toml")
    case = base.replace(simulation={**base.simulation, "duration": "0.036 s",
                                    "output": {"checkpoint_interval": "0.012 s"}})

    def run(out, **kw):
        prep, obs = prepare_coupled(case)
        return run_transient(case, out, prepared=prep, observers=obs, **kw)

    full = run(tmp_path / "full.nc")
    part = tmp_path / "part.nc"
    run(part, max_steps=13)                 # checkpoint at step 8; the riser's state is in it
    run(part, resume=True)
    with xr.open_dataset(full) as a, xr.open_dataset(part) as b:
        assert b.attrs["complete"] == 1
        for name in ("riser_north", "riser_contact_force", "radial"):
            np.testing.assert_allclose(b[name].values, a[name].values, rtol=1e-9, atol=1e-12, err_msg=name)
        np.testing.assert_allclose(b["riser_envelope"].values, a["riser_envelope"].values, rtol=1e-9, atol=1e-12)
