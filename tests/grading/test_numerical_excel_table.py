"""The numerical table as an Excel table (a ListObject) whose formulas use structured
references (tblFlight[[#This Row],[Time]], MAX(tblFlight[Height])), as Excel stores them:
found, evaluated and graded like any table. REFERENCE.md, method 2, 1.65 s, t <= Bt:
apogee 114.283 m, max speed 46.785 m/s."""

from __future__ import annotations

from openpyxl import Workbook
from openpyxl.worksheet.table import Table

from rocketsheet.grading import Rubric
from rocketsheet.grading import validate

INPUTS = [("Rocket mass (kg)", 0.235), ("Payload (kg)", 0.011), ("Launch mass (kg)", "=B2+B3"),
          ("Propellant (kg)", 0.021), ("Burnout mass (kg)", "=B4-B5"), ("Diameter (m)", 0.051),
          ("Area (m^2)", "=PI()*(B7/2)^2"), ("rho (kg/m^3)", 1.22), ("g (m/s^2)", 9.81),
          ("Cd", 0.95), ("dt (s)", 0.05), ("Impulse (N s)", 17.0), ("Burn time (s)", 1.65),
          ("Thrust (N)", "=B13/B14")]
ROWS = 140


def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    ws["A1"] = "PROGRAMMER NAME: Team 24"
    for r, (label, value) in enumerate(INPUTS, start=2):
        ws.cell(r, 1, label)
        ws.cell(r, 2, value)
    heads = ["Time", "Thrust", "Mass", "Drag", "NetForce", "Accel", "Speed", "Height"]
    for j, h in enumerate(heads):
        ws.cell(2, 5 + j, h)                  # E2:L2
    this = "tblFlight[[#This Row],[{}]]".format
    for n in range(ROWS):
        r = 3 + n
        ws[f"E{r}"] = 0 if n == 0 else f"=E{r - 1}+$B$12"
        ws[f"F{r}"] = f"=IF({this('Time')}<=$B$14,$B$15,0)"
        ws[f"G{r}"] = f"=IF({this('Time')}<=$B$14,$B$4,$B$6)"
        ws[f"H{r}"] = 0 if n == 0 else f"=-0.5*$B$11*$B$9*$B$8*K{r - 1}^2"
        ws[f"I{r}"] = f"={this('Thrust')}-{this('Mass')}*$B$10+{this('Drag')}"
        ws[f"J{r}"] = f"={this('NetForce')}/{this('Mass')}"
        ws[f"K{r}"] = 0 if n == 0 else f"=K{r - 1}+{this('Accel')}*$B$12"
        ws[f"L{r}"] = 0 if n == 0 else f"=L{r - 1}+{this('Speed')}*$B$12"
    ws.add_table(Table(displayName="tblFlight", ref=f"E2:L{2 + ROWS}"))
    ws["N2"], ws["O2"] = "Apogee (m)", "=MAX(tblFlight[Height])"
    ws["N3"], ws["O3"] = "Time of apogee (s)", \
        "=INDEX(tblFlight[Time],MATCH(O2,tblFlight[Height],0))"
    ws["N4"], ws["O4"] = "Max speed (m/s)", "=MAX(tblFlight[Speed])"
    wb.save(path)
    return path


def test_numerical_table_as_an_excel_table(tmp_path):
    rep = validate(_book(tmp_path / "team24.xlsx"), rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    assert round(rep.apogee_found_m, 3) == 114.283
    speed = next(c for c in rep.checks if c.cell == "O4")
    assert speed.passed and round(speed.found, 3) == 46.785
