"""The workbook builder: the paper's sheets, with live formulas over blue inputs.

Reads the layout of :mod:`rocketsheet.layout`; sizes the time-step tables from the solver.
Imports neither ``formulas`` nor LibreOffice.
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from openpyxl import Workbook
from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Alignment, Font, PatternFill
from openpyxl.utils import column_index_from_string, get_column_letter
from openpyxl.workbook.defined_name import DefinedName
from openpyxl.worksheet.datavalidation import DataValidation

from . import __version__, layout, solver
from .errors import OutputExists, RocketsheetError
from .fieldlog import COLUMNS as LOG_COLUMNS
from .fieldlog import read_field_log
from .layout import field_log_name
from .params import Inputs, Scenario

BLUE = Font(color="0000FF")
BLACK = Font(color="000000")
BOLD = Font(bold=True)
TITLE = Font(bold=True, size=14)
STUDENT_FILL = PatternFill("solid", fgColor="FFF2CC")   # the cells a student must program
HEADER_FILL = PatternFill("solid", fgColor="D9E1F2")

#: Rows of margin the time-step tables run past the first negative speed, in seconds.
TABLE_MARGIN_S = 1.0


def _abs(ref: str) -> str:
    col, row = re.match(r"([A-Z]+)(\d+)", ref).groups()
    return f"${col}${row}"


def _fill(template: str, names: dict[str, str]) -> str:
    def sub(m: re.Match) -> str:
        key = m.group(1)
        if key not in names:
            raise KeyError(f"formula template names unknown key {key!r}: {template}")
        return names[key]
    return re.sub(r"\{(\w+)\}", sub, template)


def cell_names(sheet: layout.SheetLayout, rows: int = 0, row: int | None = None,
               cutoff: str = "through") -> dict:
    """Template substitutions of a sheet: cell keys, and table columns for row ``row`` with
    its engine-on test for the thrust ``cutoff``."""
    names = {c.key: _abs(c.ref) for c in sheet.cells}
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
            names["thrust_on"] = _fill(layout.THRUST_ON[sheet.cutoff or cutoff], names)
    return names


def _input_value(cell: layout.Cell, p: Inputs, student: bool):
    if cell.param is None:
        return None if student else "Answer key"
    return getattr(p, cell.param)


def _validation_formula(cell: layout.Cell) -> str | None:
    import dataclasses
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


def _write_cells(ws, sheet: layout.SheetLayout, p: Inputs, student: bool, rows: int = 0):
    ws["A1"] = sheet.heading
    ws["A1"].font = TITLE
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
            target.font = BLACK
            if student:
                target.fill = STUDENT_FILL
            else:
                target.value = _fill(c.formula, names)
        else:
            target.font = BLUE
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


def _write_table(ws, sheet: layout.SheetLayout, rows: int, student: bool, cutoff: str):
    t = sheet.table
    letters = [t.col_letter(col.key) for col in t.columns]
    for col, letter in zip(t.columns, letters):
        h = ws[f"{letter}{t.header_row}"]
        h.value = col.header
        h.font = BOLD
        h.fill = HEADER_FILL
        h.alignment = Alignment(wrap_text=True, horizontal="center")
    for n in range(rows):
        row = t.first_row + n
        names = None if student else cell_names(sheet, rows, row, cutoff)
        for col, letter in zip(t.columns, letters):
            cell = ws[f"{letter}{row}"]
            cell.number_format = col.number_format
            if student:
                cell.fill = STUDENT_FILL
            else:
                cell.value = _fill(col.first if n == 0 else col.formula, names)
    ws.freeze_panes = f"A{t.first_row}"
    ws.print_title_rows = f"{t.header_row}:{t.header_row}"


def _chart(ws, sheet, rows: int, y_key: str, title: str, y_title: str, anchor: str):
    t = sheet.table
    x_col = column_index_from_string(t.col_letter("time"))
    y_col = column_index_from_string(t.col_letter(y_key))
    chart = ScatterChart()
    chart.title = title
    chart.style = 13
    chart.x_axis.title = "Time (sec)"
    chart.y_axis.title = y_title
    chart.legend = None
    xs = Reference(ws, min_col=x_col, min_row=t.first_row, max_row=t.first_row + rows - 1)
    ys = Reference(ws, min_col=y_col, min_row=t.header_row, max_row=t.first_row + rows - 1)
    series = Series(ys, xs, title_from_data=True)
    series.marker.symbol = "none"
    series.smooth = False
    chart.series.append(series)
    chart.x_axis.delete = False
    chart.y_axis.delete = False
    chart.height, chart.width = 7.5, 13
    ws.add_chart(chart, anchor)


def _fit(ws, max_width: int = 48, ignore: set = frozenset(), header_row: int | None = None,
         header_width: int = 14):
    """Column widths that fit the labels, and a page-wide printout.

    Notes (``ignore``) spill over empty cells and set no width; a wrapped table header row
    counts for at most ``header_width``.
    """
    widths: dict[str, float] = {}
    for row in ws.iter_rows():
        for c in row:
            if c.coordinate in ignore:
                continue
            if c.row == header_row and isinstance(c.value, str):
                widths[c.column_letter] = max(widths.get(c.column_letter, 8),
                                              min(len(c.value) + 2, header_width))
                continue
            if isinstance(c.value, str) and not c.value.startswith("="):
                letter = c.column_letter
                widths[letter] = max(widths.get(letter, 8), min(len(c.value) + 2, max_width))
    for letter, w in widths.items():
        ws.column_dimensions[letter].width = w
    ws.page_setup.orientation = "landscape"
    ws.page_setup.fitToWidth = 1
    ws.page_setup.fitToHeight = 0
    ws.sheet_properties.pageSetUpPr.fitToPage = True


def _define_names(wb, ws, sheet: layout.SheetLayout):
    for c in sheet.cells:
        if c.name:
            wb.defined_names[c.name] = DefinedName(c.name, attr_text=f"'{ws.title}'!{_abs(c.ref)}")


def table_rows(sheet: layout.SheetLayout, p: Inputs) -> int:
    """Table length: the solver's rows to the first negative speed, plus the margin."""
    if sheet is layout.NUMERICAL:
        rows = solver.numerical_rows_needed(p, TABLE_MARGIN_S)
    else:
        rows = solver.web_numerical_rows_needed(p, TABLE_MARGIN_S)
    if sheet.table.first_row + rows > 1_048_576:
        raise RocketsheetError(f"dt = {p.dt_s:g} s needs {rows} rows, more than a sheet holds")
    return rows


