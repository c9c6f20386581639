"""Friction factors per hole section from measured hook loads and torques (least squares).

The measured samples of each load-case family (pick-up and slack-off hook loads, rotating
off-bottom torque, back-reaming hook load and torque) are compared with the soft-string model
at their bit depths (:class:`~drillstring.field.model.ModelGrid`: one evaluation per grid depth
and family, interpolated onto the samples). Residuals are divided by each channel's noise (the
RMS residual of that family and channel after a first fit), so hook loads in N and torques in
N*m weigh alike, and :func:`scipy.optimize.least_squares` finds the friction factors, one per
group of hole sections (``cased``, ``open``; per family with ``by_family``).

Confidence intervals come from the Jacobian of the weighted residuals at the optimum:
``cov = A^-1 B A^-1`` with ``A = J^T J`` and ``B = sum_g s_g^2 J_g^T R_g J_g``, where ``s_g^2``
is the residual variance of family/channel ``g`` and ``R_g`` the correlation of its residuals
in time: their own autocorrelation at lags of 1, 2, … samples within one run, up to the first
lag where it is not significantly positive (rig signals are not white: heave, stick-slip,
sensor filters). With uncorrelated residuals ``B = A`` and this is the usual ``(J^T J)^-1 s^2``.
Optionally a moving-block bootstrap (:func:`bootstrap`) refits resampled residuals.

Robust loss (``loss="soft_l1"`` or ``"huber"``): a tight spot, a ledge or a mis-labelled stand
gives residuals of many noise levels that pull a least-squares fit. With a robust loss
:func:`scipy.optimize.least_squares` minimises ``sum rho(r_i)`` of the noise-scaled residuals
``r_i`` with ``f_scale`` noise standard deviations as the point where the loss turns from
quadratic to linear; the noise of each channel is then the MAD of its residuals (1.4826 MAD: the
RMS would count the tight spot as noise). The intervals are the M-estimator's sandwich (Huber
1967): ``A = sum psi'(r_i) J_i J_i^T`` and ``B`` as above with the influences ``psi(r_i)`` in
place of the residuals (their variance and autocorrelation), with ``J`` the Jacobian of the
scaled residuals themselves (not scipy's loss-modified one). With ``loss="linear"``
(``psi(r) = r``, ``psi' = 1``) this is the estimator above, unchanged.
"""
from __future__ import annotations

import logging
import time as _time
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from scipy.optimize import least_squares

from ..errors import CaseError
from ..operations import rotating_rpm
from ..tnd.adapter import DEFAULT_TRIP_SPEED
from ..tnd.loadcases import LoadCase
from .classify import FITTED_DEFAULT, Classification, Rules, classify
from .log import FieldLog, check_depths
from .model import ModelGrid, SectionGroup, resolve_sections

log = logging.getLogger(__name__)

__all__ = ["Calibration", "Parameter", "calibrate", "bootstrap", "FAMILIES", "Z95", "LOSSES"]

Z95 = 1.959963984540054   # two-sided 95 % of the normal distribution (n >> number of parameters)
#: load-case families that can be fitted, and the measured channels each one fits
FAMILIES = {"pick_up": ("hook_load",), "slack_off": ("hook_load",), "rotating_off_bottom": ("surface_torque",),
            "back_reaming": ("hook_load", "surface_torque")}
#: per-family parameters: which factor a family uses when fitting by family
#: losses of :func:`calibrate` (scipy.optimize.least_squares names)
LOSSES = ("linear", "soft_l1", "huber")
#: default robust-loss scale in noise standard deviations: Huber's loss with c = 1.5 keeps about
#: 96 % of least squares' efficiency on normal noise (Huber 1981, sec. 4.6)
F_SCALE = 1.5
_FAMILY_KIND = {"pick_up": "trip", "slack_off": "trip", "rotating_off_bottom": "rotating", "back_reaming": "rotating"}


@dataclass(frozen=True)
class Parameter:
    """A fitted friction factor: ``name`` (``open``, ``cased.trip`` …), the group of hole
    sections, the families it applies to, the value, its standard error and 95 % interval,
    the case's factor it started from, and whether the log determines it."""

    name: str
    group: SectionGroup
    families: tuple[str, ...]
    value: float
    std: float
    lo95: float
    hi95: float
    initial: float
    determined: bool = True


