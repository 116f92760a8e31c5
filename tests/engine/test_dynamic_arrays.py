"""Excel 365 dynamic arrays as Excel stores them, and the functions of a dynamic-array sheet
(SEQUENCE, LET, ANCHORARRAY, IFS, XLOOKUP, XMATCH with Excel's ``_xlfn.`` prefixes).

The workbook below is written by hand the way Excel 365 writes one (the anchor ``<c cm="1">``
with ``<f t="array" ref="E2:E6">``, the spilled values as plain cached values, and
``xl/metadata.xml`` with the XLDAPR dynamic-array property), following [MS-XLSX] 2.6.x
(CT_CellMetadata, dynamicArrayProperties) and the metadata.xml of a file saved by Excel 365.
Expected values are Excel's documented results, each row citing its page on
support.microsoft.com, or worked out by hand in the test.
"""

from __future__ import annotations

import math

import pytest

from excel365 import anchor, cell, formula, num, string, write_excel365
from formulacheck import calc

from rocketsheet.engine.core import evaluate
from rocketsheet.engine.values import Array, XlErr
from rocketsheet.xlsx.reader import read_workbook


DT = 0.05
#: The time column the issue describes: =SEQUENCE(5,1,0,dt) in E2, spilled over E2:E6 (the
#: file caches the spilled values), read by ordinary formulas, by E2# and by a second spill.
SHEET = {
    1: [string("A1", "dt"), num("B1", DT), string("E1", "t")],
    2: [anchor("E2", "E2:E6", "_xlfn.SEQUENCE(5,1,0,B1)"), formula("F2", "E3*2"),
        formula("G2", "SUM(_xlfn.ANCHORARRAY(E2))"), formula("H2", "_xlfn.LET(_xlpm.x,B1*2,_xlpm.x+1)"),
        anchor("I2", "I2:I6", "_xlfn.ANCHORARRAY(E2)*10"),
        formula("J2", "_xlfn.XLOOKUP(0.1,_xlfn.ANCHORARRAY(E2),_xlfn.ANCHORARRAY(I2))"),
        formula("K2", '_xlfn.IFS(B1&gt;1,"big",TRUE,"small")', "small", ' t="str"'),
        formula("L2", "ROWS(_xlfn.ANCHORARRAY(E2))"),
        formula("M2", "_xlfn.XMATCH(0.15,_xlfn.ANCHORARRAY(E2),-1)"),
        cell("N2", '<f t="array" ref="N2">_xlfn.SEQUENCE(3)</f><v>#SPILL!</v>',
              ' t="e" cm="1"')],                   # as Excel stores an anchor that cannot spill
    3: [num("E3", DT), num("I3", 0.5)],
    4: [num("E4", 0.1), num("I4", 1.0), string("N4", "typed")],     # N4: in N2's way
    5: [num("E5", 0.15000000000000002), num("I5", 1.5)],
    6: [num("E6", 0.2), num("I6", 2.0), formula("F6", "SUM(E2:E6)")],
}


@pytest.fixture(scope="module")
def excel365(tmp_path_factory):
    return write_excel365(tmp_path_factory.mktemp("da") / "excel365.xlsx", SHEET)


def test_the_reader_sees_anchors_and_their_cached_spill(excel365):
    sd = read_workbook(excel365).sheets["Numerical"]
    assert sd.dynamic_arrays == {(2, 5): (2, 5, 6, 5), (2, 9): (2, 9, 6, 9),
                                 (2, 14): (2, 14, 2, 14)}
    assert not sd.array_formulas                   # none is a legacy array formula
    assert (3, 5) not in sd.constants and sd.cached[(3, 5)] == DT    # a spilled value
    assert sd.constants[(4, 14)] == "typed"        # not N2's: a typed cell


def test_a_spill_evaluates_once_and_reads_like_any_cell(excel365):
    ev = evaluate(read_workbook(excel365))
    times = [k * DT for k in range(5)]               # SEQUENCE: start + step * k
    assert [ev.get("Numerical", r, 5) for r in range(2, 7)] == times
    assert ev.get("Numerical", 2, 6) == times[1] * 2
    assert ev.get("Numerical", 2, 7) == math.fsum(times)
    assert ev.get("Numerical", 6, 6) == math.fsum(times)        # a plain range over a spill
    assert ev.get("Numerical", 2, 8) == DT * 2 + 1
    assert [ev.get("Numerical", r, 9) for r in range(2, 7)] == [t * 10 for t in times]
    assert ev.get("Numerical", 2, 10) == 1.0                    # XLOOKUP over two spills
    assert ev.get("Numerical", 2, 11) == "small"
    assert ev.get("Numerical", 2, 12) == 5.0
    assert ev.get("Numerical", 2, 13) == 4.0   # XMATCH: 3 * 0.05 is 0.15 to 15 digits
    assert ev.spills["Numerical"][(2, 5)] == (2, 5, 6, 5)


