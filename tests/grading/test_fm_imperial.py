"""A Fehskens-Malewicki sheet worked in consistent US units, as a team that thinks in feet
lays it out: masses in slug (or typed as weights in lb and divided by g where they are used),
lengths in ft, forces in lbf, rho in slug/ft^3, g in ft/s^2; every result in feet. The inputs
are the paper's (REFERENCE.md, method 3: 120.97 m for 1.65 s) converted here with the exact
factors, so the apogee in feet times 0.3048 is the appendix's closed form in SI."""

from __future__ import annotations

import openpyxl
import pytest

from fm_appendix import appendix_apogee
from rocketsheet.grading import Rubric, validate
from rowtable import labelled

FT, LB = 0.3048, 0.45359237                  # exact, by definition
LBF = LB * 9.80665                          # a pound under standard gravity
SLUG = LBF / FT
MO, MP, I, BT, D, RHO, CD, G = 0.246, 0.021, 17.0, 1.65, 0.051, 1.22, 0.95, 9.81
G_FT = G / FT                                        # 32.185 ft/s^2: 9.81 m/s^2 exactly


def _sheet(tmp_path, weights: bool):
    """Inputs in B1:B8 (mass, propellant, impulse, burn time, diameter, rho, Cd, g), then the
    appendix's steps; with ``weights`` the masses are typed in lb and divided by g."""
    mass = (MO / SLUG * G_FT, MP / SLUG * G_FT) if weights else (MO / SLUG, MP / SLUG)
    unit = "lb" if weights else "slug"
    mo, mp = ("(B1/B8)", "(B2/B8)") if weights else ("B1", "B2")
    rows = [(f"Launch mass ({unit})", mass[0]), (f"Propellant ({unit})", mass[1]),
            ("Impulse (lbf s)", I / LBF), ("Burn time (s)", BT), ("Diameter (ft)", D / FT),
            ("Air density (slug/ft^3)", RHO / (SLUG / FT ** 3)), ("Cd", CD), ("g (ft/s^2)", G_FT),
            ("F (lbf)", "=B3/B4"), ("m (slug)", f"={mo}-{mp}/2"), ("mb (slug)", f"={mo}-{mp}"),
            ("k (slug/ft)", "=0.5*B6*B7*PI()*B5^2/4"), ("q", "=SQRT(B12*(B9-B10*B8))"),
            ("vb (ft/s)", "=SQRT((B9-B10*B8)/B12)*TANH(B4/B10*B13)"),
            ("yb (ft)", "=B10/B12*LN(COSH(B4/B10*B13))"),
            ("yc (ft)", "=B11/(2*B12)*LN(B12*B14^2/(B11*B8)+1)"),
            ("tc (s)", "=SQRT(B11/(B8*B12))*ATAN(B14*SQRT(B12/(B8*B11)))"),
            ("Apogee (ft)", "=B15+B16")]
    wb = openpyxl.Workbook()
    wb.active.title = "FM (US units)"
    labelled(wb.active, rows)
    wb.save(tmp_path / "fm.xlsx")
    return validate(tmp_path / "fm.xlsx", rubric=Rubric(parts=("fm",)))


@pytest.mark.parametrize("weights", [False, True], ids=["slug", "lb over g"])
def test_fm_in_feet_is_judged_in_feet(tmp_path, weights):
    want_m = appendix_apogee(MO, MP, I, BT, D, RHO, CD, G)
    assert round(want_m, 2) == 120.97                      # REFERENCE.md, method 3, 1.65 s
    rep = _sheet(tmp_path, weights)
    assert rep.passed, [c.message for c in rep.failed]
    apogee = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Apogee = yb + yc")
    assert apogee.found * FT == pytest.approx(want_m, rel=1e-9)
    assert apogee.expected == pytest.approx(apogee.found, rel=1e-9)
    assert all(s["passed"] for s in rep.input_sets["fm"]) and len(rep.input_sets["fm"]) >= 3


def test_a_wrong_result_in_feet_is_reported_in_feet(tmp_path):
    rep = _sheet(tmp_path, False)
    ws_path = tmp_path / "fm.xlsx"
    wb = openpyxl.load_workbook(ws_path)
    wb.active["B16"] = "=B10/(2*B12)*LN(B12*B14^2/(B10*B8)+1)"     # yc over m, not mb
    wb.save(ws_path)
    rep = validate(ws_path, rubric=Rubric(parts=("fm",)))
    yc = next(c for c in rep.failed if c.name == "Fehskens-Malewicki: Coast altitude yc")
    assert yc.message.endswith("ft.") or " ft." in yc.message
    assert "instead of the burnout mass" in yc.message
