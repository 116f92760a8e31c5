"""A thrust curve the thrust column reads: the (time, thrust) table a curve sheet interpolates.

The curve is an input of the sheet: the reference is flown on the curve the workbook itself
holds (edit a point and the expected flight changes with it), with the scheme of
:mod:`rocketsheet.model.curve` (thrust interpolated between the two points around t, the
propellant burned in proportion to the impulse delivered, the rocket held on the pad until
the thrust exceeds its weight).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..errors import InvalidInputs, NoSolution
from ..model.curve import curve_numerical
from . import formula
from .report import is_num


class _Shim:
    """The rows, columns and representative formulas of a table, as the curve finder reads
    them (one column per quantity, one row per index)."""

    def __init__(self, program, table, m):
        self.rows = sorted({x[1] for x in table.column("speed") if x is not None})
        self.columns = {k: v[m][2] for k, v in table.cells.items()
                        if v and 0 <= m < len(v) and v[m] is not None and
                        v[m][0] == table.sheet}
        self.rep = {k: (v[m][1], program.formula(v[m])) for k, v in table.cells.items()
                    if v and 0 <= m < len(v) and v[m] is not None and program.formula(v[m])}


#: functions that look a value up in a table: a thrust formula using one reads a curve
_LOOKUP = re.compile(r"\b(INDEX|MATCH|FORECAST(?:\.LINEAR)?|TREND|LOOKUP|VLOOKUP|HLOOKUP|"
                     r"XLOOKUP|OFFSET|SLOPE|INTERCEPT|SUMPRODUCT)\s*\(", re.I)
#: most points a curve table may hold, and the formulas followed from the thrust column
CURVE_MAX_POINTS = 10_000
_MAX_HELPERS = 12
#: candidate columns (and cells to extend into columns) looked at: a hostile formula naming
#: hundreds of ranges costs no more than this
_MAX_VECTORS = 16


@dataclass
class Curve:
    """The thrust curve of a sheet: its (time, thrust) points and the cells holding them."""

    time_cells: list            #: (sheet, row, col) of each point's time
    thrust_cells: list          #: (sheet, row, col) of each point's thrust
    time_s: tuple
    thrust_n: tuple
    how: str = "ranges"         #: "ranges" (a range the formulas name) or "cells"
    problem: str = ""           #: what is wrong with the table itself (times out of order)
    problem_cell: tuple | None = None

    @property
    def motor(self):
        """The curve as a :class:`~rocketsheet.model.motors.Motor` (from (0, 0): a table
        that leaves the origin out is read as the .eng files are)."""
        from ..model.motors import Motor
        t, f = list(self.time_s), list(self.thrust_n)
        if t[0] > 0:
            t.insert(0, 0.0)
            f.insert(0, 0.0)
        return Motor("curve", 0.0, 0.0, "", 0.0, 0.0, "workbook", tuple(t), tuple(f), (),
                     "workbook")

    @property
    def where(self) -> str:
        from ..engine.address import cell_ref
        (s, r1, c1), (_, r2, c2) = self.time_cells[0], self.time_cells[-1]
        (_, r3, c3), (_, r4, c4) = self.thrust_cells[0], self.thrust_cells[-1]
        return (f"{s}!{cell_ref(r1, c1)}:{cell_ref(r2, c2)} (time) and "
                f"{cell_ref(r3, c3)}:{cell_ref(r4, c4)} (thrust)")

    def cells(self) -> set:
        return set(self.time_cells) | set(self.thrust_cells)


def _num(v) -> float | None:
    return float(v) if is_num(v) else None


def find_curve(ctx, table, m: int) -> "Curve | None":
    """The curve the table's thrust (at index m, a burning row) interpolates, or None."""
    if table.cells["speed"][m][0] != table.sheet:
        return None
    return _find_curve(ctx, table.sheet, _Shim(ctx.program, table, m))


