"""Figure 22's program on a sheet a team lays out itself (labels in column A, values in B),
in forms the paper's sheet does not use: Vmax from the mass, (T/m - g) Bt, with the weight
beside it; the masses typed in grams and converted inside Eq 1, (mo - mp/2)/1000; S as
d (Sb + Sc) with no St cell and Sb as Vmax Bt / 2 with no Vav cell. The expected numbers are
Figure 22's equations worked out here (REFERENCE.md, method 1: S = 105.05 m)."""

from __future__ import annotations

import openpyxl
import pytest

from rocketsheet.grading import Rubric, validate
from rowtable import labelled

I, BT, MP, G, D, MO = 17.0, 1.65, 0.025, 9.81, 0.5, 0.246
MB = MO - MP / 2
VMAX = (I / BT / (MB * G) - 1) * G * BT
S = D * (VMAX / 2 * BT + VMAX ** 2 / (2 * G))
INPUTS = [("Total impulse (N s)", I), ("Burn time (s)", BT), ("Propellant mass (kg)", MP),
          ("g (m/s2)", G), ("Drag factor d", D), ("Lift-off mass (kg)", MO)]
FORMS = {
    "mass form": INPUTS + [
        ("Average mass (kg)", "=B6-B3/2"), ("Weight (N)", "=B7*B4"), ("Thrust (N)", "=B1/B2"),
        ("Vmax (m/s)", "=(B9/B7-B4)*B2"), ("Vmax (mph)", "=B10*2.237"),
        ("Vavg (m/s)", "=B10/2"), ("Sb (m)", "=B12*B2"), ("Sc (m)", "=B10^2/(2*B4)"),
        ("St (m)", "=B13+B14"), ("S (m)", "=B5*B15")],
    "grams": [(lab.replace("(kg)", "(g)"), v * 1000 if "(kg)" in lab else v)
              for lab, v in INPUTS] + [
        ("mb (kg)", "=(B6-B3/2)/1000"), ("Wb (N)", "=B7*B4"), ("T (N)", "=B1/B2"),
        ("Vmax (m/s)", "=((B9/B8)-1)*B4*B2"), ("Vmax (mph)", "=B10/0.447"),
        ("Vavg (m/s)", "=B10/2"), ("Sb (m)", "=B12*B2"), ("Sc (m)", "=B10^2/(2*B4)"),
        ("St (m)", "=B13+B14"), ("S (m)", "=B15*B5")],
    # Sc over a denominator the finder does not read as 2 g (g + g): found by its values
    "by value": INPUTS + [
        ("mb (kg)", "=B6-B3/2"), ("Wb (N)", "=B7*B4"), ("T (N)", "=B1/B2"),
        ("Vmax (m/s)", "=((B9/B8)-1)*B4*B2"), ("Vmax (mph)", "=B10*2.237"),
        ("Vavg (m/s)", "=B10/2"), ("Sb (m)", "=B12*B2"), ("Sc (m)", "=B10*B10/(B4+B4)"),
        ("St (m)", "=B13+B14"), ("S (m)", "=B5*B15")],
    "no St": INPUTS + [
        ("mb (kg)", "=B6-B3/2"), ("Wb (N)", "=B7*B4"), ("T (N)", "=B1/B2"),
        ("Vmax (m/s)", "=((B9/B8)-1)*B4*B2"), ("Vmax (mph)", "=B10*2.23694"),
        ("Sb (m)", "=0.5*B10*B2"), ("Sc (m)", "=B10*B10/2/B4"), ("S (m)", "=B5*(B12+B13)")],
}


def _sheet(path, rows):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Method 1"
    labelled(ws, rows)
    wb.save(path)
    return path


