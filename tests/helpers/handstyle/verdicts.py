"""What a grader must see for each corpus file: the assertions shared by the corpus tests."""

from __future__ import annotations

import json
import re

import pytest

# Phrases that NAME a mistake (as a diagnosis does), for the check that no report of a correct
# workbook names one. Broader than a label echo: "Apogee (ft)" alone names nothing.
NAMING = [
    r"not met(re|er)s|instead of met(re|er)s|holds feet|in feet, not",
    r"wrong sign|sign of (the )?drag|drag.{0,20}(points|pushes) up",
    r"grams? (entered|typed|used|given) (as|in|for) (kilo|kg)",
    r"(diameter )?(used|taken|entered) as (the )?radius",
    r"mass.{0,30}not (reduced|changed)|not reduced at burnout",
    r"drag (is )?(left out|omitted|missing|ignored)|without drag",
    r"mo\s*[-\u2212]\s*mp\s*/\s*2.{0,40}(numerical|instead)|instead of mo\s*[-\u2212]\s*mp",
    r"hard.?coded|typed (number|value|constant)",
    r"differs from the rows|formula.{0,30}differs",
    r"steps? by a typed|typed (time )?step",
    r"\bcm\b.{0,30}(met(re|er)|\bm\b) cell|centimet(re|er)s? in",
    r"ends before (the )?apogee|too short",
    r"\bmph\b.{0,20}not m/s|holds mph",
]


def failed_text(report: dict) -> str:
    """The words of every failed check (name, message, diagnosis) and any mistake list."""
    parts = []
    for c in report.get("checks", []):
        if not c.get("passed"):
            parts += [str(c.get(k) or "") for k in ("name", "message", "diagnosis", "mistake")]
    for key in ("mistakes", "diagnoses"):
        v = report.get(key)
        if v:
            parts.append(json.dumps(v, ensure_ascii=False))
    return "\n".join(parts)


def other_text(report: dict) -> str:
    parts = [str(n) for n in report.get("notes") or []]
    parts += [json.dumps(report.get(k), ensure_ascii=False) for k in ("warnings",) if report.get(k)]
    return "\n".join(parts)


def report_of(proc) -> dict:
    try:
        return json.loads(proc.stdout)
    except ValueError:
        raise AssertionError(f"exit {proc.returncode}, no JSON report; stderr: "
                             f"{proc.stderr.strip()[:500]}") from None


def check(meta: dict, proc) -> None:
    if proc is None:
        pytest.skip("re-saved by LibreOffice, which is not installed here")
    report = report_of(proc)
    where = f"{meta['file']} ({meta['layout']})"
    failed = [c for c in report.get("checks", []) if not c.get("passed")]
    summary = "; ".join(f"{c.get('name')}: {c.get('message')}" for c in failed[:6])
    assert not report.get("errors"), f"{where}: could not be checked: {report.get('errors')}"
    if meta["verdict"] == "pass":
        assert proc.returncode == 0 and report.get("passed") is True, (
            f"{where}: a correct workbook did not pass (exit {proc.returncode}): {summary}")
        assert not failed
        text = failed_text(report) + "\n" + other_text(report)
        named = [rx for rx in NAMING if re.search(rx, text, re.I)]
        assert not named, f"{where}: the report of a correct workbook names a mistake: {named}"
    elif meta["verdict"] == "fail":
        assert proc.returncode == 1 and report.get("passed") is False, (
            f"{where}: a workbook with '{meta['mistake']}' was not failed "
            f"(exit {proc.returncode}, score {report.get('score')})")
        text = failed_text(report)
        assert any(re.search(rx, text, re.I) for rx in meta["keywords"]), (
            f"{where}: the report does not name the mistake '{meta['mistake']}' "
            f"(looked for {meta['keywords']}): {summary}")
    else:   # debatable: a clean verdict either way; a failure must say why in the variant's words
        assert proc.returncode in (0, 1), f"{where}: exit {proc.returncode}: {proc.stderr[:300]}"
        if proc.returncode == 1 and meta.get("keywords"):
            assert any(re.search(rx, failed_text(report), re.I) for rx in meta["keywords"]), (
                f"{where}: failed without naming the variant: {summary}")
