"""Feedback a student can read: one HTML page and one text page per submission, and a class
summary page for the instructor.

Pages are self-contained: inline CSS, inline SVG charts drawn by the small writer here (no
plotting dependency), no scripts, no network (a Content-Security-Policy forbids fetching
anything). They render from the ``validate --json`` dict (``rocketsheet.grading.report.
validation_json``) plus the optional ``course`` extras of :mod:`.submission`; missing keys are
treated as absent. Every string a student controls is escaped before it reaches the page.
"""

from __future__ import annotations

import math
import re
from collections import Counter

from ..xlsx import safetext
from .rubric import PART_TITLES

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
    """A value for the text page: control and bidi characters removed, our newlines kept
    (rocketsheet.safetext.terminal_block)."""
    return safetext.terminal_block(value)


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def show(v) -> str:
    if _num(v):
        a = abs(v)
        return f"{v:.6g}" if (a >= 1e-3 or a == 0) else f"{v:.4g}"
    return "empty" if v is None else str(v)


def strip_expected(message: str) -> str:
    return re.sub(r"\s+\.", ".", _EXPECTED.sub("", message or "")).strip()


# ------------------------------------------------------------------------------------------
# SVG charts


def nice_ticks(lo: float, hi: float, n: int = 5) -> list[float]:
    """About ``n`` round tick values covering [lo, hi]."""
    if not (_num(lo) and _num(hi)) or hi <= lo:
        hi = lo + 1 if _num(lo) else 1.0
        lo = lo if _num(lo) else 0.0
    raw = (hi - lo) / max(n, 1)
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    first = math.floor(lo / step) * step
    ticks, t = [], first
    while t <= hi + step * 1e-9:
        ticks.append(round(t, 10))
        t += step
    if ticks[-1] < hi:
        ticks.append(round(t, 10))
    return ticks


def svg_line_chart(title: str, x_label: str, y_label: str, series: list[dict],
                   width: int = 600, height: int = 300) -> str:
    """An inline SVG line chart. ``series``: dicts with name, xs, ys, color, dash (bool).

    A None in ys breaks the line. Returns "" when no series has two points.
    """
    pts_all = [(x, y) for s in series for x, y in zip(s["xs"], s["ys"]) if _num(x) and _num(y)]
    if len(pts_all) < 2:
        return ""
    xs = [p[0] for p in pts_all]
    ys = [p[1] for p in pts_all]
    xt = nice_ticks(min(xs), max(xs))
    yt = nice_ticks(min(0.0, min(ys)), max(ys))
    left, right, top, bottom = 64, 16, 52, 48
    pw, ph = width - left - right, height - top - bottom

    def X(x):
        return left + (x - xt[0]) / (xt[-1] - xt[0]) * pw

    def Y(y):
        return top + ph - (y - yt[0]) / (yt[-1] - yt[0]) * ph
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" class="chart" width="{width}" '
           f'height="{height}" viewBox="0 0 {width} {height}" role="img" '
           f'aria-label="{esc(title)}">',
           f'<title>{esc(title)}</title>',
           f'<text x="{width / 2:.0f}" y="20" text-anchor="middle" font-weight="bold" '
           f'font-size="14">{esc(title)}</text>']
    for t in yt:
        out.append(f'<line x1="{left}" x2="{left + pw}" y1="{Y(t):.1f}" y2="{Y(t):.1f}" '
                   'stroke="#ddd"/>')
        out.append(f'<text x="{left - 6}" y="{Y(t) + 4:.1f}" text-anchor="end" '
                   f'font-size="11">{t:g}</text>')
    for t in xt:
        out.append(f'<line x1="{X(t):.1f}" x2="{X(t):.1f}" y1="{top}" y2="{top + ph}" '
                   'stroke="#eee"/>')
        out.append(f'<text x="{X(t):.1f}" y="{top + ph + 16}" text-anchor="middle" '
                   f'font-size="11">{t:g}</text>')
    out.append(f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" '
               'stroke="#444"/>')
    out.append(f'<text x="{left + pw / 2:.0f}" y="{height - 8}" text-anchor="middle" '
               f'font-size="12">{esc(x_label)}</text>')
    out.append(f'<text transform="translate(16,{top + ph / 2:.0f}) rotate(-90)" '
               f'text-anchor="middle" font-size="12">{esc(y_label)}</text>')
    for k, s in enumerate(series):
        runs, cur = [], []
        for x, y in zip(s["xs"], s["ys"]):
            if _num(x) and _num(y):
                cur.append(f"{X(x):.1f},{Y(max(min(y, yt[-1]), yt[0])):.1f}")
            elif cur:
                runs.append(cur)
                cur = []
        if cur:
            runs.append(cur)
        dash = ' stroke-dasharray="6 4"' if s.get("dash") else ""
        for run in runs:
            out.append(f'<polyline fill="none" stroke="{s["color"]}" stroke-width="2"{dash} '
                       f'points="{" ".join(run)}"/>')
        lx = left + 8 + 140 * k       # the legend, in a row between the title and the plot
        out.append(f'<line x1="{lx}" x2="{lx + 24}" y1="{top - 12}" y2="{top - 12}" '
                   f'stroke="{s["color"]}" stroke-width="2"{dash}/>')
        out.append(f'<text x="{lx + 30}" y="{top - 8}" font-size="12">'
                   f'{esc(s["name"])}</text>')
    out.append("</svg>")
    return "\n".join(out)


