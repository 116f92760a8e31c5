"""Engineering: the base conversions DEC2BIN DEC2OCT DEC2HEX, BIN2DEC BIN2OCT BIN2HEX,
OCT2DEC OCT2BIN OCT2HEX, HEX2DEC HEX2BIN HEX2OCT, as Microsoft's pages for them say.

A binary, octal or hexadecimal number is text of at most 10 digits, the tenth digit's top
bit its sign (two's complement: DEC2BIN(-25) is "1111100111"); a negative result is always
its 10 digits, ``places`` ignored. ``places`` (1 to 10) is checked before the number; a
positive result longer than it is #NUM!. A blank number is 0, and an empty text is 0 as
digits but #VALUE! as a decimal number (Excel's own answers in xlcalculator's BASES.xlsx)."""

from __future__ import annotations

from ..values import NUM, VALUE, XlErr, number_text, text_to_number
from .registry import function

CAT = "engineering"
BASES = {"BIN": 2, "OCT": 8, "DEC": 10, "HEX": 16}
_DIGITS = "0123456789ABCDEF"


def _places(places):
    """None, an int 1..10, or an XlErr."""
    if places is None:
        return None
    if type(places) is bool:
        return XlErr(VALUE)
    x = text_to_number(places) if type(places) is str else float(places)
    if type(x) is XlErr:
        return x
    n = int(x)
    return n if 1 <= n <= 10 else XlErr(NUM)


def _decimal(v):
    """A decimal number argument as an int, or an XlErr."""
    if v is None:
        return 0
    if type(v) is bool:
        return XlErr(VALUE)
    x = text_to_number(v) if type(v) is str else float(v)
    return x if type(x) is XlErr else int(x)


def _from_digits(v, base: int):
    """A binary, octal or hexadecimal argument (text, or a number read as its digits) as an
    int, or an XlErr."""
    if v is None:
        return 0
    if type(v) is bool:
        return XlErr(VALUE)
    text = number_text(v) if type(v) is float else v
    text = text.upper()
    if len(text) > 10 or any(ch not in _DIGITS[:base] for ch in text):
        return XlErr(NUM)
    if not text:
        return 0
    n = int(text, base)
    if len(text) == 10 and n >= base ** 10 // 2:
        n -= base ** 10
    return n


def _to_digits(n: int, base: int, places):
    half = base ** 10 // 2
    if not -half <= n < half:
        return XlErr(NUM)
    if n < 0:
        n += base ** 10
        width = 10
    else:
        width = 0
    out = ""
    while n:
        n, d = divmod(n, base)
        out = _DIGITS[d] + out
    out = out or "0"
    if width:
        return out.rjust(width, "0")
    if places is not None:
        if len(out) > places:
            return XlErr(NUM)
        out = out.rjust(places, "0")
    return out


def _convert(src: str, dst: str):
    sb, db = BASES[src], BASES[dst]

    def impl(number, places=None):
        p = _places(places)
        if type(p) is XlErr:
            return p
        n = _decimal(number) if sb == 10 else _from_digits(number, sb)
        if type(n) is XlErr:
            return n
        if db == 10:
            return float(n)
        return _to_digits(n, db, p)
    impl.__name__ = f"{src.lower()}2{dst.lower()}"
    if db == 10:
        function(f"{src}2{dst}", "value", category=CAT)(lambda number: impl(number))
    else:
        function(f"{src}2{dst}", "value", "value", category=CAT)(impl)


for _src in BASES:
    for _dst in BASES:
        if _src != _dst:
            _convert(_src, _dst)
