"""The Flights sheet: the model against the launches of Table 1, live (issue 12).

Per launch: the measured values of Table 1 (blue, as on the Field Log sheet), the
Fehskens-Malewicki closed form on that launch's own launch mass and thrust time (one row of formulas), the
residuals (predicted - measured), and their statistics; a chart of predicted against measured
apogee with the line y = x. The sheet's Cd and the share f of the propellant counted as burned
while thrusting are blue inputs: f = 0 is the numerical method's physics solved exactly (what
`rocketsheet flights` computes by default), f = 0.5 the appendix's m = mo - mp/2
(`rocketsheet flights --model fm`).

The layout is data, here: the inputs, the table columns and the statistics are defined once and
read by the builder below, by :func:`reference_values` and by the tests.
"""

from __future__ import annotations

from dataclasses import dataclass

from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Alignment
from openpyxl.utils import get_column_letter
from openpyxl.workbook.defined_name import DefinedName

from ..params import Inputs
from . import charts, layout, style

TITLE = "Flights"
#: the chart's title and axis titles (words the print test looks for on one page)
CHART_TITLE = "Predicted against measured apogee"
CHART_AXES = ("Measured apogee, m", "Predicted apogee, m")
RIGHT = Alignment(horizontal="right")
CENTER = Alignment(horizontal="center")


@dataclass(frozen=True)
class FlightInput:
    key: str
    ref: str
    label: str
    unit: str
    name: str
    param: str | None = None      #: Inputs field the value comes from
    value: float | None = None    #: or a fixed default
    formula: str | None = None    #: a result (black) instead of an input
    number_format: str = "0.000"


INPUTS = (
    FlightInput("cd", "B4", "C (drag coefficient)", "no unit", "Flights_Cd", "drag_coefficient",
                number_format="0.00"),
    FlightInput("f", "B5", "Propellant share f burned (thrusting)", "",
                "Flights_PropellantShare", value=0.0, number_format="0.00"),
    FlightInput("impulse", "B6", "Engine impulse", "N-s", "Flights_Impulse", "total_impulse_ns",
                number_format="0.00"),
    FlightInput("mp", "B7", "Propellant", "kg", "Flights_PropellantMass", "propellant_mass_kg"),
    FlightInput("diameter", "B8", "Diameter", "m", "Flights_Diameter", "diameter_m"),
    FlightInput("rho", "B9", "rho (air density)", "kg/m^3", "Flights_AirDensity",
                "air_density_kgm3", number_format="0.00"),
    FlightInput("g", "B10", "Gravity Acceleration", "m/sec^2", "Flights_Gravity", "g_mps2",
                number_format="0.00"),
    FlightInput("area", "B11", "Area", "m^2", "Flights_Area", formula="=PI()*({diameter}/2)^2",
                number_format="0.0000000"),
    FlightInput("k", "B12", "k = 1/2 rho Cd A", "kg/m", "Flights_k",
                formula="=0.5*{rho}*{cd}*{area}", number_format="0.0000000"),
)


@dataclass(frozen=True)
class FlightColumn:
    key: str
    header: str
    formula: str                  #: template: {key} of an input, {col} of this row
    number_format: str = "0.000"
    measured: bool = False        #: given data (blue), not programmed
    source: str | None = None     #: Field Log value copied (blue): a fieldlog.COLUMNS key,
    #: or "sequence" / "rocket_id"


HEADER_ROW = 15
FIRST_COL = 1

