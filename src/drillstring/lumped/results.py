"""Run the lumped model and store the result as a self-describing xarray Dataset.

Variables (dimension ``time``, SI): the eight coordinates (``z1 x1 y1 phi1 z2 x2 y2 phi2``) and
their rates (``zdot1 ... phidot2``), radial displacement ``r1 r2``, whirl angle ``theta1 theta2``
and whirl velocity ``whirl_velocity1 whirl_velocity2`` (see :mod:`.postprocess`), and the
contact diagnostics of :data:`drillstring.lumped.equations.FORCE_NAMES`.

Attributes: ``model = "lumped"``, ``drillstring_version``, every parameter of
:class:`LumpedParameters` (SI floats, also as ``parameters_json``), the derived constants with a
``derived_`` prefix, and the solver settings and step counts. Files are netCDF-4 written with
the h5netcdf engine.
"""
from __future__ import annotations

import json
import logging
import time as _time
from pathlib import Path

import xarray as xr

from .. import __version__
from ..cf import global_attrs, var
from .derive import derive
from .equations import FORCE_NAMES, pack, forces
from .params import LumpedParameters
from .postprocess import radial, whirl_angle, whirl_velocity
from .solver import SolverOptions, integrate

__all__ = ["run_lumped", "save", "load", "parameters_of"]

log = logging.getLogger(__name__)

_COORDS = ("z1", "x1", "y1", "phi1", "z2", "x2", "y2", "phi2")
_RATES = ("zdot1", "xdot1", "ydot1", "phidot1", "zdot2", "xdot2", "ydot2", "phidot2")
_UNITS = {"z": "m", "x": "m", "y": "m", "phi": "rad", "zdot": "m/s", "xdot": "m/s", "ydot": "m/s",
          "phidot": "rad/s"}
_LONG = {"z": "axial displacement (+ down-hole)", "x": "lateral displacement towards the high side",
         "y": "lateral displacement towards the right side", "phi": "rotation angle"}
_BODIES = {"1": "the drill string below the neutral point (body 1)", "2": "the BHA (body 2)"}
_FORCE_LONG = {"normal_force1": "wall normal force on body 1", "normal_force2": "wall normal force on body 2",
               "friction_torque1": "wall friction torque on body 1", "friction_torque2": "wall friction torque on body 2",
               "bit_force": "axial force of the rock on the bit", "bit_torque": "torque on bit",
               "top_drive_torque": "top-drive torque", "slip_velocity1": "wall slip velocity of body 1",
               "slip_velocity2": "wall slip velocity of body 2"}
_FORCE_UNITS = {"normal_force1": "N", "normal_force2": "N", "friction_torque1": "N m",
                "friction_torque2": "N m", "bit_force": "N", "bit_torque": "N m",
                "top_drive_torque": "N m", "slip_velocity1": "m/s", "slip_velocity2": "m/s"}


def run_lumped(params: LumpedParameters, t_end: float = 20.0, dt_out: float = 1e-3,
               rtol: float = 1e-6, atol: float = 1e-8, method: str = "dopri5") -> xr.Dataset:
    """Simulate the lumped 8-DOF model from rest for ``t_end`` seconds.

    Parameters
    ----------
    params: validated model parameters (SI).
    t_end: simulated time (s).
    dt_out: output sample interval (s).
    rtol, atol: integrator tolerances (relative, absolute in SI units of the state).
    method: ``"dopri5"`` (compiled) or ``"scipy-<solve_ivp method>"``.
    """
    opts = SolverOptions(rtol=rtol, atol=atol, dt_out=dt_out, method=method)
    d = derive(params)
    pv = pack(params, d)
    t0 = _time.perf_counter()
    sol = integrate(pv, t_end, options=opts)
    wall = _time.perf_counter() - t0
    log.info("lumped run: %.1f s simulated in %.2f s wall", t_end, wall)
    Y = sol.y
    data = {}
    for k, name in enumerate(_COORDS):
        base, body = name.rstrip("12"), name[-1]
        data[name] = ("time", Y[:, k], var(_UNITS[base], f"{_LONG[base]} of {_BODIES[body]}"))
    for k, name in enumerate(_RATES):
        base, body = name.rstrip("12"), name[-1]
        data[name] = ("time", Y[:, 8 + k], var(_UNITS[base], f"rate of the {_LONG[base[:-3]]} of {_BODIES[body]}"))
    for i, (ix, iy) in ((1, (1, 2)), (2, (5, 6))):
        x, y, xd, yd = Y[:, ix], Y[:, iy], Y[:, 8 + ix], Y[:, 8 + iy]
        data[f"r{i}"] = ("time", radial(x, y), var("m", f"radial displacement of {_BODIES[str(i)]}"))
        data[f"theta{i}"] = ("time", whirl_angle(x, y), var("rad", f"whirl angle of {_BODIES[str(i)]}, 0 = high side"))
        data[f"whirl_velocity{i}"] = ("time", whirl_velocity(x, y, xd, yd),
                                      var("rad/s", f"whirl velocity of {_BODIES[str(i)]} (+ forward)"))
    F = forces(sol.t, Y, pv)
    for k, name in enumerate(FORCE_NAMES):
        data[name] = ("time", F[:, k], var(_FORCE_UNITS[name], _FORCE_LONG.get(name, name.replace("_", " "))))
    attrs: dict[str, object] = {
        **global_attrs("lumped 8-DOF drill string / BHA model below the neutral point (seed 001)", "lumped"),
        "model": "lumped",
        "title": "lumped 8-DOF drill string / BHA model below the neutral point (seed 001)",
        "drillstring_version": __version__,
        "parameters_json": params.model_dump_json(),
        "solver_method": method, "solver_rtol": rtol, "solver_atol": atol,
        "solver_steps_accepted": sol.n_accepted, "solver_steps_rejected": sol.n_rejected,
        "wall_time_s": wall,
    }
    attrs.update({k: float(v) for k, v in params.model_dump().items()})
    attrs.update({f"derived_{k}": float(v) for k, v in d.as_dict().items()})
    ds = xr.Dataset(data, coords={"time": ("time", sol.t, var("s", "simulated time", "time", axis="T"))},
                    attrs=attrs)
    return ds


def save(ds: xr.Dataset, path: str | Path) -> Path:
    """Write a result Dataset to netCDF (engine h5netcdf)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path, engine="h5netcdf")
    return path


def load(path: str | Path) -> xr.Dataset:
    """Read a result written by :func:`save` (loaded into memory, file closed)."""
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


def parameters_of(ds: xr.Dataset) -> LumpedParameters:
    """The parameters a result was computed with."""
    return LumpedParameters(**json.loads(ds.attrs["parameters_json"]))

