"""LibreOffice, the real spreadsheet engine, recalculates our files: every formula cell must
equal the NumPy reference and our evaluation (fast engine; formulas.ExcelModel at dt = 0.05)."""

from __future__ import annotations

import math

import pytest

from rocketsheet import layout, solver
from rocketsheet.builder import build_workbook, write_workbook
from rocketsheet.evaluate import evaluate
from rocketsheet.fastcalc import XlErr
from rocketsheet.libreoffice import recalculated_values
from rocketsheet.presets import paper_scenario
from rocketsheet.workbook import read_workbook

pytestmark = pytest.mark.libreoffice


def _close(a, b, rel=1e-9):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) \
            and not isinstance(a, bool) and not isinstance(b, bool):
        return a == b or abs(a - b) <= rel * max(abs(a), abs(b), 1e-300) or abs(a - b) < 1e-12
    return a == b


def _coord(ref):
    from openpyxl.utils.cell import coordinate_from_string, column_index_from_string
    c, r = coordinate_from_string(ref)
    return r, column_index_from_string(c)


@pytest.mark.parametrize("dt, bt", [(0.05, 1.65), (0.05, 2.16), (0.01, 1.65), (0.01, 2.16)])
def test_libreoffice_agrees_with_reference_and_evaluator(soffice, tmp_path, dt, bt):
    scenario = paper_scenario().map(lambda p: p.replace(dt_s=dt, burn_time_s=bt))
    path = write_workbook(build_workbook(scenario), tmp_path / f"key_{dt}_{bt}.xlsx")
    lo = recalculated_values(path, tmp_path / "lo")
    wb = read_workbook(path)
    engines = [evaluate(wb, "fast")]
    if (dt, bt) == (0.05, 1.65):          # the one whole-key formulas.ExcelModel cross-check
        engines.append(evaluate(wb, "formulas"))
    checked = 0
    for title, sheet in wb.sheets.items():
        for (r, c) in sheet.formulas:
            from openpyxl.utils import get_column_letter
            ref = f"{get_column_letter(c)}{r}"
            lov = lo[title].get(ref)
            assert not (isinstance(lov, str) and lov.startswith("#")), (title, ref, lov)
            for ev in engines:
                ours = ev.get(title, r, c)
                assert not isinstance(ours, XlErr), (title, ref, ours)
                assert _close(lov, ours), (ev.engine, title, ref, lov, ours)
            checked += 1
    assert checked == wb.formula_count > 500
    # and the NumPy reference, column by column and result by result
    p = scenario.numerical
    ref = solver.numerical(p, None)
    t = layout.NUMERICAL_TABLE
    for col in t.columns:
        if not col.result:
            continue
        arr = getattr(ref, col.result)
        for n in range(len(arr)):
            got = lo["Numerical"][f"{t.col_letter(col.key)}{t.first_row + n}"]
            assert _close(got, float(arr[n])), (col.key, n, got, arr[n])
    derived = {"launch_mass_kg": p.launch_mass_kg, "burnout_mass_kg": p.burnout_mass_kg,
               "area_m2": math.pi * (p.diameter_m / 2) ** 2, "thrust_n": p.thrust_n,
               "launch_weight_n": -p.launch_mass_kg * p.g_mps2,
               "weight_after_burnout_n": -p.burnout_mass_kg * p.g_mps2}
    for c in layout.NUMERICAL.results():
        if c.result in derived:
            want = derived[c.result]
        elif c.result and hasattr(ref, c.result):
            want = getattr(ref, c.result)
        else:
            continue
        assert _close(lo["Numerical"][c.ref], want), c.key
    simple = solver.simplified(scenario.simplified)
    for c in layout.SIMPLIFIED.results():
        if c.result and hasattr(simple, c.result):
            assert _close(lo["Simplified"][c.ref], getattr(simple, c.result)), c.key
    fm = solver.fehskens_malewicki(p)
    for c in layout.FEHSKENS_MALEWICKI.results():
        if c.result and hasattr(fm, c.result):
            assert _close(lo["Fehskens-Malewicki"][c.ref], getattr(fm, c.result)), c.key
    web = solver.web_numerical(scenario.web_numerical, None)
    tw = layout.WEB_TABLE
    for col in tw.columns:
        if col.result:
            arr = getattr(web, col.result)
            for n in range(len(arr)):
                got = lo["Web Numerical"][f"{tw.col_letter(col.key)}{tw.first_row + n}"]
                assert _close(got, float(arr[n])), (col.key, n, got, arr[n])
    if bt == 1.65:
        expected = {0.05: 114.283, 0.01: 114.244}[dt]
        assert round(lo["Numerical"]["I9"], 3) == expected


def test_accumulated_time_trap_in_libreoffice(soffice, tmp_path):
    """REFERENCE.md, the floating-point trap: a time column of 'previous + dt' with IF(t<=Bt)
    gives 114.283 m in LibreOffice (15-digit equality); strict IEEE would give 109.582 m.
    Our evaluator must take LibreOffice's branch."""
    from handmade import team_workbook
    path = team_workbook(tmp_path / "acc.xlsx", time_style="accumulate")
    lo = recalculated_values(path, tmp_path / "lo")
    assert round(lo["Numerical"]["E3"], 3) == 114.283
    ev = evaluate(read_workbook(path), "fast")
    assert round(ev.get("Numerical", 3, 5), 3) == 114.283
    t33 = ev.get("Numerical", 21 + 33, 1)
    assert t33 != 1.65 and math.isclose(t33, 1.65)     # the trap really is there


def test_recalculation_is_forced(soffice, tmp_path):
    """A stale cached value in the file is not what LibreOffice reports: it recalculates."""
    from openpyxl import Workbook
    wb = Workbook()
    wb.active["A1"] = 2
    wb.active["A2"] = "=A1*21"
    path = tmp_path / "s.xlsx"
    wb.save(path)
    _tamper_cached(path, "A2", 5)
    assert recalculated_values(path, tmp_path / "lo")["Sheet"]["A2"] == 42


def _tamper_cached(path, ref, value):
    """Write a cached value <v> into a formula cell of the first sheet (by editing the XML)."""
    import re
    import shutil
    import zipfile
    tmp = path.with_suffix(".tmp")
    with zipfile.ZipFile(path) as zin, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "xl/worksheets/sheet1.xml":
                text = data.decode()
                text = re.sub(rf'(<c r="{ref}"[^>]*>\s*<f>[^<]*</f>)(\s*<v>[^<]*</v>|\s*<v\s*/>)?',
                              rf"\1<v>{value}</v>", text)
                data = text.encode()
            zout.writestr(item, data)
    shutil.move(tmp, path)


def test_whole_sheet_range_in_libreoffice(soffice, tmp_path):
    """=SUM(Data!A1:XFD1048576) over 1..10: LibreOffice and the fast engine give 55."""
    import hostile
    path = hostile.whole_sheet_range(tmp_path)
    assert recalculated_values(path, tmp_path / "lo")["Sum"]["A1"] == 55
    assert evaluate(read_workbook(path), "fast").get("Sum", 1, 1) == 55.0
