"""How the sheets look on screen and on paper: one font family, inputs marked three ways, and
a print setup that keeps body type at 9 pt or more on A4 and US Letter.

Sizes: a column width is in Excel's character units (the width of "0" in the body font, about
7 px = 5.25 pt at 100 %, plus 5 px of padding); the printable width of a landscape page with
0.5 in margins is 720 pt on Letter (the narrower of Letter and A4) and the printable height
523 pt on A4 (the shorter).
"""

from __future__ import annotations

import math

from openpyxl.styles import Alignment, Border, Font, PatternFill, Side
from openpyxl.utils import get_column_letter

FONT_NAME = "Arial"          #: one family everywhere (LibreOffice: Liberation Sans, same metrics)
BODY_PT = 10.0               #: body type on screen
MIN_PRINTED_PT = 9.0         #: body type on paper, at least
#: the smallest print scale that keeps body type at MIN_PRINTED_PT
MIN_SCALE = math.ceil(100 * MIN_PRINTED_PT / BODY_PT)
PAGE_WIDTH_PT = 720.0        #: Letter landscape, 0.5 in margins
PAGE_HEIGHT_PT = 420.0       #: A4 landscape, 0.5 in margins, less the footer, with room
ROW_PT = 12.8                #: the height LibreOffice gives a row of body type
POINTS_PER_CHAR = 5.6        #: one width unit (Arial 10 "0"); +3.75 pt of padding per column
LINE_PT = 13.0               #: one line of body type
#: paper size code written into each sheet's page setup (None: the printer's own, Letter or
#: A4; 1 = Letter, 9 = A4). The layout fits both.
PAPER_SIZE: int | None = None

BLUE = Font(name=FONT_NAME, size=BODY_PT, color="0000FF")
BLACK = Font(name=FONT_NAME, size=BODY_PT, color="000000")
BODY = Font(name=FONT_NAME, size=BODY_PT)
BOLD = Font(name=FONT_NAME, size=BODY_PT, bold=True)
TITLE = Font(name=FONT_NAME, size=14, bold=True)
NOTE = Font(name=FONT_NAME, size=BODY_PT, italic=True, color="404040")
HELPER = Font(name=FONT_NAME, size=BODY_PT, color="808080")

INPUT_FILL = PatternFill("solid", fgColor="DDEBF7")     # inputs: blue text on pale blue, boxed
STUDENT_FILL = PatternFill("solid", fgColor="FFF2CC")   # the cells a student must program
HEADER_FILL = PatternFill("solid", fgColor="D9E1F2")
_THIN = Side(style="thin", color="000000")
_DOTTED = Side(style="dotted", color="7F6000")
INPUT_BORDER = Border(left=_THIN, right=_THIN, top=_THIN, bottom=_THIN)
STUDENT_BORDER = Border(left=_DOTTED, right=_DOTTED, top=_DOTTED, bottom=_DOTTED)
HEADER = Alignment(wrap_text=True, horizontal="center", vertical="center")

def set_default_font(wb) -> None:
    """The workbook's default font (the Normal style, which also sets the column width unit)
    to the body font; call on a new, empty workbook."""
    from openpyxl.utils.indexed_list import IndexedList
    wb._fonts = IndexedList([BODY])
    for st in wb._named_styles:
        if st.name == "Normal":
            st.font = BODY


def style_input(cell) -> None:
    cell.font, cell.fill, cell.border = BLUE, INPUT_FILL, INPUT_BORDER


def style_student(cell) -> None:
    cell.fill, cell.border = STUDENT_FILL, STUDENT_BORDER


def style_header(cell) -> None:
    cell.font, cell.fill, cell.alignment = BOLD, HEADER_FILL, HEADER


def width_pt(ws, first: int, last: int) -> float:
    """Printed width of columns first..last at 100 %, in points."""
    total = 0.0
    for i in range(first, last + 1):
        w = ws.column_dimensions[get_column_letter(i)].width or 8.43
        total += w * POINTS_PER_CHAR + 3.75
    return total


