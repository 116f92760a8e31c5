"""Reading formula trees (engine.program's, references at the cell's own position): the terms
of a sum, the factors of a product, the cells and numbers a formula holds.

A tree node is engine.parse's: ``("ref", sheet, r1, c1, r2, c2, flags)``, ``("num", x)``,
``("op", sym, a, b)``, ``("chain", syms, operands)``, ``("un", sym, a)``, ``("fn", NAME, args)``.
"""

from __future__ import annotations

import math

from ..engine.parse import children, functions


def is_cell(n) -> bool:
    return n is not None and n[0] == "ref" and n[2] == n[4] and n[3] == n[5]


def cell_of(n):
    """(sheet, row, col) of a one-cell reference node."""
    return (n[1], n[2], n[3])


def unwrap(n):
    """What a guard computes: IFERROR(x, fallback) and IFNA(x, fallback) are x, and so are
    the display guards IF(cond, "", x) and IF(cond, x, "") (a table that shows nothing past
    its apogee, or before its inputs are typed)."""
    while n is not None and n[0] == "fn":
        if n[1] in ("IFERROR", "IFNA") and n[2]:
            n = n[2][0]
        elif n[1] == "IF" and len(n[2]) == 3 and \
                (n[2][1][0] == "str") != (n[2][2][0] == "str"):
            n = n[2][2] if n[2][1][0] == "str" else n[2][1]
        else:
            break
    return n


def terms(n, sign: float = 1.0) -> list:
    """[(sign, node)] of the additive terms of ``n``: ``a - (b + c)`` is a, -b, -c; a unary
    minus flips the sign of its operand."""
    n = unwrap(n)
    k = n[0]
    if k == "op" and n[1] in "+-":
        return terms(n[2], sign) + terms(n[3], sign if n[1] == "+" else -sign)
    if k == "chain" and all(s in "+-" for s in n[1]):
        out = terms(n[2][0], sign)
        for s, x in zip(n[1], n[2][1:]):
            out += terms(x, sign if s == "+" else -sign)
        return out
    if k == "un" and n[1] == "u-":
        return terms(n[2], -sign)
    if k == "un" and n[1] == "u+":
        return terms(n[2], sign)
    if k == "fn" and n[1] == "SUM" and all(x[0] != "ref" or is_cell(x) or
                                           _size(x) <= SUM_RANGE_CELLS for x in n[2]):
        return [t for x in n[2] for t in (terms(x, sign) if x[0] != "ref" or is_cell(x)
                                          else [(sign, c) for c in _cells_of_range(x)])]
    return [(sign, n)]


#: A SUM over a range of at most this many cells (SUM(C26:D26), SUM(B6:B7)) is read as the
#: sum of its cells
SUM_RANGE_CELLS = 10


def _size(ref) -> int:
    return (ref[4] - ref[2] + 1) * (ref[5] - ref[3] + 1)


def _cells_of_range(ref) -> list:
    _, sheet, r1, c1, r2, c2, flags = ref
    return [("ref", sheet, r, c, r, c, flags) for r in range(r1, r2 + 1)
            for c in range(c1, c2 + 1)]


def factors(n) -> tuple[list, list]:
    """(numerator factors, denominator factors) of a product/quotient ``n``."""
    n = unwrap(n)
    k = n[0]
    if k == "op" and n[1] in "*/":
        a_num, a_den = factors(n[2])
        b_num, b_den = factors(n[3])
        if n[1] == "*":
            return a_num + b_num, a_den + b_den
        return a_num + b_den, a_den + b_num
    if k == "chain" and all(s in "*/" for s in n[1]):
        num, den = factors(n[2][0])
        for s, x in zip(n[1], n[2][1:]):
            xn, xd = factors(x)
            if s == "*":
                num, den = num + xn, den + xd
            else:
                num, den = num + xd, den + xn
        return num, den
    if k == "un" and n[1] in ("u-", "u+"):
        num, den = factors(n[2])
        return ([("num", -1.0)] if n[1] == "u-" else []) + num, den
    return [n], []


