"""Two columns a team writes its own way: a mass column that burns the propellant row by
row from the row before (m = m_prev - mp/Bt dt while burning, mb after), the linear mass
burn written as a recurrence; and a speed and height kept at the ground
(V = IF(AND(H_prev <= 0, V_prev + a dt < 0), 0, V_prev + a dt), H = MAX(0, H_prev + V dt)).
Each is found, and judged on its own scheme. The expected flights are plain loops written
here from REFERENCE.md's scheme."""

from __future__ import annotations

import math

import openpyxl
import pytest

from rocketsheet.grading import Rubric, validate
from rowtable import fill_down

MO, MP, D, RHO, G, CD, DT, I, BT = 0.246, 0.021, 0.051, 1.22, 9.81, 0.95, 0.05, 17.0, 1.65
ROWS = 170


def _flight(linear_mass: bool) -> float:
    """The apogee of the table: thrust while t <= Bt, drag from the previous row's speed."""
    area = math.pi * D * D / 4
    t = v = h = 0.0
    m = MO
    best = 0.0
    for _ in range(1, ROWS):
        t += DT
        burning = t <= BT + 1e-12
        if linear_mass:
            m = m - MP / BT * DT if burning else MO - MP
        else:
            m = MO if burning else MO - MP
        a = ((I / BT if burning else 0.0) - 0.5 * RHO * CD * area * v * v - m * G) / m
        v += a * DT
        h += v * DT
        best = max(best, h)
    return best


def _book(path, *, recurrent_mass=False, ground=False):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Flight"
    typed = [("Launch mass (kg)", MO), ("Propellant mass (kg)", MP), ("Diameter (m)", D),
             ("Air density (kg/m3)", RHO), ("g (m/s2)", G), ("Cd", CD), ("dt (s)", DT),
             ("Total impulse (N s)", I), ("Burn time (s)", BT), ("Area (m2)", "=PI()*B3^2/4"),
             ("Thrust (N)", "=B8/B9"), ("Burnout mass (kg)", "=B1-B2")]
    for r, (label, v) in enumerate(typed, start=1):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    for j, h in enumerate(("t (s)", "m (kg)", "T (N)", "D (N)", "F (N)", "a (m/s2)", "V (m/s)",
                           "H (m)")):
        ws.cell(14, 4 + j, h)
    step = "J{q}+I{r}*$B$7"
    fill_down(ws, 15, ROWS, {
        "D": (0, "=D{q}+$B$7"),
        "E": ("=$B$1", "=IF(D{r}<=$B$9,E{q}-$B$2/$B$9*$B$7,$B$12)") if recurrent_mass
        else "=IF(D{r}<=$B$9,$B$1,$B$12)",
        "F": "=IF(D{r}<=$B$9,$B$11,0)", "G": (0, "=0.5*$B$4*$B$6*$B$10*J{q}^2"),
        "H": "=F{r}-G{r}-E{r}*$B$5", "I": "=H{r}/E{r}",
        "J": (0, f"=IF(AND(K{{q}}<=0,{step}<0),0,{step})" if ground else "=" + step),
        "K": (0, "=MAX(0,K{q}+J{r}*$B$7)" if ground else "=K{q}+J{r}*$B$7")})
    ws["A13"], ws["B13"] = "Apogee (m)", f"=MAX(K15:K{14 + ROWS})"
    wb.save(path)
    return path


@pytest.mark.parametrize("recurrent_mass, ground", [(True, False), (False, True)],
                         ids=["mass-from-the-row-before", "kept-at-the-ground"])
def test_a_teams_own_column_is_graded_on_its_scheme(tmp_path, recurrent_mass, ground):
    rep = validate(_book(tmp_path / "f.xlsx", recurrent_mass=recurrent_mass, ground=ground),
                   rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed][:3]
    assert rep.apogee_found_m == pytest.approx(_flight(recurrent_mass), rel=1e-9)
    if recurrent_mass:
        assert "proportion to time" in rep.schemes["numerical"]
    else:
        assert round(rep.apogee_found_m, 3) == 114.283      # REFERENCE.md, method 2
    assert len(rep.input_sets["numerical"]) >= 3
    assert all(s["passed"] for s in rep.input_sets["numerical"])
