"""The Web Numerical sheet's density rho0 exp(-y/H) with a scale height H that no atmosphere
has (950 m typed for Figure 31's 9500 m) is a named mistake, wherever H is typed: the air
would thin ten times too fast. With 9500 m the sheet passes: REFERENCE.md's Figure 31,
100.347 m at 5.05 s, worked out here with the scheme it states."""

from __future__ import annotations

import math

import openpyxl
import pytest

from rocketsheet.grading import Rubric, validate
from rowtable import fill_down

ROWS = 130
INPUTS = [("Dry mass (kg)", 0.245), ("Casing (kg)", 0.0241), ("Propellant (kg)", 0.0211),
          ("Thrust (N)", 10.21), ("Impulse (N s)", 17.0), ("Diameter (m)", 0.051),
          ("rho0 (kg/m3)", 1.22), ("Cd", 0.95), ("g (m/s2)", 9.8), ("dt (s)", 0.05)]


def _figure31(h_m: float) -> float:
    """Figure 31's scheme (REFERENCE.md): the apogee, m."""
    m0, mp, thrust, bt = 0.245 + 0.0241 + 0.0211, 0.0211, 10.21, 17.0 / 10.21
    area, dt = math.pi * 0.051 ** 2 / 4, 0.05
    v = y = best = 0.0
    for n in range(ROWS):
        t = n * dt
        m = max(m0 - mp / bt * t, m0 - mp)
        rho = 1.22 * math.exp(-y / h_m)
        a = ((thrust if t < bt else 0.0) - m * 9.8 - 0.5 * 0.95 * rho * area * v * v) / m
        v, y = v + a * dt, y + (v + a * dt) * dt + 0.5 * a * dt * dt
        best = max(best, y)
    return best


def _book(path, h_in_cell: float | None, h_typed: float | None = None):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Web Numerical"
    rows = INPUTS + ([("Scale height (m)", h_in_cell)] if h_in_cell else [])
    for r, (label, v) in enumerate(rows, start=1):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    ws["A12"], ws["B12"] = "Start mass", "=B1+B2+B3"
    ws["A13"], ws["B13"] = "Burn time", "=B5/B4"
    ws["A14"], ws["B14"] = "Decrement", "=B3/B13"
    ws["A15"], ws["B15"] = "Area", "=PI()*(B6/2)^2"
    h = "$B$11" if h_in_cell else f"{h_typed:g}"
    fill_down(ws, 2, ROWS, {
        "D": (0, "=D{q}+$B$10"), "E": "=IF(D{r}<$B$13,$B$4,0)",
        "F": "=MAX($B$12-$B$14*D{r},$B$12-$B$3)",
        "G": ("=$B$7", "=$B$7*EXP(-L{q}/" + h + ")"),
        "H": (0, "=0.5*$B$8*G{r}*$B$15*K{q}^2"), "I": "=E{r}-F{r}*$B$9-H{r}", "J": "=I{r}/F{r}",
        "K": ("=J{r}*$B$10", "=K{q}+J{r}*$B$10"),
        "L": ("=0.5*J{r}*$B$10^2+K{r}*$B$10", "=L{q}+K{r}*$B$10+0.5*J{r}*$B$10^2")})
    ws["A17"], ws["B17"] = "Apogee (m)", f"=MAX(L2:L{1 + ROWS})"
    wb.save(path)
    return path


def test_figure_31s_scale_height_passes(tmp_path):
    assert round(_figure31(9500.0), 3) == 100.347            # REFERENCE.md, Figure 31
    rep = validate(_book(tmp_path / "w.xlsx", 9500.0), rubric=Rubric(parts=("web",)))
    assert rep.passed, [c.message for c in rep.failed]
    apogee = next(c for c in rep.checks if c.name == "Web Numerical: Apogee")
    assert apogee.found == pytest.approx(_figure31(9500.0), rel=1e-9)


@pytest.mark.parametrize("in_cell", [True, False], ids=["in-a-cell", "typed-in-the-formula"])
def test_a_scale_height_no_atmosphere_has_is_named(tmp_path, in_cell):
    path = _book(tmp_path / "w.xlsx", 950.0 if in_cell else None,
                 None if in_cell else 950.0)
    rep = validate(path, rubric=Rubric(parts=("web",)))
    assert not rep.passed
    named = [c for c in rep.failed if "scale height" in c.message]
    assert named and "950 m" in named[0].message and "10 times too fast" in named[0].message
    # the table itself follows its own (wrong) scale height
    apogee = next(c for c in rep.checks if c.name == "Web Numerical: Apogee")
    assert apogee.found == pytest.approx(_figure31(950.0), rel=1e-9)
