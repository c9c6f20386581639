"""Run a sweep: every case of a grid through a Dask client, one atomic record per case.

:func:`run_sweep` builds the cases (``Case`` fields replaced and re-validated), hashes them,
skips those already recorded (``resume``), submits the rest to a ``dask.distributed`` client
(a local cluster of one single-threaded worker process per core unless a client is given) and
writes each record as its case comes back, in completion order. The worker task
(:func:`run_case`) writes the case's full result file under a temporary name and renames it into
place; it never raises: a failure comes back as a record with the error, is resubmitted once
(``retries``) and, failing again, is recorded as failed while the other cases go on. A worker
process that dies mid-case loses only that case's attempt: the scheduler reruns it on another
worker (its ``distributed.scheduler.allowed-failures`` bounds how often).
"""
from __future__ import annotations

import logging
import os
import shutil
import socket
import tempfile
import time
import traceback
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Callable, Sequence

import dask

from .. import __version__
from ..case.hashing import case_hash, canonical_content
from ..errors import CaseError
from ..files import commit_file
from .analyses import Analysis, check_options, get_analysis
from .grid import Grid, apply_values
from .records import (CASES_DIR, MANIFEST, atomic_write_json, load_record, record_key,
                      record_path, result_path)

log = logging.getLogger(__name__)

__all__ = ["run_sweep", "run_case", "plan_sweep", "PlannedCase", "local_client", "check_sweep_dir"]


@dataclass(frozen=True)
class PlannedCase:
    index: tuple[int, ...]
    changes: dict
    case: object
    case_hash: str
    key: str


def plan_sweep(case, grid: Grid, analysis: str, options: dict) -> list[PlannedCase]:
    """Every case of ``grid`` (validated; a bad value raises :class:`CaseError`), hashed and keyed."""
    out = []
    for p in grid.points():
        c = apply_values(case, p.changes)
        h = case_hash(c)
        out.append(PlannedCase(p.index, p.changes, c, h, record_key(h, analysis, options)))
    return out


def run_case(case, analysis: Analysis | str, options: dict, sweep_dir: str, key: str, chash: str,
             attempt: int) -> dict:
    """The worker task: run one case, write its result file, return its record (never raises).

    ``analysis`` travels as the :class:`Analysis` itself (its ``run`` a module-level function), so
    an analysis registered only in the client process runs on any worker.
    """
    t0 = time.perf_counter()
    an = analysis if isinstance(analysis, Analysis) else get_analysis(analysis)
    analysis = an.name
    final = result_path(Path(sweep_dir), key, an.suffix)
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = final.with_name(f".{key}.{os.getpid()}.{attempt}.tmp{an.suffix}")
    rec = {"key": key, "case_hash": chash, "analysis": analysis, "options": options, "attempt": attempt,
           "pid": os.getpid(), "host": socket.gethostname(), "drillstring_version": __version__}
    try:
        # a case is one task: nothing inside it goes back to the cluster (xarray would otherwise
        # take a scheduler-held write lock for each netCDF file it writes from a worker)
        with dask.config.set(scheduler="synchronous"):
            metrics = an.run(case, tmp, options)
        if set(metrics) != set(an.metrics):
            raise RuntimeError(f"analysis {analysis} returned metrics {sorted(set(metrics) ^ set(an.metrics))} "
                               "outside its declared set")
        commit_file(tmp, final)
        _remove_siblings(tmp)
        rec.update(status="ok", error="", error_type="", metrics={k: float(v) for k, v in metrics.items()},
                   result_file=f"{CASES_DIR}/{final.name}")
    except Exception as exc:   # the record carries the error; the sweep goes on
        log.warning("case %s failed (attempt %d): %s: %s", key, attempt, type(exc).__name__, exc)
        _remove_siblings(tmp)
        try:
            tmp.unlink()
        except OSError:
            pass
        rec.update(status="failed", error=str(exc), error_type=type(exc).__name__,
                   traceback=traceback.format_exc(limit=8), metrics={k: float("nan") for k in an.metrics},
                   result_file="")
    rec["wall_time_s"] = time.perf_counter() - t0
    rec["finished_at"] = datetime.now(timezone.utc).isoformat(timespec="seconds")
    return rec


def _remove_siblings(tmp: Path) -> None:
    """What a run leaves beside its temporary result (checkpoint, lock file): not needed by a sweep."""
    for p in tmp.parent.glob(tmp.name + ".*"):
        try:
            shutil.rmtree(p) if p.is_dir() else p.unlink()   # a run's store is a folder
        except OSError:
            pass


def local_client(workers: int | None = None):
    """A client of a new local cluster: ``workers`` single-threaded processes (default: one per core)."""
    from distributed import Client, LocalCluster
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster)


def _manifest(case, grid: Grid, analysis: str, options: dict, plan: list[PlannedCase]) -> dict:
    points = [{"index": list(p.index), "changes": p.changes, "key": p.key, "case_hash": p.case_hash} for p in plan]
    return {"analysis": analysis, "options": options, "grid": grid.to_dict(), "points": points, "case_name": case.name,
            "case_hash": case_hash(case), "case": canonical_content(case), "drillstring_version": __version__,
            "written_at": datetime.now(timezone.utc).isoformat(timespec="seconds")}


def _clean_temporaries(sweep_dir: Path) -> None:
    """Leftovers of attempts whose worker died (temporary results, their stores and locks)."""
    for p in (sweep_dir / CASES_DIR).glob(".*.tmp*"):
        try:
            shutil.rmtree(p) if p.is_dir() else p.unlink()
        except OSError:
            pass


