"""Compile one formula shape to a closure ``f(dr, dc)``.

Cells that share a relative (R1C1) shape share one closure, called with the cell's offset
from the cell it was compiled for; nothing is parsed or dispatched per cell. Functions come
from the registry of :mod:`rocketsheet.engine.functions`, which says how each argument is
coerced; operators follow :mod:`rocketsheet.engine.values`.

Reaching outside the file is never compiled into anything that runs: a reference to another
file, a DDE link and the functions in ``functions.OUTSIDE`` compile to #REF! and are recorded
in ``Compiler.outside`` for the report. A construct not compiled here raises
:class:`Unsupported`, and the caller sends the cells of that shape to the reference engine.
"""

from __future__ import annotations

from ..errors import Unsupported
from .functions import OUTSIDE, Context, find
from .functions.math import power
from .fuse import fused
from .schedule import _MISSING     # absent, or being computed: ask the book
from .values import (NAME, REF, VALUE, Array, Range, XlErr, approx_add, approx_sub, compare,
                     excel_equal, scalar, text_result, to_bool, to_number, to_text)


# ------------------------------------------------------------------------------------------
# Operators on scalars.


def _arith(op):
    def add(a, b):
        if type(a) is float and type(b) is float:
            s = approx_add(a, b)
            return s if s - s == 0.0 else _num_err()
        return _slow(a, b, approx_add)

    def sub(a, b):
        if type(a) is float and type(b) is float:
            s = approx_sub(a, b)
            return s if s - s == 0.0 else _num_err()
        return _slow(a, b, approx_sub)

    def mul(a, b):
        if type(a) is float and type(b) is float:
            s = a * b
            return s if s - s == 0.0 else _num_err()
        return _slow(a, b, lambda x, y: x * y)

    def div(a, b):
        if type(a) is float and type(b) is float and b != 0.0:
            s = a / b
            return s if s - s == 0.0 else _num_err()
        return _slow(a, b, _divide)

    def pow_(a, b):
        if type(a) is float and type(b) is float:
            return power(a, b)
        return _slow(a, b, power)
    return {"+": add, "-": sub, "*": mul, "/": div, "^": pow_}[op]


def _num_err():
    return XlErr("#NUM!")


def _divide(x, y):
    if y == 0.0:
        return XlErr("#DIV/0!")
    return x / y


def _slow(a, b, fn):
    if type(a) is XlErr:          # the left error wins, before any conversion error
        return a
    if type(b) is XlErr:
        return b
    x = to_number(a)
    if type(x) is XlErr:
        return x
    y = to_number(b)
    if type(y) is XlErr:
        return y
    r = fn(x, y)
    if type(r) is float and r - r != 0.0:
        return _num_err()
    return r


def _comparison(op):
    tests = {"=": lambda eq, lt: eq, "<>": lambda eq, lt: not eq, "<": lambda eq, lt: lt,
             "<=": lambda eq, lt: lt or eq, ">": lambda eq, lt: not lt and not eq,
             ">=": lambda eq, lt: not lt}
    test = tests[op]

    def f(a, b):
        if type(a) is float and type(b) is float:
            eq = a == b or excel_equal(a, b)
            return test(eq, a < b and not eq)
        r = compare(a, b)
        if type(r) is XlErr:
            return r
        return test(*r)
    return f


def _concat(a, b):
    if type(a) is XlErr:
        return a
    if type(b) is XlErr:
        return b
    x, y = to_text(a), to_text(b)
    if type(x) is XlErr:
        return x
    if type(y) is XlErr:
        return y
    return text_result(x + y)


BINARY = {op: _arith(op) for op in "+-*/^"}
BINARY.update({op: _comparison(op) for op in ("=", "<>", "<", "<=", ">", ">=")})
BINARY["&"] = _concat


def _neg(a):
    if type(a) is float:
        return -a
    x = to_number(a)
    return x if type(x) is XlErr else -x


def _pct(a):
    x = to_number(a)
    return x if type(x) is XlErr else x / 100.0


UNARY = {"u-": _neg, "%": _pct, "u+": lambda a: a}      # unary plus converts nothing


# ------------------------------------------------------------------------------------------
# Array evaluation (SUMPRODUCT's arguments): element by element, with broadcasting.


def _as_grid(v):
    if type(v) is Range:
        return v.rows()
    if type(v) is Array:
        return v.rows
    return None


