"""The registry of the Excel functions the fast engine compiles.

Each category module registers its functions with :func:`function`, naming how each argument
is coerced before the body runs (the kinds and their rules are in :mod:`rocketsheet.engine.args`),
so a body is only its arithmetic. :mod:`rocketsheet.engine.functions.library` loads every
category and answers :func:`~rocketsheet.engine.functions.library.find`; this module imports
no category, so the categories, the parser and the compiler can all import it.

``lazy`` functions get their arguments as closures and evaluate only the ones they need (IF,
IFS, IFERROR, CHOOSE). ``context`` functions get a :class:`Context` (the book, and the sheet,
row and column of the cell being evaluated) first. Names are upper case; Excel's ``_xlfn.``
and ``_xlws.`` prefixes are stripped by :func:`canonical_name`.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from typing import Callable

from ..args import KINDS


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
    """Register ``impl`` as Excel function ``name``. ``max_args=-1``: as many as the body's
    parameters; ``None``: variadic."""
    for k in kinds:
        assert k in KINDS, k

    def deco(impl):
        params = list(inspect.signature(impl).parameters.values())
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
