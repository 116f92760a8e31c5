"""The fused functions (engine.fuse) give exactly the closure tree's value, cell by cell.

Every workbook here is evaluated by the fast engine twice, with shapes fused and without,
and every formula cell must hold the same value: the same type, the same float to the last
bit, the same error code and origin cell. The grids put numbers, near-equal floats, text,
numeric text, blanks, booleans and typed errors under the arithmetic, so the fused path's
"not a float: ask the closures" exits are taken as well as its float path, and a test checks
that the fused path did run (a test that never fused would pass trivially).
"""

from __future__ import annotations

import math

import pytest
from openpyxl import Workbook
from openpyxl.workbook.defined_name import DefinedName

from excelgrid import excel_grid
from randomgrid import random_grids
from rocketsheet.engine import compile as engine_compile
from rocketsheet.engine import core, fuse
from rocketsheet.xlsx.reader import read_workbook


def _evaluate(path, fused: bool, monkeypatch):
    monkeypatch.setattr(engine_compile.Compiler, "fuse", fused)
    wb = read_workbook(path)
    return wb, core.evaluate(wb, "fast")


def _same(a, b) -> bool:
    if type(a) is not type(b):
        return False
    if type(a) is float:
        return a == b and math.copysign(1.0, a) == math.copysign(1.0, b) or \
            (a != a and b != b)
    if type(a) is core.XlErr:
        return (a.code, a.origin) == (b.code, b.origin)
    return a == b


@pytest.fixture(autouse=True)
def _fresh_factories(monkeypatch):
    """A process compiles at most fuse.MAX_FACTORIES fused shapes: a worker that ran many
    tests before these may have none left, so each starts from an empty cache."""
    monkeypatch.setattr(fuse, "FACTORIES", {})


def assert_fused_same(path, monkeypatch) -> int:
    """Both evaluations equal on every formula cell; the number of cells compared."""
    wb, slow = _evaluate(path, False, monkeypatch)
    _, fast = _evaluate(path, True, monkeypatch)
    n = 0
    for title, sheet in wb.sheets.items():
        for (r, c), text in sheet.formulas.items():
            a, b = slow.get(title, r, c), fast.get(title, r, c)
            assert _same(a, b), (title, r, c, text, a, b)
            n += 1
    assert slow.fallback_cells == fast.fallback_cells
    assert slow.external_refs == fast.external_refs
    return n


def _fused_cells(path) -> dict:
    """title -> {(r, c): whether its compiled function is a fused one}."""
    cells = core.evaluate_fast(read_workbook(path), fallback=True).compiled.cells
    return {t: {rc: fn.__code__.co_filename == "<fused formula>" for rc, (fn, _, _) in cs.items()}
            for t, cs in cells.items()}


@pytest.mark.slow
def test_random_grids_fused_equal_closures(tmp_path, monkeypatch):
    path = random_grids(tmp_path / "grids.xlsx", range(200, 260))
    assert assert_fused_same(path, monkeypatch) == 60 * 24
    assert sum(sum(cs.values()) for cs in _fused_cells(path).values()) > 300


def test_excel_semantics_grid_fused_equal_closures(tmp_path, monkeypatch):
    path, _ = excel_grid(tmp_path / "semantics.xlsx")
    assert assert_fused_same(path, monkeypatch) > 200


@pytest.mark.slow
def test_key_fused_equal_closures_and_fused(paper_key_file, monkeypatch):
    assert assert_fused_same(paper_key_file, monkeypatch) > 1000
    fused = _fused_cells(paper_key_file)
    table = fused["Numerical"]
    assert sum(table.values()) > 0.95 * len(table)      # the time-step table is fused


