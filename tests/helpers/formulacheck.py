"""One formula evaluated by the fast engine on a sheet of given cells, and the comparison the
function tables use (an error by its code, a float within 1e-12, anything else equal and of the
same type)."""

from __future__ import annotations

import math
from pathlib import Path

from rocketsheet.engine import evaluate_fast
from rocketsheet.engine.address import parse_ref
from rocketsheet.engine.values import XlErr
from rocketsheet.xlsx.reader import WorkbookData
from rocketsheet.xlsx.sheet import SheetData

E = XlErr  # expected error: E("#DIV/0!")


def calc(formula: str, cells: dict | None = None, names: dict | None = None,
         local: dict | None = None):
    """Evaluate one formula in S!Z100 over ``cells`` ({"A1": value, "B2": "=formula"})."""
    sd = SheetData("S")
    for ref, v in (cells or {}).items():
        key = parse_ref(ref)
        if isinstance(v, str) and v.startswith("="):
            sd.formulas[key] = v
        elif isinstance(v, str) and v.startswith("#"):
            sd.constants[key] = XlErr(v)
        else:
            sd.constants[key] = float(v) if isinstance(v, int) and not isinstance(v, bool) else v
    sd.formulas[(100, 26)] = "=" + formula
    wb = WorkbookData(Path("unit.xlsx"), {"S": sd, "T": SheetData("T")}, dict(names or {}),
                      local_names=dict(local or {}))
    ev = evaluate_fast(wb)
    return ev.get("S", 100, 26)


def check(formula, cells, expected):
    got = calc(formula, cells)
    if isinstance(expected, XlErr):
        assert isinstance(got, XlErr) and got.code == expected.code, (formula, got)
    elif isinstance(expected, float) and not isinstance(expected, bool):
        assert isinstance(got, float) and (got == expected or math.isclose(
            got, expected, rel_tol=1e-12, abs_tol=1e-15)), (formula, got, expected)
    else:
        assert got == expected and type(got) is type(expected), (formula, got, expected)


def column_book(data: list, title: str = "Log"):
    """(workbook, its one sheet ``title``) with ``data`` typed down column A from A1, a
    None left blank: the typed cells a function table's formulas read."""
    from openpyxl import Workbook
    wb = Workbook()
    ws = wb.active
    ws.title = title
    for i, v in enumerate(data, start=1):
        if v is not None:
            ws.cell(i, 1, v)
    return wb, ws


def file_values(path: Path, sheet: str) -> dict:
    """{"A1": value} of every formula cell of ``sheet``, as `calc --json` prints them."""
    import json

    from conftest import run_cli
    r = run_cli("calc", str(path), "--json", "--engine", "fast")
    assert r.returncode == 0, r.stderr
    return {k.split("!", 1)[1]: v for k, v in json.loads(r.stdout).items()
            if k.startswith(sheet + "!")}


def sheet_values(path: Path, sheet: str) -> dict:
    """{"A1": value} of ``sheet`` as a file LibreOffice recalculated holds it."""
    from openpyxl import load_workbook
    ws = load_workbook(path, data_only=True)[sheet]
    return {c.coordinate: c.value for row in ws.iter_rows() for c in row}


def assert_cells(got: dict, expected: dict) -> None:
    """Each expected cell: an error text equal, a number within 1e-12 relative."""
    for ref, want in expected.items():
        v = got.get(ref)
        ok = v == want if isinstance(want, str) else (
            isinstance(v, (int, float)) and math.isclose(v, want, rel_tol=1e-12))
        assert ok, (ref, v, want)
