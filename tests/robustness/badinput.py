"""The bad-input table: one entry per class of bad (or borderline) input, run through the CLI.

Each class builds a case (or a file standing in for one) in a scratch folder and runs one
``drillstring`` command on it, in a forked child with a time limit and a memory limit, and
classifies what happened:

* ``refused``  — exit code 2, one line on stderr starting with ``error:``, no traceback;
* ``accepted`` — exit code 0;
* ``crash``    — anything else (a traceback, another exit code, a signal);
* ``hang``     — still running after the time limit (killed);
* ``long``     — refused or accepted, but the message is longer than 2000 characters (the
  whole document echoed back) or the class's expected text is missing from the output
  (rich markup ate it).

``python tests/robustness/badinput.py`` prints the table and the counts;
``tests/robustness/test_bad_inputs.py`` asserts each class ends as it should.
"""
from __future__ import annotations

import io
import math
import os
import resource
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import drillstring.cli  # noqa: F401  (imported once here: each class forks a child with it loaded)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "transient"))
from transient_cases import short_well_dict  # noqa: E402  (the short test well, one definition)

TIME_LIMIT = float(os.environ.get("BADINPUT_TIME_LIMIT", 20.0))          # s per class (a hang is anything longer; refusals take ~0.1 s)
MEM_LIMIT = 3 * 2 ** 30    # bytes of address space for the child: "10**10**10" must not eat the machine
QUICK = 1.0                # s: unit-expression attacks must be refused within this (the "under a second")


def base_case() -> dict:
    """A small, valid FE case (the short test well of tests/transient): 420 m, build to 70°."""
    return short_well_dict(name="bad-input base case",
                           simulation={"run": "drilling", "duration": "0.03 s",
                                       "monitor": {"md": ["120 m", "250 m"]}})


# ------------------------------------------------------------------ a minimal TOML writer
def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        out = []
        for ch in v:
            if ch in '"\\':
                out.append("\\" + ch)
            elif ord(ch) < 0x20 or ord(ch) == 0x7F:
                out.append(f"\\u{ord(ch):04x}")
            else:
                out.append(ch)
        return '"' + "".join(out) + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def _key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() and k.isascii() else _toml_value(k)


def to_toml(d: dict) -> str:
    """TOML text of a case dict: scalars first, then tables (arrays of tables as [[...]])."""
    lines: list[str] = []

    def table(prefix: str, t: dict):
        for k, v in t.items():
            if not isinstance(v, dict) and not (isinstance(v, list) and v and all(isinstance(x, dict) for x in v)):
                lines.append(f"{_key(k)} = {_toml_value(v)}")
        for k, v in t.items():
            name = f"{prefix}.{_key(k)}" if prefix else _key(k)
            if isinstance(v, dict):
                lines.append(f"\n[{name}]")
                table(name, v)
            elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
                for x in v:
                    lines.append(f"\n[[{name}]]")
                    table(name, x)

    table("", d)
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ the classes
@dataclass
class Case:
    """One class of input. ``make(tmp) -> argv`` writes what it needs under ``tmp``."""

    name: str
    make: Callable[[Path], list]
    expect: str = "refused"            # refused | accepted
    contains: str | None = None        # text that must appear in the output (stdout + stderr)
    quick: bool = False                # must finish within QUICK seconds
    group: str = ""


def _set(d: dict, path: str, value):
    parts = path.split(".")
    t = d
    for p in parts[:-1]:
        t = t[int(p)] if isinstance(t, list) else t.setdefault(p, {})
    last = parts[-1]
    if isinstance(t, list):
        t[int(last)] = value
    else:
        t[last] = value


def _del(d: dict, path: str):
    parts = path.split(".")
    t = d
    for p in parts[:-1]:
        t = t[int(p)] if isinstance(t, list) else t[p]
    if isinstance(t, list):
        del t[int(parts[-1])]
    else:
        del t[parts[-1]]


