"""The fast evaluation engine: compile each formula shape once, evaluate cells in order.

Formulas arrive already parsed (by the ``formulas`` package, in :mod:`rocketsheet.evaluate`) as
plain tuples. Cells that share a relative (R1C1) shape share one compiled closure, called with
the cell's offset from the cell it was compiled for, so nothing is parsed per cell and no
dispatcher runs per cell. Semantics follow ``formulas`` (the authority), with comparisons at
Excel's and LibreOffice's 15 significant digits (:func:`excel_equal`).

Anything this engine cannot prove it handles raises :class:`Unsupported`; the caller then
evaluates the whole workbook with ``formulas.ExcelModel``.

AST nodes: ("num", x) ("str", s) ("bool", b) ("err", code) ("empty",)
("ref", sheet|None, r1, c1, r2, c2, (r1abs, c1abs, r2abs, c2abs))
("op", sym, a, b) ("un", sym, a) ("fn", NAME, [args]).
"""

from __future__ import annotations

import bisect
import math
from decimal import ROUND_HALF_UP, Decimal
from typing import Callable


class Unsupported(Exception):
    """A construct the fast engine does not handle; fall back to formulas.ExcelModel."""


class Cycle(Exception):
    """A circular reference; ``cells`` lists the cells in the cycle."""

    def __init__(self, cells):
        super().__init__("circular reference")
        self.cells = cells


class XlErr:
    """An Excel error value (#DIV/0!, #VALUE!, ...), with the cell it started in."""

    __slots__ = ("code", "origin")

    def __init__(self, code: str, origin=None):
        self.code = code
        self.origin = origin

    def __eq__(self, other):
        return isinstance(other, XlErr) and other.code == self.code

    def __hash__(self):
        return hash(self.code)

    def __repr__(self):
        return self.code

    __str__ = __repr__


DIV0, VALUE, NUM, NA, REF, NAME = "#DIV/0!", "#VALUE!", "#NUM!", "#N/A", "#REF!", "#NAME?"

#: 2**-48, the relative tolerance of LibreOffice's rtl::math::approxEqual (Excel: 15 digits).
EXCEL_EQ_TOL = 1.0 / (16777216.0 * 16777216.0)


def excel_equal(a: float, b: float) -> bool:
    """Equality as Excel and LibreOffice decide it: within about 15 significant digits."""
    if a == b:
        return True
    if a == 0.0 or b == 0.0:
        return False
    d = abs(a - b)
    return d < abs(a) * EXCEL_EQ_TOL and d < abs(b) * EXCEL_EQ_TOL


class Range:
    """A rectangular reference, evaluated lazily by the functions that take ranges."""

    __slots__ = ("book", "sheet", "r1", "c1", "r2", "c2")

    def __init__(self, book, sheet, r1, c1, r2, c2):
        self.book, self.sheet = book, sheet
        self.r1, self.c1, self.r2, self.c2 = r1, c1, r2, c2

    def cells(self):
        """(row, col, value) of the populated cells, row by row."""
        return self.book.populated(self.sheet, self.r1, self.c1, self.r2, self.c2)

    def values(self):
        for _, _, v in self.cells():
            yield v

    def get(self, i: int, j: int):
        return self.book.get(self.sheet, self.r1 + i, self.c1 + j)

    @property
    def shape(self):
        return (self.r2 - self.r1 + 1, self.c2 - self.c1 + 1)


# ------------------------------------------------------------------------------------------
# Coercions, as formulas does them.


def _num(v):
    """A scalar as a number for arithmetic; returns XlErr on failure."""
    t = type(v)
    if t is float:
        return v
    if t is int or t is bool:
        return float(v)
    if v is None:
        return 0.0
    if t is XlErr:
        return v
    if t is str:
        try:
            return float(v)
        except ValueError:
            return XlErr(VALUE)
    if t is Range:
        return _num(_scalar(v))
    return XlErr(VALUE)


def _scalar(v):
    if type(v) is Range:
        if v.shape == (1, 1):
            return v.get(0, 0)
        raise Unsupported("a multi-cell range used as a single value")
    return v


