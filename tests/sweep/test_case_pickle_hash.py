"""Cases are data: every bundled case pickles, crosses a process pool, and hashes by content."""
import pickle
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from drillstring.case import case_hash, load_case
from drillstring.case.hashing import canonical_content
from drillstring.string.components import ComponentSpec
from drillstring.string.drillstring import DELEGATED, PlacedComponent
from drillstring.sweep.grid import apply_values

ROOT = Path(__file__).resolve().parents[2]
CASES = sorted((ROOT / "examples").glob("*/case.toml"))


def _describe(case):
    """What a worker needs of a case: its hash and the placed string's property table."""
    ds = case.drillstring()
    md = np.linspace(ds.top_md, ds.bit_md, 7)
    p = ds.at(md)
    return case_hash(case), [c.label() for c in ds.components], p.linear_mass.tolist(), p.contact_od.tolist()


def test_there_are_bundled_cases():
    assert len(CASES) >= 6


@pytest.mark.parametrize("path", CASES, ids=[p.parent.name for p in CASES])
def test_every_bundled_case_round_trips_through_pickle(path):
    case = load_case(path)
    back = pickle.loads(pickle.dumps(case))
    assert _describe(back) == _describe(case)
    assert back.model_dump() == case.model_dump()


def test_cases_cross_a_process_pool():
    cases = [load_case(p) for p in CASES]
    with ProcessPoolExecutor(max_workers=2) as pool:
        remote = list(pool.map(_describe, cases))
    assert remote == [_describe(c) for c in cases]


def test_placed_component_delegates_every_spec_field_and_property():
    case = load_case(CASES[0])
    pc = case.drillstring().components[1]
    own = {"length", "E", "G", "rho", "linear_mass"}   # placed / resolved values of the component itself
    fields = set(ComponentSpec.model_fields) - own
    props = {k for k, v in vars(ComponentSpec).items() if isinstance(v, property)}
    assert fields | props <= set(DELEGATED) | own
    for name in DELEGATED:
        assert getattr(pc, name) == getattr(pc.spec, name)
    with pytest.raises(AttributeError):   # no catch-all: a typo is an error, not a recursion
        pc.no_such_field
    assert not hasattr(PlacedComponent, "__getattr__")


def test_hash_is_of_the_validated_content_not_the_text():
    case = load_case(ROOT / "examples" / "deepwater_riser" / "case.toml")
    h = case_hash(case)
    assert len(h) == 64
    # the same value written in another unit: same content, same hash
    assert case_hash(apply_values(case, {"operation.wob": 16 * 9806.65})) == h
    assert case_hash(apply_values(case, {"operation.wob": "156.9064 kN"})) == h
    assert case_hash(apply_values(case, {"operation.wob": "16000 kgf"})) == h
    assert case_hash(apply_values(case, {"operation.wob": "8 t"})) != h
    assert case_hash(apply_values(case, {"hole.1.friction": 0.31})) != h
    assert case_hash(pickle.loads(pickle.dumps(case))) == h


def test_hash_ignores_key_order_comments_and_the_file_location(tmp_path):
    src = ROOT / "examples" / "bent_motor_well_b"   # a case with its survey in a CSV file
    text = (src / "case.toml").read_text()
    assert "survey_file" in text
    d1 = tmp_path / "a"
    d1.mkdir()
    (d1 / "case.toml").write_text("# a comment\n" + text)
    for f in src.glob("*.csv"):
        (d1 / f.name).write_text(f.read_text())
    assert case_hash(load_case(d1 / "case.toml")) == case_hash(load_case(src / "case.toml"))
    # the survey enters by its stations: a changed station changes the hash
    csv = next(d1.glob("*.csv"))
    lines = csv.read_text().splitlines()
    last = lines[-1].split(",")
    last[1] = str(float(last[1]) + 0.5)   # the last inclination, half a degree more
    csv.write_text("\n".join(lines[:-1] + [",".join(last)]) + "\n")
    assert case_hash(load_case(d1 / "case.toml")) != case_hash(load_case(src / "case.toml"))
    assert "survey_file" in canonical_content(load_case(src / "case.toml"))["well"]


def test_hash_ignores_what_changes_no_result():
    """Display units and the description change how results are shown, not the results: a run
    resumed with ``display_units = "field"`` continues the same run."""
    case = load_case(ROOT / "examples" / "jinqian_511_7_h1" / "case.toml")
    h = case_hash(case)
    assert case_hash(case.model_copy(update={"display_units": "field"})) == h
    assert case_hash(case.model_copy(update={"description": "another text"})) == h
    assert case_hash(apply_values(case, {"operation.rpm": "61 rpm"})) != h