COLUMNS = (
    FlightColumn("launch", "Launch", "", "0", True, "sequence"),
    FlightColumn("rocket", "Rocket ID", "", "General", True, "rocket_id"),
    FlightColumn("mass", "Launch mass mo (kg)", "", "0.000", True, "launch_mass_kg"),
    FlightColumn("bt", "Thrust time tb (s)", "", "0.00", True, "thrust_time_s"),
    FlightColumn("apogee_meas", "Measured apogee (m)", "", "0", True, "apogee_m"),
    FlightColumn("speed_meas", "Measured max speed (m/s)", "", "0", True, "max_speed_mps"),
    FlightColumn("coast_meas", "Measured coast time (s)", "", "0.00", True, "coast_time_s"),
    FlightColumn("time_meas", "Measured time to apogee (s)",
                 '=IF(ISNUMBER({coast_meas}),{bt}+{coast_meas},"n/a")', "0.00", True),
    FlightColumn("thrust", "Thrust F = I/tb (N)", "={impulse}/{bt}"),
    FlightColumn("m", "Thrusting mass m = mo - f mp (kg)", "={mass}-{f}*{mp}", "0.0000"),
    FlightColumn("mb", "Burnout mass mb (kg)", "={mass}-{mp}", "0.0000"),
    FlightColumn("q", "q = SQRT(k (F - m g))", "=SQRT({k}*({thrust}-{m}*{g}))", "0.00000"),
    FlightColumn("vb", "Predicted max speed vb (m/s)",
                 "=SQRT(({thrust}-{m}*{g})/{k})*TANH({bt}/{m}*{q})", "0.00"),
    FlightColumn("yb", "Burnout altitude yb (m)", "={m}/{k}*LN(COSH({bt}/{m}*{q}))", "0.00"),
    FlightColumn("yc", "Coast altitude yc (m)", "={mb}/(2*{k})*LN({k}*{vb}^2/({mb}*{g})+1)",
                 "0.00"),
    FlightColumn("tc", "Coast time tc (s)",
                 "=SQRT({mb}/({g}*{k}))*ATAN({vb}*SQRT({k}/({g}*{mb})))", "0.00"),
    FlightColumn("apogee", "Predicted apogee (m)", "={yb}+{yc}", "0.00"),
    FlightColumn("time", "Predicted time to apogee (s)", "={bt}+{tc}", "0.00"),
    FlightColumn("res_apogee", "Apogee residual (m)", "={apogee}-{apogee_meas}", "+0.00;-0.00"),
    FlightColumn("res_speed", "Max speed residual (m/s)", "={vb}-{speed_meas}", "+0.00;-0.00"),
    FlightColumn("res_time", "Time residual (s)",
                 '=IF(ISNUMBER({time_meas}),{time}-{time_meas},"n/a")',
                 "+0.00;-0.00"),
    FlightColumn("time_paired", "Predicted time, launches with a coast time (s)",
                 '=IF(ISNUMBER({time_meas}),{time},"n/a")', "0.00"),
    FlightColumn("sq_apogee", "Apogee residual^2", "={res_apogee}^2", "0.00"),
    FlightColumn("xy_apogee", "Apogee deviations, predicted x measured",
                 "=({apogee}-{stat:apogee_m:mean_predicted})*({apogee_meas}-"
                 "{stat:apogee_m:mean_measured})", "0.00"),
    FlightColumn("sq_speed", "Speed residual^2", "={res_speed}^2", "0.00"),
    FlightColumn("xy_speed", "Speed deviations, predicted x measured",
                 "=({vb}-{stat:max_speed_mps:mean_predicted})*({speed_meas}-"
                 "{stat:max_speed_mps:mean_measured})", "0.00"),
    FlightColumn("sq_time", "Time residual^2", '=IF(ISNUMBER({res_time}),{res_time}^2,"n/a")',
                 "0.0000"),
    FlightColumn("xy_time", "Time deviations, predicted x measured",
                 "=IF(ISNUMBER({res_time}),({time_paired}-{stat:apogee_time_s:mean_predicted})*"
                 '({time_meas}-{stat:apogee_time_s:mean_measured}),"n/a")', "0.0000"),
)

#: Columns that only feed the statistics, grouped and collapsed on the sheet.
HELPER_COLUMNS = ("time_paired", "sq_apogee", "xy_apogee", "sq_speed", "xy_speed", "sq_time",
                  "xy_time")
#: quantity key of model.flights.QUANTITIES -> (label, predicted, measured, residual, sq, xy)
STAT_QUANTITIES = (
    ("apogee_m", "Apogee (m)", "apogee", "apogee_meas", "res_apogee", "sq_apogee", "xy_apogee"),
    ("max_speed_mps", "Max speed (m/s)", "vb", "speed_meas", "res_speed", "sq_speed", "xy_speed"),
    ("apogee_time_s", "Time to apogee (s)", "time_paired", "time_meas", "res_time", "sq_time",
     "xy_time"),
)
STATS_HEADER_ROW = 3
STATS_FIRST_COL = 4   # D
#: (Statistics attribute, header, formula template over {p} {m} {r} {sq} {xy} ranges, {n} cell)
STATS = (
    ("count", "n", "=COUNT({r})"),
    ("mean_residual", "Mean residual", "=AVERAGE({r})"),
    ("rms_residual", "RMS residual", "=SQRT(SUM({sq})/{n})"),
    ("sd_residual", "SD of residuals", "=STDEV({r})"),
    ("correlation", "Correlation r (pred, meas)",
     "=SUM({xy})/(({n}-1)*STDEV({p})*STDEV({m}))"),
    ("mean_measured", "Mean measured", "=AVERAGE({m})"),
    ("mean_predicted", "Mean predicted", "=AVERAGE({p})"),
)
LINE_ROWS = (9, 10)   #: the two points of the y = x line, in D:E
CHART_AXIS_M = (60, 140)  #: both axes of the chart, m (Cd from about 0.7 to 3 stays inside)


