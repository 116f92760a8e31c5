"""The validator on our key, a filled-in template, and workbooks laid out by hand."""

from __future__ import annotations

import json

import pytest
from openpyxl import load_workbook

from conftest import copy_into, run_cli
from handmade import team_workbook
from template_fill import fill_template
from rocketsheet.sheets.builder import build_workbook, write_workbook
from rocketsheet.model.presets import paper_scenario
from rocketsheet.grading.report import validation_text
from rocketsheet.grading import Rubric
from rocketsheet.grading import validate as _validate

#: the hand-made workbooks hold the numerical method only: grade that part
NUMERICAL_ONLY = Rubric(parts=("numerical",))


def validate(path, engine="auto", rubric=NUMERICAL_ONLY):
    return _validate(path, engine, rubric=rubric)


@pytest.fixture(scope="module")
def key(tmp_path_factory, paper_key_file):
    return copy_into(paper_key_file, tmp_path_factory.mktemp("v"))


@pytest.mark.slow
def test_key_passes(paper_key_report):
    rep = paper_key_report                        # the default rubric: every part
    assert rep.passed, [c.message for c in rep.failed]
    assert round(rep.apogee_found_m, 3) == 114.283 == round(rep.apogee_expected_m, 3)
    assert rep.score() == 100 and len(rep.checks) > 100


@pytest.mark.slow
def test_filled_student_template_passes(tmp_path, paper_template_file, paper_template_report):
    rep = paper_template_report                 # the default rubric: every part
    assert not rep.passed                       # the empty template does not pass
    assert any("not programmed yet" in c.message for c in rep.failed)
    assert rep.score() < 5
    path = copy_into(paper_template_file, tmp_path, "s.xlsx")
    rep = validate(fill_template(path), rubric=Rubric())
    assert rep.passed, [c.message for c in rep.failed][:5]
    assert rep.programmer == "Team 7"
    assert round(rep.apogee_found_m, 3) == 114.283       # REFERENCE.md, 1.65 s, through


LAYOUTS = {
    # name: (keyword arguments of team_workbook, sheet title)
    "A": (dict(params_at=(3, 1), table_at=(20, 1)), "Numerical"),
    "B": (dict(params_at=(2, 8), table_at=(30, 2),
               columns=("time", "speed", "height", "acc", "net", "drag", "thrust"),
               labels={"rest": "Mass at rest (m)", "payload": "Altimeter + wires",
                       "dt": "Delta t", "impulse": "Engine impulse", "bt": "Burn time",
                       "cd": "C (drag coefficient)", "rho": "rho (air density)",
                       "g": "Gravity Acceleration"},
               summary_at=(2, 12)), "Sheet1"),
    "C": (dict(params_at=(5, 4), table_at=(40, 1),
               columns=("time", "thrust", "drag", "mass", "net", "acc", "speed", "height"),
               headers={"time": "t", "thrust": "Thrust Force", "drag": "Drag",
                        "mass": "Mass", "net": "Net Force", "acc": "a", "speed": "V",
                        "height": "Altitude"}, summary_at=(5, 8)), "Rocket calc"),
    "D": (dict(params_at=(30, 1), table_at=(2, 6), summary_at=(50, 1),
               labels={"m0": "Liftoff mass", "mb": "Mass after Burnout", "d": "Rocket diameter",
                       "area": "Frontal area", "g": "g", "cd": "Drag Coefficient",
                       "dt": "dt", "bt": "Thrust Duration", "impulse": "Total Impulse"},
               headers={"time": "TIME [s]", "speed": "SPEED [m/s]", "height": "HEIGHT [m]",
                        "feet": "HEIGHT [ft]", "acc": "ACCELERATION", "net": "NET FORCE",
                        "drag": "DRAG FORCE", "thrust": "ENGINE THRUST"}), "Team 4"),
    "E": (dict(params_at=(1, 10), table_at=(12, 1), time_style="n_dt",
               columns=("time", "thrust", "drag", "net", "acc", "speed", "height")), "Calc"),
    "F": (dict(params_at=(4, 2), table_at=(22, 2)), "numerical"),
}

