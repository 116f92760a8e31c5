"""Field Log statistics over Table 1's flagged launches, and over the wrong column.

Each workbook is written here with openpyxl as a team lays out the field log: one launch per
row, the paper's columns side by side, COUNT/AVERAGE/STDEV under each. The launch data are
Table 1 of the paper, read from the repository's copy (templates/fall2015_field_log.csv, typed
from the paper's Table 1); the expected statistics are computed below with plain Python.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from openpyxl import Workbook

from table1_log import FIRST, HEADS, KEYS, column, run, sample_sd, table1


def write(path: Path, *, flight_text: bool = True, flight_rows=(FIRST, FIRST + 26),
          thrust_stats_col: str | None = None) -> Path:
    """The field log; ``flight_text`` types launch 12's total flight time as printed
    ("11.9 P", which AVERAGE skips), else as the number with the flag in a note column;
    ``flight_rows`` is the range the flight-time statistics read; ``thrust_stats_col`` the
    column the thrust-time statistics read (default: their own)."""
    wb = Workbook()
    ws = wb.active
    ws.title = "Field Log"
    ws["A1"] = "Table 1. Fall 2015 Launch Data"
    ws.cell(2, 1, "Launch")
    for j, h in enumerate(HEADS):
        ws.cell(2, 2 + j, h)
    ws.cell(2, 2 + len(HEADS), "Notes")
    for i, row in enumerate(table1()):
        r = FIRST + i
        ws.cell(r, 1, i + 1)
        notes = []
        for j, k in enumerate(KEYS):
            text, flag = row[k], row[k + "_flag"]
            if not text:
                ws.cell(r, 2 + j, flag)                   # "?" stays text, skipped
            elif flag and k == "total_flight_time_s" and flight_text:
                ws.cell(r, 2 + j, f"{text} {flag}")       # as printed: text
            else:
                ws.cell(r, 2 + j, float(text))
                if flag:
                    notes.append(f"{HEADS[j]}: {flag}")
        ws.cell(r, 2 + len(KEYS), "; ".join(notes) or None)
    last = FIRST + 26
    for j in range(len(KEYS)):
        col = "BCDE"[j]
        src, (a, b) = col, (FIRST, last)
        if KEYS[j] == "total_flight_time_s":
            a, b = flight_rows
        if KEYS[j] == "thrust_time_s" and thrust_stats_col:
            src = thrust_stats_col
        for k, fn in enumerate(("COUNT", "AVERAGE", "STDEV")):
            ws[f"{col}{last + 2 + k}"] = f"={fn}({src}{a}:{src}{b})"
    ws[f"A{last + 2}"], ws[f"A{last + 3}"], ws[f"A{last + 4}"] = "n", "Mean", "SD (sample)"
    wb.save(path)
    return path


def by_name(rep, name):
    return [c for c in rep.checks if c.name == name]


def test_table1_as_the_paper_prints_it():
    # REFERENCE.md, Table 1: apogee mean 97.67 m, SD 8.63 m; thrust time 2.153 s, 0.202 s
    assert round(sum(column("apogee_m")) / 27, 2) == 97.67
    assert round(sample_sd(column("apogee_m")), 2) == 8.63
    assert round(sum(column("thrust_time_s")) / 27, 3) == 2.153
    assert table1()[11]["total_flight_time_s_flag"] == "P"       # launch 12: "11.9 P"


def test_flagged_flight_time_dropped_passes_with_a_note(tmp_path):
    rep = run(write(tmp_path / "f.xlsx"))
    assert rep.passed, [c.message for c in rep.failed]
    mean = by_name(rep, "Field Log: Total Flight Time mean")[0]
    assert mean.passed
    # 26 launches: launch 12 (11.9 P) left out, computed here independently
    assert mean.found == pytest.approx(sum(column("total_flight_time_s", drop=(12,))) / 26)
    note = " ".join(rep.notes)
    assert "launch 12" in note and "dropped" in note and "Total Flight Time" in note


def test_flagged_flight_time_kept_passes_with_a_note(tmp_path):
    rep = run(write(tmp_path / "f.xlsx", flight_text=False))
    assert rep.passed, [c.message for c in rep.failed]
    sd = by_name(rep, "Field Log: Total Flight Time sample SD")[0]
    assert sd.found == pytest.approx(sample_sd(column("total_flight_time_s")))
    assert "kept" in " ".join(rep.notes)


def test_range_missing_an_unflagged_launch_is_named(tmp_path):
    # the flight-time range stops at launch 26: launch 27 (unflagged) is left out
    rep = run(write(tmp_path / "f.xlsx", flight_text=False, flight_rows=(FIRST, FIRST + 25)))
    assert not rep.passed
    text = " ".join(c.message for c in rep.failed)
    assert "Total Flight Time" in text and "launch 27" in text and "misses" in text


def test_statistic_over_the_wrong_column_is_named(tmp_path):
    # the thrust-time statistics, under the thrust-time column, read the coast-time column
    rep = run(write(tmp_path / "f.xlsx", thrust_stats_col="D"))
    assert not rep.passed
    failed = [c for c in rep.failed if "Thrust Time" in c.name]
    assert failed
    text = " ".join(c.message for c in failed)
    assert "wrong column" in text and "Coast Time" in text
    # what the cell computes: the coast times' mean (26 known values, launch 27 is "?")
    assert sum(column("coast_time_s")) / 26 == pytest.approx(3.1192307692, rel=1e-9)


def _log_without_statistics(path: Path):
    """(workbook, its Field Log sheet, the last launch row) of the field log written with
    its statistics in line, those statistics cleared."""
    from openpyxl import load_workbook
    write(path, flight_text=False)
    wb = load_workbook(path)
    ws = wb["Field Log"]
    last = FIRST + 26
    for r in range(last + 2, last + 5):
        for c in "ABCDE":
            ws[f"{c}{r}"] = None
    return wb, ws, last


def write_block(path: Path, thrust_src: str) -> Path:
    """The field log with its statistics in a summary block beside the data, one column per
    statistic's heading ("Apogee (m)", "Thrust time (s)"), the thrust time's over column
    ``thrust_src``."""
    wb, ws, last = _log_without_statistics(path)
    ws["H2"], ws["I2"], ws["J2"] = "Statistics", "Apogee (m)", "Thrust time (s)"
    for k, (name, fn) in enumerate((("n", "COUNT"), ("Mean", "AVERAGE"),
                                    ("Sample SD", "STDEV"))):
        ws[f"H{3 + k}"] = name
        ws[f"I{3 + k}"] = f"={fn}(B{FIRST}:B{last})"
        ws[f"J{3 + k}"] = f"={fn}({thrust_src}{FIRST}:{thrust_src}{last})"
    wb.save(path)
    return path


def test_summary_block_statistics_pass(tmp_path):
    rep = run(write_block(tmp_path / "f.xlsx", "C"))
    assert rep.passed, [c.message for c in rep.failed]
    found = {c.name: c.found for c in rep.checks}
    thrust = column("thrust_time_s")
    assert round(sum(thrust) / len(thrust), 3) == 2.153             # REFERENCE.md, Table 1
    assert found["Field Log: Thrust Time mean"] == pytest.approx(sum(thrust) / len(thrust))


def test_summary_block_statistic_over_the_wrong_column_is_named(tmp_path):
    # the block's thrust-time statistics, headed "Thrust time (s)", read the coast times
    rep = run(write_block(tmp_path / "f.xlsx", "D"))
    assert not rep.passed
    mean = next(c for c in rep.failed if c.name == "Field Log: Thrust Time mean")
    assert mean.cell == "J4"
    assert "wrong column" in mean.message and "Coast Time" in mean.message
    assert "Thrust time (s)" in mean.message
    # what the cell computes: the coast times' mean (26 known values, launch 27 is "?")
    coast = column("coast_time_s")
    assert len(coast) == 26 and mean.found == pytest.approx(sum(coast) / 26, rel=1e-12)


def write_labelled_under_apogee(path: Path, thrust_src: str) -> Path:
    """The field log with every statistic under the apogee column, each labelled in the
    column left of it ("Mean thrust time (s)"), the thrust time's over column
    ``thrust_src``: a team's block of results below its table."""
    wb, ws, last = _log_without_statistics(path)
    for k, (label, fn, src) in enumerate((
            ("Mean apogee (m)", "AVERAGE", "B"), ("SD apogee (m)", "STDEV", "B"),
            ("Mean thrust time (s)", "AVERAGE", thrust_src),
            ("SD thrust time (s)", "STDEV", thrust_src))):
        ws[f"A{last + 2 + k}"] = label
        ws[f"B{last + 2 + k}"] = f"={fn}({src}{FIRST}:{src}{last})"
    wb.save(path)
    return path