def _finite(x: float):
    if x != x or x in (math.inf, -math.inf):
        return XlErr(NUM)
    return x


def _arith(op: str) -> Callable:
    def f(a, b):
        a, b = _scalar(a), _scalar(b)
        if type(a) is XlErr:          # an error operand wins over a conversion error, as in
            return a                  # formulas: "x"^#N/A is #N/A
        if type(b) is XlErr:
            return b
        a = _num(a)
        if type(a) is XlErr:
            return a
        b = _num(b)
        if type(b) is XlErr:
            return b
        if op == "+":
            return _finite(a + b)
        if op == "-":
            return _finite(a - b)
        if op == "*":
            return _finite(a * b)
        if op == "/":
            if b == 0:
                return XlErr(DIV0)
            return _finite(a / b)
        # "^"
        if a == 0 and b < 0:
            return XlErr(DIV0)               # Excel: =0^-1 is #DIV/0!
        if a < 0 and b != int(b):
            return XlErr(NUM)
        try:
            return _finite(float(a ** b))
        except OverflowError:                # Excel: a result beyond 1.8E308 is #NUM!
            return XlErr(NUM)
    return f


def _type_id(v):
    t = type(v)
    if t is bool:
        return 2
    if t is str:
        return 1
    return 0


def _compare(op: str) -> Callable:
    def f(a, b):
        a, b = _scalar(a), _scalar(b)
        if type(a) is XlErr:
            return a
        if type(b) is XlErr:
            return b
        if a is None:
            a = "" if type(b) is str else 0.0
        if b is None:
            b = "" if type(a) is str else 0.0
        ta, tb = _type_id(a), _type_id(b)
        if ta != tb:
            eq, lt = False, ta < tb
        elif ta == 1:
            a, b = a.upper(), b.upper()
            eq, lt = a == b, a < b
        elif ta == 2:
            eq, lt = a == b, a < b
        else:
            a, b = float(a), float(b)
            eq = excel_equal(a, b)
            lt = a < b and not eq
        if op == "=":
            return eq
        if op == "<>":
            return not eq
        if op == "<":
            return lt
        if op == "<=":
            return lt or eq
        if op == ">":
            return not lt and not eq
        return not lt  # ">="
    return f


def _concat(a, b):
    a, b = _scalar(a), _scalar(b)
    for v in (a, b):
        if type(v) is XlErr:
            return v
    return _text(a) + _text(b)


def _text(v) -> str:
    if v is None:
        return ""
    if type(v) is bool:
        return "TRUE" if v else "FALSE"
    if type(v) is float or type(v) is int:
        raise Unsupported("a number joined as text")
    return str(v)


BINARY = {op: _arith(op) for op in "+-*/^"}
BINARY.update({op: _compare(op) for op in ("=", "<>", "<", "<=", ">", ">=")})
BINARY["&"] = _concat


def _neg(a):
    a = _num(_scalar(a))
    return a if type(a) is XlErr else -a


def _pct(a):
    a = _num(_scalar(a))
    return a if type(a) is XlErr else a / 100.0


#: formulas reads "--x" as "+x" (no conversion): --TRUE stays TRUE there, 1 in Excel.
UNARY = {"u-": _neg, "%": _pct, "u+": lambda a: _scalar(a)}


# ------------------------------------------------------------------------------------------
# Functions. Each takes evaluated arguments (scalars or Range objects).


def _numbers(args, *, direct_text=True):
    """Numbers of the arguments, as Excel's statistical functions take them.

    Direct arguments: numbers, booleans and numeric text count; ranges: numbers only.
    Returns a list, or an XlErr.
    """
    out = []
    for a in args:
        if type(a) is Range:
            for v in a.values():
                t = type(v)
                if t is XlErr:
                    return v
                if t is float or t is int:
                    out.append(float(v))
        else:
            t = type(a)
            if t is XlErr:
                return a
            if a is None:
                out.append(0.0)
            elif t is str:
                if not direct_text:
                    continue
                try:
                    out.append(float(a))
                except ValueError:
                    return XlErr(VALUE)
            else:
                out.append(float(a))
    return out