def fit_notes(ws, notes, last_col: int) -> None:
    """Notes spill over empty cells to their right, up to the print area's last column; a note
    longer than that room is merged over it and wrapped, and its row made tall enough."""
    for ref, _ in notes:
        cell = ws[ref]
        text = str(cell.value)
        r, c = cell.row, cell.column
        end = c
        while end < last_col and ws.cell(r, end + 1).value is None and \
                not _merged(ws, r, end + 1):
            end += 1
        room = sum((ws.column_dimensions[get_column_letter(i)].width or 8.43)
                   for i in range(c, end + 1))
        cell.font = NOTE
        if text_width(text) <= room:
            continue
        if end > c:
            ws.merge_cells(start_row=r, start_column=c, end_row=r, end_column=end)
        cell.alignment = Alignment(wrap_text=True, vertical="top")
        lines = math.ceil(text_width(text) / max(room - 1, 1))
        ws.row_dimensions[r].height = max(ws.row_dimensions[r].height or 0, lines * LINE_PT)


def _merged(ws, r: int, c: int) -> bool:
    return any(m.min_row <= r <= m.max_row and m.min_col <= c <= m.max_col
               for m in ws.merged_cells.ranges)


def text_width(text: str) -> float:
    """Width of text in Arial, in Excel width units (the width of '0'); generous."""
    narrow = sum(ch in "il.,:;'!|()[] " for ch in text)
    wide = sum(ch in "MWmw@%" or ch.isupper() for ch in text)
    return 0.5 * narrow + 1.2 * wide + 0.95 * (len(text) - narrow - wide)


def rows_pt(ws, first: int, last: int) -> float:
    """Printed height of rows first..last at 100 %, in points."""
    return sum(ws.row_dimensions[r].height or ROW_PT for r in range(first, last + 1))


def print_setup(ws, last_col: int, print_area: str | None = None,
                title_rows: str | None = None, title_cols: str | None = None,
                fit_width: bool = True, one_page_rows: int | None = None) -> int:
    """Landscape pages at one fixed scale: the largest (<= 100 %) that fits columns
    1..last_col on one page width, never below MIN_SCALE. With ``fit_width`` False, or where
    the columns are too wide even at MIN_SCALE, the sheet prints several pages wide
    (``title_cols`` repeated). Returns the scale."""
    ws.page_setup.orientation = "landscape"
    if PAPER_SIZE is not None:
        ws.page_setup.paperSize = PAPER_SIZE
    ws.sheet_properties.pageSetUpPr.fitToPage = False
    width = width_pt(ws, 1, last_col)
    scale = 100 if not fit_width else min(100, int(100 * PAGE_WIDTH_PT / width))
    if one_page_rows:           # rows 1..one_page_rows on one page, if a scale >= MIN_SCALE can
        scale = min(scale, int(100 * PAGE_HEIGHT_PT / rows_pt(ws, 1, one_page_rows)))
    scale = max(scale, MIN_SCALE)
    ws.page_setup.scale = scale
    ws.page_margins.left = ws.page_margins.right = 0.5
    ws.page_margins.top = ws.page_margins.bottom = 0.5
    ws.page_margins.header = ws.page_margins.footer = 0.25
    ws.print_options.gridLines = False
    ws.oddFooter.center.text = "&A, page &P of &N"
    ws.oddFooter.center.size = 10
    ws.oddFooter.center.font = FONT_NAME
    if print_area:
        ws.print_area = print_area
    if title_rows:
        ws.print_title_rows = title_rows
    if title_cols:
        ws.print_title_cols = title_cols
    return scale


def unify_fonts(ws) -> None:
    """Every cell in the body font family (openpyxl's default is Calibri 11)."""
    for row in ws.iter_rows():
        for c in row:
            f = c.font
            if f is None or f.name != FONT_NAME or f.sz == 11:
                size = BODY_PT if f is None or f.sz in (None, 11) else f.sz
                c.font = Font(name=FONT_NAME, size=size, bold=f.b if f else False,
                              italic=f.i if f else False, color=f.color if f else None)