def _build_simple_sheet(wb, sheet: layout.SheetLayout, p: Inputs, student: bool):
    ws = wb.create_sheet(sheet.title)
    rows = table_rows(sheet, p) if sheet.table else 0
    _write_cells(ws, sheet, p, student, rows)
    if sheet.table:
        _write_table(ws, sheet, rows, student, p.thrust_cutoff)
    _fit(ws, ignore={ref for ref, _ in sheet.notes} | {"A1"},
         header_row=sheet.table.header_row if sheet.table else None)
    ws.column_dimensions["A"].width = max(ws.column_dimensions["A"].width or 0, 24)
    _define_names(wb, ws, sheet)
    return ws, rows


def _build_field_log(wb, student: bool):
    ws = wb.create_sheet(layout.FIELD_LOG_TITLE)
    ws["A1"] = "Table 1. Fall 2015 Launch Data"
    ws["A1"].font = TITLE
    ws["A2"] = ("Values in blue as printed; flags in their own columns: C, S, P as printed, "
                "'?' unknown, 'n/a' not available. Unknown values stay blank.")
    hr = layout.FIELD_LOG_HEADER_ROW
    heads = ["Launch Sequence", "Model Rocket ID", "ID flag"]
    for key, label, unit in LOG_COLUMNS:
        heads += [f"{label} ({unit})", "flag"]
    for i, h in enumerate(heads, start=1):
        c = ws.cell(hr, i, h)
        c.font, c.fill = BOLD, HEADER_FILL
        c.alignment = Alignment(wrap_text=True, horizontal="center")
    launches = read_field_log()
    first, last = hr + 1, hr + len(launches)
    for r, ln in enumerate(launches, start=first):
        ws.cell(r, 1, ln.sequence).font = BLUE
        ws.cell(r, 2, ln.rocket_id).font = BLUE
        ws.cell(r, 3, ln.rocket_id_flag or None).font = BLUE
        for j, (key, _, _) in enumerate(LOG_COLUMNS):
            v = ws.cell(r, 4 + 2 * j, ln.values[key])
            v.font = BLUE
            f = ws.cell(r, 5 + 2 * j, ln.flags[key] or None)
            f.font = BLUE
    stats_first = last + 2
    for s, (label, func, attr) in enumerate(layout.FIELD_LOG_STATS):
        r = stats_first + s
        ws.cell(r, 2, label).font = BOLD
        for j, (key, _, _) in enumerate(LOG_COLUMNS):
            letter = get_column_letter(4 + 2 * j)
            c = ws.cell(r, 4 + 2 * j)
            c.number_format = "0" if func == "COUNT" else "0.000"
            if student:
                c.fill = STUDENT_FILL
            else:
                c.value = f"={func}({letter}{first}:{letter}{last})"
            name = field_log_name(key, attr)
            wb.defined_names[name] = DefinedName(
                name, attr_text=f"'{ws.title}'!${letter}${r}")
    ws.freeze_panes = f"C{first}"
    _fit(ws, max_width=14)
    ws.column_dimensions["A"].width = 10
    ws.row_dimensions[hr].height = 45
    return ws


