"""Logical functions: IF IFS IFERROR IFNA AND OR NOT XOR TRUE FALSE CHOOSE.

IF, IFS, IFERROR, IFNA and CHOOSE are lazy: they receive their arguments as compiled
closures ``f(dr, dc)`` and evaluate only the branch they take, as Excel does."""

from __future__ import annotations

from ..values import NA, VALUE, Range, XlErr, scalar, to_bool, to_number
from . import function

CAT = "logic"


def _value(v):
    return scalar(v) if type(v) is Range else v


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


def _logicals(args):
    """Logical values of the arguments: in references numbers and TRUE/FALSE count (text and
    blanks are skipped); direct text must be TRUE or FALSE."""
    out = []
    for a in args:
        if type(a) is Range:
            for v in a.values():
                t = type(v)
                if t is XlErr:
                    return v
                if t is bool:
                    out.append(v)
                elif t is float:
                    out.append(v != 0)
        else:
            b = to_bool(a)
            if type(b) is XlErr:
                return b
            out.append(b)
    return out if out else XlErr(VALUE)


@function("AND", "ref", min_args=1, max_args=None, category=CAT)
def and_(*args):
    xs = _logicals(args)
    return xs if type(xs) is XlErr else all(xs)


@function("OR", "ref", min_args=1, max_args=None, category=CAT)
def or_(*args):
    xs = _logicals(args)
    return xs if type(xs) is XlErr else any(xs)


@function("XOR", "ref", min_args=1, max_args=None, category=CAT)
def xor(*args):
    xs = _logicals(args)
    return xs if type(xs) is XlErr else sum(xs) % 2 == 1


@function("NOT", "logical", category=CAT)
def not_(x):
    return not x


@function("TRUE", category=CAT)
def true():
    return True


@function("FALSE", category=CAT)
def false():
    return False