def column_letter(key: str) -> str:
    return get_column_letter(FIRST_COL + [c.key for c in COLUMNS].index(key))


def stat_ref(quantity: str, attr: str) -> str:
    """Address of one statistic, e.g. stat_ref("apogee_m", "rms_residual") -> "F4"."""
    row = STATS_HEADER_ROW + 1 + [q[0] for q in STAT_QUANTITIES].index(quantity)
    col = STATS_FIRST_COL + 1 + [s[0] for s in STATS].index(attr)
    return f"{get_column_letter(col)}{row}"


def stat_name(quantity: str, attr: str) -> str:
    return f"Flights_{quantity}_{attr}"


def launch_rows(launches) -> list[tuple[int, object]]:
    """(Field Log row, launch) of each launch the sheet predicts: those with a launch mass and
    a thrust time, as ``rocketsheet flights`` takes them."""
    out = []
    for i, ln in enumerate(launches):
        if ln.values["launch_mass_kg"] is not None and ln.values["thrust_time_s"] is not None:
            out.append((layout.FIELD_LOG_HEADER_ROW + 1 + i, ln))
    return out


def _fill(template: str, row: int) -> str:
    import re
    inputs = {c.key: f"${c.ref[0]}${c.ref[1:]}" for c in INPUTS}

    def sub(m):
        key = m.group(1)
        if key.startswith("stat:"):
            ref = stat_ref(*key[5:].split(":"))
            return f"${ref[0]}${ref[1:]}"
        if key in inputs:
            return inputs[key]
        return f"{column_letter(key)}{row}"
    return re.sub(r"\{([\w:]+)\}", sub, template)


