"""Where Figure 22's program is looked for: the formulas that compute Eq 8's
Vmax^2/(2 g) (in a cell of its own, or inside S), off the filled-down columns of a table
(grading/checks/simplified.py traces the rest of the program from them)."""

from __future__ import annotations

from ...engine.colruns import kept_cells
from .. import trees as T


def sc_candidates(program, skip, skip_sheets=()) -> list:
    """(Sc, Vmax, g) of every formula that is a formula cell squared over (or times) one other
    cell, however the product is written (``v^2/(2*g)``, ``v*v/2/g``, ``POWER(v,2)/(2*g)``,
    ``0.5*v*v/g``; a wrong coefficient or ``*g`` is still Eq 8, to be judged)."""
    out = []
    for x in unfilled(program, skip_sheets):
        if x in skip:
            continue
        t = program.tree(x)
        if t is None or t[0] not in ("op", "chain"):
            continue
        m = T.monomial(t)
        if m is None or m[0] <= 0 or len(m[1]) != 2:
            continue
        sq = [y for y, e in m[1].items() if e == 2.0]
        other = [y for y, e in m[1].items() if abs(e) == 1.0]
        if len(sq) == 1 and len(other) == 1 and program.is_formula(sq[0]) and \
                not filled(program, x):
            out.append((x, sq[0], other[0]))
    return out


def unfilled(program, skip_sheets) -> list:
    """The formula cells (sheet, row, col), in the book's order, less those of the sheets
    ``skip_sheets`` (whose every formula cell is skipped) and those of the column runs of two
    or more cells of one shape: each of those is filled (the cell above or below it has its
    shape), so no candidate, and a big table's columns are passed over whole."""
    runs = program.column_runs()
    if runs is None:
        return [(sheet, r, c) for sheet, cs in program.cells.items()
                if sheet not in skip_sheets for (r, c) in cs]
    return kept_cells(runs, program.cells, program.shape_keys,
                      lambda run, sid: sid is None or run.bottom == run.top, skip_sheets)


def filled(program, x) -> bool:
    """Whether formula cell x is one of a filled run (a cell beside it has its formula, moved):
    a column of a table (0.5 rho V^2, a dynamic pressure), not an equation of Figure 22."""
    sheet, r, c = x
    key = program.shape_key(x)
    return any(program.is_formula(y) and program.shape_key(y) == key
               for y in ((sheet, r - 1, c), (sheet, r + 1, c), (sheet, r, c - 1),
                         (sheet, r, c + 1)) if y[1] >= 1 and y[2] >= 1)


def inline_sc_candidates(program, skip, skip_sheets=()) -> list:
    """(S, Vmax, g) of every formula that computes Vmax^2/(2 g) inside it, with no cell of its
    own for Sc: S = (Vmax/2 Bt + Vmax^2/(2 g)) d in one formula."""
    out = []
    for x in unfilled(program, skip_sheets):
        text = program.formula(x) or ""
        if x in skip or "^" not in text and "*" not in text and "POWER" not in text:
            continue                # no square in it: no Vmax^2 / (2 g)
        t = program.tree(x)
        if t is None or t[0] not in ("op", "chain"):
            continue
        for n in T.nodes(t, lambda n: n[0] in ("op", "chain")):
            m = T.monomial(n) if n is not t else None
            if m is None or m[0] <= 0 or len(m[1]) != 2:
                continue
            sq = [y for y, e in m[1].items() if e == 2.0]
            other = [y for y, e in m[1].items() if e == -1.0]
            if len(sq) == 1 and len(other) == 1 and program.is_formula(sq[0]) and \
                    not filled(program, x):
                out.append((x, sq[0], other[0]))
                break
    return out
