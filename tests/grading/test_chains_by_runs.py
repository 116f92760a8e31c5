"""grading.chains.find_chains takes a sheet a column run at a time: the runs of shapes that
add to no cell are passed over whole, and the chains come in the order the sheet's cells were
read, row by row as a spreadsheet writes them or in any other order a file has them in.

The sheet: a time, a speed and a height column, each the cell above plus something (three
recurrences), beside a column that adds to nothing (twice the speed) and a running total
across each row (a cell plus another of its row, two cells long: no table's)."""

from __future__ import annotations

from openpyxl import Workbook

from rocketsheet.engine.core import evaluate
from rocketsheet.engine.program import Program
from rocketsheet.grading.chains import find_chains
from rocketsheet.xlsx.reader import read_workbook

FIRST, LAST = 2, 40
SHEET = "Numerical"


def _program(tmp_path):
    wb = Workbook()
    ws = wb.active
    ws.title = SHEET
    ws["G1"] = 0.01                                  # dt (s)
    ws["A2"] = ws["B2"] = ws["C2"] = 0
    for r in range(FIRST + 1, LAST + 1):
        ws[f"A{r}"] = f"=A{r - 1}+$G$1"              # time
        ws[f"B{r}"] = f"=B{r - 1}+9.81*$G$1"         # speed
        ws[f"C{r}"] = f"=C{r - 1}+B{r}*$G$1"         # height
        ws[f"D{r}"] = f"=2*B{r}"                     # reads the speed, adds to nothing
        ws[f"E{r}"] = f"=D{r}+1"                     # D + 1: a chain of two cells
    path = tmp_path / "chains.xlsx"
    wb.save(path)
    book = read_workbook(path)
    return Program(book, evaluate(book, "fast"))


def _column(col: int) -> list:
    return [(SHEET, r, col) for r in range(FIRST, LAST + 1)]


def test_the_three_recurrences_in_row_order(tmp_path):
    chains = find_chains(_program(tmp_path))
    # column A, B, C: their second cells A3, B3, C3 are met in this order, row by row
    assert [cells for cells, _ in chains] == [_column(1), _column(2), _column(3)]
    for cells, incs in chains:
        assert incs[0] is None and all(x is not None for x in incs[1:])
        assert len(incs) == len(cells) == LAST - FIRST + 1


def test_cells_read_bottom_up_give_the_chains_in_that_order(tmp_path):
    program = _program(tmp_path)
    cs = program.cells[SHEET]
    items = list(cs.items())
    cs.clear()
    cs.update(reversed(items))      # as a file whose rows are written last row first
    chains = find_chains(program)
    # the same recurrences; the first cell met that adds to a seed is C3, then B3, then A3
    assert [cells for cells, _ in chains] == [_column(3), _column(2), _column(1)]

