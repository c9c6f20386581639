"""The observer protocol of the transient: an observer plugged in from outside declares its
variables, sees every accepted state, writes its own output and survives a resume."""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from drillstring.transient import prepare, run_transient
from drillstring.transient.observe import Observer, Observers, Variable, default_observers

from transient_cases import short_well

SIM = {"run": "drilling", "duration": "0.045 s", "monitor": {"md": [120, 400]},
       "output": {"checkpoint_interval": "0.015 s", "flush_every": 4}}


class PeakAndCount(Observer):
    """Peak contact force per node (written whole) and the number of nodes on the wall at each
    step (its own unlimited dimension)."""

    name = "peak_and_count"

    def __init__(self, prep):
        self.nn = prep.mesh.n_nodes
        self.peak = np.zeros(self.nn)
        self.steps = 0

    def dimensions(self):
        return {"node": self.nn, "test_step": None}

    def variables(self):
        return [Variable("test_peak_force", ("node",), "N", "largest wall contact force"),
                Variable("test_nodes_on_wall", ("test_step",), "1", "nodes touching the wall"),
                Variable("test_time", ("test_step",), "s", "time of the sample")]

    def step(self, s, writer):
        np.maximum(self.peak, s.contact_force, out=self.peak)
        self.steps += 1
        writer.append(self.name, "test_step", np.array([(s.contact_force > 0).sum(), s.t]))

    def write(self, writer):
        writer.put("test_peak_force", self.peak)

    def state_dict(self):
        return {"peak": self.peak, "steps": self.steps}

    def load_state(self, d):
        self.peak[:] = d["peak"]
        self.steps = int(d["steps"])


def _run(path, **kw):
    case = short_well(SIM)
    prep = prepare(case)
    return run_transient(case, path, prepared=prep, observers=[PeakAndCount(prep)], **kw)


def test_a_plugged_in_observer_writes_its_variables_and_resumes(tmp_path):
    full = _run(tmp_path / "full.nc")
    part = tmp_path / "part.nc"
    _run(part, max_steps=17)           # checkpoint at step 10; 11..17 are repeated on resume
    _run(part, resume=True)
    with xr.open_dataset(full) as a, xr.open_dataset(part) as b:
        assert a["test_peak_force"].attrs["units"] == "N"
        assert a.sizes["test_step"] == 30 == b.sizes["test_step"]      # one sample per step
        # the observer saw the same contact forces as the standard profiles
        np.testing.assert_array_equal(a["test_peak_force"].values, a["contact_force_max"].values)
        assert a["contact_force_max"].values.max() > 0        # the case does touch the wall
        np.testing.assert_allclose(a["test_time"].values, np.arange(1, 31) * 1.5e-3, rtol=1e-12)
        # resumed = uninterrupted (same arithmetic: the checkpoint restores the observer's state)
        np.testing.assert_allclose(b["test_peak_force"].values, a["test_peak_force"].values, rtol=1e-9)
        np.testing.assert_array_equal(b["test_nodes_on_wall"].values, a["test_nodes_on_wall"].values)
        for name in ("collision_count", "collision_force_max", "collision_duration_mean", "collision_histogram"):
            np.testing.assert_allclose(b[name].values, a[name].values, rtol=1e-9, err_msg=name)
        # the standard variables are still there under their names
        for name in ("hook_load", "contact_force", "snap_u", "impacts_per_m", "node_md", "monitor_md"):
            assert name in a.variables


def test_two_observers_may_not_claim_one_variable():
    case = short_well(SIM)
    prep = prepare(case)

    class Clash(Observer):
        name = "clash"

        def variables(self):
            return [Variable("hook_load", ("time",), "N", "a second hook load")]

    with pytest.raises(ValueError, match="hook_load"):
        Observers(prep, default_observers(prep) + [Clash()]).layout()