def test_a_spill_onto_a_typed_cell_is_spill_in_the_anchor(excel365):
    ev = evaluate(read_workbook(excel365))
    assert ev.get("Numerical", 2, 14) == XlErr("#SPILL!")
    assert ev.get("Numerical", 3, 14) is None          # spilled nothing
    assert ev.get("Numerical", 4, 14) == "typed"


def test_the_spill_is_the_arrays_size_not_the_stored_ref(tmp_path):
    """The file stored E2:E3, the array has 4 rows: E4 and E5 are spilled too."""
    rows = {2: [anchor("E2", "E2:E3", "_xlfn.SEQUENCE(4)", "1"), formula("F2", "SUM(E2:E9)")],
            3: [num("E3", 2.0)]}
    ev = evaluate(read_workbook(write_excel365(tmp_path / "grown.xlsx", rows)))
    assert [ev.get("Numerical", r, 5) for r in range(2, 6)] == [1.0, 2.0, 3.0, 4.0]
    assert ev.get("Numerical", 2, 6) == 10.0


def test_a_spill_read_before_its_anchor_is_computed_first(tmp_path):
    """A1 is evaluated before E2 (sheet order) and reads E4, a cell of E2's spill."""
    rows = {1: [formula("A1", "E4+1")], 2: [anchor("E2", "E2:E4", "_xlfn.SEQUENCE(3,1,10)")]}
    ev = evaluate(read_workbook(write_excel365(tmp_path / "early.xlsx", rows)))
    assert ev.get("Numerical", 1, 1) == 13.0


def test_without_the_metadata_an_array_formula_stays_legacy(tmp_path):
    # a legacy array formula over E2:E4 fills its range, whatever its result's size: the
    # value stored in E3 is its cached value, not a constant
    rows = {2: [anchor("E2", "E2:E4", "_xlfn.SEQUENCE(2)", "1")], 3: [num("E3", 2.0)]}
    wb = read_workbook(write_excel365(tmp_path / "cse.xlsx", rows, metadata=False))
    sd = wb.sheets["Numerical"]
    assert sd.fixed_arrays == {(2, 5)} and (3, 5) not in sd.constants
    ev = evaluate(wb)
    assert [ev.get("Numerical", r, 5) for r in (2, 3)] == [1.0, 2.0]
    assert ev.get("Numerical", 4, 5) == XlErr("#N/A")      # past the result's edge


# ------------------------------------------------------------------------------------------
# The functions, table-driven. Each row: formula, cells, expected, the documentation page.

SEQ = "https://support.microsoft.com/office/sequence-function-57467a98-57e0-4817-9f14-2eb78519ca90"
LET = "https://support.microsoft.com/office/let-function-34842dd8-b92b-4d3f-b325-b8b8f9908999"
XMATCH = "https://support.microsoft.com/office/xmatch-function-d966da31-7a6b-4a13-a1c6-5a33ed6a0312"
IFS = "https://support.microsoft.com/office/ifs-function-36329a26-37b2-467c-972b-4a39bd951d45"
XLOOKUP = "https://support.microsoft.com/office/xlookup-function-b7fd680e-6d10-43e6-84f9-88eae8bf5929"

