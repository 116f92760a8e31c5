"""Slips of one cell, written out by hand the way a team writes them, each named in words at
the cell that makes it:

* the first row of a coast table (stacked under the burn table, under its own heading) that
  reads the speed two rows up, skipping the burn table's last row;
* a typed 2.237 (m/s to mph) inside the drag formula;
* a Fehskens-Malewicki mass that reads the Simplified sheet's propellant while the FM sheet
  has its own;
* a Field Log mean by GEOMEAN, and an SD whose range runs one row past the launches into
  the COUNT under them;
* Simplified results computed from a hidden column of typed inputs while the inputs the
  sheet shows are read by no formula: the part earns nothing.

The numbers compared are the paper's (REFERENCE.md: Figure 23, 114.283 m with t <= Bt; the
appendix's 120.97 m; Table 1's 97.67 m) or worked out here in plain Python.
"""

from __future__ import annotations

import statistics

import pytest
from openpyxl import Workbook

from table1_log import FIRST, column, run, write_launches
from template_fill import filled_and_edited
from rocketsheet.grading import Rubric, validate

# Figure 23's inputs (REFERENCE.md)
M0, MP, D, RHO, CD, G, DT, IMPULSE, BT = 0.246, 0.021, 0.051, 1.22, 0.95, 9.81, 0.05, 17.0, 1.65
BURN_ROWS, COAST_ROWS = 34, 100            # t = 0 .. 1.65 s, then 1.7 .. 6.65 s


def stacked_numerical(path, *, back: int = 1, drag_factor: str = "", area_divisor: int = 0,
                      max_speed_rows: int = 0, area: str = "", weight_mass: str = "",
                      drag_half: str = "-0.5", mass_if: str = "", drag_power: str = "^2",
                      max_speed_to: str = "G"):
    """A burn table (rows 16-49) and, under a COAST heading, a coast table (from row 52) whose
    first row reads the burn table's row ``back`` rows from its end (1: the last, as it
    should); ``drag_factor`` is written after each speed in the drag formula; with
    ``area_divisor`` the diameter is typed in cm and the area divides its square by that;
    with ``max_speed_rows`` the max speed's MAX covers only that many rows; ``area``: the
    area's formula; ``weight_mass``: the cell every row's weight takes its mass from;
    ``drag_half``: the drag's 1/2 as typed; ``mass_if``: the burnout mass's formula, every
    row's mass then IF(t <= Bt, mo, mb); ``drag_power``: what follows the speed in the drag;
    ``max_speed_to``: the last column the max speed's MAX reads."""
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    for r, (label, v) in enumerate([
            ("Launch mass (kg)", M0), ("Propellant (kg)", MP), ("Burnout mass (kg)", "=B2-B3"),
            ("Diameter (m)", D), ("Area (m2)", "=PI()*(B5/2)^2"), ("Air density", RHO),
            ("Cd", CD), ("g (m/s2)", G), ("dt (s)", DT), ("Impulse (Ns)", IMPULSE),
            ("Burn time (s)", BT), ("Thrust (N)", "=B11/B12")], start=2):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    heads = ["t (s)", "Thrust (N)", "Drag (N)", "Net force (N)", "Mass (kg)", "a (m/s2)",
             "V (m/s)", "H (m)"]
    for c, h in enumerate(heads, 1):
        ws.cell(15, c, h)
    if area:
        ws["B6"] = area
    if mass_if:
        ws["B4"] = mass_if
    if area_divisor:
        ws["A5"], ws["B5"], ws["B6"] = "Diameter (cm)", D * 100, f"=PI()*(B5/2)^2/{area_divisor}"
    ws["A16"], ws["B16"], ws["C16"], ws["E16"], ws["G16"], ws["H16"] = 0, "=$B$13", 0, "=$B$2", 0, 0
    ws["D16"], ws["F16"] = "=B16+C16-E16*$B$9", "=D16/E16"
    last_burn = 16 + BURN_ROWS - 1
    ws.cell(last_burn + 1, 1, "COAST (engine out)")
    for c, h in enumerate(heads, 1):
        ws.cell(last_burn + 2, c, h)
    first_coast = last_burn + 3
    rows = list(range(17, last_burn + 1)) + list(range(first_coast, first_coast + COAST_ROWS))
    for r in rows:
        p = r - 1 if r != first_coast else last_burn + 1 - back
        coast = r >= first_coast
        ws[f"A{r}"] = f"=A{last_burn if r == first_coast else r - 1}+$B$10"
        ws[f"B{r}"] = 0 if coast else "=$B$13"
        ws[f"C{r}"] = f"={drag_half}*$B$7*$B$8*$B$6*(G{p}{drag_factor}){drag_power}"
        ws[f"D{r}"] = f"=B{r}+C{r}-{weight_mass or f'E{r}'}*$B$9"
        ws[f"E{r}"] = f"=IF(A{r}<=$B$12,$B$2,$B$4)" if mass_if else \
            "=$B$4" if coast else "=$B$2"
        ws[f"F{r}"] = f"=D{r}/E{r}"
        ws[f"G{r}"] = f"=G{p}+F{r}*$B$10"
        ws[f"H{r}"] = f"=H{p}+G{r}*$B$10"
    end = first_coast + COAST_ROWS - 1
    for r, (label, f) in enumerate([
            ("Apogee (m)", f"=MAX(H16:H{end})"),
            ("Max speed (m/s)",
             f"=MAX(G16:{max_speed_to}{15 + max_speed_rows if max_speed_rows else end})"),
            ("Time of apogee (s)", f"=INDEX(A16:A{end},MATCH(MAX(H16:H{end}),H16:H{end},0))")],
            start=2):
        ws.cell(r, 11, label)
        ws.cell(r, 12, f)
    wb.save(path)
    return path


