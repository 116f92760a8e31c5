"""Figure 23's table worked in consistent US units (slug, ft, lbf, slug/ft^3, g in ft/s^2):
the paper's inputs converted here with the exact factors, so the table's apogee in feet
times 0.3048 is REFERENCE.md's 114.283 m (1.65 s, t <= Bt), and the apogee cell, the
table's largest height in feet, is the table's result."""

from __future__ import annotations

import openpyxl
import pytest

from handmade import FIG23, numerical_sheet
from rocketsheet.grading import Rubric, validate

FT, LB = 0.3048, 0.45359237                    # exact, by definition
LBF = LB * 9.80665
SLUG = LBF / FT


def test_a_table_in_feet_is_judged_in_feet(tmp_path):
    us = {"rest": FIG23["rest"] / SLUG, "payload": FIG23["payload"] / SLUG,
          "mp": FIG23["mp"] / SLUG, "d": FIG23["d"] / FT, "rho": FIG23["rho"] / (SLUG / FT ** 3),
          "g": FIG23["g"] / FT, "impulse": FIG23["impulse"] / LBF}
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical (ft)"
    addr = numerical_sheet(ws, values=us, columns=("time", "thrust", "drag", "net", "acc",
                                                   "speed", "height"))
    wb.save(tmp_path / "us.xlsx")
    rep = validate(tmp_path / "us.xlsx", rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    apogee = next(c for c in rep.checks if c.name == "Numerical: Apogee")
    assert apogee.cell == addr["apogee"].replace("$", "")
    assert round(apogee.found * FT, 3) == 114.283
