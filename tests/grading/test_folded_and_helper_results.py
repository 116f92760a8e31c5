"""Results a team computes through cells of its own, each sheet laid out here by hand:

* Figure 22 with Eq 1 and Eq 2 written inside Eq 4, Vmax = (T/(g (mo - mp/2)) - 1) g Bt, and
  S in one formula: Eq 1 and Eq 2 are credited as Eq 4 is, and Eq 4 with mo - mp is wrong;
* a Numerical table with an apex helper column (the height of the row where the speed turns
  negative, "" elsewhere) whose MAX is the apogee;
* a Numerical table with an altitude-above-sea-level column (elevation + height), whose MAX
  minus the elevation is the apogee; forgetting to take the elevation away is wrong.

Expected numbers: REFERENCE.md (Figure 22: 105.05 m; method 2: 114.283 m) and the sheets'
recurrences worked out here (tests/helpers/figure23.flight)."""

from __future__ import annotations

import openpyxl
import pytest

from figure23 import flight
from handmade import numerical_sheet
from rocketsheet.grading import Rubric, validate
from rowtable import labelled

COLUMNS = ("time", "thrust", "drag", "net", "acc", "speed", "height")   # A..G, rows 21..160


#: Figure 22's inputs in B1:B6 (REFERENCE.md: S = 105.05 m)
FIGURE22_INPUTS = [("Total impulse", 17.0), ("Thrust duration", 1.65),
                   ("Propellant mass", 0.025), ("g", 9.81), ("Drag effect factor d", 0.5),
                   ("Lift-off mass mo", 0.246)]


def _method1(path, rows):
    """A Method 1 sheet of Figure 22's inputs and ``rows`` below them, validated alone."""
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Method 1"
    labelled(ws, FIGURE22_INPUTS + rows)
    wb.save(path)
    return validate(path, rubric=Rubric(parts=("simplified",)))


def _simplified(path, burnout="B6-B3/2", thrust="B7"):
    return _method1(path, [("Thrust", "=B1/B2"),
                           ("Vmax", f"=({thrust}/(B4*({burnout}))-1)*B4*B2"),
                           ("Apogee S", "=B5*(B8^2/(2*B4)+B8*B2/2)")])


def test_eq_1_and_eq_2_inside_vmax_are_credited_with_it(tmp_path):
    rep = _simplified(tmp_path / "s.xlsx")
    assert rep.passed, [c.message for c in rep.failed]
    mb = 0.246 - 0.025 / 2                                          # Figure 22, Eq 1 to 10
    vmax = (17.0 / 1.65 / (mb * 9.81) - 1) * 9.81 * 1.65
    want = 0.5 * (vmax / 2 * 1.65 + vmax ** 2 / (2 * 9.81))
    assert round(want, 2) == 105.05                                 # REFERENCE.md
    eq = {c.name.split(" ")[2]: c for c in rep.checks if c.name.startswith("Simplified: Eq ")}
    assert eq["1"].passed and "Eq 4" in eq["1"].message
    assert eq["10"].found == pytest.approx(want, rel=1e-12)


def test_eq_1_to_eq_3_inside_vmax_are_credited_with_it(tmp_path):
    rep = _simplified(tmp_path / "s.xlsx", thrust="(B1/B2)")       # B7 left unread
    assert rep.passed, [c.message for c in rep.failed]
    eq3 = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 3"))
    assert "Eq 4" in eq3.message


def test_eq_1_inside_vmax_with_the_whole_propellant_is_wrong(tmp_path):
    rep = _simplified(tmp_path / "s.xlsx", burnout="B6-B3")
    assert not rep.passed
    eq4 = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 4"))
    vmax = (17.0 / 1.65 / ((0.246 - 0.025) * 9.81) - 1) * 9.81 * 1.65
    assert not eq4.passed and eq4.found == pytest.approx(vmax, rel=1e-12)


def _numerical(path, helper, apogee, extra=None):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    addr = numerical_sheet(ws, columns=COLUMNS)
    for r in range(21, 161):
        ws[f"H{r}"] = helper(r)
    for cell, value in (extra or {}).items():
        ws[cell] = value
    ws[addr["apogee"]] = apogee
    wb.save(path)
    return validate(path, rubric=Rubric(parts=("numerical",)))


def _apogee(rep):
    return next(c for c in rep.checks if c.name == "Numerical: Apogee")