def _elementwise(fn, *vals):
    grids = [_as_grid(v) for v in vals]
    if all(g is None for g in grids):
        return fn(*vals)
    nr = max(len(g) for g in grids if g is not None)
    nc = max(len(g[0]) for g in grids if g is not None)
    rows = []
    for i in range(nr):
        row = []
        for j in range(nc):
            args = []
            for g, v in zip(grids, vals):
                if g is None:
                    args.append(v)
                else:
                    gi = g[i if len(g) > 1 else 0] if (len(g) > i or len(g) == 1) else None
                    if gi is None or not (len(gi) > j or len(gi) == 1):
                        args.append(XlErr("#N/A"))
                    else:
                        args.append(gi[j if len(gi) > 1 else 0])
            row.append(fn(*args))
        rows.append(row)
    return Array(rows)


def range_at(r1, c1, r2, c2, absolute, dr, dc):
    """A shape's range reference in the cell ``dr`` rows and ``dc`` columns from the one it
    was compiled at: (top, left, bottom, right), the corners normalised as Excel does
    (``A2:A1`` is ``A1:A2``). ``absolute``: the $ flags of r1, c1, r2, c2."""
    ar1, ac1, ar2, ac2 = absolute
    a = r1 if ar1 else r1 + dr
    b = c1 if ac1 else c1 + dc
    c = r2 if ar2 else r2 + dr
    d = c2 if ac2 else c2 + dc
    if a > c:
        a, c = c, a
    if b > d:
        b, d = d, b
    return a, b, c, d


def _fast_sum(rule):
    """The closure of a sum or difference: ``rule`` (approx_add or approx_sub) on two floats,
    anything else (and a result that is not finite) by the operator's own slow path."""
    def make(a, b, slow):
        def f(dr, dc):
            x = a(dr, dc)
            y = b(dr, dc)
            if type(x) is float and type(y) is float:
                s = rule(x, y)
                if s - s == 0.0:
                    return s
            return slow(x, y)
        return f
    return make


def _fast_mul(a, b, slow):
    def f(dr, dc):
        x = a(dr, dc)
        y = b(dr, dc)
        if type(x) is float and type(y) is float:
            s = x * y
            if s - s == 0.0:
                return s
        return slow(x, y)
    return f


def _fast_div(a, b, slow):
    def f(dr, dc):
        x = a(dr, dc)
        y = b(dr, dc)
        if type(x) is float and type(y) is float and y != 0.0:
            s = x / y
            if s - s == 0.0:
                return s
        return slow(x, y)
    return f


_FAST = {"+": _fast_sum(approx_add), "-": _fast_sum(approx_sub), "*": _fast_mul,
         "/": _fast_div}


#: Functions whose result may be a reference (a Range): in a single-value place it is met
#: with the formula's row or column.
RETURNS_REFERENCE = {"INDEX", "OFFSET", "INDIRECT"}