def _f_sum(*args):
    xs = _numbers(args)
    return xs if type(xs) is XlErr else _finite(math.fsum(xs) if len(xs) > 64 else sum(xs))


def _f_max(*args):
    xs = _numbers(args)
    return xs if type(xs) is XlErr else (max(xs) if xs else 0.0)


def _f_min(*args):
    xs = _numbers(args)
    return xs if type(xs) is XlErr else (min(xs) if xs else 0.0)


def _f_average(*args):
    xs = _numbers(args)
    if type(xs) is XlErr:
        return xs
    if not xs:
        return XlErr(DIV0)
    import numpy as np
    return float(np.mean(np.array(xs)))


def _f_stdev(*args):
    xs = _numbers(args)
    if type(xs) is XlErr:
        return xs
    if len(xs) < 2:
        return XlErr(DIV0)
    import numpy as np
    return float(np.std(np.array(xs), ddof=1))


def _f_count(*args):
    n = 0
    for a in args:
        if type(a) is Range:
            n += sum(1 for v in a.values() if type(v) in (float, int))
        elif type(a) in (float, int, bool):
            n += 1
        elif type(a) is str:
            try:
                float(a)
                n += 1
            except ValueError:
                pass
    return float(n)


def _unary_math(fn: Callable, domain: Callable | None = None):
    def f(x):
        x = _num(_scalar(x))
        if type(x) is XlErr:
            return x
        if domain is not None and not domain(x):
            return XlErr(NUM)
        try:
            return _finite(float(fn(x)))
        except (OverflowError, ValueError):
            return XlErr(NUM)
    return f


def _f_if(cond, a=False, b=False):
    cond = _scalar(cond)
    if type(cond) is XlErr:
        return cond
    if type(cond) is str:
        return XlErr(VALUE)
    return _scalar(a) if cond else _scalar(b)


def _f_pi():
    return math.pi


def _f_sign(x):
    x = _num(_scalar(x))
    if type(x) is XlErr:
        return x
    return float((x > 0) - (x < 0))


def _f_round(x, d=0.0):
    x, d = _num(_scalar(x)), _num(_scalar(d))
    for v in (x, d):
        if type(v) is XlErr:
            return v
    p = 10 ** int(d)
    v = float(Decimal(abs(x * p)).quantize(0, rounding=ROUND_HALF_UP)) / p
    return -v if x < 0 else v


def _f_index(rng, row=None, col=None):
    if type(rng) is not Range:
        raise Unsupported("INDEX of a non-range")
    nr, nc = rng.shape
    row = 0.0 if row is None else _num(_scalar(row))
    col = 0.0 if col is None else _num(_scalar(col))
    for v in (row, col):
        if type(v) is XlErr:
            return v
    i, j = int(row), int(col)
    if nr == 1 and col == 0 and nc > 1:
        i, j = 1, i
    if i == 0 or j == 0:
        if nr == 1 and i == 0:
            i = 1
        elif nc == 1 and j == 0:
            j = 1
        else:
            raise Unsupported("INDEX returning a whole row or column")
    if not (1 <= i <= nr and 1 <= j <= nc):
        return XlErr(REF)
    v = rng.get(i - 1, j - 1)
    return 0.0 if v is None else v


def _f_match(value, rng, kind=1.0):
    value = _scalar(value)
    kind = _num(_scalar(kind))
    if type(value) is XlErr:
        return value
    if type(kind) is XlErr:
        return kind
    if type(rng) is not Range or (rng.shape[0] > 1 and rng.shape[1] > 1):
        raise Unsupported("MATCH over a two-dimensional range")
    if kind not in (0, 1):
        raise Unsupported("MATCH of type -1")
    if value is None:
        return XlErr(NA)
    if kind == 1:  # ascending data: the position of the last value <= the one sought
        le, found = BINARY["<="], XlErr(NA)
        for r, c, v in rng.cells():
            if v is None or type(v) is XlErr or _type_id(v) != _type_id(value):
                continue
            if le(v, value) is not True:
                break
            found = float((r - rng.r1) + (c - rng.c1) + 1)
        return found
    eq = BINARY["="]
    for r, c, v in rng.cells():
        if v is None or type(v) is XlErr:
            continue
        if _type_id(v) == _type_id(value) and eq(v, value) is True:
            return float((r - rng.r1) + (c - rng.c1) + 1)
    return XlErr(NA)


