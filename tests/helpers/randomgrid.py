"""Seeded random formula grids for the differential test of the two engines."""

from __future__ import annotations

import random
from pathlib import Path

from openpyxl import Workbook

UNARY = ["ABS", "SIGN", "SQRT", "TANH", "COSH", "LN", "ATAN", "EXP"]
AGG = ["MAX", "MIN", "SUM", "AVERAGE", "STDEV", "COUNT"]
OPS = ["+", "-", "*", "/", "<", "<=", "=", "<>", ">", ">="]


def _const(rng: random.Random, booleans: bool = True):
    k = rng.random()
    if k < 0.55:
        return round(rng.uniform(-50, 50), rng.choice([0, 1, 3, 6]))
    if k < 0.65:
        return rng.choice([0, 1, 2, 0.5, 1.65, 0.05])
    if k < 0.72:
        return None                                  # an empty cell
    if k < 0.80:
        return rng.choice(["x", "abc"])
    if k < 0.88:
        return rng.choice([True, False]) if booleans else rng.choice([2.5, -1.0])
    return rng.choice(["#N/A", "#DIV/0!", "#VALUE!"])   # typed error values


def _ref(rng, rows, cols, before):
    if before and rng.random() < 0.4:
        return rng.choice(before)
    return f"{chr(65 + rng.randrange(cols))}{1 + rng.randrange(rows)}"


def _expr(rng, depth, rows, cols, before):
    if depth <= 0 or rng.random() < 0.25:
        k = rng.random()
        if k < 0.65:
            return _ref(rng, rows, cols, before)
        if k < 0.9:
            return repr(round(rng.uniform(-5, 5), rng.choice([0, 2])))
        return rng.choice(["PI()", "TRUE", "FALSE", '"x"'] if BOOLEANS[0] else ["PI()", '"x"'])
    k = rng.random()
    sub = lambda: _expr(rng, depth - 1, rows, cols, before)  # noqa: E731
    if k < 0.35:
        ops = OPS if BOOLEANS[0] else OPS[:4]
        return f"({sub()}{rng.choice(ops)}{sub()})"
    if k < 0.4:
        return f"-{sub()}"
    if k < 0.45:
        return f"((ABS({sub()})+1)^{rng.choice(['0.5', '2', '3', '-1'])})"
    if k < 0.6:
        return f"{rng.choice(UNARY)}({sub()})"
    if k < 0.72:
        col = chr(65 + rng.randrange(cols))
        a, b = sorted(rng.sample(range(1, rows + 1), 2))
        extra = f",{_ref(rng, rows, cols, before)}" if rng.random() < 0.3 else ""
        return f"{rng.choice(AGG)}({col}{a}:{col}{b}{extra})"
    if k < 0.85:
        return f"IF({sub()},{sub()},{sub()})"
    if k < 0.92:
        return f"ROUND({sub()},{rng.choice([0, 1, 2])})"
    col = rng.randrange(cols)
    filled = [r for r in range(1, rows + 1) if (r, col + 1) in FILLED]
    look = f"{chr(65 + col)}{rng.choice(filled)}" if filled else "1"
    c = chr(65 + col)
    return f"INDEX({c}1:{c}{rows},MATCH({look},{c}1:{c}{rows},0))"


FILLED: set = set()
BOOLEANS = [True]


def random_grid(path: Path, seed: int, rows: int = 8, cols: int = 4, n_formulas: int = 24,
                booleans: bool = True) -> Path:
    """A grid of constants (numbers, empty cells, text, booleans, typed errors) and formulas
    over them and over earlier formulas.

    Left out, because formulas.ExcelModel departs there from Excel and LibreOffice (which the
    fast engine follows): numeric text inside ranges (formulas counts it), a negative number
    to a fractional power (formulas returns a complex number), 0^0, "--x" of a boolean, and
    MATCH of an empty cell. ``booleans=False`` leaves out TRUE, FALSE and the comparison
    operators, whose results LibreOffice treats as the numbers 1 and 0 (Excel and formulas
    keep booleans a separate type, so TRUE > 5 is TRUE there and FALSE in LibreOffice)."""
    wb = Workbook()
    ws = wb.active
    ws.title = "Grid"
    _fill(ws, seed, rows, cols, n_formulas, booleans)
    wb.save(path)
    return path


def random_grids(path: Path, seeds, **kw) -> Path:
    """Many grids in one workbook, one sheet per seed (one load for formulas.ExcelModel)."""
    wb = Workbook()
    wb.remove(wb.active)
    for seed in seeds:
        _fill(wb.create_sheet(f"Grid{seed}"), seed, **kw)
    wb.save(path)
    return path


def _fill(ws, seed, rows=8, cols=4, n_formulas=24, booleans=True):
    rng = random.Random(seed)
    FILLED.clear()
    BOOLEANS[0] = booleans
    for r in range(1, rows + 1):
        for c in range(cols):
            v = _const(rng, booleans)
            if v is not None:
                ws.cell(r, c + 1, v)
                FILLED.add((r, c + 1))
    before: list[str] = []
    for i in range(n_formulas):
        col = chr(65 + cols + i // rows)
        ref = f"{col}{1 + i % rows}"
        ws[ref] = "=" + _expr(rng, 3, rows, cols, before)
        before.append(ref)
