"""Who reads each formula cell, a column run at a time: engine.readers' dependents and needed
over blocks of cells instead of cells.

A **run** is a block of consecutive rows of one column whose cells share a compiled shape and
its anchor (a column of a time-step table filled down: 6 000 cells, one run). Every reference
of a run's cells moves with the row in the same way, so the cells of a run that read a block of
rows of another column are themselves a block of rows, found by arithmetic (a one-cell
reference) or by two binary searches (a range, whose ends are nondecreasing in the row), and a
dirty or needed set is a few row intervals per run. The answers are the same sets as the
per-cell walk of engine.readers (tests/engine/test_colruns_index.py holds them to it).
"""

from __future__ import annotations

import bisect
from itertools import repeat

from .compile import range_at


class Run:
    """Rows ``top``..``bottom`` of column ``col`` of ``sheet``, each cell the closure ``fn`` at
    offsets (``dr`` + row - top, ``dc``)."""

    __slots__ = ("sheet", "col", "top", "bottom", "fn", "dr", "dc")

    def __init__(self, sheet, col, top, fn, dr, dc):
        self.sheet, self.col, self.top, self.bottom = sheet, col, top, top
        self.fn, self.dr, self.dc = fn, dr, dc

    def rows_reading(self, ref, y1: int, y2: int):
        """(first, last) row of this run whose range ``ref`` (a shape's range reference) holds
        a row of y1..y2 in its columns, or None: both ends of the range are nondecreasing in
        the row (each is fixed or moves with it, and Excel's normalising of the corners takes
        a min and a max of them)."""
        r1, c1, r2, c2, flags = ref
        dr0, dc, top = self.dr - self.top, self.dc, self.top
        # the last row whose range starts at or above y2 ...
        lo, hi = top, self.bottom + 1
        while lo < hi:
            mid = (lo + hi) // 2
            if range_at(r1, c1, r2, c2, flags, dr0 + mid, dc)[0] <= y2:
                lo = mid + 1
            else:
                hi = mid
        last = lo - 1
        # ... and the first whose range ends at or after y1
        lo, hi = top, self.bottom + 1
        while lo < hi:
            mid = (lo + hi) // 2
            if range_at(r1, c1, r2, c2, flags, dr0 + mid, dc)[2] >= y1:
                hi = mid
            else:
                lo = mid + 1
        return (lo, last) if lo <= last else None

    def rows_read(self, ref, u: int, v: int) -> tuple:
        """(top, left, bottom, right) of what the range ``ref`` of rows u..v covers together:
        one rectangle, the range of each row moving at most one row from the row above's."""
        r1, c1, r2, c2, flags = ref
        dr0 = self.dr - self.top
        a, b, _, f = range_at(r1, c1, r2, c2, flags, dr0 + u, self.dc)
        e = range_at(r1, c1, r2, c2, flags, dr0 + v, self.dc)[2]
        return a, b, e, f


def column_runs(cells: dict) -> list:
    """The runs of the formula cells of a compiled book (``cells``: sheet -> (row, col) ->
    (closure, dr, dc)), every cell in exactly one run."""
    runs = []
    for sheet, cs in cells.items():
        open_: dict = {}                 # col -> the run that ends on the row above
        # in the book's order (row by row, as read): another order only cuts more runs
        for (r, c), (fn, dr, dc) in cs.items():
            run = open_.get(c)
            if run is not None and run.bottom == r - 1 and run.fn is fn and run.dc == dc \
                    and run.dr + (r - run.top) == dr:
                run.bottom = r
            else:
                run = open_[c] = Run(sheet, c, r, fn, dr, dc)
                runs.append(run)
    return runs


