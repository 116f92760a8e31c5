"""Compile one formula shape to a closure ``f(dr, dc)``.

Cells that share a relative (R1C1) shape share one closure, called with the cell's offset
from the cell it was compiled for; nothing is parsed or dispatched per cell. Functions come
from the registry (:mod:`rocketsheet.engine.functions.library`), and their arguments are
coerced as :mod:`rocketsheet.engine.args` says; operators are
:mod:`rocketsheet.engine.operators`.

Reaching outside the file is never compiled into anything that runs: a reference to another
file, a DDE link and the functions in ``registry.OUTSIDE`` compile to #REF! and are recorded
in ``Compiler.outside`` for the report. A construct not compiled here raises
:class:`Unsupported`, and the caller sends the cells of that shape to the reference engine.
"""

from __future__ import annotations

from ..errors import EvaluationError, Unsupported
from .address import cell_name
from .args import LIST_KINDS, MODE, SCALAR_KINDS, caller, elementwise_one
from .functions.library import find
from .functions.registry import OUTSIDE, Context
from .functions.text import supported_format
from .fuse import fused
from . import lambdas
from .operators import BINARY, FAST, UNARY, elementwise
from .schedule import _MISSING     # absent, or being computed: ask the book
from .values import MAX_CELLS, NAME, NULL, REF, VALUE, Array, Range, XlErr, scalar, to_bool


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


