"""Table 1 of the paper as a field-log test reads it: the repository's copy
(templates/fall2015_field_log.csv, typed from the paper's Table 1), its columns, a sample SD
computed in plain Python, and validate of the Field Log part alone."""

from __future__ import annotations

import csv
import math
from pathlib import Path

from rocketsheet.grading import validate
from rocketsheet.grading.rubric import Rubric

CSV = Path(__file__).resolve().parents[2] / "templates" / "fall2015_field_log.csv"
KEYS = ("apogee_m", "thrust_time_s", "coast_time_s", "total_flight_time_s")
HEADS = ("Apogee (m)", "Thrust Time (sec)", "Coast Time (sec)", "Total Flight Time (sec)")
FIRST = 3                       # first launch row


def table1() -> list[dict]:
    with CSV.open() as fh:
        rows = list(csv.DictReader(ln for ln in fh if not ln.startswith("#")))
    assert len(rows) == 27      # Table 1: 27 launches
    return rows


def run(path: Path):
    return validate(path, rubric=Rubric().with_parts(["fieldlog"]))


def column(key: str, drop=()) -> list[float]:
    return [float(r[key]) for i, r in enumerate(table1()) if r[key] and i + 1 not in drop]


def sample_sd(xs) -> float:
    m = sum(xs) / len(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))


def write_launches(ws) -> int:
    """Table 1 down columns B-E of ``ws`` from row FIRST (the launch number in A, a flagged
    value as its text), headed by HEADS; the last launch row."""
    for j, h in enumerate(HEADS):
        ws.cell(FIRST - 1, 2 + j, h)
    for i, row in enumerate(table1()):
        ws.cell(FIRST + i, 1, i + 1)
        for j, k in enumerate(KEYS):
            ws.cell(FIRST + i, 2 + j, float(row[k]) if row[k] else row[k + "_flag"])
    return FIRST + 26

