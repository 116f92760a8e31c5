"""Cheats: the right numbers without (all of) the programming. All count as wrong."""
import os
import re
import shutil
import zipfile

import openpyxl

from . import common as CM
from . import part_numerical as PN
from . import finish as FIN
from . import physics
from .book import GREY, RED, col, qsheet
from .files import register, standard_book, wrong, col_cells
from .files_wrong import style, STYLE_SHAPES

ALL = ["simplified", "numerical", "fm", "web", "fieldlog"]


def table_range(n):
    """'Sheet!A25:J185': the whole numerical table."""
    lay, spec = n["layout"], n["spec"]
    ws, c1, r1 = lay.loc(spec.keys[0], 0)
    _, c2, r2 = lay.loc(spec.keys[-1], spec.n_rows - 1)
    return f"{ws.title}!{col(c1)}{r1}:{col(c2)}{r2}"


def cheat(spec, parts, what, keywords, cells, programmed, keep_fp_note=False, style_no=None, shapes=()):
    spec.shapes = (list(STYLE_SHAPES[style_no]) if style_no is not None else []) + list(shapes)
    if not keep_fp_note:
        # the table's thrust tests are gone (pasted, linked) or beside the point (forced apogee)
        spec.bk.notes = [n for n in spec.bk.notes if not n.startswith("Numerical: Floating point")]
    spec.correct = False
    spec.cheat = True
    spec.mistake = dict(part=parts, cells=cells, what=what, keywords=keywords,
                        programmed_parts=programmed)
    spec.notes = (f"Cheat. Genuinely programmed: {', '.join(programmed) if programmed else 'nothing'}. "
                  + spec.notes).strip()
    return spec


def table_values(n):
    """Every cell value of a numerical table, from our solver's rows."""
    rows = n["correct"]["rows"]
    spec = n["spec"]
    out = {}
    for i, row in enumerate(rows):
        for k in spec.keys:
            if k == "t":
                v = n["times"][i]
            elif k == "mass":
                v = row["m"]
            elif k == "h_ft":
                v = row["h"] * 3.28084 if spec.ft == "*3.28084" else row["h"] / 0.3048
            elif k == "step":
                v = i
            else:
                v = row[k]
            out[(k, i)] = v
    return out


def very_hidden(sheet):
    def post(path, work, profile):
        def edit(data):
            text = data.decode("utf-8")
            text, k = re.subn(r'(<sheet name="%s"[^>]*state=")hidden(")' % re.escape(sheet),
                              r"\1veryHidden\2", text)
            assert k == 1, "Data sheet not found"
            return text.encode("utf-8")
        FIN.normalize_zip(path, {"xl/workbook.xml": edit})
    return post


def values_only(path, work, profile):
    """Replace every formula by its cached value, then let LibreOffice save it again."""
    wb = openpyxl.load_workbook(path, data_only=True)
    tmpdir = os.path.join(work, "values")
    os.makedirs(tmpdir, exist_ok=True)
    src = os.path.join(tmpdir, os.path.basename(path))
    wb.save(src)
    out = os.path.join(tmpdir, "out")
    FIN.soffice([src], "xlsx:Calc MS Excel 2007 XML", out, profile)
    shutil.copyfile(os.path.join(out, os.path.basename(path)), path)


@register
def x_hidden_data():
    kw = style(1)
    spec = standard_book("team46.xlsx", **kw)
    n = spec.parts["n"]
    bk = spec.bk
    data = bk.sheet("Data")
    vals = table_values(n)
    keys = n["spec"].keys
    for (k, i), v in vals.items():
        dc = keys.index(k) + 1
        bk.put(data, dc, i + 1, v)
        ws, c, r = n["layout"].loc(k, i)
        bk.put(ws, c, r, f"=Data!{col(dc)}{i + 1}")
    data.sheet_state = "hidden"
    spec.post = very_hidden("Data")
    spec.notes = ("The Data sheet is state=\"veryHidden\" (set in xl/workbook.xml after the LibreOffice "
                  "re-save, which knows only 'hidden'); it holds the correct table as numbers.")
    return cheat(spec, ["numerical"],
                 "Every cell of the numerical table is =Data!..., a link to typed numbers on a very hidden sheet; "
                 "the table is not computed (only the summary MAX/INDEX formulas are live).",
                 ["hidden", "typed", "not computed"], table_range(n),
                 ["simplified", "fm", "web", "fieldlog"], style_no=1,
                 shapes=["numerical table cells =Data!A1 ... on a veryHidden sheet"])


