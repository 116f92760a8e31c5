"""Math and trigonometry: ABS ... FLOOR, SUM, PRODUCT, SUMPRODUCT, SUMIF, SEQUENCE, Excel's rounding."""

from __future__ import annotations

import math
from decimal import ROUND_DOWN, ROUND_HALF_UP, ROUND_UP, Context as _DecimalContext, Decimal

from ..operators import power
from ..values import (DIV0, NUM, VALUE, Array, Range, XlErr, finite, fsum, snap_to_integer,
                      to_number)
from .criteria import criteria_numbers, numbers_where
from .registry import function

CAT = "math"


def _unary(name, fn, domain=None, aliases=()):
    def impl(x):
        if domain is not None and not domain(x):
            return XlErr(NUM)
        try:
            return finite(float(fn(x)))
        except (OverflowError, ValueError):
            return XlErr(NUM)
    impl.__name__ = name
    function(name, "number", aliases=aliases, category=CAT)(impl)


_unary("ABS", abs)
_unary("SQRT", math.sqrt, lambda x: x >= 0)
_unary("EXP", math.exp)
_unary("LN", math.log, lambda x: x > 0)
_unary("LOG10", math.log10, lambda x: x > 0)
_unary("SIN", math.sin)
_unary("COS", math.cos)
_unary("TAN", math.tan)
_unary("ASIN", math.asin, lambda x: -1 <= x <= 1)
_unary("ACOS", math.acos, lambda x: -1 <= x <= 1)
_unary("ATAN", math.atan)
_unary("SINH", math.sinh)
_unary("COSH", math.cosh)
_unary("TANH", math.tanh)
_unary("DEGREES", math.degrees)
_unary("RADIANS", math.radians)
_unary("INT", math.floor)
_unary("SIGN", lambda x: (x > 0) - (x < 0))


@function("PI", category=CAT)
def pi():
    return math.pi


@function("LOG", "number", "number", category=CAT)
def log(x, base=10.0):
    if x <= 0 or base <= 0:
        return XlErr(NUM)
    if base == 1:
        return XlErr(DIV0)
    return math.log(x) / math.log(base)


function("POWER", "number", "number", category=CAT)(power)


@function("ATAN2", "number", "number", category=CAT)
def atan2(x, y):
    """Excel's argument order: ATAN2(x, y) is the angle of the point (x, y)."""
    if x == 0 and y == 0:
        return XlErr(DIV0)
    return math.atan2(y, x)


@function("MOD", "number", "number", category=CAT)
def mod(a, b):
    if b == 0:
        return XlErr(DIV0)
    return a % b            # exact, with the sign of the divisor, as Excel's MOD


# ------------------------------------------------------------------------------------------
# Rounding: Excel first rounds the value to 15 significant digits (what it displays), then
# rounds that decimal: ROUND(1.005, 2) is 1.01 and ROUND(0.285, 2) is 0.29, half away from 0.

_CTX = _DecimalContext(prec=800)


def _decimal_round(x: float, digits: float, mode) -> float:
    d = int(digits)                     # num_digits is truncated toward zero
    if x == 0 or not math.isfinite(x):
        return x
    if d > 330:
        return x
    if d < -330:
        return 0.0
    q = Decimal(f"{x:.15g}").quantize(Decimal(1).scaleb(-d), rounding=mode, context=_CTX)
    return float(q)


@function("ROUND", "number", "number", category=CAT)
def round_(x, digits):
    return _decimal_round(x, digits, ROUND_HALF_UP)


@function("ROUNDUP", "number", "number", category=CAT)
def roundup(x, digits):
    return _decimal_round(x, digits, ROUND_UP)


@function("ROUNDDOWN", "number", "number", category=CAT)
def rounddown(x, digits):
    return _decimal_round(x, digits, ROUND_DOWN)


@function("TRUNC", "number", "number", category=CAT)
def trunc(x, digits=0.0):
    return _decimal_round(x, digits, ROUND_DOWN)


@function("CEILING", "number", "number", category=CAT)
def ceiling(x, significance):
    """Excel's CEILING: a multiple of significance, away from 0 for negative significance."""
    if x == 0 or significance == 0:
        return 0.0
    if x > 0 and significance < 0:
        return XlErr(NUM)
    return math.ceil(snap_to_integer(x / significance)) * significance


