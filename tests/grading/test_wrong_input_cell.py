"""A Numerical table that reads one of two Cd cells on its sheet (the body's 0.77) while the
other one (0.95 with the launch lug, Figure 23's), unread beside it, is the Cd the
Fehskens-Malewicki and Web parts use: the table reads the wrong input cell. Judged on its own
inputs the table is right; only the workbook's other parts tell."""

from __future__ import annotations

import pytest
from openpyxl import load_workbook

from conftest import copy_into
from rocketsheet.grading import validate


def _key_with_two_cd(tmp_path, method_key_file, read_body: bool):
    """The method key (conftest: the parts' sheets as the key has them) with a second Cd
    cell on its Numerical sheet, validated on every default part."""
    path = copy_into(method_key_file, tmp_path)
    wb = load_workbook(path)
    ws = wb["Numerical"]
    assert ws["A15"].value.startswith("C (drag") and ws["B15"].value == 0.95
    fm = [c.value for row in wb["Fehskens-Malewicki"].iter_rows() for c in row]
    assert not any(isinstance(v, str) and "Numerical!" in v for v in fm)   # its own inputs
    ws["J15"], ws["K15"] = "Cd with launch lug", 0.95
    if read_body:                        # the cell the table's drag reads holds the body's
        ws["A15"], ws["B15"] = "C body (no lug)", 0.77
    wb.save(path)
    return validate(path)


@pytest.mark.slow
def test_table_reading_the_other_cd_cell_is_named(tmp_path, method_key_file):
    rep = _key_with_two_cd(tmp_path, method_key_file, read_body=True)
    assert not rep.passed
    c = next(c for c in rep.failed if c.name == "Numerical: Cd")
    assert c.cell == "K15" and "wrong input cell" in c.message and "0.77" in c.message


@pytest.mark.slow
def test_an_unread_second_cd_cell_alone_is_no_mistake(tmp_path, method_key_file):
    rep = _key_with_two_cd(tmp_path, method_key_file, read_body=False)
    assert rep.passed, [c.message for c in rep.failed]


def _typed_burnout(tmp_path, formula):
    from openpyxl import load_workbook
    from handmade import team_workbook
    path = team_workbook(tmp_path / "t.xlsx", params_at=(3, 1), table_at=(20, 1))
    wb = load_workbook(path)
    ws = wb["Numerical"]
    assert ws["A6"].value.startswith("Propellant") and ws["B7"].value == "=$B$5-$B$6"
    ws["B7"] = formula
    wb.save(path)
    from rocketsheet.grading import Rubric, validate
    return validate(path, rubric=Rubric(parts=("numerical",)))


def test_a_burnout_mass_less_a_typed_engine_mass_is_named(tmp_path):
    """=B5-0.0471 (the D12's whole mass, REFERENCE.md's 47 g engine) while the propellant
    input B6 (0.021 kg) sits unread: judged on its own inputs the table is right, but its
    burnout mass is Figure 23's launch mass less the wrong number (0.225 kg wanted)."""
    rep = _typed_burnout(tmp_path, "=$B$5-0.0471")
    assert not rep.passed
    bad = next(c for c in rep.failed if c.name == "Numerical: burnout mass")
    assert abs(bad.expected - (0.246 - 0.021)) < 1e-12 and abs(bad.found - 0.1989) < 1e-12
    assert "propellant" in bad.message and "0.0471" in bad.message


def test_a_burnout_mass_with_the_propellant_typed_in_passes(tmp_path):
    """=B5-0.021: the propellant typed where its cell says the same is no mistake here."""
    rep = _typed_burnout(tmp_path, "=$B$5-0.021")
    assert not [c for c in rep.failed if c.name == "Numerical: burnout mass"]


