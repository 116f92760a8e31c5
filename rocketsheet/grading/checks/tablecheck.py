"""A table's columns against the reference: row by row, the root cause first (its result
cells: :mod:`.tableresults`).

Mixed into :class:`.tablepart.TablePart`. Every column is compared up to the first row past
apogee (the paper keeps the drag's sign after apogee; a team that turns it is not wrong about
the apogee). The first wrong column in dependency order is the root cause; the columns that
read it are summarised under it. A column that does not compute its values (typed numbers,
links to typed numbers) is named so, whatever it holds.
"""

from __future__ import annotations

from ...engine.address import cell_name, cell_ref
from ...engine.values import XlErr
from .. import diagnose as M
from .. import trees as T
from ..behaviour import COMPUTED_COLUMNS
from ..context import link
from ..report import fmt, is_num
from ..roles import label_of
from .tablerows import _coasting, previous_row_read, skipped_row, typed_unit_factor

#: the row-0 cells a team may leave blank or type
ROW0_FREE = ("thrust", "drag", "net", "acc", "mass", "time", "speed", "height", "alt", "rho")
#: columns a table must have
REQUIRED = ("time", "speed", "height", "alt")


class Columns:
    """Column and summary checks of a table part."""

    def compare(self, key, ref, limit):
        """(row indices up to ``limit`` where the column differs from ``ref``, values)."""
        memo = self.__dict__.setdefault("_compared", {})
        mk = (key, id(ref), limit)
        hit = memo.get(mk)
        if hit is not None and hit[0] is ref:
            return list(hit[1]), hit[2]
        attr = self.attr(key)
        expected = getattr(ref, attr)
        vals = self.values(key)
        cells = self.cells_by_row(key)
        tol = self.ctx.tol
        head = vals[:limit][:len(expected)]
        bad = []
        free = key == "drag" and self.drag_subtracted()
        for i, v in enumerate(head):
            if i < len(cells) and cells[i] is None:
                continue                 # a block without this column (no thrust coasting)
            e = float(expected[i])
            if i == 0 and key in ROW0_FREE and (v is None or (is_num(v) and (
                    tol.close(v, e) or v == 0))):
                continue
            if i < self.off:
                continue
            if tol.close(v, e) or (free and is_num(v) and tol.close(-v, e)):
                continue
            bad.append(i)
        memo[mk] = (ref, list(bad), vals)
        return bad, vals

    def cells_by_row(self, key) -> list:
        """The column's cells aligned with the reference's rows (as values() aligns)."""
        cells = self.t.column(key)
        off = self.off
        return [None] * off + list(cells) if off >= 0 else list(cells[-off:])

    def drag_subtracted(self) -> bool:
        """Whether the net force subtracts the drag column (a drag kept as a positive
        magnitude is then right), or adds it (then its sign must be the reference's)."""
        t = self.t
        for m in [b[2] for b in t.blocks] or [t.n // 2]:
            net, drag = t.column("net")[m], t.column("drag")[m]
            if drag is None:
                continue
            if net is None:           # no net-force cell: the sum the drag is a term of
                where = t.column("acc")[m] or t.column("speed")[m]
                tree = self.program.tree(where) if where is not None else None
                for n in T.nodes(tree, lambda n: n[0] in ("op", "chain")) if tree else ():
                    for sign, term in T.terms(n):
                        if T.is_cell(term) and T.cell_of(term) == drag:
                            return sign < 0
                continue
            tree = self.program.tree(net)
            for sign, term in T.terms(tree) if tree is not None else ():
                if drag in T.cells(term):
                    return sign < 0
        return self.kind == "web"

    def attr(self, key):
        return next(a for k, a, *_ in self.columns if k == key)

    def compare_columns(self, ref, limit) -> dict:
        out = {}
        for key, attr, unit, label in self.columns:
            cells = self.t.cells.get(key)
            if not cells or not any(x is not None for x in cells):
                continue
            bad, vals = self.compare(key, ref, limit)
            out[key] = (bad, vals, attr, unit, label)
        return out

    def depends(self, key, on) -> bool:
        """Does column ``key`` read column ``on`` (in a representative row), directly or
        through the row's other cells (helper columns included)?"""
        t = self.t
        # a row of the first block of several rows (not a seed row's block of its own)
        m = next((b[2] for b in t.blocks if b[1] > b[0]), t.n // 2)
        targets = {c[i] for c in [t.cells.get(on) or []] for i in (m, m - 1)
                   if 0 <= i < len(c) and c[i] is not None}
        col = t.cells.get(key) or []
        start = col[m] if m < len(col) else None
        if start is None or not targets:
            return False
        from ..chains import orientation
        axis = 1 if orientation([x for x in t.column("speed") if x]) == "column" else 2
        seen, todo = {start}, [start]
        while todo:
            x = todo.pop()
            if not self.program.is_formula(x):
                continue
            for y in self.program.reads(x):
                if y in targets and y != start:
                    return True
                if y in seen or abs(y[axis] - start[axis]) > 1:
                    continue             # the row and the one before only
                seen.add(y)
                todo.append(y)
        return False

    def column_checks(self, results, ref, p, rows, limit, roots):
        order = [k for k, *_ in self.columns]
        failing = sorted((b[0], order.index(k), k) for k, (b, *_) in results.items() if b)
        first_root = None
        done = {}
        for _, _, key in failing:
            bad, vals, attr, unit, label = results[key]
            down = bool(roots or (first_root is not None and self.depends(key, first_root[0])))
            c = self.column_failure(key, bad, vals, attr, unit, label, ref, p, rows,
                                    diagnose=not down)
            done[key] = c
            if down:
                link(roots[0] if roots else first_root[1], c,
                     f"{label} ({len(bad)} row{'s' if len(bad) > 1 else ''})")
            elif first_root is None:
                first_root = (key, c)
        for key, attr, unit, label in self.columns:
            if key in done:
                continue
            if key in results:
                n = min(limit, self.t.n)
                self.add(key, f"{self.title}: {label} column", self.t.sheet,
                         self.t.where(key).split("!")[-1],
                         None, None, True, f"{label} column: all {n} rows match" + (
                             f" (scheme: {self.scheme_name})" if self.scheme_name else ""))
            elif key in REQUIRED:
                self.add(key, f"{self.title}: {label} column", self.t.sheet, None, None, None,
                         False, f"no {label.lower()} column found in the table at "
                         f"{cell_name(*self.t.cells['speed'][0])}: looked for the cells of "
                         "each row " + _what(key) + ".")
        for key, attr, unit, label in self.columns:
            if key not in self.checks:
                self.checks[key] = self.ctx.follow(self.part, self.title, f"{label} column",
                                                   self.checks.get("speed"),
                                                   self.weights.get(key, 1.0),
                                                   f"{label.lower()} column")
        return first_root

    def column_failure(self, key, bad, vals, attr, unit, label, ref, p, rows, diagnose=True):
        t, ctx, prog = self.t, self.ctx, self.program
        i = bad[0]
        cell = t.column(key)[i - self.off] if i - self.off < t.n else None
        where = cell_name(*cell) if cell else t.sheet
        short = where.split("!")[-1]
        expected = getattr(ref, attr)
        e = float(expected[i]) if i < len(expected) else None
        v = vals[i]
        tsec = float(ref.time_s[i]) if i < len(ref.time_s) else None
        if t.n < 3:
            head = (f"{label} column: not programmed ({t.n} row{'' if t.n == 1 else 's'} of the "
                    f"table found); first at {where} (t = {fmt(tsec)} s)")
        else:
            head = (f"{label} column: {len(bad)} of {min(len(vals), rows)} rows differ; first at "
                    f"{where} (t = {fmt(tsec)} s)")
        diag = None
        if cell is None or (not prog.is_formula(cell) and prog.value(cell) is None):
            diag = f"{short} is empty"
        elif not prog.is_formula(cell):
            diag = f"{short} is a typed number ({fmt(v)}), not a formula: hard-coded"
        else:
            j = i - self.off
            diag = skipped_row(t, prog, key, j, ref) or self.odd_formula(key, j) or \
                (None if self.scheme_name else previous_row_read(t, prog, key, j))
        if isinstance(v, XlErr):
            diag = (diag + "; " if diag else "") + f"{short} is {v}{ctx.error_reason(v, where)}"
        if diag is None and key == "time" and i > 0 and is_num(v) and is_num(vals[i - 1]):
            lit = self.typed_step(cell)
            diag = (f"the time column steps by a typed {fmt(lit)} instead of referring to Δt "
                    f"({fmt(p.dt_s)} s)" + ((" in the coast rows" if _coasting(ref, i) else
                                             " from this row on") if i > 3 else "")
                    if lit is not None else
                    f"the time step is not uniform: {where} is {fmt(v - vals[i - 1])} s after "
                    f"the row above; Δt is {fmt(p.dt_s)} s")
        if diag is None and diagnose:
            diag = _factor(vals, expected, unit, bad)
        if diag is None and diagnose and key == "drag" and is_num(v) and e and \
                ctx.tol.close(-v, e):
            # the first wrong row reads right speeds: its drag alone has the wrong sign;
            # row by row, each drag against -k V^2 of the table's own previous speed
            k = p.drag_constant_kg_per_m
            speeds = self.values("speed")
            burn = getattr(ref, "thrust_n", None)
            flipped, right = [], []
            for j in bad:
                d_, sp = (vals[j] if j < len(vals) else None), (speeds[j - 1] if j else None)
                if not (is_num(d_) and is_num(sp)) or j >= len(expected):
                    continue
                if ctx.tol.close(d_, k * sp * sp):
                    flipped.append(j)
                elif ctx.tol.close(d_, -k * sp * sp):
                    right.append(j)
            only_burn = burn is not None and flipped and all(
                float(burn[j]) > 0 for j in flipped) and not right
            diag = (f"The drag has the wrong sign from {short} on"
                    + (" (in the burn table)" if only_burn and len(flipped) < len(bad) else "")
                    + ": +1/2 Cd rho A V^2 pushes the rocket up; drag must point down, "
                      "-1/2 Cd rho A V^2")
        if diag is None and diagnose and key == "mass":
            diag = _mass_floor(vals, expected, bad)
        if diag is None and diagnose and key == "thrust":
            diag = self.thrust_cutoff(vals, ref, p)
        if diag is None and diagnose:
            diag = self.structural_mistake(key, i - self.off) or typed_unit_factor(prog, cell)
        if diag is None and diagnose:
            m = M.match_mistake(vals, expected, self.mistakes(p, rows), attr, ctx.tol)
            if m is not None:
                diag = m.text
        msg = f"{head}: {fmt(v)}, expected {fmt(e, unit)}." + (
            f" {diag}." if diag and not diag.endswith(".") else f" {diag}" if diag else "")
        hint = diag.split(": ", 1)[-1] if diag and (" in feet: " in diag or " in mph: " in diag) \
            else diag
        smsg = f"{head}: {fmt(v)}." + (f" {hint}." if hint and not hint.endswith(".")
                                       else f" {hint}" if hint else "")
        name = f"{self.title}: {label} column"
        if key == "time" and diag and "not uniform" in diag:
            name = f"{self.title}: uniform time step"
        return self.add(key, name, cell[0] if cell else t.sheet,
                        short if cell else None, e, v, False, msg, diagnosis=diag,
                        student_message=smsg)

    def odd_formula(self, key, i):
        """A cell whose formula differs from the rows above and below it."""
        prog = self.program
        col = self.t.column(key)
        x = col[i] if 0 <= i < len(col) else None
        if x is None:
            return None
        sid = prog.shape_id(x)
        nbs = [col[j] for j in (i - 1, i + 1, i - 2, i + 2) if 0 <= j < len(col) and col[j]]
        same = [y for y in nbs if prog.shape_id(y) == sid]
        other = [y for y in nbs if prog.is_formula(y) and prog.shape_id(y) != sid]
        above = any(y in other for y in col[max(0, i - 2):i])
        below = any(y in other for y in col[i + 1:i + 3])
        if len(other) >= 2 and not same and above and below and \
                prog.shape_id(other[0]) == prog.shape_id(other[1]):
            from ..formula import shifted
            y = other[0]
            want = shifted(prog.formula(y), y[1], y[2], x[1], x[2])
            return (f"{cell_name(*x).split('!')[1]}'s formula differs from the rows above and "
                    f"below it ({prog.formula(x)} instead of {want})")
        return None

    def thrust_cutoff(self, vals, ref, p):
        """A thrust that stops at another time than the burn time: the time its IF compares
        with, and the typed input that holds it (the delay time, say)."""
        thrust = list(getattr(ref, "thrust_n", []))
        times = list(ref.time_s)
        on = [times[j] for j, v in enumerate(vals[:len(thrust)]) if is_num(v) and v > 0]
        ref_on = [times[j] for j, v in enumerate(thrust) if v > 0]
        if not on or not ref_on or abs(on[-1] - ref_on[-1]) < p.dt_s / 2:
            return None
        stop = on[-1]
        text = (f"The thrust stays on until t = {fmt(stop)} s, while the engine burns "
                f"{fmt(p.burn_time_s)} s" if stop > ref_on[-1] else
                f"The thrust stops after t = {fmt(stop)} s, while the engine burns "
                f"{fmt(p.burn_time_s)} s")
        prog, mine = self.program, self.t.all_cells()
        for x in self.t.column("thrust")[1:4]:
            tree = prog.tree(x) if x is not None and prog.is_formula(x) else None
            if tree is None:
                continue
            compared = [y for n in T.nodes(tree, _compares)    # IF(t <= X, T, 0), (t <= X) T
                        for y in T.cells(n)]
            for y in compared:
                v = prog.value(y)
                if y in mine or not is_num(v) or abs(float(v) - p.burn_time_s) < 1e-9:
                    continue
                if abs(float(v) - stop) <= p.dt_s * 1.01:
                    lab = label_of(prog, y)
                    return (f"{text}: its formula compares the time with {cell_name(*y)} "
                            f"({lab + ', ' if lab else ''}{fmt(float(v))}) instead of the burn "
                            f"time")
            break
        return text

    def typed_step(self, first_wrong=None):
        """A number typed in the time column's step instead of Δt: in its first rows, or in
        the first wrong one (a coast table that steps by a typed 0.1)."""
        col = [x for x in self.t.column("time") if x is not None]
        for x in ([first_wrong] if first_wrong is not None else []) + col[1:4]:
            tree = self.program.tree(x)
            if tree is None:
                continue
            if any(not y in self.t.all_cells() for y in T.cells(tree)):
                return None
            nums = [v for v in T.numbers(tree) if v not in (0.0, 1.0)]
            if nums:
                return nums[0]
        return None

    def structural_mistake(self, key, i):
        """Mistakes the cells themselves show: a relative reference to an input that moves
        down the rows, a number typed where the other rows refer to Δt."""
        prog, t = self.program, self.t
        col = t.column(key)
        x = col[i] if 0 <= i < len(col) else None
        if x is None or not prog.is_formula(x):
            return None
        mine = t.all_cells()
        outside = [y for y in T.cells(prog.tree(x)) if y not in mine]
        for j in (i - 1, i - 2):
            y = col[j] if 0 <= j < len(col) else None
            if y is None or not prog.is_formula(y):
                continue
            before = [z for z in T.cells(prog.tree(y)) if z not in mine]
            moved = [(a, b) for a, b in zip(before, outside) if a != b and a[0] == b[0]
                     and (b[1] - a[1], b[2] - a[2]) == (x[1] - y[1], x[2] - y[2])
                     and not prog.is_formula(a)]           # an input, not a helper column
            if moved and len(before) == len(outside):
                a, b = moved[0]
                if prog.value(a) == 0 and prog.value(b) == 0:
                    head = _header(prog, a)
                    what = "drag" if "drag" in head.lower() or "luftwid" in head.lower() \
                        else "a term"
                    return (f"{cell_name(*x).split('!')[1]} reads {cell_name(*b)}, a column of "
                            f"typed zeros{' (' + head + ')' if head else ''}: the {what} is "
                            "left out (0 in every row, not computed)")
                if (a[1], b[1]) == (y[1], x[1]):   # each row its own row's typed number
                    return (f"{cell_name(*x).split('!')[1]} reads {cell_name(*b)}, a column of "
                            f"typed numbers: the {COMPUTED_COLUMNS.get(key, key)} is pasted or "
                            "typed, not computed from the table's own columns")
                lab = label_of(prog, a) or cell_name(*a)
                short = cell_name(*a).split("!")[1]
                return (f"{cell_name(*x).split('!')[1]} reads {cell_name(*b)} where the row "
                        f"above reads {short} ({lab}): the formula refers to the input with a "
                        f"relative reference, so filled down it moves off the input; use the "
                        f"absolute reference ${short[0]}${short[1:]}" if short[:1].isalpha()
                        else "")
            break
        if key in ("speed", "height", "alt", "time") and t.dt_cells and \
                t.dt_cells[0] not in T.cells(prog.tree(x)):
            lits = [v for v in T.numbers(prog.tree(x)) if 0 < v < 1 and v != 0.5]
            if lits:
                dt = prog.value(t.dt_cells[0])
                row = i + self.off
                ref_thrust = getattr(self.ref, "thrust_n", [])
                phase = "coast " if row < len(ref_thrust) and ref_thrust[row] == 0 else ""
                return (f"the {phase}rows' {key} formulas multiply by a typed {fmt(lits[0])} "
                        f"instead of the time step cell ({cell_name(*t.dt_cells[0])} = {fmt(dt)} s)"
                        + (" in the coast table" if phase else ""))
        return None

    def programmed_check(self) -> None:
        """The table computes its rows: formulas, not typed numbers or links to them."""
        t, prog = self.t, self.program
        typed, n = [], 0
        for key in ("thrust", "mass", "drag", "net", "acc", "speed", "height", "alt", "rho"):
            for i, x in enumerate(t.column(key)):
                if x is None or i == 0:
                    continue
                n += 1
                if not prog.is_formula(x) and is_num(prog.value(x)) and key in (
                        "speed", "height", "alt", "acc", "net"):
                    typed.append(x)
        if typed:
            x = typed[0]
            self.add("formulas", f"{self.title}: hard-coded table cells", x[0],
                     cell_ref(x[1], x[2]), "formula", prog.value(x), False,
                     f"{len(typed)} cells of the table hold typed numbers (pasted values), "
                     f"not formulas (first {cell_name(*x)}): hard-coded.",
                     diagnosis="hard-coded")
        else:
            note = ""
            tcol = [x for x in t.column("time") if x is not None]
            if tcol and not any(prog.is_formula(x) for x in tcol[1:]):
                note = " (the time column holds n x Δt as entered values, a fill series: accepted)"
                self.rep.notes.append(f"{self.title}: the time column holds n x Δt as entered "
                                      "values (a fill series); accepted.")
            self.add("formulas", f"{self.title}: formulas in the table", t.sheet, None, None,
                     None, True, "every computed table cell is a formula" + note)

    def reaches_apogee(self, full) -> None:
        t = self.t
        speeds = self.values("speed")
        need = full.first_negative_row + 1 if full.first_negative_row >= 0 else None
        if not any(is_num(v) for v in speeds):
            self.add("reaches_apogee", f"{self.title}: table reaches apogee", t.sheet, None,
                     None, None, False, "the table has no speeds: not programmed yet.")
            return
        last = t.column("speed")[-1]
        at = cell_name(*last)
        rows = t.n + self.off
        if need is None or rows >= need:
            self.add("reaches_apogee", f"{self.title}: table reaches apogee", t.sheet, None,
                     None, None, True, f"the table has the {need or rows} rows the reference "
                     "flight needs to reach apogee")
            return
        more = (f"; it needs {need} rows (the reference apogee is {fmt(full.apogee_m, 'm')} at "
                f"{fmt(full.apogee_time_s, 's')})")
        sign = "" if any(is_num(v) and v < 0 for v in speeds) else \
            " (the speed never turns negative)"
        self.add("reaches_apogee", f"{self.title}: table reaches apogee", last[0],
                 cell_ref(last[1], last[2]), "a negative speed", speeds[-1], False,
                 f"the table is too short: it ends at {at} (row {rows}) before apogee{sign}"
                 f"{more}: extend the table.", student_message=f"the table is too short: it "
                 f"ends at {at} before apogee{sign}: extend the table.",
                 diagnosis="table too short")


def _what(key) -> str:
    return {"time": "that hold its time (previous + Δt, n x Δt, or typed)",
            "speed": "whose speed adds acceleration x Δt to the row above",
            "height": "whose height adds speed x Δt to the row above",
            "alt": "whose altitude adds speed x Δt (+ 1/2 a Δt²) to the row above"}.get(
        key, "that compute it")


def _compares(n) -> bool:
    return n[0] == "op" and n[1] in ("<", "<=", ">", ">=", "=")


def _factor(vals, expected, unit, bad):
    """A column that is the reference times a unit factor (feet, mph) at every wrong row."""
    ratios = [vals[i] / float(expected[i]) for i in bad if i < len(expected) and is_num(vals[i])
              and abs(float(expected[i])) > 1e-9]
    if len(ratios) < 3:
        return None
    for factor, text in ((3.28084, "the column holds feet, not metres"),
                         (2.23694, "the column holds mph, not m/s"),
                         (-1.0, "the sign is reversed")):
        if all(abs(r / factor - 1) < 1e-4 for r in ratios):
            if factor > 0 and unit not in ("m", "m/s"):
                continue
            return f"{fmt(vals[bad[0]])} is {fmt(float(expected[bad[0]]), unit)} in " \
                f"{'feet' if factor > 3 else 'mph'}: {text}" if factor > 0 else text.capitalize()
    return None


__all__ = ["Columns", "ROW0_FREE"]


def _header(prog, cell, up: int = 40) -> str:
    """The text heading a column: the first text cell above ``cell``."""
    sheet, r, c = cell
    for rr in range(r - 1, max(0, r - up), -1):
        v = prog.constant((sheet, rr, c))
        if isinstance(v, str) and v.strip():
            return v.strip()
    return ""


def time_factor(vals, dt) -> float:
    """Seconds per unit of a time column: 1, or 0.001 for a column in ms, or 86400 for one
    kept as Excel's time serial (days, shown as ss.00), by its first step against Δt."""
    nums = [v for v in vals[:3] if is_num(v)]
    if not dt or len(nums) < 2:
        return 1.0
    for f in (0.001, 86400.0):
        if abs((nums[1] - nums[0]) * f / dt - 1) < 1e-6:
            return f
    return 1.0


def _mass_floor(vals, expected, bad):
    """A mass that falls on after burnout and levels off below the burnout mass (a floor at
    the dry rocket's mass, or at m0 less the casing): its floor named against m0 - mp."""
    last = [float(v) for v in vals[bad[-1]:] if is_num(v)] if bad else []
    want = float(expected[-1]) if bad and len(expected) else None   # the burnout mass
    if len(last) < 3 or want is None or len(set(last[-3:])) != 1:
        return None
    floor = last[-1]
    if not 0 < floor < want * (1 - 1e-6) or any(float(vals[i]) >= want for i in bad[-3:]
                                                if is_num(vals[i])):
        return None
    return (f"The mass keeps falling after burnout down to {fmt(floor, 'kg')}: its floor is "
            f"below the burnout mass m0 - mp = {fmt(want, 'kg')} (what is left when the "
            "propellant has burnt; the casing stays aboard)")
