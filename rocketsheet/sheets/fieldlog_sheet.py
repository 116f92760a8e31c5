"""Table 1, the Field Log sheet: the 27 launches, their statistics as live formulas, and a dot
plot of the measured apogees with each method's apogee marked."""

from __future__ import annotations

from openpyxl.styles import Alignment
from openpyxl.utils import get_column_letter
from openpyxl.workbook.defined_name import DefinedName

from ..model.fieldlog import COLUMNS as LOG_COLUMNS
from ..model.fieldlog import read_field_log
from . import charts, layout, style
from .layout import field_log_name

#: Widths: a value column, a flag column (C, S, P, ?, n/a).
VALUE_WIDTH, FLAG_WIDTH = 13, 4.5
#: The methods marked on the dot plot: (label, defined name of the apogee's sheet cell).
MARKS = (("1 Simplified", "Apogee_Simplified"), ("2 Numerical", "Apogee_Numerical"),
         ("3 Fehskens-Malewicki", "Apogee_FM"), ("4 Web numerical", "Apogee_Web"))


def field_log_position(key: str, attr: str, n_launches: int = 27) -> str:
    """Address of one statistic on the Field Log sheet."""
    j = [k for k, _, _ in LOG_COLUMNS].index(key)
    s = [a for _, _, a in layout.FIELD_LOG_STATS].index(attr)
    return f"{get_column_letter(4 + 2 * j)}{layout.FIELD_LOG_HEADER_ROW + n_launches + 2 + s}"


def _apogee_refs() -> dict[str, str]:
    return {c.name: f"'{s.title}'!${c.column}${c.row}"
            for s in layout.SHEETS for c in s.cells if c.name}


def build_field_log(wb, student: bool):
    ws = wb.create_sheet(layout.FIELD_LOG_TITLE)
    ws["A1"] = "Table 1. Fall 2015 Launch Data"
    ws["A1"].font = style.TITLE
    ws["A2"] = ("Values in blue as printed; flags in their own columns: C, S, P as printed, "
                "'?' unknown, 'n/a' not available. Unknown values stay blank.")
    hr = layout.FIELD_LOG_HEADER_ROW
    heads = ["Launch Sequence", "Model Rocket ID", "ID flag"]
    for key, label, unit in LOG_COLUMNS:
        heads += [f"{label} ({unit})", "flag"]
    for i, h in enumerate(heads, start=1):
        style.style_header(ws.cell(hr, i, h))
    launches = read_field_log()
    first, last = hr + 1, hr + len(launches)
    for r, ln in enumerate(launches, start=first):
        cells = [ws.cell(r, 1, ln.sequence), ws.cell(r, 2, ln.rocket_id),
                 ws.cell(r, 3, ln.rocket_id_flag or None)]
        for j, (key, _, _) in enumerate(LOG_COLUMNS):
            cells.append(ws.cell(r, 4 + 2 * j, ln.values[key]))
            f = ws.cell(r, 5 + 2 * j, ln.flags[key] or None)
            f.alignment = Alignment(horizontal="center")
            cells.append(f)
        for c in cells:                      # Table 1's data are inputs: blue on pale blue
            c.font, c.fill = style.BLUE, style.INPUT_FILL
        cells[1].alignment = Alignment(horizontal="left", indent=1)
    stats_first = last + 2
    for s, (label, func, attr) in enumerate(layout.FIELD_LOG_STATS):
        r = stats_first + s
        ws.cell(r, 2, label).font = style.BOLD
        for j, (key, _, _) in enumerate(LOG_COLUMNS):
            letter = get_column_letter(4 + 2 * j)
            c = ws.cell(r, 4 + 2 * j)
            c.number_format = "0" if func == "COUNT" else "0.000"
            if student:
                style.style_student(c)
            else:
                c.value = f"={func}({letter}{first}:{letter}{last})"
            name = field_log_name(key, attr)
            wb.defined_names[name] = DefinedName(
                name, attr_text=f"'{ws.title}'!${letter}${r}")
    last_stat = stats_first + len(layout.FIELD_LOG_STATS) - 1
    ws.freeze_panes = f"C{first}"
    ws.column_dimensions["A"].width = 10.5
    ws.column_dimensions["B"].width = 10
    ws.column_dimensions["C"].width = FLAG_WIDTH
    for j in range(len(LOG_COLUMNS)):
        ws.column_dimensions[get_column_letter(4 + 2 * j)].width = VALUE_WIDTH
        ws.column_dimensions[get_column_letter(5 + 2 * j)].width = FLAG_WIDTH
    ws.row_dimensions[hr].height = 2 * style.LINE_PT + 4
    last_col = 3 + 2 * len(LOG_COLUMNS)
    style.fit_notes(ws, (("A2", ws["A2"].value),), 13)

    # The dot plot's marks: each method's apogee twice (a vertical line from 0 to the last
    # launch), #N/A until the sheet is programmed. The heights are #N/A too while the apogee
    # is: a spreadsheet draws a point with a height and no x at x = 1, 2 (its index).
    top = last_stat + 2
    ws.cell(top, 2, "For the chart: each method's apogee (m), linked live; "
                    "#N/A (not drawn) until programmed").font = style.NOTE
    refs = _apogee_refs()
    apogee_col = 4 + 2 * [k for k, _, _ in LOG_COLUMNS].index("apogee_m")
    mean_ref = f"${get_column_letter(apogee_col)}${stats_first + 1}"
    marks = []
    entries = [(label, refs[name]) for label, name in MARKS] + [("Field mean", mean_ref)]
    for i, (label, ref) in enumerate(entries):
        r = top + 1 + 2 * i
        ws.cell(r, 2, label).font = style.HELPER
        for k, y in enumerate((0, len(launches) + 1)):
            x = ws.cell(r + k, 6, f"=IF(ISNUMBER({ref}),{ref},NA())")
            x.font, x.number_format = style.HELPER, "0.00"
            h = ws.cell(r + k, 8, f"=IF(ISNUMBER(F{r + k}),{y},NA())")
            h.font, h.number_format = style.HELPER, "0"
        marks.append((label, 6, 8, r))
    helper_last = top + 2 * len(entries)
    chart = charts.dot_plot(ws, apogee_col, 1, first, last, marks,
                            "Measured apogees (Table 1) and the methods' predictions")
    chart.width = 20
    chart_row = helper_last + 2
    ws.add_chart(chart, f"A{chart_row}")
    chart_end = chart_row + 21
    style.print_setup(ws, last_col, fit_width=False, title_cols="A:B", one_page_rows=last_stat,
                      print_area=f"A1:{get_column_letter(last_col)}{last_stat},"
                                 f"A{top}:P{chart_end}")
    return ws
