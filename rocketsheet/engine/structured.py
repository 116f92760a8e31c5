"""Excel tables' structured references, rewritten as the A1 references they stand for.

An Excel table (a ListObject, ``xl/tables/tableN.xml``) names a rectangle of a sheet: a header
row (``headerRowCount``, 1 unless 0), data rows, and a totals row (``totalsRowCount``, 0
unless 1); each column has the name its header shows. A formula refers to it as Excel stores
it in the file:

- ``Table1`` or ``Table1[]``: the data rows, every column; ``Table1[Col]``, ``Table1[[Col]]``:
  one column's data rows; ``Table1[[Col1]:[Col2]]``: the columns from Col1 to Col2;
- row items ``[#All]`` (header, data and totals), ``[#Data]``, ``[#Headers]``, ``[#Totals]``,
  ``[#This Row]`` (the formula's own row), alone or in a list with columns:
  ``Table1[[#Headers],[#Data],[Col]]``, ``Table1[[#This Row],[Col1]:[Col2]]``; only #Headers
  with #Data and #Data with #Totals combine;
- the forms other writers store and Excel shows: ``Table1[@Col]``, ``Table1[@[Col 1]]``,
  ``[@Col]`` and ``[Col]`` inside the table itself (the table the formula's cell is in);
- in a column name, ``'`` escapes the next character (``[``, ``]``, ``#``, ``'``); names
  compare without regard to case.

:func:`rewrite` turns each into an A1 reference (the sheet named when the table is on another
sheet): the column absolute, a This Row reference's row relative, so a column of formulas
filled down keeps one shape for the engine. A reference that names no table, no column, a
header or totals row the table has not got, or a row outside the table is ``#REF!`` (This
Row outside the data rows is ``#VALUE!``, as Excel's implicit intersection gives), and so
is a reference to a table the file does not define (or whose part cannot be read): it is that
cell's error, never an exception.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..errors import UnresolvedReference as Unresolved
from .address import col_letter

ROW_ITEMS = ("#all", "#data", "#headers", "#totals", "#this row")
_IDENT = re.compile(r"[A-Za-z_\\][A-Za-z0-9_.\\]*")
_PLAIN_SHEET = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*")


@dataclass(frozen=True)
class TableDef:
    """One Excel table: its name, sheet, rectangle and column names (left to right)."""
    name: str
    sheet: str
    r1: int
    c1: int
    r2: int
    c2: int
    columns: tuple
    header_rows: int = 1
    totals_rows: int = 0

    @property
    def data_rows(self) -> tuple[int, int]:
        return self.r1 + self.header_rows, self.r2 - self.totals_rows

    def column(self, name: str) -> int | None:
        key = name.strip().lower()
        for i, c in enumerate(self.columns):
            if c.lower() == key:
                return self.c1 + i
        return None

    def holds(self, sheet: str, row: int, col: int) -> bool:
        return sheet.lower() == self.sheet.lower() and self.r1 <= row <= self.r2 and \
            self.c1 <= col <= self.c2


class Tables:
    """The tables of a workbook, by name; :meth:`rewrite` resolves a formula's references."""

    def __init__(self, tables):
        self.by_name = {t.name.lower(): t for t in tables}
        # one search for any table's name (a formula of a workbook with no table is passed
        # over at the "[" test: 258 000 of them in a dt = 0.001 answer key)
        self._any_name = re.compile("|".join(map(re.escape, sorted(self.by_name)))) \
            if self.by_name else None

    def at(self, sheet: str, row: int, col: int) -> TableDef | None:
        return next((t for t in self.by_name.values() if t.holds(sheet, row, col)), None)

    def mentioned(self, text: str) -> bool:
        """Whether a formula may hold a structured reference (a cheap test, before parsing)."""
        if "[" in text:
            return True
        return self._any_name is not None and self._any_name.search(text.lower()) is not None

    def rewrite(self, text: str, sheet: str | None, row: int = 0, col: int = 0) -> str:
        """``text`` (a formula) with its structured references as A1 references; ``sheet``
        None for a defined name's text (no row of its own: This Row is #REF!)."""
        if not self.mentioned(text):
            return text
        out: list[str] = []
        i, n = 0, len(text)
        here = self.at(sheet, row, col) if sheet is not None else None
        while i < n:
            ch = text[i]
            if ch == '"' or ch == "'":
                j = _skip_quoted(text, i)
                out.append(text[i:j])
                i = j
                continue
            if ch == "[" and _starts_token(text, i):
                j = _bracket_end(text, i)
                inner = text[i + 1:j - 1] if j > 0 else None
                if inner is not None and here is not None and _bare_structured(
                        inner, here, text, j):
                    out.append(self._resolve(here, inner, sheet, row))
                    i = j
                    continue
                if inner is not None and here is None and inner.strip()[:1] in ("@", "#", "["):
                    out.append("#REF!")          # [@Col] outside every table
                    i = j
                    continue
                out.append(ch)                # an external workbook's [1]: as it is
                i += 1
                continue
            m = _IDENT.match(text, i) if (ch.isalpha() or ch in "_\\") and \
                _starts_token(text, i) else None
            if m is None:
                out.append(ch)
                i += 1
                continue
            word, j = m.group(0), m.end()
            table = self.by_name.get(word.lower())
            after = text[j] if j < n else ""
            if after == "[":                   # Name[...]: only a table's reference
                k = _bracket_end(text, j)
                if k < 0:
                    out.append("#REF!")
                    i = n
                elif table is None:
                    out.append("#REF!")          # no table of that name
                    i = k
                else:
                    out.append(self._resolve(table, text[j + 1:k - 1], sheet, row))
                    i = k
                continue
            if table is None or after in "(!" and after:
                out.append(word)
                i = j
                continue
            out.append(self._resolve(table, "", sheet, row))     # the name alone: its data
            i = j
        return "".join(out)

    def _resolve(self, table: TableDef, inner: str, sheet, row) -> str:
        try:
            return _a1(table, *_parse(table, inner, sheet, row), sheet)
        except Unresolved as e:
            return e.code