class Compiler:
    """Compiles trees for one book. ``names(name, sheet)`` resolves a defined name to a tree
    (or None); ``outside`` collects (sheet, row, col, text) of what reaches outside the file;
    ``functions_used`` the function names met."""

    #: whether float arithmetic is fused into one generated function per shape (engine.fuse)
    fuse = True

    def __init__(self, book, names):
        self.book = book
        self.names = names
        self.outside: list = []
        self.volatile = False

    def compile(self, tree, sheet: str, row: int, col: int):
        """The closure of ``tree`` for the cell (sheet, row, col), and its references as
        (sheet, r1, c1, r2, c2, flags) for the scheduler."""
        self.sheet, self.row, self.col = sheet, row, col
        self.refs = []
        self.volatile = False
        self._names_seen = []
        fn = self.node(tree, "value")
        if self.fuse:
            fn = fused(self, tree, fn) or fn
        return fn, self.refs

    # -- leaves --------------------------------------------------------------------------

    def _record_outside(self, text):
        self.outside.append((self.sheet, self.row, self.col, text))

    def node(self, n, mode):
        k = n[0]
        if k in ("num", "str", "bool"):
            v = n[1]
            return lambda dr, dc: v
        if k == "empty":
            return lambda dr, dc: None
        if k == "err":
            code = n[1]
            return lambda dr, dc: XlErr(code)
        if k == "ref":
            return self.ref(n, mode)
        if k == "name":
            return self.name(n, mode)
        if k in ("external", "outside"):
            self._record_outside(n[1])
            return lambda dr, dc: XlErr(REF)
        if k == "unsupported":
            raise Unsupported(n[1])
        if k == "op":
            return self.op(n, mode)
        if k == "chain":
            return self.chain(n, mode)
        if k == "un":
            return self.unary(n, mode)
        if k == "fn":
            return self.call(n, mode)
        raise Unsupported(f"node {k}")

    def ref(self, n, mode):
        _, sh, r1, c1, r2, c2, (ar1, ac1, ar2, ac2) = n
        book = self.book
        sh = sh or self.sheet
        if not book.has_sheet(sh):
            return lambda dr, dc: XlErr(REF)
        sh = book.canonical(sh)
        self.refs.append((sh, r1, c1, r2, c2, (ar1, ac1, ar2, ac2)))
        single = r1 == r2 and c1 == c2 and ar1 == ar2 and ac1 == ac2
        if single and mode == "value":
            # the sheet's value dict first (a computed cell), the book for the rest
            vget = book.values[sh].get
            demand = book.demand
            M = _MISSING
            if ar1 and ac1:
                key = (r1, c1)

                def fixed(dr, dc):
                    v = vget(key, M)
                    return demand(sh, key) if v is M else v
                return fixed
            if ac1:
                def col_fixed(dr, dc):
                    k = (r1 + dr, c1)
                    v = vget(k, M)
                    return demand(sh, k) if v is M else v
                return col_fixed
            if ar1:
                def row_fixed(dr, dc):
                    k = (r1, c1 + dc)
                    v = vget(k, M)
                    return demand(sh, k) if v is M else v
                return row_fixed

            def relative(dr, dc):
                k = (r1 + dr, c1 + dc)
                v = vget(k, M)
                return demand(sh, k) if v is M else v
            return relative

        flags = (ar1, ac1, ar2, ac2)

        def rng(dr, dc):
            a, b, c, d = range_at(r1, c1, r2, c2, flags, dr, dc)
            if a < 1 or b < 1 or c > 1_048_576 or d > 16_384:
                return XlErr(REF)
            return Range(book, sh, a, b, c, d)
        if mode == "value":
            return self._scalarised(rng)
        return rng

    def _scalarised(self, f):
        r0, c0 = self.row, self.col

        def g(dr, dc):
            v = f(dr, dc)
            return scalar(v, r0 + dr, c0 + dc) if type(v) is Range or type(v) is Array else v
        return g

    def name(self, n, mode):
        _, name, qualifier = n
        if (name, qualifier) in self._names_seen:          # a name defined by itself
            return lambda dr, dc: XlErr(NAME)
        tree = self.names(name, qualifier or self.sheet)
        if tree is None:
            return lambda dr, dc: XlErr(NAME)
        self._names_seen.append((name, qualifier))
        try:
            return self.node(tree, mode)
        finally:
            self._names_seen.pop()

    # -- operators -----------------------------------------------------------------------

    def op(self, n, mode):
        sym = n[1]
        if mode == "array":
            a, b = self.node(n[2], "array"), self.node(n[3], "array")
            f = BINARY[sym]
            return lambda dr, dc: _elementwise(f, a(dr, dc), b(dr, dc))
        f = BINARY.get(sym)
        if f is None:
            raise Unsupported(f"operator {sym!r}")
        a, b = self.node(n[2], "value"), self.node(n[3], "value")
        fast = _FAST.get(sym)
        if fast is not None:
            return fast(a, b, f)
        return lambda dr, dc: f(a(dr, dc), b(dr, dc))

    def chain(self, n, mode):
        if mode == "array":
            tree = n[2][0]
            for sym, operand in zip(n[1], n[2][1:]):
                tree = ("op", sym, tree, operand)
            return self.node(tree, "array")        # short in practice
        fns = [BINARY[s] for s in n[1]]
        parts = [self.node(x, "value") for x in n[2]]
        first, rest = parts[0], list(zip(fns, parts[1:]))

        def f(dr, dc):
            v = first(dr, dc)
            for fn, p in rest:
                v = fn(v, p(dr, dc))
            return v
        return f

    def unary(self, n, mode):
        f = UNARY[n[1]]
        a = self.node(n[2], "array" if mode == "array" else "value")
        if mode == "array":
            return lambda dr, dc: _elementwise(f, a(dr, dc))
        return lambda dr, dc: f(a(dr, dc))

    # -- functions -----------------------------------------------------------------------

    def call(self, n, mode):
        name, args = n[1], n[2]
        if name == ":":
            return self.range_operator(args, mode)
        if name in OUTSIDE:
            self._record_outside(f"{name}() (not executed)")
            return lambda dr, dc: XlErr(REF)
        spec = find(name)
        if spec is None:
            raise Unsupported(f"function {name}()")
        if not spec.accepts(len(args)):
            raise Unsupported(f"{name}() with {len(args)} arguments")
        if spec.volatile:
            self.volatile = True
        if name == "CELL" and args and args[0][0] == "str" and \
                args[0][1].lower() not in ("row", "col", "address", "contents"):
            self._record_outside(f'CELL("{args[0][1]}") (not evaluated)')
            return lambda dr, dc: XlErr(REF)
        if name == "TEXT" and len(args) == 2 and args[1][0] == "str":
            from .functions.text import supported_format
            if not supported_format(args[1][1]):
                raise Unsupported(f'TEXT format "{args[1][1][:20]}"')
        if spec.lazy:
            return self.lazy(spec, args, mode)
        if mode == "array" and all(spec.kind(i) in _SCALAR_KINDS for i in range(len(args))):
            return self.elementwise(spec, args)
        compiled = []
        kinds = []
        for i, a in enumerate(args):
            kind = spec.kind(i)
            if kind == "array":
                compiled.append(self.node(a, "array"))
            elif kind == "ref":
                compiled.append(self.node(a, "ref"))
            else:
                compiled.append(self.node(a, "value"))
            kinds.append(kind)
        impl = spec.impl
        coerce = [_COERCE[k] for k in kinds]
        ctx_fn = None
        if spec.context:
            book, sheet, r0, c0 = self.book, self.sheet, self.row, self.col
            ctx_fn = lambda dr, dc: Context(book, sheet, r0 + dr, c0 + dc)  # noqa: E731
        f = _call(impl, compiled, coerce, ctx_fn)
        if mode == "value" and name in RETURNS_REFERENCE:
            return self._scalarised(f)
        return f

    def elementwise(self, spec, args):
        """A function of single values applied to each element of array arguments."""
        compiled = [self.node(a, "array") for a in args]
        coerce = [_COERCE[spec.kind(i)] for i in range(len(args))]
        impl = spec.impl

        def one(*vals):
            out = []
            for v, c in zip(vals, coerce):
                v = c(v)
                if type(v) is XlErr:
                    return v
                out.append(v)
            return impl(*out)
        return lambda dr, dc: _elementwise(one, *[a(dr, dc) for a in compiled])

    def lazy(self, spec, args, mode):
        inner = "ref" if mode == "ref" else "value"
        compiled = [self.node(a, "value" if i == 0 else inner) for i, a in enumerate(args)]
        impl = spec.impl
        if spec.name == "IF":
            cond = compiled[0]
            yes = compiled[1] if len(compiled) > 1 else (lambda dr, dc: True)
            no = compiled[2] if len(compiled) > 2 else (lambda dr, dc: False)

            def f_if(dr, dc):
                c = cond(dr, dc)
                if c is True:
                    return yes(dr, dc)
                if c is False:
                    return no(dr, dc)
                c = to_bool(c)
                if type(c) is XlErr:
                    return c
                return yes(dr, dc) if c else no(dr, dc)
            f = f_if
        else:
            def f(dr, dc):
                return impl(compiled, dr, dc)
        return f

    def range_operator(self, args, mode):
        a, b = self.node(args[0], "ref"), self.node(args[1], "ref")

        def f(dr, dc):
            x, y = a(dr, dc), b(dr, dc)
            for v in (x, y):
                if type(v) is XlErr:
                    return v
            if type(x) is not Range or type(y) is not Range or x.sheet != y.sheet:
                return XlErr(VALUE)
            return Range(x.book, x.sheet, min(x.r1, y.r1), min(x.c1, y.c1),
                         max(x.r2, y.r2), max(x.c2, y.c2))
        self.volatile = True          # its extent is known only when evaluated
        return self._scalarised(f) if mode == "value" else f


