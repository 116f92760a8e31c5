"""Writing hand-style team workbooks with openpyxl: inputs, the time-step table, results.

Nothing here comes from rocketsheet: the formulas are the paper's methods (Figures 22-26, the
appendix's Fehskens-Malewicki equations, Figure 31, Table 1) written the way a first-year team
types them. A ``Team`` holds every layout choice; the builders read it.
"""

from __future__ import annotations

import re
import shutil
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from openpyxl import Workbook
from openpyxl.utils import get_column_letter
from openpyxl.workbook.defined_name import DefinedName

from fieldlog_data import FLAGS, ROCKET_IDS, ROWS as FIELD_ROWS


def col(c: int) -> str:
    return get_column_letter(c)


def a1(r: int, c: int, absolute: bool = False) -> str:
    return f"${col(c)}${r}" if absolute else f"{col(c)}{r}"


def qsheet(title: str) -> str:
    if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", title):
        return title
    return "'" + title.replace("'", "''") + "'"


class Book:
    """A workbook plus where each named quantity lives."""

    def __init__(self):
        self.wb = Workbook()
        self._fresh = True
        self.where: dict[str, tuple[str, int, int]] = {}   # key -> (sheet, row, col)
        self.names: dict[str, str] = {}                     # key -> defined name

    def sheet(self, title: str):
        if title in self.wb.sheetnames:
            return self.wb[title]
        if self._fresh:
            ws = self.wb.active
            ws.title = title
            self._fresh = False
            return ws
        return self.wb.create_sheet(title)

    def ref(self, key: str, from_sheet: str) -> str:
        """How a formula on ``from_sheet`` refers to ``key``: the team's name, or an absolute ref."""
        if key in self.names:
            return self.names[key]
        sh, r, c = self.where[key]
        cell = a1(r, c, absolute=True)
        return cell if sh == from_sheet else f"{qsheet(sh)}!{cell}"

    def name(self, key: str, name: str):
        sh, r, c = self.where[key]
        self.wb.defined_names[name] = DefinedName(name, attr_text=f"{qsheet(sh)}!{a1(r, c, True)}")
        self.names[key] = name

    def save(self, path: Path):
        self.wb.save(path)


@dataclass
class Item:
    """One labelled cell: a number, a text, or a formula template over other keys ({mo})."""
    key: str
    label: str
    value: object
    unit: str = ""


def place(book: Book, sheet: str, items: list[Item], row: int, column: int,
          orient: str = "right", units: str = "cell", title: str | None = None,
          gap_every: int = 0) -> int:
    """Write a labelled block; return the first free row below it.

    orient: 'right' (label, value[, unit] per row), 'stacked' (value under its label),
    'across' (labels in one row, values in the row below, units below them), 'pairs'
    (label, value, label, value ... in one row).
    """
    ws = book.sheet(sheet)
    r = row
    if title:
        ws.cell(r, column, title)
        r += 1
    spots = []
    if orient == "right":
        for i, it in enumerate(items):
            if gap_every and i and i % gap_every == 0:
                r += 1
            spots.append((it, (r, column), (r, column + 1), (r, column + 2)))
            r += 1
        end = r
    elif orient == "stacked":
        for it in items:
            spots.append((it, (r, column), (r + 1, column), (r + 1, column + 1)))
            r += 2
        end = r
    elif orient == "across":
        for i, it in enumerate(items):
            c = column + i
            spots.append((it, (r, c), (r + 1, c), (r + 2, c)))
        end = r + 3
    elif orient == "pairs":
        for i, it in enumerate(items):
            c = column + 3 * i if units == "cell" else column + 2 * i
            spots.append((it, (r, c), (r, c + 1), (r, c + 2)))
        end = r + 1
    else:
        raise ValueError(orient)
    for it, _, (vr, vc), _ in spots:
        book.where[it.key] = (sheet, vr, vc)
    for it, (lr, lc), (vr, vc), (ur, uc) in spots:
        label = it.label
        if units == "label" and it.unit:
            label = f"{label} ({it.unit})"
        ws.cell(lr, lc, label)
        v = it.value
        if isinstance(v, str) and v.startswith("="):
            v = fill(book, sheet, v)
        ws.cell(vr, vc, v)
        if units == "cell" and it.unit:
            ws.cell(ur, uc, it.unit)
    return end


