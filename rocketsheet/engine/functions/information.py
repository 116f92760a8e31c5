"""Information: ISNUMBER ISBLANK ISERROR ISERR ISNA ISTEXT ISLOGICAL NA N TYPE, and CELL.

CELL("filename") would reveal where the file is stored: it is an error, reported."""

from __future__ import annotations

from ..address import cell_ref
from ..values import NA, VALUE, Range, XlErr, scalar
from .registry import function

CAT = "information"


@function("ISNUMBER", "any", category=CAT)
def isnumber(v):
    return type(v) is float


@function("ISTEXT", "any", category=CAT)
def istext(v):
    return type(v) is str


@function("ISNONTEXT", "any", category=CAT)
def isnontext(v):
    return type(v) is not str


@function("ISLOGICAL", "any", category=CAT)
def islogical(v):
    return type(v) is bool


@function("ISBLANK", "ref", category=CAT)
def isblank(v):
    """TRUE only for a reference to an empty cell (a formula giving "" is not blank)."""
    return type(v) is Range and scalar(v) is None


@function("ISERROR", "any", category=CAT)
def iserror(v):
    return type(v) is XlErr


@function("ISERR", "any", category=CAT)
def iserr(v):
    return type(v) is XlErr and v.code != NA


@function("ISNA", "any", category=CAT)
def isna(v):
    return type(v) is XlErr and v.code == NA


@function("NA", category=CAT)
def na():
    return XlErr(NA)


@function("N", "any", category=CAT)
def n(v):
    t = type(v)
    if t is XlErr:
        return v
    if t is float:
        return v
    if t is bool:
        return 1.0 if v else 0.0
    return 0.0


@function("TYPE", "any", category=CAT)
def type_(v):
    t = type(v)
    return {float: 1.0, str: 2.0, bool: 4.0, XlErr: 16.0}.get(t, 1.0)


@function("CELL", "text", "ref", context=True, category=CAT)
def cell(ctx, info, ref=None):
    """CELL("row"|"col"|"address"|"contents", ref); anything else (the file name, the
    format) is #VALUE! and reported by the compiler."""
    info = info.lower()
    if ref is None:
        r, c = ctx.row, ctx.col
        value = ctx.book.get(ctx.sheet, r, c)
    elif type(ref) is Range:
        r, c = ref.r1, ref.c1
        value = ref.get(0, 0)
    else:
        return XlErr(VALUE)
    if info == "row":
        return float(r)
    if info == "col":
        return float(c)
    if info == "address":
        ref_text = cell_ref(r, c)
        col = "".join(ch for ch in ref_text if ch.isalpha())
        return f"${col}${r}"
    if info == "contents":
        return 0.0 if value is None else value
    return XlErr(VALUE)
