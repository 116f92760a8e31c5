"""A re-run on other inputs equals a fresh evaluation of the file with those inputs typed in,
when a result reads one cell of a column through INDEX or SUMIF: the apogee as
INDEX(height, MATCH("APOGEE", flags, 0)) or SUMIF(flags, "APOGEE", height) over a flag column that marks the row where the
speed turns negative. On other inputs the flag moves to a later row, whose height the first
evaluation computed only after the apogee cell."""

from __future__ import annotations

import openpyxl
import pytest

from rocketsheet.engine.core import evaluate
from rocketsheet.engine.program import Program
from rocketsheet.xlsx.reader import read_workbook

ROWS = 80


def _book(path, v0=30.0, lookup="index"):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Flight"
    ws["A1"], ws["B1"], ws["A2"], ws["B2"] = "v0 (m/s)", v0, "dt (s)", 0.1
    if lookup == "index":
        ws["D1"], ws["E1"] = "Apogee (m)", \
            f'=INDEX(G5:G{4 + ROWS},MATCH("APOGEE",H5:H{4 + ROWS},0))'
        ws["D2"], ws["E2"] = "Time (s)", \
            f'=INDEX(A5:A{4 + ROWS},MATCH("APOGEE",H5:H{4 + ROWS},0))'
    else:              # SUMIF and AVERAGEIF read the sum range only where the flag matches
        ws["D1"], ws["E1"] = "Apogee (m)", f'=SUMIF(H5:H{4 + ROWS},"APOGEE",G5:G{4 + ROWS})'
        ws["D2"], ws["E2"] = "Time (s)", f'=AVERAGEIF(H5:H{4 + ROWS},"APOGEE",A5:A{4 + ROWS})'
    for i in range(ROWS):
        r = 5 + i
        ws[f"A{r}"] = 0 if i == 0 else f"=A{r - 1}+$B$2"
        ws[f"F{r}"] = "=$B$1" if i == 0 else f"=F{r - 1}-9.81*$B$2"          # speed
        ws[f"G{r}"] = 0 if i == 0 else f"=G{r - 1}+F{r}*$B$2"               # height
        ws[f"H{r}"] = f'=IF(AND(F{r}>=0,F{r + 1}<0),"APOGEE","")'
    wb.save(path)
    return path


def _fresh(path):
    wb = read_workbook(path)
    return evaluate(wb, "fast").values["Flight"]


@pytest.mark.parametrize("lookup", ["index", "sumif"])
def test_rerun_with_a_moved_index_equals_a_fresh_evaluation(tmp_path, lookup):
    wb = read_workbook(_book(tmp_path / "a.xlsx", lookup=lookup))
    prog = Program(wb, evaluate(wb, "fast"))
    for v0 in (38.0, 22.0, 30.5):
        got = prog.rerun({("Flight", 1, 2): v0})
        want = _fresh(_book(tmp_path / f"b{v0}.xlsx", v0, lookup))
        for cell in ((1, 5), (2, 5)):
            assert got.get(("Flight",) + cell) == want[cell], (v0, cell)
        # and the apogee is the highest height of the fresh evaluation's column
        heights = [want[(5 + i, 7)] for i in range(ROWS)]
        assert want[(1, 5)] == max(heights)
