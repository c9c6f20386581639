"""Compile a kernel with LLVM's loop vectorizer allowed more run-time checks.

numba emits array indices without no-wrap flags, so a loop that reads many arrays (or many rows
of one) needs one run-time check per pointer before LLVM dares to vectorize it; past the
default limits (8 pointer checks, 16 index-wrap assumptions) it stays scalar. The lane loop of
:mod:`drillstring.fem._lanes` reads ~150 rows: with the limits raised while it compiles it runs
8 elements per vector pass (same operations per element, so the same bits). The limits are
LLVM command-line options of the whole process, so they are raised only around the
compilation (an eager ``@njit`` with a signature, inside ``with wide_vectorization():``) and put
back to LLVM's defaults afterwards.
"""
from __future__ import annotations

from contextlib import contextmanager

import llvmlite.binding as llvm

_OPTIONS = (("-runtime-memory-check-threshold", 8, 1000), ("-vectorize-scev-check-threshold", 16, 1000))


@contextmanager
def wide_vectorization():
    """Raise the vectorizer's run-time check limits for the compilations inside the block."""
    for name, _, wide in _OPTIONS:
        llvm.set_option("", f"{name}={wide}")
    try:
        yield
    finally:
        for name, default, _ in _OPTIONS:
            llvm.set_option("", f"{name}={default}")
