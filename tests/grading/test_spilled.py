"""grading.spilled: an Excel 365 dynamic array read cell by cell for grading, as if its column
had been filled down. The expected formulas are worked out by hand from Excel's definitions
(SEQUENCE(rows, columns, start, step) is start + step * k, row by row; E2# is the spill of
E2), and the rewritten workbook must evaluate to the original's values."""

from __future__ import annotations

from excel365 import anchor, formula, num, string, write_excel365

from rocketsheet.engine.core import evaluate
from rocketsheet.grading import Rubric, validate
from rocketsheet.grading.spilled import cell_by_cell
from rocketsheet.xlsx.reader import read_workbook


def _book(tmp_path):
    rows = {1: [num("B1", 0.05), num("B2", 1.65)],
            2: [anchor("E2", "E2:E6", "_xlfn.SEQUENCE(5,1,0,B1)"),
                anchor("F2", "F2:F6", "_xlfn.IFS(_xlfn.ANCHORARRAY(E2)&lt;=0.1,10,TRUE,0)"),
                anchor("G2", "G2:G6", "E2:E6*2"), formula("H2", "ROWS(_xlfn.ANCHORARRAY(E2))"),
                anchor("I2", "I2:I6", "_xlfn._xlws.SORT(E2:E6,1,-1)")]}
    return read_workbook(write_excel365(tmp_path / "s.xlsx", rows))


def test_element_by_element_arrays_become_formulas_with_the_same_values(tmp_path):
    wb = _book(tmp_path)
    ev = evaluate(wb, "auto")
    wb2, ev2 = cell_by_cell(wb, ev)
    f = wb2.sheets["Numerical"].formulas
    assert f[(4, 5)] == "=(0+(B1*2))"                     # start + step * k, k = 2
    assert f[(4, 6)] == "=_xlfn.IFS((E4<=0.1),10,TRUE,0)"
    assert f[(6, 7)] == "=(E6*2)"
    assert f[(2, 8)] == "=ROWS(E2:E6)"                     # E2# is the range it spilled over
    assert set(wb2.sheets["Numerical"].dynamic_arrays) == {(2, 9)}   # SORT stays an array
    for r in range(2, 7):
        for c in range(5, 10):
            assert ev2.get("Numerical", r, c) == ev.get("Numerical", r, c), (r, c)
    assert [ev2.get("Numerical", r, 6) for r in range(2, 7)] == [10, 10, 10, 0, 0]
    assert any("read cell by cell" in n for n in ev2.notes)


def test_without_dynamic_arrays_the_workbook_is_left_alone(tmp_path):
    rows = {1: [num("B1", 0.05), formula("C1", "B1*2")]}
    wb = read_workbook(write_excel365(tmp_path / "p.xlsx", rows))
    ev = evaluate(wb, "auto")
    assert cell_by_cell(wb, ev) == (wb, ev)


def test_a_cell_in_error_either_way_does_not_keep_the_arrays(tmp_path):
    """A cell that is an error in the original and in the rewrite changes no number: the
    columns are still read cell by cell. MMULT of a one-column spill is #VALUE! over the
    range it spilled over, #NAME? over E2# (the formulas package, which computes MMULT for
    the fast engine, knows no ANCHORARRAY)."""
    rows = {1: [num("B1", 0.05)],
            2: [anchor("E2", "E2:E6", "_xlfn.SEQUENCE(5,1,0,B1)"),
                formula("H2", "MMULT(_xlfn.ANCHORARRAY(E2),_xlfn.ANCHORARRAY(E2))")]}
    wb = read_workbook(write_excel365(tmp_path / "e.xlsx", rows))
    ev = evaluate(wb, "auto")
    wb2, ev2 = cell_by_cell(wb, ev)
    assert wb2.sheets["Numerical"].formulas[(4, 5)] == "=(0+(B1*2))"
    assert any("read cell by cell" in n for n in ev2.notes)


def test_a_one_cell_array_beside_the_columns_keeps_its_own_formula(tmp_path):
    """XLOOKUP over E2#, saved by Excel as a one-cell dynamic array, is no column to read
    cell by cell: the columns beside it still are, and it reads the range E2 spilled over
    (the time of the largest of F = E (0.3 - E) over E = 0, 0.05 ... 0.2, by hand: 0.15)."""
    rows = {1: [num("B1", 0.05)],
            2: [anchor("E2", "E2:E6", "_xlfn.SEQUENCE(5,1,0,B1)"),
                anchor("F2", "F2:F6", "_xlfn.ANCHORARRAY(E2)*(0.3-_xlfn.ANCHORARRAY(E2))"),
                anchor("H2", "H2:H2",
                       "_xlfn.XLOOKUP(MAX(F2:F6),F2:F6,_xlfn.ANCHORARRAY(E2))")]}
    wb = read_workbook(write_excel365(tmp_path / "x.xlsx", rows))
    ev = evaluate(wb, "auto")
    wb2, ev2 = cell_by_cell(wb, ev)
    assert any("read cell by cell" in n for n in ev2.notes)
    assert wb2.sheets["Numerical"].formulas[(4, 6)] == "=(E4*(0.3-E4))"
    assert ev2.get("Numerical", 2, 8) == ev.get("Numerical", 2, 8)
    assert abs(ev2.get("Numerical", 2, 8) - 0.15) < 1e-12


