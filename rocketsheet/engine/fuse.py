"""A shape's float arithmetic as one generated function, with the closure tree behind it.

:class:`~rocketsheet.engine.compile.Compiler` builds one closure per node of a shape's tree,
so a cell of the table ``=H26+G27*$B$18`` costs five Python calls. For a shape made only of
numbers, single-cell references, ``+ - * / ^ %``, unary minus, comparisons, ``IF`` and
functions whose arguments are all numbers (``ABS``, ``EXP``, ``POWER`` ...), this module
writes one function that reads the cells and does the same float operations in the same
order: Excel's snap of a sum or difference to 0 (values.SNAPS, the rule's one text), the same
test for a finite result, the same ``excel_equal`` in comparisons and the same
function bodies.

Whenever a value it meets is not a float, or a result is not a finite float, it returns the
closure tree's value for the cell instead (``slow``). So the closures decide every case but
plain float arithmetic, and the fused function is a faster path to the same value, never a
second set of rules. Cells are read in the order the closures read them (left to right,
only the branch of an IF that is taken), so the same precedents are computed on demand.

The generated text holds no text of the workbook: only this module's templates and numbered
variables; the workbook's constants, cells and functions are arguments of the factory. The
source depends on the tree's structure alone, so one factory serves every shape with that
structure, and at most :data:`MAX_FACTORIES` are compiled in a process.
"""

from __future__ import annotations

from ..errors import NoFuse
from .functions.library import find
from .functions.registry import OUTSIDE
from .operators import power
from .schedule import _MISSING
from .values import EXCEL_EQ_TOL, SNAPS, excel_equal

#: Trees with more nodes than this stay closures (a long formula is rare and not hot).
MAX_NODES = 48
#: Distinct generated sources compiled per process; beyond it shapes stay closures.
MAX_FACTORIES = 512

#: The factories compiled in this process, by generated source (at most MAX_FACTORIES).
FACTORIES: dict = {}
_GLOBALS = {"__builtins__": {}, "type": type, "float": float, "abs": abs, "M": _MISSING,
            "power": power, "excel_equal": excel_equal, "TOL": EXCEL_EQ_TOL}

#: Kinds of a function that takes all its arguments as one list of numbers (SUM, MAX, ...):
#: a one-cell reference holding a number gives that number (args.numbers), so with float
#: arguments the body is called on the list of them. A blank or text cell, or a range, is not
#: a float and is left to the closures.
_LISTS = (("numbers",), ("numbers_a",))

_COMPARE = {
    "=": "{e}",
    "<>": "not {e}",
    "<": "({a} < {b} and not {e})",
    "<=": "({a} < {b} and not {e}) or {e}",
    ">": "not ({a} < {b} and not {e}) and not {e}",
    ">=": "not ({a} < {b} and not {e})",
}


_BAIL = "return slow(dr, dc)"


def fused(compiler, tree, slow):
    """The fused function of ``tree`` for the cell the compiler is at, or None when the tree
    has anything but float arithmetic; ``slow`` is the closure tree of the same tree."""
    gen = _Gen(compiler)
    try:
        gen.top(tree)
    except NoFuse:
        return None
    source = gen.source()
    make = FACTORIES.get(source)
    if make is None:
        if len(FACTORIES) >= MAX_FACTORIES:
            return None
        namespace: dict = {}
        exec(compile(source, "<fused formula>", "exec"), _GLOBALS, namespace)  # noqa: S102
        make = FACTORIES[source] = namespace["make"]
    return make(slow, compiler.book.demand, *gen.args)