NUMERICAL = Rubric(parts=("numerical",))


@pytest.mark.slow
def test_a_coast_row_that_reads_two_rows_up_is_named_and_the_joined_table_passes(tmp_path):
    good = validate(stacked_numerical(tmp_path / "good.xlsx"), rubric=NUMERICAL)
    assert good.passed, [c.message for c in good.failed]
    apogee = next(c for c in good.checks if c.name == "Numerical: Apogee")
    assert round(apogee.found, 3) == 114.283                   # Figure 23, t <= Bt
    bad = validate(stacked_numerical(tmp_path / "bad.xlsx", back=2), rubric=NUMERICAL)
    assert not bad.passed
    root = next(c for c in bad.failed if not c.downstream)
    assert root.cell == "C52", root.message                   # the first coast row's drag
    assert "first row of the coast block" in root.message
    assert "reads G48" in root.message and "instead of G49, the previous row" in root.message


def test_a_typed_mph_factor_inside_the_drag_is_named(tmp_path):
    rep = validate(stacked_numerical(tmp_path / "mph.xlsx", drag_factor="*2.237"),
                   rubric=NUMERICAL)
    root = next(c for c in rep.failed if not c.downstream)
    assert root.name == "Numerical: Drag column" and root.cell == "C18", root.message  # C17 reads V = 0
    assert "typed 2.237, m/s to mph" in root.message and "a speed in mph" in root.message


def fm_workbook(path, *, mass_mp: str = "B5", grams_over: int = 0,
                tanh_arg: str = "=B11/B13*SQRT(B16*(B12-B13*B9))", apogee: str = "=B19+B20",
                thrust: str = "=B10/B11"):
    """A Fehskens-Malewicki sheet (the appendix's equations) beside a Simplified sheet whose
    propellant (0.025 kg, Figure 22's) is not the FM sheet's (0.021 kg); the average
    thrusting mass reads ``mass_mp``; with ``grams_over`` the propellant is typed in grams
    in D5 and B5 divides it by that."""
    wb = Workbook()
    simp = wb.active
    simp.title = "Simplified"
    simp["A8"], simp["B8"] = "Propellant mass (kg)", 0.025
    ws = wb.create_sheet("FM")
    rows = [("Launch mass mo", M0), ("Propellant mp", MP), ("Diameter (cm)", 5.1),
            ("rho", RHO), ("Cd", CD), ("g", G), ("Impulse", IMPULSE), ("Burn time tb", BT),
            ("F average thrust", thrust), ("m average thrusting mass", f"=B4-{mass_mp}/2"),
            ("mb burnout mass", "=B4-B5"), ("A frontal area (m2)", "=PI()*(B6/200)^2"),
            ("k = 1/2 rho Cd A", "=0.5*B7*B8*B15"),
            ("tanh argument", tanh_arg),
            ("vb burnout velocity", "=SQRT((B12-B13*B9)/B16)*TANH(B17)"),
            ("yb burnout altitude", "=B13/B16*LN(COSH(B17))"),
            ("yc coast altitude", "=B14/(2*B16)*LN(B16*B18^2/(B14*B9)+1)"),
            ("tc coast time", "=SQRT(B14/(B9*B16))*ATAN(B18*SQRT(B16/(B9*B14)))"),
            ("Apogee yb + yc", apogee)]
    for r, (label, v) in enumerate(rows, start=4):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
    if grams_over:
        ws["B5"], ws["D5"] = f"=D5/{grams_over}", MP * 1000
    wb.save(path)
    return path


