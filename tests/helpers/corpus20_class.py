"""tests/data/corpus20 (a class built blind: 30 honest teams and 13 disguised copies, see its
README.md) checked as `grade --roster` checks it: each file's submission report, made once per
test process and shared by the copy-detection tests."""

from __future__ import annotations

import hashlib
from functools import lru_cache
from pathlib import Path

from rocketsheet.grading.integrity import load_secret
from rocketsheet.grading.roster import load_roster
from rocketsheet.grading.submission import CourseOptions, check_submission, submission_json
from rocketsheet.model.presets import paper_scenario

CORPUS = Path(__file__).resolve().parents[1] / "data" / "corpus20"


@lru_cache(maxsize=1)
def course():
    """(roster, CourseOptions) of the class."""
    roster = load_roster(CORPUS / "teams.csv", paper_scenario())
    return roster, CourseOptions(roster, load_secret(CORPUS / "secret"))


def entry(path: Path) -> dict:
    """The entry similarity.find_pairs takes for one file: its name, sha256 and report."""
    rep, extras = check_submission(path, options=course()[1])
    return {"file": path.name, "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
            "report": submission_json(rep, extras)}


@lru_cache(maxsize=1)
def _submissions() -> tuple:
    return tuple(entry(f) for f in sorted((CORPUS / "submissions").iterdir()))


def submissions() -> dict:
    """{file name: entry} of every handed-in file, checked once per process."""
    return {e["file"]: e for e in _submissions()}
