"""A Numerical table with no mass column, whose net force and acceleration each name the mass
with an Excel 365 LET (``LET(m, IF(t <= Bt, mo, mb), T - m*g + D)``), as Excel stores it
(``_xlfn.LET``, ``_xlpm.m``): the launch and burnout masses are read through the LET, so the
table is graded on other inputs like any other (REFERENCE.md's scheme; the expected flight is
the plain loop of fig23_loop, on these inputs)."""

from __future__ import annotations

import openpyxl
import pytest

from fig23_loop import figure23_flight
from rowtable import fill_down
from rocketsheet.grading import Rubric, validate

INPUTS = {"rest": 0.225, "payload": 0.0, "mp": 0.021, "d": 0.051, "rho": 1.22, "g": 9.81,
          "cd": 0.95, "dt": 0.05, "impulse": 17.0, "bt": 1.65}
ROWS = 170

MASS = "IF(B{r}<=$B$10,$B$3,$B$4)"


def _sheet(path):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    typed = [("Launch mass (kg)", INPUTS["rest"]), ("Burnout mass (kg)", "=B3-B5"),
             ("Propellant mass (kg)", INPUTS["mp"]), ("Diameter (m)", INPUTS["d"]),
             ("Air density (kg/m3)", INPUTS["rho"]), ("g (m/s2)", INPUTS["g"]),
             ("Cd", INPUTS["cd"]), ("Burn time (s)", INPUTS["bt"]),
             ("Impulse (N s)", INPUTS["impulse"]), ("dt (s)", INPUTS["dt"])]
    for r, (label, v) in enumerate(typed, start=3):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    ws["A14"], ws["B14"] = "Area (m2)", "=PI()*(B6/2)^2"
    ws["A15"], ws["B15"] = "Thrust (N)", "=B11/B10"
    ws["A16"], ws["B16"] = "Apogee (m)", f"=MAX(H21:H{20 + ROWS})"
    for c, h in zip("ABCDEFGH", ("n", "t (s)", "Thrust (N)", "Drag (N)", "Net force (N)",
                                 "Acceleration (m/s2)", "Speed (m/s)", "Height (m)")):
        ws[f"{c}20"] = h
    fill_down(ws, 21, ROWS, {
        "A": lambda i: i, "B": "=A{r}*$B$12", "C": "=IF(B{r}<=$B$10,$B$15,0)",
        "D": (0, "=-0.5*$B$9*$B$7*$B$14*G{q}^2"),
        "E": "=_xlfn.LET(_xlpm.m," + MASS + ",C{r}-_xlpm.m*$B$8+D{r})",
        "F": "=_xlfn.LET(_xlpm.m," + MASS + ",E{r}/_xlpm.m)",
        "G": (0, "=G{q}+F{r}*$B$12"), "H": (0, "=H{q}+G{r}*$B$12")})
    wb.save(path)
    return path


def test_a_mass_named_by_let_is_read_as_the_launch_and_burnout_masses(tmp_path):
    rep = validate(_sheet(tmp_path / "let.xlsx"), rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    apogee, _ = figure23_flight(INPUTS, rows=ROWS)
    assert rep.apogee_found_m == pytest.approx(apogee, rel=1e-12)
    roles = {r["role"]: r["cell"] for r in rep.input_roles["numerical"]}
    assert roles.get("m0") == "Numerical!B3"
    assert len(rep.input_sets["numerical"]) >= 3
    assert all(s["passed"] for s in rep.input_sets["numerical"])