def test_an_apogee_over_an_apex_helper_column(tmp_path):
    rep = _numerical(tmp_path / "apex.xlsx",
                     lambda r: "" if r == 21 else f'=IF(AND(F{r - 1}>0,F{r}<=0),G{r - 1},"")',
                     "=MAX(H21:H160)")
    assert rep.passed, [c.message for c in rep.failed]
    heights, _ = flight()
    assert round(max(heights), 3) == 114.283                        # REFERENCE.md
    assert _apogee(rep).cell == "E1" and _apogee(rep).found == pytest.approx(max(heights))


SITE = {"J1": "Launch site elevation (m)", "K1": 350.0}


def test_an_apogee_over_an_altitude_above_sea_level(tmp_path):
    rep = _numerical(tmp_path / "asl.xlsx", lambda r: f"=$K$1+G{r}", "=MAX(H21:H160)-$K$1",
                     SITE)
    assert rep.passed, [c.message for c in rep.failed]
    assert _apogee(rep).found == pytest.approx(max(flight()[0]), rel=1e-12)


def test_an_altitude_above_sea_level_is_no_apogee(tmp_path):
    rep = _numerical(tmp_path / "asl.xlsx", lambda r: f"=$K$1+G{r}", "=MAX(H21:H160)", SITE)
    assert not rep.passed
    assert not _apogee(rep).passed


def test_a_thrust_cut_off_at_the_impulse_cell_is_named(tmp_path):
    # the thrust compares the time with the impulse (17) instead of the burn time (1.65 s)
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    addr = numerical_sheet(ws, columns=COLUMNS)
    for r in range(21, 161):
        ws[f"B{r}"] = f"=IF(A{r}<={addr['impulse']},{addr['thrust']},0)"
    wb.save(tmp_path / "cut.xlsx")
    rep = validate(tmp_path / "cut.xlsx", rubric=Rubric(parts=("numerical",)))
    assert not rep.passed
    burn = next(c for c in rep.checks if c.name == "Numerical: Burn time")
    assert not burn.passed and "the impulse" in burn.message and "burn time" in burn.message
    assert burn.cell == addr["impulse"].replace("$", "")


def test_a_coast_time_step_typed_in_is_named(tmp_path):
    # the coast rows' time adds a typed 0.1 where the burn rows add the Δt cell (0.05 s)
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    numerical_sheet(ws, columns=COLUMNS)
    for r in range(56, 161):                     # row 55 is t = 1.7 s, the first coasting
        ws[f"A{r}"] = f"=A{r - 1}+0.1"
    wb.save(tmp_path / "dt.xlsx")
    rep = validate(tmp_path / "dt.xlsx", rubric=Rubric(parts=("numerical",)))
    time = next(c for c in rep.checks if c.name == "Numerical: Time column")
    assert not time.passed and time.cell == "A56"
    assert "typed 0.1" in time.message and "coast rows" in time.message


def _vmax_by_impulse(path, mass="B8"):
    # Vmax = I/mb - g Bt: Eq 4 written with the impulse, a form the finder does not read
    return _method1(path, [("Thrust", "=B1/B2"), ("mb", "=B6-B3/2"),
                           ("Vmax", f"=B1/{mass}-B4*B2"),
                           ("Apogee S", "=B5*(B9^2/(2*B4)+B9*B2/2)")])


def test_a_simplified_in_a_form_no_finder_reads_is_graded_by_its_values(tmp_path):
    rep = _vmax_by_impulse(tmp_path / "s.xlsx")
    assert rep.passed, [c.message for c in rep.failed]
    s = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 10"))
    mb = 0.246 - 0.025 / 2
    vmax = 17.0 / mb - 9.81 * 1.65                      # (T/mb - g) Bt, T = I/Bt
    assert s.found == pytest.approx(0.5 * (vmax ** 2 / (2 * 9.81) + vmax * 1.65 / 2))
    runs = rep.input_sets["simplified"]                 # run again on other inputs
    assert len(runs) >= 3 and all(run["passed"] for run in runs)


def test_the_same_form_over_the_launch_mass_is_wrong(tmp_path):
    rep = _vmax_by_impulse(tmp_path / "s.xlsx", mass="B6")
    assert not rep.passed
    assert not next(c for c in rep.checks if c.name.startswith("Simplified: Eq 10")).passed