def check_sweep_dir(sweep_dir, resume: bool) -> None:
    """Refuse to start a new sweep in a folder that holds one (``resume`` continues it instead)."""
    sweep_dir = Path(sweep_dir)
    if sweep_dir.exists() and not sweep_dir.is_dir():
        raise CaseError("-o", str(sweep_dir), "is a file; the sweep directory must be a folder")
    cases_dir = sweep_dir / CASES_DIR
    if not resume and cases_dir.is_dir() and any(cases_dir.glob("*.json")):
        raise CaseError("-o", str(sweep_dir), "already holds a sweep: add --resume to continue it "
                        "(finished cases are kept), or choose another folder")


def run_sweep(case, grid: Grid | dict | Sequence[str], analysis: str, client=None, *, out=None,
              resume: bool = False, options: dict | None = None, zip: bool = False, workers: int | None = None,
              scheduler: str | None = None, retries: int = 1,
              progress: Callable[[int, int, dict | None], None] | None = None):
    """Run ``analysis`` on every case of ``grid``; return the gathered :class:`xarray.Dataset`.

    ``grid``: a :class:`Grid`, ``{field: [values]}`` or ``--vary`` strings (``zip`` pairs them);
    ``client``: a ``distributed.Client`` (default: ``scheduler``'s cluster if given, else a new
    local cluster of ``workers`` processes, closed at the end); ``out``: the sweep directory
    (default: a new temporary one); ``resume``: keep the cases already recorded there with the
    same case hash and rerun the rest; ``options``: the analysis's options (``duration``,
    ``discard`` for ``run``; ``spacing`` for ``tnd``; ``modes`` for ``modal``); ``retries``:
    resubmissions of a failed case; ``progress(done, total, record)`` after each case.
    The Dataset has the swept fields as dimensions (SI coordinates) and one variable per metric,
    plus ``status``, ``error``, ``case_hash``, ``result_file``; it is also written to
    ``out/summary.nc`` and ``out/summary.csv``.
    """
    from .dataset import gather, write_summary

    an = get_analysis(analysis)
    options = check_options(an, options or {})
    if not isinstance(grid, Grid):
        grid = Grid.build(case, grid, zip=zip)
    sweep_dir = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix="drillstring-sweep-"))
    cases_dir = sweep_dir / CASES_DIR
    check_sweep_dir(sweep_dir, resume)
    plan = plan_sweep(case, grid, analysis, options)
    cases_dir.mkdir(parents=True, exist_ok=True)
    _clean_temporaries(sweep_dir)
    atomic_write_json(sweep_dir / MANIFEST, _manifest(case, grid, analysis, options, plan))

    records: dict[str, dict] = {}
    todo: list[PlannedCase] = []
    for p in plan:
        rec = load_record(sweep_dir, p.key, p.case_hash) if resume else None
        if rec is not None and rec.get("status") == "ok" and (sweep_dir / rec.get("result_file", "")).is_file():
            records[p.key] = rec
        else:
            todo.append(p)
    total = len({p.key for p in plan})
    done = len(records)
    log.info("sweep: %d cases, %d recorded, %d to run (%s)", total, done, len(todo), analysis)
    if progress is not None:
        progress(done, total, None)

    if todo:
        own = client is None
        if own:
            if scheduler:
                from distributed import Client
                try:
                    client = Client(scheduler, timeout=30)
                except (OSError, TimeoutError) as exc:
                    raise CaseError("--scheduler", scheduler, f"no dask scheduler answers there ({exc})") from None
            else:
                client = local_client(workers)
        try:
            done = _execute(client, todo, an, options, sweep_dir, retries, records, done, total, progress)
        finally:
            if own:
                cluster = getattr(client, "cluster", None)
                client.close()
                if cluster is not None and not scheduler:
                    cluster.close()
    _clean_temporaries(sweep_dir)
    ds = gather(sweep_dir)
    with dask.config.set(scheduler="synchronous"):   # a local file: no cluster-wide lock needed
        write_summary(ds, sweep_dir)
    return ds


def _execute(client, todo, analysis, options, sweep_dir, retries, records, done, total, progress) -> int:
    from distributed import as_completed

    by_key: dict[str, PlannedCase] = {}
    futures = {}
    unique = []
    for p in todo:
        if p.key not in by_key:   # two grid points giving the same case run once
            by_key[p.key] = p
            unique.append(p)

    def submit(p: PlannedCase, attempt: int):
        f = client.submit(run_case, p.case, analysis, options, str(sweep_dir), p.key, p.case_hash, attempt,
                          key=f"drillstring-case-{p.key}-{attempt}-{os.getpid()}-{time.monotonic_ns()}", pure=False)
        futures[f.key] = (p, attempt)
        return f

    ac = as_completed([submit(p, 1) for p in unique])
    for fut in ac:
        p, attempt = futures.pop(fut.key)
        try:
            rec = fut.result()
        except Exception as exc:   # the task itself could not run (e.g. its workers kept dying)
            rec = {"key": p.key, "case_hash": p.case_hash, "analysis": analysis.name, "options": options,
                   "attempt": attempt, "status": "failed", "error": str(exc) or repr(exc),
                   "error_type": type(exc).__name__, "metrics": {}, "result_file": ""}
        finally:
            fut.release()
        rec["index"] = list(p.index)
        rec["changes"] = p.changes
        if rec["status"] != "ok" and attempt <= retries:
            log.info("retrying case %s (%s)", p.key, rec.get("error_type"))
            ac.add(submit(p, attempt + 1))
            continue
        atomic_write_json(record_path(sweep_dir, p.key), rec)
        records[p.key] = rec
        done += 1
        if progress is not None:
            progress(done, total, rec)
    return done
