"""Differential test: `rocketsheet calc --json` against LibreOffice's own recalculation.

One generated workbook (tests/helpers/excelgrid.py: about 740 formulas using every implemented
function over numbers, near-equal floats, text, blanks, typed errors, ranges, reversed and
whole-column ranges, a workbook name and sheet-scoped names) is recalculated by LibreOffice
(forced recalculation, one soffice run) and by `calc`. Every cell must be equal within 1e-12
relative, or the same error, except the documented differences below (README, "Where
LibreOffice and Excel differ"), each checked to be exactly that difference.
"""

from __future__ import annotations

import json
import re

import pytest

from conftest import run_cli
from excelgrid import excel_grid
from lobatch import reads_the_run, recalculate

#: LibreOffice exports its "invalid argument" and "no such cell" errors as #VALUE!; Excel
#: (and the fast engine) say #NUM! (LN(-3), LARGE(r, 0)) or #REF! (INDEX past the range,
#: VLOOKUP past the table, OFFSET before row 1).
EXPORTED_AS_VALUE = {"#NUM!": ("LN", "LOG10", "LOG", "LARGE", "SMALL"),
                     "#REF!": ("INDEX", "VLOOKUP", "HLOOKUP", "OFFSET")}

#: Formulas where LibreOffice departs from Excel's documented behaviour: (ours, LibreOffice).
DOCUMENTED = {
    # Excel's SUM documentation: =SUM("3", 2, TRUE) is 6 (typed text and logical values
    # count); LibreOffice gives #VALUE!.
    'SUM(D!A1:A15,"3",TRUE)': (12463.12801, "#VALUE!"),
    'AVERAGE(D!A3:A7,"2.5")': (0.6, "#VALUE!"),
    # Excel writes 1.23456789012346E+16; LibreOffice three exponent digits.
    '12345678901234567&""': ("1.23456789012346E+16", "1.23456789012346E+016"),
}


def _same(ours, lo) -> bool:
    if isinstance(lo, bool) or isinstance(ours, bool):
        # LibreOffice holds TRUE and FALSE as 1 and 0
        if isinstance(lo, str) or isinstance(ours, str):
            return lo == ours
        return float(lo or 0) == float(ours or 0)
    if isinstance(lo, (int, float)) and isinstance(ours, (int, float)):
        return lo == ours or abs(lo - ours) <= 1e-12 * max(abs(lo), abs(ours))
    if lo is None:
        return ours in ("", None)
    return lo == ours


#: the grid's (sheet, cell, formula), as excel_grid wrote it for the LibreOffice run
GRID: dict = {}


@recalculate("excel_grid")
def _for_libreoffice(folder):
    path, GRID["cells"] = excel_grid(folder / "grid.xlsx")
    return path


@reads_the_run
def test_calc_agrees_with_libreoffice(recalculated):
    from openpyxl import load_workbook
    [(path, theirs)] = recalculated["excel_grid"]
    cells = GRID["cells"]
    lo_book = load_workbook(theirs, data_only=True)
    r = run_cli("calc", str(path), "--json")
    assert r.returncode == 0, r.stderr
    ours = json.loads(r.stdout)
    assert len(ours) == len(cells) > 700
    differences, checked = [], 0
    for sheet, ref, formula in cells:
        mine, lo = ours[f"{sheet}!{ref}"], lo_book[sheet][ref].value
        checked += 1
        if formula in DOCUMENTED:
            assert (mine, lo) == DOCUMENTED[formula], (formula, mine, lo)
            continue
        if _same(mine, lo):
            continue
        func = re.match(r"([A-Z0-9.]+)\(", formula)
        if lo == "#VALUE!" and mine in EXPORTED_AS_VALUE and func and \
                func.group(1) in EXPORTED_AS_VALUE[mine]:
            continue
        differences.append((sheet, ref, formula, mine, lo))
    assert not differences, "\n".join(map(str, differences[:30]))
    assert checked == len(cells)
    # and the grid really holds the cases: the trap, blanks, errors, names
    where = {f: f"{s}!{c}" for s, c, f in cells}
    assert ours[where["D!A1-D!A2"]] == 0 and ours[where["IF(D!A1-D!A2>=0,1,2)"]] == 1
    local = where["Local+1"]           # Calc's own Local is D!A12 (2.5), Calc2's D!A13 (100)
    assert ours[local] == (3.5 if local.startswith("Calc!") else 101)
    assert ours[where["Rate*2"]] == 24691.356
    assert ours[where["SUM(D!A2:A1)"]] == 1.65 + 1.6500000000000008