CASES = [
    # SEQUENCE(rows, [columns], [start], [step]), row by row
    ("SUM(_xlfn.SEQUENCE(4))", {}, 10.0, SEQ),                      # 1+2+3+4
    ("SUM(_xlfn.SEQUENCE(2,3,3,2))", {}, 48.0, SEQ),                # 3 5 7 / 9 11 13
    ("INDEX(_xlfn.SEQUENCE(2,3,10,-1),2,3)", {}, 5.0, SEQ),         # 10 9 8 / 7 6 5
    ("_xlfn.SEQUENCE(3,1,10,5)", {}, 10.0, SEQ),                    # one cell: its first
    ("SUM(_xlfn.SEQUENCE(,3))", {}, 6.0, SEQ),                      # rows left out: 1
    ("_xlfn.SEQUENCE(0)", {}, XlErr("#CALC!"), SEQ),                # an empty array
    ("_xlfn.SEQUENCE(-1)", {}, XlErr("#VALUE!"), SEQ),
    # LET(name1, value1, ..., calculation)
    ("_xlfn.LET(_xlpm.x,1,_xlpm.x+1)", {}, 2.0, LET),
    ("_xlfn.LET(_xlpm.total,A1+A2,_xlpm.half,_xlpm.total/2,_xlpm.half*3)",
     {"A1": 4, "A2": 6}, 15.0, LET),
    ("_xlfn.LET(_xlpm.r,A1:A2,SUM(_xlpm.r))", {"A1": 4, "A2": 6}, 10.0, LET),
    # IFS and XLOOKUP as Excel writes them, _xlfn. and _xlfn._xlws. prefixes
    ('_xlfn.IFS(A1>89,"A",A1>79,"B",TRUE,"F")', {"A1": 85}, "B", IFS),
    ("_xlfn.IFS(A1>100,1)", {"A1": 85}, XlErr("#N/A"), IFS),        # no condition TRUE
    ("_xlfn.XLOOKUP(2,A1:A3,B1:B3)", {"A1": 1, "A2": 2, "A3": 3, "B1": "x", "B2": "y",
                                      "B3": "z"}, "y", XLOOKUP),
    ("_xlfn._xlws.XLOOKUP(9,A1:A3,B1:B3,\"none\")", {"A1": 1, "A2": 2, "A3": 3, "B1": "x",
                                                     "B2": "y", "B3": "z"}, "none", XLOOKUP),
    # XMATCH(lookup, array, [match_mode], [search_mode])
    ("_xlfn.XMATCH(3,A1:A4)", {"A1": 1, "A2": 3, "A3": 3, "A4": 5}, 2.0, XMATCH),
    ("_xlfn.XMATCH(3,A1:A4,0,-1)", {"A1": 1, "A2": 3, "A3": 3, "A4": 5}, 3.0, XMATCH),
    ("_xlfn.XMATCH(4,A1:A4,1)", {"A1": 1, "A2": 3, "A3": 3, "A4": 5}, 4.0, XMATCH),
    ("_xlfn.XMATCH(4,A1:A4,-1)", {"A1": 1, "A2": 3, "A3": 3, "A4": 5}, 2.0, XMATCH),
    ("_xlfn.XMATCH(9,A1:A4)", {"A1": 1, "A2": 3, "A3": 3, "A4": 5}, XlErr("#N/A"), XMATCH),
]


@pytest.mark.parametrize("formula, cells, expected, page", CASES)
def test_functions_as_excel_documents_them(formula, cells, expected, page):
    assert calc(formula, cells) == expected, page


def test_sequence_is_an_array_row_by_row():
    from rocketsheet.engine.functions.library import find
    seq = find("_xlfn.SEQUENCE").impl
    got = seq(2.0, 3.0, 10.0, -1.0)
    assert type(got) is Array and got.rows == [[10.0, 9.0, 8.0], [7.0, 6.0, 5.0]]   # SEQ


def test_let_in_a_column_that_reads_itself():
    """Cells of one shape share one compiled LET: each keeps its own values while the cell
    above it is computed on demand (1, 2, 4, 8, 16)."""
    cells = {"A1": 1}
    for r in range(2, 6):
        cells[f"A{r}"] = f"=_xlfn.LET(_xlpm.p,A{r - 1},_xlpm.q,_xlpm.p+0,_xlpm.q*2)"
    assert calc("A5", cells) == 16.0


def test_if_of_a_spill_is_element_by_element(tmp_path):
    rows = {2: [anchor("E2", "E2:E4", "_xlfn.SEQUENCE(3)", "1"),
                anchor("F2", "F2:F4", 'IF(_xlfn.ANCHORARRAY(E2)&gt;1,"big","small")', "small")]}
    ev = evaluate(read_workbook(write_excel365(tmp_path / "if.xlsx", rows)))
    assert [ev.get("Numerical", r, 6) for r in (2, 3, 4)] == ["small", "big", "big"]


def test_indirect_in_a_dynamic_array_is_its_range(tmp_path):
    """pycel's tests/fixtures/lookup.xlsx: =INDIRECT("D1:E2") anchored in A1 spills the range
    D1:E2 (INDIRECT takes its cell's context, so it is not applied element by element; that
    was a TypeError, exit 3). Excel's answer: each cell of A1:B2 the cell of D1:E2 at its
    place."""
    rows = {1: [anchor("A1", "A1:B2", 'INDIRECT("D1:E2")'), num("D1", 1.0),
                num("E1", 2.0)],
            2: [num("D2", 3.0), num("E2", 4.0)]}
    ev = evaluate(read_workbook(write_excel365(tmp_path / "ind.xlsx", rows)))
    assert [ev.get("Numerical", r, c) for r in (1, 2) for c in (1, 2)] == [1.0, 2.0, 3.0, 4.0]
