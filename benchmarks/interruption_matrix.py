"""The interruption matrix: a transient run is interrupted in every way the issue names, then
resumed or read; every cell must end in a result identical to the uninterrupted run or in a
one-line refusal (exit 2, one ``error:`` line, no traceback).

Cells (``python benchmarks/interruption_matrix.py [--seed N] [--cells a,b,...]``):

* ``kill-random-K`` (K = 1..N): SIGKILL at a random instant of the run, then ``--resume``;
* ``kill-in-segment`` / ``kill-before-manifest``: SIGKILL while a results segment is half
  written / after it is renamed but before the manifest names it;
* ``kill-in-checkpoint`` / ``kill-after-checkpoint``: SIGKILL while the checkpoint's temporary
  file is half written / right after it is renamed;
* ``sigterm`` / ``sigint``: the run stops after the step, checkpoints, exits 143 / 130 naming the
  resume command; ``--resume`` then continues, equal to the uninterrupted run (the signal's
  checkpoint carries the kept factorization, so the resumed steps repeat the same iterations);
* ``truncate-segment`` / ``truncate-checkpoint``: a killed run's last segment / checkpoint cut
  in half: refused;
* ``corrupt-segment`` / ``corrupt-results``: 64 KiB zeroed inside a segment / a complete
  results file: refused when read (checksums), or the data read are identical;
* ``changed-wob`` / ``changed-friction`` / ``changed-dt`` / ``changed-mesh`` / ``other-checkpoint``:
  resume with a changed case or another run's checkpoint: refused with one line;
* ``concurrent``: a second run on the same output while the first runs: refused, the first
  ends identical.

Each run is a real ``drillstring run`` command (``drillstring.cli.main``) in a child forked from
this process, which has imported the package and compiled its kernels once (the uninterrupted
reference run), so a cell costs its own steps and static solve only.
"""
from __future__ import annotations

import argparse
import io
import os
import random
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "robustness"))

import badinput  # noqa: E402  (the small FE case, its TOML writer, the forked CLI runner)
import xarray as xr  # noqa: E402,F401  (imported before forking: children do not pay for it)

from drillstring.transient import output  # noqa: E402
from drillstring.transient import run as runmod  # noqa: E402  (the loop calls its own save_checkpoint name)

#: A resume repeats the uninterrupted arithmetic: from a regular checkpoint (both runs drop the
#: kept factorization there) and from a SIGTERM/SIGINT checkpoint between two regular ones (it
#: carries the factorization): equal to round-off.
EXACT = dict(rtol=1e-9, atol=1e-9)


def case_dict(duration: str = "0.12 s", wob: str = "20 kN", friction: float = 0.3, dt: str = "1.5 ms",
              element: str = "10 m") -> dict:
    d = badinput.base_case()
    d["operation"]["wob"] = wob
    d["hole"][0]["friction"] = friction
    d["mesh"]["element_length"] = element
    d["simulation"] = {"run": "drilling", "duration": duration, "dt": dt, "monitor": {"md": ["120 m", "250 m"]},
                       "output": {"checkpoint_interval": "0.015 s", "snapshot_interval": "0.015 s",
                                  "flush_every": 8}}
    return d


def write_case(folder: Path, **kw) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    p = folder / "case.toml"
    p.write_text(badinput.to_toml(case_dict(**kw)), encoding="utf-8")
    return p


