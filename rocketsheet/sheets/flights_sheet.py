"""The Flights sheet written into a workbook: the layout of :mod:`rocketsheet.sheets.flights`,
its fits (:mod:`rocketsheet.sheets.flights_fits`), the statistics, the chart and the print
setup."""

from __future__ import annotations

import re

from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Alignment
from openpyxl.utils import get_column_letter
from openpyxl.workbook.defined_name import DefinedName

from ..engine.address import abs_ref
from ..model.params import Inputs
from . import charts, style
from .flights import (CHART_AXES, CHART_AXIS_M, CHART_ROW, COLUMNS, FIRST_COL, FIT_LABELS,
                      FIT_ROWS, FITS_ROW, HEADER_ROW, HEADER_ROWS, HELD, HELPER_COLUMNS, INPUTS,
                      LINE_ROWS, NOTE_ROWS, STAT_QUANTITIES, STATS, STATS_FIRST_COL,
                      STATS_HEADER_ROW, TITLE, TITLE_ROWS, CHART_TITLE, column_letter,
                      launch_rows, stat_name, stat_ref)
from .flights_fits import Fits, write_fits
from .layout import FLIGHTS_HEADING

RIGHT = Alignment(horizontal="right")
CENTER = Alignment(horizontal="center")
WRAP = Alignment(wrap_text=True, vertical="top")


#: {key} of a template -> an absolute address: the inputs, and the means the residual study
#: holds an input at; any other key is a column of the template's own row
_NAMED = {**{c.key: abs_ref(c.ref) for c in INPUTS}, **HELD}



HEADING = FLIGHTS_HEADING

def _fill(template: str, row: int) -> str:
    def sub(m):
        key = m.group(1)
        return _NAMED.get(key) or f"{column_letter(key)}{row}"
    return re.sub(r"\{(\w+)\}", sub, template)


def build_flights(wb, p: Inputs, student: bool = False):
    """Add the Flights sheet; ``p`` gives the rocket's inputs (Figure 23's by default).

    Styles and print setup of :mod:`rocketsheet.sheets.style`: inputs and Table 1's data blue
    on a pale blue boxed fill. Three print ranges: the inputs and statistics (a page), then
    the fits (a page); the table (its header row and Launch column on every page); the chart."""
    from ..model.fieldlog import read_field_log
    from ..model.flights import field_flights
    ws = wb.create_sheet(TITLE)
    ws["A1"] = HEADING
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
        rng.update(n=abs_ref(ref), mean=abs_ref(stat_ref(quantity, "mean_residual")),
                   pbar=abs_ref(stat_ref(quantity, "mean_predicted")),
                   mbar=abs_ref(stat_ref(quantity, "mean_measured")))
        for attr, _h, template in STATS:
            ref = stat_ref(quantity, attr)
            cell = ws[ref]
            cell.number_format = "0" if attr == "count" else "0.000"
            if student:
                style.style_student(cell)
            else:
                cell.value = template.format(**rng)
            name = stat_name(quantity, attr)
            wb.defined_names[name] = DefinedName(name, attr_text=f"'{TITLE}'!{abs_ref(ref)}")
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
