"""Headless evaluation of a workbook's formulas. The only module that imports ``formulas``.

Two engines give the same values:

* ``fast`` (default): every formula is parsed by the ``formulas`` parser once per relative
  (R1C1) shape, turned into a plain tree, compiled by :mod:`rocketsheet.fastcalc` and evaluated
  in dependency order;
* ``formulas``: ``formulas.ExcelModel``, the reference, much slower.

``auto`` runs ``fast`` and falls back to ``formulas`` for a workbook the fast engine cannot
prove it handles. In both, numeric comparisons follow Excel and LibreOffice: two numbers that
agree to about 15 significant digits are equal. External references are never followed: the
cell holding one evaluates to #REF! and is reported.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field

from . import fastcalc
from .fastcalc import Cycle, Unsupported, XlErr, excel_equal
from .refs import cell_ref, col_index
from .workbook import WorkbookData, resolve_name

ENGINES = ("auto", "fast", "formulas")


class EvaluationError(Exception):
    """The workbook's formulas cannot be evaluated (one line says why)."""


@dataclass
class Evaluation:
    """Recomputed values of every cell: ``values[sheet][(row, col)]``."""

    values: dict
    engine: str
    external_refs: list = field(default_factory=list)   #: (sheet, cell, target text)
    notes: list = field(default_factory=list)

    def get(self, sheet: str, row: int, col: int):
        return self.values.get(sheet, {}).get((row, col))


# ------------------------------------------------------------------------------------------
# Excel comparisons inside formulas.ExcelModel


@functools.lru_cache(maxsize=1)
def _install_excel_comparisons() -> None:
    """Make formulas' comparison operators compare numbers at 15 significant digits."""
    from formulas.functions import operators as ops

    def cmp(test):
        def f(x, y):
            (tx, vx), (ty, vy) = x, y
            if tx == ty == 0 and not isinstance(vx, bool) and not isinstance(vy, bool):
                a, b = float(vx), float(vy)
                eq = excel_equal(a, b)
                return test(eq, a < b and not eq)
            return test(x == y, x < y)
        return f

    tests = {
        "=": lambda eq, lt: eq, "<>": lambda eq, lt: not eq, "<": lambda eq, lt: lt,
        "<=": lambda eq, lt: lt or eq, ">": lambda eq, lt: not lt and not eq,
        ">=": lambda eq, lt: not lt,
    }
    for sym, test in tests.items():
        ops.LOGIC_OPERATORS[sym] = cmp(test)
        ops.OPERATORS[sym] = ops.logic_wrap(ops.LOGIC_OPERATORS[sym])


# ------------------------------------------------------------------------------------------
# Shapes and parsing

_SPLIT = re.compile(r'("(?:[^"]|"")*"|\'(?:[^\']|\'\')*\')')
_CELL = re.compile(r"(?<![A-Za-z0-9_.$\]])(\$?)([A-Z]{1,3})(\$?)([0-9]{1,7})(?![A-Za-z0-9_(!])")


def _refs(part: str) -> list:
    return [(ra == "$", int(rw), ca == "$", col_index(cl))
            for ca, cl, ra, rw in _CELL.findall(part)]


def shape_key(formula: str, row: int, col: int) -> tuple:
    """The formula's relative (R1C1) shape, as a key: two cells share it exactly when one's
    formula is the other's copied to its position."""
    if '"' in formula or "'" in formula:
        parts = _SPLIT.split(formula)
        found = []
        for i in range(0, len(parts), 2):
            found.extend(_CELL.findall(parts[i]))
            parts[i] = _CELL.sub("\x00", parts[i])
        skeleton = "".join(parts)
    else:
        found = _CELL.findall(formula)
        skeleton = _CELL.sub("\x00", formula)
    cn = col_index
    return (skeleton, tuple((ca, cn(cl) if ca else cn(cl) - col, ra,
                             int(rw) if ra else int(rw) - row)
                            for ca, cl, ra, rw in found))


def shape_of(formula: str, row: int, col: int) -> tuple[tuple, list]:
    """(shape key, A1 references as ($row, row, $col, col))."""
    if '"' in formula or "'" in formula:
        refs = []
        for i, part in enumerate(_SPLIT.split(formula)):
            if not i % 2:
                refs.extend(_refs(part))
    else:
        refs = _refs(formula)
    return shape_key(formula, row, col), refs


def _strip_id(node_id: str) -> str:
    return re.sub(r"<\d+>$", "", node_id)


