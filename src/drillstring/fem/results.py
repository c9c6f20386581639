"""Typed results of the FE static and modal analyses; each saves to and loads from netCDF.

A result is a frozen dataclass of arrays; ``to_dataset()`` gives a self-describing CF
:class:`xarray.Dataset` (:mod:`drillstring.cf`: ``long_name`` and UDUNITS ``units`` on every
variable, ``node_md`` / ``elem_md`` / 1-based ``mode`` as coordinates, critical speeds as
variables) and ``save(path)`` / ``load(path)`` round-trip it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from ..cf import global_attrs, scalar_attrs, var

# name: (units, long name)
_NODE_VARS = {"offset_h": ("m", "lateral displacement from the hole axis towards the high side"),
              "offset_r": ("m", "lateral displacement from the hole axis towards the right side"),
              "radial_offset": ("m", "radial displacement from the hole axis"),
              "clearance": ("m", "radial clearance between string and wall"),
              "contact_force": ("N", "wall contact (normal) force at the node"),
              "contact_force_per_length": ("N/m", "wall contact (normal) force per length of string"),
              "friction_force": ("N", "wall friction force at the node"),
              "friction_torque": ("N m", "wall friction torque at the node")}
_ELEM_VARS = {"axial_force": ("N", "axial force, tension positive"), "torque": ("N m", "torque"),
              "bending_moment": ("N m", "bending moment"),
              "bending_stress": ("Pa", "bending stress at the outer fibre"),
              "von_mises": ("Pa", "von Mises equivalent stress at the outer fibre")}
_COMPONENTS = ("axial", "lateral_high_side", "lateral_right_side", "torsion")


def tributary_length(node_md: np.ndarray) -> np.ndarray:
    """Length of string each node stands for (m): half of each adjacent element."""
    le = np.diff(np.asarray(node_md, float))
    out = np.zeros(le.size + 1)
    out[:-1] += 0.5 * le
    out[1:] += 0.5 * le
    return out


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

    def contact_per_length(self) -> np.ndarray:
        """Wall contact force per length (N/m), (n_cases, n_nodes): the nodal force over the
        node's tributary length, so the profile does not depend on the element length."""
        return self.node["contact_force"] / np.maximum(tributary_length(self.node_md), 1e-12)[None, :]

    def to_dataframe(self, dims=None):
        """:meth:`to_dataset` as a tidy pandas DataFrame: the variables over ``dims`` (default: the
        largest table), indexed by those dimensions (:func:`drillstring.tabular.dataframe_of`)."""
        from ..tabular import dataframe_of
        return dataframe_of(self.to_dataset(), dims)

    def to_dataset(self) -> xr.Dataset:
        ds = xr.Dataset(coords={"load_case": ("load_case", list(self.load_cases), var(None, "load case")),
                                "node_md": ("node_md", self.node_md, var("m", "measured depth of the node")),
                                "elem_md": ("elem_md", self.elem_md,
                                            var("m", "measured depth of the element's midpoint"))})
        node = dict(self.node)
        node["contact_force_per_length"] = self.contact_per_length()
        for k, v in node.items():
            u, ln = _NODE_VARS.get(k, ("1", k.replace("_", " ")))
            ds[k] = (("load_case", "node_md"), v, var(u, ln))
        for k, v in self.elem.items():
            u, ln = _ELEM_VARS.get(k, ("1", k.replace("_", " ")))
            ds[k] = (("load_case", "elem_md"), v, var(u, ln))
        ds["hook_load"] = ("load_case", self.hook_load, var("N", "hook load (axial force at the top)"))
        ds["surface_torque"] = ("load_case", self.surface_torque, var("N m", "torque at the top"))
        ds["iterations"] = ("load_case", np.asarray(self.iterations, np.int32),
                            var("1", "Newton iterations of the static solve"))
        if self.bit_reaction is not None:
            ds = ds.assign_coords(hole_axis=("hole_axis", ["t", "h", "r"],
                                             var(None, "hole frame axis at the bit (t down-hole, h high side, "
                                                       "r right side)")))
            ds["bit_reaction"] = (("load_case", "hole_axis"), np.asarray(self.bit_reaction, float),
                                  var("N", "force of the hole and rock on the bit, hole frame"))
        ds.attrs.update(global_attrs("finite-element static equilibrium with wall contact", "static",
                                     str(self.attrs.get("case", ""))))
        ds.attrs.update(scalar_attrs(self.attrs, "info_"))
        return ds

    @classmethod
    def load(cls, path) -> "StaticResult":
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
        node = {k: ds[k].values for k in ds.data_vars
                if ds[k].dims == ("load_case", "node_md") and k != "contact_force_per_length"}
        elem = {k: ds[k].values for k in ds.data_vars if ds[k].dims == ("load_case", "elem_md")}
        return cls(tuple(str(x) for x in ds["load_case"].values), ds["node_md"].values, ds["elem_md"].values,
                   node, elem, ds["hook_load"].values, ds["surface_torque"].values, ds["iterations"].values,
                   _info(ds.attrs), ds["bit_reaction"].values if "bit_reaction" in ds else None)


