"""What every page shares: the HTML shell (inline CSS, no scripts, no network), the marker
that says a page is ours, and student values made safe for HTML and for text.

Pages are self-contained: inline CSS, inline SVG charts (grading/charts.py), no scripts, no
network (a Content-Security-Policy forbids fetching anything). Every string a student controls
is escaped before it reaches a page, and kept to one line on a text page.
"""

from __future__ import annotations

import math
import re

from ..xlsx import safetext

#: Marks our pages; an existing file without it is never overwritten.
MARKER = "rocketsheet feedback"
#: The expected-value clauses of a check message, removed with --no-expected.
_EXPECTED = re.compile(
    r"[;,]?\s*\b(?:expected|the reference scheme gives|team [\w.-]+'s value is)\b\s*"
    r"(?:[-+]?\d[\d.eE+-]*(?:\s*(?:m/s\^2|m/sec\^2|m/s|m/sec|kg/m\^3|[A-Za-z]+(?:-[A-Za-z]+)?))?"
    r"|empty|a number|formula)?", re.I)


def esc(value) -> str:
    """HTML-escape a student-controlled value (rocketsheet.safetext.html)."""
    return safetext.html(value)


def plain(value) -> str:
    """A student-controlled value for a text output (a text page, the summary, the terminal):
    one line, control and bidi characters removed (rocketsheet.safetext.terminal)."""
    return safetext.terminal(value, 2000)


def is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def show(v) -> str:
    if is_num(v):
        a = abs(v)
        return f"{v:.6g}" if (a >= 1e-3 or a == 0) else f"{v:.4g}"
    return "empty" if v is None else str(v)


def strip_expected(message: str) -> str:
    return re.sub(r"\s+\.", ".", _EXPECTED.sub("", message or "")).strip()


#: Colours meet WCAG AA contrast (4.5:1 for text, against white or as a badge's background
#: under white text); on a phone (390 px wide) nothing scrolls sideways: long names and
#: table cells wrap, charts shrink to the width.
_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,Helvetica,Arial,sans-serif;
 margin:1.5em auto;max-width:60em;color:#222;line-height:1.45;padding:0 .8em;
 overflow-wrap:break-word}
h1{font-size:1.45em;margin-bottom:.2em} h2{font-size:1.15em;margin-top:1.6em}
.verdict{display:inline-block;padding:.2em .7em;border-radius:.3em;font-weight:bold;color:#fff}
.pass{background:#1e6f31}.fail{background:#b42323}.error{background:#7b2a8f}
table{border-collapse:collapse;width:100%;margin:.5em 0}
th,td{border:1px solid #bbb;padding:.3em .45em;text-align:left;vertical-align:top}
th{background:#eef2f8} td.num{text-align:right;font-variant-numeric:tabular-nums}
.meta{color:#505050} .held{border-left:.3em solid #b42323;padding-left:.6em}
.chart{display:block;margin:1em 0;width:100%;max-width:34em;height:auto}
code{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:.95em}
@media (max-width:30em){body{margin:.8em auto;font-size:15px;overflow-wrap:anywhere}
 th,td{padding:.25em .3em;overflow-wrap:anywhere}
 table.cards,table.cards tbody,table.cards tr,table.cards td{display:block;width:auto}
 table.cards thead{display:none} table.cards tr{border:1px solid #bbb;margin:.6em 0}
 table.cards td{border:0;text-align:left} table.cards td::before{content:attr(data-label)": ";
 font-weight:bold}}
@media print{body{margin:0}}
"""


def page(title: str, body: list[str]) -> str:
    return "\n".join([
        "<!DOCTYPE html>", f"<!-- {MARKER} -->", '<html lang="en"><head><meta charset="utf-8">',
        '<meta http-equiv="Content-Security-Policy" content="default-src \'none\'; '
        'style-src \'unsafe-inline\'; img-src data:">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{esc(title)}</title><style>{_CSS}</style></head><body><main>",
        *body, "</main></body></html>", ""])
