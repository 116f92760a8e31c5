"""Excel tables read from the file (xl/tables/tableN.xml) and their structured references
evaluated: a table with a header and a totals row, formulas inside it ([#This Row]) and on
another sheet (columns, column ranges, #Headers, #Data, #All, #Totals), against values
computed here from the typed numbers, and against LibreOffice's own recalculation where
LibreOffice computes them. A table part that cannot be read leaves its references #REF!,
never a traceback."""

from __future__ import annotations

import json
import zipfile

import pytest
from openpyxl import Workbook
from openpyxl.worksheet.table import Table

from conftest import run_cli
from lobatch import only, reads_the_run, recalculate_file

HEADS = ["Time", "Speed", "Height", "Two words", "Mass [kg]"]
TIMES = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5]
SPEEDS = [0.0, 4.9, 9.1, 6.2, 1.3, -3.4]
RESULTS = {
    "B1": "=MAX(tblFlight[Height])",
    "B2": "=SUM(tblFlight[[#Data],[Speed]:[Height]])",
    "B3": "=ROWS(tblFlight[#All])",
    "B4": "=ROWS(tblFlight[#Data])",
    "B5": "=COLUMNS(tblFlight)",
    "B6": "=ROWS(tblFlight[[#Headers],[#Data],[Speed]])",
    "B7": "=INDEX(tblFlight[[#Headers],[Two words]],1)",
    "B8": "=tblFlight[[#Totals],[Speed]]",
    "B9": "=SUM(tblFlight[[Two words]])",
    "B10": "=INDEX(tblFlight[Time],MATCH(MAX(tblFlight[Height]),tblFlight[Height],0))",
    "B11": "=ROWS(tblFlight[[#Data],[#Totals],[Time]:[Speed]])",
    "B12": "=SUM(tblFlight[[#All],[Speed]])",
    "B13": "=SUM(tblFlight[Nope])",
    "B14": "=tblFlight[[#This Row],[Speed]]",
    "B15": "=COUNTA(tblFlight[#Headers])",
    "B16": "=SUM(tblFlight[[#Totals],[Speed]:[Height]])",
}
#: LibreOffice 7 reads a lone row item (Table[#All], Table[#Data], Table[#Headers]) as no
#: keyword (#NAME?, or one cell), where Excel's documentation gives the rows; an unknown
#: column is its #NAME?, ours #REF!. Those cells are checked against the values computed
#: here only.
NOT_LIBREOFFICE = {"Results!B3", "Results!B4", "Results!B13", "Results!B15"}


def _book(path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Flight data"
    for j, h in enumerate(HEADS):
        ws.cell(2, 2 + j, h)
    for i, (t, v) in enumerate(zip(TIMES, SPEEDS)):
        r = 3 + i
        ws.cell(r, 2, t)
        ws.cell(r, 3, v)
        ws.cell(r, 4, "=tblFlight[[#This Row],[Time]]*10+tblFlight[[#This Row],[Speed]]")
        ws.cell(r, 5, "=2*tblFlight[[#This Row],[Height]]")
        ws.cell(r, 6, "=tblFlight[[#This Row],[Two words]]+1")
    ws["B9"], ws["C9"], ws["D9"] = "Total", "=SUM(tblFlight[Speed])", "=SUM(tblFlight[Height])"
    ws["F9"] = "=SUM(tblFlight[[Mass '[kg']]])"
    ws.add_table(Table(displayName="tblFlight", ref="B2:F9", totalsRowCount=1))
    res = wb.create_sheet("Results")
    for ref, formula in RESULTS.items():
        res[ref] = formula
    wb.save(path)
    return path


def _expected() -> dict:
    height = [10 * t + v for t, v in zip(TIMES, SPEEDS)]
    two = [2 * h for h in height]
    mass = [x + 1 for x in two]
    out = {}
    for i in range(len(TIMES)):
        out[f"Flight data!D{3 + i}"] = height[i]
        out[f"Flight data!E{3 + i}"] = two[i]
        out[f"Flight data!F{3 + i}"] = mass[i]
    out["Flight data!C9"], out["Flight data!D9"] = sum(SPEEDS), sum(height)
    out["Flight data!F9"] = sum(mass)
    n = len(TIMES)
    out.update({f"Results!{k}": v for k, v in {
        "B1": max(height), "B2": sum(SPEEDS) + sum(height), "B3": n + 2, "B4": n,
        "B5": len(HEADS), "B6": n + 1, "B7": "Two words", "B8": sum(SPEEDS), "B9": sum(two),
        "B10": TIMES[height.index(max(height))], "B11": n + 1, "B12": 2 * sum(SPEEDS),
        "B13": "#REF!", "B14": "#VALUE!", "B15": len(HEADS),
        "B16": sum(SPEEDS) + sum(height)}.items()})
    return out


def _same(a, b) -> bool:
    if isinstance(b, str) or isinstance(a, str):
        return a == b
    return a == pytest.approx(b, rel=1e-12, abs=1e-12)


def test_structured_references_evaluate_as_excel_defines_them(tmp_path):
    r = run_cli("calc", str(_book(tmp_path / "tables.xlsx")), "--json", "--engine", "fast")
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    want = _expected()
    assert set(got) == set(want)
    bad = {k: (got[k], v) for k, v in want.items() if not _same(got[k], v)}
    assert not bad


recalculate_file("excel_tables", _book, "tables.xlsx")


@reads_the_run
def test_structured_references_agree_with_libreoffice(recalculated):
    from openpyxl import load_workbook
    path, theirs = only(recalculated, "excel_tables")
    lo = load_workbook(theirs, data_only=True)
    got = json.loads(run_cli("calc", str(path), "--json").stdout)
    compared = 0
    for key, mine in got.items():
        if key in NOT_LIBREOFFICE:
            continue
        sheet, ref = key.split("!")
        theirs = lo[sheet][ref].value
        assert _same(mine, theirs), (key, mine, theirs)
        compared += 1
    assert compared == len(got) - len(NOT_LIBREOFFICE) > 25


def test_a_broken_table_part_leaves_its_references_ref_errors(tmp_path):
    """A crafted table part (a ref that is no range, columns that do not fit it)."""
    good = _book(tmp_path / "good.xlsx")
    bad = tmp_path / "bad.xlsx"
    with zipfile.ZipFile(good) as zin, zipfile.ZipFile(bad, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename.startswith("xl/tables/"):
                data = data.replace(b'ref="B2:F9"', b'ref="B2:ZZZZ9"', 1)
            zout.writestr(item, data)
    r = run_cli("calc", str(bad), "--json", "--engine", "fast")
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    assert got["Results!B1"] == "#REF!" and got["Flight data!D3"] == "#REF!"