@dataclass
class Calibration:
    """Result of :func:`calibrate` (SI). ``samples`` per fitted family: indices into the log,
    depth, measured and modelled values per channel; ``grid``: the model on the depth grid at
    the fitted and at the case's factors (for the overlay)."""

    parameters: list[Parameter]
    classification: Classification
    log: FieldLog
    families: tuple[str, ...]
    channels: list[tuple[str, str]]          # (family, channel) of each residual group
    sigma: dict                              # (family, channel) -> noise (N or N*m)
    decay: dict                              # (family, channel) -> integral correlation time of residuals (s)
    samples: dict                            # family -> {"index","depth", channel: (measured, model)}
    grid: dict                               # {"depth", "fitted": (hook, torque), "initial": (...)}
    cost: float
    n_evaluations: int
    elapsed_s: float
    cov: np.ndarray
    diagnostics: list[str] = field(default_factory=list)
    bootstrap: dict | None = None
    model: ModelGrid | None = None
    options: dict = field(default_factory=dict)

    @property
    def values(self) -> dict[str, float]:
        return {p.name: p.value for p in self.parameters}

    def summary_rows(self) -> list[dict]:
        """One row per friction factor (for tables and ``calibration.csv``)."""
        rows = []
        for p in self.parameters:
            row = {"parameter": p.name, "sections": ",".join(f"hole.{k}" for k in p.group.file_index),
                   "families": ",".join(p.families), "friction": p.value, "std": p.std,
                   "lo95": p.lo95, "hi95": p.hi95, "case_friction": p.initial,
                   "determined": "yes" if p.determined else "no (held at the case's value)"}
            if self.bootstrap:
                lo, hi = self.bootstrap["interval"].get(p.name, (np.nan, np.nan))
                row.update({"bootstrap_lo95": lo, "bootstrap_hi95": hi})
            rows.append(row)
        return rows

    def residual_rows(self) -> list[dict]:
        """One row per used sample and channel: load case, bit depth, measured, model and residual
        (SI; headers ``name_unit``, the other channel's cells empty)."""
        rows = []
        for fam in self.families:
            s = self.samples[fam]
            for ch in FAMILIES[fam]:
                meas, mod = s[ch]
                for k in range(meas.size):
                    row = {"sample": int(s["index"][k]), "load_case": fam, "bit_depth_m": float(s["depth"][k])}
                    for c, tok in (("hook_load", "N"), ("surface_torque", "N_m")):
                        on = c == ch
                        row[f"{c}_measured_{tok}"] = float(meas[k]) if on else np.nan
                        row[f"{c}_model_{tok}"] = float(mod[k]) if on else np.nan
                        row[f"{c}_residual_{tok}"] = float(meas[k] - mod[k]) if on else np.nan
                    rows.append(row)
        return rows

    def depth_bins(self, step: float = 30.0) -> list[dict]:
        """Mean residual (N, or N*m for torque) per family and channel in bit-depth bins of ``step`` m, with the bins
        where it departs from the model: |mean| > 3 standard errors (the channel's noise and
        its correlation time counted) -- where the hole does not behave like the fitted model."""
        rows = []
        for fam in self.families:
            s = self.samples[fam]
            for ch in FAMILIES[fam]:
                meas, mod = s[ch]
                r = meas - mod
                sig = self.sigma[(fam, ch)]
                tau = self.decay.get((fam, ch), 0.0)
                dt = _median_dt(self.log, s["index"])
                inflate = 1.0 + 2.0 * tau / dt if dt > 0 else 1.0     # variance of a mean of correlated samples
                edges = np.arange(np.floor(s["depth"].min() / step) * step, s["depth"].max() + step, step)
                which = np.digitize(s["depth"], edges) - 1
                for b in np.unique(which):
                    m = which == b
                    mean = float(np.mean(r[m]))
                    se = sig * np.sqrt(inflate / m.sum())
                    rows.append({"load_case": fam, "channel": ch, "depth_top_m": float(edges[b]),
                                 "depth_bottom_m": float(edges[b] + step), "samples": int(m.sum()),
                                 "mean_residual": mean, "std_error": float(se),
                                 "departure": "yes" if abs(mean) > 3 * se else ""})
        return rows


