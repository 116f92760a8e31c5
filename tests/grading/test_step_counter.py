"""A table driven by a step-number column, n = 0, 1, 2 ..., with t = n x Δt and the thrust
on while n <= ROUND(Bt / Δt, 0), as one team wrote it: the burn rounded to whole steps. At
Bt = 1.68 s and Δt = 0.05 s that is 34 steps (33.6 rounded), one more than t <= Bt gives; a
stated variant, judged on its own reference, here the loop written out in plain Python
(REFERENCE.md's scheme on Figure 23's other inputs)."""

from __future__ import annotations

import math

from openpyxl import Workbook

from rocketsheet.grading import Rubric, validate

INPUTS = [("Launch mass (kg)", 0.246), ("Propellant (kg)", 0.021), ("Diameter (m)", 0.051),
          ("Cd", 0.95), ("rho (kg/m^3)", 1.22), ("g (m/s^2)", 9.81), ("Impulse (N s)", 17.0),
          ("Burn time (s)", 1.68), ("Deltat (s)", 0.05)]
ROWS = 161


def _flight(steps):
    """(apogee m, max speed m/s) with the thrust on for n = 0 ... steps."""
    m0, mp, d, cd, rho, g, imp, bt, dt = (v for _, v in INPUTS)
    k = 0.5 * rho * cd * math.pi * (d / 2) ** 2
    v = h = top = vmax = 0.0
    for n in range(1, ROWS):
        on = n <= steps
        m = m0 if on else m0 - mp
        v += ((imp / bt if on else 0.0) - m * g - k * v * v) / m * dt
        h += v * dt
        if v < 0:
            break
        top, vmax = max(top, h), max(vmax, v)
    return top, vmax


def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    for r, (label, v) in enumerate(INPUTS, start=2):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    ws["A12"], ws["B12"] = "k", "=0.5*B6*B5*PI()*(B4/2)^2"
    ws["A13"], ws["B13"] = "Thrust (N)", "=B8/B9"
    ws["A14"], ws["B14"] = "Burnout mass (kg)", "=B2-B3"
    ws["A15"], ws["B15"] = "Burn steps = Bt/dt", "=ROUND($B$9/$B$10,0)"
    for c, head in zip("EFGHIJKLM", ("Step", "Time", "Thrust", "Mass", "Drag", "Net", "Acc",
                                     "Speed", "Height")):
        ws[f"{c}4"] = head
    for n in range(ROWS):
        r = 5 + n
        ws[f"E{r}"] = n
        ws[f"F{r}"] = f"=E{r}*$B$10"
        ws[f"G{r}"] = f"=IF(E{r}<=$B$15,$B$13,0)"
        ws[f"H{r}"] = f"=IF(E{r}<=$B$15,$B$2,$B$14)"
        ws[f"I{r}"] = 0 if n == 0 else f"=-$B$12*L{r - 1}^2"
        ws[f"J{r}"] = f"=G{r}-H{r}*$B$7+I{r}"
        ws[f"K{r}"] = f"=J{r}/H{r}"
        ws[f"L{r}"] = 0 if n == 0 else f"=L{r - 1}+K{r}*$B$10"
        ws[f"M{r}"] = 0 if n == 0 else f"=M{r - 1}+L{r}*$B$10"
    last = 4 + ROWS
    ws["O4"], ws["P4"] = "Apogee (m)", f"=MAX(M5:M{last})"
    ws["O5"], ws["P5"] = "Max speed (m/s)", f"=MAX(L5:L{last})"
    wb.save(path)
    return path


def test_a_step_counter_rounded_burn_is_its_stated_variant(tmp_path):
    rounded, _ = _flight(34)                    # ROUND(1.68 / 0.05) = ROUND(33.6) = 34
    through, _ = _flight(33)                    # t <= Bt: 33 x 0.05 = 1.65 <= 1.68
    assert rounded > through
    rep = validate(_book(tmp_path / "steps.xlsx"), rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    assert math.isclose(rep.apogee_found_m, rounded, rel_tol=1e-9)
    assert "ROUND(Bt/Δt)" in " ".join(rep.notes)