def svg_bar_chart(title: str, labels: list[str], values: list[int], x_label: str,
                  y_label: str, width: int = 600, height: int = 260) -> str:
    left, right, top, bottom = 48, 16, 36, 56
    pw, ph = width - left - right, height - top - bottom
    yt = nice_ticks(0, max(max(values, default=0), 1))
    yt = [t for t in yt if float(t).is_integer()] or [0, 1]
    bw = pw / max(len(values), 1)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" class="chart" width="{width}" '
           f'height="{height}" viewBox="0 0 {width} {height}" role="img" '
           f'aria-label="{esc(title)}"><title>{esc(title)}</title>',
           f'<text x="{width / 2:.0f}" y="20" text-anchor="middle" font-weight="bold" '
           f'font-size="14">{esc(title)}</text>']
    top_v = yt[-1]
    for t in yt:
        y = top + ph - t / top_v * ph
        out.append(f'<line x1="{left}" x2="{left + pw}" y1="{y:.1f}" y2="{y:.1f}" '
                   f'stroke="#ddd"/><text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end" '
                   f'font-size="11">{t:g}</text>')
    for i, (lab, v) in enumerate(zip(labels, values)):
        h = v / top_v * ph
        x = left + i * bw
        out.append(f'<rect x="{x + 3:.1f}" y="{top + ph - h:.1f}" width="{bw - 6:.1f}" '
                   f'height="{h:.1f}" fill="#4a7ebb"><title>{esc(lab)}: {v}</title></rect>')
        out.append(f'<text x="{x + bw / 2:.1f}" y="{top + ph + 14}" text-anchor="middle" '
                   f'font-size="10">{esc(lab)}</text>')
    out.append(f'<text x="{left + pw / 2:.0f}" y="{height - 10}" text-anchor="middle" '
               f'font-size="12">{esc(x_label)}</text>')
    out.append(f'<text transform="translate(14,{top + ph / 2:.0f}) rotate(-90)" '
               f'text-anchor="middle" font-size="12">{esc(y_label)}</text></svg>')
    return "\n".join(out)


def flight_charts(d: dict) -> str:
    """Altitude and speed of the sheet against the reference, as two inline SVG charts."""
    s = (d.get("course") or {}).get("series") or {}
    found, ref = s.get("found") or {}, s.get("reference") or {}
    out = []
    for key, title, unit in (("height_m", "Altitude against time", "Altitude (m)"),
                             ("speed_mps", "Speed against time", "Speed (m/s)")):
        series = []
        if ref.get("time_s"):
            series.append({"name": "reference", "xs": ref["time_s"], "ys": ref.get(key, []),
                           "color": "#1f5fa8", "dash": True})
        if found.get("time_s"):
            series.append({"name": "your sheet", "xs": found["time_s"],
                           "ys": found.get(key, []), "color": "#d9480f"})
        chart = svg_line_chart(title, "Time (s)", unit, series)
        if chart:
            out.append(chart)
    return "\n".join(out)


