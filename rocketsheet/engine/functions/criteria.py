"""Criteria of SUMIF, COUNTIF and AVERAGEIF (``5``, ``">=2"``, ``"<>x"``, ``"a*"``, ``""``)."""

from __future__ import annotations

import re

from ..values import XlErr, excel_equal, text_to_number, to_text


def _wildcard(pattern: str):
    """A compiled pattern for Excel's * ? and ~ escapes, or None when there are none."""
    if not any(ch in pattern for ch in "*?~"):
        return None
    out, i = [], 0
    while i < len(pattern):
        ch = pattern[i]
        if ch == "~" and i + 1 < len(pattern):
            out.append(re.escape(pattern[i + 1]))
            i += 2
            continue
        out.append(".*" if ch == "*" else "." if ch == "?" else re.escape(ch))
        i += 1
    return re.compile("".join(out), re.S | re.I)


def matcher(criterion):
    """A predicate over cell values (None for blank) for one criterion, or an XlErr."""
    if type(criterion) is XlErr:
        return criterion
    if criterion is None:
        criterion = 0.0
    if type(criterion) is bool:
        return lambda v: type(v) is bool and v == criterion
    if type(criterion) in (float, int):
        x = float(criterion)
        return lambda v: type(v) is float and excel_equal(v, x)
    text = to_text(criterion)
    op = ""
    for candidate in ("<=", ">=", "<>", "<", ">", "="):
        if text.startswith(candidate):
            op, text = candidate, text[len(candidate):]
            break
    num = text_to_number(text) if text.strip() else None
    if type(num) is XlErr:
        num = None
    if text == "" and op in ("", "="):
        return lambda v: v is None or v == ""
    if text == "" and op == "<>":
        return lambda v: v is not None and v != ""
    if text.upper() in ("TRUE", "FALSE"):
        b = text.upper() == "TRUE"
        eq = lambda v: type(v) is bool and v == b  # noqa: E731
        return (lambda v: not eq(v)) if op == "<>" else eq if op in ("", "=") else \
            (lambda v: False)
    if num is not None:
        def cmp_num(v, op=op, num=num):
            if type(v) is str and op in ("", "=", "<>"):   # "=3" also matches the text "3"
                x = text_to_number(v)
                if type(x) is float:
                    return excel_equal(x, num) != (op == "<>")
            if type(v) is not float:
                return op == "<>"
            eq = excel_equal(v, num)
            if op in ("", "="):
                return eq
            if op == "<>":
                return not eq
            if op == "<":
                return v < num and not eq
            if op == "<=":
                return v < num or eq
            if op == ">":
                return v > num and not eq
            return v > num or eq
        return cmp_num
    rx = _wildcard(text) if op in ("", "=", "<>") else None
    u = text.upper()

    def cmp_text(v):
        if type(v) is not str:
            return op == "<>"
        if op in ("", "=", "<>"):
            eq = bool(rx.fullmatch(v)) if rx is not None else v.upper() == u
            return eq if op != "<>" else not eq
        w = v.upper()
        return {"<": w < u, "<=": w <= u, ">": w > u, ">=": w >= u}[op]
    return cmp_text
