"""A Numerical table with no net-force or drag column: the acceleration written in one
formula, as a team that thinks in physics writes it, (T - k V_prev^2)/m - g or
(T - k V_prev^2 - m g)/m, with k = 1/2 rho Cd A typed out over a diameter in millimetres
(0.5*rho*Cd*PI()*(D/1000)^2/4). The inputs are read through that formula (thrust, mass, g,
rho, Cd, the diameter and its unit), and the table is graded on other inputs like any
other. The expected flight is fig23_loop's plain loop (REFERENCE.md, method 2: 114.283 m)."""

from __future__ import annotations

import openpyxl
import pytest

from fig23_loop import figure23_flight
from rocketsheet.grading import Rubric, validate
from rowtable import fill_down

INPUTS = {"rest": 0.1989, "payload": 0.0471, "mp": 0.021, "d": 0.051, "rho": 1.22, "g": 9.81,
          "cd": 0.95, "dt": 0.05, "impulse": 17.0, "bt": 1.65}
ROWS = 170
FORMS = {"(T - D)/m - g": "=(E{r}-$B$13*H{q}^2)/F{r}-$B$6",
         "(T - D - m g)/m": "=(E{r}-$B$13*H{q}^2-F{r}*$B$6)/F{r}"}


def _book(path, acc):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Sim"
    typed = [("Rocket without engine (kg)", INPUTS["rest"]), ("Engine (kg)", INPUTS["payload"]),
             ("Propellant (kg)", INPUTS["mp"]), ("Diameter (mm)", INPUTS["d"] * 1000),
             ("rho (kg/m3)", INPUTS["rho"]), ("g (m/s2)", INPUTS["g"]), ("Cd", INPUTS["cd"]),
             ("Time step (s)", INPUTS["dt"]), ("Impulse (N s)", INPUTS["impulse"]),
             ("Burn time (s)", INPUTS["bt"]), ("Lift-off mass (kg)", "=B1+B2"),
             ("Thrust (N)", "=B9/B10"), ("k (kg/m)", "=0.5*B5*B7*PI()*(B4/1000)^2/4")]
    for r, (label, v) in enumerate(typed, start=1):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    for j, h in enumerate(("t (s)", "T (N)", "m (kg)", "a (m/s2)", "V (m/s)", "H (m)")):
        ws.cell(15, 4 + j, h)
    fill_down(ws, 16, ROWS, {
        "D": "={i}*$B$8", "E": "=IF(D{r}<=$B$10,$B$12,0)",
        "F": "=IF(D{r}<=$B$10,$B$11,$B$11-$B$3)", "G": (0, acc),
        "H": (0, "=H{q}+G{r}*$B$8"), "I": (0, "=I{q}+H{r}*$B$8")})
    ws["A14"], ws["B14"] = "Apogee (m)", f"=MAX(I16:I{15 + ROWS})"
    wb.save(path)
    return path


@pytest.mark.parametrize("form", sorted(FORMS))
def test_an_acceleration_written_in_one_formula_is_graded(tmp_path, form):
    rep = validate(_book(tmp_path / "a.xlsx", FORMS[form]), rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed][:3]
    apogee, _ = figure23_flight(INPUTS, rows=ROWS)
    assert round(apogee, 3) == 114.283                      # REFERENCE.md, method 2
    assert rep.apogee_found_m == pytest.approx(apogee, rel=1e-9)
    roles = {r["role"]: r for r in rep.input_roles["numerical"]}
    assert roles["g"]["cell"] == "Sim!B6" and roles["impulse"]["cell"] == "Sim!B9"
    assert roles["diameter"]["si"] == pytest.approx(INPUTS["d"], rel=1e-12)
    assert len(rep.input_sets["numerical"]) >= 3
    assert all(s["passed"] for s in rep.input_sets["numerical"])


#: the acceleration inside the speed's own formula, with no acceleration column either
SPEED_FORMS = {"V + dt (T - D - m g)/m": "=E{q}+$B$7*(B{r}-C{r}-D{r}*$B$5)/D{r}",
               "V + (T - D)/m dt - g dt": "=E{q}+(B{r}-C{r})/D{r}*$B$7-$B$5*$B$7"}


@pytest.mark.parametrize("form", sorted(SPEED_FORMS))
def test_an_acceleration_inside_the_speed_formula_is_graded(tmp_path, form):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    typed = [("Launch mass (kg)", 0.246), ("Propellant (kg)", 0.021), ("Diameter (m)", 0.051),
             ("rho", 1.22), ("g", 9.81), ("Cd", 0.95), ("dt", 0.05), ("Impulse", 17.0),
             ("Burn time", 1.65), ("Thrust", "=B8/B9"), ("Area", "=PI()*B3^2/4")]
    for r, (label, v) in enumerate(typed, start=1):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    fill_down(ws, 20, ROWS, {
        "A": (0, "=A{q}+$B$7"), "B": "=IF(A{r}<=$B$9,$B$10,0)",
        "C": (0, "=0.5*$B$4*$B$6*$B$11*E{q}^2"), "D": "=IF(A{r}<=$B$9,$B$1,$B$1-$B$2)",
        "E": (0, SPEED_FORMS[form]), "F": (0, "=F{q}+E{r}*$B$7")})
    ws["A14"], ws["B14"] = "Apogee", f"=MAX(F20:F{19 + ROWS})"
    wb.save(tmp_path / "v.xlsx")
    rep = validate(tmp_path / "v.xlsx", rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed][:3]
    apogee, _ = figure23_flight(dict(INPUTS, rest=0.246, payload=0.0), rows=ROWS)
    assert round(apogee, 3) == 114.283                      # REFERENCE.md, method 2
    assert rep.apogee_found_m == pytest.approx(apogee, rel=1e-9)
    roles = {r["role"]: r["cell"] for r in rep.input_roles["numerical"]}
    assert roles.get("g") == "Numerical!B5" and roles.get("m0") == "Numerical!B1"
    assert all(s["passed"] for s in rep.input_sets["numerical"])
