"""Helper cells a team adds between the paper's steps, each sheet laid out here by hand:

* Figure 22 with a thrust-to-weight cell, Vmax = (T/W - 1) g Bt over it;
* Figure 31 with its altitude step in a column of its own, dY = V dt + 1/2 a dt^2 and
  Y = Y_prev + dY (the height adds a helper column, which sits just left of it);
* an apogee cell that reads a defined name holding a typed 114.283 while the table beside
  it gives another number: the apogee is typed, and the part earns nothing.

The expected numbers are REFERENCE.md's (Figure 22: S = 105.05 m; Figure 31: 100.347 m at
5.05 s) and each sheet's own recurrence worked out in a loop here.
"""

from __future__ import annotations

import openpyxl
import pytest
from openpyxl.workbook.defined_name import DefinedName

from figure23 import flight
from figure31 import web_flight, web_sheet
from handmade import numerical_sheet
from rocketsheet.grading import Rubric, validate
from rowtable import fill_down, labelled


#: Figure 22's inputs in B1:B6 and Eq 1 to Eq 3 in B7:B9
FIGURE22_TOP = [("Total impulse", 17.0), ("Thrust duration", 1.65), ("Propellant mass", 0.025),
                ("g", 9.81), ("Drag effect factor d", 0.5), ("Lift-off mass mo", 0.246),
                ("Eq 1 mb", "=B6-B3/2"), ("Eq 2 W", "=B7*B4"), ("Eq 3 T", "=B1/B2")]


def test_simplified_with_a_thrust_to_weight_cell(tmp_path):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Simplified"
    labelled(ws, FIGURE22_TOP + [
                  ("T/W", "=B9/B8"), ("Eq 4 Vmax", "=(B10-1)*B4*B2"), ("Eq 6 Vav", "=B11/2"),
                  ("Eq 7 Sb", "=B12*B2"), ("Eq 8 Sc", "=B11^2/(2*B4)"), ("Eq 9 St", "=B13+B14"),
                  ("Eq 10 S", "=B15*B5")])
    wb.save(tmp_path / "s.xlsx")
    rep = validate(tmp_path / "s.xlsx", rubric=Rubric(parts=("simplified",)))
    assert rep.passed, [c.message for c in rep.failed]
    s = next(c for c in rep.checks if c.cell == "B16")
    mb = 0.246 - 0.025 / 2                               # Figure 22, Eq 1 to Eq 10
    vmax = (17.0 / 1.65 / (mb * 9.81) - 1) * 9.81 * 1.65
    want = 0.5 * (vmax / 2 * 1.65 + vmax ** 2 / (2 * 9.81))
    assert round(want, 2) == 105.05                      # REFERENCE.md, Figure 22
    assert s.found == pytest.approx(want, rel=1e-12)
    thrust = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 3"))
    assert thrust.cell == "B9"


def test_simplified_beside_a_column_of_differences_from_the_paper(tmp_path):
    # a team checks each equation against Figure 22's printed value: E holds the paper's
    # number, F = B - E; a Summary sheet links Vmax; neither is an equation of the method
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Simplified"
    labelled(ws, FIGURE22_TOP + [
                  ("Eq 4 Vmax", "=(B9/B8-1)*B4*B2"), ("Eq 6 Vav", "=B10/2"),
                  ("Eq 7 Sb", "=B11*B2"), ("Eq 8 Sc", "=B10^2/(2*B4)"), ("Eq 9 St", "=B12+B13"),
                  ("Eq 10 S", "=B14*B5")])
    paper = {7: 0.2335, 8: 2.291, 9: 10.303, 10: 56.62, 11: 28.31, 12: 46.71, 13: 163.39,
             14: 210.10, 15: 105.05}                      # REFERENCE.md, Figure 22
    for r, v in paper.items():
        ws[f"E{r}"], ws[f"F{r}"] = v, f"=B{r}-E{r}"
    summary = wb.create_sheet("Summary")
    summary["A1"], summary["B1"] = "Vmax (m/s)", "=Simplified!B10"
    wb.save(tmp_path / "s.xlsx")
    rep = validate(tmp_path / "s.xlsx", rubric=Rubric(parts=("simplified",)))
    assert rep.passed, [c.message for c in rep.failed]
    s = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 10"))
    assert s.cell == "B15" and round(s.found, 2) == 105.05
    roles = {r["role"]: r["cell"] for r in rep.input_roles["simplified"]}
    assert roles["d"] == "Simplified!B5"