def mutated(command: str = "check", extra: tuple = (), **changes):
    """A class maker: the base case with dotted fields set (``None`` deletes), one command."""

    def make(tmp: Path) -> list:
        d = base_case()
        for path, value in changes.items():
            path = path.replace("__", ".")
            if value is _DELETE:
                _del(d, path)
            else:
                _set(d, path, value)
        p = tmp / "case.toml"
        p.write_text(to_toml(d), encoding="utf-8")
        return [command, str(p), *[a.format(tmp=tmp) for a in extra]]

    return make


_DELETE = object()


def raw(text: bytes | str, command: str = "check"):
    def make(tmp: Path) -> list:
        p = tmp / "case.toml"
        if isinstance(text, str):
            p.write_text(text, encoding="utf-8")
        else:
            p.write_bytes(text)
        return [command, str(p)]

    return make


def with_case(edit: Callable[[dict, Path], None], command: str = "check", extra: tuple = ()):
    """A class maker whose edit may create files next to the case."""

    def make(tmp: Path) -> list:
        d = base_case()
        edit(d, tmp)
        p = tmp / "case.toml"
        p.write_text(to_toml(d), encoding="utf-8")
        return [command, str(p), *[a.format(tmp=tmp) for a in extra]]

    return make


def _survey(name_or_path: str | None = None, text: str | None = None):
    """Edit: the well from a survey file (written when ``text`` is given)."""

    def edit(d: dict, tmp: Path):
        path = name_or_path or "survey.csv"
        if text is not None:
            (tmp / path).write_text(text, encoding="utf-8")
        d["well"] = {"survey_file": str(path)}

    return edit


SURVEY_OK = "md_m,inc_deg,azi_deg\n0,0,0\n150,0,0\n300,40,10\n420,70,10\n"


def _fifo(tmp: Path, name: str) -> Path:
    p = tmp / name
    os.mkfifo(p)
    return p


def _special_case_file(kind: str):
    def make(tmp: Path) -> list:
        if kind == "dir":
            p = tmp / "adir.toml"
            p.mkdir()
        elif kind == "fifo":
            p = _fifo(tmp, "fifo.toml")
        elif kind == "zero":
            p = Path("/dev/zero")
        elif kind == "missing":
            p = tmp / "nope.toml"
        return ["check", str(p)]

    return make


def _special_survey(kind: str):
    def edit(d: dict, tmp: Path):
        if kind == "dir":
            (tmp / "sdir.csv").mkdir()
            path = str(tmp / "sdir.csv")
        elif kind == "fifo":
            path = str(_fifo(tmp, "sfifo.csv"))
        elif kind == "zero":
            path = "/dev/zero"
        else:
            path = str(tmp / "missing.csv")
        d["well"] = {"survey_file": path}

    return edit


def _out_is_file(command: str, flag: str = "-o"):
    def make(tmp: Path) -> list:
        p = tmp / "case.toml"
        p.write_text(to_toml(base_case()), encoding="utf-8")
        f = tmp / "afile"
        f.write_text("not a folder\n")
        return [command, str(p), flag, str(f)]

    return make


def _out_unwritable(command: str, flag: str = "-o", target: str = "/proc/drillstring-out"):
    def make(tmp: Path) -> list:
        p = tmp / "case.toml"
        p.write_text(to_toml(base_case()), encoding="utf-8")
        return [command, str(p), flag, target]

    return make


def _run_out_case(tmp: Path) -> list:
    """``run --out case.toml``: would overwrite the case itself with results."""
    p = tmp / "case.toml"
    p.write_text(to_toml(base_case()), encoding="utf-8")
    return ["run", str(p), "--out", str(p), "--duration", "0.003"]


def _run_out_dir(tmp: Path) -> list:
    p = tmp / "case.toml"
    p.write_text(to_toml(base_case()), encoding="utf-8")
    (tmp / "results").mkdir()
    (tmp / "results" / "keep.txt").write_text("x")
    return ["run", str(p), "--out", str(tmp / "results"), "--duration", "0.003"]


def _big_document_missing(tmp: Path) -> list:
    d = base_case()
    d["description"] = "x" * 1_000_000      # a 1 MB document: the message must not echo it
    del d["hole"][0]["diameter"]
    p = tmp / "case.toml"
    p.write_text(to_toml(d), encoding="utf-8")
    return ["check", str(p)]


