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
        # the bound is 1 s; the child's fork and the command's own start add ~0.1 s
        assert out.seconds < badinput.QUICK + 0.5, f"{c.name}: {out.seconds:.2f} s"
