"""The time of apogee is checked to the time step, wherever it reads its time from.

A team that finds the row of the apogee with MATCH and multiplies by Δt reads no cell of the
time column; MATCH counts rows from 1 while the table starts at t = 0, so MATCH(...)*Δt is one
step late. The sheet is laid out by hand (tests/handmade.py); the flight is worked out here
with a plain-Python loop of the paper's scheme (Figure 23, thrust while t <= Bt).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest
from openpyxl import Workbook

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from handmade import FIG23, numerical_sheet  # noqa: E402

from rocketsheet.grading import validate  # noqa: E402
from rocketsheet.grading.rubric import Rubric  # noqa: E402


def flight():
    """(apogee m, time of apogee s) of Figure 23's scheme, dt 0.05 s, 140 rows."""
    p = FIG23
    m0 = p["rest"] + p["payload"]
    mb = m0 - p["mp"]
    area = math.pi * (p["d"] / 2) ** 2
    thrust = p["impulse"] / p["bt"]
    t = v = h = 0.0
    best = (0.0, 0.0)
    for n in range(1, 140):
        t = t + p["dt"]
        f = thrust if t <= p["bt"] + 1e-12 else 0.0        # 15-digit compare, as Excel
        m = m0 if f > 0 else mb
        drag = -0.5 * p["cd"] * p["rho"] * area * v * v
        a = (f - m * p["g"] + drag) / m
        v = v + a * p["dt"]
        h = h + v * p["dt"]
        if h > best[0]:
            best = (h, round(n * p["dt"], 10))
    return best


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
