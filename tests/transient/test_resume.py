"""A run interrupted after N steps and resumed from its checkpoint repeats the uninterrupted run."""
from __future__ import annotations

import numpy as np
import xarray as xr

from drillstring.transient import run_transient
from drillstring.transient.output import checkpoint_path

from transient_cases import short_well

SIM = {"run": "drilling", "duration": "0.09 s", "bit": {"law": "rgd"},
       "monitor": {"md": [120, 250, 400]}, "output": {"checkpoint_interval": "0.03 s", "snapshot_interval": "0.015 s",
                                                        "flush_every": 8}}


def test_killed_run_resumes_and_matches(tmp_path):
    full = run_transient(short_well(SIM), tmp_path / "full.nc")
    part = tmp_path / "part.nc"
    # stop after 31 steps: the last checkpoint is at step 20, samples 21..31 were also written
    run_transient(short_well(SIM), part, max_steps=31)
    assert checkpoint_path(part).exists()
    with xr.open_dataset(part) as ds:
        assert ds.attrs["complete"] == 0
        assert ds.sizes["time"] == 32                  # what was written before the stop is kept
    run_transient(short_well(SIM), part, resume=True)
    with xr.open_dataset(full) as a, xr.open_dataset(part) as b:
        assert b.attrs["complete"] == 1
        assert a.sizes["time"] == b.sizes["time"] == 61
        assert a.sizes["snapshot"] == b.sizes["snapshot"]
        # the resumed run refactorizes at the checkpoint exactly as the uninterrupted one does,
        # so the arithmetic is the same: equal to round-off
        for name in ("radial", "whirl_angle", "contact_force", "axial_force", "torque"):
            np.testing.assert_allclose(b[name].values, a[name].values, rtol=1e-9, atol=1e-12, err_msg=name)
        for name in ("wob", "tob", "hook_load", "bit_spin"):
            np.testing.assert_allclose(b[name].values, a[name].values, rtol=1e-9, atol=1e-9, err_msg=name)
        np.testing.assert_allclose(b["impacts"].values, a["impacts"].values)
        np.testing.assert_allclose(b["contact_force_mean"].values, a["contact_force_mean"].values, rtol=1e-9,
                                   atol=1e-9)