def fill(book: Book, sheet: str, template: str) -> str:
    """Replace {key} in a formula template by the reference a team would type."""
    return re.sub(r"\{(\w+)\}", lambda m: book.ref(m.group(1), sheet), template)


# --------------------------------------------------------------------------------------------
# The numerical method (Figures 23-26)

@dataclass
class Table:
    """How a team lays out and programs its time-step table."""
    sheet: str
    header_row: int
    first_col: int
    cols: list                      # keys among n t T D F a V H Hft m W mach ke
    headers: dict                   # key -> header text
    n_rows: int                     # data rows, row 0 included
    time_mode: str = "prev"         # prev | ndt (needs an n column) | ms_prev | ms_ndt
    drag_mode: str = "neg"          # neg: drag column negative, added; pos: magnitude, subtracted
    g_negative: bool = False        # g typed as -9.81 and added
    cond_form: str = "le"           # le: IF(t<=Bt,..) | gt: IF(t>Bt,0,..)
    thrust_ref: str = "IBt"         # IBt: I/Bt in each row | T: a thrust cell
    mass_test: str = "t"            # t: mass from the time test | T: from thrust > 0
    weight_from: str = "m"          # m: -m*g | W0: IF(cond, W0, Wb) cells
    drag_k: bool = False            # drag via a k = 0.5*rho*Cd*A cell
    row0: str = "full"              # full | blank (force cells empty) | zero-typed drag
    units_row: bool = False         # a row of units under the header
    ft_expr: str = "*3.28084"
    mistake: str | None = None
    mistake_row: int = 0            # data row index for row-local mistakes
    hardcode_value: float = 0.0     # the number typed over a formula ('hardcoded')


def cond(tb: Table, t: str, book: Book) -> str:
    """The 'engine still burning' test of row time ``t``, in the team's form."""
    bt = book.ref("Bt", tb.sheet)
    ms = tb.time_mode.startswith("ms")
    lhs = f"{t}/1000" if ms and tb.cond_form == "div" else t
    rhs = f"{bt}*1000" if ms and tb.cond_form != "div" else bt
    if tb.mistake == "thrust_before":
        return f"{lhs}<{rhs}"
    if tb.cond_form == "gt":
        return f"NOT({lhs}>{rhs})"
    return f"{lhs}<={rhs}"


def pick(tb: Table, burning: str, yes: str, no: str) -> str:
    """IF(burning, yes, no), written as IF(t>Bt, no, yes) by teams that test the other way."""
    if tb.cond_form == "gt" and burning.startswith("NOT("):
        return f"IF({burning[4:-1]},{no},{yes})"
    return f"IF({burning},{yes},{no})"