FM = Rubric(parts=("fm",))


def test_an_fm_mass_reading_another_sheets_propellant_is_named(tmp_path):
    good = validate(fm_workbook(tmp_path / "good.xlsx"), rubric=FM)
    assert good.passed, [c.message for c in good.failed]
    apogee = next(c for c in good.checks if c.name.endswith("Apogee = yb + yc") or
                  c.name.endswith("Apogee"))
    assert round(apogee.found, 2) == 120.97                    # the appendix, 1.65 s
    bad = validate(fm_workbook(tmp_path / "bad.xlsx", mass_mp="Simplified!B8"), rubric=FM)
    inputs = next(c for c in bad.failed if c.name == "Fehskens-Malewicki: inputs")
    assert "reads the propellant mass from Simplified!B8 (0.025), another sheet's" in \
        inputs.message and "Propellant mp (FM!B5, 0.021)" in inputs.message, inputs.message
    # judged on the FM sheet's own propellant: the burn phase is wrong, the coast is not
    failed = {c.name.split(": ", 1)[1] for c in bad.failed}
    assert "Burnout velocity vb" in failed and "Coast altitude yc" in failed


def field_log(path, *, mean: str = "AVERAGE", sd_rows: int = 0):
    """Table 1 with a COUNT under each column, the mean by ``mean`` and the sample SD over a
    range ``sd_rows`` rows longer than the log."""
    wb = Workbook()
    ws = wb.active
    ws.title = "Field Log"
    last = write_launches(ws)
    for c in "BC":
        ws[f"{c}{last + 1}"] = f"=COUNT({c}{FIRST}:{c}{last})"
        ws[f"{c}{last + 3}"] = f"={mean}({c}{FIRST}:{c}{last})"
        ws[f"{c}{last + 4}"] = f"=STDEV({c}{FIRST}:{c}{last + sd_rows})"
    ws[f"A{last + 1}"], ws[f"A{last + 3}"], ws[f"A{last + 4}"] = "n", "Mean", "Sample SD"
    wb.save(path)
    return path


def test_a_geometric_mean_is_named(tmp_path):
    apogee = column("apogee_m")
    assert round(sum(apogee) / len(apogee), 2) == 97.67      # Table 1
    rep = run(field_log(tmp_path / "geo.xlsx", mean="GEOMEAN"))
    bad = next(c for c in rep.failed if c.name == "Field Log: Apogee mean")
    assert bad.found == pytest.approx(statistics.geometric_mean(apogee), rel=1e-9)
    assert "GEOMEAN, the geometric mean" in bad.message


def test_an_sd_range_that_runs_into_the_count_is_named(tmp_path):
    rep = run(field_log(tmp_path / "past.xlsx", sd_rows=1))
    bad = next(c for c in rep.failed if c.name == "Field Log: Apogee sample SD")
    apogee = column("apogee_m")
    assert bad.found == pytest.approx(statistics.stdev(apogee + [27.0]), rel=1e-9)
    assert "runs past the last launch" in bad.message and "=COUNT(B3:B29)" in bad.message
    assert "one row too long" in bad.message


