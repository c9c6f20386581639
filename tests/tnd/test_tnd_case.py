"""The T&D analysis on real case objects: adapter, buoyancy, hole sections, tool joints, broomstick, CSV."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from drillstring.case import load_case
from drillstring.errors import CaseError
from drillstring.tnd import broomstick_case, evaluate_case
from drillstring.tnd.adapter import case_stations
from drillstring.tnd.result import CSV_COLUMNS

ROOT = Path(__file__).resolve().parents[2]
JINQIAN = ROOT / "examples" / "jinqian_511_7_h1" / "case.toml"


@pytest.fixture(scope="module")
def case():
    return load_case(JINQIAN)


def static_by_quadrature(case, mud_density: float) -> float:
    """Buoyed weight integrated along TVD with the string's own buoyed_weight (independent path)."""
    ds, traj = case.drillstring(), case.trajectory()
    md = np.linspace(0.0, ds.bit_md, 200_001)
    mid = 0.5 * (md[1:] + md[:-1])
    cos_inc = np.cos(traj.at(mid).inc)
    return float(np.sum(ds.buoyed_weight(mid, mud_density, case.g) * cos_inc * np.diff(md)))


def test_gas_case_static_hook_load_is_air_weight_along_tvd(case):
    assert case.mud.density == 0.0
    res = evaluate_case(case)
    # midpoint quadrature with 1.4 cm steps on piecewise-constant weight: ~1e-5 relative
    assert res["rotating_off_bottom"].hook_load == pytest.approx(static_by_quadrature(case, 0.0), rel=1e-4)
    # with gas there is no buoyancy, so the drag ordering is not an artefact of buoyancy
    assert res["pick_up"].hook_load > res["rotating_off_bottom"].hook_load > res["slack_off"].hook_load


def test_mud_buoyancy_scales_the_static_load(case):
    heavy = case.replace(**{"mud.density": 1200.0})
    rho = {p.rho for p in case.drillstring().components}
    assert rho == {7850.0}   # one steel, so buoyancy is one factor
    r0 = evaluate_case(case)["rotating_off_bottom"].hook_load
    r1 = evaluate_case(heavy)["rotating_off_bottom"].hook_load
    assert r1 / r0 == pytest.approx(1.0 - 1200.0 / 7850.0, rel=1e-12)


def test_friction_per_hole_section_and_tool_joint_torque_radius(case):
    hole = case.model_dump(by_alias=True)["hole"][0]
    cased = dict(hole, kind="casing", md_bottom=1700.0, friction=0.2, diameter=0.16)
    open_ = dict(hole, md_top=1700.0, friction=0.4)
    c2 = case.replace(hole=[cased, open_])
    model = case_stations(c2, spacing=10.0)
    mid = 0.5 * (model.md[1:] + model.md[:-1])
    assert np.all(model.mu[mid < 1700.0] == 0.2) and np.all(model.mu[mid > 1700.0] == 0.4)
    p = c2.drillstring().at(mid)
    dp = p.tool_joint_od > 0
    assert np.any(dp)
    assert np.allclose(model.r_torque[dp], 0.5 * p.tool_joint_od[dp])     # tool-joint OD is the torque radius
    # raising the cased-hole friction (casing reaches into the build) raises the pick-up drag
    base = evaluate_case(c2).drag("pick_up")
    assert evaluate_case(case.replace(hole=[dict(cased, friction=0.3), open_])).drag("pick_up") > base


def test_bit_depth_beyond_td_and_friction_override_errors(case):
    with pytest.raises(CaseError, match=r"bit_depth.*TD"):
        evaluate_case(case, bit_depth=case.td + 10.0)
    with pytest.raises(CaseError, match="friction"):
        evaluate_case(case, friction=-0.2)