class RunIndex:
    """Who reads what, per run: ``column[(sheet, col)]`` holds (run, row offset) for a
    one-cell reference with a relative row (the run's row r reads row r + offset) and (run,
    range) for a range over the column; ``fixed[(sheet, col)]`` (row, run) for a cell every
    row of a run reads; ``wide`` (run, range) for a range wider than ``wide_columns``. And,
    the other way, each run's own references, for the cells a wanted cell needs."""

    def __init__(self, cells: dict, refs_of: dict, split_refs, wide_columns: int):
        self.runs = column_runs(cells)
        self.column: dict = {}
        self.fixed: dict = {}
        self.wide: list = []
        self.own: dict = {}              # run -> (one-cell (sheet, col, k) refs, cells, ranges)
        self.by_col: dict = {}           # (sheet, col) -> its runs, by top row
        #: runs that read their own column one row up (a recurrence, k = -1) or down (+1)
        self.down: set = set()
        self.up: set = set()
        split: dict = {}
        col_get, fixed_get = self.column.setdefault, self.fixed.setdefault
        for run in self.runs:
            self.by_col.setdefault((run.sheet, run.col), []).append(run)
            fn = run.fn
            refs = split.get(fn)
            if refs is None:
                refs = split[fn] = split_refs(refs_of.get(fn))
            ones, areas, absolute = refs
            dr, dc = run.dr, run.dc
            rel, cells_read, ranges = [], list(absolute), []
            for sh, r1, c1, a1, b1 in ones:
                col = c1 if b1 else c1 + dc
                if a1:                   # the same cell from every row of the run
                    cells_read.append((sh, r1, col))
                else:
                    k = r1 + dr - run.top
                    rel.append((sh, col, k))
                    if sh == run.sheet and col == run.col and k in (-1, 1):
                        (self.down if k == -1 else self.up).add(run)
                    col_get((sh, col), []).append((run, k))
            for sh, r, col in cells_read:
                fixed_get((sh, col), []).append((r, run))
            for sh, r1, c1, r2, c2, flags in areas:
                ref = (r1, c1, r2, c2, flags)
                _, b, _, f = range_at(r1, c1, r2, c2, flags, dr, dc)
                ranges.append((sh, ref))
                if f - b > wide_columns:
                    self.wide.append((sh, b, f, run, ref))
                else:
                    for col in range(b, f + 1):
                        col_get((sh, col), []).append((run, ref))
            self.own[run] = (rel, cells_read, ranges)
        for lst in self.by_col.values():
            lst.sort(key=lambda x: x.top)
        self.tops = {k: [x.top for x in lst] for k, lst in self.by_col.items()}

    def runs_over(self, sheet, col, y1: int, y2: int):
        """The runs of column ``col`` that hold a row of y1..y2."""
        tops = self.tops.get((sheet, col))
        if not tops:
            return ()
        lst = self.by_col[(sheet, col)]
        i = max(bisect.bisect_right(tops, y1) - 1, 0)
        out = []
        for run in lst[i:]:
            if run.top > y2:
                break
            if run.bottom >= y1:
                out.append(run)
        return out

    def dependents(self, cells) -> dict:
        """run -> the sorted row intervals [(first, last)] of it that depend on ``cells``
        (sheet, row, col), transitively."""
        dirty: dict = {}
        todo = [(sh, c, r, r) for sh, r, c in cells]
        down, up = self.down, self.up
        pop = todo.pop

        def mark(run, u, v):
            if u < run.top:
                u = run.top
            if v > run.bottom:
                v = run.bottom
            if u > v:
                return
            # a row that reads the row above makes every row below it dirty: at once, not
            # one row per step
            if run in down:
                v = run.bottom
            if run in up:
                u = run.top
            ivs = dirty.get(run)
            if ivs is None:
                dirty[run] = [(u, v)]
                todo.append((run.sheet, run.col, u, v))
                return
            for a, b in _add(ivs, u, v):
                todo.append((run.sheet, run.col, a, b))

        while todo:
            for run, u, v in self._reading(*pop()):
                mark(run, u, v)
        return dirty

    def _reading(self, sh, c, y1: int, y2: int):
        """(run, first row, last row) of the rows of each run that read a row of y1..y2 of
        column ``c`` of sheet ``sh`` (the rows of a one-cell reference not yet cut to the
        run's own)."""
        for run, k in self.column.get((sh, c), ()):
            if type(k) is int:
                yield run, y1 - k, y2 - k
            else:
                rows = run.rows_reading(k, y1, y2)
                if rows is not None:
                    yield run, rows[0], rows[1]
        for r, run in self.fixed.get((sh, c), ()):
            if y1 <= r <= y2:
                yield run, run.top, run.bottom
        for s2, b, f, run, ref in self.wide:
            if s2 == sh and b <= c <= f:
                rows = run.rows_reading(ref, y1, y2)
                if rows is not None:
                    yield run, rows[0], rows[1]

    def readers(self, cells, besides=None) -> set:
        """The formula cells that refer to any of ``cells`` (sheet, row, col) directly; less
        those of ``besides`` (a :class:`LeftOut`), where given."""
        out: set = set()
        skip = besides.intervals if besides is not None else {}
        # a block of rows of a column at a time (the grader asks for whole columns)
        for block in _blocks(cells):
            for run, u, v in self._reading(*block):
                u, v = max(u, run.top), min(v, run.bottom)
                if u <= v:
                    sh, c = run.sheet, run.col
                    ivs = skip.get((sh, c))
                    if ivs is None:
                        out.update((sh, x, c) for x in range(u, v + 1))
                        continue
                    # the rows of u..v between the intervals left out, without a look at
                    # each row of them (a table reads its own columns)
                    for a, b in ivs:
                        if b < u:
                            continue
                        if a > v:
                            break
                        out.update((sh, x, c) for x in range(u, a))
                        u = b + 1
                    out.update((sh, x, c) for x in range(u, v + 1))
        return out

    def needed(self, dirty: dict, want) -> dict:
        """run -> the row intervals of ``dirty`` (as :meth:`dependents` gives) that a cell of
        ``want`` needs: wanted, or read by a needed cell, through dirty cells only."""
        needed: dict = {}
        todo = []
        down, up = self.down, self.up

        def mark(run, u, v):
            for a, b in dirty.get(run, ()):
                if b < u or a > v:
                    continue
                # a needed row that reads the row above needs the dirty rows above it, up
                # to the first clean one: at once
                a = a if run in down else max(a, u)
                b = b if run in up else min(b, v)
                ivs = needed.get(run)
                if ivs is None:
                    needed[run] = [(a, b)]
                    todo.append((run, a, b))
                else:
                    for x in _add(ivs, a, b):
                        todo.append((run,) + x)

        for sh, c, u, v in _blocks(want):
            for run in self.runs_over(sh, c, u, v):
                mark(run, u, v)
        runs_over = self.runs_over
        while todo:
            run, u, v = todo.pop()
            rel, cells_read, ranges = self.own[run]
            for sh, col, k in rel:
                for other in runs_over(sh, col, u + k, v + k):
                    mark(other, u + k, v + k)
            for sh, r, col in cells_read:
                for other in runs_over(sh, col, r, r):
                    mark(other, r, r)
            for sh, ref in ranges:
                a, b, e, f = run.rows_read(ref, u, v)
                for col in range(b, f + 1):
                    for other in runs_over(sh, col, a, e):
                        mark(other, a, e)
        return needed


