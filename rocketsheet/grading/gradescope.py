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
    from .lms import held_for_review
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
    held = held_for_review(report)
    if held:                    # the score waits for the instructor, who sees why
        tests.append({"name": "Held for review", "score": 0.0, "max_score": 0.0,
                      "status": "failed", "output": held, "visibility": "hidden"})
    verdict = "PASS" if report.get("passed") else "FAIL"
    output = f"{verdict}: score {report.get('score', 0):g} of 100."
    notes = [strip_expected(x) if no_expected else x for x in report.get("notes") or []]
    if notes:
        output += "\n" + "\n".join(notes)
    if held:
        output += ("\nYour score is held for review by your instructor: the file's team "
                   "token or team inputs did not check out.")
    return {"score": 0.0 if held else float(report.get("score") or 0.0), "output": output,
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


def submitters(metadata_path) -> list[str]:
    """The ids of a submission's submitters in Gradescope's submission_metadata.json (each
    user's sid, email and id), [] when the file is missing or unreadable."""
    try:
        data = json.loads(Path(metadata_path).read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError):
        return []
    users = data.get("users") if isinstance(data, dict) else None
    ids = []
    for u in users if isinstance(users, list) else ():
        if isinstance(u, dict):
            ids += [str(u[k]).strip() for k in ("sid", "email", "id")
                    if u.get(k) not in (None, "")]
    return ids


def submitter_team(roster, ids: list[str]):
    """The roster team whose student_ids list one of the submitters, else None."""
    wanted = {i.lower() for i in ids}
    for t in roster.teams:
        if wanted & {s.lower() for s in t.student_ids}:
            return t
    return None


def _check_work(note, path, engine, tol, options, rubric):
    """In the worker: the file's report dict, or the Outcome that says why there is none."""
    from .outcome import check_outcome
    from .submission import submission_json
    out = check_outcome(path, engine, tol, course=options, rubric=rubric)
    if out.kind != "ok":
        return out
    rep, extras = out.value
    return type(out)("ok", submission_json(rep, extras))


def run_gradescope(submission_dir, results_path, engine: str = "auto", tol=None, course=None,
                   no_expected: bool = False, rubric=None, visibility: str = "visible", *,
                   metadata_path=None, timeout_s: float = 60.0,
                   memory_mb: int = 2048) -> str:
    """Grade the newest workbook of a Gradescope submission folder into results.json, in a
    worker with the time and memory limits of `grade`. With a roster (in ``course``), the
    team is the one whose student_ids list a submitter of ``metadata_path``
    (submission_metadata.json, beside the submission folder by default)."""
    import dataclasses

    from . import worker
    from .feedback import error_report
    from .page import plain
    from .submission import CourseOptions
    folder = Path(submission_dir)
    options = course or CourseOptions()
    who = ""
    if options.roster is not None:
        meta = Path(metadata_path) if metadata_path else folder.parent / \
            "submission_metadata.json"
        ids = submitters(meta)
        if ids:
            team = submitter_team(options.roster, ids)
            # a submitter in no team: checked against none, so the roster check fails
            options = dataclasses.replace(options, team=team.team if team else "")
            who = (f"Submitted by team {team.team}." if team else
                   "The submitters are in no team of the roster.")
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
        out = worker.run_limited(_check_work, (str(path), engine, tol, options, rubric),
                                 label=path.name, timeout_s=timeout_s, memory_mb=memory_mb)
        report = out.value if out.kind == "ok" else error_report(str(path), out.message)
        note = (f" (newest of {len(found)} files; the others were not graded)"
                if len(found) > 1 else "")
    results = gradescope_results(report, visibility, no_expected)
    if note:
        results["output"] += "\n" + plain(f"Graded {Path(report['file']).name}{note}.")
    if who:
        results["output"] += "\n" + who
    write_json_atomic(results_path, results)
    return f"wrote {results_path}: score {results['score']:g}"