@dataclass(frozen=True)
class ModalResult(_SavesAsNetCDF):
    """Modes about a state and a Campbell diagram.

    ``rpm`` (n_speeds,) and ``frequency`` (n_speeds, n_modes) Hz, ``kind`` / ``whirl`` labels of
    the same shape; column j is one mode followed over the speeds by its shape (MAC, see
    :func:`~drillstring.fem.modal.campbell`), numbered j + 1 in files and tables. Mode shapes at
    the first speed ``shapes`` (n_modes, n_nodes, 4) = |u|, |v|, |w|, |θx| normalized to the
    largest component; ``critical`` a list of dicts (order, rpm, frequency_hz, mode (0-based
    branch), kind, whirl); ``bha_energy`` (n_modes,) the share of each mode's kinetic energy in
    the BHA; ``mac`` (n_speeds, n_modes) the MAC of each branch with the speed before.
    ``bha_modes``: modes of the BHA window alone, clamped at its top (frequency Hz, kind), the
    BHA-focused result beside the whole string's lowest (drill-pipe) modes.
    ``attrs["physical"]`` is 0 when the state the modes are about is past buckling: then the
    modes are not physical and there are no critical speeds.
    """

    rpm: np.ndarray
    frequency: np.ndarray
    kind: np.ndarray
    whirl: np.ndarray
    node_md: np.ndarray
    shapes: np.ndarray
    critical: list
    attrs: dict = field(default_factory=dict)
    bha_energy: np.ndarray | None = None
    mac: np.ndarray | None = None
    bha_modes: dict | None = None   # {"frequency" (Hz), "kind"}: the BHA window clamped at its top

    @property
    def physical(self) -> bool:
        """False when the modes are about a state past buckling (not physical)."""
        return bool(self.attrs.get("physical", int(not self.attrs.get("unstable_modes", 0))))

    def to_dataframe(self, dims=None):
        """:meth:`to_dataset` as a tidy pandas DataFrame: the variables over ``dims`` (default: the
        largest table), indexed by those dimensions (:func:`drillstring.tabular.dataframe_of`)."""
        from ..tabular import dataframe_of
        return dataframe_of(self.to_dataset(), dims)

    def to_dataset(self) -> xr.Dataset:
        n = self.frequency.shape[1]
        ds = xr.Dataset(coords={
            "rpm": ("rpm", self.rpm, var("min-1", "spin speed (revolutions per minute)")),
            "mode": ("mode", np.arange(1, n + 1, dtype=np.int32),
                     var("1", "mode number (frequency order at the first speed, tracked by shape)")),
            "node_md": ("node_md", self.node_md, var("m", "measured depth of the node")),
            "component": ("component", list(_COMPONENTS), var(None, "displacement component of the mode shape"))})
        ds["frequency"] = (("rpm", "mode"), self.frequency, var("Hz", "natural frequency"))
        ds["kind"] = (("rpm", "mode"), self.kind.astype(str), var(None, "mode kind (lateral, torsional, axial)"))
        ds["whirl"] = (("rpm", "mode"), self.whirl.astype(str), var(None, "whirl sense (forward, backward, planar)"))
        ds["shape"] = (("mode", "node_md", "component"), self.shapes,
                       var("1", "mode shape amplitude at the first speed, scaled to 1"))
        if self.bha_energy is not None:
            ds["bha_energy_fraction"] = ("mode", np.asarray(self.bha_energy, float),
                                         var("1", "share of the mode's kinetic energy in the BHA"))
        if self.mac is not None:
            ds["mac"] = (("rpm", "mode"), np.asarray(self.mac, float),
                         var("1", "modal assurance criterion of the tracked mode with the speed before"))
        if self.bha_modes is not None:
            nb = len(self.bha_modes["frequency"])
            ds = ds.assign_coords(bha_mode=("bha_mode", np.arange(1, nb + 1, dtype=np.int32),
                                            var("1", "mode number of the BHA clamped at the top of its window")))
            ds["bha_frequency"] = ("bha_mode", np.asarray(self.bha_modes["frequency"], float),
                                   var("Hz", "natural frequency of the BHA clamped at the top of its window"))
            ds["bha_kind"] = ("bha_mode", np.asarray(self.bha_modes["kind"], str), var(None, "BHA mode kind"))
        c = self.critical
        ds = ds.assign_coords(critical=("critical", np.arange(1, len(c) + 1, dtype=np.int32),
                                        var("1", "critical speed number")))
        ds["critical_rpm"] = ("critical", np.array([x["rpm"] for x in c], float),
                              var("min-1", "critical spin speed (order x spin = natural frequency)"))
        ds["critical_frequency"] = ("critical", np.array([x["frequency_hz"] for x in c], float),
                                    var("Hz", "natural frequency at the critical speed"))
        ds["critical_order"] = ("critical", np.array([x["order"] for x in c], float),
                                var("1", "excitation order (multiple of the spin speed)"))
        ds["critical_mode"] = ("critical", np.array([x["mode"] + 1 for x in c], np.int32),
                               var("1", "mode number of the critical speed"))
        ds["critical_kind"] = ("critical", np.array([x["kind"] for x in c], dtype=str), var(None, "mode kind"))
        ds["critical_whirl"] = ("critical", np.array([x["whirl"] for x in c], dtype=str), var(None, "whirl sense"))
        ds.attrs.update(global_attrs("natural frequencies, Campbell diagram and critical speeds", "modal",
                                     str(self.attrs.get("case", ""))))
        ds.attrs.update(scalar_attrs(self.attrs, "info_"))
        return ds

    @classmethod
    def load(cls, path) -> "ModalResult":
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
        crit = [{"order": float(ds["critical_order"][i]), "rpm": float(ds["critical_rpm"][i]),
                 "frequency_hz": float(ds["critical_frequency"][i]), "mode": int(ds["critical_mode"][i]) - 1,
                 "kind": str(ds["critical_kind"].values[i]), "whirl": str(ds["critical_whirl"].values[i])}
                for i in range(ds.sizes.get("critical", 0))]
        get = lambda k: ds[k].values if k in ds else None
        return cls(ds["rpm"].values, ds["frequency"].values, ds["kind"].values.astype(str),
                   ds["whirl"].values.astype(str), ds["node_md"].values, ds["shape"].values,
                   crit, _info(ds.attrs), bha_energy=get("bha_energy_fraction"), mac=get("mac"),
                   bha_modes=({"frequency": ds["bha_frequency"].values, "kind": ds["bha_kind"].values.astype(str)}
                              if "bha_frequency" in ds else None))


def _info(attrs) -> dict:
    """The analysis' provenance scalars back from the ``info_`` attributes."""
    out = {}
    for k, v in attrs.items():
        if k.startswith("info_"):
            v = v.tolist() if isinstance(v, np.ndarray) else v
            out[k[5:]] = v.item() if isinstance(v, np.generic) else v
    return out
