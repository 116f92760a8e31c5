"""Field Log statistics that pick their launches by a condition, and one that is none of the
statistics: a "use?" column (N for the launches Table 1 flags with a letter, Y for the
others) and AVERAGEIF over it, alone (the flagged launches dropped where the paper counts
them: a mistake, named) or beside the mean of every launch (an extra statistic: accepted);
a range, MAX - MIN, which is no minimum. The launch data are Table 1 of the paper
(templates/fall2015_field_log.csv); the expected numbers are computed here."""

from __future__ import annotations

import pytest
from openpyxl import Workbook

from table1_log import column, run, sample_sd, table1

FLAGGED = (7, 15)          # Table 1: launch 7's apogee "82 C", launch 15's "91 S"


def write(path, stats: dict):
    wb = Workbook()
    ws = wb.active
    ws.title = "Field Log"
    ws.append(["Launch", "Apogee (m)", "Use?", "Thrust time (s)"])
    for i, row in enumerate(table1()):
        assert bool(row["apogee_m_flag"].isalpha()) == (i + 1 in FLAGGED)
        ws.append([i + 1, float(row["apogee_m"]), "N" if i + 1 in FLAGGED else "Y",
                   float(row["thrust_time_s"])])
    for r, (label, formula) in enumerate(stats.items(), start=2):
        ws.cell(r, 6, label)
        ws.cell(r, 7, formula)
    wb.save(path)
    return path


EVERY = {"Mean thrust time": "=AVERAGE(D2:D28)", "SD thrust time": "=STDEV(D2:D28)",
         "SD apogee": "=STDEV(B2:B28)"}
GOOD = {"Mean apogee (good flights)": '=AVERAGEIF(C2:C28,"Y",B2:B28)'}


def test_a_mean_of_the_unflagged_launches_alone_is_named(tmp_path):
    kept = column("apogee_m", drop=FLAGGED)
    rep = run(write(tmp_path / "f.xlsx", GOOD | EVERY))
    assert not rep.passed
    mean = next(c for c in rep.checks if c.name == "Field Log: Apogee mean")
    assert mean.cell == "G2" and mean.found == pytest.approx(sum(kept) / len(kept))
    assert not mean.passed
    text = " ".join(c.message for c in rep.failed)
    assert "flagged rows dropped" in text and "82 C" in text


def test_a_mean_of_the_unflagged_launches_beside_every_launchs_is_extra(tmp_path):
    every = column("apogee_m")
    assert round(sum(every) / len(every), 2) == 97.67        # REFERENCE.md, Table 1
    rep = run(write(tmp_path / "f.xlsx", GOOD | {"Mean apogee": "=AVERAGE(B2:B28)"} | EVERY))
    assert rep.passed, [c.message for c in rep.failed]
    mean = next(c for c in rep.checks if c.name == "Field Log: Apogee mean")
    assert mean.cell == "G3" and mean.found == pytest.approx(sum(every) / len(every))


def test_a_range_is_not_a_minimum(tmp_path):
    every = column("apogee_m")
    rep = run(write(tmp_path / "f.xlsx", {"Mean apogee": "=AVERAGE(B2:B28)"} | EVERY |
                    {"Range of apogees": "=MAX(B2:B28)-MIN(B2:B28)"}))
    assert rep.passed, [c.message for c in rep.failed]
    assert not any("minimum" in c.name for c in rep.checks)
    assert sample_sd(every) == pytest.approx(next(
        c.found for c in rep.checks if c.name == "Field Log: Apogee sample SD"))


def test_a_median_labelled_as_the_mean_is_named(tmp_path):
    every = column("apogee_m")
    median = sorted(every)[len(every) // 2]                 # 27 launches: the 14th
    rep = run(write(tmp_path / "f.xlsx", {"Mean apogee": "=MEDIAN(B2:B28)"} | EVERY))
    mean = next(c for c in rep.checks if c.name == "Field Log: Apogee mean")
    assert not mean.passed and mean.cell == "G2" and mean.found == median
    assert "MEDIAN" in mean.message