def _deep_toml(tmp: Path) -> list:
    p = tmp / "case.toml"
    p.write_text("x = " + "[" * 5000 + "]" * 5000 + "\n")
    return ["check", str(p)]


NESTED = "(" * 5000 + "152.4" + ")" * 5000 + " mm"

CLASSES: list[Case] = [
    # --- quantities given as strings ---------------------------------------------------
    Case("nan in a string", mutated(**{"operation.wob": "nan kN"}), group="unit"),
    Case("inf in a string", mutated(**{"hole.0.diameter": "inf mm"}), group="unit"),
    Case("-inf in a string", mutated(**{"operation.rpm": "-inf rpm"}), group="unit"),
    Case("overflow 1e999", mutated(**{"string.component.1.od": "1e999 mm"}), group="unit"),
    Case("division by zero 1/0", mutated(**{"hole.0.diameter": "1/0 mm"}), quick=True, group="unit"),
    Case("400-digit number", mutated(**{"operation.wob": "1" * 400 + " N"}), quick=True, group="unit"),
    Case("power tower 10**10**10", mutated(**{"well.plan.td": "10**10**10 m"}), quick=True, group="unit"),
    Case("5000 nested parentheses", mutated(**{"hole.0.diameter": NESTED}), quick=True, group="unit"),
    Case("ANSI codes in a unit", mutated(**{"hole.0.diameter": "152.4 \x1b[31mmm\x1b[0m"}), quick=True, group="unit"),
    Case("100 kB unit expression", mutated(**{"hole.0.diameter": "1 " + "m*" * 50000 + "m"}), quick=True,
         group="unit"),
    Case("huge unit exponent", mutated(**{"hole.0.diameter": "1 mm**1e308"}), quick=True, group="unit"),
    Case("huge integer exponent", mutated(**{"hole.0.diameter": "2**99999999 mm"}), quick=True, group="unit"),
    Case("unknown unit", mutated(**{"hole.0.diameter": "152.4 blarg"}), group="unit"),
    Case("wrong dimension", mutated(**{"hole.0.diameter": "152.4 kg"}), group="unit"),
    Case("empty string", mutated(**{"hole.0.diameter": ""}), group="unit"),
    Case("unit without number", mutated(**{"hole.0.diameter": "mm"}), group="unit"),
    Case("python code in a quantity", mutated(**{"hole.0.diameter": "__import__('os').getcwd() mm"}),
         group="unit"),
    Case("complex number", mutated(**{"hole.0.diameter": "1j mm"}), group="unit"),
    Case("NUL in a quantity", mutated(**{"hole.0.diameter": "152\x00.4 mm"}), group="unit"),
    Case("temperature for a length", mutated(**{"hole.0.diameter": "100 degC"}), group="unit"),
    Case("bool as a quantity", mutated(**{"operation.wob": True}), group="unit"),
    Case("list as a quantity", mutated(**{"operation.wob": [1, 2]}), group="unit"),
    Case("table as a quantity", mutated(**{"operation.wob": {"a": 1}}), group="unit"),
    Case("dogleg per zero length", mutated(**{"well.plan.segment.1.build_rate": "3 deg/0 m"}), group="unit"),
    Case("nan dogleg", mutated(**{"well.plan.segment.1.build_rate": "nan deg/30 m"}), group="unit"),
    Case("bare nan (TOML)", mutated(**{"operation.friction": float("nan")}), group="unit"),
    Case("string number, no unit", mutated(**{"hole.0.diameter": "152.4"}), group="unit"),
    # --- plausibility -------------------------------------------------------------------
    Case("bare 152.4 hole diameter (152 m)", mutated(**{"hole.0.diameter": 152.4}), group="plausible"),
    Case("bare wob = 30 (30 N)", mutated(**{"operation.wob": 30}), group="plausible"),
    Case("wob 5000 t", mutated(**{"operation.wob": "5000 t"}), group="plausible"),
    Case("g negative", mutated(g=-9.81), group="plausible"),
    Case("g nan", mutated(g=float("nan")), group="plausible"),
    Case("g a word", mutated(g="strong"), group="plausible"),
    Case("g 1000", mutated(g=1000.0), group="plausible"),
    Case("eccentricity beyond clearance", mutated(**{"string.component.1.eccentricity": "50 mm"}), group="plausible"),
    Case("DLS 2700 deg/30 m", mutated(**{"well.plan.segment.1.build_rate": "2700 deg/30 m"}), group="plausible"),
    Case("td 1e12 m", mutated(**{"well.plan.td": "1e12 m", "well.plan.segment.2.to_md": "1e12 m"}),
         group="plausible"),
    Case("station step 1 um", mutated(**{"well.plan.station_step": "1 um"}), group="plausible"),
    Case("rpm 1e5", mutated(**{"operation.rpm": "1e5 rpm"}), group="plausible"),
    Case("friction 5", mutated(**{"operation.friction": 5.0}), group="plausible"),
    Case("component od 10 m", mutated(**{"string.component.1.od": "10 m"}), group="plausible"),
    Case("element length 1 um", mutated(**{"mesh.element_length": "1 um"}), group="plausible"),
    Case("element length 1e6 m", mutated(**{"mesh.element_length": "1e6 m"}), group="plausible"),
    Case("contact stiffness 1e30 N/m", mutated(**{"hole.0.contact_stiffness": "1e30 N/m"}), group="plausible"),
    Case("restitution 0", mutated(**{"hole.0.restitution": 0.0}), group="plausible"),
    Case("hook speed 1e5 m/s", mutated(**{"operation.hook_speed": "1e5 m/s"}), group="plausible"),
    Case("torque on bit 1e12 N*m", mutated(**{"operation.torque_on_bit": "1e12 N*m"}), group="plausible"),
    Case("E 1 Pa", mutated(**{"string.component.1.E": "1 Pa"}), group="plausible"),
    Case("component density 1 kg/m3", mutated(**{"string.component.1.rho": "1 kg/m3"}), group="plausible"),
    Case("tie-in TVD 1e12 m", mutated(**{"well.tie_in": {"tvd": "1e12 m"}}), group="plausible"),
    Case("negative bit depth", mutated(**{"operation.bit_depth": "-10 m"}), group="plausible"),
    Case("added-mass coefficient -5", mutated(**{"mud.added_mass_coefficient": -5.0}), group="plausible"),
    Case("survey inclination 200 deg", with_case(_survey(text="md,inc,azi\n0,0,0\n200,200,0\n420,10,0\n")),
         group="plausible"),
    Case("survey azimuth 1e20 deg", with_case(_survey(text="md,inc,azi\n0,0,0\n200,10,1e20\n420,10,0\n")),
         group="plausible"),
    Case("survey MD 1e12 m", with_case(_survey(text="md,inc,azi\n0,0,0\n200,10,0\n1e12,10,0\n")),
         group="plausible"),
    Case("survey nan", with_case(_survey(text="md,inc,azi\n0,0,0\n200,nan,0\n420,10,0\n")), group="plausible"),
    Case("simulation dt 1 ns", mutated(**{"simulation.dt": "1 ns"}), group="plausible"),
    Case("simulation duration 1e12 s", mutated(**{"simulation.duration": "1e12 s"}), group="plausible"),
    # --- structure ----------------------------------------------------------------------
    Case("missing name", mutated(name=_DELETE), group="structure"),
    Case("missing hole", mutated(hole=_DELETE), group="structure"),
    Case("missing field in a 1 MB document", _big_document_missing, group="structure"),
    Case("unknown key", mutated(**{"operation.weight_on_bit": "1 t"}), group="structure"),
    Case("hole is a string", mutated(hole="abc"), group="structure"),
    Case("no components", mutated(**{"string.component": []}), group="structure"),
    Case("unknown component kind", mutated(**{"string.component.1.kind": "banana"}), group="structure"),
    Case("two fill components", mutated(**{"string.component.4.length": "fill"}), group="structure"),
    Case("no well source", mutated(well={"name": "x"}), group="structure"),
    Case("unknown model", mutated(model="quantum"), group="structure"),
    Case("simulation is a string", mutated(simulation="fast"), group="structure"),
    Case("simulation unknown key", mutated(**{"simulation.speed": 3}), group="structure"),
    Case("simulation dt nan", mutated(**{"simulation.dt": "nan s"}), group="structure"),
    Case("monitor node beyond the mesh", mutated(**{"simulation.monitor": {"nodes": [99999]}}), group="structure"),
    Case("negative monitor node", mutated(**{"simulation.monitor": {"nodes": [-5]}}), group="structure"),
    Case("central-difference dt above the limit",
         mutated(**{"simulation.integrator": "central_difference", "simulation.dt": "10 ms"}), group="structure"),
    Case("lumped model, bad table", mutated(model="lumped", lumped={"foo": 1}), group="structure"),
    Case("torsion model, bad table", mutated(model="torsion", torsion={"foo": 1}), group="structure"),
    Case("invalid TOML", raw("name = \n[[[\n"), group="structure"),
    Case("not UTF-8", raw(b"name = \"\xff\xfe\"\n"), group="structure"),
    Case("empty file", raw(""), group="structure"),
    Case("binary garbage", raw(bytes(range(256)) * 16), group="structure"),
    Case("duplicate key", raw('name = "a"\nname = "b"\n'), group="structure"),
    Case("5000-deep TOML arrays", _deep_toml, group="structure"),
    # --- rich markup ----------------------------------------------------------------------
    Case("markup-like case name is printed as written",
         mutated(name="well [length] [bold]x[/bold]"), expect="accepted", contains="[length] [bold]x[/bold]",
         group="markup"),
    Case("closing tag in a case name", mutated(name="[/x] name"), expect="accepted", contains="[/x] name",
         group="markup"),
    Case("closing tag in a bad unit", mutated(**{"hole.0.diameter": "152 [/x]"}), contains="[/x]", group="markup"),
    Case("dimension text in a message", mutated(**{"hole.0.diameter": "152.4 kg"}), contains="[mass]",
         group="markup"),
    # --- files ----------------------------------------------------------------------------
    Case("case file is a directory", _special_case_file("dir"), group="file"),
    Case("case file is a FIFO", _special_case_file("fifo"), quick=True, group="file"),
    Case("case file is /dev/zero", _special_case_file("zero"), quick=True, group="file"),
    Case("case file missing", _special_case_file("missing"), group="file"),
    Case("survey file is a directory", with_case(_special_survey("dir")), group="file"),
    Case("survey file is a FIFO", with_case(_special_survey("fifo")), quick=True, group="file"),
    Case("survey file is /dev/zero", with_case(_special_survey("zero")), quick=True, group="file"),
    Case("survey file missing", with_case(_special_survey("missing")), group="file"),
    Case("survey file is fine", with_case(_survey(text=SURVEY_OK)), expect="accepted", group="file"),
    Case("survey unit unknown", with_case(_survey(text="md [furlong**1000],inc,azi\n0,0,0\n1,1,1\n2,2,2\n")),
         group="file"),
    Case("survey unit with markup", with_case(_survey(text="md [/x],inc,azi\n0,0,0\n100,1,1\n420,2,2\n")),
         contains="[/x]", group="file"),
    Case("survey binary", with_case(lambda d, tmp: ((tmp / "b.csv").write_bytes(bytes(range(256))),
                                                    d.__setitem__("well", {"survey_file": "b.csv"}))),
         group="file"),
    Case("out folder is an existing file (well)", _out_is_file("well"), group="file"),
    Case("out folder is an existing file (tnd)", _out_is_file("tnd"), group="file"),
    Case("out folder not writable (well)", _out_unwritable("well"), group="file"),
    Case("out folder not writable (tnd)", _out_unwritable("tnd"), group="file"),
    Case("run --out is the case file", _run_out_case, group="file"),
    Case("run --out is a folder", _run_out_dir, group="file"),
    Case("run --out not writable", _out_unwritable("run", "--out", "/proc/drillstring-out/r.nc"), group="file"),
]


