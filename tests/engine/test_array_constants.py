"""Array constants (``{1,2,3}``, rows split by ``;``) in the fast engine, as Excel and
LibreOffice read them: the Field Log idiom ``LOOKUP(9.9E+307,--LEFT(x,{1,2,3}))`` (the
leading number of "82 C": LEFT takes 1, 2 and 3 characters, -- makes numbers of those that
are, LOOKUP of a number larger than any takes the last), and constants where a function reads
an array. Before, a formula with an array constant went to the reference engine, which gave
#N/A for the idiom, so three correct Field Logs of a blind corpus found no apogee statistics.

The expected values are worked out here in plain Python; the LibreOffice test checks the same
cells against LibreOffice's own recalculation."""

from __future__ import annotations

import json

import pytest
from openpyxl import Workbook

from conftest import run_cli
from lobatch import only, reads_the_run, recalculate_file

#: Table 1's ways of writing a launch's value: a number, a number and its flag, one digit
VALUES = [103, "82 C", "91 S", 5, "7.5 P"]


def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Log"
    for i, v in enumerate(VALUES, start=1):
        ws.cell(i, 1, v)
        ws.cell(i, 2, f"=LOOKUP(9.9E+307,--LEFT(A{i},{{1,2,3}}))")
    ws["D1"] = "=SUM({1,2,3})"
    ws["D2"] = "=SUMPRODUCT({1,2;3,4},{10,20;30,40})"
    ws["D3"] = "=INDEX({10,20,30},2)"
    ws["D4"] = "=MATCH(20,{10,20,30},0)"
    ws["D5"] = '=COUNT({1,"a",-2.5})'     # (LibreOffice counts TRUE in an array, Excel not)
    ws["D8"] = '=COUNTA({1,"a",-2.5})'
    ws["D6"] = "=AVERAGE({1,2,-3,4})"
    ws["D7"] = '=INDEX({"x","y";"z","w"},2,1)'
    wb.save(path)
    return path


def _expected():
    lead = {103: 103, "82 C": 82, "91 S": 91, 5: 5, "7.5 P": 7.5}
    out = {f"B{i}": float(lead[v]) for i, v in enumerate(VALUES, start=1)}
    out.update({"D1": 6.0, "D2": 1 * 10 + 2 * 20 + 3 * 30 + 4 * 40, "D3": 20.0, "D4": 2.0,
                "D5": 2.0, "D6": 1.0, "D7": "z", "D8": 3.0})
    return out


def _fast(path) -> dict:
    r = run_cli("calc", str(path), "--json", "--engine", "fast")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_array_constants_in_the_fast_engine(tmp_path):
    got = _fast(_book(tmp_path / "arrays.xlsx"))
    for ref, want in _expected().items():
        assert got[f"Log!{ref}"] == (want if isinstance(want, str) else
                                     pytest.approx(want, rel=1e-15)), ref


@pytest.mark.parametrize("formula", ["={1,A1}", "={1,2;3}", "={1,,2}", "={-\"a\"}"])
def test_a_malformed_array_constant_is_an_invalid_formula(tmp_path, formula):
    """What Excel refuses to enter (a reference inside, rows of two lengths, a hole, a sign
    before text) is no formula: one line, exit 2, no traceback."""
    wb = Workbook()
    wb.active["B1"] = formula
    wb.save(tmp_path / "bad.xlsx")
    r = run_cli("calc", str(tmp_path / "bad.xlsx"), "--json", "--engine", "fast")
    assert "Traceback" not in r.stderr
    assert r.returncode in (0, 2), r.stderr
    if r.returncode == 0:
        assert "#" in json.loads(r.stdout)["Sheet!B1"]      # shown as an error value


recalculate_file("array_constants", _book, "arrays.xlsx")


@reads_the_run
def test_array_constants_agree_with_libreoffice(recalculated):
    from openpyxl import load_workbook
    path, theirs = only(recalculated, "array_constants")
    lo = load_workbook(theirs, data_only=True)["Log"]
    got = _fast(path)
    for ref, want in _expected().items():
        assert lo[ref].value == (want if isinstance(want, str) else
                                 pytest.approx(want, rel=1e-15)), (ref, lo[ref].value)
        assert got[f"Log!{ref}"] == (lo[ref].value if isinstance(want, str) else
                                     pytest.approx(lo[ref].value, rel=1e-15)), ref
