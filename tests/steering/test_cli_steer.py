"""``drillstring steer``: files, columns (the issue's contract), figure, bad input."""
from __future__ import annotations

import csv
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "examples" / "bent_motor_well_b" / "case.toml"


def _run(capsys, monkeypatch, *args):
    """The console script in this process (a fresh interpreter spends ~10 s importing): exit code, out, err."""
    from drillstring.cli import main
    monkeypatch.setattr(sys, "argv", ["drillstring", *map(str, args)])
    with pytest.raises(SystemExit) as e:
        main()
    out = capsys.readouterr()
    return e.value.code, out.out, out.err


def test_steer_writes_the_files_with_the_contract_columns(tmp_path, capsys, monkeypatch):
    code, out, err = _run(capsys, monkeypatch, "steer", CASE, "--toolfaces", "8", "-o", tmp_path)
    assert code in (0, None), err
    assert "resultant" in out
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


def test_steer_bad_input_is_one_line(tmp_path, capsys, monkeypatch):
    code, out, err = _run(capsys, monkeypatch, "steer", CASE, "--toolfaces", "0", "-o", tmp_path)
    assert code == 2 and "--toolfaces" in err and "Traceback" not in err
