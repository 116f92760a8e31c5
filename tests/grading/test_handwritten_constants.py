"""What teams type by hand, judged on what it computes:
- π typed as 3.14159 or 3.1416 in an area: the method is right, the constant is rounded, so the
  part is judged on a reference with the same π (with a note), not failed in the sixth digit;
- an input typed as a formula of a number (=21/1000) is still an input;
- Figure 31's altitude step with dt*dt/2 instead of dt^2 is still Figure 31's (here with a
  constant density, a stated variant judged on its own reference);
- the apogee in feet (Figure 23's display line) is checked where present: metres divided by
  3.28084 is named."""

from __future__ import annotations

import pytest
from template_fill import filled_and_edited
from rocketsheet.grading import Rubric, validate
from rocketsheet.sheets import layout


def _filled(tmp_path, template, edit):
    return validate(filled_and_edited(template, tmp_path, edit), "fast", rubric=Rubric())


def _by_hand(wb):
    wb["Numerical"]["B12"] = "=3.14159*(B11/2)^2"
    f = wb["Fehskens-Malewicki"]
    f["B18"] = "=3.1416*B10^2/4"
    f["B7"] = f"={round(f['B7'].value * 1000, 9)}/1000"
    w = wb["Web Numerical"]
    tw = layout.WEB_TABLE
    for r in range(tw.first_row, tw.first_row + 121):
        p = r - 1
        w[f"C{r}"] = "=$B$16"
        w[f"J{r}"] = (f"=I{r}*$B$20+H{r}*$B$20*$B$20/2" if r == tw.first_row
                      else f"=J{p}+I{r}*$B$20+H{r}*$B$20*$B$20/2")


@pytest.mark.slow
def test_hand_typed_constants_pass_with_notes(tmp_path, paper_template_file):
    rep = _filled(tmp_path, paper_template_file, _by_hand)
    assert rep.passed, [c.message for c in rep.failed][:3]
    notes = " ".join(rep.notes)
    assert "Numerical: π is typed as 3.14159" in notes
    assert "Fehskens-Malewicki: π is typed as 3.1416" in notes
    assert "constant air density" in notes
    fm = {r["role"]: r["cell"] for r in rep.input_roles["fm"]}
    assert fm.get("mp") == "Fehskens-Malewicki!B7"


@pytest.mark.slow
def test_apogee_in_feet_divided_is_named(tmp_path, paper_template_file):
    def feet_divided(wb):
        wb["Numerical"]["I10"] = "=I9/3.28084"
    rep = _filled(tmp_path, paper_template_file, feet_divided)
    bad = [c for c in rep.failed if c.name == "Numerical: Apogee in feet"]
    assert bad and "divided by 3.28084" in bad[0].message
    assert bad[0].found == pytest.approx(rep.apogee_found_m / 3.28084, rel=1e-12)
    assert [c.name for c in rep.failed] == ["Numerical: Apogee in feet"]
