"""A burn table and a coast table on a sheet of its own, each with its own stated time step
(0.05 s while burning, 0.1 s coasting, each from an input cell), the burn table's time
written (ROW() - ROW(first)) x dt under a typed 0, the coast table's running on from the last
burn row. A stated variant: graded on its own reference, here a loop of the scheme written
out in plain Python (REFERENCE.md's scheme, Figure 23's inputs, the rows' own steps)."""

from __future__ import annotations

import math

from openpyxl import Workbook

from rocketsheet.grading import Rubric, validate

INPUTS = {"B2": ("Launch mass (kg)", 0.246), "B3": ("Propellant (kg)", 0.021),
          "B4": ("Diameter (m)", 0.051), "B5": ("Cd", 0.95), "B6": ("rho (kg/m^3)", 1.22),
          "B7": ("g (m/s^2)", 9.81), "B8": ("Impulse (N s)", 17.0),
          "B9": ("Burn time (s)", 1.65), "B10": ("dt burn (s)", 0.05),
          "B11": ("dt coast (s)", 0.1)}
BURN_ROWS, COAST_ROWS = 34, 60          # t = 0 ... 1.65, then 1.75 ... 7.65


def _flight():
    """(apogee m, max speed m/s): the rows as the sheet computes them."""
    m0, mp, d, cd, rho, g, imp, bt, dt1, dt2 = (v for _, v in INPUTS.values())
    k = 0.5 * rho * cd * math.pi * (d / 2) ** 2
    thrust = imp / bt
    v = h = 0.0
    best, vmax = 0.0, 0.0
    for n in range(1, BURN_ROWS):
        v += ((thrust - m0 * g - k * v * v) / m0) * dt1
        h += v * dt1
        best, vmax = max(best, h), max(vmax, v)
    mb = m0 - mp
    for _ in range(COAST_ROWS):
        v += ((-mb * g - k * v * v) / mb) * dt2
        h += v * dt2
        if v < 0:
            break
        best, vmax = max(best, h), max(vmax, v)
    return best, vmax


def _inputs():
    """A workbook whose Numerical sheet holds INPUTS and k, the thrust and the burnout mass."""
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    for ref, (label, v) in INPUTS.items():
        ws[ref.replace("B", "A")], ws[ref] = label, v
    ws["A12"], ws["B12"] = "k", "=0.5*B6*B5*PI()*(B4/2)^2"
    ws["A13"], ws["B13"] = "Thrust (N)", "=B8/B9"
    ws["A14"], ws["B14"] = "Burnout mass (kg)", "=B2-B3"
    return wb, ws


def _book(path):
    wb, ws = _inputs()
    first = 5
    for c, head in zip("EFGHIJK", ("Time", "Thrust", "Drag", "Net", "Acc", "Speed", "Height")):
        ws[f"{c}{first - 1}"] = head
    for r in range(first, first + BURN_ROWS):
        ws[f"E{r}"] = 0 if r == first else f"=(ROW()-ROW($E${first}))*$B$10"
        ws[f"F{r}"] = "=$B$13"
        ws[f"G{r}"] = 0 if r == first else f"=-$B$12*J{r - 1}^2"
        ws[f"H{r}"] = f"=F{r}-$B$2*$B$7+G{r}"
        ws[f"I{r}"] = f"=H{r}/$B$2"
        ws[f"J{r}"] = 0 if r == first else f"=J{r - 1}+I{r}*$B$10"
        ws[f"K{r}"] = 0 if r == first else f"=K{r - 1}+J{r}*$B$10"
    last = first + BURN_ROWS - 1
    co = wb.create_sheet("Coast")
    for c, head in zip("ABCDEF", ("Time", "Drag", "Net", "Acc", "Speed", "Height")):
        co[f"{c}4"] = head
    for r in range(5, 5 + COAST_ROWS):
        prev_t, prev_v, prev_h = (f"Numerical!E{last}", f"Numerical!J{last}",
                                  f"Numerical!K{last}") if r == 5 else \
            (f"A{r - 1}", f"E{r - 1}", f"F{r - 1}")
        co[f"A{r}"] = f"={prev_t}+Numerical!$B$11"
        co[f"B{r}"] = f"=-Numerical!$B$12*{prev_v}^2"
        co[f"C{r}"] = f"=-Numerical!$B$14*Numerical!$B$7+B{r}"
        co[f"D{r}"] = f"=C{r}/Numerical!$B$14"
        co[f"E{r}"] = f"={prev_v}+D{r}*Numerical!$B$11"
        co[f"F{r}"] = f"={prev_h}+E{r}*Numerical!$B$11"
    end = 4 + COAST_ROWS
    co["H3"], co["H4"] = "Apogee (m)", f"=MAX(Numerical!K{first}:K{last},F5:F{end})"
    co["I3"], co["I4"] = "Max speed (m/s)", f"=MAX(Numerical!J{first}:J{last},E5:E{end})"
    wb.save(path)
    return path


def test_burn_and_coast_tables_with_their_own_steps_pass(tmp_path):
    apogee, vmax = _flight()
    rep = validate(_book(tmp_path / "two.xlsx"), rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    assert math.isclose(rep.apogee_found_m, apogee, rel_tol=1e-9)
    assert 100 < apogee < 120 and vmax > 45          # a flight like Figure 23's
    assert "two stated time steps" in " ".join(rep.notes)


def _step_column_book(path):
    """One table whose step column holds IF(t_prev < Bt, dt burn, dt coast), the time, speed
    and height adding the row's own step: the same two steps in one table."""
    wb, ws = _inputs()
    for c, head in zip("DEFGHIJKL", ("Step (s)", "Time", "Thrust", "Mass", "Drag", "Net",
                                     "Acc", "Speed", "Height")):
        ws[f"{c}4"] = head
    first, rows = 5, BURN_ROWS + COAST_ROWS
    for r in range(first, first + rows):
        p = r - 1
        ws[f"D{r}"] = None if r == first else f"=IF(E{p}<$B$9,$B$10,$B$11)"
        ws[f"E{r}"] = 0 if r == first else f"=E{p}+D{r}"
        ws[f"F{r}"] = f"=IF(E{r}<=$B$9,$B$13,0)"
        ws[f"G{r}"] = f"=IF(E{r}<=$B$9,$B$2,$B$14)"
        ws[f"H{r}"] = 0 if r == first else f"=-$B$12*K{p}^2"
        ws[f"I{r}"] = f"=F{r}+H{r}-G{r}*$B$7"
        ws[f"J{r}"] = f"=I{r}/G{r}"
        ws[f"K{r}"] = 0 if r == first else f"=K{p}+J{r}*D{r}"
        ws[f"L{r}"] = 0 if r == first else f"=L{p}+K{r}*D{r}"
    end = first + rows - 1
    ws["N3"], ws["N4"] = "Apogee (m)", f"=MAX(L{first}:L{end})"
    ws["O3"], ws["O4"] = "Max speed (m/s)", f"=MAX(K{first}:K{end})"
    wb.save(path)
    return path


def test_one_table_with_a_step_column_of_the_two_steps_passes(tmp_path):
    apogee, _ = _flight()
    rep = validate(_step_column_book(tmp_path / "steps.xlsx"),
                   rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    assert math.isclose(rep.apogee_found_m, apogee, rel_tol=1e-9)
    assert "two stated time steps" in " ".join(rep.notes)
