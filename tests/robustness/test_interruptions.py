"""A CI subset of the interruption matrix (benchmarks/interruption_matrix.py, which runs every
cell): each cell ends in a result identical to the uninterrupted run or in a one-line refusal.

The subset covers each kind once: SIGKILL while a results segment is half written (then
--resume), SIGTERM (exit 143 with the resume command, then --resume), a resume with a changed
case (refused), a damaged segment (refused) and a second writer on the same output (refused).
A short run (0.045 s simulated, 30 steps, checkpoints every 10) keeps it well under a minute on an idle machine.
"""
from __future__ import annotations

import signal
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import interruption_matrix as im  # noqa: E402


@pytest.fixture(scope="module")
def matrix(tmp_path_factory):
    return im.Matrix(tmp_path_factory.mktemp("matrix"), seed=3, duration="0.045 s")


CELLS = {
    "kill-in-segment": lambda m: m.cell_kill(hook=im.kill_half_written(3, ".h5")),
    "sigterm": lambda m: m.cell_signal(signal.SIGTERM),
    "changed-wob": lambda m: m.cell_changed("wob"),
    "corrupt-segment": lambda m: m.cell_corrupt("segment"),
    "concurrent": lambda m: m.cell_concurrent(),
}


@pytest.mark.parametrize("name", list(CELLS))
def test_cell(matrix, name):
    ok, why = CELLS[name](matrix)
    assert ok, f"{name}: {why}"
    if name in ("changed-wob", "corrupt-segment", "concurrent"):
        # a refusal must say what is wrong, not just fail
        assert any(w in why for w in ("operation.wob", "damaged", "another run")), why