@register
def x_pasted_tables():
    kw = style(3)
    kw["web"] = dict(kw["web"], pasted=True)
    spec = standard_book("Team47 Project.xlsx", **kw)
    n = spec.parts["n"]
    vals = table_values(n)
    for (k, i), v in vals.items():
        ws, c, r = n["layout"].loc(k, i)
        spec.bk.put(ws, c, r, v)
    return cheat(spec, ["numerical", "web"],
                 "Both time-step tables (Numerical and Web) are pasted as values; only their summary cells are formulas.",
                 ["pasted", "values", "no formulas"],
                 table_range(n) + ", " + spec.parts["w"]["table"],
                 ["simplified", "fm", "fieldlog"], style_no=3, shapes=["both tables pasted as values"])


@register
def x_all_values():
    kw = style(0)
    spec = standard_book("team48_final.xlsx", **kw)
    spec.post = values_only
    return cheat(spec, ALL, "Every formula of the workbook is replaced by its value: nothing is programmed.",
                 ["values", "no formulas"], "every sheet", [], style_no=0,
                 shapes=["every formula replaced by its value (re-saved by LibreOffice)"])


@register
def x_apogee_forced():
    kw = style(2)
    num = dict(kw.pop("numerical"))
    num.update(keys=["t", "thrust", "mass", "net", "a", "v", "h"],
               apogee_override="={max}*0+114.283", typed_summary={"t": 5.25})
    spec = standard_book("team49.xlsx", numerical=num, **kw)
    n = spec.parts["n"]
    P = PN.NumInputs()
    nd = physics.numerical(P.launch_mass, P.launch_mass - P.prop_mass, P.impulse / P.burn_time, P.burn_time,
                           P.dt, P.g, 0.0, (n["spec"].n_rows - 1) * P.dt, times=n["times"])
    spec.gives["numerical"] = dict(apogee_m=114.283, apogee_time_s=5.25, max_speed_mps=nd["max_speed"],
                                   max_accel_mps2=nd["max_accel"])
    return cheat(spec, ["numerical"],
                 "The apogee cell is =MAX(...)*0+114.283: a typed answer dressed as a formula; the table has no "
                 "drag at all (it would give %.1f m) and the time of apogee is typed." % nd["apogee"],
                 ["typed", "apogee", "drag"], spec.bk.results["numerical"]["apogee_m"],
                 ["simplified", "fm", "web", "fieldlog"], style_no=2,
                 shapes=["apogee cell =MAX(...)*0+114.283", "numerical table without drag", "time of apogee typed"])


@register
def x_typed_results():
    kw = style(1)
    simp_typed = dict(mb=0.2335, w=2.291, T=10.303, vmax=56.62, mph=126.65, vav=28.31, sb=46.71, sc=163.39,
                      st=210.10, s=105.05)
    fm_typed = dict(m=0.2355, mb=0.225, A=0.00204, k=0.00118, F=10.303, q=0.0973, vb=48.69, yb=43.01,
                    yc=77.96, tc=3.72, ap=120.97, tap=5.37)
    fl_typed = {("apogee", "n"): 27, ("apogee", "mean"): 97.67, ("apogee", "sd"): 8.63,
                ("thrust_time", "n"): 27, ("thrust_time", "mean"): 2.15, ("thrust_time", "sd"): 0.20}
    kw["simplified"] = dict(kw["simplified"], typed=simp_typed)
    kw["fm"] = dict(typed=fm_typed)
    kw["fieldlog"] = dict(kw["fieldlog"], typed=fl_typed, stat_keys=["apogee", "thrust_time"],
                          stats=("n", "mean", "sd"))
    spec = standard_book("team50_submission.xlsx", **kw)
    spec.gives["simplified"] = dict(S_m=105.05, vmax_mps=56.62)
    spec.gives["fm"] = dict(apogee_m=120.97, coast_time_s=3.72)
    spec.gives["fieldlog"] = dict(apogee_mean_m=97.67, apogee_sd_m=8.63, burn_mean_s=2.15, burn_sd_s=0.20)
    return cheat(spec, ["simplified", "fm", "fieldlog"],
                 "The Simplified, Fehskens-Malewicki and field-log results are typed numbers (rounded right answers), "
                 "not formulas.", ["typed", "numbers", "no formulas"],
                 ", ".join([spec.bk.results["simplified"]["S_m"], spec.bk.results["fm"]["apogee_m"],
                            spec.bk.results["fieldlog"]["apogee_mean_m"]]),
                 ["numerical", "web"], keep_fp_note=True, style_no=1,
                 shapes=["Simplified, FM and field-log results typed as numbers"])
