"""Who reads each formula cell: the inverse of the references of a compiled workbook.

:class:`Readers` indexes, once, every formula cell of the book by what it refers to (each
shape's references moved to the cell, as the compiler compiled them), and answers
``readers(cells)`` (one level), ``dependents(cells)`` (transitively) and ``needed`` (which
cells of a re-run a set of wanted cells needs). A cell is ``(sheet, row, col)``.
"""

from __future__ import annotations

import bisect
from collections import defaultdict

from .colruns import RunIndex, cells_of
from .compile import range_at

#: A range spanning more columns than this is indexed once, not column by column.
WIDE_COLUMNS = 64


class Readers:
    """The readers of every cell of a compiled workbook (engine.program's dependency view)."""

    def __init__(self, cells: dict, refs_of: dict, volatile: set, spilled_of: dict):
        self.cells, self.refs_of, self.volatile = cells, refs_of, volatile
        self.spilled_of = spilled_of
        self._index = None
        self._runs = None

    def index(self):
        """(single, ranges, wide, volatile, fixed) over every formula cell of the book: who
        reads each cell (sheet, row, col) by a one-cell reference with a relative row or
        column, who reads each column (sheet, col) of a range as (top, bottom, reader), the
        readers of wide ranges, the cells whose references are known only when they run, and
        who reads each cell by an absolute one-cell reference, as lists of the cells of each
        shape that has one (a parameter cell is read so by every row of a table: one entry
        per shape, not per row). Built once, on first use, one index for all sheets (a cell
        of a table is read from several sheets)."""
        if self._index is not None:
            return self._index
        single: dict = {}
        ranges: dict = {}
        wide: list = []
        volatile: list = []
        fixed: dict = {}
        split: dict = {}             # closure -> split_refs of its references
        members: dict = {}           # (sheet, closure) -> its cells
        refs_of, vol = self.refs_of, self.volatile
        get = single.get
        for sheet, cs in self.cells.items():
            for (r, c), (fn, dr, dc) in cs.items():
                refs = split.get(fn)
                if refs is None:
                    refs = split[fn] = split_refs(refs_of.get(fn))
                me = (sheet, r, c)
                if fn in vol:
                    volatile.append(me)
                ones, areas, absolute = refs
                if absolute:
                    mine = members.get((sheet, fn))
                    if mine is None:
                        mine = members[(sheet, fn)] = [me]
                        for k in absolute:
                            fixed.setdefault(k, []).append(mine)
                    else:
                        mine.append(me)
                for sh, r1, c1, a1, b1 in ones:
                    k = (sh, r1 if a1 else r1 + dr, c1 if b1 else c1 + dc)
                    lst = get(k)
                    if lst is None:
                        single[k] = [me]
                    else:
                        lst.append(me)
                for sh, r1, c1, r2, c2, flags in areas:
                    a, b, e, f = range_at(r1, c1, r2, c2, flags, dr, dc)
                    if f - b > WIDE_COLUMNS:
                        wide.append((sh, a, b, e, f, me))
                    else:
                        for col in range(b, f + 1):
                            ranges.setdefault((sh, col), []).append((a, e, me))
        self._index = (single, ranges, wide, volatile, fixed)
        return self._index

    def run_index(self) -> RunIndex | None:
        """The same view a column run at a time (engine.colruns), built once, on first use;
        None for a book with dynamic arrays (a spilled cell is read through its anchor, which
        the runs do not follow)."""
        if self.spilled_of:
            return None
        if self._runs is None:
            self._runs = RunIndex(self.cells, self.refs_of, split_refs, WIDE_COLUMNS)
        return self._runs

    def volatile_cells(self) -> list:
        return list(self.index()[3]) if self.volatile else []

    def dependents(self, cells) -> set:
        """Every formula cell that depends on any of ``cells``, transitively."""
        runs = self.run_index()
        if runs is not None:
            return cells_of(runs.dependents(cells))
        return self.dependents_by_cell(cells)

    def dependents_by_cell(self, cells) -> set:
        """:meth:`dependents` one cell at a time, through the per-cell index."""
        single, ranges, wide, _, fixed = self.index()
        out: set = set()
        todo = list(cells)
        left: dict = {}              # column ranges not yet met, per (sheet, col)
        spilled = self.spilled_of
        pop, push, add = todo.pop, todo.append, out.add
        sget, rget, fget = single.get, ranges.get, fixed.get
        while todo:
            x = pop()
            if x in spilled:            # an anchor: the cells it spilled are read too
                todo.extend(spilled[x])
            hit = sget(x)
            if hit:
                for d in hit:
                    if d not in out:
                        add(d)
                        push(d)
            shared = fget(x)
            if shared:
                for hit in shared:
                    for d in hit:
                        if d not in out:
                            add(d)
                            push(d)
            if ranges or wide:
                sh, r, c = x
                key = (sh, c)
                lst = left.get(key)
                if lst is None:
                    lst = rget(key)
                if lst:
                    keep = []
                    for a, e, d in lst:
                        if a <= r <= e:
                            if d not in out:
                                add(d)
                                push(d)
                        elif d not in out:
                            keep.append((a, e, d))
                    left[key] = keep
                for s2, a, b, e, f, d in wide:
                    if s2 == sh and a <= r <= e and b <= c <= f and d not in out:
                        add(d)
                        push(d)
        return out

    def readers(self, cells, besides=None) -> set:
        """The formula cells that refer to any of ``cells`` directly (one level), less those
        of ``besides`` (an engine.colruns.LeftOut), where given."""
        runs = self.run_index()
        if runs is not None:
            return runs.readers(cells, besides)
        out = self.readers_by_cell(cells)
        return out.difference(besides.cells) if besides is not None else out

    def readers_by_cell(self, cells) -> set:
        """:meth:`readers` through the per-cell index."""
        single, ranges, wide, _, fixed = self.index()
        out: set = set()
        by_col: dict = defaultdict(list)
        get, fget = single.get, fixed.get
        for x in cells:
            hit = get(x)
            if hit:
                out.update(hit)
            shared = fget(x)
            if shared:
                for hit in shared:
                    out.update(hit)
            by_col[(x[0], x[2])].append(x[1])
        if wide:
            for s2, a, b, e, f, d in wide:
                if any(s2 == sh and a <= r <= e and b <= c <= f for sh, r, c in cells):
                    out.add(d)
        for key, rows in by_col.items():
            lst = ranges.get(key)
            if not lst:
                continue
            rows.sort()
            for a, e, d in lst:
                i = bisect.bisect_left(rows, a)
                if i < len(rows) and rows[i] <= e:
                    out.add(d)
        return out

    def needed(self, ranked: list, want) -> list:
        """The cells of ``ranked`` (a dependency order) that a cell of ``want`` needs: a cell
        is needed when it is wanted or a needed cell reads it, so one pass from the last
        cell back decides each (a reader comes after what it reads)."""
        single, ranges, wide, _, fixed = self.index()
        wanted = set(want)
        needed: set = set()
        sget, rget, fget = single.get, ranges.get, fixed.get
        for sh, k in reversed(ranked):
            x = (sh,) + k
            if x in wanted:
                needed.add(x)
                continue
            hit = sget(x)
            if hit and not needed.isdisjoint(hit):
                needed.add(x)
                continue
            shared = fget(x)
            if shared and not all(needed.isdisjoint(hit) for hit in shared):
                needed.add(x)
                continue
            r, c = k
            for a, e, d in rget((sh, c), ()):
                if a <= r <= e and d in needed:
                    needed.add(x)
                    break
            else:
                for s2, a, b, e, f, d in wide:
                    if s2 == sh and a <= r <= e and b <= c <= f and d in needed:
                        needed.add(x)
                        break
        return [x for x in ranked if (x[0],) + x[1] in needed]


def split_refs(entry) -> tuple:
    """A shape's references as (one-cell refs with a relative row or column (sheet, row,
    col, $row, $col), range refs, the cells of its absolute one-cell refs)."""
    ones, areas, absolute = [], [], []
    for ref in (entry[0] if entry else ()):
        sh, r1, c1, r2, c2, (a1, b1, a2, b2) = ref
        if r1 == r2 and c1 == c2 and a1 == a2 and b1 == b2:
            if a1 and b1:
                if (sh, r1, c1) not in absolute:
                    absolute.append((sh, r1, c1))
            else:
                ones.append((sh, r1, c1, a1, b1))
        else:
            areas.append(ref)
    return tuple(ones), tuple(areas), tuple(absolute)


__all__ = ["Readers", "WIDE_COLUMNS"]
