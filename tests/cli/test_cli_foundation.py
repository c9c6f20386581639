"""The CLI: check and well on the examples; bad input exits non-zero with one clear line."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
JINQIAN = ROOT / "examples" / "jinqian_511_7_h1" / "case.toml"


def _run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "drillstring.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd)


def test_check_summarizes_the_case():
    r = _run("check", JINQIAN)
    assert r.returncode == 0, r.stderr
    assert "case is valid" in r.stdout
    assert "2844.0 m MD" in r.stdout and "1982.0 m TVD" in r.stdout


def test_well_writes_table_and_figures(tmp_path):
    r = _run("well", JINQIAN, "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    for name in ("trajectory.csv", "string.csv", "vertical_section.png", "plan_view.png",
                 "path_3d.png", "dls.png", "string_schematic.png"):
        assert (tmp_path / name).stat().st_size > 0, name


def test_bad_input_gives_a_typed_message_and_no_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(JINQIAN.read_text().replace('blade_od = "146.1 mm"', 'blade_od = "160 mm"'))
    r = _run("check", bad)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert "string.component[2].blade_od" in r.stderr and "larger than the hole" in r.stderr
    r = _run("check", tmp_path / "missing.toml")
    assert r.returncode == 2 and "cannot be read" in r.stderr


def test_report_runs_every_quick_analysis(tmp_path):
    case = ROOT / "examples" / "deepwater_riser" / "case.toml"
    r = _run("report", case, "--out", tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    for rel in ("well/trajectory.csv", "tnd/tnd_summary.csv", "static/static.nc", "modal/modes.csv",
                "modal/campbell.png"):
        assert (tmp_path / rel).stat().st_size > 0, rel
    r = _run("report", case, "--out", tmp_path, "--skip", "nonsense")
    assert r.returncode == 2 and "--skip" in r.stderr


def test_run_and_plot_dispatch_to_the_lumped_model(tmp_path):
    case = ROOT / "examples" / "pz5_2d" / "case.toml"   # model = "lumped"
    out = tmp_path / "lumped.nc"
    r = _run("run", case, "--out", out, "--duration", "1")
    assert r.returncode == 0, r.stderr[-2000:]
    import xarray as xr

    from drillstring.case import load_case
    c = load_case(case)
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["model"] == "lumped" and ds.sizes["time"] > 100
        # the case's WOB, rpm and bit depth reached the model (lumped_from_case)
        assert float(ds.attrs["wob"]) == c.operation.wob
        assert float(ds.attrs["top_drive_speed"]) == c.operation.rpm
        assert float(ds.attrs["bit_depth"]) == c.bit_depth
    r = _run("plot", out, "--out", tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    assert (tmp_path / "lumped_bha.png").exists()
