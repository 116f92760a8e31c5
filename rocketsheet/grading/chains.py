"""The recurrences of a workbook: chains of cells, each the previous one plus something.

A speed column is such a chain (V = V_prev + a dt), so is a height column and a time column
(t = t_prev + dt). A chain is found on the cell graph, not on sheet columns: it may run down
a column, across a row, over several sheets, or be cut into blocks (a burn table and a coast
table): the first cell of each block reads the last one of the block before. A hole of a
cell or two (a deleted or wrong cell) does not end a chain.
"""

from __future__ import annotations

from collections import Counter
from itertools import islice
from operator import lt

from ..engine.parse import children
from ..sheets import layout
from . import trees as T
from .accumulation import accumulation_nodes, adjacent_sum, running_sum

#: fewest cells of a chain that make a table
MIN_ROWS = 8
#: the builder's own sheets of flights (sheets/runs.py writes its tables as running sums so
#: that no column reads its own previous row): no team's table, not searched for one
REPORT_SHEETS = frozenset({layout.RUNS_TITLE, layout.FLIGHTS_TITLE})


class _Moved:
    """A shape's increment terms, moved to one cell when first read. ``shared`` is one dict
    for every cell of the shape: what is read from the terms themselves is found there once
    (``inc_cells``, ``grading.table``'s factors), and only its references are moved."""

    __slots__ = ("terms", "dr", "dc", "_done", "shared", "cells")

    def __init__(self, terms, dr, dc, shared=None):
        self.terms, self.dr, self.dc, self._done = terms, dr, dc, None
        self.cells = None                # inc_cells, kept: the table search asks again
        self.shared = {} if shared is None else shared

    def __iter__(self):
        if self._done is None:
            from ..engine.program import _shift
            self._done = [(s, _shift(t, self.dr, self.dc)) for s, t in self.terms] \
                if (self.dr or self.dc) else list(self.terms)
        return iter(self._done)

    def cell_at(self, n):
        """The reference node ``n`` of the terms, moved to this cell: (sheet, row, col), or
        None where it is not one cell there."""
        _, sh, r1, c1, r2, c2, (a1, b1, a2, b2) = n
        dr, dc = self.dr, self.dc
        if dr:
            r1, r2 = (r1 if a1 else r1 + dr), (r2 if a2 else r2 + dr)
        if dc:
            c1, c2 = (c1 if b1 else c1 + dc), (c2 if b2 else c2 + dc)
        return (sh, r1, c1) if r1 == r2 and c1 == c2 else None


def _refs(n, out: list) -> list:
    """Every reference node of ``n``, in the order trees.cells meets them."""
    if n[0] == "ref":
        out.append(n)
    for x in children(n):
        _refs(x, out)
    return out