@function("FLOOR", "number", "number", category=CAT)
def floor(x, significance):
    if significance == 0:
        return XlErr(DIV0) if x != 0 else 0.0
    if x > 0 and significance < 0:
        return XlErr(NUM)
    return math.floor(snap_to_integer(x / significance)) * significance


@function("CEILING.MATH", "number", "number", "number", category=CAT)
def ceiling_math(x, significance=1.0, mode=0.0):
    if significance == 0:
        return 0.0
    s = abs(significance)
    q = snap_to_integer(x / s)
    return (math.floor(q) if (x < 0 and mode != 0) else math.ceil(q)) * s


@function("FLOOR.MATH", "number", "number", "number", category=CAT)
def floor_math(x, significance=1.0, mode=0.0):
    if significance == 0:
        return 0.0
    s = abs(significance)
    q = snap_to_integer(x / s)
    return (math.ceil(q) if (x < 0 and mode != 0) else math.floor(q)) * s


# ------------------------------------------------------------------------------------------
# Sums.


@function("SUM", "numbers", min_args=1, max_args=None, category=CAT)
def sum_(xs):
    return finite(fsum(xs))


@function("SUMSQ", "numbers", min_args=1, max_args=None, category=CAT)
def sumsq(xs):
    return finite(fsum([x * x for x in xs]))


@function("PRODUCT", "numbers", min_args=1, max_args=None, category=CAT)
def product(xs):
    """The numbers multiplied in order (0 where there are none, as Excel gives)."""
    if not xs:
        return 0.0
    p = 1.0
    for x in xs:
        p *= x
    return finite(p)


@function("SUMPRODUCT", "array", min_args=1, max_args=None, category=CAT)
def sumproduct(*arrays):
    """Products of the arrays' elements, summed; text, blanks and logicals count as 0."""
    grids = []
    for a in arrays:
        if type(a) is XlErr:
            return a
        if type(a) is Range:
            grids.append(a.rows())
        elif type(a) is Array:
            grids.append(a.rows)
        else:
            grids.append([[a]])
    shape = (len(grids[0]), len(grids[0][0]))
    if any((len(g), len(g[0])) != shape for g in grids):
        for g in grids:                # Excel names an error before the sizes' #VALUE!
            for row in g:
                for v in row:
                    if type(v) is XlErr:
                        return v
        return XlErr(VALUE)
    terms = []
    for i in range(shape[0]):
        for j in range(shape[1]):
            p = 1.0
            for g in grids:
                v = g[i][j]
                if type(v) is XlErr:
                    return v
                p *= v if type(v) is float else 0.0
            terms.append(p)
    return finite(fsum(terms))


@function("SUMIF", "ref", "criterion", "ref", category=CAT)
def sumif(rng, criterion, sum_range=None):
    xs = criteria_numbers(rng, criterion, sum_range)
    return xs if type(xs) is XlErr else finite(fsum(xs))


@function("SUMIFS", "ref", *(("ref", "criterion") * 127), min_args=3, max_args=255,
          category=CAT)
def sumifs(target, *args):
    xs = numbers_where(target, args)
    return xs if type(xs) is XlErr else finite(fsum(xs))


#: The most elements SEQUENCE makes (a crafted SEQUENCE(1E6, 1E4) would take the memory).
MAX_SEQUENCE = 2_000_000


@function("SEQUENCE", "value", "value", "value", "value", min_args=1, category=CAT)
def sequence(rows, columns=None, start=None, step=None):
    """SEQUENCE(rows, [columns], [start], [step]): the array of rows x columns numbers
    start, start + step, ... row by row; an argument left empty takes its default (1)."""
    nums = []
    for v in (rows, columns, start, step):
        x = 1.0 if v is None else to_number(v)
        if type(x) is XlErr:
            return x
        nums.append(x)
    n_rows, n_cols, first, inc = int(nums[0]), int(nums[1]), nums[2], nums[3]
    if n_rows < 0 or n_cols < 0 or n_rows * n_cols > MAX_SEQUENCE:
        return XlErr(VALUE)
    if n_rows == 0 or n_cols == 0:
        return XlErr("#CALC!")                  # an empty array
    return Array([[first + inc * (i * n_cols + j) for j in range(n_cols)]
                  for i in range(n_rows)])
