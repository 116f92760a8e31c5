"""LOOKUP's vectors are arrays in any cell, as Excel and LibreOffice evaluate them: the
student idiom ``LOOKUP(2, 1/(V>=0), H)`` (the last height before the speed turns negative),
the array keys of a condition product (error keys are skipped), and sorted keys with
duplicates (the match is the last key not greater than the value).

The expected values are computed in the test from the typed columns; the LibreOffice test
checks the same cells against LibreOffice's own recalculation."""

from __future__ import annotations

import json

import pytest
from openpyxl import Workbook

from conftest import run_cli
from lobatch import only, reads_the_run, recalculate_file

#: a coasting flight's speed and height, typed as a student's table would hold them:
#: V(n) = 30 - 9.81 n dt, H(n) = H(n-1) + V(n) dt, dt = 0.25 s
DT = 0.25
SPEEDS = [30 - 9.81 * n * DT for n in range(20)]
HEIGHTS = []
for _n, _v in enumerate(SPEEDS):
    HEIGHTS.append(0.0 if _n == 0 else HEIGHTS[-1] + _v * DT)
N = len(SPEEDS)
#: sorted keys with a repeated key (Excel and LibreOffice differ on an error key inside sorted
#: data, so none is here: the idiom's keys are the errors checked)
SORTED = [1, 2, 3, 3, 3, 5, 8, 9]
PAYLOAD = [10, 20, 30, 40, 50, 60, 70, 80]


def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Flight"
    ws["A1"], ws["B1"], ws["C1"] = "Speed (m/s)", "Height (m)", "Time (s)"
    for i, (v, h) in enumerate(zip(SPEEDS, HEIGHTS), start=2):
        ws.cell(i, 1, v)
        ws.cell(i, 2, h)
        ws.cell(i, 3, (i - 2) * DT)
    last = N + 1
    V, H, T = f"A2:A{last}", f"B2:B{last}", f"C2:C{last}"
    for i, (k, p) in enumerate(zip(SORTED, PAYLOAD), start=2):
        ws.cell(i, 5, k)
        ws.cell(i, 6, p)
    cells = {
        "H1": f"=LOOKUP(2,1/({V}>=0),{H})",            # the last height before V < 0
        "H2": f"=LOOKUP(2,1/({V}>=0),{T})",            # its time
        "H3": f"=LOOKUP(2,1/(({V}>=0)*({H}<20)),{H})",  # a product of conditions
        "H4": f"=LOOKUP(2,1/({V}<-100),{H})",          # no key matches
        "H5": "=LOOKUP(3,E2:E9,F2:F9)",                # the last of three equal keys
        "H6": "=LOOKUP(6,E2:E9,F2:F9)",                # between two keys: the lower
        "H7": "=LOOKUP(4,E2:E9)",                      # no result vector: the key itself
        "H8": f"=LOOKUP(2,1/({V}>=0))",                # the array's own key
    }
    for ref, formula in cells.items():
        ws[ref] = formula
    wb.save(path)
    return path


def _expected():
    up = [i for i, v in enumerate(SPEEDS) if v >= 0]
    low = [i for i, (v, h) in enumerate(zip(SPEEDS, HEIGHTS)) if v >= 0 and h < 20]
    return {
        "H1": HEIGHTS[up[-1]], "H2": up[-1] * DT, "H3": HEIGHTS[low[-1]], "H4": "#N/A",
        "H5": PAYLOAD[4],                   # the third 3
        "H6": PAYLOAD[5],                   # the key 5
        "H7": 3,
        "H8": 1,
    }


def test_expected_values_are_what_the_idiom_means():
    # the idiom's answer is the last height whose speed is not negative; not the last row
    e = _expected()
    assert SPEEDS[int(e["H2"] / DT)] >= 0 > SPEEDS[int(e["H2"] / DT) + 1]
    assert e["H1"] == max(HEIGHTS[: int(e["H2"] / DT) + 1]) != HEIGHTS[-1]


def test_lookup_takes_arrays_in_a_plain_cell(tmp_path):
    path = _book(tmp_path / "lookup.xlsx")
    r = run_cli("calc", str(path), "--json", "--engine", "fast")
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    for ref, want in _expected().items():
        mine = got[f"Flight!{ref}"]
        if isinstance(want, str):
            assert mine == want, ref
        else:
            assert mine == pytest.approx(want, rel=1e-12), ref


recalculate_file("lookup_array_form", _book, "lookup.xlsx")


@reads_the_run
def test_lookup_agrees_with_libreoffice(recalculated):
    from openpyxl import load_workbook
    path, theirs = only(recalculated, "lookup_array_form")
    lo = load_workbook(theirs, data_only=True)["Flight"]
    got = json.loads(run_cli("calc", str(path), "--json", "--engine", "fast").stdout)
    for ref, want in _expected().items():
        assert lo[ref].value == pytest.approx(want, rel=1e-12) if not isinstance(want, str) \
            else lo[ref].value == want, (ref, lo[ref].value)
        assert got[f"Flight!{ref}"] == (pytest.approx(lo[ref].value, rel=1e-12)
                                        if not isinstance(want, str) else lo[ref].value), ref