def find_chains(program) -> list:
    """Every chain of MIN_ROWS cells or more: [(cells, increments)] where ``cells`` starts
    with the seed (the cell the first formula adds to) and ``increments[i]`` holds the
    increment terms of cells[i] (None for the seed)."""
    pred: dict = {}
    inc: dict = {}
    shapes: dict = {}            # one analysis per formula shape, moved to each cell
    lags: dict = {}              # formula shape -> the offset of the cell a lag cell copies
    runs = program.column_runs()
    by_sheet: dict = {}
    for run in runs or ():
        by_sheet.setdefault(run.sheet, []).append(run)
    for sheet, cs in program.cells.items():
        ids = program.shape_keys.get(sheet) or {}
        if runs is None:
            _links(program, sheet, cs, ids, shapes, pred, inc)
            continue
        # a column run at a time: most runs are of shapes that add to no cell, and are
        # passed over whole; the cells of the others are then taken in the sheet's order
        mine: dict = {}
        order = []
        for run in by_sheet.get(sheet, ()):
            sid = ids.get((run.top, run.col))
            if sid is None:              # a cell of its own (an array formula)
                order.append((run, None))
                continue
            hit = mine.get(sid)
            if hit is None:
                hit = mine[sid] = _shape(program, sheet, run.top, run.col, sid, shapes)
            if hit[2] is not None:
                order.append((run, hit))
        if not order:
            continue
        if len(order) > 1 and not _in_row_order(cs):
            # a sheet whose cells were not read in row order (its XML's): the cells in
            # their own order, as the rest of the search meets them
            wanted = {(r, run.col) for run, _ in order for r in range(run.top, run.bottom + 1)}
            _links(program, sheet, [k for k in cs if k in wanted], ids, shapes, pred, inc)
            continue
        found = ([], [], [], [])          # each linked cell's place, cell, pred, terms
        for run, hit in order:
            if hit is not None:
                _run_links(sheet, run.col, run.top, run.bottom, hit, found)
                continue
            for r in range(run.top, run.bottom + 1):
                _run_links(sheet, run.col, r, r, _shape(program, sheet, r, run.col, None,
                                                        shapes), found)
        places, xs, ps, moved = found
        # in row order, as the sheet's cells are: a sort of the places, which merges the
        # runs' rows, and the cells' links added in that order
        at = sorted(range(len(places)), key=places.__getitem__)
        xs = [xs[i] for i in at]
        pred.update(zip(xs, [ps[i] for i in at]))
        inc.update(zip(xs, [moved[i] for i in at]))
    for x, p in pred.items():
        if p not in pred:        # a chain's seed, or a lag cell: V + a dt over V_prev
            pred[x] = _through_lag(program, p, lags)
    succ: dict = {}
    for x, p in pred.items():
        xs = succ.get(p)
        if xs is None:
            succ[p] = [x]
        else:
            xs.append(x)
    chains = []
    after = succ.get
    branches: list = []          # (cell, successor) passed over where a chain forks
    for p, xs in succ.items():
        if p in pred:
            continue                         # not a start: p is inside a chain
        for x in xs:
            chains.append(_walk(program, p, x, after, inc, branches))
    # a branch the walk passed over (a coast block that reads the speed two rows up, not the
    # burn block's last): its own chain from the fork, which _merge may join on
    while branches:
        p, x = branches.pop()
        chains.append(_walk(program, p, x, after, inc, branches))
    chains = _merge(program, chains)
    return [c for c in chains if len(c[0]) >= MIN_ROWS]


def _walk(program, p, x, after, inc, branches) -> tuple:
    """(cells, increments) of the chain from the seed ``p`` through ``x``, on along the
    successors; at a fork the successor of the same shape goes on, and the others are
    appended to ``branches``."""
    # no cell comes twice: each has one cell before it (pred), the walk takes a cell only
    # after that one, and the start has none, so the first cell met again would need the
    # one before it met again first
    cells = [p, x]
    append = cells.append
    cur = x
    options = after(cur)
    while options is not None:
        if len(options) == 1:
            nxt = options[0]
        else:
            nxt = _next(program, cur, options)
            if nxt is None:
                break
            branches.extend((cur, o) for o in options if o != nxt)
        cur = nxt
        append(cur)
        options = after(cur)
    incs = [None]
    incs += map(inc.__getitem__, cells[1:])      # the seed's is None
    return cells, incs


def _through_lag(program, p, memo: dict):
    """The cell a lag cell copies (V_prev = V of the row before, a column of its own that
    the speed adds to): a formula that is one relative reference to another cell on its
    sheet, one row or column back; else ``p`` itself. ``memo``: formula shape -> the
    reference's offset (None: no lag), so a filled-down column is read once."""
    if not program.is_formula(p):
        return p
    key = program.shape_key(p)
    off = memo.get(key, False) if key is not None else False
    if off is False:
        t = program.tree(p)
        off = None
        if t is not None and T.is_cell(t) and not any(t[6]) and t[1] == p[0]:
            off = (t[2] - p[1], t[3] - p[2])
        if key is not None:
            memo[key] = off
    if off is None or (off[0] == -1) == (off[1] == -1):   # the row before, or the column
        return p
    return (p[0], p[1] + off[0], p[2] + off[1])


def _in_row_order(cells) -> bool:
    """Whether the (row, col) keys of ``cells`` (each once) come in row order: each after the
    one before, one comparison a key and no sorted copy of a sheet's 100 000 keys."""
    keys = list(cells)
    return all(map(lt, keys, islice(keys, 1, None)))


def _shape(program, sheet, r, c, sid, shapes):
    """(row, col, accumulation, shared) of the shape of cell (r, c), analysed at the first
    of its cells met."""
    key = (sheet, sid) if sid is not None else (sheet, r, c)
    hit = shapes.get(key)
    if hit is None:
        x = (sheet, r, c)
        t = program.tree(x)
        acc = accumulation_nodes(t) if t is not None else None
        if acc is None and t is not None:
            acc = adjacent_sum(program, t, sheet, r, c)
        if acc is None and sheet not in REPORT_SHEETS:
            acc = running_sum(t, sheet, r, c)
        hit = shapes[key] = (r, c, acc, {})
    return hit


