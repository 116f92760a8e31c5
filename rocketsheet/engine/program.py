"""An evaluated workbook as a program: what each formula cell reads, and its evaluation again
with some inputs replaced.

:class:`Program` is built from a workbook and its :class:`~rocketsheet.engine.core.Evaluation`
and reuses the fast engine's compiled shapes (one closure per shape, called with each cell's
offsets). It answers:

* ``areas(cell)``, ``reads(cell)``: the rectangles a formula cell refers to (defined names
  resolved, as the compiler resolved them) and the populated cells in them;
* ``dependents(cells)``: every formula cell that depends on any of ``cells``, transitively
  (an index built once, on first use);
* ``tree(cell)``: the cell's formula as a parse tree, its references at the cell's own
  position and its defined names replaced by what they stand for (one parse per shape);
* ``rerun(changes, forced, want)``: the values again with some constant cells replaced
  (``changes``) and some formula cells held at a value (``forced``), computing only the
  formula cells that depend on them (and, with ``want``, only those the wanted cells need).
  The evaluation's own values are restored afterwards: a report always quotes the file's
  own values.

A cell is ``(sheet, row, col)``, the sheet as the workbook spells it.
"""

from __future__ import annotations

from collections import defaultdict

from .address import cell_name
from .colruns import LeftOut
from .compile import range_at
from .names import Names
from .parse import rebuild
from .plan import MISSING as _MISSING
from .plan import RerunPlan
from .readers import Readers
from .schedule import evaluate_on_demand, stored

