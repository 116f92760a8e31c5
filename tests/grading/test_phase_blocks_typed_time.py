"""A burn table over a coast table, each with its own phase written into its formulas (the
thrust cell is the thrust in every burn row and 0 in every coast row, no IF on the time), and
the time typed as a fill series that no formula reads: the time column is found among the
typed numbers beside the speed (0, 0.05, 0.1, ... stepping by Δt), and the table graded as
one (REFERENCE.md, method 2: 114.283 m; the flight is fig23_loop's plain loop)."""

from __future__ import annotations

import openpyxl
import pytest

from fig23_loop import figure23_flight
from rocketsheet.grading import Rubric, validate
from rowtable import fill_down

INPUTS = {"rest": 0.246, "payload": 0.0, "mp": 0.021, "d": 0.051, "rho": 1.22, "g": 9.81,
          "cd": 0.95, "dt": 0.05, "impulse": 17.0, "bt": 1.65}
BURN, COAST = 34, 136          # t = 0 .. 1.65 s, then 1.70 .. 8.45 s


def _book(path):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    typed = [("Launch mass (kg)", INPUTS["rest"]), ("Propellant (kg)", INPUTS["mp"]),
             ("Burnout mass (kg)", "=B1-B2"), ("Diameter (m)", INPUTS["d"]),
             ("Area (m2)", "=PI()*B4^2/4"), ("rho", INPUTS["rho"]), ("Cd", INPUTS["cd"]),
             ("g", INPUTS["g"]), ("dt (s)", INPUTS["dt"]), ("Impulse (N s)", INPUTS["impulse"]),
             ("Burn time (s)", INPUTS["bt"]), ("Thrust (N)", "=B10/B11")]
    for r, (label, v) in enumerate(typed, start=1):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    drag = "=-0.5*$B$7*$B$6*$B$5*G{q}^2"
    common = {"E": "=B{r}-D{r}*$B$8+C{r}", "F": "=E{r}/D{r}"}
    last = fill_down(ws, 20, BURN, {
        "A": lambda i: round(i * INPUTS["dt"], 10), "B": "=$B$12", "C": (0, drag),
        "D": "=$B$1", **common, "G": (0, "=G{q}+F{r}*$B$9"), "H": (0, "=H{q}+G{r}*$B$9")})
    # the coast table under its own title and headings, its first row reading the burn
    # table's last
    ws[f"A{last + 2}"] = "Coast phase (engine off)"
    ws[f"A{last + 3}"], ws[f"G{last + 3}"], ws[f"H{last + 3}"] = "t (s)", "V (m/s)", "H (m)"
    seed = last + 4
    fill_down(ws, seed, COAST, {
        "A": lambda i: round((BURN + i) * INPUTS["dt"], 10), "B": lambda i: 0,
        "C": (drag.replace("{q}", str(last)), drag), "D": "=$B$3", **common,
        "G": (f"=G{last}+F{seed}*$B$9", "=G{q}+F{r}*$B$9"),
        "H": (f"=H{last}+G{seed}*$B$9", "=H{q}+G{r}*$B$9")})
    ws["A14"], ws["B14"] = "Apogee (m)", f"=MAX(H20:H{seed + COAST - 1})"
    wb.save(path)
    return path


def test_phase_blocks_with_a_typed_time_are_one_table(tmp_path):
    rep = validate(_book(tmp_path / "t.xlsx"), rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed][:3]
    apogee, _ = figure23_flight(INPUTS, rows=BURN + COAST)
    assert round(apogee, 3) == 114.283                      # REFERENCE.md, method 2
    assert rep.apogee_found_m == pytest.approx(apogee, rel=1e-9)
    assert any("fill series" in n for n in rep.notes)
    assert all(s["passed"] for s in rep.input_sets["numerical"])
