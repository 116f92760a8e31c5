"""AGGREGATE, as a team writes its apogee with it (AGGREGATE(4, 6, H:H): the largest height,
error values left out) or the classic AGGREGATE(14, 6, range / (condition), 1): each
function number over the numbers of its references, options 4 (keep errors) and 6 (leave
errors out), the array form 14-19 with its k, and nested SUBTOTAL/AGGREGATE cells left out
under options 0-3. Stored as Excel stores it, with the ``_xlfn.`` prefix.

The expected values are computed here from the typed cells (plain Python's statistics);
the LibreOffice test checks the same cells against LibreOffice's own recalculation."""

from __future__ import annotations

import math
import statistics

from formulacheck import assert_cells, column_book, file_values, sheet_values
from lobatch import only, reads_the_run, recalculate_file

DATA = [3.0, 1.0, "x", 4.0, None, 1.0, 5.0]


def _book(path):
    wb, ws = column_book(DATA)
    ws["A8"] = "=1/0"
    ws["A9"] = "=SUBTOTAL(9,A1:A7)"
    cells = {"C1": "4,6,A1:A8", "C2": "4,4,A1:A8", "C3": "14,6,A1:A8,2", "C4": "9,6,A1:A8",
             "C5": "16,6,A1:A8,0.3", "C6": "13,6,A1:A8", "C7": "1,6,A1:A8",
             "C8": "14,6,A1:A7/(A1:A7>2),2", "C9": "19,6,A1:A7,1", "C10": "9,6,A1:A9",
             "C11": "9,3,A1:A9", "C12": "2,6,A1:A8", "C13": "7,6,A1:A8", "C14": "5,6,A1:A8",
             "C15": "12,6,A1:A8", "C16": "15,6,A1:A8,2", "C17": "17,6,A1:A8,3"}
    for ref, args in cells.items():
        ws[ref] = f"=_xlfn.AGGREGATE({args})"
    wb.save(path)
    return path


def _expected():
    xs = [v for v in DATA if isinstance(v, float)]
    s = sorted(xs)

    def pct(p):                                   # PERCENTILE.INC by its definition
        rank = p * (len(s) - 1)
        lo = math.floor(rank)
        return s[lo] + (rank - lo) * (s[min(lo + 1, len(s) - 1)] - s[lo])
    rank = 0.25 * (len(s) + 1) - 1                 # QUARTILE.EXC's first quartile
    q1_exc = s[math.floor(rank)] + (rank - math.floor(rank)) * (s[1] - s[0])
    return {"C1": max(xs), "C2": "#DIV/0!", "C3": s[-2], "C4": math.fsum(xs),
            "C5": pct(0.3), "C6": statistics.mode(xs), "C7": statistics.fmean(xs),
            "C8": sorted(x for x in xs if x > 2)[-2], "C9": q1_exc,
            "C10": 2 * math.fsum(xs), "C11": math.fsum(xs), "C12": float(len(xs)),
            "C13": statistics.stdev(xs), "C14": min(xs), "C15": statistics.median(xs),
            "C16": s[1], "C17": pct(0.75)}


def test_aggregate_by_function_number(tmp_path):
    assert_cells(file_values(_book(tmp_path / "a.xlsx"), "Log"), _expected())


recalculate_file("aggregate", _book, "a.xlsx")


@reads_the_run
def test_aggregate_agrees_with_libreoffice(recalculated):
    assert_cells(sheet_values(only(recalculated, "aggregate")[1], "Log"), _expected())