def write_table(book: Book, tb: Table) -> dict:
    """Write header, optional units row and rows; return {key: (first_row, last_row, col)}."""
    ws = book.sheet(tb.sheet)
    R = lambda k: book.ref(k, tb.sheet)  # noqa: E731
    L = {k: col(tb.first_col + i) for i, k in enumerate(tb.cols)}
    for k in tb.cols:
        ws.cell(tb.header_row, tb.first_col + tb.cols.index(k), tb.headers[k])
    r0 = tb.header_row + 1
    if tb.units_row:
        units = dict(n="", t="ms" if tb.time_mode.startswith("ms") else "s", T="N", D="N",
                     F="N", a="m/s^2", V="m/s", H="m", Hft="ft", m="kg", W="N", mach="",
                     ke="J")
        for k in tb.cols:
            ws.cell(r0, tb.first_col + tb.cols.index(k), units[k])
        r0 += 1
    dt = R("dt")
    g = R("g")
    has_m = "m" in tb.cols
    has_W = "W" in tb.cols
    for i in range(tb.n_rows):
        r = r0 + i
        p = r - 1
        c = {k: f"{L[k]}{r}" for k in tb.cols}
        pv = {k: f"{L[k]}{p}" for k in tb.cols}
        f = {}
        # time
        if "n" in tb.cols:
            f["n"] = i if i == 0 else f"={pv['n']}+1"
        if i == 0:
            f["t"] = 0
        elif tb.time_mode == "prev":
            step = "0.05" if tb.mistake == "time_typed_step" else dt
            f["t"] = f"={pv['t']}+{step}"
        elif tb.time_mode == "ndt":
            f["t"] = f"={c['n']}*{dt}"
        elif tb.time_mode == "ms_prev":
            f["t"] = f"={pv['t']}+{R('dt_ms')}"
        elif tb.time_mode == "ms_ndt":
            f["t"] = f"={c['n']}*{R('dt_ms')}"
        burning = cond(tb, c["t"], book)
        thrust_val = R("T") if tb.thrust_ref == "T" else f"{R('I')}/{R('Bt')}"
        f["T"] = "=" + pick(tb, burning, thrust_val, "0")
        mb_key = "mo" if tb.mistake == "mass_not_reduced" else "mb"
        if tb.mass_test == "T":
            mass_expr = f"IF({c['T']}>0,{R('mo')},{R(mb_key)})"
        else:
            mass_expr = pick(tb, burning, R("mo"), R(mb_key))
        if has_m:
            f["m"] = "=" + mass_expr
            m_here = c["m"]
        else:
            m_here = mass_expr
        # weight (signed, up positive)
        if tb.weight_from == "W0":
            wb_key = "W0" if tb.mistake == "mass_not_reduced" else "Wb"
            w_expr = pick(tb, burning, R("W0"), R(wb_key))
        elif tb.g_negative and tb.mistake != "g_sign_twice":
            w_expr = f"{m_here}*{g}"
        else:
            w_expr = f"-{m_here}*{g}"
        if has_W:
            f["W"] = "=" + w_expr
            w_term = c["W"]
        else:
            w_term = w_expr
        # drag from the previous row's speed
        vprev = pv["V"]
        if tb.drag_k:
            mag = f"{R('k')}*{vprev}^2"
        else:
            mag = f"0.5*{R('Cd')}*{R('rho')}*{R('A')}*{vprev}^2"
        if tb.drag_mode == "pos":
            f["D"] = f"={mag}"
        elif tb.mistake == "drag_sign":
            f["D"] = f"={mag}"
        else:
            f["D"] = f"=-{mag}"
        subtract = tb.drag_mode == "pos" and tb.mistake != "drag_sign"
        d_term = (f"-{c['D']}" if subtract else f"+{c['D']}") if "D" in tb.cols else ""
        if w_term.startswith("-"):
            f["F"] = f"={c['T']}{w_term}{d_term}"
        else:
            f["F"] = f"={c['T']}+{w_term}{d_term}"
        f["a"] = f"={c['F']}/{m_here}"
        f["V"] = f"={vprev}+{c['a']}*{dt}"
        f["H"] = f"={pv['H']}+{c['V']}*{dt}"
        if tb.mistake == "euler_height":
            f["H"] = f"={pv['H']}+{pv['V']}*{dt}"
        if tb.mistake == "feet_column":
            f["H"] = f"={pv['H']}+{c['V']}*{dt}*3.28084"
        f["Hft"] = f"={c['H']}{tb.ft_expr}"
        f["mach"] = f"={c['V']}/343"
        f["ke"] = f"=0.5*{m_here}*{c['V']}^2"
        if i == 0:
            f["V"] = 0
            f["H"] = 0
            if tb.row0 == "blank":
                for k in ("T", "D", "F", "a", "m", "W", "mach", "ke"):
                    f[k] = None
            elif tb.row0 == "sameV":
                f["D"] = f"=-0.5*{R('Cd')}*{R('rho')}*{R('A')}*{c['V']}^2" \
                    if tb.drag_mode == "neg" else f"=0.5*{R('Cd')}*{R('rho')}*{R('A')}*{c['V']}^2"
            else:
                f["D"] = 0
        if tb.mistake == "broken_formula" and i == tb.mistake_row:
            f["H"] = f"={c['V']}*{dt}"
        if tb.mistake == "hardcoded" and i == tb.mistake_row:
            f["V"] = tb.hardcode_value
        for k in tb.cols:
            v = f.get(k)
            if v is not None:
                ws.cell(r, tb.first_col + tb.cols.index(k), v)
    last = r0 + tb.n_rows - 1
    return {k: (r0, last, tb.first_col + i) for i, k in enumerate(tb.cols)}