def build_flights(wb, p: Inputs, student: bool = False, note: str | None = None):
    """Add the Flights sheet; ``p`` gives the rocket's inputs (Figure 23's by default).

    Styles and print setup of :mod:`rocketsheet.sheets.style`: inputs and Table 1's data blue
    on a pale blue boxed fill; the inputs and statistics on a page of their own, then the table
    (its header row and launch column repeated), and the chart in a print range of its own."""
    from ..fieldlog import read_field_log
    ws = wb.create_sheet(TITLE)
    ws["A1"] = "Flights: the model against the launches of Table 1"
    ws["A2"] = ("Inputs are blue on a pale blue boxed cell. Each row: Fehskens-Malewicki closed "
                "form on that launch's own launch mass and thrust time. Residual = predicted - "
                "measured.")
    ws["A3"] = "MODEL INPUTS"
    ws["A3"].font = style.BOLD
    for c in INPUTS:
        ws[f"A{c.ref[1:]}"] = c.label
        ws[f"C{c.ref[1:]}"] = c.unit or None
        cell = ws[c.ref]
        if c.formula:
            cell.font = style.BLACK
            if student:
                style.style_student(cell)
            else:
                cell.value = _fill(c.formula, 0)
        else:
            style.style_input(cell)
            cell.value = getattr(p, c.param) if c.param else c.value
        cell.number_format = c.number_format
        wb.defined_names[c.name] = DefinedName(
            c.name, attr_text=f"'{TITLE}'!${c.ref[0]}${c.ref[1:]}")
    ws["A13"] = ("f = 0: mass mo while thrusting, the Numerical sheet's physics solved exactly "
                 "(rocketsheet flights); f = 0.5: the appendix's mo - mp/2 (--model fm).")
    if note is None and not student:
        from ..model.fits import fit_cd
        from ..model.flights import FlightModel
        fit = fit_cd(FlightModel(p))
        note = (f"rocketsheet flights --fit cd (these inputs, f = 0): Cd = {fit.cd:.3f} "
                f"+/- {fit.uncertainty:.3f} gives the least RMS residual, "
                f"{fit.rms_residual_m:.2f} m. Type it into Cd above.")
    if note:
        ws["A14"] = note
    rows = launch_rows(read_field_log())
    first, last = HEADER_ROW + 1, HEADER_ROW + len(rows)
    for j, col in enumerate(COLUMNS):
        h = ws.cell(HEADER_ROW, FIRST_COL + j, col.header)
        style.style_header(h)
    for n, (_log_row, ln) in enumerate(rows):
        r = first + n
        for j, col in enumerate(COLUMNS):
            cell = ws.cell(r, FIRST_COL + j)
            cell.alignment = CENTER if col.key in ("launch", "rocket") else RIGHT  # "n/a" too
            if col.source:
                cell.value = (ln.sequence if col.source == "sequence" else ln.rocket_id
                              if col.source == "rocket_id" else ln.values[col.source])
                style.style_input(cell)
            elif student and not col.measured:
                style.style_student(cell)
            else:
                cell.value = _fill(col.formula, r)
            cell.number_format = col.number_format
    # statistics
    ws.cell(STATS_HEADER_ROW, STATS_FIRST_COL, "STATISTICS").font = style.BOLD
    for s, (_attr, head, _f) in enumerate(STATS, start=1):
        style.style_header(ws.cell(STATS_HEADER_ROW, STATS_FIRST_COL + s, head))
    for quantity, label, pk, mk, rk, sqk, xyk in STAT_QUANTITIES:
        rng = {k: f"${column_letter(v)}${first}:${column_letter(v)}${last}"
               for k, v in (("p", pk), ("m", mk), ("r", rk), ("sq", sqk), ("xy", xyk))}
        ref = stat_ref(quantity, "count")
        ws.cell(int(ref[1:]), STATS_FIRST_COL, label).font = style.BOLD
        rng["n"] = f"${ref[0]}${ref[1:]}"
        for attr, _h, template in STATS:
            ref = stat_ref(quantity, attr)
            cell = ws[ref]
            cell.number_format = "0" if attr == "count" else "0.000"
            if student:
                style.style_student(cell)
            else:
                cell.value = template.format(**rng)
            name = stat_name(quantity, attr)
            wb.defined_names[name] = DefinedName(name, attr_text=f"'{TITLE}'!${ref[0]}${ref[1:]}")
    meas = f"${column_letter('apogee_meas')}${first}:${column_letter('apogee_meas')}${last}"
    pred = f"${column_letter('apogee')}${first}:${column_letter('apogee')}${last}"
    ws.cell(LINE_ROWS[0] - 1, STATS_FIRST_COL, "Line y = x (chart), m").font = style.BOLD
    for r, func, pad in ((LINE_ROWS[0], "MIN", "-2"), (LINE_ROWS[1], "MAX", "+2")):
        for col in (STATS_FIRST_COL, STATS_FIRST_COL + 1):
            ws.cell(r, col, f"={func}({meas},{pred}){pad}").number_format = "0.0"
    ws.freeze_panes = ws.cell(first, 3)
    _widths(ws)
    # the helper columns of the statistics: grouped, collapsed (they still compute)
    helpers = [column_letter(k) for k in HELPER_COLUMNS]
    ws.column_dimensions.group(helpers[0], helpers[-1], hidden=True, outline_level=1)
    last_col = FIRST_COL + len(COLUMNS) - len(HELPER_COLUMNS) - 1   # helpers: last, hidden
    assert column_letter(HELPER_COLUMNS[0]) == get_column_letter(last_col + 1)
    area = f"A1:{get_column_letter(last_col)}{last}"
    scale = style.print_setup(ws, last_col, print_area=area,
                              title_rows=f"{HEADER_ROW}:{HEADER_ROW}")
    from openpyxl.worksheet.pagebreak import Break
    ws.row_breaks.append(Break(id=HEADER_ROW - 1))   # inputs and statistics: a page
    page_cols = 1                                    # the columns of the first page
    while page_cols < last_col and style.width_pt(ws, 1, page_cols + 1) * scale / 100 <= \
            style.PAGE_WIDTH_PT:
        page_cols += 1
    notes = [(ref, ws[ref].value) for ref in ("A1", "A2", "A13", "A14") if ws[ref].value]
    style.fit_notes(ws, notes, page_cols)   # notes wrap over the first page's columns
    ws["A1"].font = style.TITLE
    if not student:
        chart_col = FIRST_COL + len(COLUMNS) + 1
        _chart(ws, first, last, f"{get_column_letter(chart_col)}{HEADER_ROW}")
        for i in range(chart_col, chart_col + 10):
            ws.column_dimensions[get_column_letter(i)].width = 10
        ws.print_area = [area, f"{get_column_letter(chart_col)}{HEADER_ROW}:"
                               f"{get_column_letter(chart_col + 9)}{HEADER_ROW + 30}"]
    return ws


#: width of column A (input labels, launch numbers), Excel units
LABEL_WIDTH = 22.0