class Program(RerunPlan):
    """The dependency structure of an evaluated workbook, and its re-evaluation (what a
    re-run computes and in which order: :class:`~rocketsheet.engine.plan.RerunPlan`)."""

    def __init__(self, wb, ev):
        compiled = getattr(ev, "compiled", None)
        shape_keys = getattr(ev, "shape_keys", None) or {}
        if compiled is None:         # formulas.ExcelModel's values: compile ours to re-run
            from .core import evaluate_fast
            own = evaluate_fast(wb, fallback=True)
            compiled, shape_keys = own.compiled, own.shape_keys
        self.wb = wb
        self.book = compiled.book
        self.cells = compiled.cells
        self.refs_of = compiled.refs_of
        self.volatile = compiled.volatile
        self.trace = compiled.trace
        self.values = self.book.values
        self.shape_keys = shape_keys
        self._names = Names(wb)
        self._trees: dict = {}
        self._cell_trees: dict = {}       # cell -> its tree at its own position
        self._skips: dict = {}            # compiled shape -> whether it may skip a reference
        #: tree keys whose OFFSET(ref, n, m) was read as the cell it points at (tree), which
        #: still reads a cell its references do not list (_may_skip)
        self._offset_keys: set = set()
        self._skip_cache: dict = {}       # see _reads_if_skipping
        self._pos = None
        self._all_traced = None           # see _traced_all
        self._flat = None                 # see _trace_cells
        self._closures: dict = {}
        self._dirty_cache: dict = {}
        #: Excel 365 dynamic arrays: each spilled cell -> its anchor, each anchor -> its
        #: spilled cells (a spilled cell is computed by its anchor, and read like any cell)
        self._anchor_of: dict = {}
        self._spilled_of: dict = defaultdict(list)
        spills = self.book.spills
        self._anchors = [(sh, r, c) for sh, a in (spills.anchors.items() if spills else ())
                         for r, c in a]
        for sh, anchor, key in (spills.cells() if spills is not None else ()):
            if key != anchor:
                self._anchor_of[(sh,) + key] = (sh,) + anchor
                self._spilled_of[(sh,) + anchor].append((sh,) + key)
        self._spilled_of = dict(self._spilled_of)
        self._who = Readers(self.cells, self.refs_of, self.volatile, self._spilled_of)

    # -- cells ---------------------------------------------------------------------------

    def is_formula(self, cell) -> bool:
        cs = self.cells.get(cell[0])
        return cs is not None and (cell[1], cell[2]) in cs

    def value(self, cell):
        vals = self.values.get(cell[0])
        return None if vals is None else vals.get((cell[1], cell[2]))

    def formula(self, cell) -> str | None:
        sd = self.wb.sheets.get(cell[0])
        return None if sd is None else sd.formulas.get((cell[1], cell[2]))

    def constant(self, cell):
        sd = self.wb.sheets.get(cell[0])
        return None if sd is None else sd.constants.get((cell[1], cell[2]))

    def shape_id(self, cell):
        """A number for the cell's formula shape, equal for cells filled from one another."""
        return (self.shape_keys.get(cell[0]) or {}).get((cell[1], cell[2]))

    def formula_cells(self, sheet: str):
        return self.cells.get(sheet, {})

    # -- what a formula reads ------------------------------------------------------------

    def areas(self, cell) -> list:
        """(sheet, top, left, bottom, right) of every reference of a formula cell."""
        sheet, r, c = cell
        entry = self.cells.get(sheet, {}).get((r, c))
        if entry is None:
            return []
        fn, dr, dc = entry
        refs = self.refs_of.get(fn)
        if refs is None:
            return []
        out = []
        for sh, r1, c1, r2, c2, flags in refs[0]:
            a, b, e, f = range_at(r1, c1, r2, c2, flags, dr, dc)
            out.append((sh, a, b, e, f))
        return out

    def reads(self, cell) -> list:
        """The populated cells (formulas and constants) a formula cell refers to."""
        out = []
        book = self.book
        for sh, a, b, e, f in self.areas(cell):
            if a == e and b == f:
                if (a, b) in book.values.get(sh, ()):
                    out.append((sh, a, b))
            else:
                out.extend((sh, r, c) for r, c in book._keys_in(sh, a, b, e, f))
        return out

    def precedents(self, cells) -> set:
        """Every populated cell ``cells`` depend on, transitively (``cells`` excluded unless
        they depend on one another)."""
        seen: set = set()
        todo = [x for x in cells if self.is_formula(x)]
        done: set = set()
        book, cells_of, refs_of = self.book, self.cells, self.refs_of
        values = book.values
        anchor_of = self._anchor_of
        pop, push = todo.pop, todo.append

        def meet(y):
            seen.add(y)
            if (y[1], y[2]) in cells_of.get(y[0], ()):
                push(y)
            elif y in anchor_of:                       # a spilled cell: its anchor's
                a = anchor_of[y]
                if a not in seen:
                    seen.add(a)
                    push(a)

        while todo:
            x = pop()
            if x in done:
                continue
            done.add(x)
            sheet, r, c = x
            entry = cells_of.get(sheet, {}).get((r, c))
            if entry is None:
                continue
            fn, dr, dc = entry
            refs = refs_of.get(fn)
            for sh, r1, c1, r2, c2, flags in (refs[0] if refs is not None else ()):
                a1, b1, a2, b2 = flags
                if r1 == r2 and c1 == c2 and a1 == a2 and b1 == b2:     # one cell
                    k = (r1 if a1 else r1 + dr, c1 if b1 else c1 + dc)
                    if k in values.get(sh, ()):
                        y = (sh,) + k
                        if y not in seen:
                            meet(y)
                    continue
                a, b, e, f = range_at(r1, c1, r2, c2, flags, dr, dc)
                for k in book._keys_in(sh, a, b, e, f):
                    y = (sh,) + k
                    if y not in seen:
                        meet(y)
        return seen

    # -- who reads a cell ----------------------------------------------------------------

    def dependents(self, cells) -> set:
        """Every formula cell that depends on any of ``cells``, transitively."""
        return self._who.dependents(cells)

    def readers(self, cells, besides=None) -> set:
        """The formula cells that refer to any of ``cells`` directly (one level), less those
        of ``besides`` (as :meth:`left_out` makes it), where given."""
        return self._who.readers(cells, besides)

    def column_runs(self) -> list | None:
        """The column runs of the formula cells (engine.colruns), in the order of their first
        cells; None for a book with dynamic arrays, which has no run index."""
        index = self._who.run_index()
        return None if index is None else index.runs

    def left_out(self, cells) -> LeftOut:
        """``cells`` (a set) made ready to be left out of several :meth:`readers` answers."""
        return LeftOut(cells)

    def volatile_cells(self) -> list:
        return self._who.volatile_cells()

    # -- formulas as trees ---------------------------------------------------------------

    def tree(self, cell):
        """The formula of ``cell`` as a tree (engine.parse's nodes), each reference at the
        cell's own position with its sheet named, each defined name replaced by its tree;
        None for a cell without a formula (or one that does not parse)."""
        done = self._cell_trees.get(cell, _MISSING)
        if done is not _MISSING:     # the grader's readers ask for most cells twice or more
            return done
        text = self.formula(cell)
        if text is None:
            return None
        sheet, r, c = cell
        sid = self.shape_id(cell)
        key = (sheet, sid) if sid is not None else cell
        hit = self._trees.get(key)
        if hit is None:
            from ..errors import FormulaError
            from .parse import parse
            try:
                t = parse(text)
            except FormulaError:
                t = None
            self._offset_seen = False
            hit = self._trees[key] = (r, c, None if t is None else self._resolve(t, sheet, 0))
            if self._offset_seen:
                self._offset_keys.add(key)
        r0, c0, t = hit
        if t is not None and (r0, c0) != (r, c):
            t = _shift(t, r - r0, c - c0)
        self._cell_trees[cell] = t
        return t

    def shape_key(self, cell):
        """What :meth:`tree` parses once for: the cells of one key have one tree, moved to
        each cell's place."""
        sid = self.shape_id(cell)
        return (cell[0], sid) if sid is not None else cell

    def _resolve(self, n, sheet, depth):
        k = n[0]
        if k == "ref":
            sh = n[1] or sheet
            if self.book.has_sheet(sh):
                sh = self.book.canonical(sh)
            return ("ref", sh) + n[2:]
        if k == "fn" and n[1] == "LET":
            inlined = _inline_let(n)
            if inlined is not None:    # LET(m, IF(t <= Bt, mo, mb), F - m*g): the IF in place of m
                return self._resolve(inlined, sheet, depth)
        if k == "name" and depth < 8:
            t = self._names.tree(n[1], n[2] or sheet)
            if t is None:
                return n
            return self._resolve(t, n[2] or sheet, depth + 1)
        moved = _static_offset(n)
        if moved is not None:          # OFFSET(H26, -1, 0) reads H25: the tree says so
            self._offset_seen = True
            return self._resolve(moved, sheet, depth)
        found = self._static_lookup(n, sheet)
        if found is not None:          # VLOOKUP("Delta t", Inputs!A4:B60, 2, FALSE): one cell
            return self._resolve(found, sheet, depth)
        return rebuild(n, lambda x: self._resolve(x, sheet, depth))

    def _static_lookup(self, n, sheet):
        """The one cell an exact lookup of a typed key in a column of typed labels returns:
        VLOOKUP(key, table, col, FALSE) and INDEX(column, MATCH(key, labels, 0)), a team's
        inputs looked up by name. The references the formula lists hold that cell, so the
        re-run order is unchanged; None for any other form (a key that is a formula or holds
        a wildcard, a label column with a formula, no match)."""
        if n[0] != "fn" or n[1] not in ("VLOOKUP", "INDEX"):
            return None
        a = n[2]
        if n[1] == "VLOOKUP":
            if len(a) != 4 or a[1][0] != "ref" or not _exact(a[3]):
                return None
            key, table, col = a[0], a[1], _int_arg(a[2])
            if col is None or not 1 <= col <= table[5] - table[3] + 1:
                return None
            labels = ("ref", table[1], table[2], table[3], table[4], table[3], table[6])
            out_col = table[3] + col - 1
            rows_of = (table[2], table[4])
        else:
            if len(a) != 2 or a[0][0] != "ref" or a[0][3] != a[0][5] or a[1][0] != "fn" or \
                    a[1][1] != "MATCH" or len(a[1][2]) != 3 or _int_arg(a[1][2][2]) != 0:
                return None
            key, labels = a[1][2][0], a[1][2][1]
            if labels[0] != "ref" or labels[3] != labels[5] or \
                    (labels[2], labels[4]) != (a[0][2], a[0][4]) or labels[1] != a[0][1]:
                return None
            out_col, rows_of, table = a[0][3], (labels[2], labels[4]), a[0]
        if key[0] != "str" or any(ch in key[1] for ch in "*?~"):
            return None
        sh = labels[1] or sheet
        if not self.book.has_sheet(sh):
            return None
        sh = self.book.canonical(sh)
        want = key[1].lower()
        for r in range(rows_of[0], min(rows_of[1], rows_of[0] + 999) + 1):
            x = (sh, r, labels[3])
            if self.is_formula(x):
                return None
            v = self.value(x)
            if isinstance(v, str) and v.lower() == want:
                return ("ref", table[1], r, out_col, r, out_col, (True, True, True, True))
        return None

    # -- evaluation again ----------------------------------------------------------------

    def rerun(self, changes: dict, forced: dict | None = None, want=None) -> "Values":
        """The values with the constant cells of ``changes`` replaced and the formula cells
        of ``forced`` held at their values: every formula cell that depends on them is
        computed again, in the order of the first evaluation (a dependency order), and with
        ``want`` only those the wanted cells need. The workbook's own values are restored
        afterwards."""
        forced = forced or {}
        held = dict(changes)
        held.update(forced)
        plan, index, dynamic, (whole, rest) = self._dirty(
            tuple(sorted(changes)), tuple(sorted(forced)), want)
        self.book.epoch += 1
        vals = self.book.values
        saved = [(vals[sh], (r, c), vals[sh].get((r, c), _MISSING))
                 for sh, r, c in held]
        spills = self.book.spills
        spill_state = None
        if self._anchors and plan:      # the anchors spill again, maybe elsewhere
            dynamic = True
            spill_state = (spills.pending, spills.ranges,
                           [(vals[sh], (r, c), vals[sh].get((r, c), _MISSING))
                            for sh, r, c in self._anchor_of])
            for sh, r, c in self._anchor_of:
                vals[sh].pop((r, c), None)
            spills.reset()
        # a sheet the plan writes a good part of is restored from a copy of its values
        copies = [] if dynamic else [(vals[sh], vals[sh].copy()) for sh in whole]
        for (sh, r, c), v in held.items():
            vals[sh][(r, c)] = v
        out: list = []
        extra: dict = {}
        try:
            if dynamic:
                self._rerun_on_demand(plan)
                out = [sv.get(k) for sv, k, *_ in plan]
                if spill_state is not None:
                    extra = {(sh,) + k: vals[sh].get(k) for sh, _, k in spills.cells()}
            else:
                append = out.append
                for sv, k, fn, dr, dc, sh, _ in plan:
                    v = fn(dr, dc)
                    if type(v) is not float:
                        v = stored(v, (sh,) + k, cell_name)
                    sv[k] = v
                    append(v)
        finally:
            self.book.pending = None
            if spill_state is not None:
                for sh, anchor, k in list(spills.cells()):      # what this run spilled
                    if k != anchor:
                        vals[sh].pop(k, None)
                spills.pending, spills.ranges = spill_state[0], spill_state[1]
                saved = spill_state[2] + saved
            if copies:
                for sv, before in copies:
                    sv.clear()
                    sv.update(before)
            for sv, k, _, _, _, _, v in (rest if copies else plan):
                sv[k] = v
            for sv, k, v in saved:
                if v is _MISSING:
                    sv.pop(k, None)
                else:
                    sv[k] = v
        return Values(self, index, out, held, extra)

    def _rerun_on_demand(self, plan) -> None:
        """The plan through the book's on-demand evaluation: for cells whose references are
        known only when they run (INDIRECT, OFFSET), which may now read other cells."""
        vals = self.book.values
        pending: dict = {sh: {} for sh in vals}
        for sv, k, fn, dr, dc, sh, _ in plan:
            pending[sh][k] = (fn, dr, dc)
            sv.pop(k, None)
        sequence = [(sh,) + k for sv, k, fn, dr, dc, sh, _ in plan]
        evaluate_on_demand(self.book, pending, cell_name, sequence)

    def _closure(self, want) -> set:
        key = frozenset(want)
        hit = self._closures.get(key)
        if hit is None:
            hit = self.precedents(want) | {x for x in want if self.is_formula(x)}
            if len(self._closures) > 32:
                self._closures.clear()
            self._closures[key] = hit
        return hit


