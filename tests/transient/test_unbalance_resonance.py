"""Lateral: a spinning collar with mass unbalance in a vertical hole, run below, at and above the
first forward critical speed that the modal analysis (fem/modal.py, Campbell diagram about
the static state) predicts. The steady orbit radius peaks where the modal analysis puts it."""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from drillstring.fem.modal import campbell, critical_speeds, dof_labels
from drillstring.transient import prepare, run_transient

from transient_cases import vertical_collar

ZETA = 0.03


def _sim(rpm, alpha):
    return {"run": "off_bottom", "duration": "6 s", "dt": "2 ms", "unbalance": "1 mm",
            "top_drive": {"rpm": rpm}, "damping": {"alpha": alpha, "beta": 0.0},
            "monitor": {"md": [6.0], "stabilizers": False}, "output": {"snapshot_interval": "1 s"}}


def test_unbalance_resonance_at_modal_critical_speed(tmp_path):
    p = prepare(vertical_collar(_sim(100.0, 0.0)))
    m = p.model
    # axial force of the static state (hanging collar: tension from its own weight)
    qs = np.zeros(m.n_nodes * 6)
    qs[m.free] = p.q0
    P = m.axial_forces(qs)
    kinds, vi, wi = dof_labels(m)
    K = m.linear_stiffness(axial_force=P)
    spins = np.linspace(5.0, 60.0, 23)
    cd = campbell(K, m.mass(), m.gyroscopic_matrix(), spins, 8, dof_kind=kinds, v_idx=vi, w_idx=wi)
    crit = [c for c in critical_speeds(cd) if c["kind"] == "lateral" and c["whirl"] == "forward"]
    assert crit, "no forward lateral critical speed in range"
    wc = crit[0]["spin"]
    alpha = 2 * ZETA * wc                 # Rayleigh mass damping: ζ = α / (2ω) at the critical speed
    ratios = np.array([0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15])
    amp = []
    for r in ratios:
        case = vertical_collar(_sim(float(r * wc), alpha))
        path = run_transient(case, tmp_path / f"r{r:.2f}.nc")
        with xr.open_dataset(path) as ds:
            late = ds["time"].values > 4.5         # start-up transient decays as e^(−ζωt) ≈ e^(−3.8)
            amp.append(float(ds["radial"].values[late, 0].max()))
    amp = np.array(amp)
    k = int(np.argmax(amp))
    assert 0 < k < len(ratios) - 1, f"no interior peak: {amp}"
    # parabola through the three points around the peak (log amplitude)
    y = np.log(amp[k - 1:k + 2])
    x = ratios[k - 1:k + 2]
    c2, c1, _ = np.polyfit(x, y, 2)
    peak = -c1 / (2 * c2)
    # 3 %: the 5 % grid with a parabola fit (≈ 1 %), the damped peak shift 1/√(1−2ζ²) − 1 ≈ 0.1 %,
    # and the finite averaging window
    assert peak == pytest.approx(1.0, abs=0.03)
    # a real resonance: well off the critical speed the orbit is several times smaller
    # (single-mode theory with ζ = 3 %: |H(0.85)|/|H(1)| ≈ 0.15 and |H(1.15)|/|H(1)| ≈ 0.25)
    assert amp[0] < 0.4 * amp[k] and amp[-1] < 0.5 * amp[k]