def rng(book: Book, sheet: str, span: tuple, from_sheet: str | None = None) -> str:
    r0, r1, c = span
    s = f"${col(c)}${r0}:${col(c)}${r1}"
    if from_sheet is not None and from_sheet != sheet:
        s = f"{qsheet(sheet)}!{s}"
    return s


# --------------------------------------------------------------------------------------------
# Shared formulas, as Excel writes a filled-down column


_REL = re.compile(r"(?<![$A-Za-z_!'])([A-Z]{1,3})(\d+)(?![\d(])")


def relative_form(formula: str, row: int, column: int) -> str:
    """The formula with each relative A1 reference as an offset from (row, column): two cells
    whose formulas have the same relative form are one formula filled down."""
    from openpyxl.utils import column_index_from_string

    def sub(m):
        return f"R[{int(m.group(2)) - row}]C[{column_index_from_string(m.group(1)) - column}]"
    return _REL.sub(sub, formula)


def share_formulas(path: Path, sheet_index: int, spans: list[tuple[int, int, int]]):
    """Rewrite each filled-down run of a column as Excel writes it: the first cell of the run
    carries ``<f t="shared" ref=.. si=..>formula</f>``, the others ``<f t="shared" si=../>``.
    A run is a block of consecutive rows whose formulas are one formula moved down; a cell that
    breaks the pattern (a typed number, another formula) ends the run, as in Excel."""
    from openpyxl.utils import column_index_from_string
    name = f"xl/worksheets/sheet{sheet_index}.xml"
    tmp = path.with_suffix(".tmp.xlsx")
    with zipfile.ZipFile(path) as zin:
        xml = zin.read(name).decode("utf-8")
        cell_re = re.compile(r'<c r="([A-Z]+)(\d+)"([^>]*)><f>([^<]*)</f>(?:<v>[^<]*</v>|<v\s*/>)?</c>')
        by_cell = {(m.group(1), int(m.group(2))): m for m in cell_re.finditer(xml)}
        repl = {}
        si = 0
        for r0, r1, c in spans:
            letter = col(c)
            runs, cur, cur_form = [], [], None
            for r in range(r0, r1 + 2):
                m = by_cell.get((letter, r)) if r <= r1 else None
                form = relative_form(m.group(4), r, c) if m else None
                if m and cur and form == cur_form and r == cur[-1] + 1:
                    cur.append(r)
                    continue
                if len(cur) >= 3:
                    runs.append(cur)
                cur, cur_form = ([r], form) if m else ([], None)
            for run in runs:
                first = by_cell[(letter, run[0])]
                for r in run:
                    m = by_cell[(letter, r)]
                    if r == run[0]:
                        body = (f'<f t="shared" ref="{letter}{run[0]}:{letter}{run[-1]}" '
                                f'si="{si}">{first.group(4)}</f>')
                    else:
                        body = f'<f t="shared" si="{si}"/>'
                    repl[m.span()] = f'<c r="{letter}{r}"{m.group(3)}>{body}</c>'
                si += 1
        out, pos = [], 0
        for (a, b) in sorted(repl):
            out.append(xml[pos:a])
            out.append(repl[(a, b)])
            pos = b
        out.append(xml[pos:])
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
            for info in zin.infolist():
                data = "".join(out).encode("utf-8") if info.filename == name else zin.read(info.filename)
                zout.writestr(info, data)
    shutil.move(tmp, path)
    return si


# --------------------------------------------------------------------------------------------
# Table 1 (Field Log), the Fehskens-Malewicki sheet, Web Numerical and Comparison