class _structure_only:
    """While parsing for the fast engine, give formulas placeholder functions.

    Only the parse tree is used (each function is ours), so importing the whole formulas
    function library, about 2 s on first use, is not needed here.
    """

    def __enter__(self):
        import formulas.functions as fns
        self._fns, self._real = fns, fns.get_functions
        fns.get_functions = _placeholder_functions
        return self

    def __exit__(self, *exc):
        self._fns.get_functions = self._real
        return False


def _placeholder(*args):  # never called: the fast engine compiles its own functions
    raise Unsupported("placeholder function called")


@functools.lru_cache(maxsize=1)
def _placeholder_functions():
    import collections
    return collections.defaultdict(lambda: _placeholder)


@functools.lru_cache(maxsize=4096)
def parse(formula: str):
    """A formula as a plain tree (see fastcalc), parsed by the formulas package.

    Range leaves carry absolute coordinates; relative flags are added by the caller.
    """
    from formulas import Parser
    from formulas.errors import FormulaError
    try:
        with _structure_only():
            tokens, builder = Parser().ast(formula)
            builder.finish()
    except FormulaError:
        raise EvaluationError(f"not a valid formula: {formula[:60]}") from None
    except Exception as e:
        raise Unsupported(f"parser: {type(e).__name__}") from None
    leaves = {}
    for t in tokens:
        kind = type(t).__name__
        if kind == "Range":
            leaves[t.name] = ("range", t.attr)
        elif kind in ("Number", "String", "Error"):
            pass
        elif kind not in ("Function", "Parenthesis", "Separator", "OperatorToken", "Operator"):
            raise Unsupported(f"token {kind}")
    dsp = builder.dsp
    defaults = dsp.default_values
    producers = {}
    for nid, node in dsp.nodes.items():
        if node["type"] == "function":
            for o in node["outputs"]:
                producers[o] = (nid, node)

    def build(data_id):
        if data_id in producers:
            nid, node = producers[data_id]
            name = _strip_id(nid)
            ins = [i for i in node["inputs"] if type(i) is str]
            kids = [build(i) for i in ins]
            if name == "bypass":          # formulas' copy of a repeated sub-expression
                return kids[0]
            if name in ("u-", "u+", "%"):
                return ("un", name, kids[0])
            if name in fastcalc.BINARY and len(kids) == 2 and not name.isalpha():
                return ("op", name, kids[0], kids[1])
            if not re.match(r"^[A-Z_][A-Z0-9_.]*$", name):
                raise Unsupported(f"operator {name!r}")
            return ("fn", name, tuple(kids))
        if data_id in defaults:
            v = defaults[data_id]["value"]
            if type(v).__name__ == "XlError":      # a str subclass: test it first
                return ("err", str(v))
            if isinstance(v, bool):
                return ("bool", v)
            if isinstance(v, (int, float)):
                return ("num", float(v))
            if isinstance(v, str):
                return ("str", v)
            if v is None or type(v).__name__ in ("Token", "EMPTY"):
                return ("empty",)
            raise Unsupported(f"constant {type(v).__name__}")
        if data_id in leaves:
            attr = leaves[data_id][1]
            if attr.get("r1") is None:
                return ("name", attr.get("name") or data_id)
            if attr.get("filename") or attr.get("directory") or "[" in data_id:
                return ("external", data_id)
            r1, r2 = int(attr["r1"]), int(attr["r2"])
            c1, c2 = int(attr["n1"]), int(attr["n2"])
            if r1 < 1 or c1 < 1:
                raise Unsupported("whole-row or whole-column reference")
            return ("ref", attr.get("sheet"), r1, c1, r2, c2)
        raise Unsupported(f"node {data_id!r}")

    consumed = {i for _, n in producers.values() for i in n["inputs"]}
    # "bypass" nodes copy a repeated sub-expression; an unused copy is not an output
    outputs = [o for o in producers if type(o) is str and o not in consumed
               and _strip_id(producers[o][0]) != "bypass"]
    if not outputs:  # a bare reference or constant
        ids = [d for d, n in dsp.nodes.items() if n["type"] == "data"]
        if len(ids) != 1:
            raise Unsupported("formula with no single output")
        return build(ids[0])
    if len(outputs) != 1:
        raise Unsupported("formula with several outputs")
    return build(outputs[0])


