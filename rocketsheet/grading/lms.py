"""Grades the LMS takes: Canvas and Moodle gradebook CSVs (Gradescope: grading/gradescope.py).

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
import re
from dataclasses import dataclass
from pathlib import Path

from .similarity import csv_cell

CANVAS_NAME = re.compile(r"^(?P<name>[^_]+)_(?P<late>LATE_)?(?P<id>\d+)_(?P<att>\d+)_(?P<orig>.+)$")
MOODLE_NAME = re.compile(r"^(?P<name>.+?)_(?P<id>\d+)_assignsubmission_(?:file|onlinetext)_"
                         r"(?P<orig>.*)$")
CANVAS_FIELDS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")
MOODLE_FIELDS = ("Identifier", "Full name", "Grade", "Maximum Grade", "Feedback comments")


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