@pytest.mark.parametrize("form", sorted(FORMS))
def test_a_teams_own_simplified_sheet_is_graded(tmp_path, form):
    assert round(S, 2) == 105.05                       # REFERENCE.md, method 1
    rep = validate(_sheet(tmp_path / "s.xlsx", FORMS[form]), rubric=Rubric(parts=("simplified",)))
    by = {c.name.split(": ", 1)[1]: c for c in rep.checks if c.part == "simplified"}
    s = next(c for k, c in by.items() if k.startswith("Eq 10"))
    assert s.passed and s.found == pytest.approx(S, rel=1e-12) and s.cell == f"B{len(FORMS[form])}"
    assert by["inputs"].passed, by["inputs"].message
    assert all(st["passed"] for st in rep.input_sets["simplified"])
    assert len(rep.input_sets["simplified"]) >= 3
    failed = sorted(k.split(" ", 2)[1] for k, c in by.items() if not c.passed)
    # every line is right; the "no St" sheet computes Vav inside Sb = Vmax Bt / 2 and St
    # inside S = d (Sb + Sc), each credited as the cell it is computed in
    assert failed == []
    if form == "no St":
        inside = [c for k, c in by.items() if k.startswith(("Eq 6", "Eq 9"))]
        assert len(inside) == 2 and all("computed inside" in c.message for c in inside)


def test_mph_from_feet_per_second_with_the_metric_factor_is_named(tmp_path):
    # A sheet in US units (lbf s, slug, ft/s^2): Vmax comes out in ft/s, and Eq 5 divides it
    # by 0.44704, the m/s-per-mph factor; ft/s to mph is x 3600/5280
    g = 32.174
    slug = 14.5939029
    rows = [("Total impulse (lbf s)", round(I * 0.224809, 4)), ("Burn time (s)", BT),
            ("Propellant mass (slug)", round(MP / slug, 7)), ("g (ft/s2)", g),
            ("Drag factor d", D), ("Lift-off mass (slug)", round(MO / slug, 7)),
            ("mb (slug)", "=B6-B3/2"), ("Wb (lbf)", "=B7*B4"), ("T (lbf)", "=B1/B2"),
            ("Vmax (ft/s)", "=((B9/B8)-1)*B4*B2"), ("Vmax (mph)", "=B10/0.44704"),
            ("Vavg (ft/s)", "=B10/2"), ("Sb (ft)", "=B12*B2"), ("Sc (ft)", "=B10^2/(2*B4)"),
            ("St (ft)", "=B13+B14"), ("S (ft)", "=B15*B5")]
    rep = validate(_sheet(tmp_path / "us.xlsx", rows), rubric=Rubric(parts=("simplified",)))
    mph = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 5"))
    mb = rows[5][1] - rows[2][1] / 2
    vmax_ftps = (rows[0][1] / BT / (mb * g) - 1) * g * BT
    assert not mph.passed and mph.found == pytest.approx(vmax_ftps / 0.44704, rel=1e-12)
    assert mph.expected == pytest.approx(vmax_ftps * 3600 / 5280, rel=1e-12)
    assert "ft/s to mph" in mph.message
    assert [c.name for c in rep.failed] == [mph.name]


#: Vmax from the acceleration during the burn, a = (T - mb g)/mb, and S in one formula over
#: Vmax: Eq 2 and Eq 6 to 9 are computed inside S, not in cells of their own
ONE_FORMULA = INPUTS + [
    ("mb (kg)", "=B6-B3/2"), ("T (N)", "=B1/B2"), ("a (m/s2)", "=(B8-B7*B4)/B7"),
    ("Vmax (m/s)", "=B9*B2"), ("S (m)", "=(B10/2*B2+B10^2/(2*B4))*B5")]


@pytest.mark.parametrize("d_typo", [False, True], ids=["right", "S-wrong"])
def test_equations_computed_inside_s_are_credited_as_s_is(tmp_path, d_typo):
    rows = list(ONE_FORMULA)
    if d_typo:                                       # S over 0.55 typed in place of d
        rows[-1] = ("S (m)", "=(B10/2*B2+B10^2/(2*B4))*0.55")
    rep = validate(_sheet(tmp_path / "s.xlsx", rows), rubric=Rubric(parts=("simplified",)))
    by = {c.name.split(": ", 1)[1].split(" ")[1]: c for c in rep.checks
          if c.part == "simplified" and c.name.split(": ", 1)[1].startswith("Eq")}
    inside = [by[k] for k in ("2", "6", "7", "8", "9")]
    assert all("computed inside" in c.message for c in inside)
    if not d_typo:
        assert rep.passed, [c.message for c in rep.failed]
        assert by["10"].found == pytest.approx(S, rel=1e-12) and by["10"].cell == "B11"
        assert by["4"].found == pytest.approx(VMAX, rel=1e-12)
    else:
        assert not by["10"].passed
        assert not any(c.passed for c in inside)