def _attach_flags(tree, refs, book_names, wb, row, col):
    """Add $-flags to reference leaves, resolve defined names, mark external references."""
    by_coord: dict = {}
    for ra, r, ca, c in refs:
        by_coord.setdefault((r, c), set()).add((ra, ca))

    def flags(r, c):
        s = by_coord.get((r, c))
        if not s:
            return (True, True)        # from a name or a literal: fixed
        if len(s) > 1:
            raise _Ambiguous()
        return next(iter(s))

    def leaf(n):
        k = n[0]
        if k == "ref":
            _, sh, r1, c1, r2, c2 = n
            ar1, ac1 = flags(r1, c1)
            ar2, ac2 = flags(r2, c2)
            return ("ref", sh, r1, c1, r2, c2, (ar1, ac1, ar2, ac2))
        if k == "name":
            target = resolve_name(wb, n[1])
            if target is None:
                text = wb.names.get(n[1].upper())
                if text and "[" in text:
                    return ("external", text)
                return ("err", fastcalc.NAME)
            sh, r1, c1, r2, c2 = target
            return ("ref", sh, r1, c1, r2, c2, (True, True, True, True))
        return n
    return fastcalc.map_leaves(tree, leaf)


class _Ambiguous(Exception):
    pass


def _externals_in(tree) -> list:
    return [n[1] for n in fastcalc.leaves(tree) if n[0] == "external"]


def _replace_externals(tree):
    """A reference to another file evaluates to #REF!: it is never opened."""
    return fastcalc.map_leaves(tree, lambda n: ("err", fastcalc.REF) if n[0] == "external"
                               else n)


_EXTERNAL_TEXT = re.compile(r"\[[^\]]*\]")
_DQ = re.compile(r'("(?:[^"]|"")*")')


def has_external_text(formula: str) -> bool:
    """Whether a formula names another file: "[" outside string literals (sheet names cannot
    contain brackets, so a bracket in a quoted sheet name is a file name)."""
    return "[" in "".join(_DQ.split(formula)[0::2])


def _cell_name(sheet, r, c) -> str:
    return f"{sheet}!{cell_ref(r, c)}"


#: Excel's own limits: 8192 characters in a formula, 64 levels of nested functions. Deeper
#: parentheses than MAX_DEPTH are refused before parsing.
MAX_FORMULA_CHARS = 8192
MAX_DEPTH = 128


def _check_limits(text: str, where: str) -> None:
    if len(text) > MAX_FORMULA_CHARS:
        raise EvaluationError(f"formula in {where} is longer than Excel allows "
                              f"({len(text)} > {MAX_FORMULA_CHARS} characters)")
    depth = deepest = 0
    for part in _DQ.split(text)[0::2]:
        for ch in part:
            if ch == "(":
                depth += 1
                deepest = max(deepest, depth)
            elif ch == ")":
                depth -= 1
    if deepest > MAX_DEPTH:
        raise EvaluationError(f"formula in {where} is nested too deeply ({deepest} levels of "
                              f"parentheses; Excel allows 64 nested functions)")


def evaluate_fast(wb: WorkbookData) -> Evaluation:
    """The fast engine (raises Unsupported for what it cannot handle).

    Cells are computed in sheet and row order, each precedent on demand when it is met
    before its own turn. A workbook whose on-demand chain runs too deep (a long chain of
    references to cells further down) is evaluated again in a full dependency order; that
    pass also names the cells of a circular reference.
    """
    for sheet in wb.sheets.values():
        if sheet.array_formulas:
            raise Unsupported("array formulas")
    constants = {t: dict(s.constants) for t, s in wb.sheets.items()}
    formulas = {t: s.formulas for t, s in wb.sheets.items()}
    book = fastcalc.Book(constants, formulas)
    cells: dict = {t: {} for t in wb.sheets}   # sheet -> {(r, c): compiled cell}
    externals = []
    for title, r, c, text, cell, has_ext in _compiled_cells(wb, book):
        if has_ext:
            externals.append((title, _cell_name(title, r, c).split("!")[1], text))
        cells[title][(r, c)] = cell
    try:
        values = fastcalc.evaluate_on_demand(book, cells, _cell_name)
    except (RecursionError, Cycle):
        values = _evaluate_in_order(wb, constants, formulas)
    return Evaluation(values, "fast", externals)


