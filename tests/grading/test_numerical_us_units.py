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


def _us_book():
    us = {"rest": FIG23["rest"] / SLUG, "payload": FIG23["payload"] / SLUG,
          "mp": FIG23["mp"] / SLUG, "d": FIG23["d"] / FT, "rho": FIG23["rho"] / (SLUG / FT ** 3),
          "g": FIG23["g"] / FT, "impulse": FIG23["impulse"] / LBF}
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical (ft)"
    addr = numerical_sheet(ws, values=us, columns=("time", "thrust", "drag", "net", "acc",
                                                   "speed", "height"))
    return wb, ws, addr


def test_a_table_in_feet_is_judged_in_feet(tmp_path):
    wb, ws, addr = _us_book()
    wb.save(tmp_path / "us.xlsx")
    rep = validate(tmp_path / "us.xlsx", rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    apogee = next(c for c in rep.checks if c.name == "Numerical: Apogee")
    assert apogee.cell == addr["apogee"].replace("$", "")
    assert round(apogee.found * FT, 3) == 114.283


def test_an_apogee_in_metres_over_a_metres_copy_of_the_feet_is_judged_in_metres(tmp_path):
    """The table in feet, a column beside it of its heights x 0.3048, and the apogee cell
    "Apogee (m)" the MAX of that column: 114.283 m (REFERENCE.md), judged in metres, on the
    sheet's inputs and on the other input sets."""
    from openpyxl.utils import column_index_from_string, get_column_letter
    wb, ws, addr = _us_book()
    height = next(c for c in ws[20] if c.value == "Height (m)")
    col = get_column_letter(height.column)
    m_col = get_column_letter(column_index_from_string(col) + 2)
    rows = [r for r in range(21, ws.max_row + 1) if ws[f"{col}{r}"].value is not None]
    for r in rows:
        ws[f"{m_col}{r}"] = f"={col}{r}*0.3048"
    ws["H2"], ws["I2"] = "Apogee (m)", f"=MAX({m_col}{rows[0]}:{m_col}{rows[-1]})"
    ws[addr["apogee"].replace("$", "")] = None
    wb.save(tmp_path / "us_m.xlsx")
    rep = validate(tmp_path / "us_m.xlsx", rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    apogee = next(c for c in rep.checks if c.name == "Numerical: Apogee")
    assert apogee.cell == "I2" and round(apogee.found, 3) == 114.283
    assert round(rep.apogee_found_m, 3) == 114.283