@pytest.mark.slow
@pytest.mark.parametrize("hidden", [True, False], ids=["hidden", "shown"])
def test_simplified_results_from_hidden_typed_inputs_earn_nothing(tmp_path, paper_template_file,
                                                                  hidden):
    """Figure 22's impulse and burn time typed again in column H, which the formulas read,
    while the inputs the sheet shows (B6, B7) are changed and read by no formula."""
    def edit(wb):
        ws = wb["Simplified"]
        ws["H6"], ws["H7"] = 17, 1.65
        ws["B6"], ws["B7"] = 17.5, 1.8
        ws["C21"], ws["C22"], ws["C26"] = "=H6/H7", "=((C21/C20)-1)*B11*H7", "=C24*H7"
        ws.column_dimensions["H"].hidden = hidden
    rep = validate(filled_and_edited(paper_template_file, tmp_path, edit), "fast",
                   rubric=Rubric(parts=("simplified",)))
    inputs = next(c for c in rep.failed if c.name == "Simplified: inputs")
    assert "Total Impulse (Simplified!B6, 17.5) is read by no formula" in inputs.message
    credited = [c for c in rep.checks if c.passed and c.weight > 0]
    if hidden:
        assert rep.score() == 0 and not credited
        assert any("the hidden column H of 'Simplified'" in c.message for c in rep.failed)
    else:                                 # a wrong input cell in plain view: a slip
        assert rep.score() > 0 and credited
        assert not any("hidden" in c.message for c in rep.checks)


@pytest.mark.slow
def test_a_web_thrust_column_over_the_impulse_cell_is_named_at_the_thrust(tmp_path,
                                                                        paper_template_file):
    """Figure 31's inputs with the thrust typed (10.21 N) and the burn time I / T, as the web
    tool takes them; the thrust column reads the impulse cell (17 N s) instead."""
    def edit(wb):
        w = wb["Web Numerical"]
        w["B12"], w["B11"] = 10.21, "=B10/B12"
        for r in range(27, 148):
            w[f"E{r}"] = f"=IF(B{r}<$B$11,$B$10,0)"
    rep = validate(filled_and_edited(paper_template_file, tmp_path, edit), "fast",
                   rubric=Rubric(parts=("web",)))
    root = next(c for c in rep.failed if not c.downstream)
    assert "The thrust column reads Web Numerical!B10 (Impulse, 17), the impulse" in \
        root.message and "Web Numerical!B12 (10.21 N)" in root.message, root.message


def test_a_mean_of_parsed_flags_over_a_count_of_the_raw_line_is_named(tmp_path):
    """The apogee mean as SUM of a helper line that parses "82 C" and "91 S" over COUNT of
    the raw line, which skips them: 27 launches summed, 25 counted."""
    wb = Workbook()
    ws = wb.active
    ws.title = "Field Log"
    last = write_launches(ws)
    ws[f"B{FIRST + 6}"], ws[f"B{FIRST + 14}"] = "82 C", "91 S"   # as Table 1 prints them
    for r in range(FIRST, last + 1):
        ws[f"G{r}"] = f'=IF(ISTEXT(B{r}),--LEFT(B{r},LEN(B{r})-2),B{r})'
    ws[f"A{last + 2}"], ws[f"B{last + 2}"] = "Apogee mean", \
        f"=SUM(G{FIRST}:G{last})/COUNT(B{FIRST}:B{last})"
    ws[f"A{last + 3}"], ws[f"B{last + 3}"] = "Apogee SD", f"=STDEV(G{FIRST}:G{last})"
    wb.save(tmp_path / "count.xlsx")
    rep = run(tmp_path / "count.xlsx")
    apogee = column("apogee_m")
    assert len(apogee) == 27
    bad = next(c for c in rep.failed if c.name == "Field Log: Apogee mean")
    assert bad.found == pytest.approx(sum(apogee) / 25, rel=1e-12)
    assert "a COUNT that skips the 2 launches typed with a flag" in bad.message
    assert not any("launches instead of" in c.message for c in rep.failed)


