"""One file checked, and what came of it: a report, a file that cannot be used, or a bug of
ours.

:func:`check_outcome` is the one place that tells a bad file from a bug, for `validate`,
`grade`, the course checks and Gradescope alike; :func:`validate_isolated` and
:func:`validate_course_isolated` run it in a limited worker for `validate`, and
:func:`calc_isolated` runs `calc` in one by the same limits.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from ..errors import (LibreOfficeFailed, LibreOfficeMissing, RocketsheetError,
                      UnreadableWorkbook)
from . import worker
from .report import Tolerances
from .submission import CourseOptions, check_submission, submission_json
from .worker import Outcome, internal_message


def check_outcome(path: str | Path, engine: str = "auto", tol: Tolerances = Tolerances(),
                  convert_ods: bool = False, course=None, rubric=None) -> Outcome:
    """Validate one file: Outcome "ok" with the report, "unusable" or "too large" with a
    one-line reason, or "internal" for an exception inside our own code (a bug).

    This is the one place that tells a bad file from a bug, for `validate`, `grade`, the
    course checks and Gradescope alike. With ``course`` (grading.submission.CourseOptions)
    the value is (report, course extras): the file is also checked against its team's
    inputs and integrity token. ``rubric`` (grading.rubric.Rubric) picks the parts."""
    from .. import grading
    p = Path(path)
    tol = tol or Tolerances()
    try:
        if convert_ods and p.suffix.lower() == ".ods":
            rep = _check_ods(p, engine, tol, rubric)
            return Outcome("ok", rep if course is None else (rep, {}))
        if course is not None:
            return Outcome("ok", check_submission(p, engine, tol, course.for_file(p), rubric))
        return Outcome("ok", grading.validate(p, engine, tol, rubric))
    except RocketsheetError as e:
        return Outcome("unusable", message=str(e))
    except RecursionError:
        return Outcome("unusable", message=f"{p.name}: formulas nested too deeply to evaluate")
    except MemoryError:
        return Outcome("too large",
                       message=f"{p.name} is too large: it needs more memory than allowed")
    except OSError as e:
        return Outcome("unusable", message=f"{p.name}: cannot be read ({e.strerror or e})")
    except Exception as e:                     # noqa: BLE001 - our bug, reported as one
        return Outcome("internal", message=internal_message(p, e))


def _check_ods(p: Path, engine: str, tol: Tolerances, rubric=None):
    import zipfile

    from .. import grading
    from ..xlsx import libreoffice
    from ..xlsx.limits import MAX_UNCOMPRESSED_BYTES, _check_path
    _check_path(p)
    if not zipfile.is_zipfile(p):
        raise UnreadableWorkbook(f"{p.name} is not an OpenDocument spreadsheet")
    with zipfile.ZipFile(p) as z:
        if sum(i.file_size for i in z.infolist()) > MAX_UNCOMPRESSED_BYTES:
            raise UnreadableWorkbook(f"{p.name} is too large")
    with tempfile.TemporaryDirectory(prefix="rocketsheet-ods-") as tmp:
        try:
            out = libreoffice.convert(p, tmp, "xlsx")
        except LibreOfficeMissing as e:
            raise UnreadableWorkbook(f"{p.name}: {e}") from None
        except (LibreOfficeFailed, OSError) as e:
            raise UnreadableWorkbook(f"{p.name}: LibreOffice could not convert it "
                                     f"({e})") from None
        rep = grading.validate(out, engine, tol, rubric)
        rep.path = p
        rep.notes.append("converted from .ods with LibreOffice")
        return rep


def _validate_work(note, path, engine, tol, convert_ods, render, rubric) -> Outcome:
    out = check_outcome(path, engine, tol, convert_ods, rubric=rubric)
    if out.kind != "ok":
        return out
    try:
        return Outcome("ok", render(out.value))
    except Exception as e:                     # noqa: BLE001
        return Outcome("internal", message=internal_message(path, e))


def validate_isolated(path: str | Path, engine: str = "auto", tol: Tolerances = Tolerances(),
                      convert_ods: bool = False, *, timeout_s: float = 60.0,
                      memory_mb: int = 2048, render=lambda rep: rep, rubric=None) -> Outcome:
    """Validate one file in a limited worker; ``render(report)`` runs in the worker and its
    return value (which must pickle) is the Outcome's value."""
    return worker.run_limited(_validate_work, (str(path), engine, tol, convert_ods, render,
                                               rubric),
                              label=Path(path).name, timeout_s=timeout_s,
                              memory_mb=memory_mb)


def course_text(rep, extras: dict, as_json: bool, expected: bool = True) -> str:
    """What `validate --roster` prints: the report, and the team's token and inputs."""
    import json

    from .report import validation_text
    if as_json:
        d = submission_json(rep, extras, expected)
        d["course"] = {k: v for k, v in extras.items() if k in ("roster", "stamp")}
        return json.dumps(d, indent=2)
    text = validation_text(rep, expected=expected)
    r = extras.get("roster") or {}
    if r.get("team"):
        text += (f"\nteam {r['team']} (from {r.get('team_from')}): token {r.get('token')}"
                 + (f", {len(r['input_changes'])} input(s) changed from the team's values"
                    if r.get("input_changes") else ", inputs are the team's"))
    return text


def _course_validate_work(note, path, engine, tol, options, as_json, rubric, expected):
    out = check_outcome(path, engine, tol, course=options, rubric=rubric)
    if out.kind != "ok":
        return out
    rep, extras = out.value
    try:
        return Outcome("ok", (rep.passed, course_text(rep, extras, as_json, expected)))
    except Exception as e:                     # noqa: BLE001 - our bug, reported as one
        return Outcome("internal", message=internal_message(path, e))


def validate_course_isolated(path, engine, tol, options: CourseOptions, as_json: bool, *,
                             rubric=None, expected: bool = True, timeout_s: float = 60.0,
                             memory_mb: int = 2048):
    """`validate --roster` in a limited worker: Outcome "ok" with (passed, text to print)."""
    return worker.run_limited(_course_validate_work,
                       (str(path), engine, tol, options, as_json, rubric, expected),
                       label=Path(path).name, timeout_s=timeout_s, memory_mb=memory_mb)


def _calc_work(note, path, sheet, engine, fmt, output, force) -> Outcome:
    from ..xlsx import calc
    try:
        return Outcome("ok", calc.run(path, sheet, engine, fmt, output, force))
    except RocketsheetError as e:
        return Outcome("unusable", message=str(e))
    except RecursionError:
        return Outcome("unusable", message=f"{Path(path).name}: formulas nested too deeply "
                                           "to evaluate")
    except OSError as e:            # the reader turns its own into RocketsheetError
        return Outcome("unusable", message=f"cannot write {output}: {e.strerror or e}")


def calc_isolated(path, sheet: str | None, engine: str, fmt: str, output, force: bool, *,
                  timeout_s: float = 60.0, memory_mb: int = 2048) -> Outcome:
    """`calc` in a limited worker, as `validate` runs: Outcome "ok" with what xlsx.calc.run
    returns (the text to print, its notes, the "wrote" line), else why the file could not
    be recalculated."""
    return worker.run_limited(_calc_work, (path, sheet, engine, fmt, output, force),
                              label=Path(path).name, timeout_s=timeout_s,
                              memory_mb=memory_mb)
