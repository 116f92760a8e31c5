"""An apogee cell written as the last height before the speed turns negative,
``LOOKUP(2, 1/(V>=0), H)``, is graded as the apogee it is (Excel and LibreOffice give the
height; it is never #N/A)."""

from __future__ import annotations

from openpyxl import load_workbook

from handmade import team_workbook
from rocketsheet.grading import Rubric
from rocketsheet.grading import validate


def test_apogee_as_last_height_before_the_speed_turns_negative(tmp_path):
    path = team_workbook(tmp_path / "t.xlsx", title="Numerical", params_at=(2, 1),
                         table_at=(20, 1), rows=140)
    # team_workbook's columns: A time, B thrust, C drag, D net, E acc, F speed, G height
    wb = load_workbook(path)
    ws = wb["Numerical"]
    first, last = 21, 21 + 139
    ws["E2"] = f"=LOOKUP(2,1/(F{first}:F{last}>=0),G{first}:G{last})"
    wb.save(path)
    rep = validate(path, rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    # REFERENCE.md, method 2, 1.65 s, t <= Bt: 114.283 m; the speed's last non-negative row
    # is the apogee's row, so the last height before v < 0 is the maximum
    assert round(rep.apogee_found_m, 3) == 114.283


def test_a_copy_of_the_time_column_is_not_the_time_of_apogee(tmp_path):
    """A second sheet that links the table's time column row by row holds, on the apogee's
    row, the apogee's time: it is a column, not the time-of-apogee cell, which is the
    INDEX/MATCH beside the apogee (REFERENCE.md, 1.65 s, t <= Bt: 114.283 m)."""
    path = team_workbook(tmp_path / "t.xlsx", title="Numerical", params_at=(2, 1),
                         table_at=(20, 1), rows=140)
    wb = load_workbook(path)
    ws = wb["Numerical"]
    first, last = 21, 21 + 139
    ws["D2"], ws["E2"] = "Apogee (m)", f"=MAX(G{first}:G{last})"
    ws["D3"], ws["E3"] = "Time of apogee (s)", \
        f"=INDEX(A{first}:A{last},MATCH(E2,G{first}:G{last},0))"
    copy = wb.create_sheet("A Copy")
    for r in range(first, last + 1):
        copy[f"A{r}"] = f"=Numerical!A{r}"
    wb.save(path)
    rep = validate(path, rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    when = next(c for c in rep.checks if c.name == "Numerical: Time of apogee")
    assert (when.sheet, when.cell) == ("Numerical", "E3")
    assert round(rep.apogee_found_m, 3) == 114.283


def test_web_time_of_apogee_beside_a_linked_time_column():
    """corpus52's c19 (tests/data/spent/README.md): its trajectory sheet links the time
    column row by row; the time of apogee is the INDEX/MATCH beside the apogee, which
    follows the inputs, not the link on the apogee's row. Figure 31: 100.347 m at 5.05 s."""
    from pathlib import Path
    path = Path(__file__).resolve().parents[1] / "data" / "spent" / "web_on_two_sheets.xlsx"
    rep = validate(path, rubric=Rubric(parts=("web",)))
    assert rep.passed, [c.message for c in rep.failed]
    when = next(c for c in rep.checks if c.name == "Web Numerical: Time of apogee")
    assert (when.sheet, when.cell) == ("Calculadora web", "F4")
    assert round(when.found, 2) == 5.05
    apogee = next(c for c in rep.checks if c.name == "Web Numerical: Apogee")
    assert round(apogee.found, 3) == 100.347