def test_a_column_of_a_table_is_not_an_equation_of_figure_22(tmp_path):
    # beside the Simplified sheet, a table column 0.5 rho V^2 (a dynamic pressure): a cell
    # squared times another, as Sc is, but one of a filled column, not Eq 8
    path = _sheet(tmp_path / "s.xlsx", ONE_FORMULA)
    wb = openpyxl.load_workbook(path)
    ws = wb.create_sheet("Table")
    ws["D1"] = 1.22
    for r in range(1, 21):
        ws[f"A{r}"] = 0 if r == 1 else f"=A{r - 1}+2.5"
        ws[f"B{r}"] = f"=0.5*$D$1*A{r}^2"
    wb.save(path)
    rep = validate(path, rubric=Rubric(parts=("simplified",)))
    assert rep.passed, [c.message for c in rep.failed]
    s = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 10"))
    assert s.sheet == "Method 1" and s.found == pytest.approx(S, rel=1e-12)


def test_a_result_typed_as_a_formula_of_a_constant_is_named_and_earns_nothing(tmp_path):
    # Eq 1-9 computed, and S typed as =105.049131, a formula that reads no cell: the part's
    # answer typed in, so the part earns nothing (as a typed apogee does)
    rows = FORMS["mass form"][:-1] + [("S (m)", f"={round(S, 6)}")]
    rep = validate(_sheet(tmp_path / "s.xlsx", rows), rubric=Rubric(parts=("simplified",)))
    s = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 10"))
    assert not s.passed and s.cell == f"B{len(rows)}" and s.found == round(S, 6)
    assert "typed number" in s.message and "reads no cell" in s.message
    assert rep.part_fraction("simplified") == 0.0
    assert any("hard-coded" in c.message for c in rep.failed)


def test_links_to_typed_answers_on_a_hidden_sheet_are_no_program(tmp_path):
    # every result a link (=Data!A7 ...) to the right answers typed on a very-hidden sheet:
    # they equal the results, but no input moves them, so they are not found by value either
    answers = [MB, MB * G, I / BT, VMAX, VMAX * 2.23694, VMAX / 2, VMAX / 2 * BT,
               VMAX ** 2 / (2 * G), VMAX / 2 * BT + VMAX ** 2 / (2 * G), S]
    path = _sheet(tmp_path / "s.xlsx", INPUTS + [(f"result {k}", f"=Data!A{7 + k}")
                                                 for k in range(len(answers))])
    wb = openpyxl.load_workbook(path)
    data = wb.create_sheet("Data")
    data.sheet_state = "veryHidden"
    for k, v in enumerate(answers):
        data.cell(7 + k, 1, v)
    wb.save(path)
    rep = validate(path, rubric=Rubric(parts=("simplified",)))
    assert rep.part_fraction("simplified") == 0.0
    assert any("typed numbers" in c.message for c in rep.failed)


def test_a_program_found_by_value_is_found_on_its_own_sheet(tmp_path):
    # beside the "by value" sheet, a sheet (first in order) whose column holds the thrust in
    # every row: the thrust the program uses is its own sheet's, as its other results are
    path = _sheet(tmp_path / "s.xlsx", FORMS["by value"])
    wb = openpyxl.load_workbook(path)
    ws = wb.create_sheet("A table", 0)
    ws["A1"] = 17.0
    ws["B1"] = 1.65
    for r in range(2, 22):
        ws[f"C{r}"] = "=$A$1/$B$1"
    wb.save(path)
    rep = validate(path, rubric=Rubric(parts=("simplified",)))
    assert rep.passed, [c.message for c in rep.failed]
    thrust = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 3"))
    assert thrust.sheet == "Method 1" and thrust.found == pytest.approx(I / BT, rel=1e-15)