# ------------------------------------------------------------------------------------------
# The grammar


def _skip_quoted(text: str, i: int) -> int:
    """The index after a string literal or quoted sheet name starting at i (a doubled quote
    inside is one quote)."""
    q = text[i]
    j = i + 1
    while j < len(text):
        if text[j] == q:
            if j + 1 < len(text) and text[j + 1] == q:
                j += 2
                continue
            return j + 1
        j += 1
    return len(text)


def _starts_token(text: str, i: int) -> bool:
    """Whether position i starts a token (not inside a name, number or address)."""
    return i == 0 or not (text[i - 1].isalnum() or text[i - 1] in "_.\\$]")


def _bracket_end(text: str, i: int) -> int:
    """The index after the ``]`` closing the ``[`` at i (nested brackets counted, ``'``
    escaping the next character), or -1."""
    depth = 0
    j = i
    while j < len(text):
        ch = text[j]
        if ch == "'":
            j += 2
            continue
        if ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
            if depth == 0:
                return j + 1
        j += 1
    return -1


def _bare_structured(inner: str, here: TableDef, text: str, end: int) -> bool:
    """A ``[...]`` with no table name before it is a reference into the formula's own table
    when it is one (``[@Col]``, ``[#Data]``, ``[[Col]]``, ``[Col]``), not an external
    workbook's index (``[1]Sheet1!A1``, ``[Book.xlsx]Sheet1!A1``)."""
    if end < len(text) and (text[end].isalnum() or text[end] in "_!'"):
        return False
    s = inner.strip()
    if s[:1] in ("@", "#", "["):
        return True
    return here.column(_unescape(s)) is not None


