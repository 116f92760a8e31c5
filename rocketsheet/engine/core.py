"""Evaluate a workbook: the fast engine, per-shape fallback, and what the report needs.

``evaluate(wb, engine)``:

* ``auto`` (default): the fast engine compiles every formula shape it can; the cells of a
  shape it cannot compile are evaluated one by one by the ``formulas`` package, fed with the
  fast engine's own cell values (so it reads nothing else), or are #NAME? with a note when no
  engine here knows the function;
* ``fast``: the fast engine alone (a shape it cannot compile is an error);
* ``formulas``: formulas.ExcelModel on the whole file, the independent reference (slow).

All three run inside :func:`rocketsheet.engine.guard.only_this_file`, and all report the same
things on the :class:`Evaluation`: references to other files (never followed), cycles, and
which cells and functions fell back.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import repeat

from ..errors import Cycle, EvaluationError, FormulaError, FormulaLimit, Unsupported
from . import guard, reference, shapes
from .address import cell_name, cell_ref
from .compile import Compiler, range_at
from .functions.registry import OUTSIDE
from .names import Names
from .parse import children, parse
from .schedule import Book, evaluate_on_demand, order, stored
from .spill import Spills
from .values import NAME, REF, VALUE, Array, Range, XlErr

ENGINES = ("auto", "fast", "formulas")


@dataclass
class Evaluation:
    """Recomputed values of every cell: ``values[sheet][(row, col)]``, and what happened."""

    values: dict
    engine: str
    #: (sheet, cell or None, target text) of every reference outside the file: references
    #: to other files, INDIRECT texts naming one, defined names, external link parts, and
    #: functions that would reach out (WEBSERVICE, ...). None was followed or executed.
    external_refs: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    #: "Sheet!A1" of the cells the reference engine (formulas) evaluated, one by one
    fallback_cells: list = field(default_factory=list)
    #: what sent them there: function names ("GCD()") or constructs ("array formula")
    fallback_functions: list = field(default_factory=list)
    #: "Sheet!A1" of cells set to #NAME? because no engine here knows their function
    unknown_cells: list = field(default_factory=list)
    #: files the guard refused to open during evaluation (should always be empty)
    blocked_files: list = field(default_factory=list)
    #: sheet -> {(row, col): a number for the formula's relative shape (shape_key)}, from the
    #: fast engine's compile (empty from formulas.ExcelModel): two cells of one sheet have one
    #: number exactly when they have one shape key (array formulas have none)
    shape_keys: dict = field(default_factory=dict)
    #: sheet -> {anchor (row, col): (r1, c1, r2, c2)}: the cells each Excel 365 dynamic array
    #: spilled into (engine.spill); their values are in ``values`` like any cell's
    spills: dict = field(default_factory=dict)
    #: the fast engine's compiled workbook (engine.program re-evaluates it); None from
    #: formulas.ExcelModel
    compiled: object = field(default=None, repr=False, compare=False)

    def get(self, sheet: str, row: int, col: int):
        vals = self.values.get(sheet)
        return None if vals is None else vals.get((row, col))

    def values_at(self, sheet: str, keys) -> list:
        """[self.get(sheet, r, c) for (r, c) in keys], faster."""
        vals = self.values.get(sheet)
        if vals is None:
            return [None for _ in keys]
        return list(map(vals.get, keys))

    def column(self, sheet: str, col: int, rows) -> list:
        """[self.get(sheet, r, col) for r in rows], faster."""
        vals = self.values.get(sheet)
        if vals is None:
            return [None for _ in rows]
        return list(map(vals.get, zip(rows, repeat(col))))

    @property
    def fell_back(self) -> bool:
        return bool(self.fallback_cells or self.unknown_cells)


def evaluate(wb, engine: str = "auto") -> Evaluation:
    """Every formula of ``wb`` recomputed by the named engine, with no other file opened."""
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}")
    with guard.only_this_file(wb.path) as blocked:
        if engine == "formulas":
            ev = Evaluation(reference.evaluate_formulas(wb, EvaluationError, _static_checks),
                            "formulas")
        else:
            try:
                ev = evaluate_fast(wb, fallback=engine == "auto")
            except Unsupported as e:
                raise EvaluationError(f"the fast engine cannot evaluate this workbook: {e}; "
                                      "use --engine auto") from None
    if blocked:
        ev.blocked_files = list(blocked)
        for path in blocked:
            ev.external_refs.append((None, None, f"{path} (opening refused)"))
    return ev


def evaluate_fast(wb, fallback: bool = False) -> Evaluation:
    """The fast engine. Without ``fallback`` a shape it cannot compile raises Unsupported."""
    names = Names(wb)
    constants = {t: dict(s.constants) for t, s in wb.sheets.items()}
    formulas = {t: s.formulas for t, s in wb.sheets.items()}
    book = Book(constants, formulas, names.resolve_reference)
    anchors = {t: s.dynamic_arrays for t, s in wb.sheets.items()
               if getattr(s, "dynamic_arrays", None)}
    if anchors:
        book.spills = Spills(book, anchors, {t: s.fixed_arrays for t, s in wb.sheets.items()
                                             if getattr(s, "fixed_arrays", None)})
    book.trace = []
    compiler = Compiler(book, names.tree)
    run = _Run(wb, book, compiler, fallback)
    cells = run.compile_all()
    try:
        values = evaluate_on_demand(book, cells, cell_name)
    except (RecursionError, Cycle):
        values = _evaluate_in_order(book, constants, cells, run.deps())
    trace, book.trace = book.trace, None
    ev = Evaluation(values, "fast", shape_keys=run.shape_keys,
                    spills=book.spills.spilled() if book.spills is not None else {},
                    compiled=Compiled(book, cells, run.refs_of, run.volatile, trace))
    run.report(ev)
    for sheet, r, c, text in book.external_hits:
        ev.external_refs.append((sheet, cell_ref(r, c), text))
    return ev


def _evaluate_in_order(book, constants, cells, deps):
    """Full dependency order, then one pass (long forward chains, and cycles named)."""
    try:
        sequence = order(deps)
    except Cycle as cyc:
        names = ", ".join(cell_name(*x) for x in cyc.cells[:12])
        raise EvaluationError(f"circular reference: {names}") from None
    for t, v in constants.items():        # in place: compiled closures hold these dicts
        book.values[t].clear()
        book.values[t].update(v)
    book.external_hits.clear()
    book.epoch += 1
    if book.spills is not None:
        book.spills.reset()
    if book.trace is not None:
        book.trace.clear()
    try:
        return evaluate_on_demand(book, cells, cell_name, sequence)
    except Cycle as cyc:               # through INDIRECT or OFFSET, known only when run
        names = ", ".join(cell_name(*x) for x in cyc.cells[:12])
        raise EvaluationError(f"circular reference (through INDIRECT or OFFSET): "
                              f"{names}") from None
    except RecursionError:
        raise EvaluationError("a chain of INDIRECT or OFFSET references is too deep to "
                              "evaluate") from None


@dataclass(frozen=True)
class Compiled:
    """What the fast engine compiled, kept for re-evaluation (engine.program): the book of
    values, each formula cell's (closure, row offset, column offset), each closure's
    references (refs, row, col compiled at), the closures whose references are known only
    when they run (INDIRECT, OFFSET, a range operator), and the formula cells in the order
    they were computed (a dependency order)."""

    book: object
    cells: dict
    refs_of: dict
    volatile: set
    trace: list


class _Run:
    """Compiles every formula cell of one workbook, shape by shape."""

    def __init__(self, wb, book, compiler, fallback):
        self.wb, self.book, self.compiler, self.fallback = wb, book, compiler, fallback
        self.entries: dict = {}           # sheet -> {shape key: (compiled shape, its id)}
        self.shape_keys: dict = {}        # sheet -> {(r, c): id of its shape key}
        self.externals: list = []         # (sheet, "A1", text)
        self.fallback_cells: list = []
        self.fallback_why: list = []
        self.unknown: list = []
        self.notes: list = []
        self.volatile: set = set()        # closures whose references are known only when run

    def compile_all(self) -> dict:
        cells: dict = {t: {} for t in self.wb.sheets}
        key_of, pieces_of = shapes.key_of, shapes.pieces
        refs_of = self.refs_of = {}          # closure -> its shape's references
        for title, sheet in self.wb.sheets.items():
            arrays = sheet.array_formulas
            dynamic = getattr(sheet, "dynamic_arrays", None)
            out = cells[title]
            entries = self.entries.setdefault(title, {})
            get = entries.get
            ids = self.shape_keys[title] = {}
            below: dict = {}                   # column -> _Below of its last cell
            for rc, text in sheet.formulas.items():
                r, c = rc
                if dynamic and rc in dynamic:
                    entry = self._anchor_entry(title, r, c, text)
                    if entry[0] is None:         # unreadable: formulas tries the cell
                        entry = self._fallback_entry(title, r, c, text, entry[6])
                elif arrays and rc in arrays:
                    entry = self._array_entry(title, r, c, text, sheet.array_refs.get(rc))
                else:
                    b = below.get(c)
                    if b is not None and b.text_at(r) == text:
                        if b.plain:                  # the shape of the cell above: offsets
                            ids[rc] = b.id
                            out[rc] = (b.fn, r - b.r0, c - b.c0)
                            continue
                        hit = b.hit
                    else:
                        pieces = pieces_of(text)
                        key = key_of(pieces, text, r, c)
                        hit = get(key)
                        if hit is None:
                            hit = entries[key] = (self._compile_shape(title, r, c, text),
                                                  len(entries))
                        below[c] = shapes.Below(r, pieces, hit)
                    entry, ids[rc] = hit
                    if entry[0] is None:         # a shape that falls back: cell by cell
                        entry = self._fallback_entry(title, r, c, text, entry[6])
                fn, refs, r0, c0, outside, volatile, _ = entry
                if outside or volatile or fn not in refs_of:
                    refs_of[fn] = (refs, r0, c0)
                    if volatile:
                        self.volatile.add(fn)
                    if outside:
                        ref = cell_ref(r, c)
                        for t in outside:
                            self.externals.append((title, ref, t))
                out[rc] = (fn, r - r0, c - c0)
        self.cells = cells
        return cells

    def _parsed(self, title, r, c, text):
        """(the formula's tree, None), or (None, the entry of a cell the parser cannot read:
        that cell's error, the rest computed); a formula past Excel's limits refuses the
        file, as no spreadsheet wrote it."""
        try:
            return parse(text), None
        except FormulaLimit as e:
            raise EvaluationError(f"formula in {cell_name(title, r, c)} is {e}") from None
        except FormulaError as e:
            return None, self._unreadable(title, r, c, e)

    def _compile_shape(self, title, r, c, text):
        tree, unreadable = self._parsed(title, r, c, text)
        if unreadable is not None:
            return unreadable
        try:
            fn, refs, outside = self._compiled(title, r, c, tree, "value")
        except Unsupported as e:
            if not self.fallback:
                e.where = cell_name(title, r, c)
                raise Unsupported(f"{e} in {e.where}") from None
            return (None, (), r, c, (), False, str(e))
        return (fn, refs, r, c, outside, self.compiler.volatile, None)

    def _compiled(self, title, r, c, tree, mode):
        """(closure, references, what it reaches outside the file) of ``tree`` compiled for
        cell (title, r, c) in ``mode``; Unsupported as the compiler raises it, with nothing it
        met recorded."""
        compiler = self.compiler
        mark = len(compiler.outside)
        try:
            fn, refs = compiler.compile(tree, title, r, c, mode=mode)
        except Unsupported:
            del compiler.outside[mark:]
            raise
        outside = tuple(t for *_, t in compiler.outside[mark:])
        del compiler.outside[mark:]
        return fn, tuple(refs), outside

    def _anchor_entry(self, title, r, c, text):
        """A dynamic array's anchor: its formula evaluated as an array, spilled (engine.spill);
        a formula the fast engine does not compile is the reference engine's, one value."""
        tree, unreadable = self._parsed(title, r, c, text)
        if unreadable is not None:
            return unreadable
        try:
            fn, refs, outside = self._compiled(title, r, c, tree, "array")
            why = None
        except Unsupported as e:
            fn, refs, r0, c0, outside, _, why = self._fallback_entry(
                title, r, c, text, f"a dynamic array ({e})")
        return (self.book.spills.closure(title, r, c, fn), tuple(refs), r, c, outside, True,
                why)

    def _array_entry(self, title, r, c, text, ref):
        """A (legacy) array formula of one cell, ``{=SUM(--(A19:A138<B11))}``: its formula
        evaluated as an array, the cell showing the result's first element, as Excel and
        LibreOffice show it. One over several cells is an anchor that fills its range
        (xlsx.reader.mark_fixed_arrays, engine.spill); a data table, or one with no range,
        is the reference engine's."""
        why = "an array formula"
        if ref is not None and ref.replace("$", "").upper() == cell_ref(r, c):
            tree, unreadable = self._parsed(title, r, c, text)
            if unreadable is not None:
                return unreadable
            try:
                fn, refs, outside = self._compiled(title, r, c, tree, "array")
            except Unsupported as e:
                why = f"an array formula ({e})"
            else:
                return (_first_element(fn), refs, r, c, outside, self.compiler.volatile, None)
        return self._fallback_entry(title, r, c, text, why)

    def _unreadable(self, title, r, c, e):
        """A formula our parser cannot read: with the fallback, formulas may read it (cell
        by cell); else, or when formulas cannot either, the cell is #NAME?, as Excel shows
        a formula with a name it does not know, with a note naming the cell."""
        why = "a formula the fast engine's parser cannot read"
        if self.fallback:
            return (None, (), r, c, (), False, why)
        where = cell_name(title, r, c)
        self.unknown.append(where)
        self.notes.append(f"{where}: {why} ({e}): #NAME?")
        return (lambda dr, dc: XlErr(NAME), (), r, c, (), False, None)

    def _fallback_entry(self, title, r, c, text, why):
        """One cell evaluated by the formulas package, fed with our values."""
        where = cell_name(title, r, c)
        if not self.fallback:
            raise Unsupported(f"{why} in {where}")
        fn, refs, outside = reference.fallback_cell(self.book, title, r, c, text)
        if fn is None:
            self.unknown.append(where)
            self.notes.append(f"{where}: {refs} (no engine here evaluates it): #NAME?")
            return (lambda dr, dc: XlErr(NAME), (), r, c, outside, False, why)
        self.fallback_cells.append(where)
        if why not in self.fallback_why:
            self.fallback_why.append(why)
        return (fn, tuple(refs), r, c, outside, False, why)

    def deps(self) -> dict:
        book = self.book
        deps: dict = {}
        for title, cells in self.cells.items():
            for (r, c), (fn, dr, dc) in cells.items():
                refs = self.refs_of[fn][0]
                d = []
                for sh, r1, c1, r2, c2, flags in refs:
                    a, b, e, f = range_at(r1, c1, r2, c2, flags, dr, dc)
                    if a == e and b == f:
                        if (a, b) in book.formulas.get(sh, ()):
                            d.append((sh, a, b))
                    else:
                        d.extend(book.formula_cells_in(sh, a, b, e, f))
                deps[(title, r, c)] = d
        return deps

    def report(self, ev: Evaluation) -> None:
        ev.external_refs.extend(self.externals)
        for scope, name, text in Names(self.wb).externals():
            ev.external_refs.append((scope, None, f"defined name {name} = {text}"))
        for part in getattr(self.wb, "external_links", []) or []:
            ev.external_refs.append((None, None, f"external link part {part}"))
        ev.fallback_cells = self.fallback_cells
        ev.fallback_functions = self.fallback_why
        ev.unknown_cells = self.unknown
        ev.notes.extend(self.notes)
        if self.fallback_cells:
            shown = ", ".join(self.fallback_cells[:5])
            more = f" and {len(self.fallback_cells) - 5} more" if len(self.fallback_cells) > 5 \
                else ""
            ev.notes.append(f"{len(self.fallback_cells)} cell(s) evaluated by formulas, not the "
                            f"fast engine ({'; '.join(self.fallback_why)}): {shown}{more}")
            ev.engine = "fast+formulas"


def _static_checks(wb):
    """What the whole-file reference engine must not be given: (external targets, uses of
    INDIRECT/OFFSET, a cycle or None), from our own parse of every formula."""
    names = Names(wb)
    externals, dynamic = [], []
    deps: dict = {}
    book = Book({t: s.constants for t, s in wb.sheets.items()},
                {t: s.formulas for t, s in wb.sheets.items()})
    for title, sheet in wb.sheets.items():
        for (r, c), text in sheet.formulas.items():
            try:
                tree = parse(text)
            except FormulaError as e:
                raise EvaluationError(f"formula in {cell_name(title, r, c)} is {e}") from None
            d = []
            for leaf in _walk(tree):
                k = leaf[0]
                if k in ("external", "outside"):
                    externals.append((title, cell_ref(r, c), leaf[1]))
                elif k == "fn" and leaf[1] in ("INDIRECT", "OFFSET"):
                    dynamic.append(cell_name(title, r, c))
                elif k == "fn":
                    if leaf[1] in OUTSIDE:
                        externals.append((title, cell_ref(r, c), leaf[1] + "()"))
                elif k == "ref":
                    _, sh, r1, c1, r2, c2, _ = leaf
                    sh = sh or title
                    if not book.has_sheet(sh):
                        continue
                    d.extend(book.formula_cells_in(book.canonical(sh), min(r1, r2),
                                                   min(c1, c2), max(r1, r2), max(c1, c2)))
            deps[(title, r, c)] = d
    for scope, name, text in names.externals():
        externals.append((scope, None, f"defined name {name} = {text}"))
    cycle = None
    try:
        order(deps)
    except Cycle as cyc:
        cycle = ", ".join(cell_name(*x) for x in cyc.cells[:12])
    return externals, dynamic, cycle


def _walk(tree):
    stack = [tree]
    while stack:
        n = stack.pop()
        yield n
        stack += children(n)


__all__ = ["evaluate", "evaluate_fast", "Evaluation", "EvaluationError", "ENGINES",
           "stored", "REF", "VALUE"]


def _first_element(fn):
    """The closure of an array formula's cell: the first element of its array result."""
    def first(dr, dc):
        v = fn(dr, dc)
        if type(v) is Array:
            return v.rows[0][0] if v.rows and v.rows[0] else XlErr(VALUE)
        if type(v) is Range:
            return v.get(0, 0)
        return v
    return first
