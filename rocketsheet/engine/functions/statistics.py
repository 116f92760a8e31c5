"""Statistics: COUNT ... RANK, with Excel's rules for what a reference contributes."""

from __future__ import annotations

import math

from ..args import numbers
from ..values import (DIV0, NA, NUM, VALUE, Array, Range, XlErr, finite, fsum, mean,
                      text_to_number)
from .criteria import (criteria_cells_all, criteria_count, criteria_numbers, numbers_where,
                       pairs_of)
from .registry import function

CAT = "statistics"


@function("COUNT", "ref", min_args=1, max_args=None, category=CAT)
def count(*args):
    n = 0
    for a in args:
        t = type(a)
        if t is Range:
            n += sum(1 for v in a.values() if type(v) is float)
        elif t is Array:             # an array's numbers only, as a reference's
            n += sum(1 for row in a.rows for v in row if type(v) is float)
        elif t is float or t is bool:
            n += 1
        elif t is str and type(text_to_number(a)) is float:
            n += 1
    return float(n)


@function("COUNTA", "ref", min_args=1, max_args=None, category=CAT)
def counta(*args):
    n = 0
    for a in args:
        if type(a) is Range:
            n += sum(1 for v in a.values() if v is not None)
        elif type(a) is Array:
            n += sum(1 for row in a.rows for v in row if v is not None)
        else:
            n += 1
    return float(n)


@function("COUNTBLANK", "ref", category=CAT)
def countblank(rng):
    if type(rng) is not Range:
        return XlErr(VALUE)
    filled = sum(1 for v in rng.values() if v is not None and v != "")
    return float(rng.size - filled)


@function("COUNTIF", "ref", "criterion", category=CAT)
def countif(rng, criterion):
    return criteria_count(rng, criterion)


@function("AVERAGEIF", "ref", "criterion", "ref", category=CAT)
def averageif(rng, criterion, average_range=None):
    xs = criteria_numbers(rng, criterion, average_range)
    return xs if type(xs) is XlErr else mean(xs)


#: the argument kinds of the *IFS functions: (range, criterion) pairs, up to Excel's 127
_PAIRS = ("ref", "criterion") * 127


@function("COUNTIFS", *_PAIRS, min_args=2, max_args=254, category=CAT)
def countifs(*args):
    pairs = pairs_of(args)
    if pairs is None:
        return XlErr(VALUE)
    got = criteria_cells_all(pairs, pairs[0][0])
    return got if type(got) is XlErr else float(len(got[0]) + got[1])


@function("AVERAGEIFS", "ref", *_PAIRS, min_args=3, max_args=255, category=CAT)
def averageifs(target, *args):
    xs = numbers_where(target, args)
    return xs if type(xs) is XlErr else mean(xs)


@function("MAXIFS", "ref", *_PAIRS, min_args=3, max_args=255, category=CAT)
def maxifs(target, *args):
    xs = numbers_where(target, args)
    return xs if type(xs) is XlErr else (max(xs) if xs else 0.0)


@function("MINIFS", "ref", *_PAIRS, min_args=3, max_args=255, category=CAT)
def minifs(target, *args):
    xs = numbers_where(target, args)
    return xs if type(xs) is XlErr else (min(xs) if xs else 0.0)


def _agg(name, body, aliases=(), kind="numbers"):
    function(name, kind, min_args=1, max_args=None, aliases=aliases, category=CAT)(body)


def variance(xs, ddof):
    """The variance of ``xs`` with ``ddof`` degrees of freedom taken (1: sample, 0:
    population); #DIV/0! where too few numbers are left."""
    n = len(xs)
    if n - ddof < 1:
        return XlErr(DIV0)
    m = fsum(xs) / n
    return fsum([(x - m) * (x - m) for x in xs]) / (n - ddof)


def root(v):
    """The square root of a variance, an error passed on."""
    return v if type(v) is XlErr else math.sqrt(v)


