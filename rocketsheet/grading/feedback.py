"""Feedback a student can read: one HTML page and one text page per submission.

They render from the ``validate --json`` dict (``rocketsheet.grading.report.validation_json``)
plus the optional ``course`` extras of :mod:`.submission`; missing keys are treated as absent.
The page's shell is grading/page.py, its charts grading/charts.py, the class summary
grading/summary.py.
"""

from __future__ import annotations

from .charts import svg_line_chart
from .page import MARKER, esc, is_num, page, plain, show, strip_expected
from .rubric import PART_TITLES

#: Plausible ranges of a chart's values when there is no reference to scale by: altitude (m),
#: speed (m/s) and time (s) of a model rocket, with a wide margin.
PLAUSIBLE = {"height_m": (-1e4, 1e5), "speed_mps": (-1e4, 1e4), "time_s": (-1.0, 1e4)}
#: ... and with a reference flight: this many times its largest value either side.
REFERENCE_MARGIN = 10.0


def _plausible(key: str, ref: dict) -> tuple[float, float]:
    values = [abs(v) for v in ref.get(key) or () if is_num(v)]
    if not values:
        return PLAUSIBLE[key]
    bound = REFERENCE_MARGIN * max(max(values), 1.0)
    return (-bound, bound) if key != "time_s" else (-1.0, bound)


def flight_charts(d: dict, no_expected: bool = False) -> str:
    """Altitude and speed of the sheet against the reference (left out with
    ``no_expected``), as two inline SVG charts; values far off any plausible scale are drawn
    at its edge and said to be. A chart that cannot be drawn is left out, never the page."""
    s = (d.get("course") or {}).get("series") or {}
    found, ref = s.get("found") or {}, s.get("reference") or {}
    if no_expected:
        ref = {}
    out = []
    for key, title, unit in (("height_m", "Altitude against time", "Altitude (m)"),
                             ("speed_mps", "Speed against time", "Speed (m/s)")):
        series = []
        if ref.get("time_s"):
            series.append({"name": "reference", "xs": ref["time_s"], "ys": ref.get(key, []),
                           "color": "#1f5fa8", "dash": True})
        if found.get("time_s"):
            series.append({"name": "your sheet", "xs": found["time_s"],
                           "ys": found.get(key, []), "color": "#c2410c"})
        try:
            chart = svg_line_chart(title, "Time (s)", unit, series,
                                   y_range=_plausible(key, ref),
                                   x_range=_plausible("time_s", ref))
        except (ArithmeticError, ValueError, TypeError):
            chart = ""
        if chart:
            out.append(chart)
    return "\n".join(out)


def _where(c: dict) -> str:
    sheet, cell = c.get("sheet"), c.get("cell")
    return f"{sheet}!{cell}" if sheet and cell else (sheet or cell or "-")


def verdict_of(d: dict) -> str:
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
        if c.get("dependents"):          # a diagnosis may end without its full stop
            diag = f"{diag.rstrip()}{'' if diag.rstrip().endswith(('.', '!', '?')) else '.'} " \
                f"{c['dependents']}" if diag else c["dependents"]
        out.append({"name": c.get("name", ""), "cell": _where(c), "found": show(c.get("found")),
                    # an input's check has no expected value: not "empty", which a cell is
                    "expected": None if no_expected else "—" if c.get("expected") is None
                    else show(c.get("expected")),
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
    verdict = verdict_of(d)
    score = d.get("score")
    body = [f"<h1>Feedback: {esc(name)}</h1>"]
    meta = [x for x in (_team_line(d), f"programmer: {d['programmer']}" if d.get("programmer")
                        else "", f"engine: {d['engine']}" if d.get("engine") else "") if x]
    if meta:
        body.append(f'<p class="meta">{" · ".join(esc(x) for x in meta)}</p>')
    body.append(f'<p><span class="verdict {verdict}">{verdict.upper()}</span> '
                f'score <strong>{esc(show(score) if score is not None else "-")}</strong> '
                "of 100</p>")
    held = (d.get("course") or {}).get("held")
    held = strip_expected(held) if held and no_expected else held
    if held:
        body.append(f'<p class="held"><strong>Held for review:</strong> your recorded score '
                    f"waits for your instructor. {esc(held)}</p>")
    ap = _apogees(d)
    if ap["found"] is not None or ap["expected"] is not None:
        line = ("Your apogee: " + (f"<strong>{esc(show(ap['found']))} m</strong>"
                                   if is_num(ap["found"]) else "<strong>not found</strong>"))
        if not no_expected and ap["expected"] is not None:
            line += f"; the reference {ap['basis']}: {esc(show(ap['expected']))} m"
        body.append(f"<p>{line}</p>")
    for e in d.get("errors") or []:
        body.append(f"<p><strong>Could not be checked:</strong> {esc(e)}</p>")
    rows = mistakes(d, no_expected)
    if rows:
        body.append(f'<h2>Mistakes ({len(rows)})</h2><table class="cards"><thead><tr>'
                    "<th>Check</th><th>Cell</th><th>Found</th>"
                    + ("" if no_expected else "<th>Expected</th>")
                    + "<th>Diagnosis</th></tr></thead><tbody>")
        for m in rows:
            body.append(f'<tr><td data-label="Check">{esc(m["name"])}</td>'
                        f'<td data-label="Cell"><code>{esc(m["cell"])}</code></td>'
                        f'<td class="num" data-label="Found">{esc(m["found"])}</td>'
                        + ("" if no_expected else f'<td class="num" data-label="Expected">'
                                                  f'{esc(m["expected"])}</td>')
                        + f'<td data-label="Diagnosis">{esc(m["diagnosis"])}</td></tr>')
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
    charts = flight_charts(d, no_expected)
    if charts:
        body.append("<h2>Your flight</h2>" if no_expected else
                    "<h2>Your flight against the reference</h2>")
        body.append(charts)
    notes = list(d.get("notes") or []) + list(d.get("warnings") or [])
    if no_expected:
        notes = [strip_expected(n) for n in notes]
    if notes:
        body.append("<h2>Notes</h2><ul>" + "".join(f"<li>{esc(n)}</li>" for n in notes)
                    + "</ul>")
    return page(f"Feedback: {name}", body)


def feedback_text(d: dict, no_expected: bool = False) -> str:
    """The same content as plain text."""
    from pathlib import PurePath
    name = plain(PurePath(str(d.get("file", "submission"))).name)
    verdict = verdict_of(d)
    lines = [f"{MARKER}: {name}", ""]
    if _team_line(d):
        lines.append(plain(_team_line(d)))
    if d.get("programmer"):
        lines.append(f"programmer: {plain(d['programmer'])}")
    score = d.get("score")
    lines.append(f"verdict: {verdict.upper()}, score {show(score) if score is not None else '-'} "
                 "of 100")
    held = (d.get("course") or {}).get("held")
    if held:
        lines.append("held for review: your recorded score waits for your instructor. "
                     + plain(strip_expected(held) if no_expected else held))
    ap = _apogees(d)
    if ap["found"] is not None or ap["expected"] is not None:
        lines.append(f"your apogee: {show(ap['found']) + ' m' if is_num(ap['found']) else 'not found'}"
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
        lines.append(f"note: {plain(strip_expected(n) if no_expected else n)}")
    return "\n".join(lines) + "\n"


def error_report(file: str, error: str) -> dict:
    """The report dict of a file that could not be checked."""
    return {"file": file, "passed": False, "score": 0, "checks": [], "errors": [error]}
