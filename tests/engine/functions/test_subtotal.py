"""SUBTOTAL, as a team writes its field-log statistics with it (SUBTOTAL(101, D4:D30) for the
mean, 107 for the sample SD): each function number over the numbers of the references, with
the cells that hold a SUBTOTAL themselves left out (Excel's rule: a column's subtotals are
not counted twice).

The expected values are computed here from the typed cells (plain Python); the LibreOffice
test checks the same cells against LibreOffice's own recalculation."""

from __future__ import annotations

import math
import statistics

import pytest
from formulacheck import assert_cells, column_book, file_values, sheet_values
from lobatch import only, reads_the_run, recalculate_file

DATA = [2.1, 1.9, "?", 2.4, None, 2.05, 2.2]


def _book(path):
    wb, ws = column_book(DATA)
    ws["A8"] = "=SUBTOTAL(9,A1:A7)"          # a subtotal inside the ranges below
    for j, code in enumerate((1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 101, 107, 109)):
        ws.cell(j + 1, 3, f"=SUBTOTAL({code},A1:A8)")
    ws["D1"] = "=SUBTOTAL(12,A1:A7)"
    ws["D2"] = "=SUBTOTAL(9,A1:A3,A6:A7)"
    wb.save(path)
    return path


def _expected():
    xs = [v for v in DATA if isinstance(v, float)]
    by_code = {1: statistics.fmean(xs), 2: len(xs), 3: len(xs) + 1, 4: max(xs), 5: min(xs),
               6: math.prod(xs), 7: statistics.stdev(xs), 8: statistics.pstdev(xs),
               9: math.fsum(xs), 10: statistics.variance(xs), 11: statistics.pvariance(xs),
               101: statistics.fmean(xs), 107: statistics.stdev(xs), 109: math.fsum(xs)}
    out = {f"C{j + 1}": float(v) for j, v in enumerate(by_code.values())}
    out["D1"] = "#VALUE!"
    out["D2"] = 2.1 + 1.9 + 2.05 + 2.2
    return out


def test_subtotal_by_function_number(tmp_path):
    assert_cells(file_values(_book(tmp_path / "s.xlsx"), "Log"), _expected())


recalculate_file("subtotal", _book, "s.xlsx")


@reads_the_run
def test_subtotal_agrees_with_libreoffice(recalculated):
    assert_cells(sheet_values(only(recalculated, "subtotal")[1], "Log"), _expected())
