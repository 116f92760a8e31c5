"""The Flights sheet: the model against the launches of Table 1, live.

Per launch: the measured values of Table 1 (blue, as on the Field Log sheet), whether the
launch is used (blue, 1 or 0) and what Table 1 notes about it, the Fehskens-Malewicki closed
form on that launch's own launch mass and thrust time (one row of formulas), the residuals
(predicted - measured), and their statistics over the launches used. The sheet's Cd and the
share f of the propellant counted as burned while thrusting are blue inputs: f = 0 is the
numerical method's physics solved exactly (what `rocketsheet flights` computes by default),
f = 0.5 the appendix's m = mo - mp/2 (`rocketsheet flights --model fm`).

The fits of :mod:`rocketsheet.model.fits`, live (:class:`Fits` and :func:`write_fits`; the
model computes the same numbers its own way): the Cd (the impulse kept) and the impulse (the Cd
kept) that minimise the RMS apogee residual over the launches used, each cross-validated
leave-one-out (a column per launch: the fit without it, its prediction and residual); the
residual study (the Cd refitted with the launch mass, then the thrust time, held at the mean).
A chart of predicted against measured apogee with y = x.

**The fits** are columns of steps, each step a cell: for a Cd, Gauss-Newton,
x <- x - SUM(w r A')/SUM(w A'^2); for the impulse, Newton, x <- x - SUM(w r A')/SUM(w (A'^2 +
r A'')) (its apogee curves too much for Gauss-Newton to settle in a few steps); each sum a
SUMPRODUCT of the closed form over the launches, A' and A'' by central differences, w = 1 for
a launch used, r = A(x) - measured.

**Leave-one-out, linearised.** Each launch's row holds its residual r at the fit and
D = A(x+h) - A(x-h) = 2h A'. Without the launch, one Gauss-Newton step from the fit,
dx = -2h (SUM(w r D) - r D)/(SUM(w D^2) - D^2), and the launch's residual predicted
linearly, r + A' dx: at the minimum r/(1 - h_ii), the PRESS residual, exact for a model linear
in x. `rocketsheet flights` refits without each launch as well; on Table 1's flights the two
RMS agree within 1e-4 m. (Refitting on the sheet costs 26 times the closed forms of a fit.)

The closed form reads helper columns that do not depend on the fitted value: with D = F - m g,
beta = tb/m SQRT(D) and delta = D/(mb g), A(k) = m/k LN(COSH(beta SQRT(k))) + mb/(2k)
LN(1 + delta TANH(beta SQRT(k))^2), k = 1/2 rho Cd A.

The layout is data, here: the inputs, the blocks, the table columns and the statistics are
defined once and read by the builder below, by :func:`reference_values`,
:func:`fit_reference_values` and the tests.
"""

from __future__ import annotations

from dataclasses import dataclass

from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Alignment
from openpyxl.utils import get_column_letter
from openpyxl.workbook.defined_name import DefinedName

from ..model.params import Inputs
from . import charts, layout, style

TITLE = layout.FLIGHTS_TITLE
#: the chart's title and axis titles (words the print test looks for on one page)
CHART_TITLE = "Predicted against measured apogee"
CHART_AXES = ("Measured apogee, m", "Predicted apogee, m")
RIGHT = Alignment(horizontal="right")
CENTER = Alignment(horizontal="center")
WRAP = Alignment(wrap_text=True, vertical="top")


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
    measured: bool = False        #: given data (blue, or a formula over it), not programmed
    source: str | None = None     #: Field Log value copied (blue): a fieldlog.COLUMNS key,
    #: or "sequence" / "rocket_id" / "used" / "note"



COLUMNS = (
    FlightColumn("launch", "Launch", "", "0", True, "sequence"),
    FlightColumn("rocket", "Rocket ID", "", "General", True, "rocket_id"),
    FlightColumn("used", "Used in the statistics and fits (1/0)", "", "0", True, "used"),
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
                 '=IF(ISNUMBER({time_meas}),{time}-{time_meas},"n/a")', "+0.00;-0.00"),
    FlightColumn("loo_cd", "Cd without this launch (one Gauss-Newton step)", "fit:loo:cd",
                 "0.0000"),
    FlightColumn("loo_cd_res", "Leave-one-out residual, Cd fit, linearised (m)",
                 "fit:loo_res:cd", "+0.00;-0.00"),
    FlightColumn("loo_imp", "Impulse without this launch (one step, N-s)", "fit:loo:impulse",
                 "0.000"),
    FlightColumn("loo_imp_res", "Leave-one-out residual, impulse fit, linearised (m)",
                 "fit:loo_res:impulse", "+0.00;-0.00"),
    FlightColumn("note", "Table 1's note", "", "General", True, "note"),
    # an empty column before the hidden helpers: LibreOffice prints a hidden column's "###"
    # at the edge of the print range when the helpers follow the last printed column
    FlightColumn("gap", "", "", "General", True, "gap"),
    # helpers of the fits: grouped and collapsed, last
    # what the fits' closed form needs of each launch, whatever the Cd
    FlightColumn("d", "Excess thrust D = F - m g (N)", "={thrust}-{m}*{g}", "0.0000"),
    FlightColumn("beta", "tb/m SQRT(D): the closed form's TANH argument is beta SQRT(k)",
                 "={bt}/{m}*SQRT({d})", "0.00000"),
    FlightColumn("delta", "D/(mb g)", "={d}/({mb}*{g})", "0.00000"),
    FlightColumn("mg", "m g (N)", "={m}*{g}", "0.0000"),
    FlightColumn("gamma", "tb/m (s/kg)", "={bt}/{m}", "0.00000"),
    FlightColumn("inv_bt", "1/tb (1/s)", "=1/{bt}", "0.00000"),
    # each launch at the fits: residual r, and D = A(x + h) - A(x - h) = 2h A'
    FlightColumn("r_cd", "Residual at the fitted Cd (m)", "fit:r:cd", "0.0000"),
    FlightColumn("d_cd", "A(Cd + h) - A(Cd - h) (m)", "fit:d:cd", "0.000000"),
    FlightColumn("r_imp", "Residual at the fitted impulse (m)", "fit:r:impulse", "0.0000"),
    FlightColumn("d_imp", "A(I + h) - A(I - h) (m)", "fit:d:impulse", "0.000000"),
)
#: The first helper column: it and the columns after it are grouped and collapsed.
FIRST_HELPER = "d"
HELPER_COLUMNS = tuple(c.key for c in COLUMNS[[c.key for c in COLUMNS].index(FIRST_HELPER):])

