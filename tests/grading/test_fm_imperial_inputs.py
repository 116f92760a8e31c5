"""A Fehskens-Malewicki sheet in consistent US customary units (ft, lbf, slug, g = 32.174
ft/s^2) whose masses are weights in lb divided by g on an inputs sheet: g is read twice,
by the results and by the masses. Each input is found by what it does to the results, the
masses held while g moves, and the part passes in its own units."""

from __future__ import annotations

import pytest
from openpyxl import Workbook

from fm_appendix import appendix_apogee
from rocketsheet.grading import Rubric
from rocketsheet.grading import validate

LB_PER_KG, FT_PER_M, LBF_PER_N = 2.2046226, 3.2808399, 0.22480894
#: Figure 23's inputs (0.246 kg, 0.021 kg, 51 mm, 1.22 kg/m^3, 17 N s), in US units
W0, WP = 0.246 * LB_PER_KG, 0.021 * LB_PER_KG          # lb
G = 32.174                                              # ft/s^2
D_IN = 0.051 * FT_PER_M * 12                            # in
RHO = 1.22 / 515.379                                    # slug/ft^3
CD, IMPULSE, BT = 0.95, 17.0 * LBF_PER_N, 1.65


def _feet():
    return appendix_apogee(W0 / G, WP / G, IMPULSE, BT, D_IN / 12, RHO, CD, G)


def _book(path):
    wb = Workbook()
    i = wb.active
    i.title = "Inputs (US)"
    rows = [("Launch weight (lb)", W0), ("Propellant weight (lb)", WP), ("g (ft/s^2)", G),
            ("Launch mass (slug)", "=B2/B4"), ("Propellant mass (slug)", "=B3/B4"),
            ("Diameter (in)", D_IN), ("Area (ft^2)", "=PI()*(B7/12)^2/4"),
            ("Air density (slug/ft^3)", RHO), ("Cd", CD), ("Impulse (lbf s)", IMPULSE),
            ("Burn time (s)", BT)]
    for r, (label, value) in enumerate(rows, start=2):
        i.cell(r, 1, label)
        i.cell(r, 2, value)
    f = wb.create_sheet("FM (ft)")
    q = "'Inputs (US)'!"
    g, mo, mp, area, rho, cd, imp, bt = (f"{q}$B${r}" for r in (4, 5, 6, 8, 9, 10, 11, 12))
    lines = [
        ("m = mo - mp/2 (slug)", f"={mo}-{mp}/2"), ("mb = mo - mp (slug)", f"={mo}-{mp}"),
        ("k = 1/2 rho Cd A", f"=0.5*{rho}*{cd}*{area}"), ("F = I/tb (lbf)", f"={imp}/{bt}"),
        ("q", f"=SQRT(B4*(B5-B2*{g}))"),
        ("vb (ft/s)", f"=SQRT((B5-B2*{g})/B4)*TANH({bt}/B2*B6)"),
        ("yb (ft)", f"=B2/B4*LN(COSH({bt}/B2*B6))"),
        ("yc (ft)", f"=B3/(2*B4)*LN(B4*B7^2/(B3*{g})+1)"),
        ("tc (s)", f"=SQRT(B3/({g}*B4))*ATAN(B7*SQRT(B4/({g}*B3)))"),
        ("Apogee yb + yc (ft)", "=B8+B9"), ("Time of apogee (s)", f"={bt}+B10")]
    for r, (label, formula) in enumerate(lines, start=2):
        f.cell(r, 1, label)
        f.cell(r, 2, formula)
    wb.save(path)
    return path


def test_closed_form_in_feet_is_the_papers_apogee():
    # the same flight in SI (1 slug = 14.5939029 kg, 1 ft = 0.3048 m, 1 lbf = 4.4482216 N)
    si = appendix_apogee(W0 / G * 14.5939029, WP / G * 14.5939029, IMPULSE * 4.4482216, BT,
                         D_IN * 0.0254, RHO * 515.378818, CD, G * 0.3048)
    assert _feet() * 0.3048 == pytest.approx(si, rel=1e-6)
    # REFERENCE.md, method 3, 1.65 s: 120.97 m at g = 9.81 (32.174 ft/s^2 is 9.8066 m/s^2)
    assert si == pytest.approx(120.97, rel=1e-3)


def test_fm_in_us_units_with_masses_from_weights(tmp_path):
    rep = validate(_book(tmp_path / "team16.xlsx"), rubric=Rubric(parts=("fm",)))
    assert rep.passed, [c.message for c in rep.failed]
    inputs = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: inputs")
    assert inputs.passed, inputs.message
    roles = {r["role"]: r["cell"] for r in rep.input_roles["fm"]}
    assert roles["g"] == "Inputs (US)!B4"
    apogee = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Apogee = yb + yc")
    assert apogee.found == pytest.approx(_feet(), rel=1e-9)
