"""Shared constants of the field tests (a module with a unique name: the tests have no packages).

Coarse on purpose (stations every 30 m; the clean signals on a 20 m bit-depth grid, the fits on
a 100 m grid) so fifty fits take seconds: the tests check the estimator's statistics and the
classification, not the soft string's convergence in the station spacing (tests/tnd does that).
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "examples" / "field_calibration" / "case.toml"
SPACING = 30.0      # m, station spacing of generator and fit alike
FIT_GRID = 100.0    # m, the fit's bit-depth grid
