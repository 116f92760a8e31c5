"""A typed time column (a fill series) that only a phase column reads: Phase =
IF(t <= Bt, "burn", "coast"), and the thrust and mass looked up by phase from a small table
(VLOOKUP). The time column is found through the phase cell, and the part passes with the
fill-series note."""

from __future__ import annotations

import pytest
from openpyxl import Workbook

from rocketsheet.grading import Rubric, validate

from figure23 import flight, write_inputs

ROWS = 143                       # t = 0 .. 7.1 s, past the apogee


def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    dt, cd, rho, g, d, rest, pay, mp, imp, bt = write_inputs(ws)
    ws["A14"], ws["B14"] = "area (m2)", f"=PI()*({d}/2)^2"
    ws["D2"], ws["E2"], ws["F2"] = "phase", "thrust (N)", "mass (kg)"
    ws["D3"], ws["E3"], ws["F3"] = "burn", f"={imp}/{bt}", f"={rest}+{pay}"
    ws["D4"], ws["E4"], ws["F4"] = "coast", 0, f"=F3-{mp}"
    top = 20
    for c, head in zip("ABCDEFGHI", ["t (s)", "Phase", "Thrust", "Mass", "Drag", "Fnet", "a",
                                     "v", "h"]):
        ws[f"{c}{top - 1}"] = head
    for i in range(ROWS):
        r, p = top + i, top + i - 1
        ws[f"A{r}"] = round(i * 0.05, 10)                    # typed, as a fill series
        ws[f"B{r}"] = f'=IF(A{r}<={bt},"burn","coast")'
        ws[f"C{r}"] = f"=VLOOKUP(B{r},$D$3:$F$4,2,FALSE)"
        ws[f"D{r}"] = f"=VLOOKUP(B{r},$D$3:$F$4,3,FALSE)"
        ws[f"E{r}"] = 0 if i == 0 else f"=-0.5*{cd}*{rho}*$B$14*H{p}^2"
        ws[f"F{r}"] = f"=C{r}-D{r}*{g}+E{r}"
        ws[f"G{r}"] = f"=F{r}/D{r}"
        ws[f"H{r}"] = 0 if i == 0 else f"=H{p}+G{r}*{dt}"
        ws[f"I{r}"] = 0 if i == 0 else f"=I{p}+H{r}*{dt}"
    last = top + ROWS - 1
    ws["K2"], ws["L2"] = "Apogee (m)", f"=MAX(I{top}:I{last})"
    ws["K3"], ws["L3"] = "Max speed (m/s)", f"=MAX(H{top}:H{last})"
    wb.save(path)
    return path


def test_typed_time_read_through_a_phase_column(tmp_path):
    rep = validate(_book(tmp_path / "phase.xlsx"), rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    time = next(c for c in rep.checks if c.name.startswith("Numerical: Time column"))
    assert time.passed, time.message
    assert "fill series" in " ".join(rep.notes)
    # the plain-Python flight of Figure 23's scheme: 114.283 m (REFERENCE.md, method 2)
    assert rep.apogee_found_m == pytest.approx(max(flight()[0]), rel=1e-12)
