"""Small parts written as a few long formulas, the way some teams write them: the
Simplified's S in one formula beside its own Vmax cell, and Fehskens-Malewicki's apogee and
coast time each in one formula (vb, yb and yc inside). Each is graded as the program it is,
the steps no cell holds computed inside the formula that holds them. Expected numbers:
REFERENCE.md (Figure 22: S = 105.05 m; method 3 at 1.65 s: 120.97 m and 3.72 s), and the
appendix's closed form written out in tests/grading/fm_appendix.py."""

from __future__ import annotations

import math

import pytest
from openpyxl import Workbook

from fm_appendix import appendix_apogee
from rocketsheet.grading import Rubric, validate


def _inputs(ws, rows):
    for r, (label, v) in enumerate(rows, start=4):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)


def test_simplified_in_one_formula_beside_another_parts_thrust(tmp_path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Method 1"
    _inputs(ws, [("Total Impulse", 17.0), ("Thrust Duration", 1.65), ("Engine Mass", 0.0471),
                 ("Propellant Mass", 0.025), ("g", 9.81), ('Drag effect factor "d"', 0.5),
                 ("Model + Engine", 0.235), ("Wires + Payload", 0.011)])
    ws["A13"], ws["B13"] = "Lift-off mass (mo)", "=B10+B11"
    # B4 I, B5 Bt, B7 mp, B8 g, B9 d, B13 mo
    vmax = "(($B$4/$B$5)/(($B$13-$B$7/2)*$B$8)-1)*$B$8*$B$5"
    ws["A15"], ws["B15"] = "S (one formula)", f"=({vmax}/2*$B$5+({vmax})^2/(2*$B$8))*$B$9"
    ws["A16"], ws["B16"] = "Vmax at burnout", f"={vmax}"
    other = wb.create_sheet("Method 2")           # another part's thrust, I / Bt
    other["A2"], other["B2"], other["B3"] = "Thrust (N)", "='Method 1'!B4/'Method 1'!B5", 0
    wb.save(tmp_path / "s.xlsx")
    rep = validate(tmp_path / "s.xlsx", rubric=Rubric(parts=("simplified",)))
    assert rep.passed, [c.message for c in rep.failed]
    s = next(c for c in rep.checks if c.cell == "B15" and c.passed)
    assert round(s.found, 2) == 105.05          # REFERENCE.md, Figure 22, Eq 10
    assert any("computed inside" in c.message for c in rep.checks)


def test_fm_apogee_and_coast_time_each_in_one_formula(tmp_path):
    wb = Workbook()
    ws = wb.active
    ws.title = "FM"
    _inputs(ws, [("Lift-off mass mo", 0.246), ("Propellant mass mp", 0.021),
                 ("Body diameter", 0.051), ("Frontal area A", "=PI()*$B$6^2/4"),
                 ("Air density rho", 1.22), ("Drag coefficient Cd", 0.95), ("g", 9.81),
                 ("Total impulse", 17.0), ("Burn time", 1.65)])
    k = "(0.5*$B$8*$B$9*$B$7)"
    m, mb, f = "($B$4-$B$5/2)", "($B$4-$B$5)", "($B$11/$B$12)"
    x = f"($B$12/{m}*SQRT({k}*({f}-{m}*$B$10)))"
    vb = f"(SQRT(({f}-{m}*$B$10)/{k})*TANH({x}))"
    ws["A14"], ws["B14"] = "Apogee yb + yc", \
        f"={m}/{k}*LN(COSH({x}))+{mb}/(2*{k})*LN({k}*{vb}^2/({mb}*$B$10)+1)"
    ws["A15"], ws["B15"] = "Coast time tc", \
        f"=SQRT({mb}/($B$10*{k}))*ATAN({vb}*SQRT({k}/($B$10*{mb})))"
    wb.save(tmp_path / "fm.xlsx")
    rep = validate(tmp_path / "fm.xlsx", rubric=Rubric(parts=("fm",)))
    assert rep.passed, [c.message for c in rep.failed]
    found = {c.cell: c.found for c in rep.checks if c.passed and c.cell}
    want = appendix_apogee(0.246, 0.021, 17.0, 1.65, 0.051, 1.22, 0.95, 9.81)
    assert round(want, 2) == 120.97 and found["B14"] == pytest.approx(want, rel=1e-9)
    kk = 0.5 * 1.22 * 0.95 * math.pi * 0.051 ** 2 / 4
    mm, mbb, ff = 0.246 - 0.021 / 2, 0.246 - 0.021, 17.0 / 1.65
    vbb = math.sqrt((ff - mm * 9.81) / kk) * math.tanh(1.65 / mm * math.sqrt(kk * (ff - mm * 9.81)))
    tc = math.sqrt(mbb / (9.81 * kk)) * math.atan(vbb * math.sqrt(kk / (9.81 * mbb)))
    assert round(tc, 2) == 3.72 and found["B15"] == pytest.approx(tc, rel=1e-9)
