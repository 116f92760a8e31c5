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
