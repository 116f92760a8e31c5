"""engine.program: a workbook as a program, and its re-evaluation on other inputs.

Each re-evaluation is held to a fresh evaluation of the same workbook with the input typed in
(an independent run of the engine from the file), and the workbook's own values must be left
as they were."""

from __future__ import annotations

import openpyxl

from rocketsheet.engine.core import evaluate
from rocketsheet.engine.program import Program
from rocketsheet.xlsx.reader import read_workbook


def _table(path, dt=0.05, cd=0.95, rows=60):
    """A small numerical table: V(n) = V(n-1) + a dt, H(n) = H(n-1) + V dt, apogee = MAX."""
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "T"
    for r, v in enumerate((0.246, 0.225, 0.0020428, 1.22, 9.81, cd, dt, 17.0, 1.65), start=1):
        ws.cell(r, 2, v)
    ws["B10"] = "=B8/B9"
    ws["E1"] = f"=MAX(G12:G{11 + rows})"
    for k in range(rows):
        r = 12 + k
        ws[f"A{r}"] = 0 if k == 0 else f"=A{r - 1}+$B$7"
        ws[f"B{r}"] = f"=IF(A{r}<=$B$9,$B$10,0)"
        ws[f"C{r}"] = 0 if k == 0 else f"=-0.5*$B$6*$B$4*$B$3*F{r - 1}^2"
        ws[f"D{r}"] = f"=B{r}-IF(B{r}>0,$B$1,$B$2)*$B$5+C{r}"
        ws[f"E{r}"] = f"=D{r}/IF(B{r}>0,$B$1,$B$2)"
        ws[f"F{r}"] = 0 if k == 0 else f"=F{r - 1}+E{r}*$B$7"
        ws[f"G{r}"] = 0 if k == 0 else f"=G{r - 1}+F{r}*$B$7"
    wb.save(path)
    return path


def test_rerun_equals_a_fresh_evaluation_and_leaves_the_values(tmp_path):
    wb = read_workbook(_table(tmp_path / "a.xlsx"))
    ev = evaluate(wb, "fast")
    prog = Program(wb, ev)
    before = {t: dict(v) for t, v in ev.values.items()}
    new = prog.rerun({("T", 6, 2): 1.1})              # Cd 0.95 -> 1.1
    fresh = evaluate(read_workbook(_table(tmp_path / "b.xlsx", cd=1.1)), "fast")
    for r in range(12, 72):
        for c in range(1, 8):
            assert new.get(("T", r, c)) == fresh.get("T", r, c), (r, c)
    assert new.get(("T", 1, 5)) == fresh.get("T", 1, 5) != ev.get("T", 1, 5)
    assert {t: dict(v) for t, v in ev.values.items()} == before     # the file's own values
    # only what depends on Cd was computed again: not the time or the thrust column
    assert not new.changed(("T", 30, 1)) and not new.changed(("T", 30, 2))
    assert new.changed(("T", 30, 3)) and new.changed(("T", 30, 7))


def test_forced_cells_and_wanted_cells(tmp_path):
    wb = read_workbook(_table(tmp_path / "a.xlsx"))
    ev = evaluate(wb, "fast")
    prog = Program(wb, ev)
    # the speed of row 20 held at 10 m/s: row 21's drag reads it
    v = prog.rerun({}, {("T", 20, 6): 10.0})
    assert v.get(("T", 21, 3)) == -0.5 * 0.95 * 1.22 * 0.0020428 * 10.0 ** 2
    assert v.get(("T", 19, 6)) == ev.get("T", 19, 6)
    # with want, only the precedents of the wanted cell are computed
    w = prog.rerun({("T", 7, 2): 0.1}, want=[("T", 15, 1)])
    assert w.get(("T", 15, 1)) == 0.1 * 3 and not w.changed(("T", 15, 7))


def test_dependents_reads_and_trees(tmp_path):
    wb = read_workbook(_table(tmp_path / "a.xlsx"))
    ev = evaluate(wb, "fast")
    prog = Program(wb, ev)
    deps = prog.dependents([("T", 9, 2)])               # the burn time
    assert ("T", 10, 2) in deps and ("T", 40, 2) in deps and ("T", 1, 5) in deps
    assert ("T", 40, 1) not in deps                      # the time does not read it
    assert set(prog.reads(("T", 1, 5))) >= {("T", 12, 7), ("T", 71, 7)}
    assert ("T", 1, 5) in prog.readers([("T", 50, 7)])
    # one parse per shape, references moved to each cell's own row
    t = prog.tree(("T", 40, 6))
    assert t[0] == "op" and t[2][1:4] == ("T", 39, 6)


