"""An input typed in a common unit and converted with the wrong factor is named.

A team types its measurements as measured (the diameter 5.1 cm, the propellant 21 g) and
converts them with a formula beside them; a factor filled down from the gram row (/1000) turns
the centimetres into 0.0051 m. The sheet is laid out by hand (tests/handmade.py); its flight is
worked out in plain Python (tests/grading/fig23_loop.py) on the diameter it really uses.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from openpyxl import Workbook

for _p in (Path(__file__).resolve().parent, Path(__file__).resolve().parents[1]):
    sys.path.insert(0, str(_p))
from fig23_loop import figure23_flight  # noqa: E402
from handmade import FIG23, numerical_sheet  # noqa: E402

from rocketsheet.grading import validate  # noqa: E402
from rocketsheet.grading.rubric import Rubric  # noqa: E402


def sheet(path: Path, cm_factor: int) -> Path:
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    a = numerical_sheet(ws, params_at=(3, 1), rows=160)
    ws["G3"], ws["H3"], ws["I3"] = "Diameter as measured", 5.1, "cm"
    ws["G4"], ws["H4"], ws["I4"] = "Propellant as weighed", 21, "g"
    ws[a["d"].replace("$", "")] = f"=H3/{cm_factor}"
    ws[a["mp"].replace("$", "")] = "=H4/1000"
    wb.save(path)
    return path


def run(path):
    return validate(path, rubric=Rubric().with_parts(["numerical"]))


def test_centimetres_over_100_pass(tmp_path):
    rep = run(sheet(tmp_path / "ok.xlsx", 100))
    assert rep.passed, [c.message for c in rep.failed][:3]
    assert round(rep.apogee_found_m, 3) == 114.283           # REFERENCE.md, 1.65 s


def test_centimetres_over_1000_name_the_conversion(tmp_path):
    rep = run(sheet(tmp_path / "bad.xlsx", 1000))
    assert not rep.passed
    # the sheet flies a 0.0051 m rocket: its apogee, worked out independently
    apogee, _ = figure23_flight(dict(FIG23, d=0.0051), rows=160)
    assert rep.apogee_found_m == pytest.approx(apogee, rel=1e-9)
    roots = rep.mistakes()
    assert len(roots) == 1, [c.message for c in roots]
    msg = roots[0].message
    assert "Diameter" in msg and "cm" in msg and "/100" in msg and "/1000" in msg, msg
    assert "conversion" in msg
    assert "too short" not in msg