def test_the_area_from_a_parachute_diameter_is_a_wrong_input_cell(tmp_path):
    """The area from the parachute's 0.30 m (a cell labelled so, beside the inputs) while the
    sheet's Diameter (m), 0.051, is read by no formula: judged on the labelled diameter, the
    area and the columns after it are wrong, and the input cell is named."""
    import math
    from handmade import edited, team_workbook
    from rocketsheet.grading import Rubric
    path = edited(team_workbook(tmp_path / "t.xlsx", params_at=(3, 1), table_at=(20, 1)),
                  "Numerical", {"D8": "Parachute diameter (m)", "E8": 0.30,
                                "B9": "=PI()*($E$8/2)^2"},
                  before={"A8": "Diameter (m)", "B9": "=PI()*($B$8/2)^2"})
    rep = validate(path, rubric=Rubric(parts=("numerical",)))
    assert not rep.passed
    bad = next(c for c in rep.failed if "Parachute diameter (m)" in c.message)
    assert "Numerical!E8, 0.3" in bad.message and "Diameter (m) (Numerical!B8, 0.051) is " \
        "read by no formula" in bad.message, bad.message
    area = next(c for c in rep.checks if c.name == "Numerical: Area")
    assert area.found == pytest.approx(math.pi * 0.15 ** 2, rel=1e-12)
    assert area.expected == pytest.approx(math.pi * 0.0255 ** 2, rel=1e-12)


def test_a_speed_from_the_previous_rows_acceleration_is_named(tmp_path):
    """V(n) = V(n-1) + a(n-1) dt with the drag from the previous row's speed: no stated
    scheme; the report names the speed's cell, the previous row's acceleration it reads and
    the row's own it should (REFERENCE.md's scheme: V(n) = V(n-1) + a(n) dt)."""
    from handmade import edited, team_workbook
    from rocketsheet.grading import Rubric
    path = edited(team_workbook(tmp_path / "t.xlsx", params_at=(3, 1), table_at=(20, 1)),
                  "Numerical", {f"F{r}": f"=F{r - 1}+E{r - 1}*$B$13" for r in range(22, 160)},
                  before={"F22": "=F21+E22*$B$13", "E20": "Acceleration (m/s^2)"})
    rep = validate(path, rubric=Rubric(parts=("numerical",)))
    speed = next(c for c in rep.failed if c.name == "Numerical: Speed column")
    assert not speed.downstream and "F23 reads E22, the previous row's acceleration, where " \
        "the speed takes this row's acceleration (E23)." in speed.message, speed.message


def test_a_max_speed_cell_over_the_acceleration_column_is_named(tmp_path):
    """The cell labelled "Max speed (m/s)" takes MAX of the acceleration column: the results
    take it for a max acceleration, but its label says what it is meant to be, so it is
    checked as the max speed; it shows Figure 23's max acceleration, 32.072 m/s^2
    (REFERENCE.md), and its formula is spelled out by the column it reads."""
    from handmade import edited, team_workbook
    from rocketsheet.grading import Rubric
    path = edited(team_workbook(tmp_path / "t.xlsx", params_at=(3, 1), table_at=(20, 1)),
                  "Numerical", {"E4": "=MAX(E21:E160)"},
                  before={"D4": "Max speed (m/s)", "E4": "=MAX(F21:F160)"})
    rep = validate(path, rubric=Rubric(parts=("numerical",)))
    bad = next(c for c in rep.failed if c.name == "Numerical: Max speed")
    assert bad.cell == "E4" and round(bad.found, 3) == 32.072
    assert "over E21:E160 (Acceleration (m/s^2), =" in bad.message, bad.message


def test_a_max_acceleration_cell_over_the_net_force_column_is_named(tmp_path):
    """A cell labelled "Max acceleration (m/s^2)" over the net-force column: checked as the
    max acceleration, Figure 23's 32.072 m/s^2 (REFERENCE.md), and its column named."""
    from handmade import edited, team_workbook
    from rocketsheet.grading import Rubric
    path = edited(team_workbook(tmp_path / "t.xlsx", params_at=(3, 1), table_at=(20, 1)),
                  "Numerical", {"D5": "Max acceleration (m/s^2)", "E5": "=MAX(D21:D160)"},
                  before={"D4": "Max speed (m/s)", "D5": None, "D20": "Net force (N)"})
    rep = validate(path, rubric=Rubric(parts=("numerical",)))
    bad = next(c for c in rep.failed if c.name == "Numerical: Max acceleration")
    assert bad.cell == "E5" and round(bad.expected, 3) == 32.072
    assert "over D21:D160 (Net force (N), =" in bad.message, bad.message
