"""More ways teams write a table's rows, each read for what it computes:
- a weight column IF(t <= Bt, mo, mb) * g with no mass column, the acceleration dividing by
  the same IF (g was not found, so the re-runs on other inputs kept g = 9.81);
- Figure 31's mass as mo - decrement x MIN(t, Bt), with a starting mass that adds the
  propellant to the dry mass and the casing (the propellant was taken for a third part of
  the dry mass as well, so no input set could be written into the sheet);
- Figure 31's sheet in consistent US units (slug, ft, lbf, g in ft/s^2) with a starting
  mass of dry + casing + propellant (the dry mass and the casing were read in kilograms);
- speed and height as running sums, V = SUM(a from the first row to this one) x dt (no
  column reads its own previous row: no table was found);
- the propellant typed in grams and converted where it is subtracted, mo - mp/1000 and
  Figure 22's mo - (mp/1000)/2 (read as a propellant of 21 kg, "grams entered as
  kilograms", though the sheet converts them);
- and mistakes they hide, named: the thrust compared with the delay time instead of the
  burn time, as (t <= delay) x T (the thrust column was found wrong, with no word of why)
  and as IF(t <= delay, T, 0) with T = I / Bt (the two times were added into a burn time of
  6.65 s, and every column failed); the burnout mass as
  the launch mass less the whole engine's mass, the propellant input beside it unread (it
  passed: the table was judged on a propellant of 0.0471 kg); the time of apogee taken at
  the row of the max speed (it passed: a cell reading no height was not taken for the time
  of apogee, and the time column was judged instead).
"""

from __future__ import annotations

import pytest

from template_fill import filled_and_edited
from rocketsheet.grading import Rubric, validate
from rocketsheet.sheets import layout

NT, WT = layout.NUMERICAL_TABLE, layout.WEB_TABLE


def _report(tmp_path, template, edit):
    return validate(filled_and_edited(template, tmp_path, edit), "fast", rubric=Rubric())


def _passes_with_the_papers_apogee(rep) -> None:
    """The sheet passes, with Figure 23's apogee (REFERENCE.md, method 2: 114.283 m), and
    follows the reference on every other input set it was run on."""
    assert rep.passed, [c.message for c in rep.failed][:3]
    assert round(rep.apogee_found_m, 3) == 114.283
    runs = rep.input_sets["numerical"]
    assert len(runs) >= 3 and all(r["passed"] for r in runs)


def _weight_column(wb):
    n = wb["Numerical"]
    n["A14"] = "Local constant"                  # a label that names no role: g by structure
    for r in range(NT.first_row, NT.first_row + 126):
        mass = f"IF(C{r}>0,$B$8,$B$10)"
        n[f"E{r}"] = f"=-{mass}*$B$14"                 # the weight, signed, in newtons
        n[f"F{r}"] = f"=C{r}+E{r}+D{r}"
        n[f"G{r}"] = f"=F{r}/{mass}"


@pytest.mark.slow
def test_weight_column_of_the_phase_mass_times_g(tmp_path, paper_template_file):
    rep = _report(tmp_path, paper_template_file, _weight_column)
    _passes_with_the_papers_apogee(rep)
    assert ("g", "Numerical!B14") in {(r["role"], r["cell"]) for r in rep.input_roles["numerical"]}


def _web_mass_min(wb):
    w = wb["Web Numerical"]
    w["A5"], w["B5"] = "Dry mass", 0.245                       # Figure 31's three masses
    w["A6"], w["B6"] = "Engine casing", 0.0241
    w["B7"] = "=$B$5+$B$6+$B$8"
    for r in range(WT.first_row, WT.first_row + 121):
        w[f"F{r}"] = f"=$B$7-$B$13*MIN(B{r},$B$11)"


@pytest.mark.slow
def test_web_mass_falling_until_the_burn_time_by_min(tmp_path, paper_template_file):
    rep = _report(tmp_path, paper_template_file, _web_mass_min)
    assert rep.passed, [c.message for c in rep.failed][:3]
    web = {c.name: c for c in rep.checks if c.part == "web"}
    apogee = next(c for n, c in web.items() if n.endswith("Apogee"))
    assert round(apogee.found, 3) == 100.347                       # REFERENCE.md, Figure 31
    roles = {(r["role"], r["cell"]) for r in rep.input_roles["web"]}
    assert ("mp", "Web Numerical!B8") in roles and ("dry", "Web Numerical!B5") in roles
    assert all(r["passed"] for r in rep.input_sets["web"]) and len(rep.input_sets["web"]) >= 3


def _propellant_in_grams(wb):
    n = wb["Numerical"]
    n["A9"], n["B9"], n["C9"] = "Propellant", 21, "g"
    n["B10"] = "=$B$8-$B$9/1000"
    s = wb["Simplified"]
    s["A10"], s["B10"], s["C10"] = "Propellant Mass", 25, "g"
    s["C19"] = "=$B$17-($B$10/1000)/2"


@pytest.mark.slow
def test_propellant_in_grams_converted_where_it_is_subtracted(tmp_path, paper_template_file):
    rep = _report(tmp_path, paper_template_file, _propellant_in_grams)
    assert rep.passed, [c.message for c in rep.failed][:3]
    assert round(rep.apogee_found_m, 3) == 114.283                 # REFERENCE.md, method 2
    simplified = next(c for c in rep.checks if c.part == "simplified" and
                      c.name.startswith("Simplified: Eq 10"))
    assert round(simplified.found, 2) == 105.05                    # REFERENCE.md, Figure 22
    roles = {r["role"]: r for r in rep.input_roles["numerical"]}
    assert roles["mp"]["cell"] == "Numerical!B9" and roles["mp"]["si"] == 0.021


