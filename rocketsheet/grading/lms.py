"""Grades the LMS takes: Gradescope's autograder results, Canvas and Moodle gradebook CSVs.

* Gradescope: ``results.json`` with ``score``, ``output`` and ``tests`` (``name``, ``score``,
  ``max_score``, ``status``, ``output``, ``visibility``), one test per rubric part, as the
  Gradescope autograder specification documents.
* Canvas "Download Submissions" names each file ``<name>_<user id>_<attachment id>_<original>``
  (``<name>_LATE_<user id>_...`` when late); its gradebook import reads ``Student``, ``ID``,
  ``SIS User ID``, ``SIS Login ID``, ``Section`` and one column per assignment.
* Moodle "Download all submissions" names each file
  ``<full name>_<participant id>_assignsubmission_file_<original>``; its grading worksheet
  upload reads ``Identifier`` ("Participant <id>"), ``Full name``, ``Grade``, ``Maximum Grade``
  and ``Feedback comments``.

Several files of one student (late, resubmitted, duplicate): the newest counts (Canvas: the
highest attachment id; otherwise the latest modification time), the others are listed.
"""

from __future__ import annotations

import csv
import io
import json
import re
from dataclasses import dataclass
from pathlib import Path

from .similarity import csv_cell

CANVAS_NAME = re.compile(r"^(?P<name>[^_]+)_(?P<late>LATE_)?(?P<id>\d+)_(?P<att>\d+)_(?P<orig>.+)$")
MOODLE_NAME = re.compile(r"^(?P<name>.+?)_(?P<id>\d+)_assignsubmission_(?:file|onlinetext)_"
                         r"(?P<orig>.*)$")
CANVAS_FIELDS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")
MOODLE_FIELDS = ("Identifier", "Full name", "Grade", "Maximum Grade", "Feedback comments")
GRADESCOPE_VISIBILITY = ("visible", "hidden", "after_due_date", "after_published")


@dataclass(frozen=True)
class Submitted:
    """What an LMS file name says about its submission."""

    student_id: str | None
    name: str = ""
    late: bool = False
    order: int = 0            #: Canvas attachment id (larger is newer); 0 if unknown
    original: str = ""


def parse_name(lms: str, filename: str) -> Submitted:
    """The student id (and more) of a file downloaded from Canvas or Moodle."""
    base = Path(filename).name
    if lms == "canvas":
        m = CANVAS_NAME.match(base)
        if m:
            return Submitted(m["id"], m["name"], bool(m["late"]), int(m["att"]), m["orig"])
    elif lms == "moodle":
        m = MOODLE_NAME.match(base)
        if not m and "_assignsubmission_" in str(filename):
            # "download submissions in folders": the folder carries the name and id
            m = MOODLE_NAME.match(Path(filename).parent.name + "_" + base)
        if m:
            return Submitted(m["id"], m["name"], False, 0, m["orig"])
    return Submitted(None)


def pick_newest(lms: str, files: list[Path]) -> tuple[dict[str, Path], list[str], list[Path]]:
    """(student id -> the file that counts, notes on the others, files with no student id)."""
    groups: dict[str, list[Path]] = {}
    unknown = []
    for f in files:
        s = parse_name(lms, str(f))
        if s.student_id is None:
            unknown.append(f)
        else:
            groups.setdefault(s.student_id, []).append(f)
    chosen, notes = {}, []
    for sid, fs in groups.items():
        def key(f: Path):
            s = parse_name(lms, str(f))
            try:
                mtime = f.stat().st_mtime
            except OSError:
                mtime = 0.0
            return (s.order, mtime, f.name)
        fs = sorted(fs, key=key)
        chosen[sid] = fs[-1]
        for f in fs[:-1]:
            why = "late, " if parse_name(lms, str(f)).late else ""
            notes.append(f"{f.name}: {why}superseded by {fs[-1].name} (student {sid})")
    return chosen, notes, unknown


def _rows_by_file(files, reports):
    return {str(f): (r or {}) for f, r in zip(files, reports)}


def canvas_csv(chosen: dict[str, Path], by_file: dict, column: str, points: float = 100.0) -> str:
    """The Canvas gradebook import: one row per student, the score scaled to ``points``."""
    out = io.StringIO()
    w = csv.writer(out)
    w.writerow(list(CANVAS_FIELDS) + [column])
    for sid, f in sorted(chosen.items(), key=lambda kv: int(kv[0])):
        r = by_file.get(str(f), {})
        s = parse_name("canvas", str(f))
        w.writerow([csv_cell(s.name), sid, "", "", "", _points(r, points)])
    return out.getvalue()


def moodle_csv(chosen: dict[str, Path], by_file: dict, points: float = 100.0,
               feedback: dict | None = None) -> str:
    """The Moodle grading worksheet: Identifier 'Participant N', the grade out of ``points``."""
    out = io.StringIO()
    w = csv.writer(out)
    w.writerow(MOODLE_FIELDS)
    for sid, f in sorted(chosen.items(), key=lambda kv: int(kv[0])):
        r = by_file.get(str(f), {})
        s = parse_name("moodle", str(f))
        w.writerow([f"Participant {sid}", csv_cell(s.name), _points(r, points), f"{points:g}",
                    csv_cell((feedback or {}).get(str(f), ""))])
    return out.getvalue()


def _points(report: dict, points: float) -> str:
    score = report.get("score")
    if score is None:
        score = 0.0
    return f"{float(score) * points / 100:.2f}"


# ------------------------------------------------------------------------------------------
# Gradescope

def rubric_parts(report: dict, weights: dict | None = None) -> list[dict]:
    """One entry per graded rubric part (the report's ``parts``: grading/rubric.py): name,
    points got, points possible, failed checks. Integrity checks (cached values, links to
    other files, the roster's token and inputs) are one more entry worth no points, so
    they show as a failed test without moving the score. ``weights`` is kept for callers
    of the old signature and unused: the report carries its rubric's weights."""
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


def gradescope_results(report: dict, visibility: str = "visible", no_expected: bool = False,
                       weights: dict | None = None) -> dict:
    """Gradescope's results.json for one report (an unreadable file: score 0, one test)."""
    from .feedback import mistakes, strip_expected
    if visibility not in GRADESCOPE_VISIBILITY:
        raise ValueError(f"visibility must be one of {', '.join(GRADESCOPE_VISIBILITY)}")
    errors = report.get("errors") or []
    if not report.get("checks"):
        why = "; ".join(errors) or "the workbook could not be checked"
        return {"score": 0.0, "output": f"Your file could not be checked: {why}",
                "visibility": visibility, "stdout_visibility": "hidden",
                "tests": [{"name": "Workbook readable", "score": 0.0, "max_score": 100.0,
                           "status": "failed", "output": why, "visibility": visibility}]}
    parts = rubric_parts(report, weights)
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
    from .feedback import error_report, plain
    from .submission import CourseOptions, safe_check, submission_json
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
