"""The workbooks of the corpus, one function each.

Each function returns a FileSpec: the openpyxl Book, how the file is finished (re-saved by
LibreOffice as .xlsx or .ods, or cached by our own evaluator for Excel 365 / Google Sheets
shapes), and its manifest entry (expected results on the file's own inputs; for a wrong
file, the mistake and what the file computes instead).
"""
import math

from . import common as CM
from . import part_fieldlog as FL
from . import part_fm as FM
from . import part_numerical as PN
from . import part_simplified as SP
from . import part_web as WB
from . import physics
from .book import Book, BOLD, GREY, RED, TITLE, BLUE, YELLOW, ref, cidx

FILES = []


def register(fn):
    FILES.append(fn)
    return fn


class FileSpec:
    def __init__(self, name, bk, finish="lo", correct=True, cheat=False, shapes=(), variant=None,
                 expected=None, gives=None, mistake=None, options=(), notes="", post=None,
                 units="SI"):
        self.name, self.bk, self.finish = name, bk, finish
        self.correct, self.cheat, self.shapes, self.variant = correct, cheat, list(shapes), variant
        self.expected, self.gives, self.mistake = expected, gives, mistake
        self.options, self.notes, self.post, self.units = list(options), notes, post, units

    @property
    def gives_view(self):
        """The parts whose results the mistake changes, as the file computes them."""
        out = {}
        for part, vals in (self.gives or {}).items():
            exp = self.expected.get(part, {})
            if any(not math.isclose(v, exp.get(k, v), rel_tol=1e-9, abs_tol=1e-12)
                   for k, v in vals.items()):
                out[part] = vals
        return out


def fig22(**kw):
    base = dict(impulse=17.0, burn_time=1.65, delay=5.0, engine_mass=0.0471, prop_mass=0.025,
                g=9.81, d=0.5, model_mass=0.235, payload=0.011)
    base.update(kw)
    return base


def expected_all(simp=None, num=None, fm=None, web=None, fl=None, units="SI"):
    out = {}
    if simp is not None:
        out["simplified"] = CM.simp_expected(simp, units)
    if num is not None:
        out["numerical"] = CM.num_expected(num, units)
    if fm is not None:
        out["fm"] = CM.fm_expected(fm, units)
    if web is not None:
        out["web"] = CM.web_expected(web, units)
    if fl is not None:
        out["fieldlog"] = CM.fl_expected(fl)
    return out


def parts(s, n, f, w, l, units="SI"):
    """expected and gives from the five builders' outputs."""
    exp = expected_all(s["expected"], n["correct"], f["expected"], w["expected"], l["expected"], units)
    giv = expected_all(s["gives"], n["gives"], f["gives"], w["gives"], l["gives"], units)
    return exp, giv


def fm_from(P, **kw):
    d = dict(launch_mass=P.launch_mass, prop_mass=P.prop_mass, impulse=P.impulse,
             burn_time=P.burn_time, diameter=P.diameter, rho=P.rho, cd=P.cd, g=P.g)
    d.update(kw)
    return d


# =========================================================================== correct files
@register
def team01():
    """The classic: one sheet per part, the paper's inputs, a single table."""
    bk = Book("Simplified")
    s = SP.build(bk, bk.wb["Simplified"], programmer="PROGRAMMER NAME: J. Alvarez, K. Osei, M. Brandt")
    ws = bk.sheet("Numerical")
    P = PN.NumInputs()
    n = CM.numerical_sheet(bk, ws, P, title="B&D w/ D12-5 Engine   5.1 cm DIA")
    f = FM.build(bk, bk.sheet("FM"), **fm_from(P))
    w = WB.build(bk, bk.sheet("Web"), table_left="A")
    l = FL.build(bk, bk.sheet("Flight Data"), flags="note")
    from .files_correct import height_chart
    height_chart(ws, n, "O4")
    comparison_sheet(bk)
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("team01_apogee.xlsx", bk, expected=exp, gives=giv,
                    shapes=["one sheet per part", "single numerical table", "time = previous + dt",
                            "thrust IF(t<=Bt)", "mph x2.23694", "field log flags in a note column",
                            "a scatter chart of height vs time"],
                    notes="Time column is previous row + dt, so t at row 33 is 1.6500000000000008; "
                          "the thrust test t<=Bt is TRUE in Excel/LibreOffice (15-digit compare).")


