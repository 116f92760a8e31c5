"""Grades the LMS takes: Canvas and Moodle gradebook CSVs (Gradescope: grading/gradescope.py).

* Canvas "Download Submissions" names each file ``<name>_<user id>_<attachment id>_<original>``
  (``<name>_LATE_<user id>_...`` when late); its gradebook import reads ``Student``, ``ID``,
  ``SIS User ID``, ``SIS Login ID``, ``Section`` and one column per assignment.
* Moodle "Download all submissions" names each file
  ``<full name>_<participant id>_assignsubmission_file_<original>`` (or puts each student's
  files in a folder of that name: the folder's id then wins over any id a file's own name
  claims). Its grading worksheet is written as Moodle downloads it (``MOODLE_FIELDS``, dates as
  Moodle's ``userdate`` writes them); the upload
  (``mod/assign/feedback/offline/importgradeslib.php``) needs ``Identifier`` ("Participant
  <id>"), ``Grade`` and ``Last modified (grade)``, and reads ``Feedback comments``.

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
#: A per-student folder of Moodle's "download submissions in folders".
MOODLE_FOLDER = re.compile(r"^(?P<name>.+?)_(?P<id>\d+)_assignsubmission_(?:file|onlinetext)_?$")
CANVAS_FIELDS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")
MOODLE_FIELDS = ("Identifier", "Full name", "Email address", "Status", "Grade", "Maximum Grade",
                 "Grade can be changed", "Last modified (submission)", "Last modified (grade)",
                 "Feedback comments")
#: The headers Moodle's worksheet upload looks for (English; a site in another language uses
#: its own words, see README).
MOODLE_REQUIRED = ("Identifier", "Grade", "Last modified (grade)")
#: Moodle's userdate() format for the worksheet's dates (langconfig strftimedaydatetime),
#: which the upload reads back with PHP's strtotime().
MOODLE_DATE = "%A, %d %B %Y, %I:%M %p"


@dataclass(frozen=True)
class Submitted:
    """What an LMS file name says about its submission."""

    student_id: str | None
    name: str = ""
    late: bool = False
    order: int = 0            #: Canvas attachment id (larger is newer); 0 if unknown
    original: str = ""
    claimed_id: str | None = None   #: another id the file's own name claims (not counted)


def parse_name(lms: str, filename: str) -> Submitted:
    """The student id (and more) of a file downloaded from Canvas or Moodle."""
    base = Path(filename).name
    if lms == "canvas":
        m = CANVAS_NAME.match(base)
        if m:
            return Submitted(m["id"], m["name"], bool(m["late"]), int(m["att"]), m["orig"])
    elif lms == "moodle":
        # "download submissions in folders": the folder carries the name and id, and wins
        folder = MOODLE_FOLDER.match(Path(filename).parent.name)
        m = MOODLE_NAME.match(base)
        if folder:
            claimed = m["id"] if m and m["id"] != folder["id"] else None
            return Submitted(folder["id"], folder["name"], False, 0, base, claimed)
        if m:
            return Submitted(m["id"], m["name"], False, 0, m["orig"])
    return Submitted(None)


def pick_newest(lms: str, files: list[Path]) -> tuple[dict[str, Path], list[str], list[Path]]:
    """(student id -> the file that counts, notes on the others, files with no student id)."""
    groups: dict[str, list[Path]] = {}
    unknown = []
    notes = []
    for f in files:
        s = parse_name(lms, str(f))
        if s.claimed_id is not None:
            notes.append(f"{f.name}: its name claims participant {s.claimed_id}, but it is in "
                         f"participant {s.student_id}'s folder: counted for {s.student_id}")
        if s.student_id is None:
            unknown.append(f)
        else:
            groups.setdefault(s.student_id, []).append(f)
    chosen = {}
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
        w.writerow([csv_cell(s.name), sid, "", "", "", "" if held_for_review(r) else
                    _points(r, points)])
    return out.getvalue()


def moodle_csv(chosen: dict[str, Path], by_file: dict, points: float = 100.0,
               feedback: dict | None = None, now=None) -> str:
    """The Moodle grading worksheet: Identifier 'Participant N', the grade out of ``points``
    (blank for a file held for review, with the reason in Feedback comments), the file's
    time as Last modified (submission) and this run's as Last modified (grade)."""
    import datetime
    now = now or datetime.datetime.now()
    out = io.StringIO()
    w = csv.writer(out)
    w.writerow(MOODLE_FIELDS)
    for sid, f in sorted(chosen.items(), key=lambda kv: int(kv[0])):
        r = by_file.get(str(f), {})
        s = parse_name("moodle", str(f))
        try:
            submitted = datetime.datetime.fromtimestamp(f.stat().st_mtime).strftime(MOODLE_DATE)
        except (OSError, ValueError, OverflowError):
            submitted = ""
        held = held_for_review(r)
        comment = (feedback or {}).get(str(f), "")
        if held:
            comment = "Held for review: " + held + (f" {comment}" if comment else "")
        w.writerow([f"Participant {sid}", csv_cell(s.name), "", "", "" if held else
                    _points(r, points), f"{points:.2f}", "Yes", submitted,
                    now.strftime(MOODLE_DATE), csv_cell(one_line(comment))])
    return out.getvalue()


def held_for_review(report: dict) -> str:
    """Why a file's score is held for review ("" if it is not): a failed roster check of its
    token or its team's inputs, unless the instructor asked for plain failed checks."""
    return ((report.get("course") or {}).get("held") or "") if report else ""


def one_line(text: str) -> str:
    """A student-controlled text on one line (newlines and control characters as spaces)."""
    from ..xlsx.safetext import terminal
    return terminal(str(text), 2000)


def _points(report: dict, points: float) -> str:
    score = report.get("score")
    if score is None:
        score = 0.0
    return f"{float(score) * points / 100:.2f}"
