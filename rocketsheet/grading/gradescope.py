"""Gradescope's autograder: the newest workbook of a submission folder, graded into
``results.json`` with ``score``, ``output`` and ``tests`` (``name``, ``score``, ``max_score``,
``status``, ``output``, ``visibility``), one test per rubric part, as the Gradescope
autograder specification documents.
"""

from __future__ import annotations

import json
from pathlib import Path

GRADESCOPE_VISIBILITY = ("visible", "hidden", "after_due_date", "after_published")


def rubric_parts(report: dict) -> list[dict]:
    """One entry per graded rubric part (the report's ``parts``: grading/rubric.py): name,
    points got, points possible, failed checks. Integrity checks (cached values, links to
    other files, the roster's token and inputs) are one more entry worth no points, so
    they show as a failed test without moving the score. The weights are the report's own
    (its rubric's)."""
    parts = report.get("parts") or {}
    checks = report.get("checks") or []
    out = []
    for key, p in parts.items():
        w = float(p.get("weight") or 0.0)
        if w <= 0:
            continue
        out.append({"name": p.get("title", key), "got": w * float(p.get("fraction") or 0.0),
                    "total": w, "failed": [c for c in checks
                                           if c.get("part") == key and not c.get("passed")]})
    integrity = [c for c in checks if c.get("part") == "integrity" and not c.get("passed")]
    if integrity:
        out.append({"name": "Integrity", "got": 0.0, "total": 0.0, "failed": integrity})
    return out


def gradescope_results(report: dict, visibility: str = "visible",
                       no_expected: bool = False) -> dict:
    """Gradescope's results.json for one report (an unreadable file: score 0, one test)."""
    from .feedback import mistakes
    from .page import strip_expected
    if visibility not in GRADESCOPE_VISIBILITY:
        raise ValueError(f"visibility must be one of {', '.join(GRADESCOPE_VISIBILITY)}")
    errors = report.get("errors") or []
    if not report.get("checks"):
        why = "; ".join(errors) or "the workbook could not be checked"
        return {"score": 0.0, "output": f"Your file could not be checked: {why}",
                "visibility": visibility, "stdout_visibility": "hidden",
                "tests": [{"name": "Workbook readable", "score": 0.0, "max_score": 100.0,
                           "status": "failed", "output": why, "visibility": visibility}]}
    parts = rubric_parts(report)
    total = sum(p["total"] for p in parts) or 1.0
    tests = []
    for n, p in enumerate(parts, start=1):
        max_score = round(100.0 * p["total"] / total, 2)
        score = round(100.0 * p["got"] / total, 2)
        lines = []
        for m in mistakes({"checks": p["failed"]}, no_expected):
            lines.append(f"{m['name']} [{m['cell']}]: found {m['found']}"
                         + ("" if no_expected else f", expected {m['expected']}")
                         + (f". {m['diagnosis']}" if m["diagnosis"] else ""))
        tests.append({"name": p["name"], "number": str(n), "score": score,
                      "max_score": max_score,
                      "status": "passed" if not p["failed"] else "failed",
                      "output": "\n".join(lines) or "All checks of this part passed.",
                      "visibility": visibility})
    verdict = "PASS" if report.get("passed") else "FAIL"
    output = f"{verdict}: score {report.get('score', 0):g} of 100."
    notes = [strip_expected(x) if no_expected else x for x in report.get("notes") or []]
    if notes:
        output += "\n" + "\n".join(notes)
    return {"score": float(report.get("score") or 0.0), "output": output,
            "visibility": visibility, "stdout_visibility": "hidden", "tests": tests}


def write_json_atomic(path: str | Path, data: dict) -> Path:
    from ..xlsx.atomic import replacing
    path = Path(path)
    (path.parent if str(path.parent) else Path(".")).mkdir(parents=True, exist_ok=True)
    with replacing(path, ".results-", ".json.part", perms=0o644, encoding="utf-8") as f:
        json.dump(data, f, indent=2)
    return path


#: What the Gradescope mode picks up from the submission folder.
WORKBOOK_SUFFIXES = (".xlsx", ".xlsm", ".ods", ".xls")


def run_gradescope(submission_dir, results_path, engine: str = "auto", tol=None, course=None,
                   no_expected: bool = False, rubric=None, visibility: str = "visible") -> str:
    """Grade the newest workbook of a Gradescope submission folder into results.json."""
    from .feedback import error_report
    from .page import plain
    from .outcome import safe_check
    from .submission import CourseOptions, submission_json
    folder = Path(submission_dir)
    found = []
    if folder.is_dir():
        for p in folder.rglob("*"):
            if p.is_file() and not p.is_symlink() and p.suffix.lower() in WORKBOOK_SUFFIXES \
                    and not p.name.startswith((".", "~$")):
                found.append(p)
    found.sort(key=lambda p: (p.stat().st_mtime, p.name))
    if not found:
        report = error_report(str(folder), f"no workbook (.xlsx) in the submission "
                                           f"{folder.name}; upload your .xlsx file")
        note = ""
    else:
        path = found[-1]
        rep, extras, error = safe_check(path, engine, tol, course or CourseOptions(), rubric)
        report = submission_json(rep, extras) if rep is not None else \
            error_report(str(path), error)
        note = (f" (newest of {len(found)} files; the others were not graded)"
                if len(found) > 1 else "")
    results = gradescope_results(report, visibility, no_expected)
    if note:
        results["output"] += "\n" + plain(f"Graded {Path(report['file']).name}{note}.")
    write_json_atomic(results_path, results)
    return f"wrote {results_path}: score {results['score']:g}"