# =========================================================================== helpers
def col_cells(n, key, skip_first=True):
    """'Sheet!E28:E187' for a numerical column (the first row is the typed initial row)."""
    lay, spec = n["layout"], n["spec"]
    out = []
    for ws, c1, r1, c2, r2 in lay.ranges(key, spec.n_rows):
        from .book import col as L
        if skip_first and not out:
            if r1 == r2:
                c1 += 1
            else:
                r1 += 1
        out.append(f"{ws.title}!{L(c1)}{r1}:{L(c2)}{r2}")
    return ", ".join(out)


def web_cells(bk, ws, key_col, first, last):
    return f"{ws.title}!{key_col}{first}:{key_col}{last}"


def standard_book(name, sheets=("Simplified", "Numerical", "FM", "Web", "Field Log"),
                  P=None, simplified=None, numerical=None, fm=None, web=None, fieldlog=None,
                  fm_link=False, finish="lo", **spec_kw):
    """A workbook of five sheets, one per part, each part built with its own options."""
    bk = Book(sheets[0])
    P = P or PN.NumInputs()
    s = SP.build(bk, bk.wb[sheets[0]], **(simplified or {}))
    ws = bk.sheet(sheets[1])
    n = CM.numerical_sheet(bk, ws, P, **(numerical or {}))
    fkw = fm_from(P)
    if fm_link:
        R = n["refs"]
        q = "'" + ws.title + "'" if " " in ws.title else ws.title
        fkw["links"] = {k: f"={q}!{R[v]}" for k, v in
                        dict(mo="launch", mp="prop", I="impulse", tb="burn", d="diam", rho="rho",
                             cd="cd", g="g").items() if v in R}
    fkw.update(fm or {})
    f = FM.build(bk, bk.sheet(sheets[2]), **fkw)
    w = WB.build(bk, bk.sheet(sheets[3]), **(web or {}))
    l = FL.build(bk, bk.sheet(sheets[4]), **(fieldlog or {}))
    exp, giv = parts(s, n, f, w, l)
    spec = FileSpec(name, bk, finish=finish, expected=exp, gives=giv, **spec_kw)
    spec.parts = dict(s=s, n=n, f=f, w=w, l=l)
    return spec


def wrong(spec, part, cells, what, keywords, notes=""):
    spec.correct = False
    spec.mistake = dict(part=part, cells=cells, what=what, keywords=keywords)
    if notes:
        spec.notes = (spec.notes + " " + notes).strip()
    return spec


def comparison_sheet(bk, title="Comparison"):
    """A Table 2 style summary linking each part's apogee, as many teams add at the end."""
    from .book import qsheet, BOLD, TITLE
    ws = bk.sheet(title)
    bk.put(ws, "A", 1, "Apogee comparison (Table 2 style)", font=TITLE)
    for i, h in enumerate(["Method", "Apogee (m)", "Paper, Table 2 (1.65 s)"]):
        bk.put(ws, 1 + i, 3, h, font=BOLD)
    rows = [("1 Simple analytical", "simplified", ("S_m", "S_ft"), 105),
            ("2 Numerical", "numerical", ("apogee_m", "apogee_ft"), 110),
            ("3 Fehskens-Malewicki", "fm", ("apogee_m", "apogee_ft"), 122),
            ("4 Web numerical", "web", ("apogee_m", "apogee_ft"), 100),
            ("Field data mean", "fieldlog", ("apogee_mean_m",), 98),
            ("Field data SD", "fieldlog", ("apogee_sd_m",), 9)]
    for j, (lab, part, keys, paper) in enumerate(rows):
        r = 4 + j
        bk.put(ws, "A", r, lab)
        addr = next((bk.results.get(part, {}).get(k) for k in keys if bk.results.get(part, {}).get(k)), None)
        if addr:
            sh, a = addr.rsplit("!", 1)
            bk.put(ws, "B", r, f"={qsheet(sh)}!{a}", fmt="0.0")
        bk.put(ws, "C", r, paper)
    return ws
