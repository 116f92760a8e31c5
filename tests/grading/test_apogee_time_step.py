"""The time of apogee is checked to the time step, wherever it reads its time from.

A team that finds the row of the apogee with MATCH and multiplies by Δt reads no cell of the
time column; MATCH counts rows from 1 while the table starts at t = 0, so MATCH(...)*Δt is one
step late. The sheet is laid out by hand (tests/handmade.py); the flight is worked out here
with a plain-Python loop of the paper's scheme (Figure 23, thrust while t <= Bt).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from openpyxl import Workbook

for _p in (Path(__file__).resolve().parent, Path(__file__).resolve().parents[1]):
    sys.path.insert(0, str(_p))
from handmade import FIG23, numerical_sheet  # noqa: E402

from fig23_loop import figure23_flight  # noqa: E402

from rocketsheet.grading import validate  # noqa: E402
from rocketsheet.grading.rubric import Rubric  # noqa: E402


def flight():
    """(apogee m, time of apogee s) of Figure 23's scheme, dt 0.05 s, 140 rows."""
    return figure23_flight(FIG23)


def sheet(path: Path, time_formula: str) -> Path:
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    a = numerical_sheet(ws, params_at=(3, 1))
    col, first = a["height_col"], a["first"]
    heights = f"${col}${first}:${col}${first + 139}"
    ws["D6"] = "Time of apogee (s)"
    ws["E6"] = "=" + time_formula.format(ap=a["apogee"], h=heights, dt=a["dt"])
    wb.save(path)
    return path


def check(rep):
    return next(c for c in rep.checks if c.name == "Numerical: Time of apogee")


def test_reference_loop_is_the_papers():
    apogee, _ = flight()
    assert round(apogee, 3) == 114.283            # REFERENCE.md, 1.65 s, t <= Bt


def test_match_times_dt_is_one_step_late(tmp_path):
    _, t_top = flight()
    rep = validate(sheet(tmp_path / "late.xlsx", "MATCH({ap},{h},0)*{dt}"),
                   rubric=Rubric().with_parts(["numerical"]))
    c = check(rep)
    assert not c.passed
    assert c.cell == "E6"
    assert c.found == pytest.approx(t_top + FIG23["dt"])
    assert "off-by-one" in c.message and "one time step" in c.message
    assert not rep.passed


def test_match_minus_one_times_dt_passes(tmp_path):
    _, t_top = flight()
    rep = validate(sheet(tmp_path / "ok.xlsx", "(MATCH({ap},{h},0)-1)*{dt}"),
                   rubric=Rubric().with_parts(["numerical"]))
    c = check(rep)
    assert c.passed and c.cell == "E6"
    assert c.found == pytest.approx(t_top)
