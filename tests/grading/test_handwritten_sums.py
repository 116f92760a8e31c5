"""Sums and orders a team writes its own way, read for what they compute:
- the launch mass as SUM(B6:B7) beside a mass column that adds B6 + B7 (the launch mass was
  counted twice), and the net force as SUM(C:D) - m g (the thrust column was taken for the
  time column, because the mass compares the thrust);
- Figure 31's mass as MAX(mb, mo - dec t), the floor first;
- Figure 22 with Sb = Vmax Bt / 2 (no Vav cell read), Eq 1 as (2 mo - mp)/2 and Eq 9 as
  SUM(Sb, Sc); the apogee in feet with x 3.28 (a display line: a note);
- a Simplified weight with g typed (C19*9.81) while g is an input: named."""

from __future__ import annotations

import pytest
from template_fill import filled_and_edited
from rocketsheet.grading import Rubric, validate
from rocketsheet.sheets import layout


def _filled(tmp_path, template, edit):
    return validate(filled_and_edited(template, tmp_path, edit), "fast", rubric=Rubric())


def _own_sums(wb):
    s = wb["Simplified"]
    s["C19"] = "=(2*B17-B10)/2"
    s["C26"] = "=C22*B7/2"
    s["C32"] = "=SUM(C26,C29)"
    n = wb["Numerical"]
    n["B8"] = "=SUM(B6:B7)"
    n["B16"] = "=-B14*B8"
    t = layout.NUMERICAL_TABLE
    for r in range(t.first_row, t.first_row + 126):
        n[f"E{r}"] = f"=IF(C{r}>0,$B$6+$B$7,$B$8-$B$9)"
        n[f"F{r}"] = f"=SUM(C{r}:D{r})-E{r}*$B$14"
    n["I10"] = "=I9*3.28"
    w = wb["Web Numerical"]
    tw = layout.WEB_TABLE
    for r in range(tw.first_row, tw.first_row + 121):
        w[f"F{r}"] = f"=MAX($B$9,$B$7-$B$13*B{r})"


@pytest.mark.slow
def test_own_sums_and_orders_pass(tmp_path, paper_template_file):
    rep = _filled(tmp_path, paper_template_file, _own_sums)
    assert rep.passed, [c.message for c in rep.failed][:3]
    assert any("3.28 ft per m" in n for n in rep.notes)
    # the launch mass once: Figure 23's 0.235 + 0.011 kg (REFERENCE.md), not twice
    assert rep.inputs_used["numerical"].launch_mass_kg == pytest.approx(0.246, rel=1e-12)
    assert round(rep.apogee_found_m, 3) == 114.283            # REFERENCE.md, method 2
    assert {c.name for c in rep.checks if c.part == "simplified" and c.passed} >= {
        "Simplified: Eq 7 Sb = where the burnout occurs",
        "Simplified: Eq 9 St (total ascend, no air)", "Simplified: Eq 10 S = expected apogee"}


@pytest.mark.slow
def test_typed_g_in_the_weight_is_named(tmp_path, paper_template_file):
    def typed_g(wb):
        wb["Simplified"]["C20"] = "=C19*9.81"
    rep = _filled(tmp_path, paper_template_file, typed_g)
    bad = [c for c in rep.failed if c.name == "Simplified: other inputs"]
    assert bad and "Simplified!C20 types 9.81" in bad[0].message
    assert "g input (Simplified!B11)" in bad[0].message
