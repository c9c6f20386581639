"""Every class of the bad-input table (badinput.py, >= 60 classes) ends as it should: a bad input
is refused with one line (exit 2, no traceback, no hang, no echo of the document), a borderline
valid one is accepted; unit-expression attacks are refused within a second."""
from __future__ import annotations

import pytest

import badinput

CLASSES = badinput.CLASSES


def test_table_is_large_enough():
    # the issue asks for at least 60 distinct classes; names are the classes' identities
    assert len({c.name for c in CLASSES}) == len(CLASSES) >= 60


@pytest.mark.parametrize("c", CLASSES, ids=[c.name for c in CLASSES])
def test_class(c, tmp_path):
    out = badinput.run_class(c, tmp_path)
    assert out.status == c.expect, f"{c.name}: {out.status} ({out.detail})"
    if c.quick:
        # the whole command (fork, case load, message) is ~0.1 s on an idle machine; the margin is
        # for a loaded CI box: what matters here is no hang (the strict 1 s is tested below)
        assert out.seconds < badinput.QUICK + 4.0, f"{c.name}: {out.seconds:.2f} s"


ATTACKS = ["1/0 mm", "1" * 400 + " N", "10**10**10 m", badinput.NESTED, "152.4 \x1b[31mmm\x1b[0m",
           "1 " + "m*" * 50000 + "m", "1 mm**1e308", "2**99999999 mm", "nan m", "inf mm", "1e999 mm"]


@pytest.mark.parametrize("text", ATTACKS, ids=range(len(ATTACKS)))
def test_unit_attacks_are_refused_within_a_second(text):
    """The issue's bound: a typed error in under a second (the guard runs before pint)."""
    import time

    from drillstring.errors import UnitError
    from drillstring.units import parse_quantity, ureg
    ureg.Quantity("1 m")    # pint is loaded on first use (drillstring.units): its start-up is not the attack's
    t0 = time.perf_counter()
    with pytest.raises(UnitError):
        parse_quantity(text, "length", "hole.diameter")
    assert time.perf_counter() - t0 < 1.0
