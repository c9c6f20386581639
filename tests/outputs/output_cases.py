"""Small results of every analysis for the output tests (computed once per session)."""
from __future__ import annotations

import sys
from functools import lru_cache
from pathlib import Path

from drillstring.case import case_from_dict, load_case

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "transient"))
from transient_cases import short_well_dict  # noqa: E402  (the short test well, one definition)

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "examples"


def example(name):
    return load_case(EX / name / "case.toml")


@lru_cache(maxsize=None)
def static(name="wellbore_stability_dacite"):
    from drillstring.fem.analysis import static_analysis
    return static_analysis(example(name))


@lru_cache(maxsize=None)
def modal(name="bent_motor_well_b"):
    from drillstring.fem.analysis import modal_analysis
    return modal_analysis(example(name), n_modes=6, rpm=[0.0, 60.0, 120.0])


@lru_cache(maxsize=None)
def tnd(name="jinqian_511_7_h1"):
    from drillstring.tnd import evaluate_case
    return evaluate_case(example(name), spacing=10.0)


@lru_cache(maxsize=None)
def broomstick(name="jinqian_511_7_h1"):
    from drillstring.tnd import broomstick_case
    return broomstick_case(example(name), n_depths=4, frictions=(0.2, 0.3))


@lru_cache(maxsize=None)
def lumped():
    from drillstring.lumped import run_lumped
    from drillstring.lumped.from_case import lumped_from_case
    case = example("pz5_2d")
    ds = run_lumped(lumped_from_case(case), t_end=0.5)
    ds.attrs["case_name"] = case.name
    return ds


def _tmp() -> Path:
    import tempfile
    return Path(tempfile.mkdtemp(prefix="drillstring-outputs-"))


@lru_cache(maxsize=None)
def torsion():
    import xarray as xr

    from drillstring.torsion import run_case
    path = run_case(example("torsion_well_b"), _tmp() / "torsion.nc", duration=0.3)
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


def short_transient_case():
    """A 420 m build-and-hold well with a Jinqian-like string (tests/transient's short well); 15 ms simulated."""
    return case_from_dict(short_well_dict(
        name="short output test well",
        simulation={"run": "off_bottom", "duration": "0.015 s", "monitor": {"md": [100, 300]}}))


@lru_cache(maxsize=None)
def transient():
    import xarray as xr

    from drillstring.transient import run_transient
    path = run_transient(short_transient_case(), _tmp() / "transient.nc")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()
