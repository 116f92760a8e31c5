"""Cells found by their values: the numbers typed anywhere (in a cell, or as a formula that
reads no cell), and the formula cells that hold a part's results on the assignment's inputs,
for the small parts to find a program whose form their finders do not know."""

from __future__ import annotations

from .report import is_num


def typed_numbers(program, report_sheets) -> list:
    """(cell, value) of every number typed outside ``report_sheets``: typed in the cell, or as
    a formula that reads no cell (=120.970993, =105.05*1)."""
    out = []
    for sheet, sd in program.wb.sheets.items():
        if sheet in report_sheets:
            continue
        out += [((sheet, r, c), v) for (r, c), v in sorted(sd.constants.items()) if is_num(v)]
        out += [((sheet, r, c), program.value((sheet, r, c)))
                for r, c in sorted(program.formula_cells(sheet))
                if is_num(program.value((sheet, r, c))) and not program.reads((sheet, r, c))]
    return out


#: a sheet of more formula cells than this is a table, not a small part's few results
SMALL_SHEET_CELLS = 20_000


def value_index(program, report_sheets) -> dict:
    """The formula cells outside ``report_sheets`` (and off sheets of more than
    SMALL_SHEET_CELLS formulas) that read other cells and hold a number, by that number to 6
    digits (made once per workbook)."""
    index: dict = {}
    for sheet in program.cells:
        if sheet in report_sheets or len(program.cells[sheet]) > SMALL_SHEET_CELLS:
            continue
        for r, c in sorted(program.formula_cells(sheet)):
            x = (sheet, r, c)
            v = program.value(x)
            if is_num(v) and v and program.reads(x):
                index.setdefault(float(f"{float(v):.6g}"), []).append(x)
    return index


def cells_by_value(program, index, sets, skip) -> dict:
    """{slot: cell} of the formula cells of ``index`` (value_index), outside ``skip``, that
    hold, to 1e-9, the results of one of ``sets`` ({slot: value}, the reference on one set of
    inputs): the set that finds the most. The caller finds the inputs by behaviour and runs
    the part on other inputs, so a cell that only equals a result on these inputs fails
    there."""
    best: dict = {}
    for want in sets:
        hits = {}
        for key, w in want.items():
            if is_num(w) and w:
                hits[key] = [x for x in index.get(float(f"{float(w):.6g}"), ())
                             if x not in skip and
                             abs(program.value(x) - w) <= 1e-9 * max(1.0, abs(w))]
        # the part's results sit together: on the sheet most of them are found on (a thrust
        # of 10.303 N is in many cells of a workbook, the Simplified's is on its sheet)
        count: dict = {}
        for xs in hits.values():
            for sheet in {x[0] for x in xs}:
                count[sheet] = count.get(sheet, 0) + 1
        home = max(count, key=count.get) if count else None
        out, used = {}, set()
        for key, xs in hits.items():
            for x in sorted(xs, key=lambda x: x[0] != home):
                if x not in used:
                    out[key] = x
                    used.add(x)
                    break
        if len(out) > len(best):
            best = out
    return best