def _median_dt(lg: FieldLog, index: np.ndarray) -> float:
    if lg.time is None or index.size < 2:
        return 1.0
    return float(np.median(np.diff(lg.time)))


def _noise_scale(y: np.ndarray) -> float:
    """White-noise level of a sampled signal from its first differences (robust: MAD)."""
    d = np.diff(y)
    if d.size < 3:
        return float(np.std(y)) or 1.0
    s = 1.4826 * np.median(np.abs(d - np.median(d))) / np.sqrt(2.0)
    return float(s) if s > 0 else float(np.std(y)) or 1.0


def _grid_depths(lo: float, hi: float, step: float, breaks: Sequence[float]) -> np.ndarray:
    n = max(2, int(np.ceil((hi - lo) / step)) + 1)
    pts = np.concatenate([np.linspace(lo, hi, n), [b for b in breaks if lo < b < hi]])
    pts = np.unique(pts)
    keep = np.concatenate([[True], np.diff(pts) > 0.5])   # no two grid depths within 0.5 m
    return pts[keep]


def _lag_pairs(t: np.ndarray, k: int, step: float) -> np.ndarray:
    """Indices ``i`` where samples ``i`` and ``i + k`` are ``k`` sample intervals apart in time
    (the same run: no connection between them)."""
    lag = t[k:] - t[:-k]
    return np.flatnonzero(np.abs(lag - k * step) <= 0.5 * step)


def _autocorrelation(r: np.ndarray, t: np.ndarray, max_lag: int = 60) -> np.ndarray:
    """Autocorrelation of residuals ``r`` (sorted by time ``t``) at lags 1, 2, … samples, from
    the pairs within one run; cut at the first lag where it is not significantly positive
    (below 2/sqrt(pairs)): rig noise is a sensor's white noise plus slower correlated parts
    (heave, stick-slip, filters), which a single exponential from lag 1 misses."""
    if r.size < 10:
        return np.zeros(0)
    step = float(np.median(np.diff(t)))
    var = float(np.mean(r * r))
    rho = []
    for k in range(1, min(max_lag, r.size - 1) + 1):
        i = _lag_pairs(t, k, step)
        if i.size < 10:
            break
        value = float(np.mean(r[i] * r[i + k])) / var
        if value < 2.0 / np.sqrt(i.size):
            break
        rho.append(value)
    return np.asarray(rho)


def _jacobian(fun, x: np.ndarray, step: float = 1e-4) -> np.ndarray:
    """Jacobian of the scaled residuals ``fun`` at ``x`` by central differences (``step`` in the
    friction factor: the model is smooth in it, the error is O(step^2))."""
    cols = []
    for k in range(x.size):
        h = np.zeros_like(x)
        h[k] = step
        cols.append((fun(x + h) - fun(x - h)) / (2 * step))
    return np.column_stack(cols)


