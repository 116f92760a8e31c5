"""Logical functions: IF IFS IFERROR IFNA AND OR NOT XOR TRUE FALSE CHOOSE.

IF, IFS, IFERROR, IFNA and CHOOSE are lazy: they receive their arguments as compiled
closures ``f(dr, dc)`` and evaluate only the branch they take, as Excel does."""

from __future__ import annotations

from ..values import NA, VALUE, Range, XlErr, scalar, to_bool, to_number
from .registry import function

CAT = "logic"


@function("IF", lazy=True, min_args=1, max_args=3, category=CAT)
def if_(args, dr, dc):
    c = to_bool(scalar(args[0](dr, dc)))
    if type(c) is XlErr:
        return c
    if c:
        return args[1](dr, dc) if len(args) > 1 else True
    return args[2](dr, dc) if len(args) > 2 else False


@function("IFS", lazy=True, min_args=2, max_args=254, category=CAT)
def ifs(args, dr, dc):
    if len(args) % 2:
        return XlErr(VALUE)
    for i in range(0, len(args), 2):
        c = to_bool(scalar(args[i](dr, dc)))
        if type(c) is XlErr:
            return c
        if c:
            return args[i + 1](dr, dc)
    return XlErr(NA)


@function("IFERROR", lazy=True, min_args=2, max_args=2, category=CAT)
def iferror(args, dr, dc):
    v = args[0](dr, dc)
    if type(v) is Range:
        v = scalar(v)
    return args[1](dr, dc) if type(v) is XlErr else v


@function("IFNA", lazy=True, min_args=2, max_args=2, category=CAT)
def ifna(args, dr, dc):
    v = args[0](dr, dc)
    if type(v) is Range:
        v = scalar(v)
    return args[1](dr, dc) if type(v) is XlErr and v.code == NA else v


@function("CHOOSE", lazy=True, min_args=2, max_args=255, category=CAT)
def choose(args, dr, dc):
    i = to_number(scalar(args[0](dr, dc)))
    if type(i) is XlErr:
        return i
    i = int(i)
    if not 1 <= i < len(args):
        return XlErr(VALUE)
    return args[i](dr, dc)        # may be a reference: SUM(CHOOSE(2, A1:A3, B1:B3))


@function("AND", "logicals", min_args=1, max_args=None, category=CAT)
def and_(xs):
    return all(xs)


@function("OR", "logicals", min_args=1, max_args=None, category=CAT)
def or_(xs):
    return any(xs)


@function("XOR", "logicals", min_args=1, max_args=None, category=CAT)
def xor(xs):
    return sum(xs) % 2 == 1


@function("NOT", "logical", category=CAT)
def not_(x):
    return not x


@function("TRUE", category=CAT)
def true():
    return True


@function("FALSE", category=CAT)
def false():
    return False