#: a cell's place in row order: its row times this plus its column (a column is below 2^15)
_ROW_PLACE = 1 << 20


def _run_links(sheet, col, top, bottom, hit, out: tuple) -> None:
    """Rows top..bottom of column ``col``, cells of the shape ``hit`` (as _shape gives it)
    that add to another: appended to the lists ``out``, (each cell's place in row order,
    the cell, the cell it adds to, its increment terms)."""
    r0, c0, acc, shared = hit
    if acc is None:
        return
    node, rest = acc
    nsh, nr, nc, flags = node[1], node[2], node[3], node[6]
    dc = col - c0
    pc = nc if flags[1] else nc + dc        # the node moved to each cell, as _shift moves it
    rows = range(top, bottom + 1)
    if nsh == sheet and pc == col:          # a cell that adds to itself is no link
        if not flags[0]:
            if nr == r0:                    # every row's own cell
                return
        elif top <= nr <= bottom:
            rows = [r for r in rows if r != nr]
    places, xs, ps, moved = out
    places += [r * _ROW_PLACE + col for r in rows]
    xs += [(sheet, r, col) for r in rows]
    ps += [(nsh, nr, pc) for r in rows] if flags[0] else [(nsh, nr + r - r0, pc) for r in rows]
    moved += [_Moved(rest, r - r0, dc, shared) for r in rows]


def _links(program, sheet, keys, ids, shapes, pred, inc) -> None:
    """Each cell of ``keys`` (row, col) of ``sheet`` whose formula adds to another cell:
    that cell in ``pred``, the increment terms in ``inc``."""
    mine: dict = {}              # this sheet's shapes by id: most cells are no chain's
    for rc in keys:
        sid = ids.get(rc)
        hit = mine.get(sid) if sid is not None else None
        if hit is None:
            hit = _shape(program, sheet, rc[0], rc[1], sid, shapes)
            if sid is not None:
                mine[sid] = hit
        r0, c0, acc, shared = hit
        if acc is None:
            continue
        r, c = rc
        x = (sheet, r, c)
        node, rest = acc
        dr, dc = r - r0, c - c0
        # the node moved to this cell, as _shift moves it: its first corner
        p = (node[1], node[2] if node[6][0] else node[2] + dr,
             node[3] if node[6][1] else node[3] + dc)
        if p == x:
            continue
        pred[x] = p
        inc[x] = _Moved(rest, dr, dc, shared)


def _merge(program, chains) -> list:
    """Chains that continue one another across a hole of a cell or two (a deleted or wrong
    cell breaks the recurrence there): joined, the hole's cells included."""
    def step(cells):
        if len(cells) == 2:                  # most chains: one step, no count to make
            a, b = cells
            return (b[1] - a[1], b[2] - a[2]) if a[0] == b[0] else None
        d = Counter((b[1] - a[1], b[2] - a[2]) for a, b in zip(cells, cells[1:]) if a[0] == b[0])
        return d.most_common(1)[0][0] if d else None
    starts, forks = {}, {}
    for i, (cells, _) in enumerate(chains):
        starts.setdefault(cells[0], i)
        forks.setdefault(cells[1], i)    # a branch: its seed inside another chain
    merged, used = [], set()
    for i, (cells, incs) in enumerate(chains):
        if i in used:
            continue
        cells, incs = list(cells), list(incs)
        while True:
            st = step(cells)
            if st is None:
                break
            last = cells[-1]
            nxt = None
            for gap in (1, 2, 3):
                x = (last[0], last[1] + gap * st[0], last[2] + gap * st[1])
                j = starts.get(x)
                if j is not None and j not in used and j != i and step(chains[j][0]) == st:
                    nxt = (j, gap, 0)
                    break
                j = forks.get(x)
                if j is not None and j not in used and j != i and \
                        chains[j][0][0] in cells[-4:] and step(chains[j][0][1:]) == st:
                    nxt = (j, gap, 1)            # its seed is already in this chain
                    break
            if nxt is None:
                break
            j, gap, skip = nxt
            # a branch goes on from the end as the walk goes on from a block's last cell to
            # the next block's first: the rows between are no table's
            holes = [] if skip else \
                [(last[0], last[1] + k * st[0], last[2] + k * st[1]) for k in range(1, gap)]
            cells += holes + list(chains[j][0][skip:])
            incs += [None] * len(holes) + list(chains[j][1][skip:])
            used.add(j)
        used.add(i)
        merged.append((cells, incs))
    return merged


