"""engine.colruns: the readers, dependents and needed cells found a column run at a time are the
sets the per-cell walk of engine.readers finds (the independent calculation: every reader of
every cell, one at a time), on the paper key and on a sheet of every kind of reference a run can
hold."""

from __future__ import annotations

import random

import openpyxl
import pytest

from rocketsheet.engine.colruns import cells_of, column_runs, kept_cells
from rocketsheet.engine.core import evaluate
from rocketsheet.engine.program import Program
from rocketsheet.xlsx.reader import read_workbook


def _references(path):
    """Columns that each read another way: two rows up, the row below, a running range
    ($B$2:B row), a row-absolute cell (C$3), a range over 70 columns, a block of one shape
    cut by a cell of another, and a column read by a lookup."""
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "R"
    for r in range(1, 6):
        ws.cell(r, 1, float(r))
    for k in range(70):
        ws.cell(1, 10 + k, float(k))
    for r in range(2, 60):
        ws[f"B{r}"] = f"=A{r}" if r < 4 else f"=B{r - 2}+$A$1"
        ws[f"C{r}"] = f"=SUM($B$2:B{r})" if r != 30 else "=B30*2"
        ws[f"D{r}"] = f"=C$3+B{r}"
        ws[f"E{r}"] = f"=SUM($J$1:CA$1)+D{r}" if r % 7 else f"=D{r}"
        ws[f"F{r}"] = f"=G{r + 1}+1" if r < 59 else "=A2"
        ws[f"G{r}"] = f"=C{r}-A$2"
        ws[f"H{r}"] = f"=INDEX(C$2:C$59,{r - 1})+F{r}"
    wb.save(path)
    return path


@pytest.fixture(scope="module")
def programs(paper_key_file, tmp_path_factory):
    out = []
    for path in (paper_key_file,
                 _references(tmp_path_factory.mktemp("colruns") / "refs.xlsx")):
        wb = read_workbook(path)
        out.append((wb, Program(wb, evaluate(wb, "fast"))))
    return out


def test_every_formula_cell_is_in_one_run(programs):
    for wb, prog in programs:
        runs = column_runs(prog.cells)
        seen = [(run.sheet, r, run.col) for run in runs for r in range(run.top, run.bottom + 1)]
        assert len(seen) == len(set(seen)) == sum(len(cs) for cs in prog.cells.values())
        for sh, r, c in seen:
            assert (r, c) in prog.cells[sh]
    # a table column filled down is one run, not a run per cell
    assert len(column_runs(programs[0][1].cells)) < 0.2 * sum(
        len(cs) for cs in programs[0][1].cells.values())


def test_dependents_are_the_per_cell_walks(programs):
    rng = random.Random(7)
    for wb, prog in programs:
        who = prog._who
        constants = sorted((sh, r, c) for sh, sd in wb.sheets.items() for r, c in sd.constants)
        formulas = sorted((sh, r, c) for sh, cs in prog.cells.items() for r, c in cs)
        sources = [[x] for x in rng.sample(constants, min(60, len(constants)))] + \
            [rng.sample(formulas, 3) for _ in range(20)] + \
            [rng.sample(constants, min(8, len(constants))) for _ in range(5)]
        for cells in sources:
            assert who.dependents(cells) == who.dependents_by_cell(cells), cells
            assert who.readers(cells) == who.readers_by_cell(cells), cells
        for x in rng.sample(formulas, min(300, len(formulas))):
            assert who.readers([x]) == who.readers_by_cell([x]), x
        for sh, r, c in rng.sample(formulas, 20):       # a block of a column, as one
            block = [(sh, r + k, c) for k in range(-3, 40)]
            assert who.readers(block) == who.readers_by_cell(block), (sh, r, c)


def test_readers_less_cells_left_out_are_the_per_cell_walk_less_them(programs):
    rng = random.Random(5)
    kept = dropped = 0
    for wb, prog in programs:
        who = prog._who
        formulas = sorted((sh, r, c) for sh, cs in prog.cells.items() for r, c in cs)
        for _ in range(12):
            sh, r, c = rng.choice(formulas)
            block = [(sh, r + k, c) for k in range(-3, 40)]
            every = who.readers_by_cell(block)
            # blocks of rows of the readers' own columns, a few rows apart, and single cells
            mine = {(s2, r2 + k, c2) for s2, r2, c2 in rng.sample(sorted(every),
                                                                  min(6, len(every)))
                    for k in range(-rng.randrange(30), rng.randrange(30))}
            mine |= set(rng.sample(formulas, 20))
            got = prog.readers(block, prog.left_out(mine))
            assert got == every - mine, (sh, r, c)
            kept += len(got)
            dropped += len(every & mine)
    assert kept and dropped             # the cases both find readers and leave some out


