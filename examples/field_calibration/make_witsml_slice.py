"""Write a slice of field_log_synthetic.csv as WITSML 1.4.1 log XML (the reader's test fixture).

    python examples/field_calibration/make_witsml_slice.py

Samples 9990–10439 of the bundled log (the end of the trip in: slack-off, an off-bottom rotation
check, two minutes of drilling, the first stands of the trip out with connections in slips),
time-indexed (``elapsed time``, s) in the CSV's own units (m, kN, kN.m, m/s, rpm) with the
values written to 10 significant digits, so every value is the CSV's decimal:
``tests/field/test_field_witsml.py`` reads both and finds them equal.
"""
from pathlib import Path

import numpy as np

from drillstring.field import read_log
from drillstring.field.witsml import write_witsml_log

HERE = Path(__file__).resolve().parent
FIXTURE = HERE.parents[1] / "tests" / "field" / "data" / "field_log_slice_witsml.xml"
SLICE = slice(9990, 10440)


def write_slice(out: Path = FIXTURE) -> Path:
    lg = read_log(HERE / "field_log_synthetic.csv")
    keep = np.zeros(lg.n, bool)
    keep[SLICE] = True
    return write_witsml_log(lg.select(keep), out, name=f"field_log_synthetic.csv samples {SLICE.start}-{SLICE.stop - 1}")


if __name__ == "__main__":
    print(f"wrote {write_slice()}")