#: quantity key of model.flights.QUANTITIES -> (label, predicted, measured, residual column):
#: the statistics weigh each launch by {w}, 1 where it is used (and for the time measured)
STAT_QUANTITIES = (
    ("apogee_m", "Apogee (m)", "apogee", "apogee_meas", "res_apogee"),
    ("max_speed_mps", "Max speed (m/s)", "vb", "speed_meas", "res_speed"),
    ("apogee_time_s", "Time to apogee (s)", "time", "time_meas", "res_time"),
)
STATS_HEADER_ROW = 3
STATS_FIRST_COL = 4   # D
#: (Statistics attribute, header, formula template over the ranges {p} {m} {r}, the weights
#: {w} and the cells {n} {mean} {pbar} {mbar}); SUMPRODUCT takes the "n/a" of a launch
#: without a measured time as 0, and its weight is 0
STATS = (
    ("count", "n", "=SUMPRODUCT({w})"),
    ("mean_residual", "Mean residual", "=SUMPRODUCT({w},{r})/{n}"),
    ("rms_residual", "RMS residual", "=SQRT(SUMPRODUCT({w},{r},{r})/{n})"),
    ("sd_residual", "SD of residuals", "=SQRT((SUMPRODUCT({w},{r},{r})-{n}*{mean}^2)/({n}-1))"),
    ("correlation", "Correlation r (pred, meas)",
     "=(SUMPRODUCT({w},{p},{m})-{n}*{pbar}*{mbar})/SQRT((SUMPRODUCT({w},{p},{p})-{n}*{pbar}^2)"
     "*(SUMPRODUCT({w},{m},{m})-{n}*{mbar}^2))"),
    ("mean_measured", "Mean measured", "=SUMPRODUCT({w},{m})/{n}"),
    ("mean_predicted", "Mean predicted", "=SUMPRODUCT({w},{p})/{n}"),
)
LINE_ROWS = (9, 10)   #: the two points of the y = x line, in D:E
CHART_AXIS_M = (60, 140)  #: both axes of the chart, m (Cd from about 0.7 to 3 stays inside)

#: Rows of the block between the statistics and the table: the fits
#: (:class:`Fits`, below), then the chart, each a page.
FITS_ROW = 16
FITS_LAST_ROW = 38
CHART_ROW = FITS_LAST_ROW + 3     #: a row of margin above it, on the page of the chart
CHART_ROWS = 25

HEADER_ROW = CHART_ROW + CHART_ROWS + 1
FIRST_COL = 1


_LETTERS = {c.key: get_column_letter(FIRST_COL + j) for j, c in enumerate(COLUMNS)}


def column_letter(key: str) -> str:
    return _LETTERS[key]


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


def _abs(ref: str) -> str:
    import re
    col, row = re.match(r"([A-Z]+)(\d+)", ref).groups()
    return f"${col}${row}"


_NAMED: dict[str, str] = {}     #: {key} of a template -> an absolute address (filled once)


def _fill(template: str, row: int) -> str:
    import re
    if not _NAMED:
        _NAMED.update({c.key: _abs(c.ref) for c in INPUTS}, **HELD)

    def sub(m):
        key = m.group(1)
        if key.startswith("stat:"):
            return _abs(stat_ref(*key[5:].split(":")))
        return _NAMED.get(key) or f"{column_letter(key)}{row}"
    return re.sub(r"\{([\w:]+)\}", sub, template)


