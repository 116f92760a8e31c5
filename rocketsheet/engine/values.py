"""Excel's values and the one place their coercion rules live.

A cell value is a ``float``, a ``str``, a ``bool``, an :class:`XlErr`, or ``None`` (a blank
cell). Functions receive arguments already coerced by these rules, as their registry entry
declares (see :mod:`rocketsheet.engine.functions`):

* **number**: a blank is 0, TRUE/FALSE are 1/0, text is read as Excel reads typed numbers
  (``" 1.5e3 "``, ``"50%"``, ``"1,000"``, ``"$5"``; not ``"inf"`` or ``"1_000"``), other text is
  #VALUE!;
* **text**: a number is written with up to 15 significant digits, as Excel's General format
  writes it (``0.1+0.2`` is ``"0.3"``), TRUE/FALSE as ``"TRUE"``/``"FALSE"``, a blank as ``""``;
* **logical**: a number is TRUE unless 0, the text ``"TRUE"``/``"FALSE"`` in any case is itself,
  other text is #VALUE!.

Addition and subtraction snap to 0 when the operands cancel to within about 15 significant
digits, as Excel and LibreOffice do (``1.65 - 1.6500000000000008`` is 0, so
``IF(Bt-t>=0, ...)`` takes the branch a spreadsheet takes): :func:`approx_add` and
:func:`approx_sub` are that rule, the only place it is written (the compiled operators and the
fused arithmetic call them), and :func:`snap_to_integer` is the same 15-digit rule for the
quotient that CEILING and FLOOR round.
"""

from __future__ import annotations

import math
import re

from .dates import date_text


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


DIV0, VALUE, NUM, NA, REF, NAME, NULL = ("#DIV/0!", "#VALUE!", "#NUM!", "#N/A", "#REF!",
                                         "#NAME?", "#NULL!")

#: Excel's limits: text values of at most 32 767 characters; sheets of 1 048 576 rows and
#: 16 384 columns.
MAX_TEXT_CHARS = 32_767
MAX_ROW, MAX_COL = 1_048_576, 16_384
#: The cells one workbook may hold (the reader's budget), and the same budget for the work the
#: engine does on them that the cells alone do not bound: the defined names compiled into
#: the workbook's formula shapes.
MAX_CELLS = 2_000_000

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


#: The snap of a sum and of a difference to 0 (LibreOffice's approxAdd and approxSub), the one
#: place the rule is written: when the raw result {s} of {a} + {b} (or {a} - {b}) is 0.
#: approx_add and approx_sub are made from it, and the fused arithmetic (engine.fuse) writes
#: it into its generated code, where a call per sum would cost a tenth of a table's time.
SNAPS = {
    "+": "(({a} < 0.0 < {b}) or ({b} < 0.0 < {a})) and abs({s}) < abs({a}) * TOL",
    "-": "(({a} < 0.0 and {b} < 0.0) or ({a} > 0.0 and {b} > 0.0)) and abs({s}) < abs({a}) * TOL",
}


def _snapped(op: str, doc: str):
    source = (f"def snapped(a, b):\n    s = a {op} b\n"
              f"    return 0.0 if {SNAPS[op].format(a='a', b='b', s='s')} else s\n")
    namespace = {"TOL": EXCEL_EQ_TOL}
    exec(source, namespace)  # noqa: S102  (this module's own text)
    f = namespace["snapped"]
    f.__doc__ = doc
    return f


approx_add = _snapped("+", "a + b, snapped to 0 when they cancel to 15 digits.")
approx_sub = _snapped("-", "a - b, snapped to 0 when they agree to 15 digits.")


def snap_to_integer(q: float) -> float:
    """q, or the integer it equals to 15 digits (``0.3 / 0.1`` is 3, as LibreOffice's
    approxFloor and approxCeil see it)."""
    r = round(q)
    return float(r) if excel_equal(q, r) else q


def fsum(xs) -> float:
    """A sum accurate to the last bit (math.fsum), as spreadsheets' compensated sums."""
    if len(xs) < 3:
        return sum(xs, 0.0)
    return math.fsum(xs)


