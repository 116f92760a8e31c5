"""The IS functions inside an array argument (SUMPRODUCT's) take each element, as Excel and
LibreOffice do: SUMPRODUCT(ISNUMBER(range)*1) counts the numbers of the range, and a sample SD
written out as SQRT(SUMPRODUCT((x - mean)^2 * ISNUMBER(x)) / (n - 1)) is the SD, not 0.

The expected values are computed here from the typed cells (plain Python); the LibreOffice
test checks the same cells against LibreOffice's own recalculation."""

from __future__ import annotations

import math

import pytest
from openpyxl import Workbook

from formulacheck import assert_cells, file_values, sheet_values
from lobatch import only, reads_the_run, recalculate_file

#: a column a team types: numbers, a flag typed as text, a blank, an error
COLUMN = [97.5, 101.0, "n/a", 88.25, None, 104.0]
ERR_ROW = 8                                   # A8 holds =1/0


def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Log"
    for i, v in enumerate(COLUMN, start=1):
        if v is not None:
            ws.cell(i, 1, v)
    ws[f"A{ERR_ROW}"] = "=1/0"
    ws["C1"] = "=SUMPRODUCT(ISNUMBER(A1:A6)*1)"
    ws["C2"] = "=SUMPRODUCT(--ISTEXT(A1:A6))"
    ws["C3"] = "=SUMPRODUCT(ISNONTEXT(A1:A6)+0)"
    ws["C4"] = f"=SUMPRODUCT(ISERROR(A1:A{ERR_ROW})*1)"
    ws["C5"] = "=COUNT(A1:A6)"
    ws["C6"] = "=SUM(A1:A6)/C5"
    ws["C7"] = "=SQRT((SUMPRODUCT((A1:A2-C6)^2*ISNUMBER(A1:A2))+(A4-C6)^2+(A6-C6)^2)/(C5-1))"
    ws["C8"] = "=SUMPRODUCT(ISNUMBER(A1:A6)*A1:A6)"
    wb.save(path)
    return path


def _expected():
    nums = [v for v in COLUMN if isinstance(v, float)]
    mean = sum(nums) / len(nums)
    return {"C1": 4.0, "C2": 1.0, "C3": 5.0, "C4": 1.0, "C5": 4.0, "C6": mean,
            "C7": math.sqrt(sum((v - mean) ** 2 for v in nums) / (len(nums) - 1)),
            "C8": "#VALUE!"}      # "n/a" * FALSE is text times a number: #VALUE!


def test_is_functions_take_each_element_in_an_array(tmp_path):
    assert_cells(file_values(_book(tmp_path / "is.xlsx"), "Log"), _expected())


recalculate_file("is_in_arrays", _book, "is.xlsx")


@reads_the_run
def test_is_functions_in_arrays_agree_with_libreoffice(recalculated):
    assert_cells(sheet_values(only(recalculated, "is_in_arrays")[1], "Log"), _expected())
