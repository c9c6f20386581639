"""The PI top drive: a run started in steady rotation stays in balance, and the motor torque
equals the torque the imposed-speed run needs at the surface (steady rotation: the drive
carries the string's torque, nothing accelerates)."""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from drillstring.transient import run_transient
from drillstring.controls import saturate
from drillstring.transient.topdrive import ramp_motion

from transient_cases import short_well

SIM = {"run": "drilling", "duration": "0.3 s", "monitor": {"md": [250]}, "output": {"snapshot_interval": "0.1 s"}}


def test_pi_top_drive_holds_speed_and_carries_the_surface_torque(tmp_path):
    imp = run_transient(short_well(SIM), tmp_path / "imposed.nc")
    pi = run_transient(short_well(dict(SIM, top_drive={"model": "pi"})), tmp_path / "pi.nc")
    with xr.open_dataset(imp) as a, xr.open_dataset(pi) as b:
        omega = 2 * np.pi                      # 60 rpm
        # a stiff controller (k_p = 50 kN·m·s/rad) on a balanced start: speed error below 1 %
        assert np.max(np.abs(b["top_spin"].values - omega)) < 0.01 * omega
        tau = b["top_drive_torque"].values
        t_surf = a["surface_torque"].values
        assert tau[0] == pytest.approx(t_surf[0], rel=0.02)     # τ₀ = the static surface torque
        # mean over the run: the drive carries the surface torque of the imposed run (2 %: the
        # top inertia's share of the small speed fluctuations)
        assert tau.mean() == pytest.approx(t_surf.mean(), rel=0.02)


def test_ramp_motion_and_saturation():
    m = ramp_motion(1.0, 3.0, 2.0)
    x, v, a = m(1.0)
    assert (x, v, a) == pytest.approx((1.0 + 0.5, 2.0, 1.0))
    x, v, a = m(4.0)
    assert (x, v, a) == pytest.approx((4.0 + 6.0, 3.0, 0.0))     # 0.5 (1+3) 2 = 4 m at 2 s, then 3 m/s
    y, dy = saturate(0.5, 10.0)
    assert y == pytest.approx(0.5, rel=1e-9) and dy == pytest.approx(1.0, rel=1e-9)
    y, dy = saturate(1e6, 10.0)
    assert y == pytest.approx(10.0, rel=1e-6)
    h = 1e-6
    assert dy == pytest.approx((saturate(1e6 + h * 1e6, 10.0)[0] - saturate(1e6 - h * 1e6, 10.0)[0]) / (2 * h * 1e6),
                               abs=1e-12)
