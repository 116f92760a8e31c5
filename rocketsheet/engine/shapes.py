"""Shapes: two formula cells share one when one's formula is the other's copied to its
position (its relative, R1C1, form). The fast engine compiles one closure per shape
(engine.core), and the grader tells filled-down columns by their shape numbers.

* :func:`shape_key`: a formula's relative shape as a key;
* :class:`Below`: the formula a cell further down its column has when it has the same shape
  as this one, so a filled-down column is matched by its text, not keyed cell by cell.
"""

from __future__ import annotations

import re

from .address import COLUMN, ROW_IN_TEXT, col_index

_SPLIT = re.compile(r'("(?:[^"]|"")*"|\'(?:[^\']|\'\')*\')')
#: A cell reference inside formula text, as the parser's tokens find it (specialised for speed:
#: one pass of re.split per formula; tests/test_address.py holds it to the parser).
_CELL = re.compile(rf"(?<![A-Za-z0-9_.$\]])(\$?)({COLUMN})(\$?)({ROW_IN_TEXT})(?![A-Za-z0-9_(!])")


_COLS: dict = {}


def _col_number(letters: str) -> int:
    n = _COLS.get(letters)
    if n is None:
        n = _COLS[letters] = col_index(letters)
    return n


def pieces(formula: str) -> list:
    """The formula split at its cell references: text, then 4 groups per reference ($,
    column, $, row), then text, ... (string literals and quoted names inside text pieces);
    joined, the pieces are the formula again."""
    if '"' in formula or "'" in formula:
        parts = _SPLIT.split(formula)
        pieces = [""]
        for i, part in enumerate(parts):
            if i % 2:                       # a string literal or quoted sheet name: text
                pieces[-1] += part
            else:
                more = _CELL.split(part)
                pieces[-1] += more[0]
                pieces.extend(more[1:])
        return pieces
    return _CELL.split(formula)


def key_of(pieces: list, formula: str, row: int, col: int):
    n = len(pieces)
    if n == 1:
        return formula
    key = list(pieces)
    cn = _COLS.get
    for i in range(1, n, 5):
        cl = key[i + 1]
        c = cn(cl) or _col_number(cl)
        key[i + 1] = c if key[i] else c - col
        rw = int(key[i + 3])
        key[i + 3] = rw if key[i + 2] else rw - row
    return tuple(key)


def shape_key(formula: str, row: int, col: int):
    """The formula's relative (R1C1) shape, as a key: the formula split at its cell
    references, each reference as its "$" flags and its column and row, written as offsets
    from (row, col) where relative. Two cells have equal keys when one's formula is the
    other's copied to its position. A formula with no reference is its own key."""
    return key_of(pieces(formula), formula, row, col)


class Below:
    """The formula a cell further down its column has if it has the same shape as this one:
    these pieces with every relative row d more. A cell whose text is that has the same shape
    key (the same references at the same places, each relative row d further: changing the
    digits of a row changes no match of _CELL while it stays 0 to 7 digits), so its key need
    not be computed. ``plain``: the shape compiles to one closure for every cell (no fallback,
    nothing outside the file, not volatile), so such a cell needs nothing but its offsets."""

    __slots__ = ("row", "fmt", "rows", "low", "high", "hit", "plain", "fn", "r0", "c0", "id",
                 "text_at", "const")

    def __init__(self, row, pieces, hit):
        self.row, self.hit = row, hit
        relative = {i + 3 for i in range(1, len(pieces), 5) if not pieces[i + 2]}
        self.rows = [int(pieces[i]) for i in sorted(relative)]
        self.fmt = "".join("%d" if i in relative else p.replace("%", "%%")
                           for i, p in enumerate(pieces))
        self.low = min(self.rows, default=0)
        self.high = max(self.rows, default=0)
        entry, self.id = hit
        fn, _, self.r0, self.c0, outside, volatile, _ = entry
        self.fn = fn
        self.plain = fn is not None and not outside and not volatile
        n = len(self.rows)
        if n == 0:
            self.const = self.fmt % ()
            self.text_at = self._same
        elif n == 1:
            self.text_at = self._one
        elif n == 2:
            self.text_at = self._two
        else:
            self.text_at = self._many

    def _fits(self, d: int) -> bool:
        return self.low + d >= 0 and self.high + d < 10_000_000

    def _same(self, r: int):
        """The text at row ``r`` of this column, or None (a row that would leave 0 to 7
        digits): with no relative row, the text itself (None above its row, as _many)."""
        return self.const if 0 <= r - self.row < 10_000_000 else None

    def _one(self, r: int):
        d = r - self.row
        x = self.rows[0] + d
        return self.fmt % x if 0 <= x < 10_000_000 else None

    def _two(self, r: int):
        d = r - self.row
        if self.low + d < 0 or self.high + d >= 10_000_000:
            return None
        return self.fmt % (self.rows[0] + d, self.rows[1] + d)

    def _many(self, r: int):
        d = r - self.row
        if not self._fits(d):
            return None
        return self.fmt % tuple([x + d for x in self.rows])


__all__ = ["Below", "key_of", "pieces", "shape_key"]