def _compiled_cells(wb, book):
    """(sheet, row, col, text, (closure, dr, dc, singles, ranges), has external refs) of
    every formula cell, each shape compiled once."""
    compiled: dict = {}
    for title, sheet in wb.sheets.items():
        for (r, c), text in sheet.formulas.items():
            key = (title, shape_key(text, r, c))
            entry = compiled.get(key)
            if entry is None:
                entry = _compile_shape(wb, book, title, text, r, c)
                compiled[key if entry[5] else (key, r, c)] = entry
            fn, singles, ranges, r0, c0, _, has_ext = entry
            yield title, r, c, text, (fn, r - r0, c - c0, singles, ranges), has_ext


def _evaluate_in_order(wb, constants, formulas):
    """Full dependency order, then one pass (the path for long forward chains and cycles)."""
    book = fastcalc.Book(constants, formulas)
    deps: dict = {}
    run: dict = {}
    for title, r, c, _, (fn, dr, dc, singles, ranges), _ in _compiled_cells(wb, book):
        run[(title, r, c)] = (fn, dr, dc)
        d = []
        for sh, fsh, r1, c1, ar1, ac1 in singles:
            a = r1 if ar1 else r1 + dr
            b = c1 if ac1 else c1 + dc
            if (a, b) in fsh:
                d.append((sh, a, b))
        for sh, r1, c1, r2, c2, ar1, ac1, ar2, ac2 in ranges:
            d.extend(book.formula_cells_in(
                sh, r1 if ar1 else r1 + dr, c1 if ac1 else c1 + dc,
                r2 if ar2 else r2 + dr, c2 if ac2 else c2 + dc))
        deps[(title, r, c)] = d
    try:
        sequence = fastcalc.order(book, deps)
    except Cycle as cyc:
        names = ", ".join(_cell_name(*x) for x in cyc.cells[:12])
        raise EvaluationError(f"circular reference: {names}") from None
    values = book.values
    for key in sequence:
        fn, dr, dc = run[key]
        try:
            v = fn(dr, dc)
        except RecursionError:
            raise Unsupported("formula nested too deeply") from None
        values[key[0]][key[1:]] = fastcalc.stored(v, key, _cell_name)
    return values


def _compile_shape(wb, book, title, text, r, c):
    """Compile the shape of one cell: (closure, single-cell deps, range deps, row, col,
    shared, has external refs)."""
    _check_limits(text, _cell_name(title, r, c))
    _, refs = shape_of(text, r, c)
    quoted_external = has_external_text(text)
    try:
        tree = _attach_flags(parse(text), refs, None, wb, r, c)
        shared = True
    except _Ambiguous:
        tree = _attach_flags_each(parse(text), wb)
        shared = False
    ext = _externals_in(tree)
    if quoted_external and not ext:
        ext = _EXTERNAL_TEXT.findall(text)
    if ext:
        tree = _replace_externals(tree)
    try:
        fn = fastcalc.compile_tree(tree, book, title)
    except Unsupported as e:
        e.where = _cell_name(title, r, c)
        raise
    singles, ranges = [], []
    for leaf in fastcalc.refs_of(tree):
        _, sh, r1, c1, r2, c2, (ar1, ac1, ar2, ac2) = leaf
        if sh:
            if not book.has_sheet(sh):
                continue
            sh = book.canonical(sh)
        else:
            sh = title
        if r1 == r2 and c1 == c2 and ar1 == ar2 and ac1 == ac2:
            singles.append((sh, book.formulas[sh], r1, c1, ar1, ac1))
        else:
            ranges.append((sh, r1, c1, r2, c2, ar1, ac1, ar2, ac2))
    return (fn, tuple(singles), tuple(ranges), r, c, shared, bool(ext))


def _attach_flags_each(tree, wb):
    """A tree compiled for one cell only: every reference fixed."""
    return fastcalc.map_leaves(
        tree, lambda n: n + ((True, True, True, True),) if n[0] == "ref"
        else _attach_flags(n, [], None, wb, 0, 0) if n[0] == "name" else n)


# ------------------------------------------------------------------------------------------
# The reference engine


