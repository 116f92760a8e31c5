"""The reference operators (range ``:``, intersection `` ``, union ``,``), and a formula the
parser cannot read, against Excel's answers.

Sources: the cached values of the test books of the formulas package (``test.xlsx``, saved
by Excel; release and cell named per row) and Microsoft's "Calculation operators and
precedence in Excel" page (a space is the intersection operator, a comma the union
operator, and an empty intersection is #NULL!)."""

from __future__ import annotations

import pytest

from rocketsheet.engine import evaluate_fast
from rocketsheet.engine.values import XlErr
from formulacheck import calc, check

E = XlErr
#: formulas-1.2.3/test/test_files/test.xlsx, sheet CORE, B2:H5: the book's own inputs
GRID = {"B2": 1, "C2": 1, "D2": 2, "E2": 2, "B3": 1, "C3": 1, "D3": 2, "E3": 2,
        "B4": 3, "C4": 3, "D4": 4, "E4": 4, "B5": 3, "C5": 3, "D5": 4, "E5": 4, "F4": 1,
        **{f"{c}{r}": 5 for c in "GH" for r in range(2, 6)}}

REFERENCE_OPERATORS = [
    # formulas-1.2.3/test/test_files/test.xlsx!CORE!D7, cached 10
    ("SUM(B2:E5 C3:D4)", GRID, 10.0),
    # formulas-1.2.3/test/test_files/test.xlsx!CORE!E7, cached 16
    ("SUM(E3:G4 (B2:E5,G2:H5))", GRID, 16.0),
    # formulas-78e4b77/test/test_files/test.xlsx!LOOKUP!W15 = COLUMNS(((G15:H16) H14:H23)):
    # H15:H16, one column (Excel's cached 1)
    ("COLUMNS(((G15:H16) H14:H23))", {}, 1.0),
    ("ROWS(((G115:H116) H114:H123))", {}, 2.0),
    # Microsoft, "Calculation operators": an empty intersection is #NULL!
    ("SUM(A1:B2 C3:D4)", {"A1": 1}, E("#NULL!")),
    ("A1:B2 B2:C3", {"B2": 7}, 7.0),
    ("SUM((B2,D3),E4)", GRID, 1.0 + 2.0 + 4.0),
    ("SUM((B2:C2,(D2,G2)))", GRID, 1.0 + 1.0 + 2.0 + 5.0),
    ("SUM( B4 , D4 )", GRID, 7.0),                  # spaces beside a comma: no operator
    ("B4 +D4", GRID, 7.0),                          # nor beside an arithmetic operator
]


@pytest.mark.parametrize("formula, cells, expected", REFERENCE_OPERATORS)
def test_reference_operators(formula, cells, expected):
    check(formula, cells, expected)


def test_a_formula_that_cannot_be_parsed_is_that_cells_error():
    """The cell is #NAME? with a note naming it; every other cell is computed."""
    from pathlib import Path

    from rocketsheet.xlsx.reader import WorkbookData
    from rocketsheet.xlsx.sheet import SheetData
    sd = SheetData("S")
    sd.constants[(1, 1)] = 2.0
    sd.formulas[(1, 2)] = "=SUM(A1 !!!"
    sd.formulas[(1, 3)] = "=A1*21"
    ev = evaluate_fast(WorkbookData(Path("u.xlsx"), {"S": sd}, {}))
    assert ev.get("S", 1, 2) == E("#NAME?") and ev.get("S", 1, 3) == 42.0
    assert any(n.startswith("S!B1: ") for n in ev.notes), ev.notes
    assert calc("SUM(A1 !!!") == E("#NAME?")
