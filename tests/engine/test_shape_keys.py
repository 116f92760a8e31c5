"""The engine's shortcut for filled-down columns (a cell whose text is the one above with every
relative row one more shares its shape, without its key being computed) gives every cell the
shape number its own shape key gives it, and the same values."""

from __future__ import annotations

import random
from pathlib import Path

from rocketsheet.engine import evaluate
from rocketsheet.engine.shapes import shape_key
from rocketsheet.xlsx.reader import WorkbookData
from rocketsheet.xlsx.sheet import SheetData

#: column -> formula of row r: fill-downs, and texts built to look like one
COLUMNS = {
    2: lambda r: f"=A{r}*2+A{r - 1 if r > 1 else 1}",
    3: lambda r: f'=A{r}&"B{r}"&"C"&"{r}"',               # literals hold fake references
    4: lambda r: f"=$A$1+A{r}",
    5: lambda r: f"=A{r}+1" if r % 7 else f"=A{r}+2",       # a different constant now and then
    6: lambda r: f"=A{9999990 + r}",                         # rows past 7 digits stop being refs
    7: lambda r: f"=A0{r}" if r < 10 else f"=A{r}",          # leading zeros
    8: lambda r: f"=a{r}+A{r}",                              # lower case is no reference
    9: lambda r: "=1+1",                                     # no reference at all
    10: lambda r: f"=SUM(A$1:A{r})",
    11: lambda r: f"='Data sheet'!A{r}+A{r}",
    13: lambda r: f'=A{r}&"{{x}}{{}}"',                     # braces in the text
    14: lambda r: f'=A{r}*5%&"%d %s"',                       # per cent signs in the text
    15: lambda r: f"=A{r}+A{r}*A{r}-A{max(r - 1, 1)}",        # four relative rows
}
ROWS = [r for r in range(1, 60) if r not in (20, 21)]    # a gap in every column


def book() -> WorkbookData:
    s = SheetData("S", constants={(r, 1): float(r) for r in range(1, 70)})
    rng = random.Random(5)
    for r in ROWS:
        for c, make in COLUMNS.items():
            s.formulas[(r, c)] = make(r)
    for r in rng.sample(ROWS, 6):                      # a few hand-edited cells
        s.formulas[(r, 2)] = f"=A{r}*3"
    for r in reversed(ROWS):                           # a column stored bottom up, whose
        s.formulas[(r, 12)] = f"=A{r - 40}+1"          # top rows read "A-3": no reference
    s.max_row, s.max_col = max(ROWS), max(COLUMNS)
    data = SheetData("Data sheet", constants={(r, 1): float(-r) for r in range(1, 70)})
    return WorkbookData(Path("keys.xlsx"), {"S": s, "Data sheet": data}, {})


def test_shape_numbers_are_the_shape_keys():
    wb = book()
    ev = evaluate(wb, "fast")
    ids = ev.shape_keys["S"]
    formulas = wb.sheets["S"].formulas
    number_of_key: dict = {}
    key_of_number: dict = {}
    for (r, c), text in formulas.items():
        key = shape_key(text, r, c)
        n = ids[(r, c)]
        assert number_of_key.setdefault(key, n) == n, (r, c, text)
        assert key_of_number.setdefault(n, key) == key, (r, c, text)


def test_values_are_those_of_each_formula_alone():
    """Each cell's value as a one-cell workbook of its own formula gives it (the shortcut
    cannot hand a cell another cell's closure)."""
    wb = book()
    ev = evaluate(wb, "fast")
    consts = wb.sheets["S"].constants
    for (r, c), text in list(wb.sheets["S"].formulas.items())[::7]:
        one = SheetData("S", constants=dict(consts), formulas={(r, c): text})
        alone = evaluate(WorkbookData(Path("one.xlsx"), {"S": one, "Data sheet":
                                                         wb.sheets["Data sheet"]}, {}), "fast")
        assert repr(alone.get("S", r, c)) == repr(ev.get("S", r, c)), (r, c, text)