def evaluate_formulas(wb: WorkbookData) -> Evaluation:
    """formulas.ExcelModel on the file, with Excel comparisons; never follows external links."""
    import formulas
    import numpy as np
    for title, sheet in wb.sheets.items():
        for (r, c), text in sheet.formulas.items():
            _check_limits(text, _cell_name(title, r, c))
            if has_external_text(text):
                raise EvaluationError("the workbook has external references, which the "
                                      "formulas engine would follow; use --engine fast")
    if wb.external_links:
        raise EvaluationError("the workbook has external links, which the formulas engine "
                              "would follow; use --engine fast")
    _install_excel_comparisons()
    solution = _deep_stack(lambda: _excel_model(formulas, wb.path))
    canon = {t.upper(): t for t in wb.sheets}
    values = {t: dict(s.constants) for t, s in wb.sheets.items()}
    ref_re = re.compile(r"^'?\[[^\]]+\](.+?)'?!\$?([A-Z]+)\$?(\d+)$")
    for key, rng in solution.items():
        m = ref_re.match(str(key))
        if not m:
            continue
        sheet = canon.get(m.group(1).replace("''", "'").upper())
        if sheet is None:
            continue
        r, c = int(m.group(3)), col_index(m.group(2))
        if (r, c) not in wb.sheets[sheet].formulas:
            continue
        v = getattr(rng, "value", rng)
        v = np.asarray(v, dtype=object)
        v = v.ravel()[0] if v.size else None
        values[sheet][(r, c)] = _from_formulas(v, _cell_name(sheet, r, c))
    for title, sheet in wb.sheets.items():   # cells formulas did not return
        for k in sheet.formulas:
            if k not in values[title] or k in sheet.constants:
                values[title].setdefault(k, None)
    return Evaluation(values, "formulas")


def _excel_model(formulas, path):
    import contextlib
    import os
    import warnings
    with warnings.catch_warnings(), open(os.devnull, "w") as devnull:
        warnings.simplefilter("ignore")
        with contextlib.redirect_stderr(devnull):
            try:
                model = formulas.ExcelModel().loads(str(path)).finish(circular=True)
                return model.calculate()
            except Exception as e:
                raise EvaluationError(f"formulas could not evaluate the workbook: "
                                      f"{type(e).__name__}: {str(e)[:100]}") from None


#: formulas.ExcelModel recurses once per precedent in a chain: a dt = 0.01 table needs a
#: deeper stack than Python's default. It runs in a thread with this much stack.
DEEP_STACK_BYTES = 512 * 2**20
DEEP_RECURSION_LIMIT = 200_000


def _deep_stack(fn):
    """Run ``fn`` in a thread with a large stack and a high recursion limit."""
    import sys
    import threading
    result: dict = {}

    def run():
        try:
            result["value"] = fn()
        except BaseException as e:  # re-raised in the caller's thread
            result["error"] = e
    old_limit = sys.getrecursionlimit()
    old_size = threading.stack_size()
    try:
        threading.stack_size(DEEP_STACK_BYTES)
        sys.setrecursionlimit(max(old_limit, DEEP_RECURSION_LIMIT))
        t = threading.Thread(target=run, name="formulas-excelmodel")
        t.start()
        t.join()
    finally:
        threading.stack_size(old_size)
        sys.setrecursionlimit(old_limit)
    if "error" in result:
        raise result["error"]
    return result["value"]


def _from_formulas(v, origin):
    import numpy as np
    if type(v).__name__ == "XlError":
        return XlErr(str(v), origin)
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, float, np.integer, np.floating)):
        return float(v)
    if isinstance(v, str):
        return v
    if v is None or type(v).__name__ in ("Token", "EMPTY"):
        return 0.0
    return v


def _formulas_implements(name: str) -> bool:
    from formulas.functions import get_functions, not_implemented
    f = get_functions().get(name.upper())
    return f is not None and f is not not_implemented and \
        getattr(f, "__name__", "") != "not_implemented"


def evaluate(wb: WorkbookData, engine: str = "auto") -> Evaluation:
    """Every formula of ``wb`` recomputed, by the named engine."""
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}")
    if engine in ("auto", "fast"):
        try:
            return evaluate_fast(wb)
        except Unsupported as e:
            where = getattr(e, "where", None)
            func = re.match(r"function (\S+)\(\)", str(e))
            if func and not _formulas_implements(func.group(1)):
                raise EvaluationError(f"cannot evaluate {func.group(1)}() in {where}: "
                                      "no spreadsheet engine here implements it") from None
            if where:
                e = Unsupported(f"{e} in {where}")
            if engine == "fast":
                raise EvaluationError(f"the fast engine cannot evaluate this workbook: {e}") \
                    from None
            ev = evaluate_formulas(wb)
            ev.notes.append(f"fast engine: {e}; evaluated with formulas.ExcelModel")
            return ev
    return evaluate_formulas(wb)