def write_fieldlog(book: Book, sheet: str, transposed: bool, row: int = 1, column: int = 1,
                   sd_func: str = "STDEV") -> dict:
    """Table 1 with count, mean, sample SD, min and max per quantity. Return key -> stats cells."""
    ws = book.sheet(sheet)
    ws.cell(row, column, "Fall 2015 launch data (Table 1)")
    stats = {}
    names = ["Count", "Mean", "Std Dev", "Min", "Max"]
    funcs = ["COUNT", "AVERAGE", sd_func, "MIN", "MAX"]
    if not transposed:
        hr = row + 2
        heads = ["Launch", "Rocket ID"] + [lab for lab, _ in FIELD_ROWS] + ["Notes"]
        for j, h in enumerate(heads):
            ws.cell(hr, column + j, h)
        for i in range(27):
            r = hr + 1 + i
            ws.cell(r, column, i + 1)
            ws.cell(r, column + 1, ROCKET_IDS[i])
            for j, (_, vals) in enumerate(FIELD_ROWS):
                ws.cell(r, column + 2 + j, vals[i])
            if i + 1 in FLAGS:
                ws.cell(r, column + 2 + len(FIELD_ROWS), FLAGS[i + 1])
        sr = hr + 28 + 1
        for s, (nm, fn) in enumerate(zip(names, funcs)):
            ws.cell(sr + s, column + 1, nm)
            for j, (lab, _) in enumerate(FIELD_ROWS):
                c = column + 2 + j
                ws.cell(sr + s, c, f"={fn}({col(c)}{hr + 1}:{col(c)}{hr + 27})")
                stats[(lab, nm)] = (sheet, sr + s, c)
    else:
        hr = row + 2
        ws.cell(hr, column, "Launch Sequence")
        ws.cell(hr + 1, column, "Model Rocket ID")
        for i in range(27):
            ws.cell(hr, column + 1 + i, i + 1)
            ws.cell(hr + 1, column + 1 + i, ROCKET_IDS[i])
        for j, (lab, vals) in enumerate(FIELD_ROWS):
            r = hr + 2 + j
            ws.cell(r, column, lab)
            for i in range(27):
                ws.cell(r, column + 1 + i, vals[i])
        sc = column + 1 + 27 + 1
        for s, nm in enumerate(names):
            ws.cell(hr + 1, sc + s, nm)
        for j, (lab, _) in enumerate(FIELD_ROWS):
            r = hr + 2 + j
            for s, (nm, fn) in enumerate(zip(names, funcs)):
                ws.cell(r, sc + s, f"={fn}({col(column + 1)}{r}:{col(column + 27)}{r})")
                stats[(lab, nm)] = (sheet, r, sc + s)
        nr = hr + 2 + len(FIELD_ROWS) + 1
        ws.cell(nr, column, "Notes: " + "; ".join(f"launch {k}: {v}" for k, v in FLAGS.items()))
    return stats


def write_fm(book: Book, sheet: str, row: int, column: int, labels: dict, units: str = "cell"):
    """Appendix equations on the team's inputs (referenced from the numerical inputs)."""
    items = [
        Item("fm_F", labels["F"], "={I}/{Bt}", "N"),
        Item("fm_m", labels["m"], "={mo}-{mp}/2", "kg"),
        Item("fm_mb", labels["mb"], "={mo}-{mp}", "kg"),
        Item("fm_k", labels["k"], "=0.5*{rho}*{Cd}*{A}", "kg/m"),
        Item("fm_q", labels["q"], "=SQRT({fm_k}*({fm_F}-{fm_m}*{g}))", ""),
        Item("fm_vb", labels["vb"], "=SQRT(({fm_F}-{fm_m}*{g})/{fm_k})*TANH({Bt}/{fm_m}*{fm_q})", "m/s"),
        Item("fm_yb", labels["yb"], "={fm_m}/{fm_k}*LN(COSH({Bt}/{fm_m}*{fm_q}))", "m"),
        Item("fm_yc", labels["yc"], "={fm_mb}/(2*{fm_k})*LN({fm_k}*{fm_vb}^2/({fm_mb}*{g})+1)", "m"),
        Item("fm_tc", labels["tc"], "=SQRT({fm_mb}/({g}*{fm_k}))*ATAN({fm_vb}*SQRT({fm_k}/({g}*{fm_mb})))", "s"),
        Item("fm_apogee", labels["apogee"], "={fm_yb}+{fm_yc}", "m"),
    ]
    book.sheet(sheet).cell(row, column, labels["title"])
    return place(book, sheet, items, row + 1, column, units=units)