def _find_curve(ctx, sheet: str, table) -> Curve | None:
    """The (time, thrust) table the thrust column interpolates, or None for a sheet on constant
    thrust.

    The ranges the thrust formula reads (through defined names too), and those of the helper
    cells in its own row that it reads (a MATCH column, the two bracketing points), are the
    candidate columns; so are the absolute cells it reads, each extended along its column (or
    row) as far as it holds numbers, for a formula of the team's own over single cells. The time
    column is a strictly increasing one from >= 0; the thrust column the one beside it (same
    rows or columns) with thrusts >= 0, not all 0. A sheet whose thrust formula uses no range and
    no lookup function is a curve sheet only if it reads two or more points of each.

    A thrust column that reads no curve (typed, or a constant thrust where the curve belongs)
    does not hide the curve the rest of the table reads: the formulas of the table's row that
    look something up by the row's time (the impulse delivered, a helper column), then the
    defined names ``CurveTime`` and ``CurveThrust`` of a built sheet, are looked at next.
    A curve's first time is at most 0.5 s."""
    if not table.rows:
        return None
    rep = table.rep.get("thrust") or table.rep.get("speed")
    row = rep[0] if rep else table.rows[len(table.rows) // 2]
    sd = ctx.wb.sheets[sheet]
    in_table = {c for (r, c) in sd.formulas if r == row} | set(table.columns.values())
    th = table.rep.get("thrust")
    if th:
        found = _curve_from(ctx, sheet, table, [(th[1], th[0])], in_table)
        if found is not None:
            return found
    time_col = table.columns.get("time")

    def looks_up_time(text):        # a lookup by this row's time: the curve's own signature
        return bool(_LOOKUP.search(text)) and time_col is not None and any(
            x.sheet == sheet and x.is_cell and not x.row_abs and x.r1 == row and
            x.c1 == time_col for x in formula.refs(ctx.wb, sheet, text))
    others = [(text, row) for (r, c), text in sorted(sd.formulas.items())
              if r == row and (not th or c != table.columns.get("thrust"))
              and looks_up_time(text)]
    found = _curve_from(ctx, sheet, table, others, in_table)
    if found is not None:
        return found
    names = [n for n in ("CURVETIME", "CURVETHRUST") if n in ctx.wb.names]
    if len(names) == 2:
        return _curve_from(ctx, sheet, table, [("=" + ",".join(names), row)], in_table)
    return None


def _curve_from(ctx, sheet: str, table, todo: list, in_table: set) -> Curve | None:
    """The curve the formulas ``todo`` ((text, row) of the table) read, with the helper cells
    of their row; ``in_table``: the time-step table's own columns (never a curve)."""
    wb, ev = ctx.wb, ctx.ev
    lo, hi = table.rows[0] - 1, table.rows[-1]
    time_col = table.columns.get("time")
    todo = list(todo)
    seen: set = set()
    ranges: list = []
    anchors: list = []
    lookup = False
    while todo and len(seen) <= _MAX_HELPERS + len(todo):
        text, row = todo.pop()
        if _LOOKUP.search(text):
            lookup = True
        for ref in formula.refs(wb, sheet, text):
            if ref.sheet == sheet and ref.c1 == ref.c2 and ref.c1 in in_table and \
                    ref.r1 <= hi and ref.r2 >= lo and ref.r2 > ref.r1:
                continue             # a range of the time-step table itself
            if not ref.is_cell:
                ranges.append(ref)
                continue
            local = ref.sheet == sheet and not ref.row_abs and lo <= ref.r1 <= hi
            if local and ref.r1 == row and ref.c1 != time_col and \
                    (ref.r1, ref.c1) not in seen:           # a helper cell of this row
                seen.add((ref.r1, ref.c1))
                src = wb.sheets[sheet].formulas.get((ref.r1, ref.c1))
                if src:
                    todo.append((src, row))
            elif not local:
                anchors.append(ref)
    if not ranges and not anchors:
        return None
    vectors = []       # (sheet, axis, fixed, [(position, value, typed)])

    def vector(s, axis, fixed, a, b):
        sd = wb.sheets.get(s)
        if sd is None or b - a + 1 > CURVE_MAX_POINTS:
            return None
        pts = []
        for pos in range(a, b + 1):
            r, c = (pos, fixed) if axis == "col" else (fixed, pos)
            pts.append((pos, _num(ev.get(s, r, c)), (r, c) not in sd.formulas))
        return (s, axis, fixed, pts)

    def run_of(s, axis, fixed, pos):
        """The run of numbers along ``axis`` through ``pos``."""
        def number(q):
            r, c = (q, fixed) if axis == "col" else (fixed, q)
            return q >= 1 and _num(ev.get(s, r, c)) is not None
        if not number(pos):
            return None
        a = b = pos
        while number(a - 1) and pos - a < CURVE_MAX_POINTS:
            a -= 1
        while number(b + 1) and b - pos < CURVE_MAX_POINTS:
            b += 1
        return a, b

    for ref in ranges[:_MAX_VECTORS]:
        if ref.r2 > ref.r1:
            for c in range(ref.c1, min(ref.c2, ref.c1 + 8) + 1):
                vectors.append(vector(ref.sheet, "col", c, ref.r1, ref.r2))
        else:
            vectors.append(vector(ref.sheet, "row", ref.r1, ref.c1, ref.c2))
    from_cells = not vectors
    if from_cells:
        for ref in list(dict.fromkeys(anchors))[:2 * _MAX_VECTORS]:
            if ref.sheet == sheet and ref.c1 in in_table and lo <= ref.r1 <= hi:
                continue
            for axis, fixed, pos in (("col", ref.c1, ref.r1), ("row", ref.r1, ref.c1)):
                span = run_of(ref.sheet, axis, fixed, pos)
                if span and span[1] - span[0] >= 2:
                    vectors.append(vector(ref.sheet, axis, fixed, *span))
    vectors = [v for v in dict.fromkeys(tuple((v[0], v[1], v[2], tuple(v[3])))
                                        for v in vectors if v)][:_MAX_VECTORS]
    best = None
    for tv in vectors:
        for fv in vectors:
            if fv is tv or fv[:2] != tv[:2] or fv[2] == tv[2]:
                continue
            fmap = {pos: (val, typed) for pos, val, typed in fv[3]}
            pts = [(pos, t, f, typed and fmap[pos][1]) for pos, t, typed in tv[3]
                   if t is not None and pos in fmap and (f := fmap[pos][0]) is not None]
            if len(pts) < 3:
                continue
            times = [p[1] for p in pts]
            thrusts = [p[2] for p in pts]
            # a curve starts at (or near) ignition, its times increasing; a point or two out
            # of order (a typo) is reported, and left out
            drops = [i for i in range(1, len(times)) if times[i] <= max(times[:i])]
            if not 0 <= times[0] <= 0.5 or max(times) > 1000 or len(drops) > 2 or \
                    len(times) - len(drops) < 3:
                continue
            if min(thrusts) < 0 or max(thrusts) <= 0:
                continue
            if from_cells:
                used = {(a.sheet, a.r1, a.c1) for a in anchors}
                rc = (lambda q, ax=tv[1], x=tv[2]: (q, x) if ax == "col" else (x, q))
                n_t = sum((tv[0], *rc(p[0])) in used for p in pts)
                rf = (lambda q, ax=fv[1], x=fv[2]: (q, x) if ax == "col" else (x, q))
                n_f = sum((fv[0], *rf(p[0])) in used for p in pts)
                if not lookup and (n_t < 2 or n_f < 2):
                    continue
            rising = all(b > a for a, b in zip(thrusts, thrusts[1:]))
            typed = sum(p[3] for p in pts)
            score = (not rising, typed, not drops, len(pts), -abs(tv[2] - fv[2]))
            if best is None or score > best[0]:
                best = (score, tv, fv, pts, drops)
    if best is None:
        return None
    _, tv, fv, pts, drops = best

    def cell(v, pos):
        return (v[0], pos, v[2]) if v[1] == "col" else (v[0], v[2], pos)
    problem, at = "", None
    if drops:
        from ..engine.address import cell_ref
        i = drops[0]
        at = cell(tv, pts[i][0])
        problem = (f"the thrust curve's times do not increase: {at[0]}!{cell_ref(at[1], at[2])} "
                   f"is {pts[i][1]:g} s, after {max(p[1] for p in pts[:i]):g} s (MATCH needs "
                   "them in increasing order); the point is left out of the reference")
        pts = [p for k, p in enumerate(pts) if k not in drops]
    return Curve([cell(tv, p[0]) for p in pts], [cell(fv, p[0]) for p in pts],
                 tuple(p[1] for p in pts), tuple(p[2] for p in pts),
                 "cells" if from_cells else "ranges", problem, at)


def curve_mistakes(p, motor, rows):
    """The usual mistakes of a sheet flown on a thrust curve, each the curve scheme with it
    applied (cached for one sheet). The mass mistakes come first: a constant thrust burns the
    propellant in proportion to time too, and a wrong mass column is named by its own."""
    key = ("curve", p, motor, rows)
    if key in _MISTAKES:
        return _MISTAKES[key]
    from .diagnose import Mistake
    out = []
    for mkey, text, kw in (
            ("no_mass_drop", "The mass is never reduced: the propellant should burn in "
             "proportion to the impulse delivered (mass = mo - mp x delivered / total).",
             {"mass": "constant"}),
            ("mass_by_time", "The propellant burns in proportion to time (mo - mp x t / Bt), "
             "not to the impulse delivered.", {"mass": "time"}),
            ("mass_at_burnout", "The mass drops from mo to mo - mp at burnout: with a curve "
             "the propellant burns in proportion to the impulse delivered.",
             {"mass": "burnout"}),
            ("constant_thrust", "The thrust is constant (the curve's average, impulse / burn "
             "time): it should interpolate the thrust curve between the two points around t.",
             {"thrust": "average"}),
            ("thrust_not_interpolated", "The thrust is the curve point at or before t, not "
             "interpolated between the two points around it.", {"thrust": "step"}),
            ("drag_sign", "The drag has the wrong sign: it pushes the rocket up "
             "(drag = +1/2 Cd rho A V^2).", {"drag_sign": +1.0}),
            ("no_drag", "The drag is left out.", {"drag_sign": 0.0}),
            ("no_pad_hold", "The rocket is not held on the pad: the net force must be 0 until "
             "the thrust exceeds the weight (height 0 and thrust <= mass x g).",
             {"pad_hold": False})):
        try:
            out.append(Mistake(mkey, text, curve_numerical(p, motor, rows, **kw)))
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            pass
    try:
        out.append(Mistake("diameter_as_radius", "The diameter is used as the radius: the "
                           "area is 4 times too large.",
                           curve_numerical(p.replace(diameter_m=2 * p.diameter_m), motor,
                                           rows)))
    except (InvalidInputs, NoSolution, ValueError):
        pass
    _MISTAKES.clear()
    _MISTAKES[key] = out
    return out


_MISTAKES: dict = {}