class _Gen:
    def __init__(self, compiler):
        self.compiler = compiler
        self.lines: list = []
        self.args: list = []
        self.temps = 0
        self.nodes = 0
        self.seen: list = []               # names being expanded (a name defined by itself)

    # -- output --------------------------------------------------------------------------

    def arg(self, value) -> str:
        self.args.append(value)
        return f"a{len(self.args) - 1}"

    def temp(self) -> str:
        self.temps += 1
        return f"x{self.temps}"

    def emit(self, depth: int, line: str) -> None:
        self.lines.append("    " * depth + line)

    def source(self) -> str:
        params = ", ".join(["slow", "demand"] + [f"a{i}" for i in range(len(self.args))])
        return "\n".join([f"def make({params}):", "    def f(dr, dc):"] + self.lines +
                         ["    return f", ""])

    # -- the tree ------------------------------------------------------------------------

    def top(self, n) -> None:
        """The whole formula: statements that return its value (depth 2)."""
        self.result(n, 2)

    def result(self, n, d: int) -> None:
        """Statements at depth ``d`` that return the value of ``n`` (any type)."""
        k = n[0]
        if k in ("num", "str", "bool"):
            self.count()
            self.emit(d, f"return {self.arg(n[1])}")
            return
        if k == "empty":
            self.count()
            self.emit(d, "return None")
            return
        if k == "ref":                     # the cell's value as it is, whatever its type
            self.count()
            self.emit(d, f"return {self.fetch(n, d, check=False)}")
            return
        if k == "name":
            self.name(n, lambda tree: self.result(tree, d))
            return
        if k == "fn" and n[1] == "IF":
            cond, yes, no = self.if_parts(n)
            c = self.condition(cond, d)
            self.emit(d, f"if {c}:")
            self.result(yes, d + 1)
            self.result(no, d)
            return
        v, kind = self.value(n, d)
        self.emit(d, f"return {v}")

    def if_parts(self, n):
        args = n[2]
        self.count()
        if not 1 <= len(args) <= 3:
            raise NoFuse()
        yes = args[1] if len(args) > 1 else ("bool", True)
        no = args[2] if len(args) > 2 else ("bool", False)
        return args[0], yes, no

    def condition(self, n, d: int) -> str:
        """A Python bool expression for IF's first argument, as to_bool reads it."""
        v, kind = self.value(n, d)
        if kind == "bool":
            return v
        return f"{v} != 0"                 # to_bool of a float

    def count(self) -> None:
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise NoFuse()

    def value(self, n, d: int):
        """Statements at depth ``d`` leaving the value of ``n`` in a variable, returned with
        its type ("float" or "bool"); anything that is not one of those returns ``slow``."""
        self.count()
        k = n[0]
        if k == "num":
            if type(n[1]) is not float:
                raise NoFuse()
            return self.arg(n[1]), "float"
        if k == "bool":
            return ("True" if n[1] else "False"), "bool"
        if k == "ref":
            return self.fetch(n, d, check=True), "float"
        if k == "name":
            return self.name(n, lambda tree: self.value(tree, d))
        if k == "op":
            return self.binary(n[1], n[2], n[3], d)
        if k == "chain":
            syms, parts = n[1], n[2]
            v = parts[0]
            acc = self.value(v, d)
            for sym, operand in zip(syms, parts[1:]):
                acc = self.apply(sym, acc, self.value(operand, d), d)
            return acc
        if k == "un":
            a, kind = self.value(n[2], d)
            if kind != "float":
                raise NoFuse()
            if n[1] == "u+":
                return a, "float"
            t = self.temp()
            self.emit(d, f"{t} = -{a}" if n[1] == "u-" else f"{t} = {a} / 100.0")
            return t, "float"
        if k == "fn":
            if n[1] == "IF":
                return self.if_value(n, d)
            return self.call(n, d)
        raise NoFuse()

    def binary(self, sym, left, right, d):
        return self.apply(sym, self.value(left, d), self.value(right, d), d)

    def apply(self, sym, left, right, d):
        (a, ka), (b, kb) = left, right
        if ka != "float" or kb != "float":
            raise NoFuse()
        t = self.temp()
        if sym in _COMPARE:
            e = self.temp()
            self.emit(d, f"{e} = {a} == {b} or excel_equal({a}, {b})")
            self.emit(d, f"{t} = " + _COMPARE[sym].format(a=a, b=b, e=e))
            return t, "bool"
        if sym in SNAPS:                       # Excel's snap of a sum to 0, written inline
            self.emit(d, f"{t} = {a} {sym} {b}")
            self.emit(d, f"if {SNAPS[sym].format(a=a, b=b, s=t)}:")
            self.emit(d + 1, f"{t} = 0.0")
            self.emit(d, f"elif {t} - {t} != 0.0:")
            self.emit(d + 1, _BAIL)
        elif sym in ("*", "/"):
            if sym == "/":
                self.bail_if(d, f"{b} == 0.0")
            self.emit(d, f"{t} = {a} {sym} {b}")
            self.bail_if(d, f"{t} - {t} != 0.0")      # not finite
        elif sym == "^":
            self.emit(d, f"{t} = power({a}, {b})")
            self.bail_if(d, f"type({t}) is not float")
        else:                                  # "&" and anything else: the closures
            raise NoFuse()
        return t, "float"

    def bail_if(self, d: int, test: str) -> None:
        """Statements at depth ``d`` returning the closures' value when ``test`` holds."""
        self.emit(d, f"if {test}:")
        self.emit(d + 1, _BAIL)

    def if_value(self, n, d):
        """IF as a float operand: both branches must be floats."""
        cond, yes, no = self.if_parts(n)
        c = self.condition(cond, d)
        t = self.temp()
        self.emit(d, f"if {c}:")
        a, ka = self.value(yes, d + 1)
        self.emit(d + 1, f"{t} = {a}")
        self.emit(d, "else:")
        b, kb = self.value(no, d + 1)
        self.emit(d + 1, f"{t} = {b}")
        if ka != "float" or kb != "float":
            raise NoFuse()
        return t, "float"

    def call(self, n, d):
        """A function of number arguments (not lazy, volatile or context-bound), or of one
        list of numbers (_LISTS) over single numbers. That excludes every function
        Compiler.call compiles with more than its arguments: CELL, INDIRECT and OFFSET
        (volatile or context-bound), TEXT and INDEX (arguments that are not numbers)."""
        name, args = n[1], n[2]
        if name in OUTSIDE or name == ":":    # never called; the range operator
            raise NoFuse()
        spec = find(name)
        if spec is None or not spec.accepts(len(args)) or spec.lazy or spec.volatile or \
                spec.context or not args:
            raise NoFuse()
        listed = spec.kinds in _LISTS and spec.max_args is None
        if not listed and any(spec.kind(i) != "number" for i in range(len(args))):
            raise NoFuse()
        vals = []
        for a in args:
            v, kind = self.value(a, d)
            if kind != "float":
                raise NoFuse()
            vals.append(v)
        fn = self.arg(spec.impl)
        t = self.temp()
        self.emit(d, f"{t} = {fn}([{', '.join(vals)}])" if listed else
                  f"{t} = {fn}({', '.join(vals)})")
        self.bail_if(d, f"type({t}) is not float")
        return t, "float"

    def name(self, n, then):
        """``then(tree)`` of the tree a defined name stands for (as Compiler.name finds it)."""
        _, name, qualifier = n
        c = self.compiler
        if (name, qualifier) in self.seen:
            raise NoFuse()
        tree = c.names(name, qualifier or c.sheet)
        if tree is None:
            raise NoFuse()
        self.seen.append((name, qualifier))
        try:
            return then(tree)
        finally:
            self.seen.pop()

    def fetch(self, n, d: int, check: bool) -> str:
        """Statements reading one cell as Compiler.ref's closures do; its variable."""
        _, sh, r1, c1, r2, c2, (ar1, ac1, ar2, ac2) = n
        if not (r1 == r2 and c1 == c2 and ar1 == ar2 and ac1 == ac2):
            raise NoFuse()                    # a range: the closures scalarise it
        book = self.compiler.book
        sh = sh or self.compiler.sheet
        if not book.has_sheet(sh):
            raise NoFuse()
        sh = book.canonical(sh)
        get, sheet = self.arg(book.values[sh].get), self.arg(sh)
        if ar1 and ac1:
            key = self.arg((r1, c1))
        else:
            row = self.arg(r1) if ar1 else f"{self.arg(r1)} + dr"
            col = self.arg(c1) if ac1 else f"{self.arg(c1)} + dc"
            key = self.temp()
            self.emit(d, f"{key} = ({row}, {col})")
        x = self.temp()
        self.emit(d, f"{x} = {get}({key}, M)")
        self.emit(d, f"if {x} is M:")
        self.emit(d + 1, f"{x} = demand({sheet}, {key})")
        if check:
            self.bail_if(d, f"type({x}) is not float")
        return x