def kept_cells(runs, cells: dict, shape_keys: dict, keep, leave_out=()) -> list:
    """The formula cells (sheet, row, col) of the column runs ``runs`` (column_runs of
    ``cells``) that ``keep(run, sid)`` keeps, in the book's order, none of the sheets
    ``leave_out``; ``sid`` is the shape id (``shape_keys``: sheet -> (row, col) -> id) every
    cell of the run has, None where they have none or not one. A scan for a few formulas
    passes over a filled-down column whole."""
    by_sheet: dict = {}
    for run in runs:
        if run.sheet in leave_out:
            continue
        ids = shape_keys.get(run.sheet) or {}
        col = run.col
        sid = ids.get((run.top, col))
        if sid is not None and run.bottom > run.top and set(
                map(ids.get, zip(range(run.top + 1, run.bottom + 1), repeat(col)))) != {sid}:
            sid = None
        if keep(run, sid):
            by_sheet.setdefault(run.sheet, []).append(run)
    out = []
    for sheet, cs in cells.items():
        kept = by_sheet.get(sheet)
        if not kept:
            continue
        if all(run.bottom == run.top for run in kept):
            # runs come in the order of their first cells: one-cell runs in the book's order
            out += [(sheet, run.top, run.col) for run in kept]
        else:
            want = {(r, run.col) for run in kept for r in range(run.top, run.bottom + 1)}
            out += [(sheet, r, c) for (r, c) in cs if (r, c) in want]
    return out


