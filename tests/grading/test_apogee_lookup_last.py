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
