"""Excel 365's LAMBDA helpers: SCAN, REDUCE, MAP, BYROW, BYCOL and MAKEARRAY, each over a
LAMBDA written in its last argument.

``SCAN(0, H19:H144*dt, LAMBDA(acc, x, acc + x))`` is a running sum: a height column that adds
each row's V dt to the row before. The LAMBDA's parameters are compiled as LET's names are
(slots that the helper fills before it evaluates the body for each element), so the body is
compiled once. A LAMBDA anywhere else (in a defined name, or called with its own arguments)
is not compiled, and the formulas package is tried for the cell.
"""

from __future__ import annotations

from ..errors import Unsupported
from .values import VALUE, Array, Range, XlErr

#: helper -> the number of its LAMBDA's parameters (MAP: one per array)
HELPERS = {"SCAN": 2, "REDUCE": 2, "MAP": None, "BYROW": 1, "BYCOL": 1, "MAKEARRAY": 2}


def _grid(v) -> list:
    """An argument's values as rows (a range's blanks as None; one value as one row)."""
    if type(v) is Range:
        return v.rows()
    if type(v) is Array:
        return v.rows
    return [[v]]


def _one(v):
    """One value of a LAMBDA's result: an array result (a nested array) is #VALUE!, as
    Excel's #CALC! for it."""
    if type(v) is Range:
        return v.get(0, 0) if v.shape == (1, 1) else XlErr(VALUE)
    if type(v) is Array:
        return v.rows[0][0] if v.shape == (1, 1) else XlErr(VALUE)
    return v


def compile_helper(comp, name: str, args: tuple, mode: str):
    """The closure of helper ``name`` over ``args`` (the LAMBDA last), for
    :class:`~rocketsheet.engine.compile.Compiler`."""
    lam = args[-1] if args else None
    if lam is None or lam[0] != "fn" or lam[1] != "LAMBDA" or not lam[2]:
        raise Unsupported(f"{name}() without a LAMBDA written in it")
    params, body = lam[2][:-1], lam[2][-1]
    want = HELPERS[name] if HELPERS[name] is not None else len(args) - 1
    if len(params) != want or any(p[0] != "name" or p[2] is not None for p in params):
        raise Unsupported(f"{name}() with a LAMBDA of {len(params)} parameters")
    if name in ("SCAN", "REDUCE") and len(args) == 2:
        args = (("empty",),) + tuple(args)
    slots = [[None] for _ in params]
    comp._let_scopes.append({p[1]: s for p, s in zip(params, slots)})
    try:
        fbody = comp.node(body, "value")
    finally:
        comp._let_scopes.pop()
    data = [comp.node(a, "value" if name in ("SCAN", "REDUCE") and i == 0 or
                      name == "MAKEARRAY" else "array") for i, a in enumerate(args[:-1])]

    def call(dr, dc, *values):
        saved = [s[0] for s in slots]
        try:
            for s, v in zip(slots, values):
                s[0] = v
            return _one(fbody(dr, dc))
        finally:
            for s, v in zip(slots, saved):
                s[0] = v

    def f(dr, dc):
        vals = [d(dr, dc) for d in data]
        for v in vals:
            if type(v) is XlErr:
                return v
        if name in ("SCAN", "REDUCE"):
            acc, out = _one(vals[0]), []
            for row in _grid(vals[1]):
                line = []
                for x in row:
                    acc = call(dr, dc, acc, x)
                    line.append(acc)
                out.append(line)
            return Array(out) if name == "SCAN" else acc
        if name == "MAP":
            grids = [_grid(v) for v in vals]
            shape = (len(grids[0]), len(grids[0][0]) if grids[0] else 0)
            if any((len(g), len(g[0]) if g else 0) != shape for g in grids):
                return XlErr(VALUE)
            return Array([[call(dr, dc, *(g[i][j] for g in grids)) for j in range(shape[1])]
                          for i in range(shape[0])])
        if name == "BYROW":
            return Array([[call(dr, dc, Array([row]))] for row in _grid(vals[0])])
        if name == "BYCOL":
            rows = _grid(vals[0])
            return Array([[call(dr, dc, Array([[row[j]] for row in rows]))
                           for j in range(len(rows[0]) if rows else 0)]])
        n_rows, n_cols = (_one(v) for v in vals)       # MAKEARRAY
        if type(n_rows) is not float or type(n_cols) is not float or \
                not (1 <= n_rows <= 1_048_576 and 1 <= n_cols <= 16_384) or \
                n_rows * n_cols > 1_000_000:
            return XlErr(VALUE)
        return Array([[call(dr, dc, float(i), float(j)) for j in range(1, int(n_cols) + 1)]
                      for i in range(1, int(n_rows) + 1)])
    return comp._scalarised(f) if mode == "value" else f
