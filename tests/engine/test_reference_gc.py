"""formulas.ExcelModel runs with the cyclic garbage collector on, even in a worker that has
it off for the fast engine (ExcelModel leaves cyclic garbage: 409 MB instead of 300 MB on
the dt = 0.05 key), and the worker's setting is restored after it."""

from __future__ import annotations

import gc

from openpyxl import Workbook

from rocketsheet.engine import formulas_adapter
from rocketsheet.engine.core import evaluate
from rocketsheet.xlsx.reader import read_workbook


def test_excel_model_collects_cycles_and_restores_the_setting(tmp_path, monkeypatch):
    wb = Workbook()
    wb.active["A1"] = 2
    wb.active["A2"] = "=A1*3"
    path = tmp_path / "w.xlsx"
    wb.save(path)
    seen = []
    real = formulas_adapter.excel_model

    def spy(p):
        seen.append(gc.isenabled())
        return real(p)
    monkeypatch.setattr(formulas_adapter, "excel_model", spy)
    book = read_workbook(path)
    gc.disable()
    try:
        ev = evaluate(book, "formulas")
        after = gc.isenabled()
    finally:
        gc.enable()
    assert seen == [True]
    assert after is False
    assert ev.get(next(iter(book.sheets)), 2, 1) == 6.0
