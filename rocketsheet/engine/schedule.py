"""The book of cell values while a workbook is evaluated, and the order of evaluation.

Cells are computed in sheet and row order, each precedent on demand when it is met before its
own turn (so INDIRECT and OFFSET, whose precedents are known only when they run, need no
separate pass). A chain of on-demand precedents deeper than Python's stack, or a circular
reference, sends the book to :func:`order`: a full dependency order by an iterative search,
which also names the cells of a cycle.
"""

from __future__ import annotations

import bisect

from ..errors import Cycle
from .values import Range, XlErr, scalar

_MISSING = object()


class Book:
    """Cell values of a workbook while it is evaluated.

    ``constants``: title -> {(r, c): value}; ``formulas``: title -> {(r, c): text}.
    ``external_hits`` collects (sheet, row, col, text) of references to other files met while
    evaluating (INDIRECT's text): they are #REF!, never opened."""

    pending = None          #: title -> {(r, c): compiled cell} still to compute (on demand)
    spills = None           #: the dynamic arrays (engine.spill.Spills), when there are any
    #: (title, (r, c)) of each formula cell as it is computed, when a list: a dependency
    #: order (every precedent comes before its dependents), kept for re-evaluation
    trace = None
    #: bumped by every evaluation again (engine.program.rerun, the in-order retry): values a
    #: compiled name kept for a cell are valid within one epoch only
    epoch = 0

    def __init__(self, constants: dict, formulas: dict, names=None):
        self._canon = {t.upper(): t for t in constants}
        self.values: dict = {t: dict(v) for t, v in constants.items()}
        self.constants = constants
        self.formulas = formulas
        self.external_hits: list = []
        self.resolve_name = names or (lambda name, sheet: None)
        self._col_index: dict = {}       # sheet -> {col: sorted rows of populated cells}
        self._fcol_index: dict = {}      # sheet -> {col: sorted rows of formula cells}
        self._spilled: dict = {}         # sheet -> cells a dynamic array spilled into

    def _cols(self, sheet):
        cols = self._col_index.get(sheet)
        if cols is None:
            found: dict = {}
            for (r, c) in self.constants[sheet]:
                found.setdefault(c, []).append(r)
            for (r, c) in self.formulas.get(sheet, {}):
                found.setdefault(c, []).append(r)
            for (r, c) in self._spilled.get(sheet, ()):
                found.setdefault(c, []).append(r)
            cols = self._col_index[sheet] = {c: sorted(set(rs)) for c, rs in found.items()}
        return cols

    def add_populated(self, sheet: str, keys) -> None:
        """Cells a dynamic array spilled into: populated from now on, for ranges too."""
        self._spilled.setdefault(sheet, set()).update(keys)
        self._col_index.pop(sheet, None)

    def extent(self) -> tuple:
        """(last row, last column) holding a value or a formula on any sheet."""
        got = self.__dict__.get("_extent")
        if got is None:
            rows = cols = 0
            for cells in list(self.constants.values()) + list(self.formulas.values()):
                for r, c in cells:
                    if r > rows:
                        rows = r
                    if c > cols:
                        cols = c
            got = self._extent = (rows, cols)
        return got

    def has_sheet(self, name: str) -> bool:
        return name.upper() in self._canon

    def canonical(self, name: str) -> str:
        return self._canon[name.upper()]

    def get(self, sheet: str, r: int, c: int):
        """A cell's value (None when blank); a pending formula cell is computed first."""
        v = self.values[sheet].get((r, c), _MISSING)
        return self.demand(sheet, (r, c)) if v is _MISSING else v

    def demand(self, sheet: str, key: tuple):
        """get(sheet, *key) for a cell the caller just found missing from
        ``self.values[sheet]`` (absent, or marked as being computed): the one place a
        pending formula cell is computed on demand."""
        pending = self.pending
        if pending is None:
            return None
        cell = pending[sheet].pop(key, None)
        vals = self.values[sheet]
        if cell is None:
            if key in vals:                     # marked as being computed: a cycle
                raise Cycle([(sheet, key[0], key[1])])
            return None if self.spills is None else self.spills.missing(sheet, key)
        vals[key] = _MISSING                    # being computed
        try:
            v = cell[0](cell[1], cell[2])
        except BaseException:                   # never left marked: it is not computed
            vals.pop(key, None)
            raise
        if type(v) is not float:
            v = stored(v, (sheet,) + key, self.cell_name)
        vals[key] = v
        if self.trace is not None:
            self.trace.append((sheet, key))
        return v

    def populated(self, sheet, r1, c1, r2, c2):
        """(row, col, value) of the populated cells of a range, row by row; a pending
        formula cell is computed first (as get does)."""
        keys = self._keys_in(sheet, r1, c1, r2, c2)
        for k, v in zip(keys, self._read(sheet, keys)):
            yield k[0], k[1], v

    def values_in(self, sheet, r1, c1, r2, c2):
        """The values of populated(...), alone."""
        return self._read(sheet, self._keys_in(sheet, r1, c1, r2, c2))

    def _keys_in(self, sheet, r1, c1, r2, c2) -> list:
        """The populated (row, col) of a range, row by row."""
        if self.spills is not None:          # a spill not computed yet populates cells
            self.spills.ensure(sheet, r2, c2)
        cols = self._col_index.get(sheet) or self._cols(sheet)
        if c1 == c2:
            rows = cols.get(c1)
            if not rows:
                return []
            return [(r, c1) for r in rows[bisect.bisect_left(rows, r1):
                                          bisect.bisect_right(rows, r2)]]
        cells = []
        for c in sorted(c for c in cols if c1 <= c <= c2):
            rows = cols[c]
            for r in rows[bisect.bisect_left(rows, r1):bisect.bisect_right(rows, r2)]:
                cells.append((r, c))
        cells.sort()
        return cells

    def _read(self, sheet, keys):
        """The value of each cell of ``keys`` (None when blank), a pending formula cell
        computed on demand."""
        get = self.values[sheet].get
        demand = self.demand if self.pending is not None else None
        M = _MISSING
        for k in keys:
            v = get(k, M)
            if v is M:
                v = demand(sheet, k) if demand is not None else None
            yield v

    def formula_cells_in(self, sheet, r1, c1, r2, c2):
        cols = self._fcol_index.get(sheet)
        if cols is None:
            found: dict = {}
            for (r, c) in self.formulas.get(sheet, {}):
                found.setdefault(c, []).append(r)
            cols = self._fcol_index[sheet] = {c: sorted(rs) for c, rs in found.items()}
        for c, rows in cols.items():
            if c1 <= c <= c2:
                for r in rows[bisect.bisect_left(rows, r1):bisect.bisect_right(rows, r2)]:
                    yield (sheet, r, c)