def field_log_position(key: str, attr: str, n_launches: int = 27) -> str:
    """Address of one statistic on the Field Log sheet."""
    j = [k for k, _, _ in LOG_COLUMNS].index(key)
    s = [a for _, _, a in layout.FIELD_LOG_STATS].index(attr)
    return f"{get_column_letter(4 + 2 * j)}{layout.FIELD_LOG_HEADER_ROW + n_launches + 2 + s}"


def _build_comparison(wb, scenario: Scenario):
    ws = wb.create_sheet(layout.COMPARISON_TITLE)
    ws["A1"] = "Table 2. Apogee Comparison of the Methods"
    ws["A1"].font = TITLE
    ws["A2"] = (f"Scenario: {scenario.name}. Each apogee is linked live from its sheet; the "
                "field data are Table 1's.")
    heads = ["Method", "Apogee (m)", "Field mean (m)", "Field SD (m)",
             "Difference from field mean (m)", "Difference in field SDs",
             "Paper, Table 2: Bt 2.16 s", "Paper, Table 2: Bt 1.65 s"]
    for i, h in enumerate(heads, start=1):
        c = ws.cell(4, i, h)
        c.font, c.fill = BOLD, HEADER_FILL
        c.alignment = Alignment(wrap_text=True, horizontal="center")
    mean_ref = f"'{layout.FIELD_LOG_TITLE}'!{_abs(field_log_position('apogee_m', 'mean'))}"
    sd_ref = f"'{layout.FIELD_LOG_TITLE}'!{_abs(field_log_position('apogee_m', 'stdev'))}"
    targets = {c.name: (s.title, c.ref) for s in layout.SHEETS for c in s.cells if c.name}
    for r, (label, name, t216, t165) in enumerate(layout.COMPARISON_ROWS, start=5):
        title, ref = targets[name]
        ws.cell(r, 1, label)
        ws.cell(r, 2, f"='{title}'!{_abs(ref)}").number_format = "0.00"
        ws.cell(r, 3, f"={mean_ref}").number_format = "0.00"
        ws.cell(r, 4, f"={sd_ref}").number_format = "0.00"
        ws.cell(r, 5, f"=B{r}-C{r}").number_format = "+0.00;-0.00;0.00"
        ws.cell(r, 6, f"=E{r}/D{r}").number_format = "+0.00;-0.00;0.00"
        ws.cell(r, 7, t216).alignment = Alignment(horizontal="right")
        ws.cell(r, 8, t165).alignment = Alignment(horizontal="right")
        cname = "Comparison_" + name
        wb.defined_names[cname] = DefinedName(cname, attr_text=f"'{ws.title}'!$B${r}")
    r = 5 + len(layout.COMPARISON_ROWS) + 1
    ws.cell(r, 1, "5 RockSim (for context): 126 m (414.71 ft), not computed here")
    _fit(ws, max_width=44)
    ws.column_dimensions["A"].width = 44
    ws.row_dimensions[4].height = 45
    return ws