# ------------------------------------------------------------------ running a class
@dataclass
class Outcome:
    name: str
    status: str            # refused | accepted | crash | hang | long
    seconds: float
    detail: str = ""
    expect: str = "refused"
    ok: bool = field(default=False)


def _child(argv: list, out_path: Path, err_path: Path, cwd: Path):
    os.chdir(cwd)
    out = os.open(out_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    err = os.open(err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    os.dup2(out, 1)
    os.dup2(err, 2)
    sys.stdout = io.TextIOWrapper(os.fdopen(1, "wb", closefd=False), encoding="utf-8", line_buffering=True)
    sys.stderr = io.TextIOWrapper(os.fdopen(2, "wb", closefd=False), encoding="utf-8", line_buffering=True)
    resource.setrlimit(resource.RLIMIT_AS, (MEM_LIMIT, MEM_LIMIT))
    code = 0
    try:
        from drillstring.cli import main
        sys.argv = ["drillstring", *argv]
        main()
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except BaseException:      # an uncaught exception: a traceback, as the console script would show
        import traceback
        traceback.print_exc()
        code = 1
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    finally:
        os._exit(code)


def run_class(c: Case, tmp: Path, time_limit: float = TIME_LIMIT) -> Outcome:
    tmp.mkdir(parents=True, exist_ok=True)
    argv = c.make(tmp)
    out_path, err_path = tmp / "stdout.txt", tmp / "stderr.txt"
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:
        try:
            _child(argv, out_path, err_path, tmp)
        finally:
            os._exit(70)
    status = None
    while time.perf_counter() - t0 < time_limit:
        done, st = os.waitpid(pid, os.WNOHANG)
        if done:
            status = st
            break
        time.sleep(0.005)
    seconds = time.perf_counter() - t0
    if status is None:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        return Outcome(c.name, "hang", seconds, f"killed after {time_limit:g} s", c.expect)
    out = out_path.read_text(errors="replace")
    err = err_path.read_text(errors="replace")
    text = out + err
    if os.WIFSIGNALED(status):
        res = Outcome(c.name, "crash", seconds, f"signal {os.WTERMSIG(status)}", c.expect)
    else:
        code = os.WEXITSTATUS(status)
        lines = [ln for ln in err.splitlines() if ln.strip()]
        if code == 2 and "Traceback" not in text and len(lines) == 1 and lines[0].startswith("error:"):
            res = Outcome(c.name, "refused", seconds, lines[0][:300], c.expect)
        elif code == 0 and "Traceback" not in err:
            res = Outcome(c.name, "accepted", seconds, out.strip().splitlines()[-1][:200] if out.strip() else "",
                          c.expect)
        else:
            last = err.strip().splitlines()[-1] if err.strip() else f"exit {code}"
            res = Outcome(c.name, "crash", seconds, f"exit {code}: {last[:300]}", c.expect)
    if res.status in ("refused", "accepted"):
        if len(err) > 2000:
            res.status, res.detail = "long", f"{len(err)} characters on stderr"
        elif c.contains is not None and c.contains not in text:
            res.status, res.detail = "long", f"expected text {c.contains!r} missing: {res.detail}"
    res.ok = res.status == c.expect and (not c.quick or seconds < QUICK + 0.5)  # + fork/import margin
    return res


def run_table(root: Path, classes=None) -> list[Outcome]:
    outs = []
    for i, c in enumerate(classes or CLASSES):
        outs.append(run_class(c, root / f"c{i:03d}"))
    return outs


def counts(outs: list[Outcome]) -> dict:
    res: dict = {}
    for o in outs:
        res[o.status] = res.get(o.status, 0) + 1
    return res


if __name__ == "__main__":
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        outs = run_table(Path(d))
    for o in outs:
        mark = "ok " if o.ok else "BAD"
        print(f"{mark} {o.status:8s} {o.seconds:6.2f}s  {o.name}: {o.detail[:160]}")
    print(f"{len(outs)} classes:", counts(outs), f"as expected: {sum(o.ok for o in outs)}")
