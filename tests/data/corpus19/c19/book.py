"""A thin layer over openpyxl for writing team-style workbooks.

Book keeps, next to the openpyxl workbook, what the manifest needs: every input cell a
team typed (role, value, unit, cell) and the cells holding each part's key results.
"""
import openpyxl
from openpyxl.styles import Font, PatternFill, Alignment, Border, Side
from openpyxl.utils import get_column_letter, column_index_from_string
from openpyxl.workbook.defined_name import DefinedName

BLUE = Font(color="0000FF")
BLUE_BOLD = Font(color="0000FF", bold=True)
BOLD = Font(bold=True)
TITLE = Font(bold=True, size=13)
RED = Font(color="C00000", italic=True)
GREY = Font(color="808080", italic=True)
YELLOW = PatternFill("solid", fgColor="FFF2CC")
PALE_BLUE = PatternFill("solid", fgColor="DDEBF7")
GREEN = PatternFill("solid", fgColor="E2EFDA")
THIN = Side(style="thin", color="999999")
BOX = Border(left=THIN, right=THIN, top=THIN, bottom=THIN)
WRAP = Alignment(wrap_text=True, vertical="top")
CENTER = Alignment(horizontal="center")


def col(c):
    return get_column_letter(c) if isinstance(c, int) else c


def cidx(c):
    return column_index_from_string(c) if isinstance(c, str) else c


def ref(c, r, absolute=True):
    c = col(c)
    return f"${c}${r}" if absolute else f"{c}{r}"


def qsheet(name):
    """A sheet name as it appears in a formula."""
    if all(ch.isalnum() or ch == "_" for ch in name) and not name[0].isdigit():
        return name
    return "'" + name.replace("'", "''") + "'"


class Book:
    def __init__(self, first_sheet="Sheet1"):
        self.wb = openpyxl.Workbook()
        self.wb.active.title = first_sheet
        self.inputs = {}
        self.results = {}
        self.notes = []

    def sheet(self, name):
        if name in self.wb.sheetnames:
            return self.wb[name]
        return self.wb.create_sheet(name)

    # -- cells
    def put(self, ws, c, r, value, font=None, fill=None, fmt=None, border=None, align=None):
        cell = ws.cell(row=r, column=cidx(c), value=value)
        if font is not None:
            cell.font = font
        if fill is not None:
            cell.fill = fill
        if fmt is not None:
            cell.number_format = fmt
        if border is not None:
            cell.border = border
        if align is not None:
            cell.alignment = align
        return cell

    def inp(self, ws, c, r, role, value, unit, font=BLUE, fill=None, fmt=None, border=None):
        """An input a team typed; recorded for the manifest."""
        self.put(ws, c, r, value, font=font, fill=fill, fmt=fmt, border=border)
        self.inputs[role] = dict(value=value, unit=unit, cell=f"{ws.title}!{col(c)}{r}")
        return self.absref(ws, c, r)

    def result(self, part, key, ws, c, r):
        self.results.setdefault(part, {})[key] = f"{ws.title}!{col(c)}{r}"

    def absref(self, ws, c, r, from_ws=None):
        return ref(c, r)

    # -- names
    def name(self, name, ws, c, r, scope=None):
        text = f"{qsheet(ws.title)}!${col(c)}${r}"
        if scope is None:
            self.wb.defined_names[name] = DefinedName(name, attr_text=text)
        else:
            scope.defined_names[name] = DefinedName(name, attr_text=text)
        return name

    def name_range(self, name, ws, c1, r1, c2, r2):
        text = f"{qsheet(ws.title)}!${col(c1)}${r1}:${col(c2)}${r2}"
        self.wb.defined_names[name] = DefinedName(name, attr_text=text)
        return name

    def widths(self, ws, **w):
        for k, v in w.items():
            ws.column_dimensions[k].width = v


def xref(ws_from, ws_to, c, r, absolute=True):
    """A reference to ws_to!c r written in a formula on ws_from."""
    base = ref(c, r, absolute)
    if ws_from is ws_to:
        return base
    return f"{qsheet(ws_to.title)}!{base}"