#: Functions whose result may be a reference (a Range) or an array: in a single-value place
#: it is met with the formula's row or column (an array: its first element).
RETURNS_REFERENCE = {"INDEX", "OFFSET", "INDIRECT", "SEQUENCE"}
#: Functions whose value is an array of their own (not applied element by element to arrays).
RETURNS_ARRAY = {"SEQUENCE"}
#: The functions of one value of any kind (errors included) that an array argument
#: (SUMPRODUCT's) applies to each element, as Excel and LibreOffice do:
#: SUMPRODUCT(ISNUMBER(B3:B29)*1) counts the numbers. TYPE and N of a range stay one value.
ARRAY_ANY = frozenset({"ISNUMBER", "ISTEXT", "ISNONTEXT", "ISLOGICAL", "ISERROR", "ISERR",
                       "ISNA"})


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
        self.name_work = 0          # names compiled, over every shape of the book

    def compile(self, tree, sheet: str, row: int, col: int, mode: str = "value"):
        """The closure of ``tree`` for the cell (sheet, row, col), and its references as
        (sheet, r1, c1, r2, c2, flags) for the scheduler. ``mode="array"``: the value of a
        dynamic array's anchor, an array (engine.spill)."""
        self.sheet, self.row, self.col = sheet, row, col
        self.refs = []
        self.volatile = False
        self._names_seen = []
        self._let_scopes: list = []
        self._names_done = {}
        fn = self.node(tree, mode)
        if self.fuse and mode == "value":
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
        if k == "arr":           # {1,2,3}: an array where one is read, else its first element
            a = Array([list(r) for r in n[1]])
            return (lambda dr, dc: a) if mode != "value" else (lambda dr, dc, v=a.rows[0][0]: v)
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
        """A defined name's tree, compiled once per shape and mode (a name used twice in its
        own definition would otherwise be compiled 2**depth times), its value kept for the
        last cell it was evaluated for (likewise evaluated). A name that reaches itself is a
        circular reference, reported as a cell cycle is."""
        _, name, qualifier = n
        if qualifier is None:
            for scope in reversed(self._let_scopes):     # LET's names hide defined names
                if name in scope:
                    return self._let_name(scope[name], mode)
        key = (name, qualifier, mode)
        done = self._names_done.get(key)
        if done is not None:
            return done
        if any(seen[:2] == (name, qualifier) for seen in self._names_seen):
            chain = [seen[0] for seen in self._names_seen] + [name]
            raise EvaluationError(f"circular reference: the defined name {name} refers to "
                                  f"itself ({' -> '.join(chain[chain.index(name):])}), used "
                                  f"in {cell_name(self.sheet, self.row, self.col)}")
        tree = self.names(name, qualifier or self.sheet)
        if tree is None:
            return lambda dr, dc: XlErr(NAME)
        self.name_work += 1
        if self.name_work > MAX_CELLS:
            raise EvaluationError(f"too large: its defined names are compiled into its "
                                  f"formulas more than {MAX_CELLS:,} times (the cell budget)")
        self._names_seen.append(key)
        try:
            f = self.node(tree, mode)
        finally:
            self._names_seen.pop()
        last = [None, None]
        book = self.book

        def value_once(dr, dc):
            k = (dr, dc, book.epoch)        # a new evaluation of the book is a new epoch
            if last[0] == k:
                return last[1]
            v = f(dr, dc)
            last[0], last[1] = k, v
            return v
        self._names_done[key] = value_once
        return value_once

    # -- operators -----------------------------------------------------------------------

    def op(self, n, mode):
        sym = n[1]
        if mode == "array":
            a, b = self.node(n[2], "array"), self.node(n[3], "array")
            f = BINARY[sym]
            return lambda dr, dc: elementwise(f, a(dr, dc), b(dr, dc))
        f = BINARY.get(sym)
        if f is None:
            raise Unsupported(f"operator {sym!r}")
        a, b = self.node(n[2], "value"), self.node(n[3], "value")
        fast = FAST.get(sym)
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
            return lambda dr, dc: elementwise(f, a(dr, dc))
        return lambda dr, dc: f(a(dr, dc))

    # -- functions -----------------------------------------------------------------------

    def call(self, n, mode):
        name, args = n[1], n[2]
        if name == ":":
            return self.range_operator(args, mode)
        if name == "ANCHORARRAY":
            return self.anchor_array(args, mode)
        if name == "LET":
            return self.let(args, mode)
        if name == "ARRAYFORMULA" and len(args) == 1:     # Google's: x in array context
            a = self.node(args[0], "array")
            return a if mode == "array" else (lambda dr, dc: scalar(a(dr, dc)))
        if name in lambdas.HELPERS:
            return lambdas.compile_helper(self, name, args, mode)
        if name == " ":
            return self.intersection(args, mode)
        if name == ",":
            raise Unsupported("a union of references outside a list of arguments")
        if name in OUTSIDE:
            self._record_outside(f"{name}() (not executed)")
            return lambda dr, dc: XlErr(REF)
        spec = find(name)
        if spec is None:
            raise Unsupported(f"function {name}()")
        args = _spliced(spec, args)
        if not spec.accepts(len(args)):
            raise Unsupported(f"{name}() with {len(args)} arguments")
        if spec.volatile:
            self.volatile = True
        if name == "CELL" and args and args[0][0] == "str" and \
                args[0][1].lower() not in ("row", "col", "address", "contents"):
            self._record_outside(f'CELL("{args[0][1]}") (not evaluated)')
            return lambda dr, dc: XlErr(REF)
        if name == "TEXT" and len(args) == 2 and args[1][0] == "str":
            if not supported_format(args[1][1]):
                raise Unsupported(f'TEXT format "{args[1][1][:20]}"')
        if spec.lazy:
            return self.lazy(spec, args, mode)
        if mode == "array" and name not in RETURNS_ARRAY and not spec.context and \
                all(spec.kind(i) in SCALAR_KINDS or
                    (spec.kind(i) == "any" and name in ARRAY_ANY) for i in range(len(args))):
            return self.elementwise(spec, args)
        # inside an array context (SUMPRODUCT's arguments, an array formula), an expression
        # given where a reference is read is an array too: SUMPRODUCT(MAX(H * (V >= 0)))
        compiled = [self.node(a, "array" if mode == "array" and MODE[spec.kind(i)] == "ref"
                              and a[0] != "ref" else MODE[spec.kind(i)])
                    for i, a in enumerate(args)]
        ctx_fn = None
        if spec.context:
            book, sheet, r0, c0 = self.book, self.sheet, self.row, self.col
            ctx_fn = lambda dr, dc: Context(book, sheet, r0 + dr, c0 + dc)  # noqa: E731
        f = caller(spec, compiled, ctx_fn)
        if mode == "value" and name in RETURNS_REFERENCE:
            return self._scalarised(f)
        return f

    def elementwise(self, spec, args):
        """A function of single values applied to each element of array arguments."""
        compiled = [self.node(a, "array") for a in args]
        one = elementwise_one(spec, len(args))
        return lambda dr, dc: elementwise(one, *[a(dr, dc) for a in compiled])

    def lazy(self, spec, args, mode):
        if mode == "array":               # element by element, every argument evaluated
            arrays = [self.node(a, "array") for a in args]
            impl = spec.impl

            def one(*vals):
                return impl([lambda dr, dc, v=v: v for v in vals], 0, 0)
            return lambda dr, dc: elementwise(one, *[a(dr, dc) for a in arrays])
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

    def _reference_pair(self, args, combine):
        """A closure of two references (errors first, #VALUE! unless both are ranges of one
        sheet) to ``combine(x, y)``, the range it makes of them."""
        a, b = self.node(args[0], "ref"), self.node(args[1], "ref")

        def f(dr, dc):
            x, y = a(dr, dc), b(dr, dc)
            for v in (x, y):
                if type(v) is XlErr:
                    return v
            if type(x) is not Range or type(y) is not Range or x.sheet != y.sheet:
                return XlErr(VALUE)
            return combine(x, y)
        return f

    def range_operator(self, args, mode):
        """``A1:B2``: the smallest range holding both references."""
        f = self._reference_pair(args, lambda x, y: Range(
            x.book, x.sheet, min(x.r1, y.r1), min(x.c1, y.c1), max(x.r2, y.r2),
            max(x.c2, y.c2)))
        self.volatile = True          # its extent is known only when evaluated
        return self._scalarised(f) if mode == "value" else f

    # -- dynamic arrays ------------------------------------------------------------------

    def anchor_array(self, args, mode):
        """ANCHORARRAY(E2), Excel's E2#: the spill range of the dynamic array anchored at E2
        (engine.spill); #REF! where no dynamic array is anchored."""
        if len(args) != 1 or args[0][0] != "ref":
            raise Unsupported("ANCHORARRAY of anything but a cell")
        _, sh, r1, c1, _, _, flags = args[0]
        book = self.book
        sh = sh or self.sheet
        if not book.has_sheet(sh) or book.spills is None:
            return lambda dr, dc: XlErr(REF)
        sh = book.canonical(sh)
        spills = book.spills
        self.refs.append((sh, r1, c1, r1, c1, flags))
        self.volatile = True          # its extent is known only when evaluated
        cell_flags = (flags[0], flags[1], flags[0], flags[1])

        def f(dr, dc):
            a, b, _, _ = range_at(r1, c1, r1, c1, cell_flags, dr, dc)
            return spills.range_of(sh, a, b)
        return self._scalarised(f) if mode == "value" else f

    def let(self, args, mode):
        """LET(name1, value1, [name2, value2, ...], calculation): each value evaluated once
        per evaluation of the cell, in order, each name visible from the next argument on
        (Excel writes the names as ``_xlpm.name``)."""
        if len(args) < 3 or len(args) % 2 == 0 or \
                any(a[0] != "name" or a[2] is not None for a in args[:-1:2]):
            raise Unsupported(f"LET with {len(args)} arguments")
        inner = "array" if mode == "array" else "ref"
        scope: dict = {}
        bindings = []
        self._let_scopes.append(scope)
        try:
            for name, expr in zip(args[:-1:2], args[1:-1:2]):
                fn = self.node(expr, inner)
                slot = [None]
                bindings.append((slot, fn))
                scope[name[1]] = slot
            body = self.node(args[-1], mode)
        finally:
            self._let_scopes.pop()
        slots = [slot for slot, _ in bindings]

        def f(dr, dc):
            # a cell of the same shape computed on demand inside runs this closure again:
            # its values must not outlive it
            saved = [slot[0] for slot in slots]
            try:
                for slot, fn in bindings:
                    slot[0] = fn(dr, dc)
                return body(dr, dc)
            finally:
                for slot, v in zip(slots, saved):
                    slot[0] = v
        return f

    def _let_name(self, slot, mode):
        if mode != "value":
            return lambda dr, dc: slot[0]
        r0, c0 = self.row, self.col

        def g(dr, dc):
            v = slot[0]
            return scalar(v, r0 + dr, c0 + dc) if type(v) is Range or type(v) is Array else v
        return g

    def intersection(self, args, mode):
        """``A1:C3 B2:D4``: the cells both references hold (#NULL! when none), each operand a
        reference (a union among them was distributed by :func:`_spliced`)."""
        def both(x, y):
            r1, c1, r2, c2 = max(x.r1, y.r1), max(x.c1, y.c1), min(x.r2, y.r2), min(x.c2, y.c2)
            if r1 > r2 or c1 > c2:
                return XlErr(NULL)
            return Range(x.book, x.sheet, r1, c1, r2, c2)
        f = self._reference_pair(args, both)
        return self._scalarised(f) if mode == "value" else f


