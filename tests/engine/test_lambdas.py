"""Excel 365's LAMBDA helpers (engine/lambdas.py). The expected values are those of
Microsoft's function reference for SCAN, REDUCE, MAP, BYROW, BYCOL and MAKEARRAY, over the
grid 1..6 in A1:C2, worked out here by hand."""

from __future__ import annotations

import pytest

from formulacheck import E, check

GRID = {"A1": 1, "B1": 2, "C1": 3, "A2": 4, "B2": 5, "C2": 6}
WORDS = {"A1": "a", "B1": "b", "C1": "c", "A2": "d", "B2": "e", "C2": "f"}

CASES = [
    # SCAN runs row by row: 1, 3, 6, 10, 15, 21; a running sum's last element is the total
    ("INDEX(_xlfn.SCAN(0,A1:C2,_xlfn.LAMBDA(_xlpm.a,_xlpm.b,_xlpm.a+_xlpm.b)),2,3)", GRID, 21.0),
    ("INDEX(_xlfn.SCAN(0,A1:C2,_xlfn.LAMBDA(_xlpm.a,_xlpm.b,_xlpm.a+_xlpm.b)),1,3)", GRID, 6.0),
    ("SUM(_xlfn.SCAN(0,A1:C2,_xlfn.LAMBDA(_xlpm.a,_xlpm.b,_xlpm.a+_xlpm.b)))", GRID,
     1.0 + 3 + 6 + 10 + 15 + 21),
    # Microsoft's SCAN example: the letters concatenated, "abcdef" last
    ('INDEX(_xlfn.SCAN("",A1:C2,_xlfn.LAMBDA(_xlpm.a,_xlpm.b,_xlpm.a&_xlpm.b)),2,3)', WORDS,
     "abcdef"),
    # REDUCE: the sum of squares, with and without an initial value
    ("_xlfn.REDUCE(0,A1:C2,_xlfn.LAMBDA(_xlpm.a,_xlpm.b,_xlpm.a+_xlpm.b^2))", GRID, 91.0),
    ("_xlfn.REDUCE(,A1:C2,_xlfn.LAMBDA(_xlpm.a,_xlpm.b,_xlpm.a+_xlpm.b^2))", GRID, 91.0),
    # Microsoft's MAP example: squares of the values over 4, the others kept
    ("SUM(_xlfn.MAP(A1:C2,_xlfn.LAMBDA(_xlpm.a,IF(_xlpm.a>4,_xlpm.a*_xlpm.a,+_xlpm.a))))",
     GRID, 1.0 + 2 + 3 + 4 + 25 + 36),
    ("SUM(_xlfn.MAP(A1:C1,A2:C2,_xlfn.LAMBDA(_xlpm.x,_xlpm.y,_xlpm.x*_xlpm.y)))", GRID,
     4.0 + 10 + 18),
    ("_xlfn.MAP(A1:C1,A1:A2,_xlfn.LAMBDA(_xlpm.x,_xlpm.y,_xlpm.x*_xlpm.y))", GRID,
     E("#VALUE!")),
    # BYROW / BYCOL: the largest value of each row (3, 6) and of each column (4, 5, 6)
    ("SUM(_xlfn.BYROW(A1:C2,_xlfn.LAMBDA(_xlpm.r,MAX(_xlpm.r))))", GRID, 9.0),
    ("INDEX(_xlfn.BYCOL(A1:C2,_xlfn.LAMBDA(_xlpm.c,MAX(_xlpm.c))),1,2)", GRID, 5.0),
    # MAKEARRAY(3, 3, LAMBDA(r, c, r*c)): the multiplication table, 36 in all
    ("SUM(_xlfn.MAKEARRAY(3,3,_xlfn.LAMBDA(_xlpm.r,_xlpm.c,_xlpm.r*_xlpm.c)))", {}, 36.0),
    ("_xlfn.MAKEARRAY(0,3,_xlfn.LAMBDA(_xlpm.r,_xlpm.c,_xlpm.r))", {}, E("#VALUE!")),
]


@pytest.mark.parametrize("formula, cells, expected", CASES)
def test_lambda_helpers(formula, cells, expected):
    check(formula, cells, expected)


def test_a_helper_without_a_written_lambda_is_not_compiled():
    """SCAN over a LAMBDA held in a defined name is left to the reference engine."""
    from rocketsheet.engine import evaluate_fast
    from rocketsheet.errors import Unsupported
    from rocketsheet.xlsx.reader import WorkbookData
    from rocketsheet.xlsx.sheet import SheetData
    from pathlib import Path
    sd = SheetData("S")
    sd.constants[(1, 1)] = 1.0
    sd.formulas[(2, 1)] = "=_xlfn.SCAN(0,A1,Total)"
    with pytest.raises(Unsupported):
        evaluate_fast(WorkbookData(Path("u.xlsx"), {"S": sd}, {}))