def build_flights(wb, p: Inputs, student: bool = False):
    """Add the Flights sheet; ``p`` gives the rocket's inputs (Figure 23's by default).

    Styles and print setup of :mod:`rocketsheet.sheets.style`: inputs and Table 1's data blue
    on a pale blue boxed fill. Three print ranges: the inputs and statistics (a page), then
    the fits (a page); the table (its header row and Launch column on every page); the chart."""
    from ..model.fieldlog import read_field_log
    from ..model.flights import field_flights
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
    ws["A14"] = ("Statistics and fits over the launches with 1 in the table's Used column "
                 "(type 0 to leave one out); its last column gives Table 1's notes.")
    rows = launch_rows(read_field_log())
    field = field_flights()
    notes = dict(zip(field.sequences, field.notes))
    first, last = HEADER_ROW + 1, HEADER_ROW + len(rows)
    fits = Fits(first, last)
    for j, col in enumerate(COLUMNS):
        if col.header:
            style.style_header(ws.cell(HEADER_ROW, FIRST_COL + j, col.header))
    helpers = set(HELPER_COLUMNS)
    for n, (_log_row, ln) in enumerate(rows):
        r = first + n
        for j, col in enumerate(COLUMNS):
            cell = ws.cell(r, FIRST_COL + j)
            shown = col.key not in helpers     # hidden helpers keep the default style
            if shown:
                cell.alignment = CENTER if col.key in ("launch", "rocket", "used") else RIGHT
            if col.source == "gap":
                continue
            if col.source == "note":
                cell.value = notes[ln.sequence] or None
                cell.alignment = WRAP
            elif col.source:
                cell.value = (ln.sequence if col.source == "sequence" else ln.rocket_id
                              if col.source == "rocket_id" else 1 if col.source == "used"
                              else ln.values[col.source])
                style.style_input(cell)
            elif student and not col.measured:
                if shown:
                    style.style_student(cell)
            elif col.formula.startswith("fit:"):
                cell.value = fits.column_formula(col.formula, r)
            else:
                cell.value = _fill(col.formula, r)
            if shown:
                cell.number_format = col.number_format
    _write_statistics(wb, ws, first, last, student)
    write_fits(ws, fits, student)
    ws.freeze_panes = ws.cell(first, 3)
    _widths(ws)
    helpers = [column_letter(k) for k in HELPER_COLUMNS]
    ws.column_dimensions.group(helpers[0], helpers[-1], hidden=True, outline_level=1)
    last_col = FIRST_COL + len(COLUMNS) - len(HELPER_COLUMNS) - 2   # the gap, the helpers
    _print(ws, first, last, last_col)
    return ws


def _write_statistics(wb, ws, first: int, last: int, student: bool) -> None:
    ws.cell(STATS_HEADER_ROW, STATS_FIRST_COL, "STATISTICS").font = style.BOLD
    for s, (_attr, head, _f) in enumerate(STATS, start=1):
        style.style_header(ws.cell(STATS_HEADER_ROW, STATS_FIRST_COL + s, head))
    def col(key):
        return f"${column_letter(key)}${first}:${column_letter(key)}${last}"
    for quantity, label, pk, mk, rk in STAT_QUANTITIES:
        rng = {"p": col(pk), "m": col(mk), "r": col(rk)}
        rng["w"] = f"({col('used')}=1)*" + (f"({col('coast_meas')}>0)"
                                            if quantity == "apogee_time_s" else "1")
        ref = stat_ref(quantity, "count")
        ws.cell(int(ref[1:]), STATS_FIRST_COL, label).font = style.BOLD
        rng.update(n=_abs(ref), mean=_abs(stat_ref(quantity, "mean_residual")),
                   pbar=_abs(stat_ref(quantity, "mean_predicted")),
                   mbar=_abs(stat_ref(quantity, "mean_measured")))
        for attr, _h, template in STATS:
            ref = stat_ref(quantity, attr)
            cell = ws[ref]
            cell.number_format = "0" if attr == "count" else "0.000"
            if student:
                style.style_student(cell)
            else:
                cell.value = template.format(**rng)
            name = stat_name(quantity, attr)
            wb.defined_names[name] = DefinedName(name, attr_text=f"'{TITLE}'!{_abs(ref)}")
    meas = f"${column_letter('apogee_meas')}${first}:${column_letter('apogee_meas')}${last}"
    pred = f"${column_letter('apogee')}${first}:${column_letter('apogee')}${last}"
    ws.cell(LINE_ROWS[0] - 1, STATS_FIRST_COL, "Line y = x (chart), m").font = style.BOLD
    for r, func, pad in ((LINE_ROWS[0], "MIN", "-2"), (LINE_ROWS[1], "MAX", "+2")):
        for col in (STATS_FIRST_COL, STATS_FIRST_COL + 1):
            ws.cell(r, col, f"={func}({meas},{pred}){pad}").number_format = "0.0"


#: The first print range's last column: the inputs, statistics and fits fit one page width.
BLOCK_LAST_COL = STATS_FIRST_COL + len(STATS)


def _print(ws, first: int, last: int, last_col: int) -> None:
    """Two print ranges. The inputs and statistics, the fits, and the chart: a page each, one
    page wide. The table: its Launch column and header row on every page (the ranges are
    separate so that no page of the first repeats the Launch column)."""
    from openpyxl.worksheet.pagebreak import Break
    block = f"A1:{get_column_letter(BLOCK_LAST_COL)}{HEADER_ROW - 2}"
    table = f"A{HEADER_ROW}:{get_column_letter(last_col)}{last}"
    style.print_setup(ws, BLOCK_LAST_COL, print_area=block,
                      title_rows=f"{HEADER_ROW}:{HEADER_ROW}", title_cols="A:A")
    for row in (FITS_ROW, CHART_ROW - 1):
        ws.row_breaks.append(Break(id=row - 1))
    notes = [(f"A{r}", ws[f"A{r}"].value) for r in (1, 2, 13, 14, *NOTE_ROWS)]
    style.fit_notes(ws, notes, BLOCK_LAST_COL)
    for r in TITLE_ROWS:
        style.fit_notes(ws, [(f"A{r}", ws[f"A{r}"].value)], BLOCK_LAST_COL)
        ws[f"A{r}"].font = style.BOLD
    ws["A1"].font = style.TITLE
    _chart(ws, first, last, f"A{CHART_ROW}")
    ws.print_area = [block, table]


