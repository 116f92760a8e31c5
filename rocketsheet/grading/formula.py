"""Reading formula text: the cells and ranges a formula refers to, and its fill-down shape.

Plain text work over the formula as the workbook stores it; no evaluation. String literals are
skipped, sheet-qualified references (``'My sheet'!$B$6``) and workbook defined names are
resolved to the cells they point at.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass

from ..engine.address import COLUMN, QUOTED_SHEET, ROW_IN_TEXT, cell_ref, col_index, unquote_sheet
from ..xlsx.reader import WorkbookData, resolve_name

_STRING = re.compile(r'"(?:[^"]|"")*"')
#: An optional sheet prefix, then a cell or a range of cells.
_REF = re.compile(
    r"(?<![A-Za-z0-9_.\]])"
    rf"(?:(?P<sheet>{QUOTED_SHEET}|[A-Za-z_][A-Za-z0-9_.]*)!)?"
    rf"(?P<c1>\$?{COLUMN})(?P<r1>\$?{ROW_IN_TEXT})"
    rf"(?::(?P<c2>\$?{COLUMN})(?P<r2>\$?{ROW_IN_TEXT}))?"
    r"(?![A-Za-z0-9_(!])")
_NAME = re.compile(r"(?<![A-Za-z0-9_.$'!\]])([A-Za-z_\\][A-Za-z0-9_.]*)(?![A-Za-z0-9_.(!])")
_NUMBER = re.compile(r"(?<![A-Za-z0-9_$.])(\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)"
                     r"(?![A-Za-z0-9_.(])")
_FUNCTIONS_WORDS = {"TRUE", "FALSE"}


@dataclass(frozen=True)
class Ref:
    """One reference of a formula: a cell (r1 == r2, c1 == c2) or a range."""

    sheet: str
    r1: int
    c1: int
    r2: int
    c2: int
    row_abs: bool = False
    col_abs: bool = False
    via_name: str | None = None

    @property
    def is_cell(self) -> bool:
        return self.r1 == self.r2 and self.c1 == self.c2

    def cells(self):
        for r in range(self.r1, self.r2 + 1):
            for c in range(self.c1, self.c2 + 1):
                yield (self.sheet, r, c)


def strip_strings(text: str) -> str:
    return _STRING.sub('""', text)


@functools.lru_cache(maxsize=65536)
def _raw_refs(text: str) -> tuple:
    body = strip_strings(text)
    out = []
    for m in _REF.finditer(body):
        sheet = m.group("sheet")
        if sheet:
            sheet = unquote_sheet(sheet)
        c1, r1, c2, r2 = m.group("c1"), m.group("r1"), m.group("c2"), m.group("r2")
        out.append((sheet, c1, r1, c2, r2, m.start(), m.end()))
    return tuple(out)


_CACHE: dict = {}


def refs(wb: WorkbookData, sheet: str, text: str) -> list[Ref]:
    """Every cell or range ``text`` (a formula on ``sheet``) refers to, names resolved."""
    key = (id(wb), sheet, text)
    hit = _CACHE.get(key)
    if hit is not None and hit[0] is wb:
        return hit[1]
    if len(_CACHE) > 200_000:
        _CACHE.clear()
    out = _refs(wb, sheet, text)
    _CACHE[key] = (wb, out)
    return out


def _refs(wb: WorkbookData, sheet: str, text: str) -> list[Ref]:
    out: list[Ref] = []
    spans = []
    for sh, c1, r1, c2, r2, a, b in _raw_refs(text):
        spans.append((a, b))
        target = sheet if sh is None else _sheet_title(wb, sh)
        if target is None:
            continue
        rr1, cc1 = int(r1.lstrip("$")), col_index(c1.lstrip("$").upper())
        rr2 = int(r2.lstrip("$")) if r2 else rr1
        cc2 = col_index(c2.lstrip("$").upper()) if c2 else cc1
        out.append(Ref(target, min(rr1, rr2), min(cc1, cc2), max(rr1, rr2), max(cc1, cc2),
                       r1.startswith("$"), c1.startswith("$")))
    if wb.names:
        body = strip_strings(text)
        for m in _NAME.finditer(body):
            if any(a <= m.start() < b for a, b in spans):
                continue
            word = m.group(1)
            if word.upper() in _FUNCTIONS_WORDS or word.upper() not in wb.names:
                continue
            t = resolve_name(wb, word)
            if t is None:
                continue
            title = _sheet_title(wb, t[0])
            if title is None:
                continue
            out.append(Ref(title, t[1], t[2], t[3], t[4], True, True, via_name=word))
    return out


def _sheet_title(wb: WorkbookData, name: str) -> str | None:
    if name in wb.sheets:
        return name
    low = name.lower()
    for t in wb.sheets:
        if t.lower() == low:
            return t
    return None


def cell_refs(wb: WorkbookData, sheet: str, text: str) -> list[tuple[str, int, int]]:
    """The single cells a formula refers to (ranges left out)."""
    return [(r.sheet, r.r1, r.c1) for r in refs(wb, sheet, text) if r.is_cell]


def numbers(text: str) -> list[float]:
    """Numeric literals typed inside a formula (references and strings left out)."""
    body = strip_strings(text)
    body = _REF.sub(" ", body)
    return [float(x) for x in _NUMBER.findall(body)]


_CELL_ONLY = re.compile(rf"(?<![A-Za-z0-9_.\]!$])(\$?)({COLUMN})(\$?)({ROW_IN_TEXT})"
                        r"(?![A-Za-z0-9_(!])")


@functools.lru_cache(maxsize=65536)
def shape(text: str, row: int, col: int) -> str:
    """The formula with relative references written as offsets (R1C1 style) and typed
    numbers replaced by '#': two cells filled down from one another share it."""
    body = strip_strings(text)

    def sub(m):
        ca, cl, ra, rw = m.groups()
        c = col_index(cl.upper())
        r = int(rw)
        cs = f"C{c}" if ca else f"C[{c - col}]"
        rs = f"R{r}" if ra else f"R[{r - row}]"
        return rs + cs
    out = _CELL_ONLY.sub(sub, body)
    return _NUMBER.sub("#", out).replace(" ", "").upper()


def shifted(text: str, row: int, col: int, to_row: int, to_col: int | None = None) -> str:
    """``text`` (the formula of ``row, col``) as it reads when filled to ``to_row``."""
    to_col = col if to_col is None else to_col
    dr, dc = to_row - row, to_col - col
    parts = re.split(r'("(?:[^"]|"")*")', text)
    from ..engine.address import col_letter

    def sub(m):
        ca, cl, ra, rw = m.groups()
        c = col_index(cl.upper()) + (0 if ca else dc)
        r = int(rw) + (0 if ra else dr)
        return f"{ca}{col_letter(max(c, 1))}{ra}{max(r, 1)}"
    for i in range(0, len(parts), 2):
        parts[i] = _CELL_ONLY.sub(sub, parts[i])
    return "".join(parts)


def where(sheet: str, row: int, col: int) -> str:
    return f"{sheet}!{cell_ref(row, col)}"