def monomial(n):
    """(coefficient, {cell: exponent}) of a product of powers of cells and numbers, however it
    is written: ``x*x/2/g``, ``POWER(x, 2)/(2*g)`` and ``0.5*x^2/g`` are all
    (0.5, {x: 2, g: -1}). None for anything else (a sum, another function)."""
    n = unwrap(n)
    k = n[0]
    if k == "num":
        return float(n[1]), {}
    if is_cell(n):
        return 1.0, {cell_of(n): 1.0}
    if k == "fn" and n[1] == "PI" and not n[2]:
        return math.pi, {}
    if k == "un" and n[1] in ("u-", "u+"):
        m = monomial(n[2])
        return None if m is None else ((-m[0] if n[1] == "u-" else m[0]), m[1])
    if (k == "op" and n[1] in "*/") or (k == "chain" and all(s in "*/" for s in n[1])):
        syms, args = ((n[1],), (n[2], n[3])) if k == "op" else (n[1], n[2])
        out = monomial(args[0])
        for s, x in zip(syms, args[1:]):
            m = monomial(x)
            if out is None or m is None or (s == "/" and m[0] == 0):
                return None
            sign = 1.0 if s == "*" else -1.0
            coef = out[0] * m[0] if s == "*" else out[0] / m[0]
            ex = dict(out[1])
            for c, e in m[1].items():
                ex[c] = ex.get(c, 0.0) + sign * e
            out = coef, {c: e for c, e in ex.items() if e}
        return out
    power = None
    if k == "op" and n[1] == "^" and n[3][0] == "num":
        base, power = n[2], float(n[3][1])
    elif k == "fn" and n[1] == "POWER" and len(n[2]) == 2 and n[2][1][0] == "num":
        base, power = n[2][0], float(n[2][1][1])
    elif k == "fn" and n[1] == "SQRT" and len(n[2]) == 1:
        base, power = n[2][0], 0.5
    if power is not None:
        m = monomial(base)
        if m is None or (m[0] < 0 and power != int(power)) or (m[0] == 0 and power < 0):
            return None
        return m[0] ** power, {c: e * power for c, e in m[1].items()}
    return None


def linear(n):
    """(constant, {cell: coefficient}) of a sum of cells times numbers, however it is written:
    ``(2*B17 - B10)/2`` is (0, {B17: 1, B10: -0.5}). None for anything else (a product of
    two cells, a function other than SUM of cells and short ranges)."""
    n = unwrap(n)
    k = n[0]
    if k == "num":
        return float(n[1]), {}
    if is_cell(n):
        return 0.0, {cell_of(n): 1.0}
    if k == "un" and n[1] in ("u-", "u+"):
        m = linear(n[2])
        return None if m is None else _scaled(m, -1.0 if n[1] == "u-" else 1.0)
    if k == "fn" and n[1] == "SUM" and n[2] and all(x[0] != "ref" or is_cell(x) or
                                                    _size(x) <= SUM_RANGE_CELLS for x in n[2]):
        # a short range is the sum of its cells, as in terms()
        parts = [linear(c) for x in n[2]
                 for c in ([x] if x[0] != "ref" or is_cell(x) else _cells_of_range(x))]
        return None if any(m is None for m in parts) else _added(parts)
    if (k == "op" and n[1] in "+-*/") or (k == "chain" and n[1] and (
            all(s in "+-" for s in n[1]) or all(s in "*/" for s in n[1]))):
        syms, args = ((n[1],), (n[2], n[3])) if k == "op" else (n[1], n[2])
        out = linear(args[0])
        for s, x in zip(syms, args[1:]):
            m = linear(x)
            if out is None or m is None:
                return None
            if s in "+-":
                out = _added([out, _scaled(m, 1.0 if s == "+" else -1.0)])
            elif s == "*" and not m[1]:
                out = _scaled(out, m[0])
            elif s == "*" and not out[1]:
                out = _scaled(m, out[0])
            elif s == "/" and not m[1] and m[0]:
                out = _scaled(out, 1.0 / m[0])
            else:
                return None
        return out
    return None


