"""Simplified and Fehskens-Malewicki results typed in as numbers, not computed.

The workbook is written here as a team that copied the answers would lay it out: Figure 22's
inputs typed, and beside them the results as numbers rounded to two decimals. The Simplified
results are worked out below with the paper's Eq 1-10 in plain Python; the Fehskens-Malewicki
apogee and coast time are REFERENCE.md's method 3 (1.65 s: 120.97 m, 3.72 s).
"""

from __future__ import annotations

from pathlib import Path

from openpyxl import Workbook

from rocketsheet.grading import validate
from rocketsheet.grading.rubric import Rubric

FIG22 = dict(impulse=17.0, bt=1.65, mp=0.025, g=9.81, d=0.5, mo=0.246)


def simplified():
    """Eq 1-10 of the paper, Figure 22's inputs."""
    p = FIG22
    mb = p["mo"] - p["mp"] / 2                       # Eq 1
    w = mb * p["g"]                                  # Eq 2
    thrust = p["impulse"] / p["bt"]                  # Eq 3
    vmax = (thrust / w - 1) * p["g"] * p["bt"]       # Eq 4
    sb = vmax / 2 * p["bt"]                          # Eq 7
    sc = vmax ** 2 / (2 * p["g"])                    # Eq 8
    return {"vmax": vmax, "sb": sb, "sc": sc, "st": sb + sc, "s": (sb + sc) * p["d"]}


def workbook(path: Path, results=True) -> Path:
    wb = Workbook()
    ws = wb.active
    ws.title = "Simplified"
    rows = [("Total Impulse", FIG22["impulse"]), ("Thrust Duration", FIG22["bt"]),
            ("Propellant Mass", FIG22["mp"]), ("g", FIG22["g"]),
            ("Drag effect factor d", FIG22["d"]), ("Lift-off mass", FIG22["mo"])]
    for i, (label, v) in enumerate(rows, 2):
        ws.cell(i, 1, label)
        ws.cell(i, 2, v)
    r = simplified()
    if results:
        for i, (label, key) in enumerate((("Vmax", "vmax"), ("Sb", "sb"), ("Sc", "sc"),
                                          ("St", "st"), ("S = expected apogee", "s")), 10):
            ws.cell(i, 1, label)
            ws.cell(i, 2, round(r[key], 2))
    fm = wb.create_sheet("FM")
    fm["A1"], fm["B1"] = "Burn time (s)", 1.65
    fm["A2"], fm["B2"] = "Coast time tc (s)", 3.72 if results else 1.0
    fm["A3"], fm["B3"] = "Apogee (m)", 120.97 if results else 2.0
    wb.save(path)
    return path


def test_simplified_equations_are_figure_22s():
    r = simplified()
    assert round(r["s"], 2) == 105.05 and round(r["vmax"], 2) == 56.62    # REFERENCE.md


def test_typed_results_are_named_and_earn_nothing(tmp_path):
    rep = validate(workbook(tmp_path / "typed.xlsx"),
                   rubric=Rubric().with_parts(["simplified", "fm"]))
    assert not rep.passed
    for title in ("Simplified", "Fehskens-Malewicki"):
        first = next(c for c in rep.failed if c.name.startswith(title + ":"))
        assert "typed numbers" in first.message, first.message
        assert "do not follow the inputs" in first.message
    assert "Simplified!B14" in " ".join(c.message for c in rep.failed)      # S, typed
    assert rep.part_fraction("simplified") == 0
    assert rep.part_fraction("fm") == 0


def test_no_results_at_all_is_not_programmed(tmp_path):
    rep = validate(workbook(tmp_path / "empty.xlsx", results=False),
                   rubric=Rubric().with_parts(["simplified", "fm"]))
    text = " ".join(c.message for c in rep.failed)
    assert "typed numbers, not formulas" not in text
    assert "no Simplified program found" in text