def _meat(J: np.ndarray, t: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """``sum_ij J_i J_j^T rho(|i - j|)`` over the pairs of one run (samples sorted by time)."""
    B = J.T @ J
    if rho.size == 0 or J.shape[0] < 2:
        return B
    step = float(np.median(np.diff(t)))
    for k, value in enumerate(rho, start=1):
        i = _lag_pairs(t, k, step)
        C = value * (J[i].T @ J[i + k])
        B += C + C.T
    return B


def _psi(r: np.ndarray, loss: str, c: float) -> tuple[np.ndarray, np.ndarray]:
    """Influence ``psi(r)`` and its slope ``psi'(r)`` of scipy's ``loss`` at scale ``c`` for the
    residuals ``r`` (scipy minimises ``0.5 c^2 sum rho((r/c)^2)``, so ``psi = rho'(z) r`` and
    ``psi' = rho'(z) + 2 z rho''(z)`` with ``z = (r/c)^2``)."""
    if loss == "linear":
        return r, np.ones_like(r)
    z = (r / c) ** 2
    if loss == "soft_l1":
        return r / np.sqrt(1.0 + z), (1.0 + z) ** -1.5
    if loss == "huber":
        inner = z <= 1.0
        return np.where(inner, r, c * np.sign(r)), inner.astype(float)
    raise CaseError("--loss", loss, f"one of {', '.join(LOSSES)}")


def _robust_scale(r: np.ndarray) -> float:
    """Normal-consistent scale of residuals that may hold outliers: 1.4826 MAD about the median."""
    return float(1.4826 * np.median(np.abs(r - np.median(r))))


def _case_of(fam: str, cls: Classification, lg: FieldLog, idx: np.ndarray, case) -> LoadCase:
    """The tnd load case of a family; back-reaming at the median speed and rpm of its samples."""
    if fam == "pick_up":
        return LoadCase("pick_up", hook_speed=1.0)
    if fam == "slack_off":
        return LoadCase("slack_off", hook_speed=-1.0)
    rpm = float(np.median(lg.rpm[idx])) if lg.rpm is not None else 0.0
    if not rpm > 0:
        rpm = rotating_rpm(case)
    if fam == "rotating_off_bottom":
        return LoadCase("rotating_off_bottom", rpm=rpm)
    speed = float(np.median(cls.speed[idx])) if idx.size else DEFAULT_TRIP_SPEED
    return LoadCase("back_reaming", hook_speed=max(speed, 1e-3), rpm=rpm)


def calibrate(case, lg: FieldLog, *, sections: str | Sequence[str] = ("cased", "open"),
              rules: Rules | None = None, families: Sequence[str] = FITTED_DEFAULT, by_family: bool = False,
              spacing: float = 10.0, grid_step: float = 30.0, min_samples: int = 10,
              classification: Classification | None = None, model: ModelGrid | None = None,
              loss: str = "linear", f_scale: float = F_SCALE) -> Calibration:
    """Fit friction factors per group of hole sections to the log's hook loads and torques.

    Parameters
    ----------
    case:
        The case whose well, hole, string and mud the log was measured in.
    lg:
        The :class:`~drillstring.field.log.FieldLog`; bit depths beyond TD are refused.
    sections:
        Groups of hole sections with one factor each (:func:`~drillstring.field.model.resolve_sections`).
    rules, classification:
        Thresholds of :func:`~drillstring.field.classify.classify`, or a classification made before.
    families:
        Load-case families fitted (:data:`FAMILIES`); a family with fewer than ``min_samples``
        kept samples is left out (logged).
    by_family:
        One factor per group for tripping (pick-up, slack-off) and one for rotating
        (rotating off bottom, back-reaming) instead of one per group.
    spacing, grid_step:
        Station spacing of the soft-string model and spacing of the bit-depth grid (m).
    model:
        A :class:`ModelGrid` made before for the same case, sections and families (``Calibration.model``
        of an earlier fit): refits of other logs of the same trip skip building the stations.
    loss, f_scale:
        ``"linear"`` (least squares), ``"soft_l1"`` or ``"huber"`` (robust: a tight spot does not
        pull the factors; see the module docstring), with the loss's scale ``f_scale`` in noise
        standard deviations of each channel.
    """
    t0 = _time.perf_counter()
    if loss not in LOSSES:
        raise CaseError("--loss", loss, f"one of {', '.join(LOSSES)}")
    if not (np.isfinite(f_scale) and f_scale > 0):
        raise CaseError("f_scale", f_scale, "a positive number of noise standard deviations")
    bad = [f for f in families if f not in FAMILIES]
    if bad:
        raise CaseError("--families", ",".join(bad), f"load cases that can be fitted: {', '.join(FAMILIES)}")
    check_depths(lg, case.td)
    cls = classification if classification is not None else classify(lg, rules, fitted=tuple(families))
    groups = resolve_sections(case, sections)

    used, index = [], {}
    for fam in families:
        idx = np.flatnonzero(cls.mask(fam))
        if fam in ("rotating_off_bottom", "back_reaming") and lg.surface_torque is None:
            log.warning("%s: the log has no surface torque; left out", fam)
            continue
        if idx.size < min_samples:
            log.warning("%s: %d kept samples (fewer than %d); left out of the fit", fam, idx.size, min_samples)
            continue
        used.append(fam)
        index[fam] = idx
    if not used:
        counts = ", ".join(f"{k}: {v[1]} kept of {v[0]}" for k, v in cls.counts().items())
        raise CaseError("LOG", lg.source, f"no load case has {min_samples} usable samples ({counts}); see the "
                                         f"classification rules (--show-rules, --rule)")
    lcs = [_case_of(f, cls, lg, index[f], case) for f in used]

    # parameters: one per group, or per group and family kind
    kinds = sorted({_FAMILY_KIND[f] for f in used}, key=["trip", "rotating"].index) if by_family else [None]
    pnames, pgroup, pkind = [], [], []
    for g, grp in enumerate(groups):
        for kind in kinds:
            pnames.append(grp.name if kind is None else f"{grp.name}.{kind}")
            pgroup.append(g)
            pkind.append(kind)
    pmap = np.zeros((len(used), len(groups)), dtype=int)
    for j, fam in enumerate(used):
        for g in range(len(groups)):
            pmap[j, g] = next(p for p in range(len(pnames)) if pgroup[p] == g
                              and (pkind[p] is None or pkind[p] == _FAMILY_KIND[fam]))
    init_mu = np.array([np.mean([case.hole_sections[k].friction if case.hole_sections[k].friction is not None
                                 else case.friction for k in groups[pgroup[p]].file_index])
                        for p in range(len(pnames))])

    all_idx = np.concatenate([index[f] for f in used])
    depth = lg.bit_depth
    lo, hi = float(depth[all_idx].min()), float(depth[all_idx].max())
    breaks = case.hole().boundaries()
    ds = case.drillstring()
    bha = sum(c.length for c in ds.components if c.kind != "drill_pipe")
    if model is None:
        grid = _grid_depths(max(lo, float(case.trajectory().md[0]) + 1.0), hi, grid_step,
                            list(breaks) + [b + bha for b in breaks])
        model = ModelGrid(case, grid, groups, lcs, spacing=spacing)
    else:
        grid = model.depths
        if [c.name for c in model.cases] != used or [g.file_index for g in model.groups] != \
                [g.file_index for g in groups] or lo < grid[0] - 1.0 or hi > grid[-1] + 1e-6:
            raise CaseError("model", f"{len(grid)} depths {grid[0]:g}–{grid[-1]:g} m, {[c.name for c in model.cases]}",
                            f"a model grid of the same sections and load cases ({used}) covering {lo:g}–{hi:g} m")
        model.n_evaluations = 0

    # residual groups: (family, channel) with its samples, measured values and time
    resid_groups = []
    for j, fam in enumerate(used):
        idx = index[fam]
        for ch in FAMILIES[fam]:
            y = getattr(lg, ch)[idx]
            t = lg.time[idx] if lg.time is not None else idx.astype(float)
            resid_groups.append((j, fam, ch, idx, y, t))
    sigma = {(fam, ch): _noise_scale(y) for _, fam, ch, _, y, _ in resid_groups}

    def mu_of_case(theta):
        return theta[pmap]

    def predictions(theta):
        hook, torque = model.evaluate(mu_of_case(theta))
        out = []
        for j, fam, ch, idx, y, t in resid_groups:
            vals = hook[j] if ch == "hook_load" else torque[j]
            out.append(model.at(vals, depth[idx]))
        return out, hook, torque

    def residuals(theta, sig):
        preds, _, _ = predictions(theta)
        return np.concatenate([(y - p) / sig[(fam, ch)] for (_, fam, ch, _, y, _), p in zip(resid_groups, preds)])

    # which factors the log can tell: a group no grid depth reaches changes nothing
    reached = model.group_in_contact()
    free = np.array([bool(reached[pgroup[p]]) for p in range(len(pnames))])
    theta = init_mu.copy()

    def fit(theta_start, sig):
        x0 = theta_start[free]

        def fun(x):
            th = theta_start.copy()
            th[free] = x
            return residuals(th, sig)
        sol = least_squares(fun, np.clip(x0, 1e-3, 1.99), bounds=(0.0, 2.0), diff_step=1e-4, x_scale=0.1,
                            xtol=1e-7, ftol=1e-9, loss=loss, f_scale=f_scale)
        th = theta_start.copy()
        th[free] = sol.x
        return th, sol, fun

    diagnostics = []
    if not free.any():
        raise CaseError("--sections", ",".join(p for p in pnames), "no bit depth of the log puts pipe in these sections")
    theta, sol, _ = fit(theta, sigma)
    # second pass: each channel weighted by its own residual noise (robust: the MAD's, so a tight
    # spot is not counted as noise)
    preds, _, _ = predictions(theta)
    for (_, fam, ch, _, y, _), p in zip(resid_groups, preds):
        r = y - p
        scale = _robust_scale(r) if loss != "linear" else float(np.sqrt(np.mean(r ** 2)))
        sigma[(fam, ch)] = scale or sigma[(fam, ch)]
    theta, sol, fun = fit(theta, sigma)
    sig_fit = dict(sigma)          # the weights of the final fit (sol.jac carries them)
    preds, hook, torque = predictions(theta)
    n_res = sum(y.size for *_, y, _ in resid_groups)
    npar = int(free.sum())
    dof_factor = n_res / max(n_res - npar, 1)

    # covariance: sandwich with each residual group's variance and correlation in time
    J = sol.jac if loss == "linear" else _jacobian(fun, theta[free])
    if np.any(~np.isfinite(J)) or np.linalg.matrix_rank(J) < npar:
        raise CaseError("--sections", ",".join(pnames), "the log does not tell these factors apart (singular "
                                                        "Jacobian): fit fewer sections or add load cases")
    A = np.zeros((npar, npar))
    B = np.zeros_like(A)
    decay = {}
    row0 = 0
    for (_, fam, ch, idx, y, t), p in zip(resid_groups, preds):
        m = y.size
        r = (y - p) / sig_fit[(fam, ch)]
        psi, dpsi = _psi(r, loss, f_scale)
        Jg = J[row0:row0 + m]
        A += Jg.T @ (dpsi[:, None] * Jg)
        order = np.argsort(t, kind="stable")
        rho = _autocorrelation(psi[order], t[order])
        # correlation time: the sum of the autocorrelation in sample intervals (1 + 2 sum rho = variance inflation)
        decay[(fam, ch)] = float(np.sum(rho) * np.median(np.diff(np.sort(t)))) if rho.size else 0.0
        s2 = float(np.mean(psi ** 2)) * dof_factor
        # the channel's noise: RMS of the residuals (least squares) or their robust scale
        sigma[(fam, ch)] = (float(np.sqrt(s2)) if loss == "linear" else _robust_scale(r)) * sig_fit[(fam, ch)]
        B += s2 * _meat(Jg[order], t[order], rho)
        row0 += m
    if np.linalg.matrix_rank(A) < npar:
        raise CaseError("--loss", loss, "the robust fit discounts every sample of a factor; use --loss linear")
    Ainv = np.linalg.inv(A)
    cov_free = Ainv @ B @ Ainv
    cov = np.zeros((len(pnames), len(pnames)))
    fi = np.flatnonzero(free)
    cov[np.ix_(fi, fi)] = cov_free
    std = np.sqrt(np.clip(np.diag(cov), 0.0, None))

    params = []
    for p, name in enumerate(pnames):
        fams = tuple(f for j, f in enumerate(used) if pmap[j, pgroup[p]] == p)
        params.append(Parameter(name, groups[pgroup[p]], fams, float(theta[p]), float(std[p]),
                                float(theta[p] - Z95 * std[p]), float(theta[p] + Z95 * std[p]),
                                float(init_mu[p]), bool(free[p])))
        if not free[p]:
            diagnostics.append(f"{name}: no bit depth of the log puts pipe in these sections; held at the case's "
                               f"{init_mu[p]:g}")
        elif theta[p] <= 1e-6 or theta[p] >= 2.0 - 1e-6:
            diagnostics.append(f"{name}: the fit ran to the bound ({theta[p]:g}); the model does not explain the log "
                               f"there (check the classification, the mud density, the string)")

    samples = {}
    for (j, fam, ch, idx, y, t), p in zip(resid_groups, preds):
        s = samples.setdefault(fam, {"index": idx, "depth": depth[idx]})
        s[ch] = (y, p)
    # rotating off bottom: the hook load does not depend on friction; its departure is a
    # hook-load zero (block weight) or buoyancy error, said here rather than fitted
    if "rotating_off_bottom" in used:
        j = used.index("rotating_off_bottom")
        idx = index["rotating_off_bottom"]
        off = lg.hook_load[idx] - model.at(hook[j], depth[idx])
        samples["rotating_off_bottom"]["hook_load"] = (lg.hook_load[idx], model.at(hook[j], depth[idx]))
        if abs(np.mean(off)) > 3 * np.std(off) / np.sqrt(max(off.size / 10, 1)) and abs(np.mean(off)) > 5e3:
            diagnostics.append(f"rotating off-bottom hook load is {np.mean(off) / 1e3:+.1f} kN from the model's "
                               f"string weight on average: hook-load zero (block weight), mud density or string "
                               f"weight differ")
    h0, t0_ = model.evaluate(mu_of_case(init_mu))
    elapsed = _time.perf_counter() - t0
    log.info("calibration: %d residuals, %d evaluations of %d depths x %d load cases, %.2f s", n_res,
             model.n_evaluations, grid.size, len(used), elapsed)
    return Calibration(params, cls, lg, tuple(used), [(f, c) for _, f, c, *_ in resid_groups], sigma, decay,
                       samples, {"depth": grid, "cases": tuple(used), "fitted": (hook, torque), "initial": (h0, t0_)},
                       float(sol.cost), model.n_evaluations, elapsed, cov, diagnostics, model=model,
                       options={"sections": sections, "families": tuple(families), "by_family": by_family,
                                "spacing": spacing, "grid_step": grid_step, "min_samples": min_samples,
                                "loss": loss, "f_scale": f_scale})


def bootstrap(case, cal: Calibration, n: int = 100, seed: int = 0, block: float | None = None) -> dict:
    """Moving-block bootstrap of a calibration: ``n`` refits of the model at the fitted factors
    plus the fit's own residuals resampled in blocks of consecutive samples (``block`` s; default
    four times the longest correlation time, at least 10 samples), so correlated noise stays
    correlated. Returns ``{"values": (n, n_parameters), "interval": {name: (lo95, hi95)}}`` and
    stores it in ``cal.bootstrap``. Classification and model grid are those of ``cal``.
    """
    if n < 2:
        raise CaseError("--bootstrap", n, "at least 2 resamples (100 or more for a 95 % interval)")
    rng = np.random.default_rng(seed)
    lg = cal.log
    dt = _median_dt(lg, np.arange(lg.n))
    tau = max(cal.decay.values(), default=0.0)
    length = max(10, int(np.ceil((block if block is not None else 4.0 * tau) / dt)))
    values = np.empty((n, len(cal.parameters)))
    for b in range(n):
        chans = {"hook_load": lg.hook_load.copy(), "surface_torque": None if lg.surface_torque is None
                 else lg.surface_torque.copy()}
        for fam in cal.families:
            s = cal.samples[fam]
            order = np.argsort(lg.time[s["index"]] if lg.time is not None else s["index"], kind="stable")
            for ch in FAMILIES[fam]:
                meas, mod = s[ch]
                r = (meas - mod)[order]
                m = r.size
                starts = rng.integers(0, max(m - length, 0) + 1, size=int(np.ceil(m / length)))
                res = np.concatenate([r[a:a + length] for a in starts])[:m]
                chans[ch][s["index"][order]] = mod[order] + res
        from dataclasses import replace as _replace
        lg_b = _replace(lg, hook_load=chans["hook_load"], surface_torque=chans["surface_torque"])
        opts = cal.options
        fit = calibrate(case, lg_b, sections=opts["sections"], families=opts["families"], by_family=opts["by_family"],
                        spacing=opts["spacing"], grid_step=opts["grid_step"], min_samples=opts["min_samples"],
                        classification=cal.classification, model=cal.model, loss=opts.get("loss", "linear"),
                        f_scale=opts.get("f_scale", F_SCALE))
        values[b] = [p.value for p in fit.parameters]
    interval = {p.name: (float(np.percentile(values[:, k], 2.5)), float(np.percentile(values[:, k], 97.5)))
                for k, p in enumerate(cal.parameters)}
    cal.bootstrap = {"values": values, "interval": interval, "block_samples": length, "n": n}
    return cal.bootstrap
