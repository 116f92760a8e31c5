"""An expression given to a function that reads a reference (MAX's) is an array inside
SUMPRODUCT's arguments, and implicitly intersected outside them, as Excel and LibreOffice do:
SUMPRODUCT(MAX(H * (V >= 0))) is the largest height where the speed is not negative (the
idiom that spares a Ctrl+Shift+Enter), MAX(H * (V >= 0)) alone takes the row it sits on. A
one-cell array formula (Ctrl+Shift+Enter, ``{=SUM(--(H < 4))}``) is an array context too,
the cell showing the first element of its result; one entered over several cells fills them
with its result's elements (#N/A past the result's edge, a one-row or one-column result
repeated), as Microsoft documents legacy array formulas. Google Sheets' ARRAYFORMULA(x) is x
in array context.

The expected values are computed here from the typed cells; the LibreOffice test checks the
same cells against LibreOffice's own recalculation."""

from __future__ import annotations

from openpyxl import Workbook
from openpyxl.worksheet.formula import ArrayFormula

from formulacheck import assert_cells, file_values, sheet_values
from lobatch import only, reads_the_run, recalculate_file

HEIGHTS = [1.0, 5.0, 3.0]
SPEEDS = [1.0, -1.0, 1.0]


def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "T"
    for i, (h, v) in enumerate(zip(HEIGHTS, SPEEDS), start=1):
        ws.cell(i, 1, h)
        ws.cell(i, 2, v)
    ws["D10"] = "=SUMPRODUCT(MAX(A1:A3*(B1:B3>=0)))"
    ws["D11"] = "=SUMPRODUCT(MIN(A1:A3+(B1:B3<0)*100))"
    ws["D2"] = "=MAX(A1:A3*(B1:B3>=0))"        # row 2: A2 * (B2 >= 0)
    ws["D12"] = "=MAX(A1:A3*(B1:B3>=0))"       # row 12 meets no row of A1:A3
    ws["D13"] = ArrayFormula("D13", "=SUM(--(A1:A3<4))")
    ws["D14"] = ArrayFormula("D14", "=SUM(A1:A3*(B1:B3>=0))")
    ws["D15"] = ArrayFormula("D15", "=A1:A3*2")    # the first element: A1 * 2
    # entered over several cells: each cell its element of the result; past the result's
    # edge #N/A; a one-column result copied across the columns; one value everywhere
    ws["F1"] = ArrayFormula("F1:F3", "=A1:A3*2")
    ws["G1"] = ArrayFormula("G1:G5", "=A1:A3*2")
    ws["H1"] = ArrayFormula("H1:I2", "=A1:A2+B1:B2")
    ws["J1"] = ArrayFormula("J1:J3", "=SUM(A1:A3)")
    ws["K1"] = "=SUM(G1:G3)+F3"                     # the range read by another formula
    wb.save(path)
    return path


def _expected():
    up = [h for h, v in zip(HEIGHTS, SPEEDS) if v >= 0]
    return {"D10": max(h * (v >= 0) for h, v in zip(HEIGHTS, SPEEDS)), "D11": min(up),
            "D2": HEIGHTS[1] * (SPEEDS[1] >= 0), "D12": "#VALUE!",
            "D13": float(sum(h < 4 for h in HEIGHTS)), "D14": sum(up), "D15": HEIGHTS[0] * 2,
            **{f"F{i}": 2 * h for i, h in enumerate(HEIGHTS, 1)},
            **{f"G{i}": 2 * h for i, h in enumerate(HEIGHTS, 1)}, "G4": "#N/A", "G5": "#N/A",
            **{f"{c}{i}": HEIGHTS[i - 1] + SPEEDS[i - 1] for c in "HI" for i in (1, 2)},
            **{f"J{i}": sum(HEIGHTS) for i in (1, 2, 3)},
            "K1": 2 * sum(HEIGHTS) + 2 * HEIGHTS[2]}


def test_expressions_are_arrays_inside_sumproduct(tmp_path):
    assert _expected()["D10"] == 3.0 and _expected()["D2"] == 0.0
    assert_cells(file_values(_book(tmp_path / "a.xlsx"), "T"), _expected())


recalculate_file("array_context", _book, "a.xlsx")


@reads_the_run
def test_array_context_agrees_with_libreoffice(recalculated):
    assert_cells(sheet_values(only(recalculated, "array_context")[1], "T"), _expected())


def test_google_arrayformula_is_its_argument_as_an_array(tmp_path):
    # Google's ARRAYFORMULA (support.google.com/docs/answer/3093275): "displays values
    # returned from an array formula into multiple rows and/or columns"; exported as an array
    # formula over the cells it filled
    wb = Workbook()
    ws = wb.active
    ws.title = "T"
    for i, h in enumerate(HEIGHTS, start=1):
        ws.cell(i, 1, h)
        ws.cell(i, 2, "82 C" if i == 2 else h)
    ws["C1"] = ArrayFormula("C1:C3", '=ARRAYFORMULA(IF(ISNUMBER(B1:B3),B1:B3,'
                                     'VALUE(REPLACE(B1:B3,LEN(B1:B3)-1,2,""))))')
    ws["D1"] = "=ARRAYFORMULA(SUM(--(A1:A3<4)))"
    ws["D2"] = "=SUM(C1:C3)"
    path = tmp_path / "g.xlsx"
    wb.save(path)
    assert_cells(file_values(path, "T"), {"C1": 1.0, "C2": 82.0, "C3": 3.0, "D1": 2.0,
                                          "D2": 86.0})


def test_an_array_formula_stored_over_the_whole_sheet_is_refused_quickly(tmp_path):
    # a crafted file: {=1} entered over every cell of the sheet (17 billion cells); the
    # anchor is #SPILL! (no engine here fills that many cells) and nothing else is filled
    wb = Workbook()
    ws = wb.active
    ws.title = "T"
    ws["A1"] = ArrayFormula("A1:XFD1048576", "=1")
    ws["A2"] = 5                                      # inside the stored range
    path = tmp_path / "huge.xlsx"
    wb.save(path)
    got = file_values(path, "T")
    assert got == {"A1": "#SPILL!"}, got