def test_web_altitude_step_in_a_column_of_its_own(tmp_path):
    wb, ws = web_sheet("Method 4", dict(zip("DEFGHIJKLM", ("t", "M", "Thrust", "rho", "Fd", "F",
                                                          "a", "V", "dY", "Y"))), "M")
    ws["D2"], ws["E2"] = "at t (s)", "=INDEX(D21:D181,MATCH(E1,M21:M181,0))"
    fill_down(ws, 21, 161, {
        "D": ("=0", "=D{q}+$B$9"), "E": "=MAX($B$1-$B$12*D{r},$B$13)",
        "F": "=IF(D{r}<$B$11,$B$3,0)", "G": ("=$B$6", "=$B$6*EXP(-M{q}/$B$10)"),
        "H": ("=0", "=0.5*$B$7*G{r}*$B$14*K{q}*ABS(K{q})"), "I": "=F{r}-E{r}*$B$8-H{r}",
        "J": "=I{r}/E{r}", "K": ("=0+J{r}*$B$9", "=K{q}+J{r}*$B$9"),
        "L": "=K{r}*$B$9+0.5*J{r}*$B$9^2", "M": ("=0+L{r}", "=M{q}+L{r}")})
    wb.save(tmp_path / "w.xlsx")
    rep = validate(tmp_path / "w.xlsx", rubric=Rubric(parts=("web",)))
    assert rep.passed, [c.message for c in rep.failed]
    apogee, when = web_flight()
    assert round(apogee, 3) == 100.347 and round(when, 2) == 5.05    # REFERENCE.md
    found = next(c for c in rep.checks if c.cell == "E1")
    assert found.found == pytest.approx(apogee, rel=1e-12)
    assert all(s["passed"] for s in rep.input_sets["web"]) and len(rep.input_sets["web"]) >= 3


def test_an_apogee_read_from_a_name_holding_a_typed_number_earns_nothing(tmp_path):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    addr = numerical_sheet(ws, mistakes=("no_drag",))     # its own apogee: far above 114 m
    ws[addr["apogee"]] = "=ApogeeResult"
    wb.defined_names["ApogeeResult"] = DefinedName("ApogeeResult", attr_text="114.283")
    wb.save(tmp_path / "n.xlsx")
    rep = validate(tmp_path / "n.xlsx", rubric=Rubric(parts=("numerical",)))
    typed = next(c for c in rep.failed if c.name == "Numerical: typed results")
    assert typed.message.startswith("The apogee") and "hard-coded" in typed.message
    assert rep.score() == 0.0


def _given_work(tmp_path, mb_formula):
    """A GIVEN/WORK layout: mb, T/W = (I/Bt)/(mb g) with Eq 2 and Eq 3 inside it, Vmax over
    it, and S in one formula."""
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "M1 Analytical"
    labelled(ws, [("Total impulse", 17.0), ("Burn time", 1.65), ("Propellant mass", 0.025),
                  ("g", 9.81), ("Drag factor d", 0.5), ("Lift-off mass mo", 0.246),
                  ("mb", mb_formula), ("T/W", "=($B$1/$B$2)/(B7*$B$4)"),
                  ("Vmax", "=(B8-1)*$B$4*$B$2"),
                  ("S (answer)", "=(B9/2*$B$2+B9^2/(2*$B$4))*$B$5")])
    wb.save(tmp_path / "gw.xlsx")
    return validate(tmp_path / "gw.xlsx", rubric=Rubric(parts=("simplified",)))


def test_a_thrust_to_weight_cell_with_eq_2_and_3_inside_it(tmp_path):
    rep = _given_work(tmp_path, "=$B$6-$B$3/2")
    assert rep.passed, [c.message for c in rep.failed]
    s = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 10"))
    assert s.cell == "B10" and round(s.found, 2) == 105.05       # REFERENCE.md, Figure 22
    roles = {r["role"]: r["cell"] for r in rep.input_roles["simplified"]}
    assert roles["impulse"] == "M1 Analytical!B1" and roles["burn_time"] == "M1 Analytical!B2"


