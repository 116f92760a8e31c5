"""Criteria of SUMIF, COUNTIF and AVERAGEIF (``5``, ``">=2"``, ``"<>x"``, ``"a*"``, ``""``), and the
cells of a range that meet one."""

from __future__ import annotations

import re

from ..values import VALUE, Range, XlErr, excel_equal, text_to_number, to_text


def wildcard(pattern: str):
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
    rx = wildcard(text) if op in ("", "=", "<>") else None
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


def _criteria_cells(rng, criterion, other):
    """Values of ``other`` (a range the shape of ``rng`` from its corner) where ``rng``
    meets the criterion."""
    match = matcher(criterion)
    if type(match) is XlErr:
        return match
    if type(rng) is not Range:
        return XlErr(VALUE)
    nr, nc = rng.shape
    out = []
    test_blank = match(None)
    if test_blank:
        grid = rng.rows()
        for i in range(nr):
            for j in range(nc):
                if match(grid[i][j]):
                    out.append(other(i, j))
        return out
    for r, c, v in rng.cells():
        if v is not None and match(v):
            out.append(other(r - rng.r1, c - rng.c1))
    return out


def criteria_values(rng, criterion, target=None):
    if target is None:
        target = rng
    if type(target) is not Range:
        return XlErr(VALUE)
    return _criteria_cells(rng, criterion, target.get)


def criteria_numbers(rng, criterion, target=None):
    """The numbers of ``target`` where ``rng`` meets ``criterion`` (SUMIF, AVERAGEIF): text
    and blanks are skipped, the first error value is the result."""
    vs = criteria_values(rng, criterion, target)
    if type(vs) is XlErr:
        return vs
    xs = []
    for v in vs:
        if type(v) is XlErr:
            return v
        if type(v) is float:
            xs.append(v)
    return xs
