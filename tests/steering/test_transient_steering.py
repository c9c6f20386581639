"""The bent housing in the transient model and the bit side force sampled over whole revolutions."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.post.steering_transient import BitSideForceObserver, revolutions
from drillstring.transient.run import prepare


def test_transient_model_carries_the_bend_and_the_observer_starts_at_the_static_reaction(make_case):
    """The run's models hold the bent housing; at t = 0 (the static state, spinning friction) the
    observer's dynamic balance at the bit (inertia and damping vanish there: rigid spin) equals
    the static reaction of the bit plus its gauge contact, to round-off."""
    case = make_case(inc_deg=30.0)
    prep = prepare(case, duration=0.01)
    assert prep.model.bends and prep.static_model.bends
    obs = BitSideForceObserver(prep)
    qf, vf, af = prep.model.expand(prep.q0, 0.0, prep.v0)
    f_obs = obs.force(qf, vf, af)
    st = prep.static_model
    v_kin = np.zeros(6 * st.n_nodes)
    v_kin[3::6] = prep.info["omega"]
    fint, _, _ = st.internal_force(qf)
    fc = st.contact_force(qf, v_kin)[0]
    reac = fint - st.gravity_full - st.loads_full - fc
    b = 6 * (st.n_nodes - 1)
    gauge = fc.reshape(-1, 6)[obs.gauge, :3].sum(axis=0)
    expect = reac[b:b + 3] + st.loads_full[b:b + 3] + gauge
    assert np.linalg.norm(expect[1:]) > 100.0          # the bend does push the bit (N)
    # 1e-9 relative: the same forces summed in another order
    np.testing.assert_allclose(f_obs, expect, rtol=1e-9, atol=1e-9 * np.abs(expect).max())


def test_revolutions_keeps_whole_turns_after_the_start_up():
    tf = np.linspace(0.0, 2 * np.pi * 3.5, 351)          # 3.5 turns, 100 samples per turn
    idx = revolutions(tf, t0_frac=0.0)
    assert idx.size == 300 and idx[0] == 0
    idx = revolutions(tf, t0_frac=0.2)                    # from 0.7 turns on: 2 whole turns left
    assert idx.size == 200 and idx[0] == 70
    assert revolutions(tf[:50]).size == 0                 # less than one turn
    # a uniform side force swept round whole turns has no resultant
    from drillstring.post.steering import SideForces, summarize
    s = summarize(SideForces(tf[idx], np.cos(tf[idx]), np.sin(tf[idx])))
    assert s.resultant == pytest.approx(0.0, abs=1e-12)


def test_motor_turns_the_bit_faster_than_the_string(make_case):
    """With a motor the rate-independent bit law sees string + rotor speed (60 + 180 rpm): its
    torque is the law's at 240 rpm, carried by the bit node (the housing: the reactive torque);
    the fused kernel, which has no rotor term, is not used."""
    from drillstring.transient.bitrock import weakening
    from drillstring.transient.build import RotorBit
    case = make_case(inc_deg=30.0)
    prep = prepare(case, duration=0.01)
    bit = prep.bit
    assert isinstance(bit, RotorBit) and bit.rotor == pytest.approx(180 * np.pi / 30)
    assert not hasattr(bit, "compiled_law")
    b = prep.spec.bit
    W, T = bit.wob_tob(0.0, bit.x_r0 + 0.01, 0.0, 2 * np.pi)[:2]
    g = weakening(8 * np.pi, b.weakening_ratio, b.omega_c, b.omega_reg)[0]      # 240 rpm
    assert T == pytest.approx(b.mu_bit * prep.info["bit_radius"] * W * g, rel=1e-9)
    # the static start carries the torque on bit at the bit's own speed
    assert prep.info["tob_static"] == pytest.approx(
        b.mu_bit * prep.info["bit_radius"] * prep.info["wob_target"] * g, rel=1e-9)


def test_rgd_bit_with_a_motor_sees_the_rotor(make_case):
    from drillstring.transient.build import RotorRGDBit
    from drillstring.case.loader import case_from_dict
    case = make_case(inc_deg=30.0)
    data = case.model_dump(by_alias=True)
    data["simulation"] = {"bit": {"law": "rgd"}}
    prep = prepare(case_from_dict(data), duration=0.01)
    assert isinstance(prep.bit, RotorRGDBit) and prep.bit.rotor == pytest.approx(180 * np.pi / 30)
    # the seeded history is on the bit's total angle: string 60 + rotor 180 = 240 rpm
    h = prep.bit.state_dict()
    assert (h["p"][-1] - h["p"][-2]) / (h["t"][-1] - h["t"][-2]) == pytest.approx(240 * np.pi / 30, rel=1e-9)
