"""Collision counting on synthetic contact histories (known impacts, chatter, sustained contact)
and the run's collision observer against a replay of its own monitor series."""
from __future__ import annotations

import numpy as np
import xarray as xr

from drillstring.post.collisions import FORCE_BIN_EDGES, count_collisions

K_WALL = 2e8        # N/m, the seed-002 wall (Table 4: 2e5 N/mm)
DT = 1e-5           # s


def impacts(n, period=0.02, duration=2e-3, depth=2e-4, rest=None, chatter=0.0, t_end=None):
    """n half-sine impacts of peak penetration ``depth``; between them the node flies clear
    (``rest`` None: 1 mm off the wall) or rests on the wall with ``chatter`` (m) of numerical
    noise across it."""
    t_end = n * period if t_end is None else t_end
    t = np.arange(0.0, t_end, DT)
    ph = np.mod(t, period)
    in_imp = (ph < duration) & (t < n * period)
    d = np.where(in_imp, depth * np.sin(np.pi * ph / duration), -1e-3 if rest is None else rest)
    if chatter:
        d = np.where(in_imp, d, d + chatter * np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0))
    return t, d, K_WALL * np.maximum(d, 0.0)


def test_known_number_of_impacts_peak_and_duration():
    t, d, f = impacts(7)
    r = count_collisions(t, d, f)
    assert r["collision_count"][0] == 7
    # peak of a sampled half sine: within (1 − cos(π dt/T)) of k·depth
    assert abs(r["collision_force_max"][0] - K_WALL * 2e-4) <= 1e-4 * K_WALL * 2e-4
    # duration from onset at δ ≥ h to the last contact step, ± one step
    assert abs(r["collision_duration_mean"][0] - 2e-3) <= 2 * DT
    assert r["collision_histogram"].sum() == 7
    k = np.searchsorted(FORCE_BIN_EDGES, K_WALL * 2e-4, side="right") - 1
    assert r["collision_histogram"][0, k] == 7          # all in the 40 kN bin
    np.testing.assert_allclose(r["collisions_per_s"][0], 7 / (t[-1] + DT), rtol=1e-9)


def test_chatter_of_a_nanometre_does_not_count():
    # between the 5 impacts the node rests on the wall and chatters ±1e-9 m in and out of it
    t, d, f = impacts(5, rest=0.0, chatter=1e-9)
    assert (f[(d > 0) & (d < 2e-9)] > 0).any() and (d < 0).any()   # the chatter does cross the wall
    r = count_collisions(t, d, f)
    # each impact's episode goes on through the chatter (never clear by h = 1 µm): 1 event
    assert r["collision_count"][0] == 1
    # a node that only chatters never counts
    t2 = np.arange(0, 0.1, DT)
    d2 = 1e-9 * np.where(np.arange(t2.size) % 2 == 0, 1.0, -1.0)
    r2 = count_collisions(t2, d2, K_WALL * np.maximum(d2, 0))
    assert r2["collision_count"][0] == 0
    # the same impacts separated by a real flight count as 5
    t3, d3, f3 = impacts(5, rest=-5e-6, chatter=1e-9)
    assert count_collisions(t3, d3, f3)["collision_count"][0] == 5


def test_sustained_contact_is_one_event_lasting_the_window():
    t = np.arange(0.0, 0.3, DT)
    d = 1e-4 + 2e-5 * np.sin(2 * np.pi * 40 * t)       # pressed on the wall, force varying
    r = count_collisions(t, d, K_WALL * d, tributary=np.array([2.0]))
    assert r["collision_count"][0] == 1
    np.testing.assert_allclose(r["collision_duration_max"][0], t[-1] + DT, rtol=1e-9)
    np.testing.assert_allclose(r["contact_time_fraction"][0], 1.0, rtol=1e-9)
    np.testing.assert_allclose(r["collision_force_max_per_m"][0], K_WALL * 1.2e-4 / 2.0, rtol=1e-6)
    assert r["collisions_per_m"][0] == 0.5


def test_the_run_observer_counts_what_a_replay_of_its_monitor_series_counts(tmp_path):
    from drillstring.post.collisions import count_collisions
    from drillstring.transient import prepare, run_transient
    from transient_cases import short_well

    case = short_well({"run": "drilling", "duration": "0.06 s", "unbalance": "5 mm",
                       "monitor": {"md": [300, 360, 410]}}, rpm="120 rpm")
    prep = prepare(case)
    path = run_transient(case, tmp_path / "r.nc", prepared=prep)
    cl = dict(zip(prep.model.contact_nodes, prep.model.contact_clearance))
    with xr.open_dataset(path) as ds:
        assert ds["collision_count"].attrs["units"] == "1"
        assert float(ds["collision_window"]) == pytest_approx(0.06)
        mon = ds["monitor_node"].values
        t = ds["time"].values[1:]                       # the observer starts after the initial state
        delta = ds["radial"].values[1:] - np.array([cl[n] for n in mon])
        r = count_collisions(t, delta, ds["contact_force"].values[1:])
        np.testing.assert_array_equal(ds["collision_count"].values[mon], r["collision_count"])
        np.testing.assert_allclose(ds["collision_force_max"].values[mon], r["collision_force_max"], rtol=1e-12)
        assert ds["collision_count"].values.sum() > 0            # the case does collide
        # every collision starts with a contact onset, not every onset is a collision
        assert (ds["collision_count"].values <= ds["impacts"].values).all()


def pytest_approx(x):
    import pytest
    return pytest.approx(x, rel=1e-9)
