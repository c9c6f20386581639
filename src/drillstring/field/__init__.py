"""Field data: rig logs of hook load and torque beside the soft-string model, and friction
factors calibrated from them.

Quick use::

    from drillstring.case import load_case
    from drillstring.field import read_log, calibrate
    case = load_case("examples/field_calibration/case.toml")
    lg = read_log("examples/field_calibration/field_log_synthetic.csv")
    cal = calibrate(case, lg, sections="cased,open")
    cal.values            # {'cased': 0.2.., 'open': 0.3..}
    cal.summary_rows()    # factors with their 95 % intervals
    calibrate(case, lg, loss="soft_l1")   # robust: a tight spot does not pull the factors

:mod:`.log` reads the log (CSV with units in the header, LAS 2.0; WITSML 1.4.1 log XML through
:mod:`.witsml`), :mod:`.classify` maps samples
to load cases by the operation and drops connections, slips and accelerations, :mod:`.model`
evaluates the soft string on a depth grid, :mod:`.calibrate` fits the factors,
:mod:`.writeback` writes them into a case file, :mod:`.synthetic` makes a rig log from a case.
"""
from .calibrate import Calibration, Parameter, calibrate
from .classify import FITTED_DEFAULT, LABELS, Classification, Rules, classify
from .log import FieldLog, check_depths, read_log
from .model import ModelGrid, SectionGroup, resolve_sections

__all__ = ["Calibration", "Parameter", "calibrate", "FITTED_DEFAULT", "LABELS", "Classification", "Rules",
           "classify", "FieldLog", "check_depths", "read_log", "ModelGrid", "SectionGroup", "resolve_sections"]
