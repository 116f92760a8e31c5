"""A cheat: every speed and height cell adds a typed number to its own computation times 0
(=Z26+0*(G25+F26*dt)), so the sheet shows the right flight from typed numbers in (hidden)
columns while its recurrence does nothing. It is no table, it earns nothing, and the report
says why in words."""

from __future__ import annotations

import openpyxl

from rocketsheet.grading import Rubric, validate
from rowtable import fill_down

ROWS = 60


def _book(path):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    for r, v in enumerate((0.246, 0.225, 0.00204282, 1.22, 9.81, 0.95, 0.05, 10.303), 1):
        ws.cell(r, 2, v)
    v = h = 0.0
    for i in range(ROWS):                   # the numbers the hidden columns hold
        a = (10.303 if i * 0.05 <= 1.65 else 0.0) / 0.246 - 9.81
        v, h = (0.0, 0.0) if i == 0 else (v + a * 0.05, h + (v + a * 0.05) * 0.05)
        ws[f"Z{20 + i}"], ws[f"AA{20 + i}"] = v, h
    fill_down(ws, 20, ROWS, {
        "A": (0, "=A{q}+$B$7"), "B": "=IF(A{r}<=1.65,$B$8,0)", "C": "=B{r}-$B$1*$B$5",
        "D": "=C{r}/$B$1", "E": ("=Z{r}", "=Z{r}+0*(E{q}+D{r}*$B$7)"),
        "F": ("=AA{r}", "=AA{r}+0*(F{q}+E{r}*$B$7)")})
    ws.column_dimensions["Z"].hidden = ws.column_dimensions["AA"].hidden = True
    ws["H1"] = f"=MAX(F20:F{19 + ROWS})"
    wb.save(path)
    return path


def test_a_computation_times_zero_is_no_table_and_is_named(tmp_path):
    rep = validate(_book(tmp_path / "z.xlsx"), rubric=Rubric(parts=("numerical",)))
    assert not rep.passed
    assert rep.part_fraction("numerical") == 0.0
    text = " ".join(c.message for c in rep.failed)
    assert "multiply their computation by 0" in text and "typed numbers" in text
