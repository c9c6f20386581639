"""The same unbalanced collar run with the explicit central-difference integrator (lumped mass,
dt far below its limit) and with generalized-α (consistent mass, ρ∞ = 1): the same orbit."""
from __future__ import annotations

import numpy as np
import xarray as xr

from drillstring.transient import run_transient

from transient_cases import vertical_collar

BASE = {"run": "off_bottom", "duration": "0.1 s", "unbalance": "1 mm", "damping": {"beta": 0.0},
        "monitor": {"md": [6.0], "stabilizers": False}, "output": {"monitor_interval": "1 ms"}}


def test_central_difference_and_generalized_alpha_agree(tmp_path):
    runs = {}
    for name, extra in (("cd", {"integrator": "central_difference", "dt": "2e-5 s"}),
                        ("ga", {"dt": "1e-4 s", "rho_inf": 1.0})):
        with xr.open_dataset(run_transient(vertical_collar(dict(BASE, **extra)), tmp_path / f"{name}.nc")) as ds:
            runs[name] = (ds["v"].values[:, 0], ds["w"].values[:, 0], ds["time"].values)
    (v1, w1, t1), (v2, w2, t2) = runs["cd"], runs["ga"]
    np.testing.assert_allclose(t1, t2, atol=1e-12)
    scale = max(np.abs(v1).max(), np.abs(w1).max())
    assert scale > 1e-5                      # the unbalance does move the collar (≈ 0.17 mm)
    # 0.5 % of the orbit: lumped (explicit) against consistent (implicit) mass on 1 m elements
    # shifts the lateral frequencies by ~1e-4; the time-step errors are O(dt²) ≈ 1e-6 here
    assert np.abs(v1 - v2).max() < 5e-3 * scale
    assert np.abs(w1 - w2).max() < 5e-3 * scale
