"""A1 cell addresses: the one place their grammar is written, without importing openpyxl.

:func:`parse_ref` and :func:`parse_range` read an address standing alone (a defined name's
text, a cell's ``r`` attribute, INDIRECT's text). A pattern that finds addresses inside longer
text (a formula, a worksheet part) is built from the pieces below, each caller adding only its
own context (what may stand before and after an address, whether the column letters may be
lower case); tests/test_address.py holds every such pattern to these functions.
"""

from __future__ import annotations

import functools
import re

#: Column letters as a formula writes them (any case), and as a file's cell address (``r="B7"``)
#: and Excel's name definitions write them (upper case).
COLUMN = "[A-Za-z]{1,3}"
COLUMN_UPPER = "[A-Z]{1,3}"
#: A row number (ASCII digits: Excel reads no other digits in an address).
ROW = "[0-9]+"
#: A row number inside formula text, where at most 7 digits are taken as one (Excel's last row,
#: 1 048 576, has 7; a longer run of digits makes the word a name, not an address).
ROW_IN_TEXT = "[0-9]{1,7}"
#: A sheet name in quotes, a quote inside doubled (``'It''s'``).
QUOTED_SHEET = "'(?:[^']|'')+'"
#: A cell, its "$" marks optional.
CELL = rf"\$?{COLUMN}\$?{ROW}"

_A1 = re.compile(rf"\$?({COLUMN})\$?({ROW})")
_SHEET_RANGE = re.compile(rf"(?:({QUOTED_SHEET}|[^'!]+)!)?\$?({COLUMN})\$?({ROW})"
                          rf"(?::\$?({COLUMN})\$?({ROW}))?")


@functools.lru_cache(maxsize=None)
def col_index(letters: str) -> int:
    """'A' -> 1, 'XFD' -> 16384."""
    n = 0
    for ch in letters.upper():
        n = n * 26 + ord(ch) - 64
    return n


@functools.lru_cache(maxsize=None)
def col_letter(n: int) -> str:
    """1 -> 'A', 16384 -> 'XFD'."""
    out = ""
    while n:
        n, rem = divmod(n - 1, 26)
        out = chr(65 + rem) + out
    return out


def cell_ref(row: int, col: int) -> str:
    """(6, 2) -> 'B6'."""
    return f"{col_letter(col)}{row}"


def abs_ref(ref: str) -> str:
    """'B6' -> '$B$6': a cell a formula template names, fixed when the formula is filled."""
    row, col = parse_ref(ref)
    return f"${col_letter(col)}${row}"


def cell_name(sheet: str, row: int, col: int) -> str:
    """('Numerical', 6, 2) -> 'Numerical!B6', as the reports name a cell."""
    return f"{sheet}!{cell_ref(row, col)}"


def parse_ref(ref: str) -> tuple[int, int]:
    """'B6' or '$B$6' -> (6, 2)."""
    m = _A1.fullmatch(ref.strip())
    if not m:
        raise ValueError(f"not a cell address: {ref!r}")
    return int(m.group(2)), col_index(m.group(1))


def unquote_sheet(raw: str) -> str:
    """A sheet name as a formula writes it before "!" -> the name: "'It''s'" -> "It's"."""
    if len(raw) >= 2 and raw[0] == "'" and raw[-1] == "'":
        return raw[1:-1].replace("''", "'")
    return raw


def parse_range(text: str) -> tuple[str | None, int, int, int, int]:
    """"'My sheet'!$B$6:$B$9", "Numerical!B6" or "B6:C9" -> (sheet or None, r1, c1, r2, c2),
    the corners as written (a single cell is a range of one)."""
    m = _SHEET_RANGE.fullmatch(text.strip())
    if not m:
        raise ValueError(f"not a cell or range address: {text[:60]!r}")
    sheet, c1, r1, c2, r2 = m.groups()
    r1, c1 = int(r1), col_index(c1)
    r2, c2 = (int(r2), col_index(c2)) if c2 else (r1, c1)
    return (None if sheet is None else unquote_sheet(sheet)), r1, c1, r2, c2