def _logical(args):
    out = []
    for a in args:
        vals = a.values() if type(a) is Range else [a]
        for v in vals:
            if type(v) is XlErr:
                return v
            if type(v) in (float, int, bool):
                out.append(bool(v))
            elif type(v) is str and type(a) is not Range:
                return XlErr(VALUE)
    return out


def _f_and(*args):
    xs = _logical(args)
    if type(xs) is XlErr:
        return xs
    return all(xs) if xs else XlErr(VALUE)


def _f_or(*args):
    xs = _logical(args)
    if type(xs) is XlErr:
        return xs
    return any(xs) if xs else XlErr(VALUE)


def _f_not(x):
    x = _scalar(x)
    if type(x) is XlErr:
        return x
    if type(x) is str:
        return XlErr(VALUE)
    return not bool(x)


def _f_isnumber(x):
    return type(_scalar(x)) in (float, int)


def _f_iserror(x):
    return type(_scalar(x)) is XlErr


FUNCTIONS: dict[str, Callable] = {
    "SUM": _f_sum, "MAX": _f_max, "MIN": _f_min, "AVERAGE": _f_average,
    "STDEV": _f_stdev, "STDEV.S": _f_stdev, "_XLFN.STDEV.S": _f_stdev, "COUNT": _f_count,
    "IF": _f_if, "PI": _f_pi, "SIGN": _f_sign, "ROUND": _f_round,
    "INDEX": _f_index, "MATCH": _f_match, "NA": lambda: XlErr(NA),
    # LibreOffice saves a typed TRUE or FALSE as the formula =TRUE() or =FALSE()
    "TRUE": lambda: True, "FALSE": lambda: False, "AND": _f_and, "OR": _f_or, "NOT": _f_not,
    "ISNUMBER": _f_isnumber, "ISERROR": _f_iserror,
    "ABS": _unary_math(abs),
    "SQRT": _unary_math(math.sqrt, lambda x: x >= 0),
    "EXP": _unary_math(math.exp),
    "LN": _unary_math(math.log, lambda x: x > 0),
    "LOG10": _unary_math(math.log10, lambda x: x > 0),
    "TANH": _unary_math(math.tanh),
    "COSH": _unary_math(math.cosh),
    "SINH": _unary_math(math.sinh),
    "ATAN": _unary_math(math.atan),
    "SIN": _unary_math(math.sin), "COS": _unary_math(math.cos), "TAN": _unary_math(math.tan),
}
#: Functions whose arguments may be ranges; every other function takes scalars.
RANGE_FUNCTIONS = {"SUM", "MAX", "MIN", "AVERAGE", "STDEV", "STDEV.S", "_XLFN.STDEV.S",
                   "COUNT", "INDEX", "MATCH", "AND", "OR"}


# ------------------------------------------------------------------------------------------
# Compilation of one shape.


def leaves(node) -> list:
    """Every leaf of a tree (constants, references, names)."""
    out = []
    stack = [node]
    while stack:
        n = stack.pop()
        k = n[0]
        if k == "op":
            stack += [n[2], n[3]]
        elif k == "un":
            stack.append(n[2])
        elif k == "fn":
            stack += list(n[2])
        else:
            out.append(n)
    return out


def refs_of(node) -> list:
    """Every ("ref", ...) leaf of a tree."""
    return [n for n in leaves(node) if n[0] == "ref"]


def map_leaves(node, fn):
    """The tree with every leaf replaced by ``fn(leaf)``."""
    k = node[0]
    if k == "op":
        return ("op", node[1], map_leaves(node[2], fn), map_leaves(node[3], fn))
    if k == "un":
        return ("un", node[1], map_leaves(node[2], fn))
    if k == "fn":
        return ("fn", node[1], tuple(map_leaves(a, fn) for a in node[2]))
    return fn(node)