def _scaled(m, f: float):
    return m[0] * f, {c: v * f for c, v in m[1].items()}


def _added(parts):
    const, coef = 0.0, {}
    for c0, cs in parts:
        const += c0
        for c, v in cs.items():
            coef[c] = coef.get(c, 0.0) + v
    return const, {c: v for c, v in coef.items() if v}


def cells(n, out=None) -> list:
    """Every one-cell reference of ``n`` as (sheet, row, col), in order, once each."""
    if out is None:
        out = []
    if n[0] == "ref":
        if n[2] == n[4] and n[3] == n[5]:
            c = (n[1], n[2], n[3])
            if c not in out:
                out.append(c)
    for x in children(n):
        cells(x, out)
    return out


def ranges(n, out=None) -> list:
    """Every multi-cell reference of ``n`` as (sheet, r1, c1, r2, c2)."""
    if out is None:
        out = []
    if n[0] == "ref":
        if not (n[2] == n[4] and n[3] == n[5]):
            out.append((n[1], min(n[2], n[4]), min(n[3], n[5]), max(n[2], n[4]),
                        max(n[3], n[5])))
    for x in children(n):
        ranges(x, out)
    return out


def nodes(n, keep) -> list:
    """The nodes of ``n`` (itself included, in pre-order) for which ``keep(node)`` holds."""
    out = [n] if keep(n) else []
    for x in children(n):
        out += nodes(x, keep)
    return out


def numbers(n, out=None) -> list:
    """The numeric literals typed in ``n`` (a unary minus kept with its number)."""
    if out is None:
        out = []
    if n[0] == "num":
        out.append(float(n[1]))
    elif n[0] == "arr":          # {114.283, 5.25}: typed numbers as much as 114.283 is
        out += [float(v) for row in n[1] for v in row if type(v) in (int, float)]
    elif n[0] == "un" and n[1] == "u-" and n[2][0] == "num":
        out.append(-float(n[2][1]))
        return out
    for x in children(n):
        numbers(x, out)
    return out


def if_parts(n):
    """(condition, then, else) of an IF node, else None."""
    n = unwrap(n)
    if n[0] == "fn" and n[1] == "IF" and len(n[2]) >= 2:
        args = n[2]
        return args[0], args[1], args[2] if len(args) > 2 else ("num", 0.0)
    if n[0] == "fn" and n[1] == "IFS" and len(n[2]) >= 2 and len(n[2]) % 2 == 0:
        args = n[2]                 # IFS(c1, v1, c2, v2, ...): IF(c1, v1, IFS(c2, ...))
        rest = ("fn", "IFS", args[2:]) if len(args) > 2 else ("err", "#N/A")
        if len(args) == 4 and unwrap(args[2]) == ("bool", True):
            rest = args[3]
        return args[0], args[1], rest
    return None


def squares(n, cell) -> bool:
    """Whether ``n`` holds ``cell`` squared (x^2, x*x, POWER(x, 2), x*ABS(x))."""
    k = n[0]
    if k == "op" and n[1] == "^" and is_cell(n[2]) and cell_of(n[2]) == cell and \
            n[3][0] == "num" and n[3][1] == 2:
        return True
    if k == "fn" and n[1] == "POWER" and len(n[2]) == 2 and is_cell(n[2][0]) and \
            cell_of(n[2][0]) == cell and n[2][1][0] == "num" and n[2][1][1] == 2:
        return True
    if k in ("op", "chain"):
        num, _ = factors(n)
        hits = [x for x in num if is_cell(x) and cell_of(x) == cell]
        absv = [x for x in num if x[0] == "fn" and x[1] == "ABS" and x[2] and
                is_cell(x[2][0]) and cell_of(x[2][0]) == cell]
        if len(hits) >= 2 or (hits and absv):
            return True
    kids = []
    if k == "op":
        kids = [n[2], n[3]]
    elif k in ("chain",):
        kids = list(n[2])
    elif k in ("un",):
        kids = [n[2]]
    elif k == "fn":
        kids = list(n[2])
    return any(squares(x, cell) for x in kids)
