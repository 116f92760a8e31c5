"""A burn table and a coast table side by side, the inputs laid out across a row, and a
step column n with t = n x dt in each table (no row formula reads the time: the burn table's
thrust is the average thrust in every row, the coast table has no thrust column). The time
column is found in each table by what its cells compute, and the part passes."""

from __future__ import annotations

import pytest
from openpyxl import Workbook

from rocketsheet.grading import Rubric
from rocketsheet.grading import validate

from figure23 import BURN_ROWS, COAST_ROWS, INPUTS, flight

def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    ws["A1"] = "Team 3: numerical apogee"
    for j, (label, value) in enumerate(INPUTS, start=1):
        ws.cell(3, j, label)
        ws.cell(4, j, value)
    dt, cd, rho, g, d, rest, pay, mp, imp, bt = (f"${c}$4" for c in "ABCDEFGHIJ")
    ws["L3"], ws["L4"] = "area (m2)", f"=PI()*({d}/2)^2"
    ws["M3"], ws["M4"] = "launch mass (kg)", f"={rest}+{pay}"
    ws["N3"], ws["N4"] = "burnout mass (kg)", f"=$M$4-{mp}"
    ws["O3"], ws["O4"] = "thrust (N)", f"={imp}/{bt}"
    top = 8
    ws.cell(top - 1, 1, "BURN")
    ws.cell(top - 1, 11, "COAST")
    burn = "A B C D E F G H I".split()          # n t thrust mass drag net acc v h
    coast = "K L M N O P Q R".split()           # n t mass drag net acc v h
    for c, head in zip(burn, ["n", "t", "Thrust", "Mass", "Drag", "Fnet", "a", "v", "h"]):
        ws[f"{c}{top}"] = head
    for c, head in zip(coast, ["n", "t", "Mass", "Drag", "Fnet", "a", "v", "h"]):
        ws[f"{c}{top}"] = head
    first = top + 1
    last_burn = first + BURN_ROWS - 1
    for i in range(BURN_ROWS):
        r, p = first + i, first + i - 1
        ws[f"A{r}"] = 0 if i == 0 else f"=A{p}+1"
        ws[f"B{r}"] = f"=A{r}*{dt}"
        ws[f"C{r}"] = "=$O$4"
        ws[f"D{r}"] = "=$M$4"
        ws[f"E{r}"] = 0 if i == 0 else f"=-0.5*{cd}*{rho}*$L$4*H{p}^2"
        ws[f"F{r}"] = f"=C{r}-D{r}*{g}+E{r}"
        ws[f"G{r}"] = f"=F{r}/D{r}"
        ws[f"H{r}"] = 0 if i == 0 else f"=H{p}+G{r}*{dt}"
        ws[f"I{r}"] = 0 if i == 0 else f"=I{p}+H{r}*{dt}"
    for i in range(COAST_ROWS):
        r, p = first + i, first + i - 1
        pv, ph = (f"H{last_burn}", f"I{last_burn}") if i == 0 else (f"Q{p}", f"R{p}")
        ws[f"K{r}"] = f"=A{last_burn}+1" if i == 0 else f"=K{p}+1"
        ws[f"L{r}"] = f"=K{r}*{dt}"
        ws[f"M{r}"] = "=$N$4"
        ws[f"N{r}"] = f"=-0.5*{cd}*{rho}*$L$4*{pv}^2"
        ws[f"O{r}"] = f"=-M{r}*{g}+N{r}"
        ws[f"P{r}"] = f"=O{r}/M{r}"
        ws[f"Q{r}"] = f"={pv}+P{r}*{dt}"
        ws[f"R{r}"] = f"={ph}+Q{r}*{dt}"
    last_coast = first + COAST_ROWS - 1
    ws["T8"], ws["U8"] = "Apogee (m)", f"=MAX(I{first}:I{last_burn},R{first}:R{last_coast})"
    ws["T9"], ws["U9"] = "Max speed (m/s)", f"=MAX(H{first}:H{last_burn},Q{first}:Q{last_coast})"
    wb.save(path)
    return path


def test_plain_python_flight_is_figure_23s():
    heights, speeds = flight()
    # REFERENCE.md, method 2, 1.65 s, t <= Bt: apogee 114.283 m, max speed 46.785 m/s
    assert round(max(heights), 3) == 114.283 and round(max(speeds), 3) == 46.785
    assert heights[-1] < max(heights)              # the table runs past the apogee


def test_side_by_side_burn_and_coast_with_step_columns(tmp_path):
    rep = validate(_book(tmp_path / "team3.xlsx"), rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    time = next(c for c in rep.checks if c.name.startswith("Numerical: Time column"))
    assert time.passed, time.message
    assert rep.apogee_found_m == pytest.approx(max(flight()[0]), rel=1e-12)
