"""Table 2, the Comparison sheet, live at both of its burn times: each method's apogee linked
from its sheet (the sheet's own burn time) and computed again at Table 2's other burn time (a
blue input, 2.16 s), beside the paper's printed values (blue) and why they differ; the
converged numerical method and the physical reference; method 4 on Figure 31's 0.2902 kg and
on Table 2's launch mass (a blue input, 0.246 kg), with the impulse its time steps deliver; the
field mean and SD of Table 1; and a bar chart of it all, on a page of its own.

Closed forms are formulas here (methods 1, 2* and 3 at the other burn time); the time-stepped
flights no method sheet flies are on the Runs sheet (:mod:`rocketsheet.sheets.runs`). The
layout is data, here, read by the builder, :func:`reference_values` and the tests.
"""

from __future__ import annotations

from dataclasses import dataclass

from openpyxl.styles import Alignment
from openpyxl.workbook.defined_name import DefinedName
from openpyxl.worksheet.pagebreak import Break

from ..engine.address import abs_ref
from ..model.params import Scenario
from . import charts, layout, runs, style
from .fieldlog_sheet import field_log_position
from .schema import SheetLayout

#: Table 2's inputs on this sheet (blue): its other burn time, its launch mass
INPUTS = (("B4", "Table 2's other burn time", "s", "other_bt"),
          ("B5", "Table 2's launch mass (method 4')", "kg", "mass"))
#: their defaults: Table 2's columns, and the launch mass it states (REFERENCE.md, Table 2)
OTHER_BURN_TIME_S, TABLE2_MASS_KG = 2.16, 0.246
assert (INPUTS[0][0], INPUTS[1][0]) == (runs.OTHER_BURN_TIME.replace("$", ""),
                                        runs.TABLE2_MASS.replace("$", ""))

HEADER_ROW = 7
HEADS = ("Method", "Apogee (m), at its sheet's burn time", "Paper, Table 2, Bt 1.65 s (m)",
         "Ours - paper (m)", "Apogee (m) at Table 2's other burn time (B4)",
         "Paper, Table 2, Bt 2.16 s (m)", "Ours - paper (m)",
         "Difference from the field mean (m)", "Difference in field SDs", "± on the chart (m)")
WIDTHS = (38, 11, 11, 9, 12, 11, 9, 11, 11.5, 9)


@dataclass(frozen=True)
class Row:
    key: str            #: compare.METHODS key (or "field", "rocksim")
    label: str
    apogee: str | None  #: the apogee at its sheet's burn time: "link:NAME", "runs:RUN", "cf:..."
    other: str | None   #: at the other burn time
    paper: tuple        #: Table 2 at 1.65 s and at 2.16 s (None: none; "N/A" as printed)


_LINKED = {name: label for label, name, *_ in layout.COMPARISON_ROWS}
ROWS = (
    Row("simplified", _LINKED["Apogee_Simplified"], "link:Apogee_Simplified", "cf:simplified",
        (105, 96)),
    Row("numerical", _LINKED["Apogee_Numerical"], "link:Apogee_Numerical", "runs:numerical",
        (110, 106)),
    Row("converged", "2* Numerical, converged (dt -> 0): propellant kept until burnout",
        "cf:converged", "cf:converged", (None, None)),
    Row("fehskens_malewicki", _LINKED["Apogee_FM"], "link:Apogee_FM", "cf:fehskens_malewicki",
        (122, 118)),
    Row("web_numerical", _LINKED["Apogee_Web"] + " (Figure 31: 0.2902 kg)", "link:Apogee_Web",
        None, (100, "N/A")),
    Row("web_table2", "4' Figure 31's scheme on Table 2's launch mass (B5)", "runs:web",
        "runs:web_other", (None, None)),
    Row("reference", "Physical reference: thrust curve, propellant burned (Runs)",
        "runs:reference", None, (None, None)),
    Row("field", "Field log, Table 1: mean ± SD", "field", None, (None, None)),
    Row("rocksim", "5 RockSim (for context, not computed here)", None, None, (126, "N/A")),
)
FIRST_ROW = HEADER_ROW + 1
#: the chart's bars: every row but RockSim's
CHART_ROWS = len(ROWS) - 1
IMPULSE_ROW = FIRST_ROW + len(ROWS) + 1      #: method 4's delivered impulse: three rows
NOTES_ROW = IMPULSE_ROW + 4                  #: why the values differ from the paper's
CHART_TITLE = "Apogee by method, and the field mean ± SD (Table 2)"