#: width of column A (input labels, launch numbers), Excel units
LABEL_WIDTH = 22.0
#: widths of the table's note column and of the fit blocks' header cells, Excel units
NOTE_WIDTH = 30.0


def _wrap_labels(ws) -> None:
    labels = [(f"A{c.ref[1:]}", c.label) for c in INPUTS] + \
        [(f"A{r}", FIT_LABELS[k]) for k, r in FIT_ROWS.items()]
    for ref, text in labels:
        cell = ws[ref]
        if style.text_width(text) > LABEL_WIDTH - 1:
            cell.alignment = Alignment(wrap_text=True, vertical="top")
            lines = -(-style.text_width(text) // (LABEL_WIDTH - 1))
            ws.row_dimensions[cell.row].height = lines * style.LINE_PT


def _widths(ws) -> None:
    """Columns wide enough for their labels and numbers; headers wrap (at most 5 lines in
    the table, 4 in the blocks above)."""
    widths = {j: 6.0 for j in range(1, FIRST_COL + len(COLUMNS))}
    widths[1] = LABEL_WIDTH            # longer input labels wrap (the statistics fit page 1)
    widths[2] = max(len(c.number_format) + 3.5 for c in INPUTS)   # e.g. 0.0012345 and room
    heads = {STATS_HEADER_ROW: 3, **{r: 4 for r in HEADER_ROWS}, HEADER_ROW: 5}
    for row in ws.iter_rows(min_row=STATS_HEADER_ROW, max_row=HEADER_ROW,
                            max_col=FIRST_COL + len(COLUMNS) - 1):
        for c in row:
            if not isinstance(c.value, str) or c.value.startswith("=") or c.column == 1:
                continue
            if c.row in heads:
                words = max(style.text_width(w) for w in c.value.split()) + 1.5
                w = max(words, style.text_width(c.value) / heads[c.row] + 1.5)
            elif c.row <= LINE_ROWS[1] + 1:
                w = style.text_width(c.value) + 1.5
            else:
                continue
            widths[c.column] = max(widths[c.column], w)
    for j, col in enumerate(COLUMNS, start=FIRST_COL):
        decimals = len(col.number_format.split(".")[1].split(";")[0]) \
            if "." in col.number_format else 0
        widths[j] = max(widths[j], 6 + decimals + 1.5)
    widths[FIRST_COL + [c.key for c in COLUMNS].index("note")] = NOTE_WIDTH
    for j, w in widths.items():
        ws.column_dimensions[get_column_letter(j)].width = round(min(w, 44), 1)
    for row, lines in heads.items():
        ws.row_dimensions[row].height = lines * style.LINE_PT + 4
    _wrap_labels(ws)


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
    computation (model ``numerical``, the sheet's default f = 0, every launch used): the
    predictions, residuals and statistics, to rounding."""
    from ..model.flights import FlightModel, compare, field_flights
    field = field_flights()
    cmp = compare(FlightModel(p), p.drag_coefficient if cd is None else cd, field)
    out: dict[str, float] = {}
    first = HEADER_ROW + 1
    for n in range(len(field.launches)):
        r = first + n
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


# ------------------------------------------------------------------------------------------
# The fits block

FIT_HEADER_ROW = FITS_ROW + 1
FIT_ROWS = {"cd": FITS_ROW + 2, "impulse": FITS_ROW + 3}
#: (key, header, number format) of the fit table's columns, from B
FIT_COLUMNS = (("cd", "Cd", "0.0000"), ("impulse", "Impulse (N-s)", "0.000"),
               ("n", "Launches used", "0"), ("rms", "RMS residual, in sample (m)", "0.000"),
               ("loo", "RMS residual, leave-one-out, linearised (m)", "0.000"),
               ("mean", "Mean residual (m)", "+0.000;-0.000"))
FIT_LABELS = {"cd": "Effective Cd (the impulse above kept)",
              "impulse": "Impulse (the Cd above kept)"}
MEANING_ROWS = {"cd": FITS_ROW + 4, "impulse": FITS_ROW + 5, "loo": FITS_ROW + 6}
STUDY_ROW = FITS_ROW + 8
STUDY_HEADER_ROW = STUDY_ROW + 1
STUDY_ROWS = {"launch_mass_kg": STUDY_ROW + 2, "thrust_time_s": STUDY_ROW + 3}
STUDY_COLUMNS = (("mean", "Mean over the launches used", "0.000"),
                 ("measured", "Measured slope, least squares (m per unit)", "+0.00;-0.00"),
                 ("model", "The model's d(apogee)/d(input), mean launch, Cd fitted",
                  "+0.00;-0.00"),
                 ("own", "RMS, each launch's own value (m)", "0.000"),
                 ("held", "RMS, the input held at the mean, Cd refitted (m)", "0.000"),
                 ("cd_held", "That Cd", "0.0000"), ("verdict", "Each launch's own value", "@"))
STUDY_LABELS = {"launch_mass_kg": "Launch mass (kg)", "thrust_time_s": "Thrust time (s)"}
STUDY_NOTE_ROW = STUDY_ROW + 4
ITER_ROW = STUDY_ROW + 6
ITER_HEADER_ROW = ITER_ROW + 1
#: the fits' columns of steps, from B: (key, header)
ITER_COLUMNS = (("cd", "Cd fit"), ("impulse", "Impulse fit (N-s)"),
                ("launch_mass_kg", "Cd, launch mass held at the mean"),
                ("thrust_time_s", "Cd, thrust time held at the mean"))
#: steps of each fit from its start: Gauss-Newton for a Cd (from the sheet's Cd, or for the
#: residual study's from the fitted Cd, a few thousandths away), Newton for the impulse
STEPS = {"cd": 5, "impulse": 4, "launch_mass_kg": 2, "thrust_time_s": 2}
FIT_STEPS = max(STEPS.values())
#: central-difference steps of A' (Cd, N*s: the model's LINEARISED_STEP) and of the model's
#: slope (relative)
STEP_CD, STEP_IMPULSE, STEP_INPUT = "1E-4", "1E-3", "1E-4"
assert ITER_HEADER_ROW + 1 + FIT_STEPS <= FITS_LAST_ROW

#: At the fits, beside their steps: for the Cd fit SQRT(k) and k at Cd, Cd + h and Cd - h (the
#: table's closed forms read them), and each fit's SUM(w r D) and SUM(w D^2) (its
#: leave-one-out steps read them): (key, header), from column G
AT_FIT_COLUMNS = (("label", "At the fit"), ("sqrt_k", "SQRT(k)"), ("k", "k (kg/m)"),
                  ("s_rd", "SUM(w r D)"), ("s_dd", "SUM(w D^2)"))
AT_FIT_ROWS = {"cd": ITER_HEADER_ROW + 1, "cd_up": ITER_HEADER_ROW + 2,
               "cd_down": ITER_HEADER_ROW + 3, "impulse": ITER_HEADER_ROW + 4}
AT_FIT_LABELS = {"cd": "Cd", "cd_up": "Cd + h", "cd_down": "Cd - h", "impulse": "Impulse"}
AT_FIT_COL = 7


def at_fit_ref(row: str, key: str) -> str:
    col = AT_FIT_COL + [k for k, _ in AT_FIT_COLUMNS].index(key)
    return f"${get_column_letter(col)}${AT_FIT_ROWS[row]}"


#: Cells that are zero at a converged fit up to rounding (its gradient SUM(w r D), 26 terms of
#: some hundreds each): two engines agree on them to about 1e-12 absolute, not relatively
ZERO_AT_FIT = tuple(at_fit_ref(row, "s_rd").replace("$", "") for row in ("cd", "impulse"))
#: the absolute difference allowed on them between engines (m^2 per unit of the fitted value)
ZERO_AT_FIT_TOLERANCE = 1e-9


#: the rows of this block that hold a title (bold), a note (wrapped) or a table header
TITLE_ROWS = (FITS_ROW, STUDY_ROW, ITER_ROW)
NOTE_ROWS = (*MEANING_ROWS.values(), STUDY_NOTE_ROW)
HEADER_ROWS = (FIT_HEADER_ROW, STUDY_HEADER_ROW, ITER_HEADER_ROW)


def fit_ref(fit: str, key: str) -> str:
    """Address of a cell of the fit table, e.g. fit_ref("cd", "loo")."""
    return f"{get_column_letter(2 + [k for k, _, _ in FIT_COLUMNS].index(key))}{FIT_ROWS[fit]}"


def study_ref(key: str, column: str) -> str:
    col = 2 + [k for k, _, _ in STUDY_COLUMNS].index(column)
    return f"{get_column_letter(col)}{STUDY_ROWS[key]}"


def iteration_ref(fit: str, step: int) -> str:
    """Address of step ``step`` (0 = the start) of one fit."""
    col = 2 + [k for k, _ in ITER_COLUMNS].index(fit)
    return f"{get_column_letter(col)}{ITER_HEADER_ROW + 1 + step}"


#: the means the residual study holds an input at, for the table's helper columns
HELD = {"held_mass": _abs(study_ref("launch_mass_kg", "mean")),
        "held_bt": _abs(study_ref("thrust_time_s", "mean"))}



class Fits:
    """Formula text of the fits, over the table's rows ``first``..``last``."""

    def __init__(self, first: int, last: int):
        self.first, self.last = first, last
        self.i = {c.key: _abs(c.ref) for c in INPUTS}

    def col(self, key: str) -> str:
        c = column_letter(key)
        return f"${c}${self.first}:${c}${self.last}"

    @property
    def w(self) -> str:
        """The weights: 1 where a launch is used."""
        return f"({self.col('used')}=1)*1"

    @property
    def n(self) -> str:
        return f"SUMPRODUCT({self.w})"

    def _k(self, cd: str) -> str:
        return f"(0.5*{self.i['rho']}*{self.i['area']}*({cd}))"

    def array_apogee(self, fit: str, x: str, variant: str = "own") -> str:
        """The closed form over the launches at ``x``: the Cd (with the launch mass or the
        thrust time held at the mean for the residual study's), or the impulse."""
        if fit == "impulse":
            m, mb, bt, mg, gamma = (self.col(c) for c in ("m", "mb", "bt", "mg", "gamma"))
            k, g = self.i["k"], self.i["g"]
            d = f"(({x})/{bt}-{mg})"
            u = f"{gamma}*SQRT({k}*{d})"
            return f"({m}/{k}*LN(COSH({u}))+{mb}/(2*{k})*LN(1+{d}*TANH({u})^2/({mb}*{g})))"
        i = self.i
        m, mb, beta, delta = (self.col(c) for c in ("m", "mb", "beta", "delta"))
        if variant == "launch_mass_kg":           # m and mb of the mean launch mass
            mo = HELD["held_mass"]
            m, mb = f"({mo}-{i['f']}*{i['mp']})", f"({mo}-{i['mp']})"
            d = f"({self.col('thrust')}-{m}*{i['g']})"
            beta, delta = f"{self.col('bt')}/{m}*SQRT({d})", f"{d}/({mb}*{i['g']})"
        elif variant == "thrust_time_s":          # the thrust I/tb of the mean thrust time
            tb = HELD["held_bt"]
            d = f"({i['impulse']}/{tb}-{m}*{i['g']})"
            beta, delta = f"{tb}/{m}*SQRT({d})", f"{d}/({mb}*{i['g']})"
        k = self._k(x)
        return (f"({m}/{k}*LN(COSH({beta}*SQRT({k})))+{mb}/(2*{k})*LN(1+{delta}*TANH({beta}*"
                f"SQRT({k}))^2))")

    def one_apogee(self, fit: str, x: str, row: int) -> str:
        """One launch's closed form (its ``row``) at ``x``."""
        c = {k: f"{column_letter(k)}{row}" for k in
             ("m", "mb", "beta", "delta", "mg", "gamma", "inv_bt")}
        if fit == "impulse":
            k, g = self.i["k"], self.i["g"]
            d = f"(({x})*{c['inv_bt']}-{c['mg']})"
            u = f"{c['gamma']}*SQRT({k}*{d})"
            return (f"({c['m']}/{k}*LN(COSH({u}))+{c['mb']}/(2*{k})*LN(1+{d}*TANH({u})^2/"
                    f"({c['mb']}*{g})))")
        k = self._k(x)
        return (f"({c['m']}/{k}*LN(COSH({c['beta']}*SQRT({k})))+{c['mb']}/(2*{k})*LN(1+"
                f"{c['delta']}*TANH({c['beta']}*SQRT({k}))^2))")

    def iteration(self, fit: str, k: int) -> str:
        """Step ``k`` >= 1 of a fit, from step k - 1 (x): D = A(x+h) - A(x-h) = 2h A' and
        S = A(x+h) - 2 A(x) + A(x-h) = h^2 A'' over the launches; Gauss-Newton
        x - 2h SUM(w r D)/SUM(w D^2), or for the impulse Newton x - 2h SUM(w r D)/
        SUM(w (D^2 + 4 r S)); clamped to [x/2, 2x], so that a start far from the minimum
        cannot jump past 0."""
        x = iteration_ref(fit, k - 1)
        kind = "impulse" if fit == "impulse" else "cd"
        variant = fit if fit in STUDY_ROWS else "own"
        h = STEP_IMPULSE if kind == "impulse" else STEP_CD
        a0 = self.array_apogee(kind, x, variant)
        up = self.array_apogee(kind, f"{x}+{h}", variant)
        down = self.array_apogee(kind, f"{x}-{h}", variant)
        r, d = f"({a0}-{self.col('apogee_meas')})", f"({up}-{down})"
        curve = f"+4*{r}*({up}-2*{a0}+{down})" if kind == "impulse" else ""
        return (f"=MEDIAN({x}/2,{x}-2*{h}*SUMPRODUCT({self.w}*{r}*{d})/SUMPRODUCT({self.w}*"
                f"({d}^2{curve})),2*{x})")

    def column_formula(self, marker: str, row: int) -> str:
        """A cell of the table's fit columns (the markers of sheets.flights.COLUMNS):
        ``fit:r:FIT`` and ``fit:d:FIT`` (this launch's residual and A(x+h) - A(x-h) at the
        fit), ``fit:loo:FIT`` (one Gauss-Newton step from the fit without this launch) and
        ``fit:loo_res:FIT`` (its residual, predicted linearly)."""
        _, what, fit = marker.split(":")
        x = _abs(fit_ref(fit, fit))
        h = STEP_IMPULSE if fit == "impulse" else STEP_CD
        short = "cd" if fit == "cd" else "imp"
        used = f"{column_letter('used')}{row}"
        r, d = (f"{column_letter(f'{c}_{short}')}{row}" for c in ("r", "d"))
        if what in ("r", "d") and fit == "cd":      # at the SQRT(k) and k of the cells above
            def a(at):
                c = {k: f"{column_letter(k)}{row}" for k in ("m", "mb", "beta", "delta")}
                sk, k = at_fit_ref(at, "sqrt_k"), at_fit_ref(at, "k")
                return (f"({c['m']}*LN(COSH({c['beta']}*{sk}))+{c['mb']}/2*LN(1+{c['delta']}*"
                        f"TANH({c['beta']}*{sk})^2))/{k}")
            if what == "r":
                return f"={a('cd')}-{column_letter('apogee_meas')}{row}"
            return f"={a('cd_up')}-{a('cd_down')}"
        if what == "r":
            return f"={self.one_apogee(fit, x, row)}-{column_letter('apogee_meas')}{row}"
        if what == "d":
            up, down = (self.one_apogee(fit, f"{x}{sign}{h}", row) for sign in "+-")
            return f"={up}-{down}"
        s_rd, s_dd = at_fit_ref(fit, "s_rd"), at_fit_ref(fit, "s_dd")
        dx = f"(-2*{h}*({s_rd}-{r}*{d})/({s_dd}-{d}^2))"
        if what == "loo":
            return f'=IF({used}=1,{x}+{dx},"n/a")'
        if what == "loo_res":
            y = f"{column_letter(f'loo_{short}')}{row}"
            return f'=IF({used}=1,{r}+{d}/(2*{h})*({y}-{x}),"n/a")'
        raise ValueError(marker)


def _write_at_fit(ws, f: Fits, student: bool) -> None:
    for j, (_k, head) in enumerate(AT_FIT_COLUMNS):
        style.style_header(ws.cell(ITER_HEADER_ROW, AT_FIT_COL + j, head))
    cd = _abs(fit_ref("cd", "cd"))
    xs = {"cd": cd, "cd_up": f"{cd}+{STEP_CD}", "cd_down": f"{cd}-{STEP_CD}"}
    for row, label in AT_FIT_LABELS.items():
        ws.cell(AT_FIT_ROWS[row], AT_FIT_COL, label)
        values = {}
        if row in xs:
            values = {"sqrt_k": f"=SQRT({f._k(xs[row])})", "k": f"={f._k(xs[row])}"}
        if row in ("cd", "impulse"):
            short = "cd" if row == "cd" else "imp"
            rs, ds = f.col(f"r_{short}"), f.col(f"d_{short}")
            values.update(s_rd=f"=SUMPRODUCT({f.w},{rs},{ds})",
                          s_dd=f"=SUMPRODUCT({f.w},{ds},{ds})")
        for key, text in values.items():
            cell = ws[at_fit_ref(row, key).replace("$", "")]
            cell.number_format = "0.0000000" if key in ("sqrt_k", "k") else "0.000000"
            if student:
                style.style_student(cell)
            else:
                cell.value = text


def write_fits(ws, f: Fits, student: bool) -> None:
    """The fit table, what it means, the residual study and the fits' steps."""
    from ..model.fits import MEANING
    bold = style.BOLD
    ws.cell(FITS_ROW, 1, "WHAT THE FLIGHTS SAY: two fits over the launches used, each "
                            "cross-validated leave-one-out").font = bold
    style.style_header(ws.cell(FIT_HEADER_ROW, 1, "Fit"))
    for j, (_k, head, _fmt) in enumerate(FIT_COLUMNS, start=2):
        style.style_header(ws.cell(FIT_HEADER_ROW, j, head))
    last_step = {fit: _abs(iteration_ref(fit, _steps(fit))) for fit, _ in ITER_COLUMNS}
    for fit, row in FIT_ROWS.items():
        ws.cell(row, 1, FIT_LABELS[fit])
        short = "cd" if fit == "cd" else "imp"
        r = f.col(f"r_{short}")
        formulas = {"cd": f"={last_step['cd']}" if fit == "cd" else f"={f.i['cd']}",
                    "impulse": f"={last_step['impulse']}" if fit == "impulse"
                    else f"={f.i['impulse']}",
                    "n": f"={f.n}", "rms": f"=SQRT(SUMPRODUCT({f.w},{r}^2)/{f.n})",
                    "loo": f"=SQRT(SUMPRODUCT({f.w},{f.col(f'loo_{short}_res')},"
                           f"{f.col(f'loo_{short}_res')})/{f.n})",
                    "mean": f"=SUMPRODUCT({f.w},{r})/{f.n}"}
        _cells(ws, row, FIT_COLUMNS, formulas, student)
    for key, row in MEANING_ROWS.items():
        lead = {"cd": "The fitted Cd is ", "impulse": "The impulse fit: ", "loo": ""}[key]
        text = lead + MEANING[key]
        ws.cell(row, 1, text[:1].upper() + text[1:])
    ws.cell(STUDY_ROW, 1, "RESIDUAL STUDY: which inputs of a launch help the fit").font = bold
    style.style_header(ws.cell(STUDY_HEADER_ROW, 1, "Input"))
    for j, (_k, head, _fmt) in enumerate(STUDY_COLUMNS, start=2):
        style.style_header(ws.cell(STUDY_HEADER_ROW, j, head))
    i = f.i
    cd = _abs(fit_ref("cd", "cd"))
    for key, row in STUDY_ROWS.items():
        ws.cell(row, 1, STUDY_LABELS[key])
        x = f.col("mass" if key == "launch_mass_kg" else "bt")
        mean = _abs(study_ref(key, "mean"))
        y = f.col("apogee_meas")
        ybar = f"SUMPRODUCT({f.w},{y})/{f.n}"
        at = {"launch_mass_kg": HELD["held_mass"], "thrust_time_s": HELD["held_bt"]}

        def mean_launch(shift: str) -> str:
            mo = f"({mean}{shift})" if key == "launch_mass_kg" else at["launch_mass_kg"]
            tb = f"({mean}{shift})" if key == "thrust_time_s" else at["thrust_time_s"]
            m, mb = f"({mo}-{i['f']}*{i['mp']})", f"({mo}-{i['mp']})"
            k = f._k(cd)
            d = f"({i['impulse']}/{tb}-{m}*{i['g']})"
            u = f"{tb}/{m}*SQRT({k}*{d})"
            return (f"({m}/{k}*LN(COSH({u}))+{mb}/(2*{k})*LN(1+{d}*TANH({u})^2/"
                    f"({mb}*{i['g']})))")
        h = f"{STEP_INPUT}*{mean}"
        held = _abs(iteration_ref(key, _steps(key)))
        formulas = {
            "mean": f"=SUMPRODUCT({f.w},{x})/{f.n}",
            "measured": f"=SUMPRODUCT({f.w},{x}-{mean},{y}-{ybar})/"
                        f"SUMPRODUCT({f.w},({x}-{mean})^2)",
            "model": f"=({mean_launch('+' + h)}-{mean_launch('-' + h)})/(2*{h})",
            "own": f"={_abs(fit_ref('cd', 'rms'))}",
            "held": _held_rms(f, held, key),
            "cd_held": f"={held}",
            "verdict": f'=IF({_abs(study_ref(key, "own"))}<{_abs(study_ref(key, "held"))},'
                       f'"improves the fit","worsens the fit")'}
        _cells(ws, row, STUDY_COLUMNS, formulas, student)
    ws.cell(STUDY_NOTE_ROW, 1, "Held at the mean: every launch given the mean launch mass (or "
                               "thrust time) of the launches used, and Cd refitted. Where that "
                               "RMS is the smaller, the launches' own values make the fit worse.")
    ws.cell(ITER_ROW, 1, "THE FITS' STEPS: Cd by Gauss-Newton, x <- x - SUM(w r A')/SUM(w A'^2); "
                         "the impulse by Newton, x <- x - SUM(w r A')/SUM(w (A'^2 + r A'')); "
                         "A' and A'' by central differences, w = 1 for a launch used, r = "
                         "A(x) - measured").font = bold
    style.style_header(ws.cell(ITER_HEADER_ROW, 1, "Step"))
    for j, (_k, head) in enumerate(ITER_COLUMNS, start=2):
        style.style_header(ws.cell(ITER_HEADER_ROW, j, head))
    _write_at_fit(ws, f, student)
    starts = {"cd": f"={i['cd']}", "impulse": f"={i['impulse']}",
              "launch_mass_kg": f"={last_step['cd']}", "thrust_time_s": f"={last_step['cd']}"}
    for k in range(FIT_STEPS + 1):
        ws.cell(ITER_HEADER_ROW + 1 + k, 1, k).alignment = CENTER
        for fit, _h in ITER_COLUMNS:
            if k > _steps(fit):
                continue
            cell = ws[iteration_ref(fit, k)]
            cell.number_format = "0.000" if fit == "impulse" else "0.0000"
            if student:
                style.style_student(cell)
            elif k == 0:
                cell.value = starts[fit]
            else:
                cell.value = f.iteration(fit, k)


def _steps(fit: str) -> int:
    return STEPS[fit]


def _held_rms(f: Fits, cd: str, key: str) -> str:
    """The RMS at the Cd refitted with an input held at the mean."""
    r = f"({f.array_apogee('cd', cd, key)}-{f.col('apogee_meas')})"
    return f"=SQRT(SUMPRODUCT({f.w}*{r}^2)/{f.n})"


def _cells(ws, row: int, columns, formulas: dict, student: bool) -> None:
    for j, (key, _h, fmt) in enumerate(columns, start=2):
        cell = ws.cell(row, j)
        cell.number_format = "General" if fmt == "@" else fmt
        if student:
            style.style_student(cell)
        else:
            cell.value = formulas[key]


def fit_reference_values(p, cd: float | None = None) -> dict[str, float]:
    """What the fits of the Flights sheet must show, by cell address, from
    :mod:`rocketsheet.model.fits` (golden-section search to a bracket of FIT_TOLERANCE: the
    sheet's steps reach the same minimum, so the two agree to about 1e-8 in the fitted value
    and 1e-6 m in a residual)."""
    from ..model.fits import fit_cd, fit_impulse, residual_study
    from ..model.flights import FlightModel, field_flights
    model = FlightModel(p)
    field = field_flights()
    fit = fit_cd(model, field)
    imp = fit_impulse(model, field, p.drag_coefficient if cd is None else cd)
    out: dict[str, float] = {}
    first = HEADER_ROW + 1
    for key, f in (("cd", fit), ("impulse", imp)):
        out[fit_ref(key, key)] = f.cd if key == "cd" else f.impulse_ns
        out[fit_ref(key, "n")] = f.launches_used
        out[fit_ref(key, "rms")] = f.rms_residual_m
        out[fit_ref(key, "loo")] = f.linearised_loo_rms_residual_m
        out[fit_ref(key, "mean")] = f.mean_residual_m
        out[iteration_ref(key, _steps(key))] = f.cd if key == "cd" else f.impulse_ns
        short = "cd" if key == "cd" else "imp"
        for n, o in enumerate(f.left_out):
            out[f"{column_letter('loo_' + short)}{first + n}"] = o.linearised_value
            out[f"{column_letter(f'loo_{short}_res')}{first + n}"] = o.linearised_residual_m
    for e in residual_study(model, field, fit):
        out[study_ref(e.key, "measured")] = e.measured_slope
        out[study_ref(e.key, "model")] = e.model_slope
        out[study_ref(e.key, "own")] = e.rms_own_m
        out[study_ref(e.key, "held")] = e.rms_held_m
        out[study_ref(e.key, "cd_held")] = e.cd_held
        out[iteration_ref(e.key, _steps(e.key))] = e.cd_held
    return out
