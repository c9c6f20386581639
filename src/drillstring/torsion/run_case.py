"""Run the torsional model of a case (``model = "torsion"``) and store the results.

The results file is netCDF (h5netcdf) readable with xarray: time series of surface torque, top
and bit speed; profiles of speed and torque along MD every ``profile_interval``; attributes with
the case (JSON), the code version, units and the published analytics next to the run's own
(break-off torque τ_m, minimum torque after break-off, stick-slip period).
"""
from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import xarray as xr

from .. import __version__
from ..operations import case_rpm
from ..cf import global_attrs, var
from .analysis import (breakoff_torque_estimate, first_breakoff, minimum_torque_estimate,
                       stick_slip_period)
from .build import model_from_case
from .simulate import simulate
from .spec import torsion_spec

log = logging.getLogger(__name__)

__all__ = ["run_case", "torsion_dataset"]


def torsion_dataset(case, spec, model, res) -> xr.Dataset:
    """The run as a self-describing dataset (SI units in each variable's ``units``)."""
    string = model.string
    tau_m = breakoff_torque_estimate(string)
    c_t = np.sqrt(np.max(string.GJ / string.rhoJ))
    travel = float(string.node_md[-1] / c_t)
    attrs = {"model": "torsion", "case_name": case.name, "case_json": case.model_dump_json(by_alias=True),
             "drillstring_version": __version__, "tau_m_estimate_N_m": tau_m,
             "min_torque_estimate_N_m": minimum_torque_estimate(tau_m, spec.f_rat),
             "travel_time_s": travel, "steps": res.n_steps, "newton_iterations": res.n_iter,
             "wall_time_s": res.wall_time}
    try:
        b = first_breakoff(res.t, res.surface_torque, res.bit_speed, spec.omega_c, travel)
        attrs.update(breakoff_torque_N_m=b.torque_max, breakoff_time_s=b.t_max,
                     min_torque_after_breakoff_N_m=b.torque_min)
        # peaks of at least 0.2 τ_m: the stick-slip cycles, not the torsional waves riding on them
        period = stick_slip_period(res.t, res.surface_torque, b.t_free + 2 * travel, 0.2 * tau_m)
        attrs["stick_slip_period_s"] = period
    except Exception as exc:  # the bit may never break free within the run: say so, keep the data
        log.warning("no break-off found in the run (%s)", exc)
        attrs["breakoff_note"] = str(exc)
    md = string.node_md + case.drillstring().top_md
    ds = xr.Dataset(
        {"surface_torque": ("time", res.surface_torque, var("N m", "torque at the top of the string")),
         "top_speed": ("time", res.top_speed, var("rad/s", "spin speed of the top (top drive)")),
         "bit_speed": ("time", res.bit_speed, var("rad/s", "spin speed of the bit")),
         "speed": (("profile_time", "node_md"), res.speed, var("rad/s", "spin speed along the string")),
         "torque": (("profile_time", "element_md"), res.torque, var("N m", "torque along the string"))},
        coords={"time": ("time", res.t, var("s", "simulated time", "time", axis="T")),
                "profile_time": ("profile_time", res.profile_t, var("s", "time of the profile snapshot")),
                "node_md": ("node_md", md, var("m", "measured depth of the node")),
                "element_md": ("element_md", 0.5 * (md[:-1] + md[1:]),
                               var("m", "measured depth of the element's midpoint"))},
        attrs={**global_attrs("torsional stick-slip run", "torsion", case.name), **attrs})
    return ds


def run_case(case, out: Path, duration: float | None = None) -> Path:
    """Simulate ``case`` (its ``[torsion]`` table) and write the results to ``out`` (netCDF)."""
    spec = torsion_spec(case)
    mu = float(np.max(case.hole().at(np.array([case.bit_depth])).friction))
    model = model_from_case(case, friction=spec.friction(mu), top=spec.top(case_rpm(case)),
                            max_element=spec.max_element, viscous_rate=spec.viscous_rate, mass=spec.mass)
    t_end = spec.duration if duration is None else float(duration)
    every = max(1, int(round(spec.profile_interval / spec.dt)))
    res = simulate(model, t_end, spec.dt, profile_every=every)
    ds = torsion_dataset(case, spec, model, res)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(out, engine="h5netcdf")
    log.info("torsion results written to %s", out)
    return out