# ------------------------------------------------------------------------------------------
# One submission

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,Helvetica,Arial,sans-serif;
 margin:2em auto;max-width:60em;color:#222;line-height:1.4;padding:0 1em}
h1{font-size:1.5em;margin-bottom:.2em} h2{font-size:1.15em;margin-top:1.6em}
.verdict{display:inline-block;padding:.2em .7em;border-radius:.3em;font-weight:bold;color:#fff}
.pass{background:#2b8a3e}.fail{background:#c92a2a}.error{background:#862e9c}
table{border-collapse:collapse;width:100%;margin:.5em 0}
th,td{border:1px solid #ccc;padding:.3em .5em;text-align:left;vertical-align:top}
th{background:#eef2f8} td.num{text-align:right;font-variant-numeric:tabular-nums}
.meta{color:#555} .chart{display:block;margin:1em 0;max-width:100%;height:auto}
code{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:.95em}
@media print{body{margin:0}}
"""


def _page(title: str, body: list[str]) -> str:
    return "\n".join([
        "<!DOCTYPE html>", f"<!-- {MARKER} -->", '<html lang="en"><head><meta charset="utf-8">',
        '<meta http-equiv="Content-Security-Policy" content="default-src \'none\'; '
        'style-src \'unsafe-inline\'; img-src data:">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{esc(title)}</title><style>{_CSS}</style></head><body>",
        *body, "</body></html>", ""])


def _where(c: dict) -> str:
    sheet, cell = c.get("sheet"), c.get("cell")
    return f"{sheet}!{cell}" if sheet and cell else (sheet or cell or "-")


def _verdict(d: dict) -> str:
    if d.get("errors") and not d.get("checks"):
        return "error"
    return "pass" if d.get("passed") else "fail"


def mistakes(d: dict, no_expected: bool = False) -> list[dict]:
    """The mistakes as rows (name, cell, found, expected, diagnosis): one per root cause, as
    the validator reports them, its diagnosis followed by the checks that fail only because
    of it (a check marked downstream is not a mistake of its own)."""
    out = []
    for c in d.get("checks") or []:
        if c.get("passed") or c.get("downstream"):
            continue
        diag = c.get("diagnosis") or c.get("message") or ""
        if no_expected:
            diag = strip_expected(diag)
        if c.get("dependents"):
            diag = f"{diag} {c['dependents']}" if diag else c["dependents"]
        out.append({"name": c.get("name", ""), "cell": _where(c), "found": show(c.get("found")),
                    "expected": None if no_expected else show(c.get("expected")),
                    "diagnosis": diag})
    return out


def _parts(d: dict) -> list[tuple[str, int, int]]:
    """(part, passed, total) by rubric part ('part' key, else the check name's prefix)."""
    tally: dict = {}
    for c in d.get("checks") or []:
        part = c.get("part") or (c.get("name", "").split(":")[0] if ":" in c.get("name", "")
                                 else "Structure")
        p, t = tally.get(part, (0, 0))
        tally[part] = (p + bool(c.get("passed")), t + 1)
    return [(PART_TITLES.get(k, k), p, t) for k, (p, t) in tally.items()]


def _apogees(d: dict) -> dict:
    """The sheet's apogee and the reference: for the team's inputs when a roster gave them,
    else for the inputs in the file."""
    ap = d.get("apogee_m") or {}
    r = (d.get("course") or {}).get("roster") or {}
    if r.get("reference_apogee_m") is not None:
        return {"found": ap.get("found"), "expected": r["reference_apogee_m"],
                "basis": f"for team {r.get('team')}'s inputs"}
    return {"found": ap.get("found"), "expected": ap.get("expected"),
            "basis": "for the inputs in your sheet"}


def _team_line(d: dict) -> str:
    r = (d.get("course") or {}).get("roster") or {}
    if not r.get("team"):
        return ""
    return f"team {r['team']}" + (f" ({r['name']})" if r.get("name") else "")


def feedback_html(d: dict, no_expected: bool = False) -> str:
    """The feedback page of one submission."""
    from pathlib import PurePath
    name = PurePath(str(d.get("file", "submission"))).name
    verdict = _verdict(d)
    score = d.get("score")
    body = [f"<h1>Feedback: {esc(name)}</h1>"]
    meta = [x for x in (_team_line(d), f"programmer: {d['programmer']}" if d.get("programmer")
                        else "", f"engine: {d['engine']}" if d.get("engine") else "") if x]
    if meta:
        body.append(f'<p class="meta">{" · ".join(esc(x) for x in meta)}</p>')
    body.append(f'<p><span class="verdict {verdict}">{verdict.upper()}</span> '
                f'score <strong>{esc(show(score) if score is not None else "-")}</strong> '
                "of 100</p>")
    ap = _apogees(d)
    if ap["found"] is not None or ap["expected"] is not None:
        line = ("Your apogee: " + (f"<strong>{esc(show(ap['found']))} m</strong>"
                                   if _num(ap["found"]) else "<strong>not found</strong>"))
        if not no_expected and ap["expected"] is not None:
            line += f"; the reference {ap['basis']}: {esc(show(ap['expected']))} m"
        body.append(f"<p>{line}</p>")
    for e in d.get("errors") or []:
        body.append(f"<p><strong>Could not be checked:</strong> {esc(e)}</p>")
    rows = mistakes(d, no_expected)
    if rows:
        body.append(f"<h2>Mistakes ({len(rows)})</h2><table><thead><tr><th>Check</th>"
                    "<th>Cell</th><th>Found</th>" + ("" if no_expected else "<th>Expected</th>")
                    + "<th>Diagnosis</th></tr></thead><tbody>")
        for m in rows:
            body.append(f"<tr><td>{esc(m['name'])}</td><td><code>{esc(m['cell'])}</code></td>"
                        f'<td class="num">{esc(m["found"])}</td>'
                        + ("" if no_expected else f'<td class="num">{esc(m["expected"])}</td>')
                        + f"<td>{esc(m['diagnosis'])}</td></tr>")
        body.append("</tbody></table>")
    elif d.get("checks"):
        body.append("<h2>Mistakes</h2><p>None: every check passed.</p>")
    parts = _parts(d)
    if parts:
        body.append("<h2>Checks by part</h2><table><thead><tr><th>Part</th><th>Passed</th>"
                    "<th>Checks</th></tr></thead><tbody>")
        for k, p, t in parts:
            body.append(f'<tr><td>{esc(k)}</td><td class="num">{p}</td>'
                        f'<td class="num">{t}</td></tr>')
        body.append("</tbody></table>")
    charts = flight_charts(d)
    if charts:
        body.append("<h2>Your flight against the reference</h2>")
        body.append(charts)
    notes = list(d.get("notes") or []) + list(d.get("warnings") or [])
    if notes:
        body.append("<h2>Notes</h2><ul>" + "".join(f"<li>{esc(n)}</li>" for n in notes)
                    + "</ul>")
    return _page(f"Feedback: {name}", body)


def feedback_text(d: dict, no_expected: bool = False) -> str:
    """The same content as plain text."""
    from pathlib import PurePath
    name = plain(PurePath(str(d.get("file", "submission"))).name)
    verdict = _verdict(d)
    lines = [f"{MARKER}: {name}", ""]
    if _team_line(d):
        lines.append(plain(_team_line(d)))
    if d.get("programmer"):
        lines.append(f"programmer: {plain(d['programmer'])}")
    score = d.get("score")
    lines.append(f"verdict: {verdict.upper()}, score {show(score) if score is not None else '-'} "
                 "of 100")
    ap = _apogees(d)
    if ap["found"] is not None or ap["expected"] is not None:
        lines.append(f"your apogee: {show(ap['found']) + ' m' if _num(ap['found']) else 'not found'}"
                     + ("" if no_expected or ap["expected"] is None
                        else f"; the reference {ap['basis']}: {show(ap['expected'])} m"))
    for e in d.get("errors") or []:
        lines.append(f"could not be checked: {plain(e)}")
    rows = mistakes(d, no_expected)
    if rows:
        lines += ["", f"Mistakes ({len(rows)}):"]
        for m in rows:
            lines.append(f"  x {plain(m['name'])} [{plain(m['cell'])}]")
            lines.append(f"      found {plain(m['found'])}"
                         + ("" if no_expected else f", expected {plain(m['expected'])}"))
            if m["diagnosis"]:
                lines.append(f"      {plain(m['diagnosis'])}")
    elif d.get("checks"):
        lines += ["", "Mistakes: none, every check passed."]
    parts = _parts(d)
    if parts:
        lines += ["", "Checks by part: " + ", ".join(f"{plain(k)} {p}/{t}" for k, p, t in parts)]
    s = (d.get("course") or {}).get("series") or {}
    if (s.get("reference") or {}).get("apogee_m") is not None and not no_expected:
        lines.append(f"reference flight: apogee {show(s['reference']['apogee_m'])} m "
                     "(the chart is in the HTML page)")
    for n in list(d.get("notes") or []) + list(d.get("warnings") or []):
        lines.append(f"note: {plain(n)}")
    return "\n".join(lines) + "\n"


def error_report(file: str, error: str) -> dict:
    """The report dict of a file that could not be checked."""
    return {"file": file, "passed": False, "score": 0, "checks": [], "errors": [error]}


# ------------------------------------------------------------------------------------------
# The class summary

SCORE_BINS = [(0, 10), (10, 20), (20, 30), (30, 40), (40, 50), (50, 60), (60, 70), (70, 80),
              (80, 90), (90, 100.01)]


def score_histogram(scores: list[float]) -> list[int]:
    return [sum(lo <= s < hi for s in scores) for lo, hi in SCORE_BINS]


def check_pass_rates(reports: list[dict]) -> list[tuple[str, int, int, int]]:
    """(check name, files that passed it, files that failed it, files it did not reach),
    most often failed first.

    A file that could not be checked at all failed every check. A file that was checked but
    does not have a check was stopped earlier by another one (no table found: no column
    checks), which it failed: "not reached". A check occurring several times in one file
    passes there only if every occurrence passed.
    """
    names: dict[str, None] = {}
    per_file = []
    for d in reports:
        ok: dict[str, bool] = {}
        for c in d.get("checks") or []:
            n = c.get("name", "")
            names.setdefault(n)
            ok[n] = ok.get(n, True) and bool(c.get("passed"))
        per_file.append(ok if d.get("checks") else None)
    rates = []
    for n in names:
        passed = sum(1 for ok in per_file if ok is not None and ok.get(n) is True)
        failed = sum(1 for ok in per_file if ok is None or ok.get(n) is False)
        rates.append((n, passed, failed, len(reports) - passed - failed))
    return sorted(rates, key=lambda x: (-x[2], x[1], x[0]))


def apogee_rows(reports: list[dict]) -> list[dict]:
    """Each submission's predicted apogee, the reference, and the measured apogee if known."""
    from pathlib import PurePath
    out = []
    for d in reports:
        r = (d.get("course") or {}).get("roster") or {}
        ap = d.get("apogee_m") or {}
        out.append({"file": PurePath(str(d.get("file", ""))).name, "team": r.get("team") or "",
                    "predicted": ap.get("found"),
                    "reference": r.get("reference_apogee_m", ap.get("expected")),
                    "measured": r.get("measured_apogee_m")})
    return out


def summary_html(reports: list[dict], pairs: list | None = None,
                 superseded: list | None = None) -> str:
    """The class page: score distribution, pass rate per check, apogees, copies, late files."""
    scores = [float(d.get("score") or 0) for d in reports]
    verdicts = Counter(_verdict(d) for d in reports)
    body = ["<h1>Class summary</h1>",
            f'<p class="meta">{len(reports)} submission(s): ' + ", ".join(
                f"{verdicts[v]} {v}" for v in ("pass", "fail", "error") if verdicts[v])
            + (f"; mean score {sum(scores) / len(scores):.1f}" if scores else "") + "</p>"]
    labels = [f"{lo:g}-{min(hi, 100):.0f}" for lo, hi in SCORE_BINS]
    body.append("<h2>Score distribution</h2>")
    body.append(svg_bar_chart("Scores", labels, score_histogram(scores), "Score",
                              "Submissions"))
    rates = check_pass_rates(reports)
    if rates:
        failing = [r for r in rates if r[2]]
        body.append("<h2>Pass rate of each check</h2><p>Most often failed first: the common "
                    "mistakes. A file that could not be read fails every check; \u201cnot "
                    "reached\u201d counts files another check stopped first (no table found: "
                    "no column checks).</p>")
        if failing:
            body.append("<table><thead><tr><th>Check</th><th>Failed in</th><th>Passed in</th>"
                        "<th>Not reached</th><th>Pass rate</th></tr></thead><tbody>")
            for n, p, f, nr in failing:
                body.append(f'<tr><td>{esc(n)}</td><td class="num">{f}</td>'
                            f'<td class="num">{p}</td><td class="num">{nr}</td>'
                            f'<td class="num">{100 * p / (p + f):.0f}%</td></tr>')
            body.append("</tbody></table>")
        passing = [r[0] for r in rates if not r[2]]
        if passing:
            body.append(f"<details><summary>{len(passing)} check(s) no file failed"
                        "</summary><ul>" + "".join(f"<li>{esc(n)}</li>" for n in passing)
                        + "</ul></details>")
    rows = apogee_rows(reports)
    if rows:
        body.append("<h2>Predicted apogee against the reference and the field</h2><table>"
                    "<thead><tr><th>File</th><th>Team</th><th>Predicted (m)</th>"
                    "<th>Reference (m)</th><th>Difference (m)</th><th>Measured (m)</th>"
                    "</tr></thead><tbody>")
        for r in rows:
            diff = (r["predicted"] - r["reference"]) if _num(r["predicted"]) and \
                _num(r["reference"]) else None
            cells = [show(v) if _num(v) else "-" for v in (r["predicted"], r["reference"],
                                                            diff, r["measured"])]
            body.append(f"<tr><td>{esc(r['file'])}</td><td>{esc(r['team'])}</td>"
                        + "".join(f'<td class="num">{esc(c)}</td>' for c in cells) + "</tr>")
        body.append("</tbody></table>")
    body.append("<h2>Possible copies</h2>")
    if pairs:
        body.append("<p>Evidence for a person to judge; it changes no grade.</p><table><thead>"
                    "<tr><th>File</th><th>File</th><th>Evidence</th></tr></thead><tbody>")
        for p in pairs:
            body.append(f"<tr><td>{esc(p.a)}</td><td>{esc(p.b)}</td><td><ul>"
                        + "".join(f"<li>{esc(e)}</li>" for e in p.evidence) + "</ul></td></tr>")
        body.append("</tbody></table>")
    else:
        body.append("<p>No pair of submissions shows evidence of copying.</p>")
    if superseded:
        body.append("<h2>Earlier or duplicate submissions (not counted)</h2><ul>"
                    + "".join(f"<li>{esc(s)}</li>" for s in superseded) + "</ul>")
    return _page("Class summary", body)


def summary_text(reports: list[dict], pairs: list | None = None,
                 superseded: list | None = None) -> str:
    scores = [float(d.get("score") or 0) for d in reports]
    lines = [f"{MARKER}: class summary", f"{len(reports)} submission(s)"]
    lines.append("score distribution: " + ", ".join(
        f"{lo:g}-{min(hi, 100):.0f}: {n}" for (lo, hi), n in zip(SCORE_BINS,
                                                                  score_histogram(scores))))
    lines += ["", "each check: failed in / passed in / not reached (most often failed first):"]
    for n, p, f, nr in check_pass_rates(reports):
        lines.append(f"  {f:4d} {p:4d} {nr:4d}  {plain(n)}")
    lines += ["", "predicted apogee / reference / measured (m):"]
    for r in apogee_rows(reports):
        a, b, c = (show(v) if _num(v) else "-" for v in (r["predicted"], r["reference"],
                                                          r["measured"]))
        lines.append(f"  {plain(r['file'])} {plain(r['team'])}: {a} / {b} / {c}")
    lines += ["", "possible copies (evidence for a person to judge, no grade penalty):"]
    for p in pairs or []:
        lines.append(f"  {plain(p.a)} ~ {plain(p.b)}: {plain('; '.join(p.evidence))}")
    if not pairs:
        lines.append("  none")
    if superseded:
        lines += ["", "earlier or duplicate submissions (not counted):"]
        lines += [f"  {plain(s)}" for s in superseded]
    return "\n".join(lines) + "\n"