def test_a_running_scan_is_read_as_the_column_filled_down(tmp_path):
    """SCAN(0, V*dt, LAMBDA(acc, x, acc + x)) down a column is H(n) = H(n-1) + V(n) dt: its
    first cell adds to the initial value, each other cell to the cell above."""
    rows = {1: [num("B1", 0.05)],
            2: [num("E2", 1.0), num("F2", 2.0)],
            3: [num("E3", 3.0)], 4: [num("E4", 5.0)],
            5: [anchor("H2", "H2:H4", "_xlfn.SCAN(0,E2:E4*$B$1,_xlfn.LAMBDA(_xlpm.acc,"
                       "_xlpm.x,_xlpm.acc+_xlpm.x))")]}
    wb = read_workbook(write_excel365(tmp_path / "scan.xlsx", rows))
    ev = evaluate(wb, "auto")
    wb2, ev2 = cell_by_cell(wb, ev)
    f = wb2.sheets["Numerical"].formulas
    assert f[(2, 8)] == "=(0+(E2*$B$1))"
    assert f[(3, 8)] == "=(H2+(E3*$B$1))"
    assert f[(4, 8)] == "=(H3+(E4*$B$1))"
    assert [ev2.get("Numerical", r, 8) for r in (2, 3, 4)] == \
        [0.05 * 1.0, 0.05 * 1.0 + 0.05 * 3.0, 0.05 * 1.0 + 0.05 * 3.0 + 0.05 * 5.0]


def test_a_numerical_table_whose_height_is_a_scan_is_graded(tmp_path):
    """Figure 23's table (REFERENCE.md's scheme, 1.65 s, t <= Bt) with the height column one
    SCAN spill over the speed column and the apogee MAX(H12#): 114.283 m."""
    first, n = 12, 161
    last = first + n - 1
    inputs = [("dt", 0.05), ("burn time", 1.65), ("impulse", 17.0), ("launch mass", 0.246),
              ("propellant", 0.021), ("Cd", 0.95), ("rho", 1.22), ("diameter", 0.051),
              ("g", 9.81)]
    rows = {i: [string(f"A{i}", label), num(f"B{i}", v)]
            for i, (label, v) in enumerate(inputs, start=1)}
    rows[1] += [string("I1", "Apogee (m)"),
                formula("J1", "MAX(_xlfn.ANCHORARRAY(H12))")]
    rows[2] += [string("I2", "Max speed (m/s)"), formula("J2", f"MAX(G{first}:G{last})")]
    rows[first - 1] = [string(f"{c}{first - 1}", h) for c, h in zip(
        "ABCDEFGH", ("Time", "Thrust", "Mass", "Drag", "Net force", "Acceleration",
                     "Speed", "Height"))]
    for r in range(first, last + 1):
        t = "0" if r == first else f"A{r - 1}+$B$1"
        drag = "0" if r == first else f"-0.5*$B$7*$B$6*PI()*($B$8/2)^2*G{r - 1}^2"
        speed = "0" if r == first else f"G{r - 1}+F{r}*$B$1"
        rows[r] = [formula(f"A{r}", t), formula(f"B{r}", f"IF(A{r}&lt;=$B$2,$B$3/$B$2,0)"),
                   formula(f"C{r}", f"IF(A{r}&lt;=$B$2,$B$4,$B$4-$B$5)"), formula(f"D{r}", drag),
                   formula(f"E{r}", f"B{r}-C{r}*$B$9+D{r}"), formula(f"F{r}", f"E{r}/C{r}"),
                   formula(f"G{r}", speed)]
    rows[first].append(anchor(f"H{first}", f"H{first}:H{last}",
                              f"_xlfn.SCAN(0,G{first}:G{last}*$B$1,_xlfn.LAMBDA(_xlpm.acc,"
                              f"_xlpm.x,_xlpm.acc+_xlpm.x))"))
    rows = {r: sorted(cells, key=lambda x: _column_of(x)) for r, cells in rows.items()}
    path = write_excel365(tmp_path / "scan_table.xlsx", rows)
    rep = validate(path, rubric=Rubric(parts=("numerical",)))
    mine = [c.message for c in rep.failed if c.part == "numerical"]
    assert not mine, mine
    assert round(rep.apogee_found_m, 3) == 114.283


def _column_of(cell_xml: str) -> int:
    import re
    letters = re.match(r'<c r="([A-Z]+)', cell_xml).group(1)
    return sum((ord(ch) - 64) * 26 ** i for i, ch in enumerate(reversed(letters)))