def row_of(key: str) -> int:
    return FIRST_ROW + [r.key for r in ROWS].index(key)


def _shown(ref: str) -> str:
    """A linked value, blank until the linked cell holds a number (the template)."""
    return f'=IF(ISNUMBER({ref}),{ref},"")'


def _ref(sheet: SheetLayout, key: str) -> str:
    return f"'{sheet.title}'!{abs_ref(sheet.cell(key).ref)}"


def _fm(p: dict, bt: str, thrusting_mass: str) -> str:
    """The appendix's closed form over cells ``p`` (launch mass mo, mp, impulse, k, g) at burn
    time ``bt``, with the thrusting mass ``thrusting_mass``."""
    m, mb, g = thrusting_mass, f"({p['mo']}-{p['mp']})", p["g"]
    d = f"({p['impulse']}/{bt}-{m}*{g})"
    u = f"{bt}/{m}*SQRT({p['k']}*{d})"
    return (f"{m}/{p['k']}*LN(COSH({u}))+{mb}/(2*{p['k']})*LN(1+{d}*TANH({u})^2/"
            f"({mb}*{g}))")


def closed_form(key: str, bt: str | None = None) -> str:
    """The formula of a method's closed form (1 Figure 22, 2* the numerical physics exactly,
    3 the appendix) on its own sheet's inputs at burn time ``bt`` (its sheet's by default)."""
    if key == "simplified":
        s = layout.SIMPLIFIED
        bt = bt or _ref(s, "burn_time")
        i, mp, g, d = (_ref(s, k) for k in ("impulse", "mp", "g", "d"))
        mo = f"({_ref(s, 'model_mass')}+{_ref(s, 'payload')})"
        v = f"(({i}/{bt})/(({mo}-{mp}/2)*{g})-1)*{g}*{bt}"
        return f"=({v}/2*{bt}+({v})^2/(2*{g}))*{d}"
    sheet = layout.NUMERICAL if key == "converged" else layout.FEHSKENS_MALEWICKI
    bt = bt or _ref(sheet, "burn_time")
    rest, payload = ("m_rest", "payload")
    p = {"mo": f"({_ref(sheet, rest)}+{_ref(sheet, payload)})", "mp": _ref(sheet, "mp"),
         "impulse": _ref(sheet, "impulse"), "g": _ref(sheet, "g")}
    p["k"] = (f"(0.5*{_ref(sheet, 'rho')}*{_ref(sheet, 'cd')}*PI()*({_ref(sheet, 'diameter')}"
              "/2)^2)")
    m = p["mo"] if key == "converged" else f"({p['mo']}-{p['mp']}/2)"
    return "=" + _fm(p, bt, m)


def _value(spec: str | None, names: dict, burn: str | None) -> str | None:
    if spec is None:
        return None
    kind, _, what = spec.partition(":")
    if kind == "link":
        title, ref = names[what]
        return _shown(f"'{title}'!{abs_ref(ref)}")
    if kind == "runs":
        return f"='{runs.TITLE}'!{abs_ref(runs.summary_ref(what, 'apogee'))}"
    if kind == "cf":
        return closed_form(what, burn)
    return None


def build_comparison(wb, scenario: Scenario, student: bool = False,
                     table_rows: dict[str, int] | None = None):
    """The Comparison sheet; ``table_rows``: the method tables' rows, by sheet title (method
    4's impulse sums its thrust column)."""
    ws = wb.create_sheet(layout.COMPARISON_TITLE)
    ws["A1"] = "Table 2. Apogee Comparison of the Methods"
    ws["A1"].font = style.TITLE
    ws["A2"] = (f"Scenario: {scenario.name}. Each apogee is linked live from its sheet, or "
                "computed live here or on the Runs sheet; inputs are blue on a pale blue boxed "
                "cell; the field data are Table 1's.")
    for ref, label, unit, key in INPUTS:
        ws[f"A{ref[1:]}"] = label
        ws[f"C{ref[1:]}"] = unit
        cell = ws[ref]
        cell.value = OTHER_BURN_TIME_S if key == "other_bt" else TABLE2_MASS_KG
        cell.number_format = "0.00" if key == "other_bt" else "0.000"
        style.style_input(cell)
    for i, h in enumerate(HEADS, start=1):
        style.style_header(ws.cell(HEADER_ROW, i, h))
    ws.row_dimensions[HEADER_ROW].height = 4 * style.LINE_PT + 4
    _rows(wb, ws, student, (table_rows or {}).get(layout.WEB_NUMERICAL.title))
    return ws