def _value(v):
    return scalar(v) if type(v) is Range else v


def _c_number(v):
    if type(v) is float:
        return v
    return to_number(_value(v))


def _c_text(v):
    return to_text(_value(v))


def _c_logical(v):
    return to_bool(_value(v))


def _c_value(v):
    return _value(v)


def _c_raw(v):
    return v


_COERCE = {"number": _c_number, "text": _c_text, "logical": _c_logical, "value": _c_value,
           "any": _c_value, "ref": _c_raw, "array": _c_raw}
_SCALAR_KINDS = ("number", "text", "logical", "value")
_STOPS_AT_ERROR = {_c_number, _c_text, _c_logical, _c_value}


def _call(impl, compiled, coerce, ctx_fn):
    """The closure calling ``impl`` with coerced arguments; a coerced error is returned."""
    n = len(compiled)
    checks = [c in _STOPS_AT_ERROR for c in coerce]
    if ctx_fn is None and n == 1 and coerce[0] is _c_number:
        a0 = compiled[0]

        def f1(dr, dc):
            x = a0(dr, dc)
            if type(x) is not float:
                x = to_number(_value(x))
                if type(x) is XlErr:
                    return x
            return impl(x)
        return f1
    if ctx_fn is None and all(c is _c_raw for c in coerce):
        if n == 1:
            a0 = compiled[0]
            return lambda dr, dc: impl(a0(dr, dc))
        return lambda dr, dc: impl(*[a(dr, dc) for a in compiled])
    pairs = list(zip(compiled, coerce, checks))

    def f(dr, dc):
        vals = []
        for a, c, check in pairs:
            v = c(a(dr, dc))
            if check and type(v) is XlErr:
                return v
            vals.append(v)
        if ctx_fn is not None:
            return impl(ctx_fn(dr, dc), *vals)
        return impl(*vals)
    return f
