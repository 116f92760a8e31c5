"""Whatever engine evaluates a cell, no file but the submission is opened,
every external target is reported, and cycles are reported.

The submission reads a classmate's file through INDIRECT, through a defined name pointing
outside the graded folder, and through a plain external reference, and holds a function only
the formulas package knows (GCD), which forces the per-shape fallback. An audit hook in a
fresh process records every file opened; the classmate's and the outside file must not be.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from openpyxl import Workbook
from openpyxl.workbook.defined_name import DefinedName

from rocketsheet.errors import EvaluationError
from rocketsheet.engine import evaluate
from rocketsheet.xlsx.reader import read_workbook


def _target(path: Path) -> Path:
    wb = Workbook()
    wb.active.title = "Numerical"
    wb.active["I9"] = 114.283
    path.parent.mkdir(parents=True, exist_ok=True)
    wb.save(path)
    return path


def hostile_submission(d: Path) -> Path:
    graded = d / "graded"
    _target(graded / "good1.xlsx")
    _target(d / "outside" / "secret.xlsx")
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    ws["A1"] = "=INDIRECT(\"'[good1.xlsx]Numerical'!I9\")"
    ws["A2"] = "=Secret"
    ws["A3"] = "='[good1.xlsx]Numerical'!I9"
    ws["A4"] = "=GCD(12,8)"                                    # formulas only: fallback
    ws["A5"] = "=GCD(INDIRECT(\"'[good1.xlsx]Numerical'!I9\"),2)"   # fallback + external
    ws["A6"] = '=WEBSERVICE("http://example.com/apogee")'
    ws["A7"] = '=INDIRECT("[1]Numerical!I9")'
    ws["A8"] = '=CELL("filename")'
    ws["A9"] = "=SUMPRODUCT(1)+GCD(1,1)"
    wb.defined_names["Secret"] = DefinedName(
        "Secret", attr_text="'../outside/[secret.xlsx]Numerical'!$I$9")
    p = graded / "sub.xlsx"
    wb.save(p)
    return p


_AUDIT = r"""
import json, sys
opened = []
def hook(event, args):
    if event in ("open", "os.listdir", "os.scandir") and args and \
            isinstance(args[0], (str, bytes)) and \
            any(w in str(args[0]) for w in ("good1.xlsx", "secret.xlsx", "/outside")):
        opened.append(str(args[0]))
sys.addaudithook(hook)
from rocketsheet.engine import evaluate
from rocketsheet.xlsx.reader import read_workbook
ev = evaluate(read_workbook(sys.argv[1]), sys.argv[2])
print(json.dumps({"opened": opened, "external": [list(map(str, x)) for x in ev.external_refs],
                  "fallback": ev.fallback_cells, "why": ev.fallback_functions,
                  "A4": ev.get("Numerical", 4, 1), "engine": ev.engine,
                  "values": [str(ev.get("Numerical", r, 1)) for r in range(1, 10)]}))
"""


@pytest.mark.slow
def test_no_other_file_opened_with_the_fallback_forced(tmp_path):
    sub = hostile_submission(tmp_path)
    out = subprocess.run([sys.executable, "-c", _AUDIT, str(sub), "auto"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["opened"] == []
    assert r["engine"] == "fast+formulas" and "Numerical!A4" in r["fallback"]
    assert r["A4"] == 4.0                               # GCD(12, 8), by formulas
    assert r["values"][:3] == ["#REF!"] * 3 and "114.283" not in out.stdout
    targets = " | ".join(t for _, _, t in r["external"])
    for needle in ["'[good1.xlsx]Numerical'!I9", "[secret.xlsx]Numerical", "WEBSERVICE()",
                   "[1]Numerical!I9", 'CELL("filename")']:
        assert needle in targets, (needle, targets)
    cells = {c for _, c, _ in r["external"]}
    assert {"A1", "A3", "A5", "A6", "A7", "A8"} <= cells, cells


def test_formulas_engine_refuses_the_same_file(tmp_path):
    sub = hostile_submission(tmp_path)
    out = subprocess.run([sys.executable, "-c", _AUDIT, str(sub), "formulas"],
                         capture_output=True, text=True, timeout=120)
    assert "external references, which the formulas engine would follow" in out.stderr
    assert "good1" not in out.stdout


def test_guard_refuses_what_static_checks_miss(tmp_path):
    """The audit-hook gate itself: inside an evaluation, opening another file fails."""
    from rocketsheet.engine.guard import only_this_file
    other = _target(tmp_path / "other.xlsx")
    mine = _target(tmp_path / "mine.xlsx")
    with only_this_file(mine) as blocked:
        mine.read_bytes()                     # the submission itself is fine
        with pytest.raises(PermissionError):
            other.read_bytes()
    assert blocked == [str(other)]
    other.read_bytes()                        # and only while evaluating


def _cycle_book(path: Path, fallback_cell: bool = True) -> Path:
    wb = Workbook()
    a = wb.active
    a.title = "One"
    b, c = wb.create_sheet("Two"), wb.create_sheet("Three")
    a["A1"] = "=Two!A1+1"
    b["A1"] = "=Three!A1*2"
    c["A1"] = "=One!A1"
    if fallback_cell:
        c["B1"] = "=GCD(4,6)"                  # a cell only formulas evaluates
    wb.save(path)
    return path


@pytest.mark.slow
@pytest.mark.parametrize("engine", ["auto", "fast", "formulas"])
def test_cycle_across_three_sheets_reported_by_every_engine(tmp_path, engine):
    wb = read_workbook(_cycle_book(tmp_path / "cycle.xlsx", fallback_cell=engine != "fast"))
    with pytest.raises(EvaluationError, match="circular reference") as e:
        evaluate(wb, engine)
    for cell in ("One!A1", "Two!A1", "Three!A1"):
        assert cell in str(e.value)