def _union_parts(n):
    """The references of a union node, the intersections with a union distributed:
    ``A1:B2 (C1,D2)`` is ``(A1:B2 C1, A1:B2 D2)``; None when ``n`` holds no union."""
    if n[0] != "fn":
        return None
    if n[1] == ",":
        return [x for part in n[2] for x in (_union_parts(part) or [part])]
    if n[1] == " ":
        left, right = (_union_parts(x) for x in n[2])
        if left is None and right is None:
            return None
        return [("fn", " ", (x, y)) for x in left or [n[2][0]] for y in right or [n[2][1]]]
    return None


def _spliced(spec, args):
    """The arguments with each union of references spread into its parts where the function
    takes a list of all its remaining arguments (SUM((A1:B2,C3)) is SUM(A1:B2,C3)); a union
    anywhere else is not compiled."""
    if not any(a[0] == "fn" and a[1] in (",", " ") for a in args):
        return args
    tail = len(spec.kinds) - 1 if (spec.max_args is None and spec.kinds and
                                   spec.kinds[-1] in LIST_KINDS) else None
    out = []
    for i, a in enumerate(args):
        parts = _union_parts(a)
        if parts is None:
            out.append(a)
        elif tail is None or i < tail:
            raise Unsupported("a union of references")
        else:
            out.extend(parts)
    return tuple(out)
