"""Excel 365 dynamic arrays: a formula whose value is an array spills it from its own cell (the
anchor) over the cells below and to the right, as Excel does and stores it.

Excel writes such a cell as an array formula (``<f t="array" ref="E2:E200">``) carrying the
dynamic-array cell metadata (``cm``, XLDAPR in ``xl/metadata.xml``), and the spilled values as
plain cached values of the cells of ``ref``; the reader (xlsx.reader) gives the anchors as
``SheetData.dynamic_arrays`` and those cached values as ``cached``, not as constants.

The anchor is evaluated once, as an array; each cell of its spill gets its element and reads,
for every other formula, like any cell. The spill is the array's own size, whatever ``ref``
the file stored. A spill that would cover a constant or another formula's cell is #SPILL! in
the anchor, and spills nothing. ``ANCHORARRAY(E2)`` (Excel's ``E2#``) is the anchor's spill
range. A spill cell read before its anchor was computed makes the anchor computed first.
"""

from __future__ import annotations

from .address import cell_name
from .schedule import stored
from .values import MAX_COL, MAX_ROW, NA, REF, Array, Range, XlErr

SPILL = "#SPILL!"
#: The largest array an anchor spills (Excel's limit is the sheet; this keeps a crafted
#: SEQUENCE(1E6, 1E4) from taking the memory): larger is #SPILL!.
MAX_SPILL_CELLS = 2_000_000


def grid(v):
    """An anchor's value as rows of values: an Array's rows, a Range's cells, or one value."""
    if type(v) is Array:
        return v.rows
    if type(v) is Range:
        if v.size > MAX_SPILL_CELLS:
            return None
        return v.rows()
    return [[v]]