def _needed_by_cell(prog, dirty, want) -> set:
    """The dirty cells a wanted cell needs, one cell at a time: from each wanted dirty cell
    back through what each cell reads, while it is dirty."""
    todo = [x for x in want if x in dirty]
    out = set(todo)
    while todo:
        for y in prog.reads(todo.pop()):
            if y in dirty and y not in out:
                out.add(y)
                todo.append(y)
    return out


def test_needed_is_the_per_cell_walk(programs):
    rng = random.Random(11)
    for wb, prog in programs:
        who, runs = prog._who, prog._who.run_index()
        constants = sorted((sh, r, c) for sh, sd in wb.sheets.items() for r, c in sd.constants)
        formulas = sorted((sh, r, c) for sh, cs in prog.cells.items() for r, c in cs)
        for _ in range(8):
            cells = rng.sample(constants, 2)
            want = rng.sample(formulas, max(1, len(formulas) // 50))
            dirty = who.dependents_by_cell(cells)
            assert cells_of(runs.needed(runs.dependents(cells), want)) == \
                _needed_by_cell(prog, dirty, want), cells


def test_rerun_of_the_reference_sheet_equals_a_fresh_evaluation(programs, tmp_path):
    """A re-run planned by runs computes what a fresh evaluation of the changed file does."""
    wb, prog = programs[-1]
    path = _references(tmp_path / "b.xlsx")
    book = openpyxl.load_workbook(path)
    book["R"]["A1"] = 2.5
    book.save(path)
    fresh = evaluate(read_workbook(path), "fast")
    want = [("R", r, c) for r in range(2, 60) for c in (5, 8)]
    new = prog.rerun({("R", 1, 1): 2.5}, want=want)
    for sh, r, c in want:
        assert new.get((sh, r, c)) == fresh.get(sh, r, c), (r, c)
    assert fresh.get("R", 40, 5) != prog.value(("R", 40, 5))


def test_kept_cells_are_those_of_the_kept_runs_in_the_books_order():
    """kept_cells against a walk of every cell: the cells of the runs kept, in the order of
    the book's dict; sid is a run's one shape id, None where its cells have several (one
    closure can serve two shapes: a defined name's, say) or none."""
    fa, fb = object(), object()
    cells = {"S": {}, "T": {}}
    ids = {"S": {}, "T": {}}
    for r in range(1, 9):                            # row by row, as a sheet is read
        cells["S"][(r, 1)] = (fa, r, 0)
        ids["S"][(r, 1)] = 0 if r != 5 else 7        # one closure, two shapes at row 5
        cells["S"][(r, 2)] = (fb, r, 0)
        ids["S"][(r, 2)] = 1
        if r % 3 == 0:
            cells["S"][(r, 3)] = (object(), 0, 0)    # a cell of its own, no shape id
    cells["T"][(1, 1)] = (fa, 0, 0)
    ids["T"][(1, 1)] = 0
    runs = column_runs(cells)

    def walk(keep, leave_out=()):
        by_run = {(run.sheet, r, run.col): run for run in runs
                  for r in range(run.top, run.bottom + 1)}
        out = []
        for sh, cs in cells.items():
            for (r, c) in cs:
                run = by_run[(sh, r, c)]
                got = {ids[sh].get((y, c)) for y in range(run.top, run.bottom + 1)}
                sid = got.pop() if len(got) == 1 else None
                if sh not in leave_out and keep(run, sid):
                    out.append((sh, r, c))
        return out
    for keep in (lambda run, sid: True, lambda run, sid: sid is None,
                 lambda run, sid: run.bottom == run.top, lambda run, sid: sid == 1,
                 lambda run, sid: run.col != 2):
        assert kept_cells(runs, cells, ids, keep) == walk(keep)
        assert kept_cells(runs, cells, ids, keep, {"T"}) == walk(keep, {"T"})
    # column A's run holds two shapes: no shape id; B's one
    assert kept_cells(runs, cells, ids, lambda run, sid: sid is None and run.col == 1) == \
        [("S", r, 1) for r in range(1, 9)]