def _next(program, cur, options):
    if len(options) == 1:
        return options[0]
    sid = program.shape_id(cur)
    same = [x for x in options if program.shape_id(x) == sid and x[0] == cur[0]]
    if same:
        return min(same, key=lambda x: abs(x[1] - cur[1]) + abs(x[2] - cur[2]))
    return min(options, key=lambda x: (x[0] != cur[0], abs(x[1] - cur[1]) + abs(x[2] - cur[2])))


def inc_cells(incs) -> list:
    """Every one-cell reference of the increment terms, in order, once each (not to be
    changed: a shape's moved terms keep it)."""
    out = []
    if type(incs) is _Moved:
        if incs.cells is not None:
            return incs.cells
        refs = incs.shared.get("refs")
        if refs is None:
            refs = incs.shared["refs"] = [n for _, t in incs.terms for n in _refs(t, [])]
        for n in refs:
            c = incs.cell_at(n)
            if c is not None and c not in out:
                out.append(c)
        incs.cells = out
        return out
    for _, t in incs or ():
        T.cells(t, out)
    return out


# ----------------------------------------------------------------------------------------
# Tables: a speed chain and the height chain that reads it


def extend(program, cells, incs):
    """The chain with the cells before its first one and after its last one (at its own
    step) that hold numbers or formulas, across holes of a cell or two: a chain broken by a
    wrong or deleted cell is still one table."""
    if len(cells) < 3 or cells[1][0] != cells[2][0]:
        return cells, incs
    step = (cells[2][1] - cells[1][1], cells[2][2] - cells[1][2])
    if step == (0, 0):
        return cells, incs

    def walk(x, sign):
        out, holes = [], []
        while len(out) < 100_000:
            x = (x[0], x[1] + sign * step[0], x[2] + sign * step[1])
            if x[1] < 1 or x[2] < 1:
                break
            v = program.value(x)
            if program.is_formula(x) or isinstance(v, float):
                out += holes + [x]
                holes = []
            elif v is None and len(holes) < 2:
                holes.append(x)
            else:
                break
        return out
    # the cells around a seed away from the rows are not rows of the table
    before = [] if seed_apart(cells) else walk(cells[0], -1)
    after = walk(cells[-1], 1)
    before.reverse()
    return before + list(cells) + after, [None] * len(before) + list(incs) + [None] * len(after)


def orientation(cells) -> str:
    steps = Counter((b[1] - a[1] != 0, b[2] - a[2] != 0) for a, b in zip(cells, cells[1:])
                    if a[0] == b[0])
    return "row" if steps.get((False, True), 0) > steps.get((True, False), 0) else "column"


def line(x, orient):
    return (x[0], x[1]) if orient == "column" else (x[0], -x[2])


def line_index(scells) -> tuple:
    """(the orientation of ``scells``, line -> the indices j of the cells S(j) on it)."""
    orient = orientation(scells)
    at: dict = {}
    for j, x in enumerate(scells):
        at.setdefault(line(x, orient), []).append(j)
    return orient, at


def alignment(scells, hcells, lines=None) -> int:
    """j - i for the speed cell S(j) on the line (row, or column) of H(i), the most common.
    ``lines``: line_index(scells), where it is already made."""
    orient, at = lines if lines is not None else line_index(scells)
    votes = Counter()
    for i, x in enumerate(hcells):
        js = at.get(line(x, orient), [])
        for j in js:
            votes[j - i] += 1
    return votes.most_common(1)[0][0] if votes else 0


def step_of(a, b):
    return (a[0] == b[0], b[1] - a[1], b[2] - a[2])


def seed_apart(cells) -> bool:
    """Whether a chain's seed sits away from its rows (V0 = 0 in a header block above a table
    that starts at t = dt): not at the step its first cells take."""
    return len(cells) >= 3 and step_of(cells[0], cells[1]) != step_of(cells[1], cells[2])