class Spills:
    """The dynamic arrays of one evaluation. ``anchors``: title -> {(row, col): stored ref}."""

    def __init__(self, book, anchors: dict, fixed: dict | None = None):
        self.book = book
        #: title -> anchors of legacy array formulas over several cells: they fill the
        #: range the file stored (``anchors``), not the result's size
        self.fixed = {t: set(a) for t, a in (fixed or {}).items() if a}
        self.pending = {t: set(a) for t, a in anchors.items() if a}
        self.anchors = {t: dict(a) for t, a in anchors.items() if a}
        #: title -> {anchor: (r1, c1, r2, c2)}, the spill of each anchor computed
        self.ranges: dict = {t: {} for t in self.anchors}

    def _occupied(self, sheet: str, key) -> bool:
        """A cell that holds its own content: a constant or a formula (not another spill)."""
        book = self.book
        return key in book.constants.get(sheet, ()) or key in book.formulas.get(sheet, ())

    def closure(self, sheet: str, row: int, col: int, fn):
        """The compiled cell of an anchor: ``fn`` (its formula, evaluated as an array), spilled
        into the book; the anchor's own value is the array's first element."""
        book = self.book

        if (row, col) in self.fixed.get(sheet, ()):
            return self._fixed_closure(sheet, row, col, fn)

        def f(dr, dc):
            self.pending[sheet].discard((row, col))
            ranges = self.ranges[sheet]
            ranges[(row, col)] = (row, col, row, col)
            rows = grid(fn(dr, dc))
            h = len(rows) if rows else 0
            w = len(rows[0]) if h else 0
            if h == 0 or w == 0:
                return XlErr(SPILL)
            if h * w > MAX_SPILL_CELLS or row + h - 1 > MAX_ROW or col + w - 1 > MAX_COL:
                return XlErr(SPILL)
            targets = [(row + i, col + j) for i in range(h) for j in range(w) if i or j]
            if any(self._occupied(sheet, k) for k in targets):
                return XlErr(SPILL)
            vals = book.values[sheet]
            for (r, c) in targets:
                vals[(r, c)] = stored(rows[r - row][c - col], (sheet, r, c), cell_name)
            book.add_populated(sheet, targets)
            ranges[(row, col)] = (row, col, row + h - 1, col + w - 1)
            return rows[0][0]
        return f

    def _fixed_closure(self, sheet: str, row: int, col: int, fn):
        """A legacy array formula over the range (row, col):(r2, c2) the file stored: each
        cell its element of the result; a one-row or one-column result repeated across the
        range, and #N/A past a larger result's edge, as Excel fills it. A stored range of
        more than MAX_SPILL_CELLS cells (a crafted file's) is #SPILL! in the anchor, filling
        nothing."""
        book = self.book
        _, _, r2, c2 = self.anchors[sheet][(row, col)]
        h, w = r2 - row + 1, c2 - col + 1

        def f(dr, dc):
            self.pending[sheet].discard((row, col))
            self.ranges[sheet][(row, col)] = (row, col, row, col)
            if h * w > MAX_SPILL_CELLS:
                return XlErr(SPILL)
            self.ranges[sheet][(row, col)] = (row, col, r2, c2)
            rows = grid(fn(dr, dc))
            if not rows or not rows[0]:
                rows = [[XlErr(NA)]]
            rh, rw = len(rows), len(rows[0])
            vals = book.values[sheet]
            targets = []
            for i in range(h):
                for j in range(w):
                    if i or j:
                        ii, jj = (0 if rh == 1 else i), (0 if rw == 1 else j)
                        v = rows[ii][jj] if ii < rh and jj < rw else XlErr(NA)
                        vals[(row + i, col + j)] = stored(v, (sheet, row + i, col + j),
                                                          cell_name)
                        targets.append((row + i, col + j))
            book.add_populated(sheet, targets)
            return rows[0][0]
        return f

    def reset(self) -> None:
        """Every anchor to compute again (the book's values were reset)."""
        self.pending = {t: set(a) for t, a in self.anchors.items()}
        self.ranges = {t: {} for t in self.anchors}

    def ensure(self, sheet: str, r2: int = MAX_ROW, c2: int = MAX_COL) -> None:
        """Compute the anchors of ``sheet`` not computed yet whose spill may reach into rows
        up to ``r2`` and columns up to ``c2`` (a spill goes down and right of its anchor):
        before those cells are read or listed."""
        anchors = self.pending.get(sheet)
        if anchors:
            demand = self.book.demand
            for key in sorted(anchors):
                if key in anchors and key[0] <= r2 and key[1] <= c2:
                    demand(sheet, key)

    def missing(self, sheet: str, key):
        """The value of a cell that is neither computed nor a pending formula: a spill cell
        once the anchors that may reach it are computed, else blank (None)."""
        if not self.pending.get(sheet):
            return None
        self.ensure(sheet, key[0], key[1])
        return self.book.values[sheet].get(key)

    def range_of(self, sheet: str, row: int, col: int):
        """ANCHORARRAY: the spill range of the anchor at (row, col), as a Range; the anchor's
        error when it did not spill; #REF! for a cell that is no anchor."""
        if (row, col) not in self.anchors.get(sheet, ()):
            return XlErr(REF)
        v = self.book.get(sheet, row, col)            # computes the anchor first
        r1, c1, r2, c2 = self.ranges[sheet][(row, col)]
        if type(v) is XlErr and (r1, c1) == (r2, c2):
            return v
        return Range(self.book, sheet, r1, c1, r2, c2)

    def cells(self):
        """(sheet, anchor (row, col), (row, col)) of every cell of every spill computed, the
        anchor's own cell included."""
        for sheet, ranges in self.ranges.items():
            for anchor, (r1, c1, r2, c2) in ranges.items():
                for r in range(r1, r2 + 1):
                    for c in range(c1, c2 + 1):
                        yield sheet, anchor, (r, c)

    def spilled(self) -> dict:
        """title -> {anchor: (r1, c1, r2, c2)} of the anchors that spilled."""
        return {t: dict(r) for t, r in self.ranges.items() if r}
