"""Torsional stick-slip from the velocity-weakening bit law (short well, spin imposed at 30 r/min).

Linear stability of steady drilling (outside check): the bit torque's slope at the set speed,
dT/dω = −μ_b R_b W (1 − r) e^(−Ω/ω_c)/ω_c, is negative damping on the string's first torsional
mode. With r = 0.5 it is −198 N·m·s/rad, far more than the string's own torsional damping (no
mud; Rayleigh β k_t = 2×10⁻⁴ s × GJ/L ≈ 1 kN·m/rad ≈ 0.2 N·m·s/rad), so steady rotation is
unstable and the bit falls into stick-slip; with r = 1 (no weakening) the slope is zero and
the steady state holds. Signature of stick-slip: the bit nearly stops, then overshoots to
well above the surface speed (twice and more, as in field and lab records).
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from drillstring.transient import postprocess as pp
from drillstring.transient import run_transient

from transient_cases import short_well


def _run(tmp_path, r):
    sim = {"run": "drilling", "duration": "6 s", "dt": "2 ms", "wob": "50 kN", "top_drive": {"rpm": "30 rpm"},
           "bit": {"law": "rate_independent", "mu_bit": 1.0, "weakening_ratio": r, "omega_c": 2.0},
           "monitor": {"md": [250]}, "output": {"snapshot_interval": "1 s"}}
    return xr.open_dataset(run_transient(short_well(sim), tmp_path / f"r{r}.nc"))


def test_velocity_weakening_bit_drives_stick_slip(tmp_path):
    omega = np.pi     # 30 r/min
    slope = -1.0 * 0.0762 * 50e3 * 0.5 * np.exp(-omega / 2.0) / 2.0
    assert slope < -100.0                                  # the negative damping of the docstring
    with _run(tmp_path, 1.0) as steady, _run(tmp_path, 0.5) as weak:
        s_steady = pp.stick_slip(steady, t_from=2.0)["bit"]
        s_weak = pp.stick_slip(weak, t_from=2.0)["bit"]
        late = weak["time"].values >= 2.0
        bit = weak["bit_spin"].values[late]
    assert s_steady < 0.2          # start-up ringing only: ±10 % of the speed at most
    assert s_weak > 1.0            # the bit speed swings by more than its mean
    assert bit.min() < 0.1 * omega and bit.max() > 2.0 * omega