def mean(xs):
    """The mean of a list of numbers; #DIV/0! of none."""
    return fsum(xs) / len(xs) if xs else XlErr(DIV0)


def finite(x: float):
    """A float result, or #NUM! for an infinity or NaN (Excel has neither)."""
    if x - x != 0.0:
        return XlErr(NUM)
    return x


class Range:
    """A rectangular reference into the book, read lazily by the functions that take one."""

    __slots__ = ("book", "sheet", "r1", "c1", "r2", "c2")

    def __init__(self, book, sheet, r1, c1, r2, c2):
        self.book, self.sheet = book, sheet
        self.r1, self.c1, self.r2, self.c2 = r1, c1, r2, c2

    def cells(self):
        """(row, col, value) of the populated cells, row by row."""
        return self.book.populated(self.sheet, self.r1, self.c1, self.r2, self.c2)

    def values(self):
        """The values of the populated cells, row by row."""
        return self.book.values_in(self.sheet, self.r1, self.c1, self.r2, self.c2)

    def get(self, i: int, j: int):
        """The value at offset (i, j) from the top-left corner (None when blank)."""
        return self.book.get(self.sheet, self.r1 + i, self.c1 + j)

    @property
    def shape(self):
        return (self.r2 - self.r1 + 1, self.c2 - self.c1 + 1)

    @property
    def size(self):
        return (self.r2 - self.r1 + 1) * (self.c2 - self.c1 + 1)

    def rows(self):
        """Every value as a list of rows (blanks as None), at most as many rows and columns
        as the book uses (``book.extent``): the rows and columns cut off are past every
        populated cell, all blank, so a whole column in an array (SUMPRODUCT(A:A,B:B)) costs
        what the used rows cost, and two ranges of one shape keep one shape."""
        nr, nc = self.shape
        extent = getattr(self.book, "extent", None)
        if extent is not None and (nr > 4096 or nc > 256):
            last_row, last_col = extent()
            nr, nc = min(nr, max(last_row, 1)), min(nc, max(last_col, 1))
        grid = [[None] * nc for _ in range(nr)]
        for r, c, v in self.book.populated(self.sheet, self.r1, self.c1,
                                           self.r1 + nr - 1, self.c1 + nc - 1):
            grid[r - self.r1][c - self.c1] = v
        return grid

    def vector(self):
        """The values of a one-row or one-column range, in order (blanks as None)."""
        nr, nc = self.shape
        out = [None] * (nr * nc)
        if nr == 1:
            for _, c, v in self.cells():
                out[c - self.c1] = v
        else:
            for r, c, v in self.cells():
                out[(r - self.r1) * nc + (c - self.c1)] = v
        return out


class Array:
    """An array value inside an array-evaluated argument (SUMPRODUCT): rows of scalars."""

    __slots__ = ("rows",)

    def __init__(self, rows):
        self.rows = rows

    @property
    def shape(self):
        return (len(self.rows), len(self.rows[0]) if self.rows else 0)


def scalar(v, row: int = 0, col: int = 0):
    """A value used where one value is expected. A one-cell range is its value; a row or
    column range meets the formula's own row or column (Excel's implicit intersection);
    anything else is #VALUE!."""
    if type(v) is Range:
        nr, nc = v.shape
        if nr == 1 and nc == 1:
            return v.get(0, 0)
        if nc == 1 and v.r1 <= row <= v.r2:
            return v.book.get(v.sheet, row, v.c1)
        if nr == 1 and v.c1 <= col <= v.c2:
            return v.book.get(v.sheet, v.r1, col)
        return XlErr(VALUE)
    if type(v) is Array:
        return v.rows[0][0] if v.rows and v.rows[0] else XlErr(VALUE)
    return v


# ------------------------------------------------------------------------------------------
# Text to number, as Excel reads a typed number (en-US).

_NUMBER_TEXT = re.compile(
    r"\s*([+-]?)\s*(\$?)\s*((?:\d{1,3}(?:,\d{3})+|\d*)(?:\.\d*)?)(?:[eE]([+-]?\d+))?\s*(%?)\s*$")