# ---------------------------------------------------------------------------- forked CLI runs
class Child:
    """A ``drillstring`` command in a forked child; ``hook(n)`` runs in the child first."""

    def __init__(self, argv, cwd: Path, hook=None):
        self.out, self.err = cwd / f"stdout{id(self)}.txt", cwd / f"stderr{id(self)}.txt"
        self.t0 = time.perf_counter()
        self.pid = os.fork()
        if self.pid == 0:
            try:
                os.chdir(cwd)
                o = os.open(self.out, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
                e = os.open(self.err, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
                os.dup2(o, 1)
                os.dup2(e, 2)
                sys.stdout = io.TextIOWrapper(os.fdopen(1, "wb", closefd=False), encoding="utf-8", line_buffering=True)
                sys.stderr = io.TextIOWrapper(os.fdopen(2, "wb", closefd=False), encoding="utf-8", line_buffering=True)
                if hook is not None:
                    hook()
                code = 0
                from drillstring.cli import main
                sys.argv = ["drillstring", *argv]
                try:
                    main()
                except SystemExit as exc:
                    code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
            except BaseException:
                import traceback
                traceback.print_exc()
                sys.stderr.flush()
                os._exit(1)
        self.status = None

    def poll(self):
        if self.status is None:
            done, st = os.waitpid(self.pid, os.WNOHANG)
            if done:
                self.status = st
        return self.status

    def wait(self, limit=600.0):
        while self.poll() is None:
            if time.perf_counter() - self.t0 > limit:
                os.kill(self.pid, signal.SIGKILL)
                os.waitpid(self.pid, 0)
                raise TimeoutError(f"child ran longer than {limit:g} s")
            time.sleep(0.005)
        return self

    def signal(self, sig):
        if self.poll() is None:
            os.kill(self.pid, sig)

    @property
    def code(self):
        st = self.status
        return -os.WTERMSIG(st) if os.WIFSIGNALED(st) else os.WEXITSTATUS(st)

    @property
    def stderr(self) -> str:
        return self.err.read_text(errors="replace") if self.err.exists() else ""


def one_line_refusal(child: Child) -> tuple[bool, str]:
    lines = [ln for ln in child.stderr.splitlines() if ln.strip()]
    ok = child.code == 2 and len(lines) == 1 and lines[0].startswith("error:") and "Traceback" not in child.stderr
    return ok, (lines[-1] if lines else f"exit {child.code}")


def run_args(case: Path, out: Path, *extra) -> list:
    return ["run", str(case), "--out", str(out), *extra]


def data_of(path: Path) -> dict:
    ds = output.open_results(path)
    return {k: np.asarray(v.values) for k, v in ds.variables.items()}


def compare(ref: dict, got: dict, tol=EXACT) -> tuple[bool, str]:
    if set(ref) != set(got):
        return False, f"variables differ: {sorted(set(ref) ^ set(got))}"
    worst = 0.0
    for k in ref:
        a, b = ref[k], got[k]
        if a.shape != b.shape:
            return False, f"{k}: shape {a.shape} vs {b.shape}"
        if a.dtype.kind not in "biufc":     # text (e.g. the monitor_label coordinate): equal, exactly
            if not np.array_equal(a, b):
                return False, f"{k}: text differs"
            continue
        if not np.allclose(a, b, equal_nan=True, **tol):
            d = np.nanmax(np.abs(a - b))
            return False, f"{k}: max |diff| {d:.3g}"
        with np.errstate(invalid="ignore"):
            rel = np.nanmax(np.abs(a - b) / np.maximum(np.abs(a), 1e-300)) if a.size else 0.0
        if np.isfinite(rel):
            worst = max(worst, float(rel))
    return True, f"max relative difference {worst:.2g}"


# ---------------------------------------------------------------------------- hooks run in the child
def at_call(owner, name: str, n: int, action, when: str = "after"):
    """A hook: run ``action()`` at the n-th call of ``owner.name`` (a module's function or a class's
    method), before or after the call."""
    def hook():
        orig = getattr(owner, name)
        count = [0]

        def wrapped(*a, **kw):
            count[0] += 1
            if count[0] == n and when == "before":
                action()
            res = orig(*a, **kw)
            if count[0] == n and when == "after":
                action()
            return res

        setattr(owner, name, wrapped)
    return hook


def kill_at_call(owner, name: str, n: int, when: str = "before"):
    """A hook: SIGKILL this process at the n-th call of ``owner.name`` (before or after it)."""
    return at_call(owner, name, n, lambda: os.kill(os.getpid(), signal.SIGKILL), when)


def signal_at_call(owner, name: str, n: int, sig):
    """A hook: send ``sig`` to this process right after the n-th call of ``owner.name`` (the run's
    own thread goes on: its handler stops the loop after the step or batch it is in). A signal
    sent at a time would arrive after the end now that a cell's run takes half a second."""
    return at_call(owner, name, n, lambda: os.kill(os.getpid(), sig))


def pause_at_call(owner, name: str, n: int, ready: Path, go: Path, timeout: float = 120.0):
    """A hook: right after the n-th call of ``owner.name`` write the file ``ready`` and wait (up to
    ``timeout`` s) until the file ``go`` exists: the run holds its output's lock meanwhile, however
    fast it is."""
    def pause():
        ready.write_text("")
        t0 = time.perf_counter()
        while not go.exists() and time.perf_counter() - t0 < timeout:
            time.sleep(0.005)
    return at_call(owner, name, n, pause)


def kill_half_written(n: int, suffix: str):
    """A hook: at the n-th atomic commit of a file whose name ends with ``suffix`` (a segment's or
    the checkpoint's temporary file), cut the temporary file in half and SIGKILL (a kill while
    its bytes were being written)."""
    def hook():
        orig = output.commit_file     # the store's atomic commit (files.commit_file, as output calls it)
        count = [0]

        def wrapped(tmp, final):
            if str(final).endswith(suffix):
                count[0] += 1
                if count[0] == n:
                    size = os.path.getsize(tmp)
                    with open(tmp, "r+b") as f:
                        f.truncate(size // 2)
                    os.kill(os.getpid(), signal.SIGKILL)
            return orig(tmp, final)

        output.commit_file = wrapped
    return hook


# ---------------------------------------------------------------------------- the matrix
class Matrix:
    def __init__(self, root: Path, seed: int = 1, duration: str = "0.12 s"):
        self.root = root
        self.rng = random.Random(seed)
        self.duration = duration
        self.case = write_case(root / "case", duration=duration)
        self.ref_out = root / "ref" / "ref.nc"
        t0 = time.perf_counter()
        self._reference()
        self.ref_wall = time.perf_counter() - t0
        self.ref = data_of(self.ref_out)
        self._child_wall = None

    @property
    def child_wall(self) -> float:
        """How long a forked run takes (the span of the random kill instants), measured once."""
        if self._child_wall is None:
            t0 = time.perf_counter()
            c = Child(run_args(self.case, self.root / "ref" / "ref2.nc"), self.root).wait()
            self._child_wall = time.perf_counter() - t0
            assert c.code == 0, c.stderr[-2000:]
        return self._child_wall

    def _reference(self):
        """The uninterrupted run, in this process (this also compiles/loads every kernel)."""
        from drillstring.case import load_case
        from drillstring.transient import run_transient
        self.ref_out.parent.mkdir(parents=True, exist_ok=True)
        run_transient(load_case(self.case), self.ref_out)

    def folder(self, name) -> Path:
        f = self.root / name
        if f.exists():
            shutil.rmtree(f)
        f.mkdir(parents=True)
        return f

    def resume_and_compare(self, f: Path, out: Path, tol=EXACT, case=None) -> tuple[bool, str]:
        c = Child(run_args(case or self.case, out, "--resume"), f).wait()
        if c.code != 0:
            return False, f"resume exit {c.code}: {c.stderr.strip().splitlines()[-1:]}"
        return compare(self.ref, data_of(out), tol)

    def killed(self, f: Path, hook=None, delay=None) -> Path:
        """A run in ``f`` killed by ``hook`` or by SIGKILL after ``delay`` s; its output path."""
        out = f / "run.nc"
        c = Child(run_args(self.case, out), f, hook=hook)
        if delay is not None:
            while c.poll() is None and time.perf_counter() - c.t0 < delay:
                time.sleep(0.002)
            c.signal(signal.SIGKILL)
        c.wait()
        return out

    def readable_after_kill(self, out: Path) -> tuple[bool, str]:
        """Everything up to the last flush is readable (or nothing was written yet)."""
        if not output.store_path(out).exists() and not out.exists():
            return True, "nothing written yet"
        try:
            ds = output.open_results(out)
        except Exception as exc:     # noqa: BLE001 (a cell reports, it does not crash)
            return False, f"not readable after the kill: {exc}"
        n = ds.sizes.get("time", 0)
        ok, why = compare({k: self.ref[k][:n] for k in ("hook_load", "wob", "time")},
                          {k: np.asarray(ds[k].values) for k in ("hook_load", "wob", "time")})
        return ok, f"{n} samples readable; {why}"

    # -- cells
    def cell_kill(self, hook=None, delay=None):
        f = self.folder(f"kill-{self.rng.randrange(10 ** 9)}")
        out = self.killed(f, hook=hook, delay=delay)
        ok, why = self.readable_after_kill(out)
        if not ok:
            return False, why
        if not output.checkpoint_path(out).exists():
            # killed before the first checkpoint: --resume must say so in one line
            c = Child(run_args(self.case, out, "--resume"), f).wait()
            refused, line = one_line_refusal(c)
            return refused and "no checkpoint" in line, f"{why}; resume: {line}"
        ok2, why2 = self.resume_and_compare(f, out)
        return ok2, f"{why}; resumed: {why2}"

    def cell_signal(self, sig):
        f = self.folder(f"sig{sig}")
        out = f / "run.nc"
        # the signal comes from the loop's thread right after it hands its first regular checkpoint
        # to the store (mid-run, so the stop's own checkpoint lies between two regular ones)
        c = Child(run_args(self.case, out), f, hook=signal_at_call(output.ResultWriter, "checkpoint", 1, sig))
        c.wait()
        if c.code == 0:
            return False, "the run finished: the signal did not stop it"
        lines = [ln for ln in c.stderr.splitlines() if ln.strip()]
        if c.code != 128 + sig or len(lines) != 1 or "--resume" not in lines[0]:
            return False, f"exit {c.code}, stderr {lines[-2:]}"
        ok, why = self.resume_and_compare(f, out)
        return ok, f"exit {c.code} with the resume command; resumed: {why}"

    def cell_truncate(self, what: str):
        f = self.folder(f"truncate-{what}")
        out = self.killed(f, hook=kill_at_call(runmod, "save_checkpoint", 3, "after"))
        if what == "segment":
            m = output.read_manifest(output.store_path(out))
            target = output.store_path(out) / m["segments"][0]["file"]   # before the checkpoint: resume needs it
        else:
            target = output.checkpoint_path(out)
        with open(target, "r+b") as fh:
            fh.truncate(os.path.getsize(target) // 2)
        c = Child(run_args(self.case, out, "--resume"), f).wait()
        ok, why = one_line_refusal(c)
        return ok, why

    def cell_corrupt(self, what: str):
        f = self.folder(f"corrupt-{what}")
        if what == "segment":
            out = self.killed(f, hook=kill_at_call(runmod, "save_checkpoint", 3, "after"))
            target = output.store_path(out) / output.read_manifest(output.store_path(out))["segments"][1]["file"]
        else:
            done = f / "run.nc"
            c = Child(run_args(self.case, done), f).wait()
            if c.code != 0:
                return False, f"run exit {c.code}"
            # the results file alone (copied away from its store, as a user shares it)
            (f / "copy").mkdir()
            out = target = f / "copy" / "run.nc"
            shutil.copy(done, out)
        size = os.path.getsize(target)
        start = self.rng.randrange(0, max(1, size - 65536))
        with open(target, "r+b") as fh:
            fh.seek(start)
            fh.write(b"\0" * min(65536, size - start))
        c = Child(["export", str(out), "--to", "netcdf", "--out", str(f / "exported.nc")], f).wait()
        if c.code == 0:     # nothing that matters was hit (padding): the data must be the same
            ok, why = compare(self.ref, data_of(f / "exported.nc"))
            return ok, f"zeroed bytes {start}..{start + 65536} of {size} not detected; data {why}"
        ok, why = one_line_refusal(c)
        return ok, why

    def cell_changed(self, what: str):
        f = self.folder(f"changed-{what}")
        out = self.killed(f, hook=kill_at_call(runmod, "save_checkpoint", 3, "after"))
        if what == "other-checkpoint":
            g = self.folder("other-run")
            other = self.killed(g, hook=kill_at_call(runmod, "save_checkpoint", 3, "after"))
            shutil.copy(output.checkpoint_path(other), output.checkpoint_path(out))
            case = self.case
        else:
            kw = {"wob": dict(wob="25 kN"), "friction": dict(friction=0.35), "dt": dict(dt="1 ms"),
                  "mesh": dict(element="8 m")}[what]
            case = write_case(f / "changed", duration=self.duration, **kw)
        c = Child(run_args(case, out, "--resume"), f).wait()
        return one_line_refusal(c)

    def cell_concurrent(self):
        f = self.folder("concurrent")
        out = f / "run.nc"
        # the first run holds the lock at its first checkpoint until the second has ended (a run
        # takes half a second: without the pause the second could start after the first's end)
        ready, go = f / "first-is-running", f / "second-has-ended"
        a = Child(run_args(self.case, out), f,
                  hook=pause_at_call(output.ResultWriter, "checkpoint", 1, ready, go))
        while a.poll() is None and not ready.exists():
            time.sleep(0.002)
        b = Child(run_args(self.case, out), f).wait()
        go.write_text("")
        a.wait()
        ok_b, why_b = one_line_refusal(b)
        if a.code != 0:
            return False, f"first run exit {a.code}"
        ok_a, why_a = compare(self.ref, data_of(out))
        return ok_a and ok_b and "another run" in why_b, f"second: {why_b}; first: {why_a}"

    def cells(self, n_random: int = 10) -> dict:
        span = max(self.child_wall, 0.5)
        c = {f"kill-random-{k + 1}": (lambda d=self.rng.uniform(0.05, 1.0) * span: self.cell_kill(delay=d))
             for k in range(n_random)}
        c.update({
            "kill-in-segment": lambda: self.cell_kill(hook=kill_half_written(3, ".h5")),
            "kill-before-manifest": lambda: self.cell_kill(hook=kill_at_call(output, "_sha256", 4, "before")),
            "kill-in-checkpoint": lambda: self.cell_kill(hook=kill_half_written(2, ".ckpt.npz")),
            "kill-after-checkpoint": lambda: self.cell_kill(hook=kill_at_call(runmod, "save_checkpoint", 2, "after")),
            "sigterm": lambda: self.cell_signal(signal.SIGTERM),
            "sigint": lambda: self.cell_signal(signal.SIGINT),
            "truncate-segment": lambda: self.cell_truncate("segment"),
            "truncate-checkpoint": lambda: self.cell_truncate("checkpoint"),
            "corrupt-segment": lambda: self.cell_corrupt("segment"),
            "corrupt-results": lambda: self.cell_corrupt("results"),
            "changed-wob": lambda: self.cell_changed("wob"),
            "changed-friction": lambda: self.cell_changed("friction"),
            "changed-dt": lambda: self.cell_changed("dt"),
            "changed-mesh": lambda: self.cell_changed("mesh"),
            "other-checkpoint": lambda: self.cell_changed("other-checkpoint"),
            "concurrent": self.cell_concurrent,
        })
        return c


def run_matrix(root: Path, names=None, seed=1, duration="0.12 s", n_random=10, log=print) -> dict:
    m = Matrix(root, seed=seed, duration=duration)
    log(f"reference: {duration} simulated, {m.ref['time'].size} samples; a forked run takes {m.child_wall:.1f} s")
    cells = m.cells(n_random)
    results = {}
    for name, fn in cells.items():
        if names and name not in names:
            continue
        t0 = time.perf_counter()
        try:
            ok, why = fn()
        except Exception as exc:        # noqa: BLE001 (a crashing cell is a failed cell, reported)
            ok, why = False, f"{type(exc).__name__}: {exc}"
        results[name] = (ok, why, time.perf_counter() - t0)
        log(f"{'ok  ' if ok else 'FAIL'} {name:24s} {time.perf_counter() - t0:6.1f} s  {why}")
    return results


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cells", default="", help="comma-separated cell names (default: all)")
    ap.add_argument("--duration", default="0.12 s")
    ap.add_argument("--random", type=int, default=10, help="number of SIGKILLs at random instants")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        res = run_matrix(Path(d), [c for c in args.cells.split(",") if c], args.seed, args.duration, args.random)
    bad = [k for k, (ok, _, _) in res.items() if not ok]
    print(f"{len(res) - len(bad)}/{len(res)} cells end identical or in a one-line refusal" +
          (f"; failed: {', '.join(bad)}" if bad else ""))
    sys.exit(1 if bad else 0)
