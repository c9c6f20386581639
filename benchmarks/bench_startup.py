"""Start-up time of the CLI: ``drillstring --help`` and ``drillstring check CASE``.

    python benchmarks/bench_startup.py [--repeat 3] [--case examples/jinqian_511_7_h1/case.toml]

Each command runs in a fresh interpreter (``python -m drillstring.cli``, what the console script
runs, without a version manager's shim in front); the median of ``--repeat`` runs is printed next
to ``python -c pass`` of the same interpreter (the floor) and the ratio to it, which holds better
than seconds on a shared machine. Also printed: which heavy libraries each command imported.
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("numba", "matplotlib", "xarray", "scipy", "pint", "pandas", "h5py", "plotly", "dask")
PROBE = ("import runpy, sys, json, atexit\n"
         "atexit.register(lambda: sys.stderr.write('\\nMODULES ' + json.dumps(sorted({m.split('.')[0] "
         "for m in sys.modules}))))\n"
         "sys.argv = ['drillstring'] + sys.argv[1:]\n"
         "runpy.run_module('drillstring.cli', run_name='__main__')\n")


def timed(argv: list[str], repeat: int) -> tuple[float, list[str]]:
    times, modules = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = subprocess.run(argv, capture_output=True, text=True, cwd=ROOT)
        times.append(time.perf_counter() - t0)
        if "MODULES " in r.stderr:
            modules = json.loads(r.stderr.rsplit("MODULES ", 1)[1])
    return statistics.median(times), [m for m in HEAVY if m in modules]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--case", default=str(ROOT / "examples" / "jinqian_511_7_h1" / "case.toml"))
    args = ap.parse_args()
    py = sys.executable
    floor, _ = timed([py, "-c", "pass"], args.repeat)
    print(f"python -c pass            {floor:6.3f} s   (floor)")
    for label, argv in (("import drillstring.cli", [py, "-c", "import drillstring.cli"]),
                        ("drillstring --help", [py, "-c", PROBE, "--help"]),
                        (f"drillstring check {Path(args.case).parent.name}", [py, "-c", PROBE, "check", args.case])):
        t, heavy = timed(argv, args.repeat)
        extra = f"   imports {', '.join(heavy) or 'none of ' + '/'.join(HEAVY[:4])}" if argv[2:3] == [PROBE] else ""
        print(f"{label:<26}{t:6.3f} s   {t / floor:5.1f} x floor{extra}")


if __name__ == "__main__":
    main()