def cells_of(intervals: dict) -> set:
    """The cells (sheet, row, col) of run -> row intervals."""
    return {(run.sheet, r, run.col) for run, ivs in intervals.items()
            for a, b in ivs for r in range(a, b + 1)}


class LeftOut:
    """Cells a readers() answer leaves out (a table's own, when the grader looks for the
    cells outside it that read it): the set, and its row intervals per column, made once for
    several questions."""

    __slots__ = ("cells", "intervals")

    def __init__(self, cells):
        self.cells = cells
        self.intervals = row_intervals(cells)


def row_intervals(cells) -> dict:
    """(sheet, col) -> the sorted disjoint intervals (first row, last row) of ``cells``."""
    rows: dict = {}
    for sh, r, c in cells:
        lst = rows.get((sh, c))
        if lst is None:
            rows[(sh, c)] = [r]
        else:
            lst.append(r)
    out = {}
    for key, lst in rows.items():
        lst.sort()
        ivs = []
        for r in lst:
            if ivs and r <= ivs[-1][1] + 1:
                if r > ivs[-1][1]:
                    ivs[-1][1] = r
            else:
                ivs.append([r, r])
        out[key] = [tuple(x) for x in ivs]
    return out


def _blocks(cells) -> list:
    """(sheet, col, first row, last row) of each block of consecutive rows of ``cells``."""
    out = []
    for sh, c, r in sorted({(sh, c, r) for sh, r, c in cells}):
        if out and out[-1][0] == sh and out[-1][1] == c and out[-1][3] == r - 1:
            out[-1][3] = r
        else:
            out.append([sh, c, r, r])
    return out


def drop(intervals: dict, cells) -> None:
    """Takes the cells (sheet, row, col) out of run -> row intervals, in place."""
    for sh, r, c in cells:
        for run in list(intervals):
            if run.sheet != sh or run.col != c or not run.top <= r <= run.bottom:
                continue
            out = []
            for a, b in intervals[run]:
                if a <= r <= b:
                    out += [x for x in ((a, r - 1), (r + 1, b)) if x[0] <= x[1]]
                else:
                    out.append((a, b))
            if out:
                intervals[run] = out
            else:
                del intervals[run]


def _add(ivs: list, u: int, v: int) -> list:
    """Adds rows u..v to the sorted disjoint intervals ``ivs`` (in place); returns the parts
    that were not in it."""
    new = []
    cur = u
    for a, b in ivs:
        if b < cur:
            continue
        if a > v:
            break
        if a > cur:
            new.append((cur, a - 1))
        cur = b + 1
        if cur > v:
            break
    if cur <= v:
        new.append((cur, v))
    if new:
        merged = []
        for a, b in sorted(ivs + new):
            if merged and a <= merged[-1][1] + 1:
                if b > merged[-1][1]:
                    merged[-1] = (merged[-1][0], b)
            else:
                merged.append((a, b))
        ivs[:] = merged
    return new


__all__ = ["Run", "RunIndex", "column_runs", "kept_cells", "cells_of", "drop", "LeftOut",
           "row_intervals"]