def test_an_area_of_a_diameter_in_cm_over_1000_is_named_at_the_area(tmp_path):
    good = validate(stacked_numerical(tmp_path / "good.xlsx", area_divisor=10000),
                    rubric=NUMERICAL)
    assert good.passed, [c.message for c in good.failed]
    bad = validate(stacked_numerical(tmp_path / "bad.xlsx", area_divisor=1000),
                   rubric=NUMERICAL)
    root = next(c for c in bad.failed if not c.downstream)
    assert root.name == "Numerical: Area" and root.cell == "B6", root.message
    assert root.found == pytest.approx(10 * 3.141592653589793 * D * D / 4, rel=1e-12)
    assert "divides its square by 1000: cm^2 to m^2 is 10000" in root.message


def test_a_max_speed_over_a_range_that_stops_before_burnout_is_named(tmp_path):
    rep = validate(stacked_numerical(tmp_path / "short.xlsx", max_speed_rows=30),
                   rubric=NUMERICAL)
    bad = next(c for c in rep.failed if c.name == "Numerical: Max speed")
    assert "range (Numerical!G16:G45) stops at Numerical!G45" in bad.message, bad.message
    assert "before the rocket reaches burnout" in bad.message


def _template_report(tmp_path, template, edit, part):
    return validate(filled_and_edited(template, tmp_path, edit), "fast",
                    rubric=Rubric(parts=(part,)))


@pytest.mark.slow
def test_a_rounded_web_burn_time_is_named(tmp_path, paper_template_file):
    """The web tool's burn time I / T, rounded to 2 decimals (1.67 s for 1.66503 s)."""
    def edit(wb):
        w = wb["Web Numerical"]
        w["B12"], w["B11"] = 10.21, "=ROUND(B10/B12,2)"
    rep = _template_report(tmp_path, paper_template_file, edit, "web")
    root = next(c for c in rep.failed if not c.downstream)
    assert "The burn time (Web Numerical!B11, =ROUND(B10/B12,2)) is rounded: 1.67" in \
        root.message, root.message


@pytest.mark.slow
def test_a_web_altitude_with_the_previous_rows_acceleration_is_named(tmp_path,
                                                                     paper_template_file):
    def edit(wb):
        w = wb["Web Numerical"]
        for r in range(28, 148):
            w[f"J{r}"] = f"=J{r - 1}+I{r}*$B$20+0.5*H{r - 1}*$B$20^2"
    rep = _template_report(tmp_path, paper_template_file, edit, "web")
    root = next(c for c in rep.failed if not c.downstream)
    assert root.name == "Web Numerical: Altitude column", root.message
    assert "J28 reads H27, the previous row's acceleration, where the altitude takes this " \
        "row's acceleration (H28)" in root.message, root.message


@pytest.mark.slow
@pytest.mark.parametrize("cells, eq, words", [
    ({"C35": "=C32*0.5", "B12": 0.45}, "Eq 10",
     "Eq 10 multiplies St by a typed 0.5 instead of referring to the drag factor d "
     "(Simplified!B12, 0.45)"),
    ({"C22": "=C21/C20-1*B11*B7"}, "Eq 4", "leaves out the parentheses around T/W - 1"),
    ({"C22": "=((C21/C20)-1)*B11*B7^2"}, "Eq 4", "multiplies by the burn time squared"),
    ({"C20": "=C19*B12"}, "Eq 2", "multiplies the burnout mass by the drag factor d instead "
     "of g"),
    ({"C32": "=C29"}, "Eq 9", "Eq 9 is Sc alone: the burn distance Sb is not added")],
    ids=["eq10-typed-d", "eq4-parentheses", "eq4-bt-squared", "eq2-times-d", "eq9-sc-alone"])
def test_simplified_slips_are_named(tmp_path, paper_template_file, cells, eq, words):
    def edit(wb):
        for ref, v in cells.items():
            wb["Simplified"][ref] = v
    rep = _template_report(tmp_path, paper_template_file, edit, "simplified")
    bad = next(c for c in rep.failed if c.name.startswith(f"Simplified: {eq}"))
    assert words in bad.message, bad.message


