"""Typed results of the FE static and modal analyses; each saves to and loads from netCDF.

A result is a frozen dataclass of arrays; ``to_dataset()`` gives a self-describing
:class:`xarray.Dataset` (units in the variables' attributes, the case name and the package
version in the global attributes) and ``save(path)`` / ``load(path)`` round-trip it.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from .. import __version__ as _version

_NODE_VARS = {"offset_h": "m", "offset_r": "m", "radial_offset": "m", "clearance": "m",
              "contact_force": "N", "friction_force": "N", "friction_torque": "N m"}
_ELEM_VARS = {"axial_force": "N", "torque": "N m", "bending_moment": "N m", "bending_stress": "Pa",
              "von_mises": "Pa"}


class _SavesAsNetCDF:
    """``save(path)``: the result's ``to_dataset()`` written as netCDF (h5netcdf)."""

    def save(self, path) -> Path:
        path = Path(path)
        self.to_dataset().to_netcdf(path, engine="h5netcdf")
        return path


@dataclass(frozen=True)
class StaticResult(_SavesAsNetCDF):
    """Static equilibrium of several load cases: per-node (case, node) and per-element (case, element) arrays.

    Scalars per load case: hook_load (N), surface_torque (N·m), iterations. ``bit_reaction``
    (n_cases, 3): the force of the hole and the rock on the bit (N) in the hole frame at the bit,
    [t (down-hole), h (high side), r (right side)]: t is minus the WOB, (h, r) the lateral
    reaction that holds the bit's face on the hole axis plus the wall contact on the rest of the
    bit (its gauge); the bit pushes the formation the other way.
    """

    load_cases: tuple[str, ...]
    node_md: np.ndarray
    elem_md: np.ndarray
    node: dict[str, np.ndarray]        # name → (n_cases, n_nodes)
    elem: dict[str, np.ndarray]        # name → (n_cases, n_elements)
    hook_load: np.ndarray
    surface_torque: np.ndarray
    iterations: np.ndarray
    attrs: dict = field(default_factory=dict)
    bit_reaction: np.ndarray | None = None     # (n_cases, 3) N, hole frame [t, h, r]

    def case_index(self, name: str) -> int:
        return self.load_cases.index(name)

    def to_dataset(self) -> xr.Dataset:
        ds = xr.Dataset(coords={"load_case": list(self.load_cases), "node_md": self.node_md,
                                "elem_md": self.elem_md})
        for k, v in self.node.items():
            ds[k] = (("load_case", "node_md"), v, {"units": _NODE_VARS.get(k, "")})
        for k, v in self.elem.items():
            ds[k] = (("load_case", "elem_md"), v, {"units": _ELEM_VARS.get(k, "")})
        ds["hook_load"] = ("load_case", self.hook_load, {"units": "N"})
        ds["surface_torque"] = ("load_case", self.surface_torque, {"units": "N m"})
        ds["iterations"] = ("load_case", self.iterations)
        if self.bit_reaction is not None:
            ds = ds.assign_coords(hole_axis=["t", "h", "r"])
            ds["bit_reaction"] = (("load_case", "hole_axis"), np.asarray(self.bit_reaction, float),
                                  {"units": "N", "description": "force of the hole and rock on the bit, hole frame "
                                   "(t down-hole, h high side, r right side)"})
        ds["node_md"].attrs["units"] = "m"
        ds["elem_md"].attrs["units"] = "m"
        ds.attrs.update(_attrs(self.attrs, "static"))
        return ds


    @classmethod
    def load(cls, path) -> "StaticResult":
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
        node = {k: ds[k].values for k in ds.data_vars if ds[k].dims == ("load_case", "node_md")}
        elem = {k: ds[k].values for k in ds.data_vars if ds[k].dims == ("load_case", "elem_md")}
        return cls(tuple(str(x) for x in ds["load_case"].values), ds["node_md"].values, ds["elem_md"].values,
                   node, elem, ds["hook_load"].values, ds["surface_torque"].values, ds["iterations"].values,
                   json.loads(ds.attrs.get("info", "{}")),
                   ds["bit_reaction"].values if "bit_reaction" in ds else None)


@dataclass(frozen=True)
class ModalResult(_SavesAsNetCDF):
    """Modes about a state and a Campbell diagram.

    ``rpm`` (n_speeds,) and ``frequency`` (n_speeds, n_modes) Hz, ``kind`` / ``whirl`` labels of the same shape; mode
    shapes at the first speed ``shapes`` (n_modes, n_nodes, 4) = |u|, |v|, |w|, |θx| normalized
    to the largest component; ``critical`` a list of dicts (order, rpm, frequency_hz, kind, whirl).
    """

    rpm: np.ndarray
    frequency: np.ndarray
    kind: np.ndarray
    whirl: np.ndarray
    node_md: np.ndarray
    shapes: np.ndarray
    critical: list
    attrs: dict = field(default_factory=dict)

    def to_dataset(self) -> xr.Dataset:
        ds = xr.Dataset(coords={"rpm": self.rpm, "mode": np.arange(self.frequency.shape[1]),
                                "node_md": self.node_md, "component": ["u", "v", "w", "theta_x"]})
        ds["frequency"] = (("rpm", "mode"), self.frequency, {"units": "Hz"})
        ds["kind"] = (("rpm", "mode"), self.kind.astype(str))
        ds["whirl"] = (("rpm", "mode"), self.whirl.astype(str))
        ds["shape"] = (("mode", "node_md", "component"), self.shapes)
        ds["rpm"].attrs["units"] = "rev/min"
        ds.attrs.update(_attrs(self.attrs, "modal"))
        ds.attrs["critical_speeds"] = json.dumps(self.critical)
        return ds


    @classmethod
    def load(cls, path) -> "ModalResult":
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
        return cls(ds["rpm"].values, ds["frequency"].values, ds["kind"].values.astype(str),
                   ds["whirl"].values.astype(str), ds["node_md"].values, ds["shape"].values,
                   json.loads(ds.attrs.get("critical_speeds", "[]")), json.loads(ds.attrs.get("info", "{}")))


def _attrs(info: dict, analysis: str) -> dict:
    return {"analysis": analysis, "drillstring_version": _version, "info": json.dumps(info, default=float)}
