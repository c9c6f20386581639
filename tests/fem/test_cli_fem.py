"""``drillstring static`` and ``drillstring modal`` on the BHA example: tables, files, bad input."""
import subprocess
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parents[2]
BHA = ROOT / "examples" / "bent_motor_well_b" / "case.toml"


def _run(*args):
    return subprocess.run([sys.executable, "-m", "drillstring.cli", *map(str, args)], capture_output=True, text=True)


def test_static_command_writes_result_and_figures(tmp_path):
    r = _run("static", BHA, "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert "FE static equilibrium" in r.stdout and "rotary_drilling" in r.stdout
    for name in ("static.nc", "static_summary.csv", "deflection.png", "contact_force.png", "force_torque.png"):
        assert (tmp_path / name).stat().st_size > 0, name


def test_modal_command_and_bad_order(tmp_path):
    r = _run("modal", BHA, "--out", tmp_path, "--modes", "6", "--rpm", "0,60,120")
    assert r.returncode == 0, r.stderr
    assert "natural frequencies" in r.stdout
    for name in ("modal.nc", "modes.csv", "campbell.png", "mode_shapes.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    r = _run("modal", BHA, "--out", tmp_path, "--orders", "0")
    assert r.returncode == 2 and "modal.orders" in r.stderr