def _thrust_until_the_delay(wb):
    n = wb["Numerical"]
    n["A22"], n["B22"], n["C22"] = "Delay time", 5, "s"
    for r in range(NT.first_row, NT.first_row + 126):
        n[f"C{r}"] = f"=(B{r}<=$B$22)*$B$21"


@pytest.mark.slow
def test_thrust_compared_with_the_delay_time_is_named(tmp_path, paper_template_file):
    rep = _report(tmp_path, paper_template_file, _thrust_until_the_delay)
    bad = [c for c in rep.failed if c.name == "Numerical: Thrust column"]
    assert bad, [c.name for c in rep.failed]
    assert "stays on until t = 5 s" in bad[0].message            # 100 steps of 0.05 s
    assert "Numerical!B22 (Delay time, 5)" in bad[0].message


#: 1 slug, 1 ft, 1 lbf and 1 slug/ft^3 in SI (NIST SP 811)
SLUG, FT, LBF, SLUG_FT3 = 14.59390294, 0.3048, 4.4482216152605, 515.3788184


def _web_in_us_units(wb):
    w = wb["Web Numerical"]
    for ref, label, value, unit in (
            ("5", "Dry mass", 0.245 / SLUG, "slug"), ("6", "Engine casing", 0.0241 / SLUG, "slug"),
            ("8", "Propellant Mass", 0.0211 / SLUG, "slug"),
            ("10", "Impulse", 17 / LBF, "lbf s"), ("14", "Rocket Diameter", 0.051 / FT, "ft"),
            ("16", "Air Density", 1.22 / SLUG_FT3, "slug/ft^3"),
            ("17", "Density scale height", 9500 / FT, "ft"),
            ("19", "Gravitational Constant", 9.8 / FT, "ft/s^2")):
        w[f"A{ref}"], w[f"B{ref}"], w[f"C{ref}"] = label, value, unit
    w["B7"] = "=$B$5+$B$6+$B$8"


@pytest.mark.slow
def test_web_sheet_in_us_units_with_dry_casing_and_propellant(tmp_path, paper_template_file):
    rep = _report(tmp_path, paper_template_file, _web_in_us_units)
    web = [c for c in rep.checks if c.part == "web"]
    assert web and all(c.passed for c in web), [c.message for c in web if not c.passed][:3]
    apogee = next(c for c in web if c.name.endswith("Apogee"))
    assert round(apogee.found * FT, 3) == 100.347                  # REFERENCE.md, Figure 31
    assert all(r["passed"] for r in rep.input_sets["web"]) and len(rep.input_sets["web"]) >= 3


def _engine_mass_burned(wb):
    n = wb["Numerical"]
    n["A22"], n["B22"], n["C22"] = "Engine mass (full)", 0.0471, "kg"
    n["B10"] = "=$B$8-$B$22"


@pytest.mark.slow
def test_burnout_mass_less_the_whole_engine_is_named(tmp_path, paper_template_file):
    rep = _report(tmp_path, paper_template_file, _engine_mass_burned)
    assert not rep.passed
    bad = [c for c in rep.failed if c.part == "numerical" and not c.downstream]
    assert bad and "whole engine's mass" in bad[0].message, [c.message for c in bad]
    assert "Numerical!B22" in bad[0].message and "Numerical!B9" in bad[0].message


def _running_sums(wb):
    n = wb["Numerical"]
    first = NT.first_row + 1
    for r in range(first, NT.first_row + 126):
        n[f"H{r}"] = f"=SUM($G${first}:G{r})*$B$18"
        n[f"I{r}"] = f"=SUM($H${first}:H{r})*$B$18"


@pytest.mark.slow
def test_speed_and_height_as_running_sums(tmp_path, paper_template_file):
    _passes_with_the_papers_apogee(_report(tmp_path, paper_template_file, _running_sums))


@pytest.mark.slow
def test_thrust_if_on_the_delay_time_with_the_thrust_over_the_burn_time_is_named(
        tmp_path, paper_template_file):
    def edit(wb):
        _thrust_until_the_delay(wb)
        n = wb["Numerical"]
        for r in range(NT.first_row, NT.first_row + 126):
            n[f"C{r}"] = f"=IF(B{r}<=$B$22,$B$21,0)"
    rep = _report(tmp_path, paper_template_file, edit)
    roots = [c for c in rep.failed if not c.downstream]
    assert [c.name for c in roots] == ["Numerical: Burn time"], [c.message for c in roots]
    assert "Numerical!B22 (Delay time, 5)" in roots[0].message
    assert "Numerical!B20 (1.65 s)" in roots[0].message                # Figure 23's burn time


def _time_of_max_speed(wb):
    n = wb["Numerical"]
    n["I11"] = "=INDEX($B$26:$B$152,MATCH(MAX($H$26:$H$152),$H$26:$H$152,0))"


@pytest.mark.slow
def test_time_of_apogee_at_the_max_speed_row_is_named(tmp_path, paper_template_file):
    rep = _report(tmp_path, paper_template_file, _time_of_max_speed)
    bad = [c for c in rep.failed if c.name == "Numerical: Time of apogee"]
    assert bad and bad[0].cell == "I11", [c.message for c in rep.failed]
    assert "row of the max speed" in bad[0].message
