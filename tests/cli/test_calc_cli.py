"""`rocketsheet calc`: values as JSON, CSV or text, a copy with cached values, exit codes."""

from __future__ import annotations

import csv
import io
import json

import pytest
from openpyxl import Workbook, load_workbook

from conftest import run_cli


def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Sheet"
    ws["A1"], ws["A2"], ws["A3"] = 2, "x", 1.6500000000000008
    ws["B1"] = "=A1*21"
    ws["B2"] = "=1/0"
    ws["B3"] = "=A1>1"
    ws["B4"] = '=A2&"y"'
    ws["B5"] = "=1.65-A3"
    ws["B6"] = '="=HYPERLINK(1)"'
    other = wb.create_sheet("Other")
    other["A1"] = "=Sheet!B1+1"
    wb.save(path)
    return path


def test_json(tmp_path):
    r = run_cli("calc", str(_book(tmp_path / "b.xlsx")), "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == {"Sheet!B1": 42, "Sheet!B2": "#DIV/0!", "Sheet!B3": True,
                                    "Sheet!B4": "xy", "Sheet!B5": 0, "Sheet!B6": "=HYPERLINK(1)",
                                    "Other!A1": 43}


def test_csv_one_sheet_neutralises_formula_text(tmp_path):
    r = run_cli("calc", str(_book(tmp_path / "b.xlsx")), "--csv", "--sheet", "sheet")
    assert r.returncode == 0, r.stderr
    rows = list(csv.reader(io.StringIO(r.stdout)))
    assert rows[0] == ["sheet", "cell", "value"] and len(rows) == 7
    assert rows[1] == ["Sheet", "B1", "42"] and rows[3] == ["Sheet", "B3", "TRUE"]
    assert rows[6] == ["Sheet", "B6", "'=HYPERLINK(1)"]


@pytest.mark.slow
def test_output_copy_with_cached_values(tmp_path):
    src = _book(tmp_path / "b.xlsx")
    before = src.read_bytes()
    out = tmp_path / "out.xlsx"
    r = run_cli("calc", str(src), "-o", str(out))
    assert r.returncode == 0, r.stderr
    ws = load_workbook(out, data_only=True)["Sheet"]
    assert ws["B1"].value == 42 and ws["B2"].value == "#DIV/0!" and ws["B3"].value is True
    assert ws["B4"].value == "xy" and ws["B5"].value == 0
    assert load_workbook(out)["Sheet"]["B1"].value == "=A1*21"      # formulas kept
    assert src.read_bytes() == before
    r = run_cli("calc", str(src), "-o", str(out))                   # never over a file
    assert r.returncode == 2 and "exists; use --force" in r.stderr
    r = run_cli("calc", str(src), "-o", str(src), "--force")        # nor over the input
    assert r.returncode == 2 and "is the input workbook" in r.stderr
    assert src.read_bytes() == before
    assert run_cli("calc", str(src), "-o", str(out), "--force").returncode == 0
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_errors(tmp_path):
    r = run_cli("calc", str(tmp_path / "missing.xlsx"))
    assert r.returncode == 2 and r.stderr.startswith("Error: ") and "no such file" in r.stderr
    r = run_cli("calc", str(_book(tmp_path / "b.xlsx")), "--sheet", "Nope")
    assert r.returncode == 2 and "no sheet named 'Nope'" in r.stderr
    r = run_cli("calc", str(tmp_path / "b.xlsx"), "--json", "--csv")
    assert r.returncode == 2


@pytest.mark.slow
def test_notes_of_a_fallback_cell_print_with_exit_0(tmp_path):
    """A cell the fast engine sends to formulas (GCD, a function it does not compile) prints
    a note on stderr, never a traceback: =GCD(12, A2*B2) in C1 is GCD(12, 8) = 4, and the
    array formula {=A1:A2*B1:B2} entered over D1:D2 shows 1*3 and 2*4, computed here by
    hand."""
    from openpyxl.worksheet.formula import ArrayFormula
    wb = Workbook()
    ws = wb.active
    ws["A1"], ws["A2"], ws["B1"], ws["B2"] = 1, 2, 3, 4
    ws["C1"] = "=GCD(12,A2*B2)"
    ws["D1"] = ArrayFormula("D1:D2", "=A1:A2*B1:B2")
    wb.save(tmp_path / "k1.xlsx")
    r = run_cli("calc", str(tmp_path / "k1.xlsx"), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert (out["Sheet!C1"], out["Sheet!D1"], out["Sheet!D2"]) == (4, 1 * 3, 2 * 4)
    assert "note: " in r.stderr and "Sheet!C1" in r.stderr and "Traceback" not in r.stderr


def test_runs_in_the_limited_worker(tmp_path, monkeypatch):
    """--timeout bounds calc as it bounds validate: the work runs in the same worker."""
    import time

    from click.testing import CliRunner

    from rocketsheet import cli
    from rocketsheet.xlsx import calc as C
    monkeypatch.setattr(C, "run", lambda *a: time.sleep(60))
    t0 = time.monotonic()
    r = CliRunner().invoke(cli.cli, ["calc", str(_book(tmp_path / "b.xlsx")), "--timeout", "1"])
    assert r.exit_code == 2 and "timed out after 1 s" in r.output
    assert time.monotonic() - t0 < 30
    monkeypatch.setattr(C, "run", lambda *a: 1 / 0)
    r = CliRunner().invoke(cli.cli, ["calc", str(tmp_path / "b.xlsx")])
    assert r.exit_code == 3 and "ZeroDivisionError" in r.output and "Traceback" not in r.output


@pytest.mark.slow
def test_a_cell_the_formulas_package_fails_on_prints_no_traceback(tmp_path):
    """INDIRECT() with no argument goes to the formulas package, whose dispatcher (schedula)
    logged "Failed DISPATCHING ... Traceback" on stderr (the formula fuzzer's finding): the cell
    is an error with one note of ours, and stderr holds no traceback."""
    import openpyxl
    wb = openpyxl.Workbook()
    wb.active["A1"] = "=INDIRECT()"
    wb.active["A2"] = 2
    wb.save(tmp_path / "f.xlsx")
    r = run_cli("calc", str(tmp_path / "f.xlsx"))
    assert r.returncode == 0 and "Traceback" not in r.stderr and "DISPATCHING" not in r.stderr, \
        r.stderr


@pytest.mark.slow
def test_a_cycle_through_a_cell_the_formulas_package_computes_is_a_circular_reference():
    """tests/data/fuzz_cycle_through_fallback.xlsx is the workbook tests/cli/test_fuzz.py
    generated as case 272 of seed 7 (tests/helpers/fuzzing.py). Its S!F2 goes to the formulas
    package and reads S!F1, whose LOOKUP reads S!F2:F5. The cycle was swallowed as one cell's error and left S!F2
    marked "being computed"; calc --json then failed on the marker (exit 3). It is now reported
    as a circular reference, with exit 2."""
    from conftest import DATA
    r = run_cli("calc", "--json", str(DATA / "fuzz_cycle_through_fallback.xlsx"))
    assert r.returncode == 2 and "circular reference" in r.stderr and "S!F2" in r.stderr, \
        (r.returncode, r.stderr)
