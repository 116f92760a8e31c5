"""More ways teams write a table's rows, each read for what it computes:
- a weight column IF(t <= Bt, mo, mb) * g with no mass column, the acceleration dividing by
  the same IF (g was not found, so the re-runs on other inputs kept g = 9.81);
"""

from __future__ import annotations

import pytest

from template_fill import filled_and_edited
from rocketsheet.grading import Rubric, validate
from rocketsheet.sheets import layout

NT = layout.NUMERICAL_TABLE


def _report(tmp_path, template, edit):
    return validate(filled_and_edited(template, tmp_path, edit), "fast", rubric=Rubric())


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
    assert rep.passed, [c.message for c in rep.failed][:3]
    assert round(rep.apogee_found_m, 3) == 114.283                 # REFERENCE.md, method 2
    assert ("g", "Numerical!B14") in {(r["role"], r["cell"]) for r in rep.input_roles["numerical"]}
    runs = rep.input_sets["numerical"]
    assert len(runs) >= 3 and all(r["passed"] for r in runs)
