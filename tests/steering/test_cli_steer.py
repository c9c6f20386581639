"""``drillstring steer``: files, columns (the issue's contract), figure, bad input."""
from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "examples" / "bent_motor_well_b" / "case.toml"


def _run(*args):
    return subprocess.run([sys.executable, "-m", "drillstring.cli", *map(str, args)], capture_output=True, text=True)


def test_steer_writes_the_files_with_the_contract_columns(tmp_path):
    r = _run("steer", CASE, "--toolfaces", "8", "-o", tmp_path)
    assert r.returncode == 0, r.stderr
    assert "resultant" in r.stdout
    rows = list(csv.DictReader((tmp_path / "steering.csv").open()))
    assert len(rows) == 8
    for col in ("toolface_deg", "side_force_N", "build_force_N", "walk_force_N"):
        assert col in rows[0]
    assert [float(r["toolface_deg"]) for r in rows] == [45.0 * i for i in range(8)]
    summary = list(csv.DictReader((tmp_path / "steering_summary.csv").open()))
    assert len(summary) == 1
    for col in ("resultant_N", "direction_deg", "build_mean_N", "drop_mean_N"):
        assert float(summary[0][col]) == float(summary[0][col])      # a number, not NaN
    assert 0.0 <= float(summary[0]["direction_deg"]) < 360.0
    assert (tmp_path / "steering_polar.png").stat().st_size > 10_000


def test_steer_bad_input_is_one_line(tmp_path):
    r = _run("steer", CASE, "--toolfaces", "0", "-o", tmp_path)
    assert r.returncode == 2 and "--toolfaces" in r.stderr and "Traceback" not in r.stderr