def test_a_wrong_mass_under_a_thrust_to_weight_cell_is_named(tmp_path):
    rep = _given_work(tmp_path, "=$B$6-$B$3")                     # mo - mp, not mo - mp/2
    eq1 = next(c for c in rep.failed if c.name.startswith("Simplified: Eq 1"))
    assert eq1.cell == "B7" and "mo - mp" in eq1.message


def test_an_apogee_that_adds_a_typed_allowance_to_a_short_table_earns_nothing(tmp_path):
    # the table stops at 2 s; the apogee cell adds a typed "coast allowance" that makes it
    # the right answer: more than any row of the table reaches
    full, short = max(flight(200)[0]), max(flight(41)[0])   # the table's own recurrence
    assert round(full, 3) == 114.283                  # REFERENCE.md, 1.65 s, t <= Bt
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    addr = numerical_sheet(ws, rows=41)
    ws["J1"], ws["K1"] = "Coast allowance (m)", full - short
    ws[addr["apogee"]] = f"=MAX(G21:G61)+K1"
    wb.save(tmp_path / "short.xlsx")
    rep = validate(tmp_path / "short.xlsx", rubric=Rubric(parts=("numerical",)))
    apogee = next(c for c in rep.checks if c.name == "Numerical: Apogee")
    assert apogee.found == pytest.approx(full, rel=1e-9) and not apogee.passed
    assert "typed allowance" in apogee.message
    assert rep.score() == 0.0


def test_web_burn_table_of_constant_thrust_and_a_coast_table(tmp_path):
    """Figure 31's table as a burn table with no IF (t = 0 ... 1.65 s, before the burn time
    1.665 s: the thrust cell, M = m0 - decrement x t) and, four rows below, a coast table
    (thrust 0, the burnout mass). The burn time (impulse / thrust) and the impulse are read
    through the decrement, mp / Bt; the flight is Figure 31's, 100.347 m at 5.05 s
    (REFERENCE.md)."""
    from figure31 import validated_figure31, web_sheet
    heads = dict(zip("ABCDEFGHI", ("t", "M", "Thrust", "rho", "Fd", "F", "a", "V", "Y")))
    wb, ws = web_sheet("Web", heads, "I")
    assert ws["B11"].value == "=B4/B3" and ws["B12"].value == "=B2/B11"
    # a French team's labels, which name no role: the roles come from the formulas
    ws["A3"], ws["A4"] = "Poussée moyenne", "Impulsion totale"
    ws["A11"], ws["A12"] = "Durée de poussée = I/F", "Décrément de masse"
    rows = [21 + n if n <= 33 else 25 + n for n in range(161)]   # a gap after the burn
    for n, r in enumerate(rows):
        burn = n <= 33                          # 33 x 0.05 = 1.65 < 17 / 10.21
        q = rows[n - 1] if n else None
        row = {"A": 0 if n == 0 else f"=A{q}+$B$9",
               "B": f"=$B$1-$B$12*A{r}" if burn else "=$B$13",
               "C": "=$B$3" if burn else 0,
               "D": "=$B$6" if n == 0 else f"=$B$6*EXP(-I{q}/$B$10)",
               "E": 0 if n == 0 else f"=0.5*$B$7*D{r}*$B$14*H{q}^2",
               "F": f"=C{r}-B{r}*$B$8-E{r}", "G": f"=F{r}/B{r}",
               "H": f"=G{r}*$B$9" if n == 0 else f"=H{q}+G{r}*$B$9",
               "I": f"=H{r}*$B$9+0.5*G{r}*$B$9^2" if n == 0
               else f"=I{q}+H{r}*$B$9+0.5*G{r}*$B$9^2"}
        for col, v in row.items():
            ws[f"{col}{r}"] = v
    ws["E1"] = f"=MAX(I21:I54,I59:I{rows[-1]})"
    validated_figure31(wb, tmp_path / "web.xlsx")
