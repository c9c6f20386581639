"""A synthetic trip of the bundled calibration case, made once for the field tests (see field_synth)."""
import pytest

from drillstring.case import load_case
from drillstring.field.synthetic import synthetic_trip_log

from field_synth import CASE, SPACING


@pytest.fixture(scope="session")
def field_case():
    return load_case(CASE)


@pytest.fixture(scope="session")
def trip(field_case):
    """Trip in from 1700 m with connections and off-bottom rotation checks, drilling, trip out."""
    return synthetic_trip_log(field_case, start_depth=1700.0, dt=1.0, seed=7, spacing=SPACING, grid_step=20.0)