def stored(v, key, cell_name):
    """A computed value as a cell holds it: blank -> 0, an error with its origin cell."""
    t = type(v)
    if t is float:
        return v
    if v is None:
        return 0.0
    if t is Range:
        v = scalar(v, key[1], key[2])
        return 0.0 if v is None else v
    if t is XlErr and v.origin is None:
        return XlErr(v.code, cell_name(*key))
    if t is int:
        return float(v)
    return v


def evaluate_on_demand(book: Book, cells: dict, cell_name, sequence=None) -> dict:
    """Compute every formula cell, in ``sequence`` (default: sheet and row order), any
    precedent not yet computed on demand. Raises RecursionError for an on-demand chain deeper
    than the stack, and Cycle for a circular reference."""
    book.pending = {t: dict(cs) for t, cs in cells.items()}
    book.cell_name = cell_name
    try:
        demand = book.demand
        if sequence is None:
            for sheet, pend in book.pending.items():
                for key in list(pend):
                    if key in pend:              # not yet computed on demand
                        demand(sheet, key)
        else:
            pending = book.pending
            for sheet, r, c in sequence:
                if (r, c) in pending[sheet]:
                    demand(sheet, (r, c))
    finally:
        book.pending = None
    return book.values


def order(deps: dict) -> list:
    """Cells in dependency order; raises Cycle with the cells of a cycle.

    Cells come in sheet and row order; one whose precedents are all done is taken at once,
    others by an iterative depth-first search (no recursion: 100 000 chained cells are fine).
    """
    state: dict = {}          # 1 = on the search path, 2 = done
    out = []
    append = out.append
    for start, ds in deps.items():
        if state.get(start) == 2:
            continue
        if all(state.get(d) == 2 or d not in deps for d in ds):
            state[start] = 2
            append(start)
            continue
        stack = [(start, iter(ds))]
        state[start] = 1
        path = [start]
        while stack:
            node, it = stack[-1]
            for d in it:
                s = state.get(d)
                if s is None:
                    if d not in deps:
                        continue
                    state[d] = 1
                    stack.append((d, iter(deps[d])))
                    path.append(d)
                    break
                if s == 1:
                    raise Cycle(path[path.index(d):])
            else:
                stack.pop()
                path.pop()
                state[node] = 2
                append(node)
    return out