def compile_tree(node, book, sheet: str, in_range_arg: bool = False):
    """A closure ``f(dr, dc)`` evaluating ``node`` for a cell at offset (dr, dc)."""
    k = node[0]
    if k in ("num", "str", "bool"):
        v = node[1]
        return lambda dr, dc: v
    if k == "empty":
        return lambda dr, dc: None
    if k == "err":
        code = node[1]
        return lambda dr, dc: XlErr(code)
    if k == "ref":
        _, sh, r1, c1, r2, c2, (ar1, ac1, ar2, ac2) = node
        sh = sh or sheet
        if not book.has_sheet(sh):
            return lambda dr, dc: XlErr(REF)
        sh = book.canonical(sh)
        single = r1 == r2 and c1 == c2 and ar1 == ar2 and ac1 == ac2
        get = book.get
        if single and not in_range_arg:
            if ar1 and ac1:
                return lambda dr, dc: get(sh, r1, c1)
            if ac1:
                return lambda dr, dc: get(sh, r1 + dr, c1)
            if ar1:
                return lambda dr, dc: get(sh, r1, c1 + dc)
            return lambda dr, dc: get(sh, r1 + dr, c1 + dc)

        def rng(dr, dc):
            a = r1 if ar1 else r1 + dr
            b = c1 if ac1 else c1 + dc
            c = r2 if ar2 else r2 + dr
            d = c2 if ac2 else c2 + dc
            if min(a, b, c, d) < 1:
                return XlErr(REF)
            return Range(book, sh, a, b, c, d)
        if in_range_arg:
            return rng
        return lambda dr, dc: _scalar(rng(dr, dc))
    if k == "op":
        f = BINARY.get(node[1])
        if f is None:
            raise Unsupported(f"operator {node[1]!r}")
        a = compile_tree(node[2], book, sheet)
        b = compile_tree(node[3], book, sheet)
        return lambda dr, dc: f(a(dr, dc), b(dr, dc))
    if k == "un":
        f = UNARY.get(node[1])
        if f is None:
            raise Unsupported(f"operator {node[1]!r}")
        a = compile_tree(node[2], book, sheet)
        return lambda dr, dc: f(a(dr, dc))
    if k == "fn":
        name = node[1]
        f = FUNCTIONS.get(name)
        if f is None:
            raise Unsupported(f"function {name}()")
        takes_ranges = name in RANGE_FUNCTIONS
        args = [compile_tree(a, book, sheet, in_range_arg=takes_ranges) for a in node[2]]
        if name == "IF":  # evaluate only the branch taken (same value, less work)
            cond = args[0]
            yes = args[1] if len(args) > 1 else (lambda dr, dc: False)
            no = args[2] if len(args) > 2 else (lambda dr, dc: False)

            def f_if(dr, dc):
                c = _scalar(cond(dr, dc))
                if type(c) is XlErr:
                    return c
                if type(c) is str:
                    return XlErr(VALUE)
                return _scalar(yes(dr, dc) if c else no(dr, dc))
            return f_if
        try:
            import inspect
            inspect.signature(f).bind(*args)
        except TypeError:
            raise Unsupported(f"{name}() with {len(args)} arguments") from None
        if len(args) == 1:
            a0 = args[0]
            return lambda dr, dc: f(a0(dr, dc))
        if len(args) == 2:
            a0, a1 = args
            return lambda dr, dc: f(a0(dr, dc), a1(dr, dc))
        return lambda dr, dc: f(*[a(dr, dc) for a in args])
    raise Unsupported(f"node {k}")


# ------------------------------------------------------------------------------------------
# The book: values, populated-cell index, evaluation order.