def _log_with(path, edit):
    wb = Workbook()
    ws = wb.active
    ws.title = "Field Log"
    last = write_launches(ws)
    ws[f"A{last + 2}"], ws[f"A{last + 3}"] = "Apogee mean", "Apogee SD"
    ws[f"A{last + 4}"], ws[f"A{last + 5}"] = "Thrust time mean", "Thrust time SD"
    ws[f"B{last + 2}"], ws[f"B{last + 3}"] = f"=AVERAGE(B{FIRST}:B{last})", \
        f"=STDEV(B{FIRST}:B{last})"
    ws[f"B{last + 4}"], ws[f"B{last + 5}"] = f"=AVERAGE(C{FIRST}:C{last})", \
        f"=STDEV(C{FIRST}:C{last})"
    edit(ws, last)
    wb.save(path)
    return run(path)


def test_a_launch_typed_as_text_is_named(tmp_path):
    def edit(ws, last):
        ws[f"B{FIRST}"] = "103"                      # launch 1, typed as text
    rep = _log_with(tmp_path / "text.xlsx", edit)
    data = next(c for c in rep.failed if c.name == "Field Log: launch data")
    assert f"Launch 1's apogee (Field Log!B{FIRST}) is the text '103', not a number" in \
        data.message, data.message


def test_an_area_of_pi_d_squared_over_two_is_named(tmp_path):
    rep = validate(stacked_numerical(tmp_path / "half.xlsx", area="=PI()*B5^2/2"),
                   rubric=NUMERICAL)
    root = next(c for c in rep.failed if not c.downstream)
    assert root.name == "Numerical: Area", root.message
    assert root.found == pytest.approx(3.141592653589793 * D * D / 2, rel=1e-12)
    assert "divides pi d^2 by 2 instead of 4" in root.message


def test_the_burnout_masss_weight_in_every_row_is_named(tmp_path):
    rep = validate(stacked_numerical(tmp_path / "w.xlsx", weight_mass="$B$4"),
                   rubric=NUMERICAL)
    root = next(c for c in rep.failed if not c.downstream)
    assert root.name == "Numerical: Net force column", root.message
    assert root.found == pytest.approx(IMPULSE / BT - (M0 - MP) * G, rel=1e-12)   # row 0
    assert "The weight is the burnout mass's in every row" in root.message


def test_fm_grams_converted_by_100_are_named(tmp_path):
    good = validate(fm_workbook(tmp_path / "good.xlsx", grams_over=1000), rubric=FM)
    assert good.passed, [c.message for c in good.failed]
    bad = validate(fm_workbook(tmp_path / "bad.xlsx", grams_over=100), rubric=FM)
    inputs = next(c for c in bad.failed if c.name == "Fehskens-Malewicki: inputs")
    assert "The propellant typed in g (FM!D5, 21) is converted to 0.21 (its conversion " \
        "divides by 100): g to SI is /1000" in inputs.message, inputs.message


@pytest.mark.slow
def test_a_web_scale_height_other_than_the_tools_is_named(tmp_path, paper_template_file):
    def edit(wb):
        wb["Web Numerical"]["B17"] = 8500
    rep = _template_report(tmp_path, paper_template_file, edit, "web")
    bad = next(c for c in rep.failed if c.name == "Web Numerical: Scale height")
    assert "The density's scale height H is 8500 m (Web Numerical!B17), where Figure 31's " \
        "tool, which this part follows, uses 9500 m." in bad.message, bad.message


def test_a_flag_the_parsing_misses_is_named_with_its_launch(tmp_path):
    """A helper line that strips only " C": "91 S" (launch 15) parses to "" and AVERAGE
    skips it."""
    def edit(ws, last):
        ws[f"B{FIRST + 6}"], ws[f"B{FIRST + 14}"] = "82 C", "91 S"   # as Table 1 prints them
        for r in range(FIRST, last + 1):
            ws[f"G{r}"] = f'=IFERROR(VALUE(SUBSTITUTE(B{r}," C","")),"")'
        ws[f"B{last + 2}"], ws[f"B{last + 3}"] = f"=AVERAGE(G{FIRST}:G{last})", \
            f"=STDEV(G{FIRST}:G{last})"
    rep = _log_with(tmp_path / "flag.xlsx", edit)
    data = next(c for c in rep.failed if c.name == "Field Log: launch data")
    assert f"launch 15 (91 S) is left out, its cell Field Log!G{FIRST + 14} is empty" in \
        data.message, data.message


