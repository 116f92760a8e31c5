"""The table finder's column shapes are the same whether formula.shape runs on every cell or
once per engine shape key (the fast path), on columns built to split the two apart."""

from __future__ import annotations

from pathlib import Path

import pytest

from rocketsheet.engine import evaluate
from rocketsheet.grading import formula
from rocketsheet.grading.table import _col_groups, _key_decides_shape
from rocketsheet.xlsx.sheet import SheetData
from rocketsheet.xlsx.reader import WorkbookData

ROWS = range(1, 40)

#: column -> formula text for row r. Each is filled down a column; some are written so that
#: one engine shape key holds formulas whose formula.shape differ (sheet-qualified, quoted and
#: lower-case references, which formula.shape and the engine read differently).
COLUMNS = {       # the formulas read columns A to C, which hold numbers
    4: lambda r: f"=A{max(r - 1, 1)}+1" if r > 1 else "=1",
    5: lambda r: f"=Other!A{r}*2",                  # sheet-qualified: shape keeps the text
    6: lambda r: f"='My sheet'!B{r}+C{r}",          # a quoted name: shape reads refs inside
    7: lambda r: f"=a{5}+B{r}",                     # lower case: shape reads it, engine not
    8: lambda r: f'=B{r}&"x{r}"',                   # a reference-like string literal
    9: lambda r: f"=$A$1+B{r}*0.5-C{r - 1 if r > 1 else 1}",
    10: lambda r: f"=IF(B{r}<=$B$2,SUM(B1:B{r}),0)",
    11: lambda r: f"=Other!$A$1+a{r}",
    12: lambda r: f"=B{r}+b{r}" if r % 2 else f"=B{r}+B{r}",
    13: lambda r: f"=SUM(A{r}:B{r + 2})/2" if r < 20 else f"=SUM(A{r}:B{r + 3})/2",
}


def book() -> WorkbookData:
    s = SheetData("S", constants={(r, c): float(r * c) for r in ROWS for c in (1, 2, 3)})
    for c, make in COLUMNS.items():
        for r in ROWS:
            s.formulas[(r, c)] = make(r)
    s.max_row, s.max_col = max(ROWS), max(COLUMNS)
    other = SheetData("Other", constants={(r, 1): float(r) for r in ROWS}, max_row=40,
                      max_col=1)
    my = SheetData("My sheet", constants={(r, 2): float(r) for r in ROWS}, max_row=40,
                   max_col=2)
    return WorkbookData(Path("shapes.xlsx"), {"S": s, "Other": other, "My sheet": my}, {})


def test_shapes_per_key_equal_shapes_per_cell():
    wb = book()
    ev = evaluate(wb, "auto")
    assert ev.shape_keys["S"], "the fast engine reports its shape keys"
    fast = _col_groups(wb, "S", ev)
    slow = _col_groups(wb, "S")
    assert fast == slow
    # a sheet-qualified or quoted reference keeps its row in formula.shape: no two rows
    # share a shape, though the engine gives the whole column one key
    assert set(slow) == set(COLUMNS) - {5, 6}
    for c in (5, 6):
        assert len({ev.shape_keys["S"][(r, c)] for r in ROWS}) == 1


@pytest.mark.parametrize("c", sorted(COLUMNS))
def test_the_guard_admits_only_columns_where_keys_decide(c):
    """Wherever the guard admits a formula, every formula of its engine key in the column has
    its shape (checked here cell by cell, independently of _col_groups)."""
    wb = book()
    ev = evaluate(wb, "auto")
    keys = ev.shape_keys["S"]
    by_key: dict = {}
    for r in ROWS:
        text = wb.sheets["S"].formulas[(r, c)]
        by_key.setdefault(keys[(r, c)], []).append((r, text))
    for cells in by_key.values():
        r0, t0 = cells[0]
        if _key_decides_shape(t0):
            assert {formula.shape(t, r, c) for r, t in cells} == {formula.shape(t0, r0, c)}


def test_guard_refuses_the_texts_that_split_a_key():
    assert not _key_decides_shape("=Other!A5")
    assert not _key_decides_shape("='My sheet'!B5")
    assert not _key_decides_shape("=a5+B5")
    assert _key_decides_shape('=B5&"lower case text"')
    assert _key_decides_shape("=IF(B5<=$B$2,SUM(B1:B5),0)")
