"""The usual mistakes of a Fehskens-Malewicki program are named in words, at the cell that
makes them: k without its 1/2, a coast time in degrees. The values compared are the appendix's
closed form worked out here (REFERENCE.md, method 3, 1.65 s: 120.97 m)."""

from __future__ import annotations

import math

import pytest
from openpyxl import load_workbook

from conftest import copy_into
from rocketsheet.grading import Rubric
from rocketsheet.grading import validate

SHEET = "Fehskens-Malewicki"
#: Figure 23's inputs, as the key types them: mo, mp, impulse, tb, d, rho, Cd, g
MO, MP, IMPULSE, TB, D, RHO, CD, G = 0.246, 0.021, 17.0, 1.65, 0.051, 1.22, 0.95, 9.81


def _changed(tmp_path, method_key_file, **cells):
    """The key's Fehskens-Malewicki sheet (B11 rho, B12 Cd, B18 A, B19 k, B22 vb, B25 tc)
    with ``cells`` written over."""
    path = copy_into(method_key_file, tmp_path)
    wb = load_workbook(path)
    ws = wb[SHEET]
    for other in [w for w in wb.worksheets if w is not ws]:
        wb.remove(other)            # the part alone: the other sheets only cost time
    assert ws["B19"].value.replace("$", "") == "=0.5*B11*B12*B18"
    assert "ATAN" in ws["B25"].value
    for cell, formula in cells.items():
        ws[cell] = formula
    wb.save(path)
    rep = validate(path, rubric=Rubric(parts=("fm",)))
    return rep, {c.name.split(": ", 1)[-1]: c for c in rep.checks}


def _coast_time(k):
    m, mb, f = MO - MP / 2, MO - MP, IMPULSE / TB
    vb = math.sqrt((f - m * G) / k) * math.tanh(TB / m * math.sqrt(k * (f - m * G)))
    return math.sqrt(mb / (G * k)) * math.atan(vb * math.sqrt(k / (G * mb)))


def test_k_without_its_half_is_named_at_k(tmp_path, method_key_file):
    rep, by = _changed(tmp_path, method_key_file, B19="=B11*B12*B18")
    assert not rep.passed
    k = by["k = 1/2 rho Cd A"]
    assert not k.passed and k.cell == "B19"
    assert k.found == pytest.approx(RHO * CD * math.pi * D * D / 4, rel=1e-12)
    assert "without the factor 1/2" in k.message
    # what it makes wrong is wrong only because of it
    vb = by["Burnout velocity vb"]
    assert not vb.passed and vb.downstream


def test_coast_time_in_degrees_is_named(tmp_path, method_key_file):
    rep, by = _changed(tmp_path, method_key_file,
                       B25="=SQRT(B17/(B13*B19))*DEGREES(ATAN(B22*SQRT(B19/(B13*B17))))")
    tc = by["Coast time tc"]
    assert not tc.passed and tc.cell == "B25"
    k = 0.5 * RHO * CD * math.pi * D * D / 4
    assert tc.found == pytest.approx(_coast_time(k) * 180 / math.pi, rel=1e-9)
    assert "degrees" in tc.message and "radians" in tc.message
    assert by["Apogee = yb + yc"].passed      # the altitudes take no angle


def test_diameter_as_radius_is_named_at_the_area(tmp_path, method_key_file):
    rep, by = _changed(tmp_path, method_key_file, B18="=PI()*B10^2")
    area = by["Frontal area A"]
    assert not area.passed and area.cell == "B18"
    assert area.found == pytest.approx(math.pi * D * D, rel=1e-12)
    assert "diameter is used as the radius" in area.message
    assert by["k = 1/2 rho Cd A"].downstream


def test_coast_time_with_atan2_is_the_coast_time(tmp_path, method_key_file):
    # ATAN2(1, x) is ATAN(x) (Excel's ATAN2(x_num, y_num)): the same coast time
    rep, by = _changed(tmp_path, method_key_file,
                       B25="=SQRT(B17/(B13*B19))*ATAN2(1,B22*SQRT(B19/(B13*B17)))")
    assert rep.passed, [c.message for c in rep.failed]
    tc = by["Coast time tc"]
    assert tc.passed and tc.cell == "B25"
    k = 0.5 * RHO * CD * math.pi * D * D / 4
    assert tc.found == pytest.approx(_coast_time(k), rel=1e-12)
    assert round(_coast_time(k), 2) == 3.72           # REFERENCE.md, method 3: 3.72 s


def test_a_gas_law_density_with_the_temperature_in_celsius_is_named(tmp_path):
    """rho = p/(R T) with T typed as 15 (degrees Celsius): 23.5 kg/m^3, no air density; the
    report names the temperature's unit (in kelvin, 288.15 K, the density is 1.225)."""
    from openpyxl import Workbook
    from rocketsheet.grading import Rubric, validate
    wb = Workbook()
    ws = wb.active
    ws.title = "FM"
    rows = [("Launch Mass", 0.246), ("Propellant Mass", 0.021), ("Diameter", 0.051),
            ("Air pressure p (Pa)", 101325), ("Air temperature (C)", 15),
            ("Gas constant R", 287.05), ("Cd", 0.95), ("g", 9.81), ("Total Impulse", 17),
            ("Thrust Duration", 1.65)]
    for r, (label, v) in enumerate(rows, start=3):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    cells = {"B14": "=$B$6/($B$8*$B$7)", "B15": "=PI()*$B$5^2/4", "B16": "=0.5*B14*$B$9*B15",
             "B17": "=$B$11/$B$12", "B18": "=$B$3-$B$4/2", "B19": "=$B$3-$B$4",
             "B20": "=SQRT(B16*(B17-B18*$B$10))",
             "B21": "=SQRT((B17-B18*$B$10)/B16)*TANH($B$12/B18*B20)",
             "B22": "=B18/B16*LN(COSH($B$12/B18*B20))",
             "B23": "=B19/(2*B16)*LN(B16*B21^2/(B19*$B$10)+1)",
             "B24": "=SQRT(B19/($B$10*B16))*ATAN(B21*SQRT(B16/($B$10*B19)))",
             "B25": "=B22+B23"}
    labels = {"B14": "rho = p/(R T)", "B21": "vb", "B22": "yb", "B23": "yc", "B24": "tc",
              "B25": "Apogee = yb + yc"}
    for ref, text in cells.items():
        ws[ref] = text
        ws[ref.replace("B", "A")] = labels.get(ref, "")
    wb.save(tmp_path / "fm.xlsx")
    rep = validate(tmp_path / "fm.xlsx", rubric=Rubric(parts=("fm",)))
    assert not rep.passed
    text = " ".join(c.message for c in rep.failed)
    assert "Celsius" in text and "kelvin" in text, text
    assert round(101325 / (287.05 * 288.15), 3) == 1.225          # sea level, in kelvin
