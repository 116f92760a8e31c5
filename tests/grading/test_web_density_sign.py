"""The Web Numerical sheet's density with the wrong sign in its exponent is named as such.

The sheet is written here as a team lays out Figure 31 (inputs above, the time-step table
below); its scheme is REFERENCE.md's reading of Figure 31, and the flight is worked out again
below in plain Python: apogee 100.347 m at 5.05 s with rho0 exp(-y/9500), and the higher
density's lower apogee with exp(+y/9500).
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from openpyxl import Workbook

from rocketsheet.grading import validate
from rocketsheet.grading.rubric import Rubric

FIG31 = dict(dry=0.245, casing=0.0241, mp=0.0211, thrust=10.21, impulse=17.0, d=0.051,
             rho0=1.22, cd=0.95, g=9.8, dt=0.05, h=9500.0)
ROWS = 120


def flight(sign: float = -1.0) -> float:
    """The apogee of Figure 31's scheme, density rho0 exp(sign y / 9500)."""
    p = FIG31
    m0 = p["dry"] + p["casing"] + p["mp"]
    bt = p["impulse"] / p["thrust"]
    dec = p["mp"] / bt
    area = math.pi * (p["d"] / 2) ** 2
    v = y = 0.0
    top = 0.0
    for n in range(ROWS):
        t = n * p["dt"]
        rho = p["rho0"] * math.exp(sign * y / p["h"])
        drag = 0.5 * p["cd"] * rho * area * v * abs(v)
        m = max(m0 - dec * t, m0 - p["mp"])
        f = (p["thrust"] if t < bt else 0.0) - m * p["g"] - drag
        a = f / m
        v = v + a * p["dt"]
        y = y + v * p["dt"] + 0.5 * a * p["dt"] ** 2
        top = max(top, y)
    return top


def sheet(path: Path, sign: str = "-") -> Path:
    wb = Workbook()
    ws = wb.active
    ws.title = "Web"
    p = FIG31
    inputs = [("Dry rocket mass (kg)", p["dry"]), ("Engine casing (kg)", p["casing"]),
              ("Propellant (kg)", p["mp"]), ("Thrust (N)", p["thrust"]),
              ("Impulse (N-s)", p["impulse"]), ("Diameter (m)", p["d"]),
              ("rho0 (kg/m^3)", p["rho0"]), ("Cd", p["cd"]), ("g (m/s^2)", p["g"]),
              ("dt (s)", p["dt"]), ("Scale height (m)", p["h"]),
              ("Starting mass (kg)", "=B3+B4+B5"), ("Burn time (s)", "=B7/B6"),
              ("Mass decrement (kg/s)", "=B5/B15"), ("Area (m^2)", "=PI()*(B8/2)^2"),
              ("Burnout mass (kg)", "=B14-B5")]
    for i, (label, v) in enumerate(inputs, 3):
        ws.cell(i, 1, label)
        ws.cell(i, 2, v)
    heads = ("t", "rho", "Fd", "Thrust", "M", "F", "a", "V", "Y")
    for j, h in enumerate(heads):
        ws.cell(20, 1 + j, h)
    first = 21
    for n in range(ROWS):
        r, q = first + n, first + n - 1
        row = {"A": 0 if n == 0 else f"=A{q}+$B$12",
               "B": "=$B$9" if n == 0 else f"=$B$9*EXP({sign}I{q}/$B$13)",
               "C": 0 if n == 0 else f"=0.5*$B$10*B{r}*$B$17*H{q}*ABS(H{q})",
               "D": f"=IF(A{r}<$B$15,$B$6,0)",
               "E": f"=MAX($B$14-$B$16*A{r},$B$18)",
               "F": f"=D{r}-E{r}*$B$11-C{r}",
               "G": f"=F{r}/E{r}",
               "H": f"=G{r}*$B$12" if n == 0 else f"=H{q}+G{r}*$B$12",
               "I": f"=H{r}*$B$12+0.5*G{r}*$B$12^2" if n == 0
               else f"=I{q}+H{r}*$B$12+0.5*G{r}*$B$12^2"}
        for col, v in row.items():
            ws[f"{col}{r}"] = v
    ws["K3"], ws["L3"] = "Apogee (m)", f"=MAX(I{first}:I{first + ROWS - 1})"
    wb.save(path)
    return path


def run(path):
    return validate(path, rubric=Rubric().with_parts(["web"]))


def test_reference_loop_is_figure_31s():
    assert round(flight(), 3) == 100.347            # REFERENCE.md, Figure 31


def test_figure_31_sheet_passes(tmp_path):
    rep = run(sheet(tmp_path / "ok.xlsx"))
    assert rep.passed, [c.message for c in rep.failed][:3]


def test_density_exponent_sign_is_named(tmp_path):
    rep = run(sheet(tmp_path / "plus.xlsx", sign="+"))
    assert not rep.passed
    ap = next(c for c in rep.checks if c.name == "Web Numerical: Apogee")
    assert ap.found == pytest.approx(flight(+1.0), rel=1e-9)
    roots = rep.mistakes()
    text = " ".join(c.message for c in roots)
    assert "density" in text.lower() and "exponent" in text and "sign" in text, text


def test_mass_decrement_times_the_row_number_is_named(tmp_path):
    """M = MAX(m0 - decrement x n, m0 - mp) with n the row's number, not its time: the
    propellant burns off 20 times too fast at dt = 0.05 s; named by the mass decrement."""
    from openpyxl import load_workbook
    path = sheet(tmp_path / "row.xlsx")
    wb = load_workbook(path)
    ws = wb["Web"]
    for n in range(ROWS):
        r = 21 + n
        assert ws[f"E{r}"].value == f"=MAX($B$14-$B$16*A{r},$B$18)"
        ws[f"E{r}"] = f"=MAX($B$14-$B$16*(ROW()-21),$B$18)"
    wb.save(path)
    rep = run(path)
    assert not rep.passed
    text = " ".join(c.message for c in rep.mistakes())
    assert "decrement" in text and "row's number" in text, text
