"""Start-up: `drillstring --help` and `drillstring check` import only what they need.

Checked through ``sys.modules`` of a fresh interpreter, not a wall-clock bound (the CI machine is
shared; benchmarks/bench_startup.py prints the times).
"""
from __future__ import annotations

import inspect
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("numba", "matplotlib", "xarray", "scipy", "h5py", "h5netcdf", "netCDF4", "plotly", "pandas", "dask")

_PROBE = """
import json, sys
sys.argv = ["drillstring"] + json.loads(sys.argv[1])
from drillstring.cli import main
try:
    main()
except SystemExit as exc:
    code = exc.code
else:
    code = 0
sys.stderr.write("\\nPROBE " + json.dumps({"code": code, "modules": sorted({m.split(".")[0] for m in sys.modules})}))
"""


def _probe(*args: str) -> tuple[dict, str]:
    r = subprocess.run([sys.executable, "-c", _PROBE, json.dumps(list(args))], capture_output=True, text=True,
                       cwd=ROOT, timeout=120)
    info = json.loads(r.stderr.rsplit("PROBE ", 1)[1])
    return info, r.stdout


def test_help_imports_no_model_nor_plotting_library():
    info, out = _probe("--help")
    assert info["code"] == 0
    assert not set(HEAVY) & set(info["modules"]), set(HEAVY) & set(info["modules"])
    from drillstring.cli import COMMAND_MODULES
    for name in COMMAND_MODULES:          # every command listed all the same
        assert name in out, name


def test_check_of_an_si_case_imports_neither_pint_nor_numba():
    # bent_motor_well_b: an FE case in SI units without a [simulation] table
    info, out = _probe("check", str(ROOT / "examples" / "bent_motor_well_b" / "case.toml"))
    assert info["code"] == 0 and "case is valid" in out
    assert not {"pint", *HEAVY} & set(info["modules"]), {"pint", *HEAVY} & set(info["modules"])


def test_check_of_a_transient_case_imports_neither_numba_nor_xarray():
    # Jinqian: [simulation] table with monitors, checked without building the transient model
    info, out = _probe("check", str(ROOT / "examples" / "jinqian_511_7_h1" / "case.toml"))
    assert info["code"] == 0 and "case is valid" in out
    assert not {"pint", *HEAVY} & set(info["modules"]), {"pint", *HEAVY} & set(info["modules"])


def test_check_of_a_lumped_case_imports_no_plotting_nor_solver():
    info, out = _probe("check", str(ROOT / "examples" / "pz5_2d" / "case.toml"))
    assert info["code"] == 0 and "case is valid" in out
    assert not {"pint", *HEAVY} & set(info["modules"]), {"pint", *HEAVY} & set(info["modules"])


EXAMPLE_CASES = sorted((ROOT / "examples").glob("*/case.toml"))


def test_examples_are_found():
    assert len(EXAMPLE_CASES) >= 7           # the parametrized test below must not pass empty


@pytest.mark.parametrize("case", EXAMPLE_CASES, ids=lambda p: p.parent.name)
def test_check_of_every_bundled_example_imports_no_model_library(case):
    # torsion_well_b included: its top drive's compiled PI law (numba) is loaded on the first step
    info, out = _probe("check", str(case))
    assert info["code"] == 0 and "case is valid" in out, out
    assert not set(HEAVY) & set(info["modules"]), set(HEAVY) & set(info["modules"])


@pytest.mark.parametrize("command", ["sweep", "map"])
def test_sweep_and_map_help_import_no_sweep_package(command):
    info, out = _probe(command, "--help")
    assert info["code"] == 0 and "--help" in out
    assert not {"xarray", "pandas", "dask"} & set(info["modules"]), set(HEAVY) & set(info["modules"])


def test_lazy_package_names_are_the_objects_not_the_submodules():
    # torsion.run_case and lumped.derive are both a submodule and a function of that name: the
    # package attribute is the function (as with the eager imports), whichever is imported first
    code = ("import drillstring.torsion.run_case, drillstring.lumped.derive\n"
            "from drillstring.torsion import run_case\nfrom drillstring.lumped import derive, LumpedParameters\n"
            "import drillstring.torsion as t, types\n"
            "assert callable(run_case) and not isinstance(run_case, types.ModuleType) and t.run_case is run_case\n"
            "assert callable(derive) and not isinstance(derive, types.ModuleType)\n"
            "assert 'simulate' in dir(t) and set(t.__all__) >= {'run_case', 'simulate', 'torsion_spec'}\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]


def test_help_lines_are_the_commands_own():
    """The light registry of cli.py says what each command's docstring says, and each module
    registers the command of its own name."""
    from drillstring import cli
    cli.load_all_commands()
    for module in cli.COMMAND_MODULES:
        assert cli._registered[module] == [module], module
    for info in cli.app.registered_commands:
        name = cli._command_name(info)
        doc = info.help or inspect.getdoc(info.callback)
        assert cli.COMMAND_HELP[name] == doc.split("\n\n")[0], name


def test_help_page_is_that_of_the_loaded_commands():
    env = {**os.environ, "COLUMNS": "100", "TERMINAL_WIDTH": "100"}

    def page(load_first: bool) -> str:
        code = ("import sys; sys.argv = ['drillstring', '--help']\nfrom drillstring import cli\n"
                + ("cli.load_all_commands()\n" if load_first else "") + "cli.main()")
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=env,
                           timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        return r.stdout

    assert page(load_first=False) == page(load_first=True)


def test_a_command_is_loaded_on_dispatch_and_a_typo_is_still_helped():
    from drillstring import cli
    r = CliRunner().invoke(cli.app, ["chek"])
    assert r.exit_code == 2 and "check" in r.output          # "Did you mean 'check'?"
    r = CliRunner().invoke(cli.app, ["tnd", "--help"], terminal_width=120)
    assert r.exit_code == 0 and "--spacing" in r.output      # the command's own options
    assert "tnd" in cli._registered


def test_report_passes_units_to_stages_registered_later():
    from drillstring import cli
    from drillstring.commands import report
    assert report._has_units_option(cli.app, "tnd")          # loads tnd on the way
    assert report._has_units_option(cli.app, "check")
