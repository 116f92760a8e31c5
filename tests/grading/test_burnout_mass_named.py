"""A numerical table that uses the burnout mass while the engine burns fails, and the report
says so in words: the acceleration dividing the net force by it (a = F / (mo - mp) in the burn
rows). The same table done right passes. The expected flights are computed here in plain
Python. (A mass column holding the burnout mass in every row is read today as a launch mass
never reduced: the table alone cannot tell the two apart, and the "mass" case stays out.)"""

from __future__ import annotations

import pytest
from openpyxl import Workbook

from rocketsheet.grading import Rubric, validate

from figure23 import flight, write_inputs

ROWS = 143


def _book(path, mistake: str | None):
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    dt, cd, rho, g, d, rest, pay, mp, imp, bt = write_inputs(ws)
    ws["A13"], ws["B13"] = "area (m2)", f"=PI()*({d}/2)^2"
    ws["A14"], ws["B14"] = "launch mass (kg)", f"={rest}+{pay}"
    ws["A15"], ws["B15"] = "burnout mass (kg)", f"=$B$14-{mp}"
    top = 20
    for c, head in zip("ABCDEFGH", ["t", "T", "m", "D", "F", "a", "v", "h"]):
        ws[f"{c}{top - 1}"] = head
    for i in range(ROWS):
        r, p = top + i, top + i - 1
        ws[f"A{r}"] = 0 if i == 0 else f"=A{p}+{dt}"
        ws[f"B{r}"] = f"=IF(A{r}<={bt},{imp}/{bt},0)"
        ws[f"C{r}"] = "=$B$15" if mistake == "mass" else f"=IF(A{r}<={bt},$B$14,$B$15)"
        ws[f"D{r}"] = 0 if i == 0 else f"=-0.5*{cd}*{rho}*$B$13*G{p}^2"
        ws[f"E{r}"] = f"=B{r}-C{r}*{g}+D{r}"
        ws[f"F{r}"] = f"=E{r}/IF(A{r}<={bt},$B$15,C{r})" if mistake == "divisor" else \
            f"=E{r}/C{r}"
        ws[f"G{r}"] = 0 if i == 0 else f"=G{p}+F{r}*{dt}"
        ws[f"H{r}"] = 0 if i == 0 else f"=H{p}+G{r}*{dt}"
    ws["J2"], ws["K2"] = "Apogee (m)", f"=MAX(H{top}:H{top + ROWS - 1})"
    wb.save(path)
    return path


def _apogee(mistake: str | None) -> float:
    return max(flight(ROWS, divide_by_burnout=mistake == "divisor")[0])


@pytest.mark.parametrize("mistake", ["divisor"])
def test_burnout_mass_in_the_burn_rows_is_named(tmp_path, mistake):
    assert round(_apogee(None), 3) == 114.283           # REFERENCE.md, method 2
    ok = validate(_book(tmp_path / "ok.xlsx", None), rubric=Rubric(parts=("numerical",)))
    assert ok.passed, [c.message for c in ok.failed]
    rep = validate(_book(tmp_path / "bad.xlsx", mistake), rubric=Rubric(parts=("numerical",)))
    assert not rep.passed
    assert abs(rep.apogee_found_m - _apogee(mistake)) < 1e-9 * _apogee(mistake)
    text = " ".join(f"{c.message} {c.diagnosis or ''}" for c in rep.failed)
    assert "burnout mass" in text and "during the burn" in text, text