def _median(xs):
    if not xs:
        return XlErr(NUM)
    s = sorted(xs)
    n = len(s)
    return s[n // 2] if n % 2 else (s[n // 2 - 1] + s[n // 2]) / 2


_agg("AVERAGE", mean)
_agg("MAX", lambda xs: max(xs) if xs else 0.0)
_agg("MIN", lambda xs: min(xs) if xs else 0.0)
_agg("MEDIAN", _median)
_agg("STDEV", lambda xs: root(variance(xs, 1)), aliases=("STDEV.S",))
_agg("STDEV.P", lambda xs: root(variance(xs, 0)), aliases=("STDEVP",))
_agg("VAR", lambda xs: variance(xs, 1), aliases=("VAR.S",))
_agg("VAR.P", lambda xs: variance(xs, 0), aliases=("VARP",))
_agg("STDEVA", lambda xs: root(variance(xs, 1)), kind="numbers_a")
_agg("VARA", lambda xs: variance(xs, 1), kind="numbers_a")
_agg("AVERAGEA", mean, kind="numbers_a")
#: the sum of the squared deviations from the mean (the sample variance times n - 1), and of
#: the squares: a team's SD written out, SQRT(DEVSQ(x)/(COUNT(x)-1))
def _devsq(xs):
    if not xs:
        return XlErr(NUM)
    m = fsum(xs) / len(xs)
    return fsum([(x - m) * (x - m) for x in xs])


_agg("DEVSQ", _devsq)


def _kth(xs, k, largest):
    k = math.ceil(k)
    if not 1 <= k <= len(xs):
        return XlErr(NUM)
    xs.sort(reverse=largest)
    return xs[k - 1]


@function("LARGE", "numbers", "number", category=CAT)
def large(xs, k):
    return _kth(xs, k, True)


@function("SMALL", "numbers", "number", category=CAT)
def small(xs, k):
    return _kth(xs, k, False)


@function("RANK", "number", "ref", "number", aliases=("RANK.EQ",), category=CAT)
def rank(x, rng, order=0.0):
    if type(rng) is not Range:
        return XlErr(VALUE)
    xs = numbers([rng])
    if type(xs) is XlErr:
        return xs
    if x not in xs:                     # RANK compares exactly (LibreOffice does too)
        return XlErr(NA)
    if order == 0:
        return float(1 + sum(1 for v in xs if v > x))
    return float(1 + sum(1 for v in xs if v < x))



def _paired(arg):
    """The values of a FORECAST array argument in order (a Range, or one value)."""
    if type(arg) is Range:
        return arg.vector() if 1 in arg.shape else list(arg.values())
    if isinstance(arg, (list, tuple)):
        return [v for row in arg for v in (row if isinstance(row, (list, tuple)) else [row])]
    return [arg]


@function("FORECAST", "number", "ref", "ref", aliases=("FORECAST.LINEAR",), category=CAT)
def forecast(x, known_y, known_x):
    """The least-squares line of ``known_y`` on ``known_x`` at ``x`` (LibreOffice's formula,
    mean(y) + Sxy / Sxx * (x - mean(x))). Pairs with a blank, text or logical value on either
    side are left out; arrays of different sizes are #N/A, a vertical line #DIV/0!. Through two
    points it is the linear interpolation a thrust-curve sheet uses."""
    ys, xs = _paired(known_y), _paired(known_x)
    if len(ys) != len(xs):
        return XlErr(NA)
    pairs = []
    for a, b in zip(xs, ys):
        for v in (b, a):               # known_y's error first, as Excel
            if type(v) is XlErr:
                return v
        if type(a) in (int, float) and type(b) in (int, float):
            pairs.append((float(a), float(b)))
    if not pairs:
        return XlErr(DIV0)
    n = len(pairs)
    mx = fsum([a for a, _ in pairs]) / n
    my = fsum([b for _, b in pairs]) / n
    sxx = fsum([(a - mx) * (a - mx) for a, _ in pairs])
    if sxx == 0:
        return XlErr(DIV0)
    sxy = fsum([(a - mx) * (b - my) for a, b in pairs])
    return my + sxy / sxx * (x - mx)


def _product(xs):
    p = 1.0
    for x in xs:
        p *= x
    return finite(p) if xs else 0.0


#: SUBTOTAL's function numbers (101-111 are the same functions over the visible rows).
_SUBTOTAL = {1: mean, 4: lambda xs: max(xs) if xs else 0.0,
             5: lambda xs: min(xs) if xs else 0.0, 6: _product,
             7: lambda xs: root(variance(xs, 1)), 8: lambda xs: root(variance(xs, 0)),
             9: lambda xs: finite(fsum(xs)), 10: lambda xs: variance(xs, 1),
             11: lambda xs: variance(xs, 0)}


@function("SUBTOTAL", "number", "ref", min_args=2, max_args=None, category=CAT)
def subtotal(code, *refs):
    """SUBTOTAL(n, ref, ...): the n-th aggregate over the references, leaving out the cells
    that hold a SUBTOTAL themselves (a column's subtotals are not counted twice), as Excel
    does. The reader does not know which rows are hidden, so 101-111 take every row, as 1-11
    do: the two agree on any sheet without rows hidden by hand."""
    n = int(code)
    base = n - 100 if n > 100 else n
    if not 1 <= base <= 11 or (n > 11 and n < 101):
        return XlErr(VALUE)
    values = []
    for a in refs:
        if type(a) is not Range:
            return XlErr(VALUE)
        values += _range_values(a, ("SUBTOTAL(",))
    if base == 3:
        return float(sum(1 for v in values if v is not None))
    nums = _numbers_of(values)
    if type(nums) is XlErr:
        return nums
    if base == 2:
        return float(len(nums))
    return _SUBTOTAL[base](nums)


def _range_values(a, nested=()):
    """The values of the populated cells of a reference, less the cells whose formula calls
    one of ``nested`` ("SUBTOTAL(": a column's subtotals are not counted twice)."""
    if not nested:
        return [v for _, _, v in a.cells()]
    texts = a.book.formulas.get(a.sheet, {})
    return [v for r, c, v in a.cells()
            if not any(f in (texts.get((r, c)) or "").upper() for f in nested)]


def _numbers_of(values, skip_errors: bool = False):
    """The numbers among ``values`` (text, blanks and logical values skipped), or the first
    error value among them, unless ``skip_errors`` leaves errors out too."""
    nums = []
    for v in values:
        t = type(v)
        if t is float:
            nums.append(v)
        elif t is int:
            nums.append(float(v))
        elif t is XlErr and not skip_errors:
            return v
    return nums


def _percentile(xs, p, exclusive):
    """PERCENTILE.INC / .EXC of ``xs`` at the fraction ``p``: Excel's linear interpolation."""
    n = len(xs)
    if not n or not 0 <= p <= 1:
        return XlErr(NUM)
    s = sorted(xs)
    rank = p * (n + 1) - 1 if exclusive else p * (n - 1)
    if rank < 0 or rank > n - 1 or (exclusive and not 1 / (n + 1) <= p <= n / (n + 1)):
        return XlErr(NUM)
    lo = math.floor(rank)
    hi = min(lo + 1, n - 1)
    return s[lo] + (rank - lo) * (s[hi] - s[lo])


def _mode(xs):
    """MODE.SNGL: the value that repeats most, the first to occur among equals; #N/A when
    none repeats."""
    counts = {}
    for x in xs:
        counts[x] = counts.get(x, 0) + 1
    best = max(counts.values(), default=0)
    if best < 2:
        return XlErr(NA)
    return next(x for x in xs if counts[x] == best)


#: AGGREGATE's function numbers 1-13 (over references); 14-19 take a k after the array.
_agg("MODE", _mode, aliases=("MODE.SNGL",))
_AGGREGATE = {**_SUBTOTAL, 12: _median, 13: _mode}
_AGGREGATE_K = {14: lambda xs, k: _kth(xs, k, True), 15: lambda xs, k: _kth(xs, k, False),
                16: lambda xs, k: _percentile(xs, k, False),
                17: lambda xs, k: _percentile(xs, k / 4, False),
                18: lambda xs, k: _percentile(xs, k, True),
                19: lambda xs, k: _percentile(xs, k / 4, True)}


def _aggregate_values(a, skip_nested):
    """The values AGGREGATE reads of one argument (a reference, an array or a value)."""
    if type(a) is Range:
        return _range_values(a, ("SUBTOTAL(", "AGGREGATE(") if skip_nested else ())
    if type(a) is Array:
        return [v for row in a.rows for v in row]
    return [a]


@function("AGGREGATE", "number", "number", "array", min_args=3, max_args=None, category=CAT)
def aggregate(code, options, *args):
    """AGGREGATE(n, options, ref, ...) and AGGREGATE(n, options, array, k) for n = 14-19, as
    Excel's page says: options 0-3 leave out nested SUBTOTAL and AGGREGATE cells, options 2,
    3, 6 and 7 leave out error values. Hidden rows (options 1, 3, 5, 7) are not known to the
    reader: every row counts, as with SUBTOTAL's 101-111."""
    n, opt = int(code), int(options)
    if not 0 <= opt <= 7 or not (n in _AGGREGATE or n in (2, 3) or n in _AGGREGATE_K):
        return XlErr(VALUE)
    k = None
    if n in _AGGREGATE_K:
        if len(args) != 2:
            return XlErr(VALUE)
        args, k = args[:1], args[1]
        k = _scalar_number(k)
        if type(k) is XlErr:
            return k
    values = []
    for a in args:
        if type(a) is XlErr:
            if opt in (2, 3, 6, 7):
                continue
            return a
        values += _aggregate_values(a, opt <= 3)
    if n == 3:
        return float(sum(1 for v in values if v is not None and
                         not (type(v) is XlErr and opt in (2, 3, 6, 7))))
    nums = _numbers_of(values, skip_errors=opt in (2, 3, 6, 7))
    if type(nums) is XlErr:
        return nums
    if n == 2:
        return float(len(nums))
    if k is not None:
        return _AGGREGATE_K[n](nums, k)
    return _AGGREGATE[n](nums)


def _scalar_number(v):
    """A number argument that came through an array-kind slot (a value, or a 1x1 array)."""
    if type(v) is Array:
        v = v.rows[0][0] if v.rows and v.rows[0] else None
    elif type(v) is Range:
        v = v.get(0, 0)
    if type(v) is XlErr:
        return v
    if type(v) in (int, float) and type(v) is not bool:
        return float(v)
    return XlErr(VALUE)