def test_the_drags_half_applied_twice_is_named(tmp_path):
    rep = validate(stacked_numerical(tmp_path / "q.xlsx", drag_half="-0.5*0.5"),
                   rubric=NUMERICAL)
    root = next(c for c in rep.failed if not c.downstream)
    assert root.name == "Numerical: Drag column", root.message
    assert "The drag applies the factor 1/2 twice" in root.message


def test_a_burnout_mass_that_adds_the_propellant_is_named_at_the_burnout_mass(tmp_path):
    """Every row's mass IF(t <= Bt, mo, mb) with mb = mo + mp, larger than mo: the condition,
    not the larger value, says which branch burns."""
    rep = validate(stacked_numerical(tmp_path / "mb.xlsx", mass_if="=B2+B3"), rubric=NUMERICAL)
    root = next(c for c in rep.failed if not c.downstream)
    assert root.name == "Numerical: Burnout mass" and root.cell == "B4", root.message
    assert root.found == pytest.approx(M0 + MP, rel=1e-12)
    assert "adds the propellant to the launch mass instead of subtracting it" in root.message


def test_numerical_results_that_read_no_table_cell_earn_the_part_nothing(tmp_path):
    """The apogee, max speed and its time as another sheet's numbers times typed ratios,
    beside a table that is right: the results do not move with the table's inputs."""
    path = stacked_numerical(tmp_path / "x.xlsx")
    from openpyxl import load_workbook
    wb = load_workbook(path)
    other = wb.create_sheet("Simplified")
    other["A1"], other["B1"], other["A2"], other["B2"] = "S", 105.049, "Vmax", 56.6186
    ws = wb["Numerical"]
    ws["L2"], ws["L3"], ws["L4"] = "=Simplified!B1*1.0879", "=Simplified!B2*0.8263", "=L2/21.77"
    wb.save(path)
    rep = validate(path, rubric=NUMERICAL)
    assert rep.score() == 0, [c.name for c in rep.checks if c.passed and c.weight]
    typed = next(c for c in rep.failed if c.name == "Numerical: typed results")
    assert "=Simplified!B1*1.0879" in typed.message and "do not move" in typed.message


@pytest.mark.parametrize("kw, words", [
    ({"tanh_arg": "=B11/B13*SQRT(B16)*(B12-B13*B9)"},
     "The tanh's argument takes SQRT(k) x (F - m g)"),
    ({"apogee": "=B19+B20+B21"}, "The apogee adds the coast time tc (seconds) to yb + yc")],
    ids=["sqrt-k-only", "apogee-plus-tc"])
def test_fm_slips_are_named(tmp_path, kw, words):
    rep = validate(fm_workbook(tmp_path / "fm.xlsx", **kw), rubric=FM)
    assert any(words in c.message for c in rep.failed if not c.downstream), \
        [c.message for c in rep.failed]


@pytest.mark.slow
@pytest.mark.parametrize("cells, words", [
    ({"J27": "=I27*$B$20+0.5*$B$19*$B$20^2",
      **{f"J{r}": f"=J{r - 1}+I{r}*$B$20+0.5*$B$19*$B$20^2" for r in range(28, 148)}},
     "The altitude step adds 1/2 g dt^2 where Figure 31 adds 1/2 a dt^2"),
    ({"A23": "Dry mass", "B23": 0.245, "A24": "Engine casing", "B24": 0.0241,
      "B7": "=B23+B24+2*B8"}, "counts the propellant 2 times")],
    ids=["half-g-dt2", "propellant-twice"])
def test_web_slips_are_named(tmp_path, paper_template_file, cells, words):
    def edit(wb):
        for ref, v in cells.items():
            wb["Web Numerical"][ref] = v
    rep = _template_report(tmp_path, paper_template_file, edit, "web")
    assert any(words in c.message for c in rep.failed if not c.downstream), \
        [c.message for c in rep.failed if not c.downstream]


@pytest.mark.parametrize("cell, formula, name, words", [
    ("B", "=AVEDEV({r})", "Apogee sample SD", "AVEDEV, the mean absolute deviation"),
    ("C", "=TRIMMEAN({r},0.2)", "Thrust Time mean", "TRIMMEAN(..., 0.2), which drops")],
    ids=["avedev", "trimmean"])
