"""team17: a workbook built in Google Sheets and downloaded as .xlsx.

Google writes a formula Excel does not know (ARRAYFORMULA, REGEXEXTRACT, TO_TEXT) as
IFERROR(__xludf.DUMMYFUNCTION("<the Sheets formula>"),<last value>) in the cell that holds it,
and every other cell of an array result as IFERROR(__xludf.DUMMYFUNCTION(<three quotes>COMPUTED_VALUE<three quotes>),<value>).
"""
from . import common as CM
from . import part_fieldlog as FL
from . import part_fm as FM
from . import part_numerical as PN
from . import part_simplified as SP
from . import part_web as WB
from . import table1 as T1
from .book import Book, TITLE, GREY, ref, col, cidx
from .selfcache import java_number

NAME = "ENGN 110 Rocket Project - Team 17.xlsx"


def dummy(sheets_formula, value):
    lit = java_number(value) if isinstance(value, (int, float)) else '"' + str(value).replace('"', '""') + '"'
    inner = sheets_formula.replace('"', '""')
    return f'=IFERROR(__xludf.DUMMYFUNCTION("{inner}"),{lit})'


def computed(value):
    return dummy('"COMPUTED_VALUE"', value)


def build():
    bk = Book("Simplified Method")
    s = SP.build(bk, bk.wb["Simplified Method"], style="compact", mph="2.23694",
                 programmer="Team 17 (Google Sheets)")
    ws = bk.sheet("Numerical Method")
    P = PN.NumInputs()
    n = CM.numerical_sheet(bk, ws, P, time="typed", table_at=("E", 26), summary_at=("H", 5),
                           keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h", "h_ft"])
    lay, spec = n["layout"], n["spec"]
    _, tc, r0 = lay.loc("t", 0)
    _, _, rl = lay.loc("t", spec.n_rows - 1)
    T = col(tc)
    dt = n["refs"]["dt"]
    for i in range(spec.n_rows):
        v = round(i * P.dt, 2)
        if i == 0:
            f = dummy(f"ARRAYFORMULA(ROUND((ROW({T}{r0}:{T}{rl})-ROW({T}{r0}))*{dt},2))", v)
        else:
            f = computed(v)
        bk.put(ws, tc, r0 + i, f, fmt="0.00")
    bk.put(ws, "E", 24, "Time column: =ARRAYFORMULA(ROUND((ROW(E27:E187)-ROW(E27))*$B$16,2))", font=GREY)
    f = FM.build(bk, bk.sheet("Fehskens-Malewicki"), launch_mass=P.launch_mass, prop_mass=P.prop_mass,
                 impulse=P.impulse, burn_time=P.burn_time, diameter=P.diameter, rho=P.rho, cd=P.cd, g=P.g)
    wsw = bk.sheet("Web Numerical")
    w = WB.build(bk, wsw, table_left="A", mph=True)
    rows = w["expected"]["rows"]
    # the mph column as one ARRAYFORMULA over the velocity column
    order = ["t", "fd", "ft", "f", "m", "a", "v", "y", "rho", "mph"]
    hdr_row = None
    for r in range(1, 60):
        if wsw.cell(row=r, column=1).value == "Time t":
            hdr_row = r
            break
    first = hdr_row + 2           # the initial row sits under the header
    vcol = col(1 + order.index("v"))
    mcol = 1 + order.index("mph")
    last = first + len(rows) - 1
    for i, row in enumerate(rows):
        v = row["v"] * 2.23694
        if i == 0:
            fm = dummy(f"ARRAYFORMULA({vcol}{first}:{vcol}{last}*2.23694)", v)
        else:
            fm = computed(v)
        bk.put(wsw, mcol, first + i, fm, fmt="0.00000")
    wsl = bk.sheet("Launch Data")
    l = FL.build(bk, wsl, flags="text_helper", sd_func="STDEV")
    # the numeric helper columns, written with REGEXEXTRACT as a Sheets user would
    for key, rng in l["ranges"].items():
        a, b = rng.split(":")
        hc = a.split("$")[1]
        r1, r2 = int(a.split("$")[2]), int(b.split("$")[2])
        src_col = None
        for c in range(1, 40):
            if wsl.cell(row=r1 - 1, column=c).value == T1.LABEL[key]:
                src_col = col(c)
        if src_col is None or src_col == hc:
            continue
        for i, r in enumerate(range(r1, r2 + 1)):
            raw = T1.COL[key][i]
            val = T1.number(raw)
            formula = (f'IFERROR(VALUE(REGEXEXTRACT(TO_TEXT({src_col}{r}),"[0-9.]+")),"")')
            bk.put(wsl, hc, r, dummy(formula, val if val is not None else ""))
    exp = dict(simplified=CM.simp_expected(s["expected"]), numerical=CM.num_expected(n["correct"]),
               fm=CM.fm_expected(f["expected"]), web=CM.web_expected(w["expected"]),
               fieldlog=CM.fl_expected(l["expected"]))
    return bk, exp