def test_broomstick_runs_the_string_in(case):
    depths = np.array([600.0, 1200.0, 2000.0, case.td])
    b = broomstick_case(case, bit_depths=depths, frictions=(0.2, 0.3), spacing=1.0)
    full = evaluate_case(case, friction=0.3)
    j = {n: k for k, n in enumerate(b.cases)}
    assert b.hook_load[1, j["pick_up"], -1] == pytest.approx(full["pick_up"].hook_load, rel=1e-12)
    # in the vertical section every off-bottom case gives the buoyed (air) weight of that string
    ds = case.drillstring()
    for k, d in enumerate(depths[:2]):
        s = np.linspace(0.0, d, 40_001)
        mid = 0.5 * (s[1:] + s[:-1])
        weight = np.sum(ds.buoyed_weight(mid + ds.bit_md - d, 0.0, case.g) * np.diff(s))  # BHA at the bottom
        for name in ("pick_up", "slack_off", "rotating_off_bottom"):
            assert b.hook_load[:, j[name], k] == pytest.approx(weight, rel=1e-4)   # quadrature as above
    # deeper in the build, friction opens the broomstick: pick-up > rotating > slack-off, wider at higher mu
    spread = b.hook_load[:, j["pick_up"], -1] - b.hook_load[:, j["slack_off"], -1]
    assert spread[1] > spread[0] > 0


def test_tidy_csv_round_trip(case, tmp_path):
    res = evaluate_case(case, spacing=10.0)
    path = res.to_csv(tmp_path / "tnd.csv")
    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == CSV_COLUMNS
    assert len(rows) == res.md.size * len(res.cases)
    pu = [r for r in rows if r["load_case"] == "pick_up"]
    assert float(pu[0]["axial_force_N"]) == pytest.approx(res["pick_up"].hook_load, rel=1e-5)  # 6 digits
    assert path.with_suffix(".json").exists()


def test_cli_tnd_writes_table_csv_and_figures(tmp_path):
    from typer.testing import CliRunner

    from drillstring.cli import app
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["tnd", str(JINQIAN), "--out", str(out), "--depths", "3", "--spacing", "5"])
    assert result.exit_code == 0, result.output
    assert "pick_up" in result.output and "hook" in result.output
    for name in ("tnd.csv", "tnd_summary.csv", "broomstick.csv", "force_torque.png", "side_force.png",
                 "broomstick.png"):
        assert (out / name).stat().st_size > 0, name


def _full_string_examples():
    out = []
    for p in sorted((ROOT / "examples").glob("*/case.toml")):
        try:
            c = load_case(p)
        except CaseError:
            continue
        if c.string.reaches_surface:
            out.append(p)
    return out


@pytest.mark.parametrize("path", _full_string_examples(), ids=lambda p: p.parent.name)
def test_every_full_string_example_runs(path):
    res = evaluate_case(load_case(path), spacing=5.0)
    hl = res.hook_loads()
    assert hl["pick_up"] >= hl["rotating_off_bottom"] >= hl["slack_off"]
    assert all(np.isfinite(v) for v in hl.values())


def test_bha_only_case_integrates_the_bha_alone():
    """A string that does not reach surface: the force at its top is the BHA's own weight
    along TVD (rotating, no axial friction) — not a string extended to the top of the survey."""
    from pathlib import Path

    import numpy as np

    from drillstring.case import load_case
    from drillstring.tnd import evaluate_case

    case = load_case(Path(__file__).resolve().parents[2] / "examples" / "bent_motor_well_b" / "case.toml")
    ds = case.drillstring()
    res = evaluate_case(case, spacing=0.5)
    assert res.md[0] == np.float64(ds.top_md) or abs(res.md[0] - ds.top_md) < 1e-6
    md = np.linspace(ds.top_md, ds.bit_md, 4001)
    w = ds.buoyed_weight(md, case.mud.density, case.g)
    tvd = case.trajectory().at(md).xyz[:, 2]
    weight_along_tvd = float(np.sum(0.5 * (w[1:] + w[:-1]) * np.diff(tvd)))
    rot = [r for r in res.summary_rows() if r["load_case"] == "rotating_off_bottom"][0]
    # 0.5 %: trapezoidal weight on a 3 cm grid vs the kernel's exact arc integration
    assert abs(rot["hook_load_N"] - weight_along_tvd) < 5e-3 * weight_along_tvd