def _wrap_labels(ws) -> None:
    for c in INPUTS:
        cell = ws[f"A{c.ref[1:]}"]
        if style.text_width(c.label) > LABEL_WIDTH - 1:
            cell.alignment = Alignment(wrap_text=True, vertical="top")
            lines = -(-style.text_width(c.label) // (LABEL_WIDTH - 1))
            ws.row_dimensions[cell.row].height = lines * style.LINE_PT


def _widths(ws) -> None:
    """Columns wide enough for their labels and numbers; headers wrap (at most 5 lines)."""
    widths = {j: 6.0 for j in range(1, FIRST_COL + len(COLUMNS))}
    widths[1] = LABEL_WIDTH            # longer input labels wrap (the statistics fit page 1)
    widths[2] = max(len(c.number_format) + 3.5 for c in INPUTS)   # e.g. 0.0012345 and room
    for row in ws.iter_rows(min_row=STATS_HEADER_ROW, max_row=HEADER_ROW):
        for c in row:
            if not isinstance(c.value, str) or c.value.startswith("=") or \
                    c.coordinate in ("A13", "A14"):
                continue
            if c.row in (HEADER_ROW, STATS_HEADER_ROW):
                words = max(style.text_width(w) for w in c.value.split()) + 1.5
                w = max(words, style.text_width(c.value) / (5 if c.row == HEADER_ROW else 3)
                        + 1.5)
            elif c.column == 1:
                continue
            else:
                w = style.text_width(c.value) + 1.5
            widths[c.column] = max(widths[c.column], w)
    for j, col in enumerate(COLUMNS, start=FIRST_COL):
        decimals = len(col.number_format.split(".")[1].split(";")[0]) \
            if "." in col.number_format else 0
        widths[j] = max(widths[j], 6 + decimals + 1.5)
    for j, w in widths.items():
        ws.column_dimensions[get_column_letter(j)].width = round(min(w, 44), 1)
    ws.row_dimensions[HEADER_ROW].height = 5 * style.LINE_PT + 4
    _wrap_labels(ws)
    ws.row_dimensions[STATS_HEADER_ROW].height = 3 * style.LINE_PT + 4


def _chart(ws, first: int, last: int, anchor: str):
    chart = ScatterChart()
    chart.style = 13
    mx = FIRST_COL + [c.key for c in COLUMNS].index("apogee_meas")
    py = FIRST_COL + [c.key for c in COLUMNS].index("apogee")
    pts = charts.dots(ws, mx, py, first, last, "Launches", 7)
    line = Series(Reference(ws, min_col=STATS_FIRST_COL + 1, min_row=LINE_ROWS[0],
                            max_row=LINE_ROWS[1]),
                  Reference(ws, min_col=STATS_FIRST_COL, min_row=LINE_ROWS[0],
                            max_row=LINE_ROWS[1]), title="y = x")
    line.marker.symbol = "none"
    chart.series += [pts, line]
    charts._finish(chart, CHART_TITLE, CHART_AXES[0], CHART_AXES[1])
    chart.legend.position = "r"
    chart.legend.txPr = charts._text(10)
    for axis in (chart.x_axis, chart.y_axis):
        axis.scaling.min, axis.scaling.max = CHART_AXIS_M
        axis.majorUnit = 10
    chart.height, chart.width = 11, 16
    ws.add_chart(chart, anchor)


def reference_values(p: Inputs, cd: float | None = None) -> dict[str, float]:
    """What the Flights sheet must show, by cell address, from ``rocketsheet flights``'s own
    computation (model ``numerical``, the sheet's default f = 0)."""
    from ..fieldlog import read_field_log
    from ..model.flights import FlightModel, compare
    cmp = compare(FlightModel(p), p.drag_coefficient if cd is None else cd)
    rows = launch_rows(read_field_log())
    out: dict[str, float] = {}
    for n, _ in enumerate(rows):
        r = HEADER_ROW + 1 + n
        for key, quantity in (("apogee", "apogee_m"), ("vb", "max_speed_mps"),
                              ("time", "apogee_time_s")):
            out[f"{column_letter(key)}{r}"] = float(cmp.predicted[quantity][n])
        out[f"{column_letter('res_apogee')}{r}"] = float(cmp.residuals("apogee_m")[n])
        out[f"{column_letter('res_speed')}{r}"] = float(cmp.residuals("max_speed_mps")[n])
    for quantity, *_ in STAT_QUANTITIES:
        st = cmp.stats[quantity]
        for attr, _h, _f in STATS:
            out[stat_ref(quantity, attr)] = float(getattr(st, attr))
    return out
