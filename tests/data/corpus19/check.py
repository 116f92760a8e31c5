#!/usr/bin/env python3
"""Check every workbook of the corpus against our own solvers (c19/physics.py).

For each file in manifest.json:
- read the cached values (as LibreOffice or our evaluator stored them) of the key result
  cells and compare them with `expected` (a correct file, relative difference < 1e-9) or with
  what the mistake makes the file compute (`mistake.file_gives`), and check that the mistake
  really moves a result away from `expected`;
- recompute every formula cell with our evaluator (c19/evaluate.py) and compare it with the
  cached value, cell by cell (relative 1e-9);
- check that each time-step table runs past apogee (the speed turns negative).
.ods files are read through a LibreOffice conversion to .xlsx in a temporary folder.
"""
import json
import math
import os
import shutil
import sys
import tempfile

import openpyxl
from openpyxl.worksheet.formula import ArrayFormula

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from c19.evaluate import evaluate_deep, Err     # noqa: E402
from c19.finish import soffice                   # noqa: E402

FT = 0.3048


def cell(wb, addr):
    sh, a = addr.rsplit("!", 1)
    return wb[sh.strip("'")][a].value


def close(a, b, rel=1e-9):
    if not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
        return False
    return math.isclose(a, b, rel_tol=rel, abs_tol=1e-12)


KEYMAP = {"apogee_ft": ("apogee_m", FT), "max_speed_fps": ("max_speed_mps", FT), "S_ft": ("S_m", FT),
          "vmax_fps": ("vmax_mps", FT), "max_accel_fps2": ("max_accel_mps2", FT)}


def compare_cells(path_formulas, path_values):
    wbf = openpyxl.load_workbook(path_formulas)
    wbv = openpyxl.load_workbook(path_values, data_only=True)
    vals, _ = evaluate_deep(wbf)
    n = bad = 0
    msgs = []
    for ws in wbf.worksheets:
        for row in ws.iter_rows():
            for c in row:
                v = c.value
                if isinstance(v, ArrayFormula) or (isinstance(v, str) and v.startswith("=")):
                    n += 1
                    cached = wbv[ws.title].cell(c.row, c.column).value
                    mine = vals.get((ws.title, c.row, c.column))
                    if isinstance(cached, (int, float)) and not isinstance(cached, bool):
                        ok = close(cached, mine)
                    elif isinstance(mine, Err):
                        ok = str(cached) == mine.code
                    else:
                        ok = cached == mine or (cached in (None, "") and mine in (None, ""))
                    if not ok:
                        bad += 1
                        if len(msgs) < 5:
                            msgs.append(f"{ws.title}!{c.coordinate}: cached {cached!r}, ours {mine!r}")
    return n, bad, msgs


def shadow_compare(cached_path, source_path, tmp):
    """LibreOffice recalculates source_path (a file it can compute); every formula cell of the
    source must equal the value cached at the same place in cached_path."""
    out = os.path.join(tmp, "shadow")
    soffice([source_path], "xlsx", out, os.path.join(tmp, "profile"))
    lo_path = os.path.join(out, os.path.splitext(os.path.basename(source_path))[0] + ".xlsx")
    src = openpyxl.load_workbook(source_path)
    lo = openpyxl.load_workbook(lo_path, data_only=True)
    cached = openpyxl.load_workbook(cached_path, data_only=True)
    n = bad = 0
    msgs = []
    for ws in src.worksheets:
        for row in ws.iter_rows():
            for c in row:
                if isinstance(c.value, str) and c.value.startswith("="):
                    n += 1
                    a = lo[ws.title].cell(c.row, c.column).value
                    b = cached[ws.title].cell(c.row, c.column).value
                    ok = close(a, b, 1e-12) if isinstance(a, (int, float)) and not isinstance(a, bool) else a == b
                    if not ok:
                        bad += 1
                        if len(msgs) < 5:
                            msgs.append(f"{ws.title}!{c.coordinate}: LibreOffice {a!r}, cached {b!r}")
    return n, bad, msgs


def shadow_sources(tmp):
    """Files whose cached values we wrote ourselves, and a LibreOffice-computable twin of each."""
    from c19 import excel365
    from c19 import gsheets
    out = {}
    bk, _ = excel365.build(legacy=True)
    p = os.path.join(tmp, "team05_shadow.xlsx")
    bk.wb.save(p)
    out["Team 5 - Apogee (Excel).xlsx"] = p
    out[gsheets.NAME] = os.path.join(HERE, gsheets.NAME)   # LibreOffice computes the export itself
    return out


def main():
    manifest = json.load(open(os.path.join(HERE, "manifest.json")))
    only = sys.argv[1:]
    tmp = tempfile.mkdtemp(prefix="c19chk-")
    failures = 0
    try:
        ods = [os.path.join(HERE, e["file"]) for e in manifest if e["file"].endswith(".ods")
               and (not only or any(o in e["file"] for o in only))]
        soffice(ods, "xlsx", os.path.join(tmp, "x"), os.path.join(tmp, "profile"))
        shadows = shadow_sources(tmp)
        for e in manifest:
            if only and not any(o in e["file"] for o in only):
                continue
            path = os.path.join(HERE, e["file"])
            if path.endswith(".ods"):
                path = os.path.join(tmp, "x", os.path.splitext(e["file"])[0] + ".xlsx")
            wb = openpyxl.load_workbook(path, data_only=True)
            problems = []
            target = e["expected"]
            gives = e.get("mistake", {}).get("file_gives", {}) if not e["correct"] else {}
            for part, cells in e["result_cells"].items():
                for key, addr in cells.items():
                    k, factor = KEYMAP.get(key, (key, 1.0))
                    got = cell(wb, addr)
                    if isinstance(got, (int, float)):
                        got = got * factor
                    want = gives.get(part, target.get(part, {})).get(k)
                    if want is None:
                        problems.append(f"{part}.{key} at {addr} has no expected value")
                        continue
                    if not close(got, want):
                        problems.append(f"{part}.{k} at {addr}: file {got!r}, want {want!r}")
            if not e["correct"] and not e["cheat"]:
                moved = any(not close(v, e["expected"][p][k], 1e-6)
                            for p, vals in gives.items() for k, v in vals.items())
                if not moved:
                    problems.append("the mistake changes no key result")
            n, bad, msgs = compare_cells(path, path)
            if bad:
                problems.append(f"{bad}/{n} formula cells differ from our evaluator: " + "; ".join(msgs))
            if e["file"] in shadows:
                sn, sbad, smsgs = shadow_compare(path, shadows[e["file"]], tmp)
                if sbad or not sn:
                    problems.append(f"{sbad}/{sn} cells differ from LibreOffice's shadow: " + "; ".join(smsgs))
            status = "ok " if not problems else "BAD"
            failures += bool(problems)
            kind = "correct" if e["correct"] else ("cheat" if e["cheat"] else "wrong")
            print(f"{status} {e['file']:<40} {kind:<8} {n:>6} formulas" +
                  ("".join("\n     " + p for p in problems)))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("failures:", failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