def write_web(book: Book, sheet: str, labels: dict, dt: float = 0.05, t_end: float = 5.6):
    """Figure 31's tool re-programmed: inputs at the top, the table below (Figure 31 order)."""
    ws = book.sheet(sheet)
    ws.cell(1, 1, labels["title"])
    items = [
        Item("w_dry", "Rocket Mass (dry)", 0.245, "kg"),
        Item("w_case", "Mass of Engine Casing", 0.0241, "kg"),
        Item("w_mp", "Propellant Mass", 0.0211, "kg"),
        Item("w_T", "Thrust", 10.21, "N"),
        Item("w_I", "Impulse", 17, "N-s"),
        Item("w_D", "Rocket Diameter", 0.051, "m"),
        Item("w_rho", "Air Density", 1.22, "kg/m^3"),
        Item("w_Cd", "Drag Coefficient", 0.95, ""),
        Item("w_dt", "Time Increment", dt, "s"),
        Item("w_g", "Gravitational Constant", 9.8, "m/s^2"),
        Item("w_m0", "Starting mass", "={w_dry}+{w_case}+{w_mp}", "kg"),
        Item("w_Bt", "Burn Time", "={w_I}/{w_T}", "s"),
        Item("w_dec", "Mass Decrement", "={w_mp}/{w_Bt}", "kg/s"),
        Item("w_A", "Area of Rocket", "=PI()*({w_D}/2)^2", "m^2"),
    ]
    end = place(book, sheet, items, 3, 1)
    hr = end + 2
    heads = ["Time", "Drag Force", "Thrust", "Net Force", "Mass", "Acceleration", "Velocity",
             "Altitude", "Air Density"]
    for j, h in enumerate(heads):
        ws.cell(hr, 1 + j, h)
    R = lambda k: book.ref(k, sheet)  # noqa: E731
    n_rows = int(round(t_end / dt)) + 1
    for i in range(n_rows):
        r = hr + 1 + i
        p = r - 1
        ws.cell(r, 1, 0 if i == 0 else f"=A{p}+{R('w_dt')}")
        ws.cell(r, 9, f"={R('w_rho')}" if i == 0 else f"={R('w_rho')}*EXP(-H{p}/9500)")
        ws.cell(r, 2, 0 if i == 0 else f"=0.5*{R('w_Cd')}*I{r}*{R('w_A')}*G{p}^2")
        ws.cell(r, 3, f"=IF(A{r}<{R('w_Bt')},{R('w_T')},0)")
        ws.cell(r, 5, f"=MAX({R('w_m0')}-{R('w_dec')}*A{r},{R('w_m0')}-{R('w_mp')})")
        ws.cell(r, 4, f"=C{r}-E{r}*{R('w_g')}-B{r}")
        ws.cell(r, 6, f"=D{r}/E{r}")
        ws.cell(r, 7, f"=F{r}*{R('w_dt')}" if i == 0 else f"=G{p}+F{r}*{R('w_dt')}")
        ws.cell(r, 8, f"=G{r}*{R('w_dt')}+0.5*F{r}*{R('w_dt')}^2" if i == 0
                else f"=H{p}+G{r}*{R('w_dt')}+0.5*F{r}*{R('w_dt')}^2")
    last = hr + n_rows
    ws.cell(3, 5, labels["apogee"])
    ws.cell(3, 6, f"=MAX(H{hr + 1}:H{last})")
    book.where["web_apogee"] = (sheet, 3, 6)
    ws.cell(4, 5, labels["time"])
    ws.cell(4, 6, f"=INDEX(A{hr + 1}:A{last},MATCH(F3,H{hr + 1}:H{last},0))")
    return hr


def write_comparison(book: Book, sheet: str, rows: list[tuple[str, str | None, object]]):
    """Table 2 style: method, apogee linked live, the paper's value."""
    ws = book.sheet(sheet)
    ws.cell(1, 1, "Apogee comparison (Table 2)")
    ws.cell(2, 1, "Method No.")
    ws.cell(2, 2, "Method")
    ws.cell(2, 3, "Our apogee (m)")
    ws.cell(2, 4, "Paper, burn 1.65 s (m)")
    for i, (method, key, paper) in enumerate(rows):
        r = 3 + i
        ws.cell(r, 1, i + 1)
        ws.cell(r, 2, method)
        if key is not None:
            ws.cell(r, 3, "=" + book.ref(key, sheet) if not key.startswith("=") else key)
        ws.cell(r, 4, paper)