def _edge_book(path):
    """Arithmetic at its edges: sums that Excel snaps to 0, a division by 0, powers that
    fail, text and blank and boolean operands, IF on numbers and with text branches, names
    (workbook and sheet-scoped) and references to another sheet: every pair of values in
    columns A and B, each shape filled down all the rows."""
    wb = Workbook()
    ws = wb.active
    ws.title = "S"
    other = wb.create_sheet("O t")
    other["A1"] = 2.5
    other["A2"] = "7"
    values = [1.65, 1.6500000000000008, 0.1, 0.2, 0.30000000000000004, -0.3, 0, -8, "5",
              "x", None, True, False, "#DIV/0!", 1e308, -1e308, 3, 1e-300, 2.5, -0.0]
    pairs = [(a, b) for a in values for b in values]
    for r, (a, b) in enumerate(pairs, start=1):
        ws.cell(r, 1, a)
        ws.cell(r, 2, b)
    wb.defined_names["dt"] = DefinedName("dt", attr_text="'O t'!$A$1")
    local = DefinedName("k", attr_text="S!$B$3", localSheetId=0)
    ws.defined_names["k"] = local
    shapes = [
        "=A{r}+B{r}", "=A{r}-B{r}", "=A{r}*B{r}", "=A{r}/B{r}", "=A{r}^B{r}", "=-A{r}%",
        "=A{r}+B{r}-A{r}", "=(A{r}-B{r})*1E308*10", "=IF(A{r}>B{r},A{r},\"no\")",
        "=IF(A{r}-B{r},1,)", "=IF(A{r}<=B{r},A{r}*2,B{r}/0)", "=2*IF(A{r}<>B{r},A{r},B{r})",
        "=A{r}*dt+k", "='O t'!A1*A{r}+'O t'!A2", "=SQRT(A{r})+ABS(B{r})", "=ROUND(A{r},1)",
        "=POWER(A{r},2)-EXP(B{r})", "=ATAN2(A{r},B{r})", "=A{r}=B{r}", "=A{r}>=1.65",
        "=A{r}<B{r}", "=A{r}<=B{r}", "=A{r}>B{r}", "=A{r}>=B{r}", "=A{r}<>B{r}",
        "=IF(A{r}<B{r},A{r}-B{r},B{r}-A{r})", "=MAX(A{r}*2,B{r})", "=MIN(A{r},B{r},1)",
        "=SUM(A{r},B{r}-1)+AVERAGE(B{r},A{r})",
        "=C{p}+D{r}*0.5", "=E{p}+1", "=+A{r}", "=A{r}",
    ]
    for r in range(1, len(pairs) + 1):
        p = max(r - 1, 1)
        for j, s in enumerate(shapes):
            ws.cell(r, 3 + j, s.format(r=r, p=p))
    wb.save(path)
    return path


@pytest.mark.slow
def test_edge_cases_fused_equal_closures(tmp_path, monkeypatch):
    path = _edge_book(tmp_path / "edges.xlsx")
    assert assert_fused_same(path, monkeypatch) == 400 * 33
    fused = _fused_cells(path)["S"]
    assert all(fused[(r, 3)] for r in range(2, 401))      # =A+B is fused
    assert fused[(5, 15)]                                  # names and another sheet
    assert fused[(5, 16)]


def test_factory_limit_leaves_closures(tmp_path, monkeypatch):
    """Past MAX_FACTORIES distinct structures, shapes stay closures and are still right."""
    monkeypatch.setattr(fuse, "FACTORIES", {})
    monkeypatch.setattr(fuse, "MAX_FACTORIES", 3)
    path = random_grids(tmp_path / "grids.xlsx", range(300, 310))
    assert assert_fused_same(path, monkeypatch) == 10 * 24
    assert len(fuse.FACTORIES) == 3


@pytest.mark.parametrize("text", ["=A1&B1", "=SUM(A1:A3)", "=IFERROR(A1/B1,0)",
                                  "=INDIRECT(\"A1\")", "=A1:A3", "=" + "+".join(["A1"] * 60),
                                  "=TEXT(A1,\"0.0\")", "=INDEX(A1:A3,1)", "=CELL(\"row\",A1)",
                                  "=OFFSET(A1,0,1)*2", "=ROUND(A1,1)&\"x\""])
def test_not_fused(tmp_path, text):
    wb = Workbook()
    ws = wb.active
    ws["A1"], ws["B1"], ws["C1"] = 1, 2, text
    wb.save(tmp_path / "one.xlsx")
    assert _fused_cells(tmp_path / "one.xlsx")["Sheet"][(1, 3)] is False
