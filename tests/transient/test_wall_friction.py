"""Wall friction with a static coefficient and the Stribeck fall to the kinetic one (seed 001
Table 1 gives μ_s = 0.45, μ_d = 0.35): a string at rest in a build-and-hold well, its top
spun up from rest over 1.5 s to 30 rpm, off bottom. Against plain Coulomb friction (μ_s = μ):
the break-out torque at the surface is higher, the torque once rotating is the same (the
kinetic coefficient carries it), and the velocity weakening feeds the torsional oscillation."""
from __future__ import annotations

import numpy as np
import xarray as xr

from drillstring.transient import run_transient

from transient_cases import short_well


def _spin_up(tmp_path, ratio):
    sim = {"run": "off_bottom", "duration": "5 s", "dt": "2 ms", "friction_static_ratio": ratio,
           "friction_stribeck_speed": "0.05 m/s",
           "top_drive": {"rpm": "30 rpm", "ramp_time": "1.5 s", "start_rotating": False},
           "monitor": {"md": [250]}, "output": {"snapshot_interval": "1 s"}}
    with xr.open_dataset(run_transient(short_well(sim), tmp_path / f"r{ratio}.nc")) as d:
        t, T, bit = d.time.values, d.surface_torque.values, d.bit_spin.values
    late = t > 4.0
    return T.max(), T[late].mean(), np.ptp(bit[late])


def test_static_friction_raises_breakout_torque_not_the_rotating_torque(tmp_path):
    peak_c, steady_c, swing_c = _spin_up(tmp_path, 1.0)
    peak_s, steady_s, swing_s = _spin_up(tmp_path, 1.3)
    # break-out: more torque to start the string turning (not all of it breaks away at once,
    # so less than the full 30 % of μ_s/μ)
    assert peak_s > 1.05 * peak_c
    # rotating: the kinetic coefficient in both runs (mean of the last second; 3 % for the
    # torsional oscillation that is still there)
    assert abs(steady_s - steady_c) < 0.03 * steady_c
    # velocity weakening feeds the torsional oscillation of the bit
    assert swing_s > 1.5 * swing_c


def test_static_friction_below_kinetic_is_refused():
    import pytest

    from drillstring.errors import CaseError
    from drillstring.transient.spec import simulation_spec
    for bad, field in (({"friction_static_ratio": 0.8}, "simulation.friction_static_ratio"),
                       ({"friction_stribeck_speed": "0 m/s"}, "simulation.friction_stribeck_speed")):
        with pytest.raises(CaseError) as e:
            simulation_spec(short_well(bad))
        assert e.value.field == field