def _rows(wb, ws, student: bool, web_rows: int | None) -> None:
    """Table 2's rows, method 4's impulse, the notes and the chart."""
    from ..model.compare import TABLE2_NOTES
    mean_ref = f"'{layout.FIELD_LOG_TITLE}'!{abs_ref(field_log_position('apogee_m', 'mean'))}"
    sd_ref = f"'{layout.FIELD_LOG_TITLE}'!{abs_ref(field_log_position('apogee_m', 'stdev'))}"
    names = {c.name: (s.title, c.ref) for s in layout.SHEETS for c in s.cells if c.name}
    other = abs_ref(INPUTS[0][0])
    for row in ROWS:
        r = row_of(row.key)
        ws.cell(r, 1, row.label).alignment = Alignment(wrap_text=True, vertical="top")
        lines = -(-style.text_width(row.label) // (WIDTHS[0] - 1))
        ws.row_dimensions[r].height = max(lines, 1) * style.LINE_PT
        if row.key == "field":
            ws.cell(r, 1).font = style.BOLD
            ws.cell(r, 2, _shown(mean_ref)).number_format = "0.00"
            ws.cell(r, 10, _shown(sd_ref)).number_format = "0.00"
            continue
        cells = {2: _value(row.apogee, names, None), 5: _value(row.other, names, other)}
        for col, text in cells.items():
            c = ws.cell(r, col)
            c.number_format = "0.00"
            if text is None:
                continue
            if student and not text.startswith('=IF(ISNUMBER('):
                style.style_student(c)
            else:
                c.value = text
        for col, value in ((3, row.paper[0]), (6, row.paper[1])):
            if value is None:
                continue
            c = ws.cell(r, col, value)
            style.style_input(c)
            c.number_format = "0"
            c.alignment = Alignment(horizontal="right")
        for col, ours, paper, spec, value in ((4, "B", "C", row.apogee, row.paper[0]),
                                              (7, "E", "F", row.other, row.paper[1])):
            if spec is None or not isinstance(value, (int, float)):
                continue                  # no value of ours, or none printed
            ws.cell(r, col, f'=IF(AND(ISNUMBER({ours}{r}),ISNUMBER({paper}{r})),{ours}{r}-'
                            f'{paper}{r},"")').number_format = "+0.00;-0.00;0.00"
        if row.key != "rocksim":
            ws.cell(r, 8, f'=IF(AND(ISNUMBER(B{r}),ISNUMBER({mean_ref})),B{r}-{mean_ref},"")'
                    ).number_format = "+0.00;-0.00;0.00"
            ws.cell(r, 9, f'=IF(AND(ISNUMBER(H{r}),ISNUMBER({sd_ref})),H{r}/{sd_ref},"")'
                    ).number_format = "+0.00;-0.00;0.00"
            ws.cell(r, 10, 0).number_format = "0.00"
        if row.key in _NAMED:
            name = "Comparison_" + _NAMED[row.key]
            wb.defined_names[name] = DefinedName(name, attr_text=f"'{ws.title}'!$B${r}")
    _impulse(ws, student, web_rows)
    ws.cell(NOTES_ROW, 1, "Why ours differs from the paper's Table 2").font = style.BOLD
    notes = [("1", TABLE2_NOTES["simplified"]), ("2", TABLE2_NOTES["numerical"]),
             ("2*", "converged for the Numerical sheet's mass model, which keeps the "
                    "propellant until burnout; burned as the impulse is delivered, the same "
                    "inputs fly about 5 % higher (rocketsheet solve, 2+), and the physical "
                    "reference burns it so."),
             ("3", TABLE2_NOTES["fehskens_malewicki"]), ("4", TABLE2_NOTES["web_numerical"]),
             ("5", TABLE2_NOTES["rocksim"])]
    placed = []
    for i, (method, text) in enumerate(notes):
        ref = f"A{NOTES_ROW + 1 + i}"
        ws[ref] = f"{method}: {text}"
        placed.append((ref, ws[ref].value))
    for i, w in enumerate(WIDTHS, start=1):
        ws.column_dimensions[chr(64 + i)].width = w
    style.fit_notes(ws, placed + [("A2", ws["A2"].value)], len(HEADS))
    last_note = NOTES_ROW + len(notes)
    chart = charts.apogee_bars(ws, 1, 2, 10, FIRST_ROW, FIRST_ROW + CHART_ROWS - 1, CHART_TITLE)
    chart.width, chart.height = 24, 11
    chart_row = last_note + 3
    ws.add_chart(chart, f"A{chart_row}")
    ws.row_breaks.append(Break(id=chart_row - 2))          # the chart: a page of its own
    style.print_setup(ws, len(HEADS), print_area=f"A1:J{chart_row + 24}",
                      one_page_rows=last_note)


#: the linked rows' defined names on this sheet (Comparison_Apogee_...)
_NAMED = {"simplified": "Apogee_Simplified", "numerical": "Apogee_Numerical",
          "fehskens_malewicki": "Apogee_FM", "web_numerical": "Apogee_Web"}


#: method 4's impulse rows: (key, label, number format), from IMPULSE_ROW
IMPULSE_ROWS = (("rows", "Method 4: its rows of dt with thrust", "0"),
                ("impulse", "Method 4: impulse they deliver (N-s)", "0.000"),
                ("excess", "Method 4: more than its impulse by", "+0.0%;-0.0%"))


def impulse_ref(key: str) -> str:
    return f"B{IMPULSE_ROW + [k for k, *_ in IMPULSE_ROWS].index(key)}"


def _impulse(ws, student: bool, rows: int | None) -> None:
    """Method 4's impulse: its thrust column summed times dt, against the engine's impulse."""
    w, t = layout.WEB_NUMERICAL, layout.WEB_NUMERICAL.table
    letter = t.col_letter("thrust")
    last = t.first_row + rows - 1 if rows else 1048576
    col = f"'{w.title}'!${letter}${t.first_row}:${letter}${last}"
    formulas = {"rows": f"=SUMPRODUCT(({col}>0)*1)",
                "impulse": f"=SUM({col})*{_ref(w, 'dt')}",
                "excess": f'=IF(ISNUMBER({impulse_ref("impulse")}),{impulse_ref("impulse")}/'
                          f'{_ref(w, "impulse")}-1,"")'}
    for key, label, fmt in IMPULSE_ROWS:
        ref = impulse_ref(key)
        ws[f"A{ref[1:]}"] = label
        cell = ws[ref]
        cell.number_format = fmt
        if student and key == "impulse":
            style.style_student(cell)
        else:
            cell.value = formulas[key]


def reference_values(scenario: Scenario, motor, table2_mass_kg: float = TABLE2_MASS_KG,
                     other_bt_s: float = OTHER_BURN_TIME_S) -> dict[str, float]:
    """What the Comparison sheet must show, by cell address, from the solver."""
    from ..model import solver
    from ..model.compare import table2_inputs
    from ..model.curve import curve_flights, motor_inputs
    s = scenario
    p = s.numerical
    web2 = table2_inputs(s.web_numerical, table2_mass_kg)
    q = motor_inputs(p, motor)
    ref = curve_flights(motor, q.launch_mass_kg, q.drag_constant_kg_per_m,
                        q.propellant_mass_kg, q.g_mps2, steps_per_segment=runs.REFERENCE_STEPS)
    values = {
        "simplified": (solver.simplified(s.simplified).apogee_m,
                       solver.simplified(s.simplified.replace(burn_time_s=other_bt_s)).apogee_m),
        "numerical": (solver.numerical(p).apogee_m,
                      solver.numerical(p.replace(burn_time_s=other_bt_s)).apogee_m),
        "converged": tuple(solver.fehskens_malewicki(x, thrusting_mass_kg=x.launch_mass_kg)
                           .apogee_m for x in (p, p.replace(burn_time_s=other_bt_s))),
        "fehskens_malewicki": (solver.fehskens_malewicki(p).apogee_m,
                               solver.fehskens_malewicki(p.replace(burn_time_s=other_bt_s))
                               .apogee_m),
        "web_numerical": (solver.web_numerical(s.web_numerical).apogee_m, None),
        "web_table2": (solver.web_numerical(web2).apogee_m,
                       solver.web_numerical(web2.replace(burn_time_s=other_bt_s)).apogee_m),
        "reference": (float(ref.apogee_m[0]), None),
    }
    out = {}
    for key, (at, other) in values.items():
        out[f"B{row_of(key)}"] = at
        if other is not None:
            out[f"E{row_of(key)}"] = other
    web = solver.web_numerical(s.web_numerical)
    out[impulse_ref("impulse")] = web.delivered_impulse_ns
    out[impulse_ref("excess")] = web.delivered_impulse_ns / s.web_numerical.total_impulse_ns - 1
    out[impulse_ref("rows")] = float((web.thrust_n > 0).sum())
    return out
