"""Where the BHA is: the MD window that BHA panels of the figures magnify (no matplotlib here)."""
from __future__ import annotations

__all__ = ["bha_length", "bha_window"]


def bha_length(ds) -> float:
    """Length of the BHA proper (m): everything below the lowest heavy-weight or drill pipe."""
    below = 0.0
    for p in ds.components:
        if p.kind in ("heavy_weight", "drill_pipe"):
            break
        below += p.length
    return below


def bha_window(ds) -> tuple[float, float]:
    """(top, bottom) MD (m) of a BHA panel: 1.5 BHA lengths above the bit, at least 30 m."""
    return max(ds.top_md, ds.bit_md - max(30.0, 1.5 * bha_length(ds))), float(ds.bit_md)
