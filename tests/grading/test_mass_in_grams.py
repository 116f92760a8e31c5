"""A Numerical table whose mass column is kept in grams, as a team that types its masses in
grams does: every formula that reads the mass divides it by 1000 (the weight g m / 1000, the
acceleration F 1000 / m). The flight is Figure 23's (REFERENCE.md, method 2: 114.283 m, from
tests/helpers/figure23.flight); the same table that forgets the 1000 once is wrong."""

from __future__ import annotations

import openpyxl
import pytest

from figure23 import BURN_ROWS, COAST_ROWS, flight
from rocketsheet.grading import Rubric, validate

#: Figure 23's inputs, the masses in grams
GRAM_INPUTS = [("dt (s)", 0.05), ("Cd", 0.95), ("rho (kg/m3)", 1.22), ("g (m/s2)", 9.81),
               ("d (m)", 0.051), ("rocket (g)", 235), ("payload (g)", 11),
               ("propellant (g)", 21), ("impulse (Ns)", 17.0), ("burn (s)", 1.65)]


def _grams_sheet(path, acc="=E{r}*1000/C{r}"):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    for i, (label, value) in enumerate(GRAM_INPUTS, start=2):
        ws.cell(i, 9, label)
        ws.cell(i, 10, value)
    dt, cd, rho, g, d, rest, pay, mp, imp, bt = (f"$J${r}" for r in range(2, 12))
    ws.append([])
    for c, head in enumerate(("t (s)", "thrust (N)", "mass (g)", "weight (N)", "net (N)",
                              "a (m/s2)", "v (m/s)", "h (m)"), start=1):
        ws.cell(1, c, head)
    first = 2
    for n in range(BURN_ROWS + COAST_ROWS):
        r = first + n
        ws.cell(r, 1, f"={n}*{dt}")
        ws.cell(r, 2, f"=IF(A{r}<={bt},{imp}/{bt},0)")
        ws.cell(r, 3, f"=IF(A{r}<={bt},{rest}+{pay},{rest}+{pay}-{mp})")
        ws.cell(r, 4, f"={g}*C{r}/1000")
        if n == 0:
            ws.cell(r, 5, 0)
            ws.cell(r, 6, 0)
            ws.cell(r, 7, 0)
            ws.cell(r, 8, 0)
            continue
        drag = f"0.5*{rho}*{cd}*PI()*({d}/2)^2*G{r - 1}^2"
        ws.cell(r, 5, f"=B{r}-D{r}-{drag}")
        ws.cell(r, 6, acc.format(r=r))
        ws.cell(r, 7, f"=G{r - 1}+F{r}*{dt}")
        ws.cell(r, 8, f"=H{r - 1}+G{r}*{dt}")
    last = first + BURN_ROWS + COAST_ROWS - 1
    ws["I14"], ws["J14"] = "apogee (m)", f"=MAX(H{first}:H{last})"
    wb.save(path)


def test_a_mass_column_in_grams_divided_by_1000_where_it_is_used(tmp_path):
    _grams_sheet(tmp_path / "grams.xlsx")
    rep = validate(tmp_path / "grams.xlsx", rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    heights, _ = flight()
    assert round(max(heights), 3) == 114.283                        # REFERENCE.md
    apogee = next(c for c in rep.checks if c.name == "Numerical: Apogee")
    assert apogee.found == pytest.approx(max(heights), rel=1e-12)
    mass = next(c for c in rep.checks if c.name.endswith("Mass column"))
    assert mass.passed


def test_a_grams_column_that_one_formula_reads_as_kilograms_fails(tmp_path):
    # the acceleration divides the net force by the mass in grams: a thousand times too small
    _grams_sheet(tmp_path / "slip.xlsx", acc="=E{r}/C{r}")
    rep = validate(tmp_path / "slip.xlsx", rubric=Rubric(parts=("numerical",)))
    assert not rep.passed
    assert any(c.name == "Numerical: Apogee" and not c.passed for c in rep.checks)