def _unescape(name: str) -> str:
    return re.sub(r"'(.)", r"\1", name)


def _items(inner: str) -> list:
    """The items of ``[[a],[b]:[c],...]``'s inside: each a name or (name, name) for a
    column range."""
    items: list = []
    i, n = 0, len(inner)

    def one(i):
        while i < n and inner[i] == " ":
            i += 1
        if i >= n or inner[i] != "[":
            raise Unresolved()
        j = _bracket_end(inner, i)
        if j < 0:
            raise Unresolved()
        return inner[i + 1:j - 1], j
    while i < n:
        a, i = one(i)
        while i < n and inner[i] == " ":
            i += 1
        if i < n and inner[i] == ":":
            b, i = one(i + 1)
            items.append((a, b))
        else:
            items.append(a)
        while i < n and inner[i] == " ":
            i += 1
        if i < n:
            if inner[i] != ",":
                raise Unresolved()
            i += 1
    return items


def _parse(table: TableDef, inner: str, sheet, row):
    """(row specifiers, (first column, last column)) of a reference's inside."""
    s = inner.strip()
    specs: set = set()
    cols: list = []
    if s.startswith("@"):
        specs.add("#this row")
        rest = s[1:].strip()
        if rest.startswith("["):
            cols = _items(rest)
        elif rest:
            cols = [rest]
    elif s.startswith("["):
        for item in _items(s):
            if isinstance(item, str) and item.strip().lower() in ROW_ITEMS:
                specs.add(item.strip().lower())
            else:
                cols.append(item)
    elif s.lower() in ROW_ITEMS:
        specs.add(s.lower())
    elif s:
        cols = [s]
    span = _columns(table, cols)
    return _rows(table, specs, sheet, row), span


def _columns(table: TableDef, cols: list) -> tuple[int, int]:
    if not cols:
        return table.c1, table.c2
    if len(cols) > 1:
        raise Unresolved()                # two separate columns are not one rectangle
    idx = []
    for item in cols:
        for name in (item if isinstance(item, tuple) else (item,)):
            c = table.column(_unescape(name))
            if c is None:
                raise Unresolved()
            idx.append(c)
    return min(idx), max(idx)


def _rows(table: TableDef, specs: set, sheet, row) -> tuple:
    """(first row, last row, relative) of the row specifiers."""
    d1, d2 = table.data_rows
    if "#this row" in specs:
        if len(specs) > 1:
            raise Unresolved()
        if sheet is None:
            raise Unresolved()
        if sheet.lower() != table.sheet.lower() or not d1 <= row <= d2:
            raise Unresolved("#VALUE!")
        return row, row, True
    if "#all" in specs:
        return table.r1, table.r2, False
    head = "#headers" in specs
    tot = "#totals" in specs
    data = "#data" in specs or not specs
    if head and tot and not data:
        raise Unresolved()
    if head and not table.header_rows or tot and not table.totals_rows:
        raise Unresolved()
    first = table.r1 if head else d1 if data else d2 + 1
    last = table.r2 if tot else d2 if data else table.r1
    if last < first:
        raise Unresolved()
    return first, last, False


def _a1(table: TableDef, rows, cols, sheet) -> str:
    r1, r2, relative = rows
    c1, c2 = cols
    rr = "" if relative else "$"
    a = f"${col_letter(c1)}{rr}{r1}"
    b = f"${col_letter(c2)}{rr}{r2}"
    ref = a if (r1, c1) == (r2, c2) else f"{a}:{b}"
    if sheet is not None and sheet.lower() == table.sheet.lower():
        return ref
    return f"{_quoted(table.sheet)}!{ref}"


def _quoted(sheet: str) -> str:
    if _PLAIN_SHEET.fullmatch(sheet) and not re.fullmatch(r"[A-Za-z]{1,3}[0-9]+", sheet):
        return sheet
    return "'" + sheet.replace("'", "''") + "'"
