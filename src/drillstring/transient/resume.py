"""What a resume must check, what stops a run cleanly, and which states are not accepted.

* :func:`identity` — what makes a run *this* run: a run id (new at every fresh start), the case
  hash (:func:`drillstring.case.case_hash`) with ``simulation.duration`` left out (a resume may
  run longer), the validated ``[simulation]`` table without its duration, dt, the mesh size
  and the code version. Kept in the checkpoint, the store's manifest and the attributes.
* :func:`check_same_run` — refuses a changed case, mesh, dt, table or code version, and another
  run's checkpoint, with one line saying what differs (never splices).
* :class:`StopSignals` — SIGTERM and SIGINT set a flag the run loop reads after each step: the
  run flushes, checkpoints, writes its results file and raises :class:`RunInterrupted`, whose
  message is the resume command.
* :func:`check_in_hole` — a step whose state leaves the hole by more than the contact law is
  good for is refused with a :class:`StateLimitError` naming the limit, the node and its MD.
"""
from __future__ import annotations

import hashlib
import json
import signal
import threading
import uuid

import numpy as np
from numba import njit

from .. import __version__
from ..errors import ConvergenceError, DrillstringError
from ..case.hashing import canonical_content
from .output import StoreError

__all__ = ["identity", "check_same_run", "StopSignals", "RunInterrupted", "StateLimitError", "check_in_hole",
           "PENETRATION_LIMIT"]

#: Largest penetration of the string's contact surface into the wall accepted in a step, as a
#: fraction of the contact radius. The penalty law is a linear spring (a few kN per mm with the
#: default 1e7 N/m); a quarter of the radius (15 mm for a 120 mm collar, 150 kN at the default
#: stiffness) is far beyond any physical contact and well short of a state outside the hole.
PENETRATION_LIMIT = 0.25


class RunInterrupted(DrillstringError):
    """The run was stopped by SIGTERM or SIGINT after flushing and checkpointing."""

    def __init__(self, message: str, signum: int):
        self.signum = signum
        self.exit_code = 128 + signum
        super().__init__(message)


class StateLimitError(ConvergenceError):
    """An accepted step's state is outside what the model is good for (see :func:`check_in_hole`)."""

    def __init__(self, message: str, limit: str, node: int, md: float):
        self.limit, self.node, self.md = limit, node, md
        super().__init__(message)


def _digest(data) -> str:
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=True, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def identity(prep, run_id: str | None = None) -> dict:
    """The identity of the run of ``prep`` (module docstring); ``run_id`` new when None."""
    content = canonical_content(prep.case)
    sim = dict(content.get("simulation") or {})
    sim.pop("duration", None)
    content["simulation"] = sim
    spec = json.loads(prep.spec.model_dump_json())
    spec.pop("duration", None)
    return {"run_id": run_id or uuid.uuid4().hex, "case_hash": _digest(content), "spec_hash": _digest(spec),
            "dt": float(prep.spec.dt), "n_nodes": int(prep.mesh.n_nodes), "n_dof": int(prep.model.n),
            "version": __version__, "case_name": prep.case.name}


