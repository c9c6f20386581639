"""Fuzzing the case loader and the cheap analyses over the bundled cases (hypothesis).

Any exception other than the package's typed errors, or a NaN/inf in the result of an accepted
case, fails (fuzzcases.check). The crashers found so far are replayed from corpus/ as
regression tests. The CI run is short (a fixed number of examples, each deadline-bounded);
``DRILLSTRING_FUZZ_EXAMPLES=5000 python -m pytest tests/robustness/test_fuzz.py`` searches longer.
"""
from __future__ import annotations

import os
from datetime import timedelta

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fuzzcases

N_EXAMPLES = int(os.environ.get("DRILLSTRING_FUZZ_EXAMPLES", "120"))

UNITS = ["mm", "m", "in", "ft", "kN", "N", "klbf", "t", "rpm", "rad/s", "deg", "rad", "deg/30 m", "sg", "kg/m3",
         "ppg", "GPa", "Pa", "N/m", "m/s", "s", "ms", "kg", "N*m", "blarg", "", "m**2", "1/s", "%", "degC"]

numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10 ** 30, 10 ** 30),
                    st.sampled_from([0, -1, 1e-300, 1e300, 1e-9, 1e9, 152.4, 30, -0.0]))
quantity_text = st.builds(lambda n, u: f"{n} {u}".strip(), numbers, st.sampled_from(UNITS))
odd_text = st.one_of(st.text(max_size=40), st.sampled_from(["nan m", "inf mm", "1e999 mm", "1/0 mm", "10**10**10 m",
                                                           "[/x]", "[bold]", "\x1b[31m", "fill", "", " "]))
values = st.one_of(numbers, quantity_text, odd_text, st.booleans(), st.lists(numbers, max_size=3),
                   st.dictionaries(st.sampled_from(["a", "md", "od"]), numbers, max_size=2))


@st.composite
def mutations(draw):
    name = draw(st.sampled_from(fuzzcases.EXAMPLES))
    data, _ = fuzzcases.example(name)
    paths = [p for p, _ in fuzzcases.leaves(data)]
    ops = []
    for _ in range(draw(st.integers(1, 3))):
        path = list(draw(st.sampled_from(paths)))
        kind = draw(st.sampled_from(["set", "set", "set", "unit", "del", "add"]))
        if kind == "set":
            ops.append(["set", path, draw(values)])
        elif kind == "unit":
            ops.append(["unit", path, draw(st.sampled_from(UNITS))])
        elif kind == "del":
            ops.append(["del", path])
        else:
            ops.append(["add", path[:-1], draw(st.sampled_from(["speed", "wob", "x"])), draw(values)])
    return name, ops


@settings(max_examples=N_EXAMPLES, deadline=timedelta(seconds=10), database=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutations())
def test_fuzzed_cases_are_refused_or_run(m):
    # deadline 10 s: a mutation runs the loader and T&D in ~0.1 s; one 100x slower is a hang
    # (the 10**10**10, FIFO and 5000-parenthesis cases); derandomized so CI is repeatable
    name, ops = m
    fuzzcases.check(name, ops)


@pytest.mark.parametrize("entry", fuzzcases.corpus(), ids=lambda e: e["id"])
def test_corpus_crashers_stay_fixed(entry):
    assert fuzzcases.check(entry["case"], entry["ops"]) == entry.get("expect", "refused")
