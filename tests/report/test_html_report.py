"""The HTML report: self-contained, in field units, every figure rendered in real headless Chromium.

One small case (tests/report/small_case.toml) gives every section: well, T&D, broomstick, FE
statics, Campbell and a 0.15 s FE transient. The page is opened in Debian's ``chromium``
through the DevTools protocol (console and exceptions captured from before the load), each
plotly figure is checked to have laid out and drawn, and a full-page screenshot is saved
(``DRILLSTRING_SCREENSHOTS=DIR`` keeps a copy).
"""
from __future__ import annotations

import json
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from drillstring.case import load_case
from drillstring.errors import CaseError
from drillstring.report import capture_warnings, html_report

from report_browser import find_browser, open_page

HERE = Path(__file__).parent
CASE = HERE / "small_case.toml"
# figures the small case must give: 3-D path, survey, T&D, broomstick, static, Campbell, and the
# transient's surface, spin, orbits, monitors and profiles
EXPECTED_FIGURES = 11

PROBE = """(() => {
  const divs = [...document.querySelectorAll('.js-plotly-plot')];
  return {
    meta: JSON.parse(document.getElementById('drillstring-report-meta').textContent).figures,
    figures: divs.map(d => ({
      id: d.id,
      laid_out: !!d._fullLayout,
      svg: d.querySelectorAll('svg.main-svg').length,
      traces: (d._fullData || []).length,
      drawn: d.querySelectorAll('.scatterlayer .trace path.js-line, .scatterlayer .trace .point').length,
      webgl: d.querySelectorAll('.gl-container canvas').length,
      no_webgl: (d.textContent || '').includes('WebGL is not supported'),
      height: d.getBoundingClientRect().height,
    })),
  };
})()"""


# every figure laid out, the 3-D one with its WebGL canvas
READY = """[...document.querySelectorAll('.js-plotly-plot')].every(d => d._fullLayout)
  && document.querySelectorAll('.js-plotly-plot').length > 0
  && document.querySelectorAll('#fig-well-1 .gl-container canvas').length > 0"""


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The report of the small case in field units, with a short transient and a warning."""
    from drillstring.fem.analysis import modal_analysis
    from drillstring.transient import run_transient
    out = tmp_path_factory.mktemp("report")
    case = load_case(CASE)
    with capture_warnings() as caught:
        # the open hole takes operation.friction, the casing keeps its own: replace() says so
        case = case.replace(**{"operation.friction": 0.25})
    # two speeds keep the test quick (a dense eigenproblem each); orders 1 and 4 (a four-bladed bit)
    modal = modal_analysis(case, n_modes=6, rpm=[0.0, 120.0], orders=(1.0, 4.0))
    results = run_transient(case.replace(**{"simulation.duration": "0.15 s"}), out / "transient.nc")
    path = html_report(case, out / "report.html", modal=modal, transient=results, warnings=caught)
    return path, path.read_text(encoding="utf-8"), case


def test_page_is_self_contained(report):
    path, text, _ = report
    # plotly.js inlined, nothing fetched from a network
    ok = ["Plotly" in text, len(text) > 3e6, not re.search(r"<script[^>]+src=", text),
          not re.search(r"<link[^>]+href=\"?https?:", text)]
    assert all(ok), ok
    assert text.count("class='figure'") == EXPECTED_FIGURES


def _json_text(s: str) -> str:
    """A JSON string's content with its escapes decoded (as it was when a match cut it short)."""
    try:
        return json.loads(f'"{s}"')
    except ValueError:
        return s


def test_field_units_and_summary(report):
    _, text, case = report
    # field units throughout: the case says display_units = "field"
    # (membership tested outside assert: pytest would diff a 7 MB page on failure)
    main = text.split("<main>")[1]
    visible = re.sub(r"<script.*?</script>", "", main, flags=re.S)          # tables and text
    # figure titles as plotly's JSON wrote them: with orjson installed non-ASCII stays as is, with
    # the standard library's encoder it is \uXXXX-escaped ("ft\u00b7lbf"): decode either way
    titles = " ".join(_json_text(t) for t in re.findall(r'"(?:title|text)":\{?"?(?:text":")?([^"]*)"', main))
    missing = [unit for unit in ("(ft)", "(klbf)", "(ft·lbf)", "ppg", "°/100 ft", "(in)") if unit not in visible]
    assert not missing
    missing = [unit for unit in ("(ft)", "(klbf)", "(ft·lbf)", "(lbf/ft)", "(in)") if unit not in titles]
    assert not missing
    # TD 900 m = 2952.8 ft; mud 1.2 sg = 10.01 ppg (1 ppg = 119.826 kg/m3); no SI unit shown
    found = ["2952.8 ft" in visible, "10.01 ppg" in visible, "kN" not in visible, "(kN" not in titles,
             "(m)" not in titles, "(mm)" not in titles, " m)" not in titles]
    assert all(found), found


def test_every_warning_listed(report):
    _, text, _ = report
    warnings = text.split("id='warnings'")[1].split("</section>")[0]
    # the friction precedence warning logged by Case.replace before the report was made; the
    # page says when there is none, and here there is one
    assert "keep theirs" in warnings and "No warnings" not in warnings, warnings


def test_renders_in_headless_chromium(report, tmp_path):
    if find_browser() is None:
        if os.environ.get("CI"):
            pytest.fail("chromium missing in CI (.ci/run installs it)")
        pytest.skip("no chromium on PATH")
    path, _, _ = report
    shot = tmp_path / "report.png"
    run = open_page(path, PROBE, shot, ready_js=READY)
    keep = os.environ.get("DRILLSTRING_SCREENSHOTS")
    if keep:
        Path(keep).mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, Path(keep) / "report.png")
    assert run.errors == [], run.errors
    # plotly's own complaints come as console warnings (e.g. a colour it cannot read)
    assert not [m for m in run.console if "WARN" in m["text"] and "plotly" not in m["text"].lower()
                and m["level"] in ("trace", "warning") and "Invalid" in m["text"]], run.console
    figs = run.probe["figures"]
    assert run.probe["meta"] == len(figs) == EXPECTED_FIGURES
    for f in figs:
        assert f["laid_out"] and f["svg"] >= 1, f
        assert f["traces"] >= 1 and f["height"] > 200, f
        assert not f["no_webgl"], f
    three_d = [f for f in figs if f["id"] == "fig-well-1"][0]
    assert three_d["webgl"] >= 1, three_d                     # the 3-D path drew on a WebGL canvas
    assert all(f["drawn"] > 0 for f in figs if f["id"] != "fig-well-1"), figs
    # the screenshot is the whole page and not blank
    from PIL import Image
    im = np.asarray(Image.open(shot).convert("L"), float)
    assert im.shape[0] > 3000 and im.shape[1] >= 700     # the whole page, at 0.6 scale
    assert im.std() > 10


def test_report_cli_refuses_bad_options(tmp_path):
    from typer.testing import CliRunner
    from drillstring.cli import app
    runner = CliRunner()
    for args, word in ((["--units", "imperial"], "--units"), (["--transient", "-1"], "--transient"),
                       (["--results", str(tmp_path / "none.nc")], "--results")):
        r = runner.invoke(app, ["report", str(CASE), "--out", str(tmp_path), "--html", *args])
        assert r.exit_code != 0
        assert isinstance(r.exception, CaseError) and word in str(r.exception), (args, r.exception)
