"""A coasting mass written as the launch mass's own cell minus the propellant (=B8-B9, where
B8 is the launch mass the burning rows add up as B6+B7), with the weight in cells of its own:
the mass-not-reduced test met such a table with neither mass derived, and its bookkeeping
raised KeyError (an internal error, exit 3, on an honest workbook). It must be graded."""

from __future__ import annotations

import openpyxl

from rocketsheet.grading import validate


def _sheet(path):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    typed = {6: 0.235, 7: 0.011, 9: 0.021, 11: 0.051, 13: 1.22, 14: 9.81, 15: 0.95, 18: 0.05,
             19: 17.0, 20: 1.65}
    for r, v in typed.items():
        ws.cell(r, 2, v)
    ws["B8"] = "=SUM(B6:B7)"
    ws["B10"] = "=B8-B9"
    ws["B12"] = "=PI()*POWER((B11/2),2)"
    ws["B16"] = "=-B14*B8"
    ws["B17"] = "=-B14*B10"
    ws["B21"] = "=B19/B20"
    last = 25 + 170
    ws["I6"] = f"=MAX(I26:I{last})"
    for r in range(26, last + 1):
        ws[f"A{r}"] = r - 26
        ws[f"B{r}"] = f"=A{r}*$B$18"
        ws[f"C{r}"] = f"=IF(B{r}<=$B$20,$B$21,0)"
        ws[f"D{r}"] = 0 if r == 26 else f"=-0.5*$B$15*$B$13*$B$12*POWER(H{r - 1},2)"
        ws[f"E{r}"] = f"=IF(C{r}>0,$B$6+$B$7,$B$8-$B$9)"
        ws[f"F{r}"] = f"=C{r}+D{r}+IF(C{r}>0,$B$16,$B$17)"
        ws[f"G{r}"] = f"=F{r}/E{r}"
        ws[f"H{r}"] = 0 if r == 26 else f"=H{r - 1}+$B$18*G{r}"
        ws[f"I{r}"] = 0 if r == 26 else f"=I{r - 1}+H{r}*$B$18"
    wb.save(path)
    return path


def test_a_coasting_mass_made_of_the_launch_mass_cell_is_graded(tmp_path):
    rep = validate(_sheet(tmp_path / "mass.xlsx"))
    assert not any("internal error" in n for n in rep.notes)
    assert any(c.part == "numerical" for c in rep.checks)
