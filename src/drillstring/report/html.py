"""Assemble one self-contained HTML page: plotly.js inlined once, every figure a div, tables, warnings.

No network is needed to open the page (no CDN): the plotly library is embedded in the file.
"""
from __future__ import annotations

import html
import json
from dataclasses import dataclass, field
from pathlib import Path

import plotly.io as pio
from plotly.offline import get_plotlyjs

__all__ = ["Section", "render_page"]

CSS = """
body { font-family: -apple-system, 'Segoe UI', Helvetica, Arial, sans-serif; margin: 0; color: #222; }
header { background: #1d3557; color: white; padding: 14px 28px; }
header h1 { margin: 0 0 4px 0; font-size: 1.5em; }
header p { margin: 0; opacity: .85; }
nav { position: sticky; top: 0; background: #f1f3f5; padding: 6px 28px; border-bottom: 1px solid #ccc; z-index: 10; }
nav a { margin-right: 16px; color: #1d3557; text-decoration: none; font-weight: 600; }
main { padding: 0 28px 40px 28px; max-width: 1500px; }
section { margin-top: 26px; }
h2 { border-bottom: 2px solid #1d3557; padding-bottom: 4px; }
table { border-collapse: collapse; margin: 8px 0 14px 0; font-size: .9em; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
th { background: #e9ecef; }
td:first-child, th:first-child { text-align: left; }
.warnings li { color: #8a4b00; margin: 2px 0; }
.nowarn { color: #2b7a0b; }
.figure { margin: 10px 0 18px 0; border: 1px solid #ddd; }
pre.desc { white-space: pre-wrap; background: #f8f9fa; padding: 8px; font-size: .85em; }
.note { font-size: .9em; color: #555; }
"""


@dataclass
class Section:
    """One part of the report: a title, paragraphs, tables (title, rows), figures and notes."""

    key: str
    title: str
    blocks: list = field(default_factory=list)   # ("p", text) | ("table", title, rows) | ("figure", fig) | ("pre", text) | ("warnings", list)

    def p(self, text: str) -> "Section":
        self.blocks.append(("p", text))
        return self

    def table(self, title: str, rows: list[dict]) -> "Section":
        self.blocks.append(("table", title, rows))
        return self

    def figure(self, fig) -> "Section":
        self.blocks.append(("figure", fig))
        return self

    def pre(self, text: str) -> "Section":
        self.blocks.append(("pre", text))
        return self

    def warnings(self, items: list[str]) -> "Section":
        self.blocks.append(("warnings", items))
        return self


def _table(title: str, rows: list[dict]) -> str:
    if not rows:
        return ""
    head = "".join(f"<th>{html.escape(str(k))}</th>" for k in rows[0])
    body = "".join("<tr>" + "".join(f"<td>{html.escape(_fmt(v))}</td>" for v in r.values()) + "</tr>" for r in rows)
    cap = f"<caption style='text-align:left;font-weight:600'>{html.escape(title)}</caption>" if title else ""
    return f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _fmt(v) -> str:
    if isinstance(v, float):
        if v != v:   # NaN
            return "–"
        return f"{v:g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.3e}"
    return str(v)


def render_page(title: str, subtitle: str, sections: list[Section], path: Path) -> Path:
    """Write the page to ``path``; returns it. Figures get ids ``fig-<section>-<n>``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    parts, nav = [], []
    n_fig = 0
    for s in sections:
        nav.append(f"<a href='#{s.key}'>{html.escape(s.title)}</a>")
        out = [f"<section id='{s.key}'><h2>{html.escape(s.title)}</h2>"]
        k = 0
        for b in s.blocks:
            if b[0] == "p":
                out.append(f"<p>{html.escape(b[1])}</p>")
            elif b[0] == "pre":
                out.append(f"<pre class='desc'>{html.escape(b[1])}</pre>")
            elif b[0] == "table":
                out.append(_table(b[1], b[2]))
            elif b[0] == "warnings":
                if b[1]:
                    out.append("<ul class='warnings'>" + "".join(f"<li>{html.escape(w)}</li>" for w in b[1]) + "</ul>")
                else:
                    out.append("<p class='nowarn'>No warnings.</p>")
            elif b[0] == "figure":
                k += 1
                n_fig += 1
                div = pio.to_html(b[1], full_html=False, include_plotlyjs=False, div_id=f"fig-{s.key}-{k}",
                                  config={"displaylogo": False, "responsive": True})
                out.append(f"<div class='figure'>{div}</div>")
        out.append("</section>")
        parts.append("".join(out))
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>{html.escape(title)}</title>
<meta name="drillstring-figures" content="{n_fig}">
<style>{CSS}</style>
<script type="text/javascript">{get_plotlyjs()}</script>
</head><body>
<header><h1>{html.escape(title)}</h1><p>{html.escape(subtitle)}</p></header>
<nav>{''.join(nav)}</nav>
<main>{''.join(parts)}</main>
<script type="application/json" id="drillstring-report-meta">{json.dumps({"figures": n_fig})}</script>
</body></html>
"""
    path.write_text(page, encoding="utf-8")
    return path