def text_to_number(s: str):
    """The number a text stands for, or #VALUE!: ``"1.5"``, ``" 2e3 "``, ``"50%"`` (0.5),
    ``"1,000"``, ``"$5"``, ``"-.5"``, a date or time (its serial, :mod:`.dates`); never
    ``"inf"``, ``"nan"``, ``"1_000"`` or ``""``."""
    m = _NUMBER_TEXT.match(s)
    if m is None:
        x = date_text(s) if len(s) < 64 else None
        return XlErr(VALUE) if x is None else x
    sign, _, digits, exp, pct = m.groups()
    digits = digits.replace(",", "")
    if digits in ("", "."):
        return XlErr(VALUE)
    try:
        x = float(digits + ("e" + exp if exp else ""))
    except (ValueError, OverflowError):
        return XlErr(VALUE)
    if pct:
        x /= 100.0
    if sign == "-":
        x = -x
    return x if x - x == 0.0 else XlErr(NUM)


def to_number(v):
    """A scalar as a number (float), or an XlErr."""
    t = type(v)
    if t is float:
        return v
    if t is bool or t is int:
        return float(v)
    if v is None:
        return 0.0
    if t is str:
        return text_to_number(v)
    if t is XlErr:
        return v
    return XlErr(VALUE)


def to_bool(v):
    """A scalar as a logical value, or an XlErr."""
    t = type(v)
    if t is bool:
        return v
    if t is float or t is int:
        return v != 0
    if v is None:
        return False
    if t is str:
        u = v.upper()
        if u == "TRUE":
            return True
        if u == "FALSE":
            return False
        return XlErr(VALUE)
    if t is XlErr:
        return v
    return XlErr(VALUE)


def number_text(x: float) -> str:
    """A number as Excel's General format writes it in text: 15 significant digits, no
    trailing zeros, scientific notation from 1E+15 up and below 1E-9 (``1E+20``,
    ``1.5E-10``)."""
    if x == 0.0:
        return "0"
    if x == int(x) and abs(x) < 1e15:
        return str(int(x))
    ax = abs(x)
    if 1e-9 <= ax < 1e15:
        s = f"{x:.15g}"
        if "e" in s:                      # tiny numbers: %g chose scientific; write fixed
            digits = 15 - 1 - int(math.floor(math.log10(ax)))
            s = f"{x:.{digits}f}"
        if "." in s:
            s = s.rstrip("0").rstrip(".")
        return s
    mant, exp = f"{x:.14e}".split("e")
    mant = mant.rstrip("0").rstrip(".")
    e = int(exp)
    return f"{mant}E{'+' if e >= 0 else '-'}{abs(e):02d}"


def to_text(v):
    """A scalar as text, or an XlErr."""
    t = type(v)
    if t is str:
        return v
    if t is float or t is int:
        return number_text(float(v))
    if t is bool:
        return "TRUE" if v else "FALSE"
    if v is None:
        return ""
    if t is XlErr:
        return v
    return XlErr(VALUE)


def text_result(s: str):
    """A text result, or #VALUE! past Excel's 32 767 characters."""
    return s if len(s) <= MAX_TEXT_CHARS else XlErr(VALUE)


def type_rank(v) -> int:
    """Excel's sort order of types: numbers < text < logical values."""
    t = type(v)
    if t is bool:
        return 2
    if t is str:
        return 1
    return 0


def compare(a, b) -> tuple[bool, bool] | XlErr:
    """(equal, less) of two scalars, as Excel orders them; an error operand is returned.

    A blank is 0, "" or FALSE, whichever the other side is; numbers compare at 15 digits;
    text compares case-insensitively; numbers < text < TRUE/FALSE."""
    if type(a) is XlErr:
        return a
    if type(b) is XlErr:
        return b
    if a is None:
        a = "" if type(b) is str else (False if type(b) is bool else 0.0)
    if b is None:
        b = "" if type(a) is str else (False if type(a) is bool else 0.0)
    ta, tb = type_rank(a), type_rank(b)
    if ta != tb:
        return False, ta < tb
    if ta == 1:
        a, b = a.upper(), b.upper()
        return a == b, a < b
    if ta == 2:
        return a == b, a < b
    a, b = float(a), float(b)
    eq = excel_equal(a, b)
    return eq, (a < b and not eq)