class Book:
    """Cell values of a workbook while it is evaluated."""

    pending = None          #: sheet -> {(r, c): compiled cell} still to compute (on demand)

    def __init__(self, sheets: dict[str, dict], formulas: dict[str, dict]):
        # sheets: title -> {(r, c): constant}; formulas: title -> {(r, c): compiled info}
        self._canon = {t.upper(): t for t in sheets}
        self.values: dict[str, dict] = {t: dict(v) for t, v in sheets.items()}
        self.formulas = formulas
        self._cols: dict[str, dict[int, list]] = {}
        for t in sheets:
            cols: dict[int, set] = {}
            for (r, c) in list(sheets[t]) + list(formulas.get(t, {})):
                cols.setdefault(c, set()).add(r)
            self._cols[t] = {c: sorted(rs) for c, rs in cols.items()}
        self._fcols: dict[str, dict[int, list]] = {}
        for t, fs in formulas.items():
            cols = {}
            for (r, c) in fs:
                cols.setdefault(c, []).append(r)
            self._fcols[t] = {c: sorted(rs) for c, rs in cols.items()}

    def has_sheet(self, name: str) -> bool:
        return name.upper() in self._canon

    def canonical(self, name: str) -> str:
        return self._canon[name.upper()]

    def get(self, sheet: str, r: int, c: int):
        v = self.values[sheet].get((r, c), _MISSING)
        if v is _MISSING:
            pending = self.pending
            if pending is None:
                return None
            cell = pending[sheet].pop((r, c), None)
            if cell is None:
                if (sheet, r, c) in self.computing:
                    raise Cycle([(sheet, r, c)])
                return None
            return self._compute(sheet, r, c, cell)
        return v

    def _compute(self, sheet, r, c, cell):
        key = (sheet, r, c)
        self.computing.add(key)
        v = stored(cell[0](cell[1], cell[2]), key, self.cell_name)
        self.computing.discard(key)
        self.values[sheet][(r, c)] = v
        return v

    def populated(self, sheet, r1, c1, r2, c2):
        vals = self.values[sheet] if self.pending is None else _Lazy(self, sheet)
        cols = self._cols[sheet]
        keys = sorted(c for c in cols if c1 <= c <= c2)
        if len(keys) == 1:
            rows = cols[keys[0]]
            c = keys[0]
            for r in rows[bisect.bisect_left(rows, r1):bisect.bisect_right(rows, r2)]:
                yield r, c, vals.get((r, c))
            return
        cells = []
        for c in keys:
            rows = cols[c]
            for r in rows[bisect.bisect_left(rows, r1):bisect.bisect_right(rows, r2)]:
                cells.append((r, c))
        cells.sort()
        for r, c in cells:
            yield r, c, vals.get((r, c))

    def formula_cells_in(self, sheet, r1, c1, r2, c2):
        cols = self._fcols.get(sheet, {})
        for c, rows in cols.items():
            if c1 <= c <= c2:
                for r in rows[bisect.bisect_left(rows, r1):bisect.bisect_right(rows, r2)]:
                    yield (sheet, r, c)


_MISSING = object()


class _Lazy:
    """values.get for one sheet that computes pending formula cells on demand."""

    __slots__ = ("book", "sheet")

    def __init__(self, book, sheet):
        self.book, self.sheet = book, sheet

    def get(self, key):
        return self.book.get(self.sheet, key[0], key[1])


def stored(v, key, cell_name):
    """A computed value as a cell holds it: empty -> 0, an error with its origin cell."""
    t = type(v)
    if t is float:
        return v
    if v is None:
        return 0.0
    if t is Range:
        return _scalar(v)
    if t is XlErr and v.origin is None:
        return XlErr(v.code, cell_name(*key))
    return v


def evaluate_on_demand(book: Book, cells: dict, cell_name) -> dict:
    """Compute every formula cell in sheet and row order, precedents on demand.

    Raises RecursionError for an on-demand chain deeper than Python's stack, and Cycle for a
    circular reference; the caller then evaluates in full dependency order.
    """
    book.pending = {t: dict(cs) for t, cs in cells.items()}
    book.computing = set()
    book.cell_name = cell_name
    try:
        for sheet, pend in book.pending.items():
            for key in list(pend):
                cell = pend.pop(key, None)
                if cell is not None:
                    book._compute(sheet, key[0], key[1], cell)
    finally:
        book.pending = None
    return book.values


def order(book: Book, deps: dict) -> list:
    """Cells in dependency order; raises Cycle with the cells of a cycle.

    Cells come in sheet and row order; one whose precedents are all done is taken at once,
    others by an iterative depth-first search (no recursion, so 100 000 chained cells are
    fine).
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
