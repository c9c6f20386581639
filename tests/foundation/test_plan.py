"""Well-plan generator: vertical, build at a rate to a target, hold; the seed-000 curvature sweep."""
from pathlib import Path

import numpy as np
import pytest

from drillstring.case import load_case
from drillstring.errors import CaseError
from drillstring.well.plan import Segment, WellPlan, replace_build_rate

DEG30 = np.radians(1.0) / 30.0  # 1°/30 m in rad/m
JINQIAN = Path(__file__).resolve().parents[2] / "examples" / "jinqian_511_7_h1" / "case.toml"


def _plan(rate_deg30=3.0, td=3000.0):
    return WellPlan((Segment("vertical", to_md=1000.0),
                     Segment("build", build_rate=rate_deg30 * DEG30, to_inc=np.pi / 2),
                     Segment("hold", to_md=td)), td=td)


def test_vertical_build_horizontal_matches_the_circle():
    traj = _plan().trajectory()
    R = 1 / (3 * DEG30)  # 572.96 m
    eob = 1000 + np.pi / 2 * R
    p = traj.at([eob, 3000.0])
    assert np.degrees(p.inc[0]) == pytest.approx(90.0, abs=1e-9)
    assert p.xyz[0, 2] == pytest.approx(1000 + R, abs=1e-6)   # TVD at end of build
    assert p.xyz[1, 2] == pytest.approx(1000 + R, abs=1e-6)   # horizontal: TVD constant
    assert p.xyz[1, 0] == pytest.approx(R + 3000 - eob, abs=1e-6)
    np.testing.assert_allclose(traj.dls_deg_per_30m[(traj.md > 1000) & (traj.md <= eob - 1e-6)], 3.0, atol=1e-9)


def test_build_and_turn_segment():
    plan = WellPlan((Segment("vertical", to_md=500.0),
                     Segment("build_turn", build_rate=2 * DEG30, turn_rate=3 * DEG30, length=600.0)),
                    azimuth=np.radians(350.0), station_step=10.0)
    traj = plan.trajectory()
    assert np.degrees(traj.inc[-1]) == pytest.approx(40.0)
    assert np.degrees(traj.azi[-1]) == pytest.approx((350 + 60) % 360)  # turned through north


def test_replace_build_rate_keeps_kickoff_target_and_td():
    base = _plan(3.0)
    for rate in (1.0, 4.0, 7.0, 10.0, 12.0):
        traj = replace_build_rate(base, rate * DEG30).trajectory()
        assert traj.td == pytest.approx(3000.0)
        assert traj.at([1000.0]).inc[0] == pytest.approx(0.0)
        assert traj.dls_deg_per_30m.max() == pytest.approx(rate, rel=1e-9)
        assert np.degrees(traj.inc.max()) <= 90 + 1e-9
    # at 1°/30 m the build (2700 m) does not finish before TD: the well ends mid-build
    slow = replace_build_rate(base, 1.0 * DEG30).trajectory()
    assert np.degrees(slow.inc[-1]) == pytest.approx((3000 - 1000) / 30.0)


def test_jinqian_plan_is_the_papers_geometry():
    traj = load_case(JINQIAN).trajectory()
    p = traj.at([1400.0, 2000.0, 2844.0])
    assert p.inc[0] == pytest.approx(0.0, abs=1e-12)          # vertical to 1400 m
    assert np.degrees(p.inc[1]) == pytest.approx(79.34, abs=0.01)  # end of the deflecting section
    assert p.xyz[2, 2] == pytest.approx(1982.0, abs=0.01)       # TVD at TD (paper: 1982 m)


def test_segment_errors():
    with pytest.raises(CaseError, match="non-zero rate"):
        Segment("build", build_rate=0.0, to_inc=1.0)
    with pytest.raises(CaseError, match="needs length, to_md"):
        Segment("hold")
    plan = WellPlan((Segment("vertical", to_md=1000.0), Segment("hold", to_md=900.0)))
    with pytest.raises(CaseError, match="no length left"):
        plan.trajectory()
