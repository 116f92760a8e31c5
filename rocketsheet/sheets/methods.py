"""The four method sheets (Figures 22-31), written from their layouts.

Each sheet: the figure's labelled inputs and results, its notes, the time-step table where it
has one (header repeated on every printed page), its charts in an area of their own (their
own print range: a page of charts), and a print setup that keeps body type at 9 pt or more.
"""

from __future__ import annotations

import dataclasses
import re

from openpyxl.utils import column_index_from_string, get_column_letter
from openpyxl.workbook.defined_name import DefinedName
from openpyxl.worksheet.datavalidation import DataValidation

from ..engine.address import abs_ref, parse_ref
from ..model.params import Inputs
from . import charts, layout, style
from .schema import Cell, SheetLayout, Table

#: Charts of each sheet with a table: (column key, title, y axis title).
CHARTS = {
    "Numerical": (("height", "Altitude vs. time (Figure 27)", "Apogee, meters"),
                  ("speed", "Speed vs. time (Figure 28)", "Speed, m/s")),
    "Web Numerical": (("alt", "Altitude vs. time (Figure 32)", "Altitude Y, m"),
                      ("speed", "Velocity vs. time (Figure 32)", "Velocity V, m/s")),
}


#: Excel holds at most 1026 manual page breaks in a sheet.
MAX_PAGE_BREAKS = 1000


def fill_template(template: str, names: dict[str, str]) -> str:
    def sub(m: re.Match) -> str:
        key = m.group(1)
        if key not in names:
            raise KeyError(f"formula template names unknown key {key!r}: {template}")
        return names[key]
    return re.sub(r"\{(\w+)\}", sub, template)


def cell_names(sheet: SheetLayout, rows: int = 0, row: int | None = None,
               cutoff: str = "through") -> dict:
    """Template substitutions of a sheet: cell keys, and table columns for row ``row`` with
    its engine-on test for the thrust ``cutoff``."""
    names = {c.key: abs_ref(c.ref) for c in sheet.cells}
    t = sheet.table
    if t is not None:
        last = t.first_row + rows - 1
        for col in t.columns:
            letter = t.col_letter(col.key)
            names[f"{col.key}_col"] = f"${letter}${t.first_row}:${letter}${last}"
            if row is not None:
                names[f"{col.key}_r"] = f"{letter}{row}"
                names[f"{col.key}_p"] = f"{letter}{row - 1}"
        if row is not None:
            names["thrust_on"] = fill_template(layout.THRUST_ON[sheet.cutoff or cutoff], names)
    return names


def _input_value(cell: Cell, p: Inputs, student: bool):
    if cell.param is None:
        return None if student else "Answer key"
    return getattr(p, cell.param)


def _validation_formula(cell: Cell) -> str | None:
    f = {x.name: x for x in dataclasses.fields(Inputs)}.get(cell.param or "")
    if f is None or isinstance(f.default, str):
        return None
    ref = cell.ref
    parts = [f"ISNUMBER({ref})"]
    lo, hi, strict = f.metadata["minimum"], f.metadata["maximum"], f.metadata["strict"]
    if lo is not None:
        parts.append(f"{ref}{'>' if strict else '>='}{lo:g}")
    if hi is not None:
        parts.append(f"{ref}<={hi:g}")
    return f"AND({','.join(parts)})"


def _write_cells(ws, sheet: SheetLayout, p: Inputs, student: bool, rows: int):
    ws["A1"] = sheet.heading
    ws["A1"].font = style.TITLE
    names = cell_names(sheet, rows)
    for ref, text in sheet.notes:
        ws[ref] = text
    for c in sheet.cells:
        ws[c.label_cell()] = c.label
        if c.eq:
            ws[c.eq_ref or f"B{c.row}"] = c.eq
        unit_ref = c.unit_ref or f"{get_column_letter(column_index_from_string(c.column) + 1)}{c.row}"
        if c.unit:
            ws[unit_ref] = c.unit
        target = ws[c.ref]
        target.number_format = c.number_format
        if c.kind == "result":
            target.font = style.BLACK
            if student:
                style.style_student(target)
            else:
                target.value = fill_template(c.formula, names)
        else:
            style.style_input(target)
            target.value = _input_value(c, p, student)
            if c.kind == "text-input":
                target.number_format = "@"
    for c in sheet.cells:
        if c.kind == "input" and (rule := _validation_formula(c)):
            dv = DataValidation(type="custom", formula1=rule, allow_blank=False,
                                showErrorMessage=True, errorTitle="Invalid input",
                                error=f"{c.label}: enter a number ({rule[4:-1]})")
            dv.add(c.ref)
            ws.add_data_validation(dv)