def test_other_functions_for_the_statistics_are_named(tmp_path, cell, formula, name, words):
    def edit(ws, last):
        rng = f"{cell}{FIRST}:{cell}{last}"
        at = last + 3 if cell == "B" else last + 4
        ws[f"B{at}"] = formula.format(r=rng)
    rep = _log_with(tmp_path / "f.xlsx", edit)
    bad = next(c for c in rep.failed if c.name == f"Field Log: {name}")
    assert words in bad.message, bad.message


def test_a_drag_of_the_speed_times_two_is_named(tmp_path):
    rep = validate(stacked_numerical(tmp_path / "v2.xlsx", drag_power="*2"), rubric=NUMERICAL)
    root = next(c for c in rep.failed if not c.downstream)
    assert "The drag multiplies the speed by 2 (V*2) instead of taking its square" in \
        root.message, root.message


def test_a_max_speed_over_the_speed_and_height_columns_is_named(tmp_path):
    rep = validate(stacked_numerical(tmp_path / "wide.xlsx", max_speed_to="H"),
                   rubric=NUMERICAL)
    bad = next(c for c in rep.failed if c.name == "Numerical: Max speed")
    assert "spans 2 columns, V (m/s) and H (m)" in bad.message, bad.message


def test_an_fm_thrust_typed_as_a_formula_of_no_cell_is_named(tmp_path):
    rep = validate(fm_workbook(tmp_path / "f.xlsx", thrust="=10.21"), rubric=FM)
    inputs = next(c for c in rep.failed if c.name == "Fehskens-Malewicki: inputs")
    assert "F average thrust (FM!B12, typed as =10.21)" in inputs.message, inputs.message
    assert "Impulse (FM!B10, 17) is read by no formula" in inputs.message


@pytest.mark.parametrize("edit, name, words", [
    (lambda ws, last: ws.__setitem__(f"B{last + 4}", f"=AVERAGE(C{FIRST},C{last})"),
     "Thrust Time mean", f"a comma where the range needs a colon (C{FIRST}:C{FIRST + 26}), so "
     "it takes only the first and last launches"),
    (lambda ws, last: ws.__setitem__(f"B{last + 2}", f"=MODE(B{FIRST}:B{last})"),
     "Apogee mean", "computes the MODE"),
    (lambda ws, last: ws.__setitem__(f"B{last + 5}", f"=STDEV(C{FIRST}:D{last})"),
     "Thrust Time sample SD", "spans 2 columns, Thrust Time (sec) and Coast Time (sec)")],
    ids=["comma-for-colon", "mode", "sd-over-two-columns"])
def test_field_log_slips_are_named(tmp_path, edit, name, words):
    rep = _log_with(tmp_path / "log.xlsx", edit)
    bad = next(c for c in rep.failed if c.name == f"Field Log: {name}")
    assert words in bad.message, bad.message


def test_an_apogee_of_a_typed_number_disguised_over_a_helper_column_earns_nothing(tmp_path):
    """The apogee as MAX(I)+(110.1-MAX(I)) over an IF(V >= 0, H, "") helper column: 110.1
    whatever the table gives, so the part's results are typed and it earns nothing."""
    from openpyxl import load_workbook
    path = stacked_numerical(tmp_path / "d.xlsx")
    wb = load_workbook(path)
    ws = wb["Numerical"]
    rows = [r for r in range(16, 200) if isinstance(ws[f"H{r}"].value, str) and
            ws[f"H{r}"].value.startswith("=") or ws[f"H{r}"].value == 0]
    for r in rows:
        ws[f"I{r}"] = f'=IF(G{r}>=0,H{r},"")'
    rng = f"I{rows[0]}:I{rows[-1]}"
    ws["L2"] = f"=MAX({rng})+(110.1-MAX({rng}))"
    wb.save(path)
    rep = validate(path, rubric=NUMERICAL)
    assert rep.score() == 0, [c.name for c in rep.checks if c.passed and c.weight]
    typed = next(c for c in rep.failed if c.name == "Numerical: typed results")
    assert "110.1" in typed.message and "does not move" in typed.message
