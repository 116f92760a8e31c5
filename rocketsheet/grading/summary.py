"""The class summary for the instructor: score distribution, pass rate of each check, each
team's apogee against the reference and the field, possible copies, files not counted.
"""

from __future__ import annotations

from collections import Counter

from .charts import svg_bar_chart
from .feedback import verdict_of
from .page import MARKER, esc, is_num, page, plain, show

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
    verdicts = Counter(verdict_of(d) for d in reports)
    body = ["<h1>Class summary</h1>",
            f'<p class="meta">{len(reports)} submission(s): ' + ", ".join(
                f"{verdicts[v]} {v}" for v in ("pass", "fail", "error") if verdicts[v])
            + (f"; mean score {sum(scores) / len(scores):.1f}" if scores else "") + "</p>"]
    labels = [f"{lo:g}+" for lo, _ in SCORE_BINS]       # short enough for a phone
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
            diff = (r["predicted"] - r["reference"]) if is_num(r["predicted"]) and \
                is_num(r["reference"]) else None
            cells = [show(v) if is_num(v) else "-" for v in (r["predicted"], r["reference"],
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
    return page("Class summary", body)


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
        a, b, c = (show(v) if is_num(v) else "-" for v in (r["predicted"], r["reference"],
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
