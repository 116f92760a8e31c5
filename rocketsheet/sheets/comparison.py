"""Table 2, the Comparison sheet: each method's apogee linked live from its sheet, beside the
field mean and SD of Table 1, the paper's own numbers, and a bar chart of it all."""

from __future__ import annotations

from openpyxl.styles import Alignment
from openpyxl.workbook.defined_name import DefinedName

from ..model.params import Scenario
from . import charts, layout, style
from .fieldlog_sheet import field_log_position
from .methods import abs_ref

HEADS = ["Method", "Apogee (m)", "Field mean (m)", "Field SD (m)",
         "Difference from field mean (m)", "Difference in field SDs",
         "Paper, Table 2: Bt 2.16 s (m)", "Paper, Table 2: Bt 1.65 s (m)", "± on the chart (m)"]
WIDTHS = (40, 11, 11, 11, 13, 13, 13, 13, 11)
HEADER_ROW = 4


def _shown(ref: str) -> str:
    """A linked value, blank until the linked cell holds a number (the template)."""
    return f'=IF(ISNUMBER({ref}),{ref},"")'


def build_comparison(wb, scenario: Scenario):
    ws = wb.create_sheet(layout.COMPARISON_TITLE)
    ws["A1"] = "Table 2. Apogee Comparison of the Methods"
    ws["A1"].font = style.TITLE
    ws["A2"] = (f"Scenario: {scenario.name}. Each apogee is linked live from its sheet; the "
                "field data are Table 1's.")
    for i, h in enumerate(HEADS, start=1):
        style.style_header(ws.cell(HEADER_ROW, i, h))
    ws.row_dimensions[HEADER_ROW].height = 3 * style.LINE_PT + 4
    mean_ref = f"'{layout.FIELD_LOG_TITLE}'!{abs_ref(field_log_position('apogee_m', 'mean'))}"
    sd_ref = f"'{layout.FIELD_LOG_TITLE}'!{abs_ref(field_log_position('apogee_m', 'stdev'))}"
    targets = {c.name: (s.title, c.ref) for s in layout.SHEETS for c in s.cells if c.name}
    first = HEADER_ROW + 1
    for r, (label, name, t216, t165) in enumerate(layout.COMPARISON_ROWS, start=first):
        title, ref = targets[name]
        ws.cell(r, 1, label)
        ws.cell(r, 2, _shown(f"'{title}'!{abs_ref(ref)}")).number_format = "0.00"
        ws.cell(r, 3, _shown(mean_ref)).number_format = "0.00"
        ws.cell(r, 4, _shown(sd_ref)).number_format = "0.00"
        ws.cell(r, 5, f'=IF(COUNT(B{r},C{r})=2,B{r}-C{r},"")').number_format = \
            "+0.00;-0.00;0.00"
        ws.cell(r, 6, f'=IF(COUNT(E{r},D{r})=2,IF(D{r}>0,E{r}/D{r},""),"")').number_format = \
            "+0.00;-0.00;0.00"
        for col, v in ((7, t216), (8, t165)):
            c = ws.cell(r, col, v)
            c.number_format = "0"
            c.alignment = Alignment(horizontal="right")
        ws.cell(r, 9, 0).number_format = "0.00"
        cname = "Comparison_" + name
        wb.defined_names[cname] = DefinedName(cname, attr_text=f"'{ws.title}'!$B${r}")
    r = first + len(layout.COMPARISON_ROWS)
    ws.cell(r, 1, "Field log, Table 1: mean ± SD").font = style.BOLD
    ws.cell(r, 2, _shown(mean_ref)).number_format = "0.00"
    ws.cell(r, 3, _shown(mean_ref)).number_format = "0.00"
    ws.cell(r, 4, _shown(sd_ref)).number_format = "0.00"
    ws.cell(r, 9, _shown(sd_ref)).number_format = "0.00"
    last = r
    notes = ((f"A{r + 2}", "Table 2 gives no value for method 4 at Bt 2.16 s."),
             (f"A{r + 3}", "5 RockSim (for context): 126 m (414.71 ft), not computed here."))
    for ref, text in notes:
        ws[ref] = text
    for i, w in enumerate(WIDTHS, start=1):
        ws.column_dimensions[chr(64 + i)].width = w
    style.fit_notes(ws, notes + (("A2", ws["A2"].value),), len(HEADS))
    chart = charts.apogee_bars(ws, 1, 2, 9, first, last,
                               "Apogee by method, and the field mean ± SD (Table 2)")
    chart.width, chart.height = 22, 9
    chart_row = r + 5
    ws.add_chart(chart, f"A{chart_row}")
    style.print_setup(ws, len(HEADS), print_area=f"A1:I{chart_row + 21}")
    return ws