def test_statistics_labelled_beside_them_under_another_column_pass(tmp_path):
    # the thrust time's statistics sit under the apogee data, labelled as the thrust time's
    rep = run(write_labelled_under_apogee(tmp_path / "f.xlsx", "C"))
    assert rep.passed, [c.message for c in rep.failed]
    thrust = column("thrust_time_s")
    found = {c.name: c.found for c in rep.checks}
    assert found["Field Log: Thrust Time mean"] == pytest.approx(sum(thrust) / len(thrust))
    assert round(sum(thrust) / len(thrust), 3) == 2.153             # REFERENCE.md, Table 1


def test_statistic_labelled_for_one_column_over_another_is_named(tmp_path):
    rep = run(write_labelled_under_apogee(tmp_path / "f.xlsx", "D"))
    mean = next(c for c in rep.failed if c.name == "Field Log: Thrust Time mean")
    assert "Mean thrust time (s)" in mean.message and "Coast Time" in mean.message


def test_the_launch_count_beside_its_own_label_under_another_column_passes(tmp_path):
    """A team's "n =" with COUNT(apogees) to its right, in the statistics row under the
    coast-time data: the number of launches is the log's, not a coast-time statistic over
    the wrong column (Table 1: 27 launches)."""
    wb, ws, last = _log_without_statistics(tmp_path / "f.xlsx")
    ws[f"A{last + 2}"], ws[f"A{last + 3}"] = "Mean", "SD (sample)"
    for col in "BC":
        ws[f"{col}{last + 2}"] = f"=AVERAGE({col}{FIRST}:{col}{last})"
        ws[f"{col}{last + 3}"] = f"=STDEV({col}{FIRST}:{col}{last})"
    ws[f"D{last + 1}"], ws[f"E{last + 1}"] = "n =", f"=COUNT(B{FIRST}:B{last})"
    ws[f"D{last + 2}"] = "n ="
    ws[f"E{last + 2}"] = f"=COUNT(B{FIRST}:B{last})"
    wb.save(tmp_path / "f.xlsx")
    rep = run(tmp_path / "f.xlsx")
    assert rep.passed, [c.message for c in rep.failed]
    assert len(column("apogee_m")) == 27
    assert any(c.found == 27 and c.passed for c in rep.checks if "count" in c.name)


def test_statistics_typed_as_numbers_are_named(tmp_path):
    """Table 1's apogee mean and SD typed as =97.67 and =8.63 (REFERENCE.md's values) under
    the log: no statistic computed, and the report says which cell holds a typed number."""
    wb, ws, last = _log_without_statistics(tmp_path / "f.xlsx")
    ws[f"A{last + 2}"], ws[f"B{last + 2}"] = "Mean", "=97.67"
    ws[f"A{last + 3}"], ws[f"B{last + 3}"] = "SD (sample)", "=8.63"
    wb.save(tmp_path / "f.xlsx")
    rep = run(tmp_path / "f.xlsx")
    assert not rep.passed
    mean = next(c for c in rep.failed if c.name == "Field Log: Apogee mean")
    assert f"B{last + 2} holds 97.67 typed" in mean.message and "hard-coded" in mean.message
    xs = column("apogee_m")
    assert round(sum(xs) / len(xs), 2) == 97.67 and round(sample_sd(xs), 2) == 8.63