def test_rerun_through_a_defined_name(tmp_path):
    """A constant reached through a defined name (a Constants sheet's way): the compiled name
    keeps its value for one cell of one evaluation only, never into the next run."""
    from openpyxl.workbook.defined_name import DefinedName
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "K"
    ws["A1"] = 2.0
    ws["B1"] = "=Mass*Mass+Mass"
    wb.defined_names["Mass"] = DefinedName("Mass", attr_text="K!$A$1")
    wb.save(tmp_path / "n.xlsx")
    book = read_workbook(tmp_path / "n.xlsx")
    ev = evaluate(book, "fast")
    prog = Program(book, ev)
    assert ev.get("K", 1, 2) == 6.0
    assert prog.rerun({("K", 1, 1): 3.0}).get(("K", 1, 2)) == 12.0
    assert prog.rerun({("K", 1, 1): 4.0}).get(("K", 1, 2)) == 20.0
    assert ev.get("K", 1, 2) == 6.0


def test_rerun_through_a_dynamic_array(tmp_path):
    """An Excel 365 time column =SEQUENCE(5,1,0,dt) read by ordinary formulas and by E2#:
    changing dt spills new times, their readers follow, and the file's own spill is kept."""
    from excel365 import anchor, formula, num, write_excel365
    rows = {1: [num("B1", 0.05)],
            2: [anchor("E2", "E2:E6", "_xlfn.SEQUENCE(5,1,0,B1)"), formula("F2", "E4*2"),
                formula("G2", "SUM(_xlfn.ANCHORARRAY(E2))"), formula("H2", "MAX(E2:E6)")]}
    book = read_workbook(write_excel365(tmp_path / "s.xlsx", rows))
    ev = evaluate(book, "fast")
    prog = Program(book, ev)
    assert prog.dependents([("Numerical", 1, 2)]) >= {("Numerical", 2, c) for c in (5, 6, 7, 8)}
    assert ("Numerical", 2, 5) in prog.precedents([("Numerical", 2, 6)])   # E4 is E2's
    new = prog.rerun({("Numerical", 1, 2): 0.1})
    assert new.get(("Numerical", 4, 5)) == 0.1 * 2 and new.get(("Numerical", 2, 6)) == 0.4
    assert new.get(("Numerical", 2, 7)) == sum(k * 0.1 for k in range(5))
    assert new.get(("Numerical", 2, 8)) == 0.1 * 4
    assert ev.get("Numerical", 4, 5) == 0.05 * 2 and ev.get("Numerical", 2, 6) == 0.2
    again = prog.rerun({("Numerical", 1, 2): 0.2})
    assert again.get(("Numerical", 2, 8)) == 0.2 * 4


def _blank_past_the_top(path, v0):
    """A coasting table that shows "" past its top (a team's IF(..., "", ...) guard), with
    its summary cells above it, the height's first: the first evaluation reaches each row's
    height before its speed and acceleration, and the guard reads neither past the top."""
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "T"
    ws["B1"] = v0
    ws["D1"], ws["D2"], ws["D3"] = "=MAX(G5:G30)", "=MAX(F5:F30)", "=MIN(E5:E30)"
    ws["E5"], ws["F5"], ws["G5"] = -1, "=$B$1", 0
    for r in range(6, 31):
        p = r - 1
        ws[f"E{r}"] = f'=IF(G{p}="","",-1)'
        ws[f"F{r}"] = f'=IF(G{p}="","",IF(F{p}<0,"",F{p}+E{r}))'
        ws[f"G{r}"] = f'=IF(G{p}="","",IF(F{p}<0,"",G{p}+F{r}))'
    wb.save(path)
    return path


def test_rerun_computes_rows_a_guard_left_blank(tmp_path):
    """On a higher start the rows past the first top are computed: the cells each needs come
    before it in the re-run, though the first evaluation reached them after it."""
    wb = read_workbook(_blank_past_the_top(tmp_path / "a.xlsx", 3))
    prog = Program(wb, evaluate(wb, "fast"))
    heights = [("T", r, 7) for r in range(5, 31)]
    new = prog.rerun({("T", 1, 2): 6.0}, want=heights + [("T", 1, 4)])
    # the table by hand: V(n) = V(n-1) - 1, H(n) = H(n-1) + V(n), blank after the first V < 0
    v, h, top = 6.0, 0.0, 0.0
    while v >= 0:
        v -= 1
        h += v
        top = max(top, h)
    assert new.get(("T", 1, 4)) == top == 15.0
    fresh = evaluate(read_workbook(_blank_past_the_top(tmp_path / "b.xlsx", 6)), "fast")
    assert [new.get(x) for x in heights] == [fresh.get(*x) for x in heights]