class Values:
    """The values of one re-evaluation: the cells it computed, and the workbook's own
    values for every other cell."""

    __slots__ = ("program", "index", "out", "held", "spilled")

    def __init__(self, program: Program, index: dict, out: list, held: dict,
                 spilled: dict | None = None):
        self.program, self.index, self.out, self.held = program, index, out, held
        #: the cells the dynamic arrays spilled into in this run (their anchors' values)
        self.spilled = spilled or {}

    def get(self, cell):
        i = self.index.get(cell)
        if i is not None and i < len(self.out):
            return self.out[i]
        if cell in self.held:
            return self.held[cell]
        if self.spilled and (cell in self.spilled or cell in self.program._anchor_of):
            return self.spilled.get(cell)
        return self.program.value(cell)

    def changed(self, cell) -> bool:
        return cell in self.index or cell in self.held or cell in self.spilled

    def count(self) -> int:
        return len(self.out)


def _shift(n, dr: int, dc: int):
    k = n[0]
    if k == "ref":
        _, sh, r1, c1, r2, c2, (a1, b1, a2, b2) = n
        return ("ref", sh, r1 if a1 else r1 + dr, c1 if b1 else c1 + dc,
                r2 if a2 else r2 + dr, c2 if b2 else c2 + dc, n[6])
    return rebuild(n, lambda x: _shift(x, dr, dc))


