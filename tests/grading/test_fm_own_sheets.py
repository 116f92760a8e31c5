"""The Fehskens-Malewicki program on a sheet a team lays out itself, in forms the key does
not use: vb as q/k tanh(q tb/m) with q = SQRT(k (F - m g)) and m = (mo + mb)/2; tanh, ln cosh
and atan spelled with SINH/COSH, EXP and ASIN; and every result in one long formula over the
inputs, the diameter typed in centimetres and converted
inside k (PI()*(D/100/2)^2). The expected apogee is the appendix's closed form worked out
here (REFERENCE.md, method 3, 1.65 s: 120.97 m)."""

from __future__ import annotations

import openpyxl
import pytest

from fm_appendix import appendix_apogee
from rocketsheet.grading import Rubric, validate
from rowtable import labelled

MO, MP, I, BT, D, RHO, CD, G = 0.246, 0.021, 17.0, 1.65, 0.051, 1.22, 0.95, 9.81
INPUTS = [("Launch mass (kg)", MO), ("Propellant (kg)", MP), ("Impulse (N s)", I),
          ("Burn time (s)", BT), ("Diameter (m)", D), ("Air density (kg/m3)", RHO),
          ("Cd", CD), ("g (m/s2)", G)]
M = "(B1-B2/2)"
Q = f"SQRT(B9*(B3/B4-{M}*B8))"
#: F, m, mb, k, q = SQRT(k (F - m g)) and x = tb q / m in B9:B14; yc and the apogee after vb, yb
STEPS = [("F (N)", "=B3/B4"), ("m (kg)", "=B1-B2/2"), ("mb (kg)", "=B1-B2"),
         ("k", "=0.5*B6*B7*PI()*B5^2/4"), ("q", "=SQRT(B12*(B9-B10*B8))"), ("x", "=B4/B10*B13")]
YC = ("yc (m)", "=B11/(2*B12)*LN(B12*B15^2/(B11*B8)+1)")
APOGEE = ("Apogee (m)", "=B16+B17")
FORMS = {
    "q over k": INPUTS + [
        ("Area (m2)", "=PI()*B5^2/4"), ("k", "=0.5*B6*B7*B9"), ("F (N)", "=B3/B4"),
        ("m (kg)", "=(B1+(B1-B2))/2"), ("mb (kg)", "=B1-B2"), ("q", "=SQRT(B10*(B11-B12*B8))"),
        ("vb (m/s)", "=B14/B10*TANH(B14*B4/B12)"), ("yb (m)", "=B12/B10*LN(COSH(B14*B4/B12))"),
        ("yc (m)", "=B13/(2*B10)*LN((B13*B8+B10*B15^2)/(B13*B8))"),
        ("tc (s)", "=SQRT(B13/(B8*B10))*ATAN(B15*SQRT(B10/(B13*B8)))"),
        ("Apogee (m)", "=B16+B17")],
    "one long formula each, cm": [(lab.replace("(m)", "(cm)"), v * 100 if lab.startswith(
        "Diameter") else v) for lab, v in INPUTS] + [
        ("k", "=0.5*B6*B7*PI()*(B5/100/2)^2"),
        ("vb (m/s)", f"=SQRT((B3/B4-{M}*B8)/B9)*TANH(B4/{M}*{Q})"),
        ("yb (m)", f"={M}/B9*LN(COSH(B4/{M}*{Q}))"),
        ("yc (m)", "=(B1-B2)/(2*B9)*LN(B9*B10^2/((B1-B2)*B8)+1)"),
        ("tc (s)", "=SQRT((B1-B2)/(B8*B9))*ATAN(B10*SQRT(B9/((B1-B2)*B8)))"),
        ("Apogee (m)", "=B11+B12")],
    # tanh x = SINH(x)/COSH(x); ln cosh x = x + LN((1 + EXP(-2x))/2), which no large x
    # overflows; atan u = ASIN(u / SQRT(1 + u^2))
    "sinh, cosh, asin": INPUTS + STEPS + [
        ("vb (m/s)", "=SQRT((B9-B10*B8)/B12)*SINH(B14)/COSH(B14)"),
        ("yb (m)", "=B10/B12*(B14+LN((1+EXP(-2*B14))/2))"),
        YC,
        ("tc (s)", "=SQRT(B11/(B8*B12))*ASIN(B15*SQRT(B12/(B8*B11))/SQRT(1+B15^2*B12/(B8*B11)))"),
        APOGEE],
    # tanh x = 1 - 2/(EXP(2x) + 1) and ln cosh x = x - LN(2) + LN(1 + EXP(-2x)): forms the
    # finder does not spell, found by their values; the LN(2) is no second log
    "1 - 2/(e^2x + 1), LN(2)": INPUTS + STEPS + [
        ("vb (m/s)", "=SQRT((B9-B10*B8)/B12)*(1-2/(EXP(2*B14)+1))"),
        ("yb (m)", "=B10/B12*(B14-LN(2)+LN(1+EXP(-2*B14)))"),
        YC, ("tc (s)", "=SQRT(B11/(B8*B12))*ATAN(B15*SQRT(B12/(B8*B11)))"), APOGEE],
}