def _diff(a, b, path="") -> list[str]:
    """Dotted paths where two JSON-like values differ (first few)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            out += _diff(a.get(k), b.get(k), f"{path}.{k}" if path else str(k))
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += _diff(x, y, f"{path}[{i}]")
        return out
    return [] if a == b else [path or "(whole)"]


def check_same_run(saved: dict, now: dict, saved_case_json: str | None, case, manifest_run_id: str | None,
                   where: str) -> None:
    """Raise a one-line :class:`~.output.StoreError` if the checkpoint ``saved`` cannot be
    continued by the run ``now`` (module docstring)."""
    def refuse(why: str):
        raise StoreError("--resume", where, f"{why}; the run is not continued (run without --resume to start again)")

    if manifest_run_id is not None and saved.get("run_id") != manifest_run_id:
        refuse("the checkpoint belongs to another run than the results store next to it")
    if saved.get("version") != now["version"]:
        refuse(f"the checkpoint was written by drillstring {saved.get('version')}, this is {now['version']}")
    if saved.get("case_hash") != now["case_hash"]:
        what = ""
        if saved_case_json:
            try:
                old = json.loads(saved_case_json)
                new = json.loads(case.model_dump_json(by_alias=True))
                for d in (old, new):
                    if isinstance(d.get("simulation"), dict):
                        d["simulation"] = {k: v for k, v in d["simulation"].items() if k != "duration"}
                paths = _diff(old, new)
                if paths:
                    what = ": " + ", ".join(paths[:3]) + (f" and {len(paths) - 3} more" if len(paths) > 3 else "")
            except ValueError:
                pass
        refuse(f"the case differs from the one the run started with{what}")
    if saved.get("dt") != now["dt"]:
        refuse(f"simulation.dt differs: {saved.get('dt'):g} s in the run, {now['dt']:g} s now")
    if saved.get("n_nodes") != now["n_nodes"] or saved.get("n_dof") != now["n_dof"]:
        refuse(f"the mesh differs: {saved.get('n_nodes')} nodes / {saved.get('n_dof')} unknowns in the run, "
               f"{now['n_nodes']} / {now['n_dof']} now")
    if saved.get("spec_hash") != now["spec_hash"]:
        refuse("the [simulation] table differs from the run's (other than its duration)")


class StopSignals:
    """Within the ``with`` block SIGTERM and SIGINT set :attr:`signum` instead of killing; the
    previous handlers come back on exit. Outside the main thread (a worker) it does nothing."""

    SIGNALS = (signal.SIGTERM, signal.SIGINT)

    def __init__(self):
        self.signum = 0
        self._old = {}

    def _handler(self, signum, frame):
        if self.signum and signum == signal.SIGINT:   # a second Ctrl-C: stop now
            raise KeyboardInterrupt
        self.signum = signum

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for s in self.SIGNALS:
                self._old[s] = signal.signal(s, self._handler)
        return self

    def __exit__(self, *exc):
        for s, h in self._old.items():
            signal.signal(s, h)
        return False


@njit(cache=True)
def _worst_excess(qf, idx, clearance, lim):
    """Position in ``idx`` of the node furthest beyond its penetration limit, or −1 when every
    node is within it; a non-finite state counts as beyond (compiled: it runs every step)."""
    worst, wv = -1, 0.0
    for k in range(idx.size):
        b = 6 * idx[k]
        p1, p2 = qf[b + 1], qf[b + 2]
        r = clearance[k] + lim[k]
        # well inside (ρ ≤ 0.99 r, r > 0; a margin far beyond rounding): the hypot below would
        # give over < 0; skipping its libm call halves the check (NaN, overflow go on to it)
        if r > 0.0 and p1 * p1 + p2 * p2 <= 0.98 * (r * r):
            continue
        over = np.hypot(p1, p2) - clearance[k] - lim[k]
        if not over <= 0.0:                    # NaN too
            if not np.isfinite(over):
                return k
            if worst < 0 or over > wv:
                worst, wv = k, over
    return worst


def check_in_hole(model, qf: np.ndarray, t: float, node_md: np.ndarray) -> None:
    """Refuse a state whose string penetrates the wall by more than :data:`PENETRATION_LIMIT`
    of its contact radius at any contact node (a diverged or unresolved step: the rpm 1e5 run
    once ended 1.5 m outside a 152 mm hole with 21 MN contact forces)."""
    if model.contact is None:
        return
    idx = model.contact_nodes
    if idx.size == 0:
        return
    clearance = model.contact_clearance
    radius = np.asarray(model.contact.radius, float) * np.ones(model.n_nodes)
    lim = PENETRATION_LIMIT * radius[idx]
    k = _worst_excess(qf, np.ascontiguousarray(idx, np.int64), np.ascontiguousarray(clearance, float), lim)
    if k >= 0:
        n = int(idx[k])
        x = qf.reshape(-1, 6)[n]
        pen = float(np.hypot(x[1], x[2]) - clearance[k])
        raise StateLimitError(
            f"the step to t = {t:.6g} s left the hole: node {n} (MD {node_md[n]:.1f} m) is {pen * 1e3:.4g} mm "
            f"into the wall, beyond the limit of the contact law ({lim[k] * 1e3:.3g} mm = {PENETRATION_LIMIT:g} x "
            f"the contact radius); the step is rejected. {_why_outside(model, qf)}",
            "penetration", n, float(node_md[n]))


def _why_outside(model, qf) -> str:
    """The likely cause of a state outside the hole, for its error message. A string compressed
    beyond the span Euler load 12 EI/L² of its elements has no stable shape on that mesh: it snaps
    across the hole between the nodes' contacts and hits the wall (issue 17: Jinqian at 12 °/30 m,
    230 kN in 8.5 m elements, 92 kN allowed); a smaller dt does not change that, a finer mesh does."""
    from ..fem.stability import overlong_elements
    try:
        over = overlong_elements(model, qf)
    except (AttributeError, ValueError):     # a model without the beam data the measure needs
        over = None
    if over is None:
        return "Reduce simulation.dt or check the operating values"
    top, bottom, length = over
    return (f"The string is compressed beyond the Euler load 12 EI/L^2 of its elements' spans between "
            f"MD {top:.0f} and {bottom:.0f} m: the mesh cannot hold the buckled string there (a smaller dt "
            f"does not help); use elements of at most {length:.2g} m there ([[mesh.zone]]) or check the "
            f"operating values")