__all__ = ["Program", "Values"]


def _int_arg(n):
    """The integer a constant argument holds (1, -1), else None."""
    sign = 1.0
    if n[0] == "un" and n[1] in ("u-", "u+"):
        sign, n = (-1.0 if n[1] == "u-" else 1.0), n[2]
    if n[0] == "num" and float(n[1]).is_integer():
        return int(sign * n[1])
    return None


def _exact(n) -> bool:
    """VLOOKUP's range_lookup argument asks for an exact match: FALSE, FALSE() or 0."""
    return n[0] == "num" and n[1] == 0 or n[0] == "bool" and n[1] is False or \
        n[0] == "fn" and n[1] == "FALSE" and not n[2]


def _static_offset(n):
    """The reference OFFSET(ref, rows, cols[, height, width]) points at, where rows and cols
    are constant integers and the size is the reference's own; else None."""
    if n[0] != "fn" or n[1] != "OFFSET" or not 3 <= len(n[2]) <= 5 or n[2][0][0] != "ref":
        return None
    ref = n[2][0]
    dr, dc = _int_arg(n[2][1]), _int_arg(n[2][2])
    if dr is None or dc is None:
        return None
    size = (ref[4] - ref[2] + 1, ref[5] - ref[3] + 1)
    for i, want in ((3, size[0]), (4, size[1])):
        if len(n[2]) > i and _int_arg(n[2][i]) != want:
            return None
    if ref[2] + dr < 1 or ref[3] + dc < 1:
        return None
    return ("ref", ref[1], ref[2] + dr, ref[3] + dc, ref[4] + dr, ref[5] + dc, ref[6])


def _inline_let(n):
    """LET(name1, value1, ..., calculation) as the calculation with each name replaced by its
    value's tree (a later value may use an earlier name), so the grader reads the formula a
    LET names its parts in as the formula written out; None for a LET of any other form."""
    args = n[2]
    if len(args) < 3 or len(args) % 2 == 0 or any(a[0] != "name" or a[2] is not None
                                                  for a in args[:-1:2]):
        return None
    env = {}

    def put(x):
        if x[0] == "name" and x[2] is None and x[1] in env:
            return env[x[1]]
        return rebuild(x, put)

    for name, value in zip(args[:-1:2], args[1:-1:2]):
        env[name[1]] = put(value)
    return put(args[-1])
