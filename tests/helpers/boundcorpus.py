"""Workbooks that made an engine path run past its bound (each once took more than 30 s, or
gigabytes, where the bound is 15 s), generated on demand. Each maker writes one file into a
folder and returns (path, {cell: the value Excel gives, worked out here independently})."""

from __future__ import annotations

from pathlib import Path

from openpyxl import Workbook
from openpyxl.workbook.defined_name import DefinedName

#: A wildcard pattern that backtracks in a regular expression: 100 of "*a", then "b".
BACKTRACKING = "*a" * 100 + "b"


def _save(wb, path: Path) -> Path:
    wb.save(path)
    return path


def wildcard(d: Path):
    """COUNTIF, SUMIF, MATCH and SEARCH with a pattern that never matches 200 a's."""
    wb = Workbook()
    ws = wb.active
    ws.title = "W"
    for r in range(1, 21):
        ws.cell(r, 1, "a" * 200)
        ws.cell(r, 2, r)
    ws["C1"] = f'=COUNTIF(A1:A20,"{BACKTRACKING}")'
    ws["C2"] = f'=SUMIF(A1:A20,"{BACKTRACKING}",B1:B20)'
    ws["C3"] = f'=ISNA(MATCH("{BACKTRACKING}",A1:A20,0))'
    ws["C4"] = f'=ISERROR(SEARCH("{BACKTRACKING}",A1))'
    ws["C5"] = f'=COUNTIF(A1:A20,"{"*a" * 100}")'          # every cell matches
    return _save(wb, d / "wildcard.xlsx"), {"C1": 0, "C2": 0, "C3": True, "C4": True,
                                             "C5": 20}


def doubling_names(d: Path, depth: int = 59):
    """step0 = N!$A$1, step_k = step_{k-1} + step_{k-1}: step59 is 2**59 times A1."""
    wb = Workbook()
    ws = wb.active
    ws.title = "N"
    ws["A1"] = 1
    wb.defined_names["step0"] = DefinedName("step0", attr_text="N!$A$1")
    for k in range(1, depth + 1):
        wb.defined_names[f"step{k}"] = DefinedName(f"step{k}",
                                                   attr_text=f"step{k - 1}+step{k - 1}")
    ws["B1"] = f"=step{depth}"
    ws["B2"] = f"=step{depth}/step{depth - 1}"
    return _save(wb, d / "names.xlsx"), {"B1": float(2 ** depth), "B2": 2}


def whole_columns(d: Path):
    """Three SUMPRODUCT(A:A,B:B) cells over 10 rows: 1*2 + 2*4 + ... + 10*20."""
    wb = Workbook()
    ws = wb.active
    ws.title = "C"
    for r in range(1, 11):
        ws.cell(r, 1, r)
        ws.cell(r, 2, 2 * r)
    for r in range(1, 4):
        ws.cell(r, 4, "=SUMPRODUCT(A:A,B:B)")
    ws["E1"] = "=SUMPRODUCT((A:A>5)*B:B)"
    total = sum(r * 2 * r for r in range(1, 11))
    return _save(wb, d / "columns.xlsx"), {"D1": total, "D2": total, "D3": total,
                                           "E1": sum(2 * r for r in range(6, 11))}


def whole_sheet_countif(d: Path):
    """COUNTIF of blanks over a whole column and a whole sheet of 10 numbers."""
    wb = Workbook()
    ws = wb.active
    ws.title = "S"
    data = wb.create_sheet("D")
    for r in range(1, 11):
        data.cell(r, 1, r)
    ws["B1"] = '=COUNTIF(D!A:A,"")'
    ws["B2"] = '=COUNTIF(D!1:1048576,"=")'
    ws["B3"] = '=SUMIF(D!A:A,"",D!A:A)'
    ws["B4"] = '=SUMIF(D!B:B,"",D!A:A)'
    return _save(wb, d / "wholesheet.xlsx"), {"B1": 1_048_576 - 10,
                                               "B2": 1_048_576 * 16_384 - 10, "B3": 0,
                                               "B4": sum(range(1, 11))}


ALL = {"wildcard": wildcard, "names": doubling_names, "columns": whole_columns,
       "wholesheet": whole_sheet_countif}