def _write_table(ws, sheet: SheetLayout, rows: int, student: bool, cutoff: str,
                 progress=None):
    t = sheet.table
    letters = [t.col_letter(col.key) for col in t.columns]
    for col, letter in zip(t.columns, letters):
        h = ws[f"{letter}{t.header_row}"]
        h.value = col.header
        style.style_header(h)
    ws.row_dimensions[t.header_row].height = 2 * style.LINE_PT + 4
    step = max(rows // 10, 1)
    for n in range(rows):
        row = t.first_row + n
        names = None if student else cell_names(sheet, rows, row, cutoff)
        for col, letter in zip(t.columns, letters):
            cell = ws[f"{letter}{row}"]
            cell.number_format = col.number_format
            if student:
                style.style_student(cell)
            else:
                cell.value = fill_template(col.first if n == 0 else col.formula, names)
        if progress and n % step == 0 and n:
            progress(f"{sheet.title}: row {n} of {rows}")
    ws.freeze_panes = f"A{t.first_row}"


#: A label column narrows to no less than this (Excel units) to fit a table on one page width.
LABEL_MIN_WIDTH = 14.0


def _widths(ws, sheet: SheetLayout, last_col: int) -> None:
    """Columns wide enough for their labels, units and numbers (notes excluded: they spill
    or wrap); table headers wrap over two lines. A table sheet too wide for one page at the
    smallest print scale narrows its label columns instead (their labels wrap, see
    :func:`_wrap_long_labels`): every page of the table then holds its time column."""
    widths = {i: 6.0 for i in range(1, last_col + 1)}
    fixed = dict(widths)                        # what cannot wrap: numbers, units, headers
    notes = {ref for ref, _ in sheet.notes} | {"A1"}
    labels = {c.label_cell() for c in sheet.cells}
    header_row = sheet.table.header_row if sheet.table else None
    for row in ws.iter_rows(min_row=1, max_row=header_row or ws.max_row, max_col=last_col):
        for c in row:
            if c.coordinate in notes or c.value is None:
                continue
            if c.row == header_row:
                w = max(style.text_width(word) for word in str(c.value).split()) + 1.5
                w = max(w, style.text_width(str(c.value)) / 2 + 1.5)
            elif isinstance(c.value, str) and not c.value.startswith("="):
                w = style.text_width(c.value) + 1.5
            else:
                continue
            widths[c.column] = max(widths[c.column], w)
            if c.coordinate not in labels:
                fixed[c.column] = max(fixed[c.column], w)
    for c in sheet.cells:                       # room for the printed numbers
        decimals = len(c.number_format.split(".")[1]) if "." in c.number_format else 0
        i = column_index_from_string(c.column)
        widths[i] = max(widths[i], 6 + decimals + 1.5)
        fixed[i] = max(fixed[i], 6 + decimals + 1.5)
    if sheet.table:
        for col in sheet.table.columns:
            decimals = len(col.number_format.split(".")[1]) if "." in col.number_format else 0
            i = column_index_from_string(sheet.table.col_letter(col.key))
            widths[i] = max(widths[i], 5 + decimals + 1.5)
            fixed[i] = max(fixed[i], 5 + decimals + 1.5)
        _narrow_labels(widths, fixed)
    for i, w in widths.items():
        ws.column_dimensions[get_column_letter(i)].width = round(min(w, 44), 1)


def _narrow_labels(widths: dict, fixed: dict) -> None:
    """Narrow the widest label columns (never below their numbers and headers, nor below
    LABEL_MIN_WIDTH) until the columns fit one page width at the smallest print scale."""
    room = (style.PAGE_WIDTH_PT * 100 / style.MIN_SCALE - 3.75 * len(widths)) / \
        style.POINTS_PER_CHAR
    while sum(min(w, 44) for w in widths.values()) > room:
        floor = {i: max(fixed[i], LABEL_MIN_WIDTH) for i in widths}
        slack = {i: min(w, 44) - floor[i] for i, w in widths.items() if min(w, 44) > floor[i]}
        if not slack:
            return
        i = max(slack, key=slack.get)
        over = sum(min(w, 44) for w in widths.values()) - room
        widths[i] = min(widths[i], 44) - min(slack[i], over)


def _room_for_notes(ws, sheet: SheetLayout, last: int) -> None:
    """The print area's last column wide enough (up to 50) that each note fits on one line
    from its own column to the last, if the cells between are free."""
    letter = get_column_letter(last)
    dim = ws.column_dimensions[letter]
    for ref, text in sheet.notes:
        start = parse_ref(ref)[1]
        room = sum(ws.column_dimensions[get_column_letter(i)].width or 8.43
                   for i in range(start, last + 1))
        need = style.text_width(text) + 1 - room
        if need > 0:
            dim.width = min((dim.width or 8.43) + need, 50)


def _wrap_long_labels(ws, sheet: SheetLayout) -> None:
    """A label longer than its column wraps, on a taller row."""
    from openpyxl.styles import Alignment
    for c in sheet.cells:
        cell = ws[c.label_cell()]
        width = ws.column_dimensions[cell.column_letter].width or 8.43
        if style.text_width(c.label) > width:
            cell.alignment = Alignment(wrap_text=True, vertical="top")
            lines = -(-style.text_width(c.label) // (width - 1))
            ws.row_dimensions[cell.row].height = lines * style.LINE_PT


def _table_page_breaks(ws, t: Table, rows: int, scale: int) -> None:
    """The parameter block on a page of its own, then the table in equal pages (as many rows
    as A4, the shorter page, holds), so no last page holds a few stray rows."""
    from openpyxl.worksheet.pagebreak import Break
    header = ws.row_dimensions[t.header_row].height or style.ROW_PT
    capacity = int((style.PAGE_HEIGHT_PT * 100 / scale - header) / style.ROW_PT)
    pages = -(-rows // capacity)
    per = -(-rows // pages)
    ws.row_breaks.append(Break(id=t.header_row - 1))
    if pages <= MAX_PAGE_BREAKS:         # beyond Excel's limit, the spreadsheet paginates
        for k in range(1, pages):
            ws.row_breaks.append(Break(id=t.first_row - 1 + k * per))
    return min(per, capacity)


def _charts_beside_the_table(ws, sheet: SheetLayout, rows: int, last: int, per: int,
                             area: str) -> None:
    """The sheet's two charts to the right of the table's first page, stacked, each half its
    height: their own print range, which the table's page breaks never cut."""
    t = sheet.table
    first_col = last + 2
    x_col = column_index_from_string(t.col_letter("time"))
    half_rows = per // 2
    height_cm = (half_rows - 1) * style.ROW_PT / 28.35
    for i, (key, title, y_title) in enumerate(CHARTS[sheet.title]):
        chart = charts.time_chart(ws, x_col, column_index_from_string(t.col_letter(key)),
                                  t.header_row, t.first_row, t.first_row + rows - 1,
                                  title, y_title)
        chart.height = min(chart.height, height_cm)
        ws.add_chart(chart, f"{get_column_letter(first_col)}{t.first_row + i * half_rows}")
    chart_last = first_col + 9
    for i in range(first_col, chart_last + 1):
        ws.column_dimensions[get_column_letter(i)].width = 10
    ws.print_area = [area, f"{get_column_letter(first_col)}{t.header_row}:"
                           f"{get_column_letter(chart_last)}{t.first_row - 1 + per}"]


def _define_names(wb, ws, sheet: SheetLayout):
    for c in sheet.cells:
        if c.name:
            wb.defined_names[c.name] = DefinedName(c.name,
                                                   attr_text=f"'{ws.title}'!{abs_ref(c.ref)}")


def _last_column(sheet: SheetLayout) -> int:
    refs = [c.ref for c in sheet.cells] + [c.label_cell() for c in sheet.cells] + \
        [c.unit_ref for c in sheet.cells if c.unit_ref] + [ref for ref, _ in sheet.notes]
    last = max(parse_ref(r)[1] for r in refs)
    if sheet.table:
        last = max(last, column_index_from_string(sheet.table.col_letter(
            sheet.table.columns[-1].key)))
    return max(last, 5)


def build_method_sheet(wb, sheet: SheetLayout, p: Inputs, student: bool, rows: int,
                       progress=None):
    """One method sheet: cells, table, charts, widths, print setup, defined names."""
    ws = wb.create_sheet(sheet.title)
    _write_cells(ws, sheet, p, student, rows)
    if sheet.table:
        _write_table(ws, sheet, rows, student, p.thrust_cutoff, progress)
    last = _last_column(sheet)
    _widths(ws, sheet, last)
    if not sheet.table:                  # table sheets: the notes wrap over the table's width
        _room_for_notes(ws, sheet, last)
    _wrap_long_labels(ws, sheet)
    style.fit_notes(ws, sheet.notes + (("A1", sheet.heading),), last)
    ws["A1"].font = style.TITLE
    area = f"A1:{get_column_letter(last)}{ws.max_row}"
    title_rows = f"{sheet.table.header_row}:{sheet.table.header_row}" if sheet.table else None
    scale = style.print_setup(ws, last, print_area=area, title_rows=title_rows,
                              one_page_rows=(sheet.table.header_row - 1) if sheet.table
                              else ws.max_row)
    if sheet.table:
        per = _table_page_breaks(ws, sheet.table, rows, scale)
        if sheet.title in CHARTS:
            _charts_beside_the_table(ws, sheet, rows, last, per, area)
    _define_names(wb, ws, sheet)
    return ws