MISTAKES = [
    # layout, workbook options, the words the diagnosis must contain
    ("A", dict(mistakes=["feet"]), "holds feet, not metres"),
    ("B", dict(mistakes=["drag_sign"]), "The drag has the wrong sign"),
    ("C", dict(mistakes=["diameter_as_radius"]), "diameter is used as the radius"),
    ("D", dict(mistakes=["no_mass_drop"]), "mass is not reduced at burnout"),
    ("E", dict(mistakes=["fig22_burnout"]), "Figure 22 (mo - mp/2)"),
    ("F", dict(hard_code_apogee=True), "hard-coded"),
    ("A", dict(mistakes=["no_drag"]), "The drag is left out"),
    ("C", dict(mistakes=["grams"]), "grams entered as kilograms"),
    ("B", dict(mistakes=["mph"]), "in mph: the cell holds mph, not m/s"),
]


@pytest.mark.parametrize("name", sorted(LAYOUTS))
def test_handmade_layout_passes_when_right(tmp_path, name):
    kw, title = LAYOUTS[name]
    rep = validate(team_workbook(tmp_path / f"{name}.xlsx", title=title, **kw))
    assert rep.passed, [c.message for c in rep.failed]
    assert round(rep.apogee_found_m, 3) == 114.283


@pytest.mark.parametrize("name, options, words", MISTAKES)
def test_handmade_layout_fails_with_diagnosis(tmp_path, name, options, words):
    kw, title = LAYOUTS[name]
    rep = validate(team_workbook(tmp_path / f"{name}.xlsx", title=title, **kw, **options))
    assert not rep.passed
    messages = [c.message for c in rep.failed]
    assert any(words in m for m in messages), messages


def test_feet_message_reads_like_a_teaching_assistant(tmp_path):
    kw, title = LAYOUTS["A"]
    rep = validate(team_workbook(tmp_path / "a.xlsx", title=title, **kw, mistakes=["feet"]))
    roots = rep.mistakes()
    assert len(roots) == 1                      # one root cause, stated once
    height = roots[0]
    assert height.name == "Numerical: Height column" and height.cell == "G22"
    assert height.message.endswith("0.26306 is 0.0801806 m in feet: the column holds feet, "
                                   "not metres.")
    # the apogee cell is wrong only because of the height column: summarised, not repeated
    assert height.dependents == "Wrong only because of it: Apogee (Numerical!E3)."
    apogee = next(c for c in rep.failed if c.name == "Numerical: Apogee")
    assert apogee.downstream and apogee.cell == "E3"


def test_accumulated_time_gets_libreoffices_apogee(tmp_path):
    """REFERENCE.md, the floating-point trap: 'previous + dt' times, IF(t<=Bt): LibreOffice
    and Excel give 114.283 m; strict IEEE would give 109.582 m."""
    rep = validate(team_workbook(tmp_path / "acc.xlsx", time_style="accumulate"))
    assert rep.passed and round(rep.apogee_found_m, 3) == 114.283
    # formulas.ExcelModel takes the same branch: test_engines.test_excel_model_compares_as_excel


@pytest.mark.parametrize("cutoff, mistakes, scheme", [
    ("<", [], "before"), ("<=", ["height_explicit"], "explicit Euler")])
def test_paper_team_schemes_are_named_and_judged_on_apogee(tmp_path, cutoff, mistakes, scheme):
    rep = validate(team_workbook(tmp_path / "s.xlsx", cutoff=cutoff, mistakes=mistakes))
    assert rep.passed, [c.message for c in rep.failed]
    assert scheme in rep.scheme and any(scheme in n for n in rep.notes)
    if cutoff == "<":
        # REFERENCE.md: 109.582 m with t < Bt, 114.283 m on the paper's scheme (t <= Bt);
        # the headline's expected apogee is the scheme's the sheet is judged on
        assert round(rep.apogee_found_m, 3) == 109.582 == round(rep.apogee_expected_m, 3)
        assert round(rep.apogee_reference_scheme_m, 3) == 114.283
        assert "109.582 m expected on the sheet's scheme (114.283 m on the reference scheme)" in \
            validation_text(rep)


