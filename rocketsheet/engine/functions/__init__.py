"""One registry of the Excel functions the fast engine compiles.

Each function is registered by :func:`function` with the way each argument is coerced before
the body runs (the rules are in :mod:`rocketsheet.engine.values`):

``number``, ``text``, ``logical``
    one value, coerced; an error value is returned before the body runs;
``value``
    one value as it is (a one-cell reference is its value); an error is returned;
``any``
    one value as it is, errors included (ISERROR, IFERROR);
``ref``
    a reference as a :class:`~rocketsheet.engine.values.Range`, or a value; nothing coerced
    (SUM, COUNT, INDEX, ...: the body applies the range rules);
``array``
    evaluated as an array (SUMPRODUCT): ranges and operators element by element.

The last kind repeats for variadic functions. ``lazy`` functions get their arguments as
closures and evaluate only the ones they need (IF, IFS, IFERROR, CHOOSE). ``context``
functions get a :class:`Context` (the book, and the sheet, row and column of the cell being
evaluated) first. Names are upper case; ``_xlfn.`` and ``_xlws.`` prefixes are stripped by
:func:`find`.
"""

from __future__ import annotations

import math as _pymath
from dataclasses import dataclass
from typing import Callable

from ..values import DIV0, VALUE, Range, XlErr, text_to_number

KINDS = ("number", "text", "logical", "value", "any", "ref", "array")


@dataclass(frozen=True)
class Function:
    name: str
    impl: Callable
    kinds: tuple            #: coercion of each argument; the last repeats when variadic
    min_args: int
    max_args: int | None    #: None: any number (Excel: 255)
    lazy: bool = False
    context: bool = False
    volatile: bool = False
    category: str = ""

    def kind(self, i: int) -> str:
        return self.kinds[min(i, len(self.kinds) - 1)] if self.kinds else "value"

    def accepts(self, n: int) -> bool:
        return n >= self.min_args and (self.max_args is None or n <= self.max_args)


@dataclass
class Context:
    """Where a context function is evaluated."""
    book: object
    sheet: str
    row: int
    col: int


REGISTRY: dict[str, Function] = {}

#: Functions that reach outside the file: never executed, an error and a report instead.
OUTSIDE = {"WEBSERVICE", "FILTERXML", "CALL", "REGISTER.ID", "RTD", "INFO", "DDE",
           "IMAGE", "STOCKHISTORY", "CUBEVALUE", "CUBEMEMBER", "CUBESET",
           "CUBERANKEDMEMBER", "CUBEKPIMEMBER", "CUBEMEMBERPROPERTY", "CUBESETCOUNT",
           "SQL.REQUEST", "EXEC"}

#: Functions whose value depends on more than their precedents.
VOLATILE = {"INDIRECT", "OFFSET", "RAND", "RANDBETWEEN", "NOW", "TODAY", "CELL", "INFO"}


def function(name: str, *kinds: str, min_args: int | None = None, max_args=-1,
             aliases: tuple = (), lazy: bool = False, context: bool = False,
             category: str = ""):
    """Register ``impl`` as Excel function ``name``. ``max_args=-1``: as many as kinds;
    ``None``: variadic."""
    for k in kinds:
        assert k in KINDS, k

    def deco(impl):
        import inspect
        params = [p for p in inspect.signature(impl).parameters.values()]
        if context:
            params = params[1:]
        positional = [p for p in params if p.kind != p.VAR_POSITIONAL]
        required = sum(1 for p in positional if p.default is p.empty)
        variadic = any(p.kind == p.VAR_POSITIONAL for p in params)
        hi = None if variadic else len(positional)
        if max_args != -1:
            hi = max_args
        fn = Function(name, impl, tuple(kinds), required if min_args is None else min_args,
                      hi, lazy, context, name in VOLATILE, category)
        for n in (name, *aliases):
            assert n not in REGISTRY, n
            REGISTRY[n] = fn
        return impl
    return deco


def canonical_name(name: str) -> str:
    """A function name without Excel's future-function prefixes, upper case."""
    u = name.upper()
    for prefix in ("_XLFN._XLWS.", "_XLFN.", "_XLWS."):
        if u.startswith(prefix):
            return u[len(prefix):]
    return u


def find(name: str) -> Function | None:
    _load()
    return REGISTRY.get(canonical_name(name))


_loaded = []


def _load():
    if not _loaded:
        from . import information, logic, lookup as _lookup, math as _math, statistics, text  # noqa: F401
        _loaded.append(True)


# ------------------------------------------------------------------------------------------
# Argument rules shared by the numeric functions (SUM, AVERAGE, MAX, STDEV, ...).


def numbers(args, *, refs_text_as_zero: bool = False, refs_bools: bool = False):
    """The numbers of the arguments, as Excel's aggregate functions take them, or an XlErr.

    A direct argument counts when it is a number, a logical value or numeric text (other
    text is #VALUE!); in a reference only numbers count (text, blanks and logical values are
    skipped), unless the ``A`` variants ask for text as 0 and TRUE/FALSE as 1/0."""
    out = []
    append = out.append
    for a in args:
        t = type(a)
        if t is Range:
            for v in a.values():
                tv = type(v)
                if tv is float:
                    append(v)
                elif tv is XlErr:
                    return v
                elif tv is int:
                    append(float(v))
                elif tv is bool:
                    if refs_bools:
                        append(1.0 if v else 0.0)
                elif tv is str and refs_text_as_zero:
                    append(0.0)
        elif t is float:
            append(a)
        elif t is XlErr:
            return a
        elif a is None:
            append(0.0)
        elif t is str:
            x = text_to_number(a)
            if type(x) is XlErr:
                return x
            append(x)
        elif t is bool or t is int:
            append(float(a))
        else:
            from ..values import Array
            if t is Array:
                for row in a.rows:
                    for v in row:
                        if type(v) is XlErr:
                            return v
                        if type(v) is float:
                            append(v)
            else:
                return XlErr(VALUE)
    return out


def fsum(xs) -> float:
    """A sum accurate to the last bit (math.fsum), as spreadsheets' compensated sums."""
    if len(xs) < 3:
        return sum(xs, 0.0)
    return _pymath.fsum(xs)


def mean(xs):
    return fsum(xs) / len(xs) if xs else XlErr(DIV0)