def build_workbook(scenario: Scenario, student: bool = False, motor=None) -> Workbook:
    """The whole workbook for a scenario: the answer key, or the student template.

    ``motor`` (a :class:`rocketsheet.model.motors.Motor`) flies the Numerical sheet on its
    thrust curve (issue 12, rocketsheet/sheets/motor.py)."""
    wb = Workbook()
    wb.remove(wb.active)
    _build_simple_sheet(wb, layout.SIMPLIFIED, scenario.simplified, student)
    flights_inputs = scenario.numerical
    if motor is not None:  # issue 12: the Numerical sheet on a thrust curve
        from .sheets.motor import build_numerical_curve
        scenario = build_numerical_curve(wb, scenario, motor, student)
    else:
        ws, rows = _build_simple_sheet(wb, layout.NUMERICAL, scenario.numerical, student)
        if not student:
            _chart(ws, layout.NUMERICAL, rows, "height", "Altitude vs. time (Figure 27)",
                   "Apogee (meters)", "L14")
            _chart(ws, layout.NUMERICAL, rows, "speed", "Speed vs. time (Figure 28)",
                   "Speed (m/s)", "L30")
    _build_field_log(wb, student)
    _build_simple_sheet(wb, layout.FEHSKENS_MALEWICKI, scenario.numerical, student)
    _build_simple_sheet(wb, layout.WEB_NUMERICAL, scenario.web_numerical, student)
    _build_comparison(wb, scenario)
    from .sheets.flights import build_flights  # issue 12: the model against Table 1
    build_flights(wb, flights_inputs, student)
    wb.calculation.fullCalcOnLoad = True
    wb.calculation.calcMode = "auto"
    props = wb.properties
    props.title = "rocketsheet: model rocket apogee" + (" (student template)" if student
                                                       else " (answer key)")
    props.subject = "Apogee of an Estes D12-5 in a Quest Big Dog: methods 1-4, Table 1, Table 2"
    props.creator = f"rocketsheet {__version__}"
    props.keywords = f"rocketsheet; scenario={scenario.name}; dt={scenario.numerical.dt_s:g}"
    props.description = ("Inputs are in blue; every computed number is a live formula. "
                         "Scheme: see the Numerical sheet notes.")
    return wb


def write_workbook(wb: Workbook, path: str | Path, force: bool = False) -> Path:
    """Save atomically: to a temporary file beside ``path``, then renamed into place.

    Without ``force`` an existing file is never replaced (the final step is a hard link, which
    fails if the name exists, so even a race cannot overwrite it).
    """
    path = Path(path)
    if path.is_dir():
        raise RocketsheetError(f"{path} is a directory; give a file name such as {path}/rocketsheet.xlsx")
    if path.exists() and not force:
        raise OutputExists(f"{path} exists; use --force to overwrite it")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise RocketsheetError(f"folder {parent} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=".rocketsheet-", suffix=".xlsx.part", dir=parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; a workbook is an ordinary file
    try:
        wb.save(tmp)
        if force:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)
            except FileExistsError:
                raise OutputExists(f"{path} exists; use --force to overwrite it") from None
            except OSError:  # a file system without hard links
                if path.exists():
                    raise OutputExists(f"{path} exists; use --force to overwrite it") from None
                os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path
