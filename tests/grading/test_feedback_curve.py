"""Feedback for a thrust-curve sheet: the chart's reference is the flight the validator judged
the sheet against (the workbook's own curve), and each mistake is listed once, with the
checks that fail only because of it."""

from __future__ import annotations

import math

import openpyxl
import pytest

from rocketsheet.grading import feedback
from rocketsheet.grading.submission import check_submission, submission_json
from curveflight import apogee, curve


@pytest.mark.slow
def test_curve_sheet_feedback(tmp_path, motor_key_file):
    wb = openpyxl.load_workbook(motor_key_file)
    ws = wb["Numerical"]
    planted = 0
    for row in ws.iter_rows():
        for c in row:        # the mass burned in proportion to time, not to impulse delivered
            v = c.value
            if isinstance(v, str) and v.startswith("=$B$8-$B$9*E") and v.endswith("/$B$19"):
                c.value = v.replace(f"E{c.row}/$B$19", f"B{c.row}/$B$20")
                planted += 1
    assert planted > 50
    wb.save(tmp_path / "team.xlsx")
    rep, extras = check_submission(tmp_path / "team.xlsx")
    d = submission_json(rep, extras)
    t, f = curve()
    ref = d["course"]["series"]["reference"]
    assert math.isclose(ref["apogee_m"], apogee(t, f), rel_tol=1e-9)   # not 114.28 m
    rows = feedback.mistakes(d)
    assert len(rows) == len(rep.mistakes()) == 1
    assert "in proportion to time" in rows[0]["diagnosis"]
    assert "Wrong only because of it" in rows[0]["diagnosis"]
    text = feedback.feedback_text(d)
    assert "Mistakes (1)" in text
    assert "Fehskens-Malewicki" in text          # parts by their titles, not their keys


@pytest.mark.parametrize("diagnosis, joined", [
    ("C56 reads G52, 2 rows back: it skips the row between",
     "C56 reads G52, 2 rows back: it skips the row between. Wrong only because of it: Speed."),
    ("The mass never falls.", "The mass never falls. Wrong only because of it: Speed.")])
def test_a_mistakes_dependents_follow_its_diagnosis_as_a_sentence(diagnosis, joined):
    """A diagnosis written without its full stop still ends before the list of the checks
    wrong only because of it (the page showed '... the row between Wrong only ...')."""
    rows = feedback.mistakes({"checks": [{"name": "Numerical: Drag column", "passed": False,
                                          "diagnosis": diagnosis,
                                          "dependents": "Wrong only because of it: Speed."}]})
    assert rows[0]["diagnosis"] == joined
    assert rows[0]["expected"] == "—"        # no expected value: not an "empty" cell