@pytest.mark.parametrize("form", sorted(FORMS))
def test_a_teams_own_fm_sheet_is_graded(tmp_path, form):
    want = appendix_apogee(MO, MP, I, BT, D, RHO, CD, G)
    assert round(want, 2) == 120.97                   # REFERENCE.md, method 3, 1.65 s
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Method 3"
    labelled(ws, FORMS[form])
    wb.save(tmp_path / "fm.xlsx")
    rep = validate(tmp_path / "fm.xlsx", rubric=Rubric(parts=("fm",)))
    assert rep.passed, [c.message for c in rep.failed]
    apogee = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Apogee = yb + yc")
    assert apogee.found == pytest.approx(want, rel=1e-12)
    diameter = next(r for r in rep.input_roles["fm"] if r["cell"] == "Method 3!B5")
    assert diameter["si"] == pytest.approx(D, rel=1e-12)
    assert len(rep.input_sets["fm"]) >= 3 and all(s["passed"] for s in rep.input_sets["fm"])


def test_inputs_linked_from_another_sheet_and_read_there_too(tmp_path):
    # the FM sheet links its burn time (tb = Inputs!B4) and also reads the cell it links in
    # F = Inputs!B3/Inputs!B4: the burn time is Inputs!B4, whose move moves both
    rows = [("F (N)", "=Inputs!$B$3/Inputs!$B$4"), ("tb (s)", "=Inputs!$B$4"),
            ("m (kg)", "=Inputs!$B$1-Inputs!$B$2/2"), ("mb (kg)", "=Inputs!$B$1-Inputs!$B$2"),
            ("k", "=0.5*Inputs!$B$6*Inputs!$B$7*PI()*Inputs!$B$5^2/4"), ("g", "=Inputs!$B$8"),
            ("q", "=SQRT(B5*(B1-B3*B6))"), ("vb (m/s)", "=SQRT((B1-B3*B6)/B5)*TANH(B2/B3*B7)"),
            ("yb (m)", "=B3/B5*LN(COSH(B2/B3*B7))"), ("yc (m)", "=B4/(2*B5)*LN(B5*B8^2/(B4*B6)+1)"),
            ("tc (s)", "=SQRT(B4/(B6*B5))*ATAN(B8*SQRT(B5/(B6*B4)))"), ("Apogee (m)", "=B9+B10")]
    rep = _over_an_inputs_sheet(tmp_path, rows)
    assert rep.passed, [c.message for c in rep.failed]
    roles = {r["role"]: r["cell"] for r in rep.input_roles["fm"]}
    assert roles.get("burn_time") == "Inputs!B4"
    apogee = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Apogee = yb + yc")
    assert apogee.found == pytest.approx(appendix_apogee(MO, MP, I, BT, D, RHO, CD, G), rel=1e-12)


def test_an_apogee_in_one_formula_over_another_sheets_inputs_beside_its_vb(tmp_path):
    # vb, then yb + yc in one formula, each reading the Inputs sheet directly: a program (its
    # vb is on its sheet), not a comparison sheet's lone formula over another sheet's inputs
    q = "SQRT(B1*(B4-B2*Inputs!$B$8))"
    vb = f"SQRT((B4-B2*Inputs!$B$8)/B1)*TANH(Inputs!$B$4/B2*{q})"
    rep = _over_an_inputs_sheet(tmp_path, [
                  ("k", "=0.5*Inputs!$B$6*Inputs!$B$7*PI()*Inputs!$B$5^2/4"),
                  ("m", "=Inputs!$B$1-Inputs!$B$2/2"), ("mb", "=Inputs!$B$1-Inputs!$B$2"),
                  ("F", "=Inputs!$B$3/Inputs!$B$4"), ("vb (m/s)", "=" + vb),
                  ("Apogee (m)", f"=B2/B1*LN(COSH(Inputs!$B$4/B2*{q}))"
                                 f"+B3/(2*B1)*LN(B1*({vb})^2/(B3*Inputs!$B$8)+1)"),
                  ("tc (s)", "=SQRT(B3/(Inputs!$B$8*B1))*ATAN(B5*SQRT(B1/(Inputs!$B$8*B3)))")])
    assert rep.passed, [c.message for c in rep.failed]
    apogee = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Apogee = yb + yc")
    assert apogee.cell == "B6"
    assert apogee.found == pytest.approx(appendix_apogee(MO, MP, I, BT, D, RHO, CD, G), rel=1e-12)


def _over_an_inputs_sheet(tmp_path, rows):
    """validate (the FM part) of a workbook of INPUTS on a sheet "Inputs" and ``rows`` on a
    sheet "Method 3"."""
    wb = openpyxl.Workbook()
    wb.active.title = "Inputs"
    labelled(wb.active, INPUTS)
    labelled(wb.create_sheet("Method 3"), rows)
    wb.save(tmp_path / "fm.xlsx")
    return validate(tmp_path / "fm.xlsx", rubric=Rubric(parts=("fm",)))
