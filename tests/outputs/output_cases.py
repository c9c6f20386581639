"""Small results of every analysis for the output tests (computed once per session)."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from drillstring.case import case_from_dict, load_case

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
    """A 420 m build-and-hold well with a Jinqian-like string; 15 ms simulated."""
    return case_from_dict({
        "name": "short output test well",
        "well": {"plan": {"azimuth": "0 deg", "station_step": "10 m", "td": "420 m",
                          "segment": [{"kind": "vertical", "to_md": "150 m"},
                                      {"kind": "build", "build_rate": "8 deg/30 m", "to_inc": "70 deg"},
                                      {"kind": "hold", "to_md": "420 m"}]}},
        "hole": [{"kind": "open_hole", "md_top": "0 m", "diameter": "152.4 mm", "friction": 0.3}],
        "mud": {"density": "0 kg/m3"},
        "string": {"component": [
            {"kind": "bit", "od": "152.4 mm", "length": "0.3 m"},
            {"kind": "drill_collar", "od": "120 mm", "id": "57.2 mm", "length": "9.19 m"},
            {"kind": "stabilizer", "od": "120 mm", "id": "57.2 mm", "blade_od": "146.1 mm", "length": "1.05 m"},
            {"kind": "drill_collar", "od": "120 mm", "id": "57.2 mm", "length": "17.58 m"},
            {"kind": "heavy_weight", "catalogue": "4 in HWDP", "length": "90 m"},
            {"kind": "drill_pipe", "catalogue": "4 in DP 14 ppf", "length": "fill"}]},
        "operation": {"wob": "20 kN", "rpm": "60 rpm", "friction": 0.3},
        "mesh": {"element_length": "10 m", "bha_element_length": "3 m"},
        "simulation": {"run": "off_bottom", "duration": "0.015 s", "monitor": {"md": [100, 300]}},
    })


@lru_cache(maxsize=None)
def transient():
    import xarray as xr

    from drillstring.transient import run_transient
    path = run_transient(short_transient_case(), _tmp() / "transient.nc")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()