def test_table_too_short_says_extend(tmp_path):
    rep = validate(team_workbook(tmp_path / "short.xlsx", rows=60))
    assert any("extend the table" in c.message for c in rep.failed)


def test_nonuniform_time_step(tmp_path):
    path = team_workbook(tmp_path / "t.xlsx", time_style="accumulate")
    wb = load_workbook(path)
    wb["Numerical"]["A60"] = "=A59+0.06"
    wb.save(path)
    rep = validate(path)
    [root] = rep.mistakes()
    assert root.cell == "A60" and ("A60's formula differs from the rows above and below it "
                                   "(=A59+0.06 instead of =A59+$B$13)") in root.message


def test_error_value_names_its_cell_and_source(tmp_path):
    path = team_workbook(tmp_path / "e.xlsx")
    wb = load_workbook(path)
    wb["Numerical"]["B15"] = 0      # burn time 0: thrust = impulse / 0
    wb.save(path)
    rep = validate(path)
    c = next(c for c in rep.failed if c.cell == "B16")
    assert "#DIV/0!" in c.message and "Burn time (s) (B15) is 0, so B16 divides by zero" \
        in c.message
    assert c.dependents and "Speed" in c.dependents


@pytest.mark.slow
def test_cached_value_tampering_is_caught(tmp_path, key):
    import shutil

    from xlsxparts import tamper_cached
    path = tmp_path / "tampered.xlsx"
    shutil.copy(key, path)
    tamper_cached(path, "B17", 0.5)        # Simplified!B17 is the first sheet's formula
    rep = validate(path, rubric=Rubric())
    c = next(c for c in rep.failed if c.name == "cached values")
    assert c.sheet == "Simplified" and c.cell == "B17"
    assert "stored 0.5, recomputed 0.246" in c.message and "edited by hand" in c.message


@pytest.mark.slow
def test_validate_cli_json_schema_and_exit_codes(tmp_path, key):
    r = run_cli("validate", str(key), "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert set(d) >= {"passed", "checks", "apogee_m", "errors"}
    assert d["passed"] is True and d["errors"] == []
    assert set(d["apogee_m"]) >= {"found", "expected"}
    assert set(d["checks"][0]) >= {"name", "sheet", "cell", "expected", "found", "passed",
                                   "message"}
    kw, title = LAYOUTS["B"]
    bad = team_workbook(tmp_path / "b.xlsx", title=title, **kw, mistakes=["drag_sign"])
    r = run_cli("validate", str(bad), "--parts", "numerical")
    assert r.returncode == 1
    lines = r.stdout.splitlines()
    assert lines[0].startswith("b.xlsx: FAIL")
    assert "Failed:" in r.stdout and "Passed:" in r.stdout
    assert r.stdout.index("Failed:") < r.stdout.index("Passed:")
    r = run_cli("validate", str(tmp_path / "nope.xlsx"))
    assert r.returncode == 2 and r.stderr.strip() == f"Error: {tmp_path / 'nope.xlsx'}: no such file"


@pytest.mark.slow
def test_tolerance_options(tmp_path):
    kw, title = LAYOUTS["A"]
    path = team_workbook(tmp_path / "c.xlsx", title=title, **kw, cutoff="<")
    assert run_cli("validate", str(path), "--parts", "numerical").returncode == 0
    # 'before' is 4.1 % off the reference apogee: a 1 % scheme tolerance fails it
    assert run_cli("validate", str(path), "--parts", "numerical", "--scheme-tol",
                   "0.01").returncode == 1
