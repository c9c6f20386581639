"""A state that leaves the hole by more than the contact law is good for is not accepted."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "transient"))
from transient_cases import short_well  # noqa: E402

from drillstring.transient import prepare  # noqa: E402
from drillstring.transient.resume import PENETRATION_LIMIT, StateLimitError, check_in_hole  # noqa: E402


@pytest.fixture(scope="module")
def prep():
    return prepare(short_well({"run": "drilling", "duration": "0.03 s"}))


def _state(prep):
    m = prep.model
    qf, _, _ = m.expand(prep.q0, 0.0, prep.v0)
    return m, qf.copy()


def test_the_static_state_is_accepted(prep):
    m, qf = _state(prep)
    check_in_hole(m, qf, 0.0, prep.mesh.node_md)     # in contact, but a fraction of a mm into the wall


def test_a_node_beyond_the_limit_is_refused_by_name(prep):
    m, qf = _state(prep)
    k = len(m.contact_nodes) // 2
    n = int(m.contact_nodes[k])
    radius = float((np.asarray(m.contact.radius, float) * np.ones(m.n_nodes))[n])
    # just past the limit (1.05 x) towards the high side: refused, naming the node and its MD
    qf[6 * n + 1] = m.contact_clearance[k] + 1.05 * PENETRATION_LIMIT * radius
    qf[6 * n + 2] = 0.0
    with pytest.raises(StateLimitError) as exc:
        check_in_hole(m, qf, 0.01, prep.mesh.node_md)
    assert exc.value.node == n and exc.value.limit == "penetration"
    assert f"node {n}" in str(exc.value) and f"MD {prep.mesh.node_md[n]:.1f} m" in str(exc.value)
    # just inside the limit (0.95 x): accepted
    qf[6 * n + 1] = m.contact_clearance[k] + 0.95 * PENETRATION_LIMIT * radius
    check_in_hole(m, qf, 0.01, prep.mesh.node_md)


def test_a_non_finite_state_is_refused(prep):
    m, qf = _state(prep)
    qf[6 * int(m.contact_nodes[0]) + 2] = np.nan
    with pytest.raises(StateLimitError):
        check_in_hole(m, qf, 0.01, prep.mesh.node_md)


def _fail_at(n_first, always=False):
    """A stand-in for check_in_hole that refuses its n-th call (or every call from it on)."""
    from drillstring.transient import resume
    calls = [0]

    def check(model, qf, t, node_md):
        calls[0] += 1
        if calls[0] == n_first or (always and calls[0] >= n_first):
            raise StateLimitError(f"test refusal at t = {t:g}", "penetration", 1, float(node_md[1]))
        return resume.check_in_hole(model, qf, t, node_md)
    return check


def test_a_rejected_step_is_retried_in_substeps_then_stops_with_the_typed_error(tmp_path, monkeypatch):
    import json

    import xarray as xr

    from drillstring.transient import run as runmod
    from drillstring.transient import run_transient
    sim = {"run": "off_bottom", "duration": "0.015 s", "monitor": {"md": [100, 300]}}
    # the solver's own (Python) steps, where check_in_hole is called: a compiled batch checks the
    # hole in its own kernel and hands a refused step to this path (tests/transient/test_batch_steps.py)
    ref = run_transient(short_well(sim), tmp_path / "ref.nc", batches=False)
    # refused once (step 5): retried in substeps of dt/8 and accepted; the run completes
    monkeypatch.setattr(runmod, "check_in_hole", _fail_at(5))
    once = run_transient(short_well(sim), tmp_path / "once.nc", batches=False)
    with xr.open_dataset(ref) as a, xr.open_dataset(once) as b:
        assert b.attrs["complete"] == 1 and b.sizes["time"] == a.sizes["time"] == 11
        assert json.loads(b.attrs["run_summary_json"])["rejected_substeps"] >= 1
        # the retried step is integrated in 8 substeps instead of 1: the same motion to the
        # integrator's accuracy (second order in dt: (dt/8)^2 vs dt^2 on a smooth, 10-step run)
        np.testing.assert_allclose(b["hook_load"].values, a["hook_load"].values, rtol=1e-4)
    # refused again after the retry: the run stops with the typed error naming the limit
    monkeypatch.setattr(runmod, "check_in_hole", _fail_at(5, always=True))
    with pytest.raises(StateLimitError) as exc:
        run_transient(short_well(sim), tmp_path / "stop.nc", batches=False)
    assert exc.value.limit == "penetration" and "test refusal" in str(exc.value)
