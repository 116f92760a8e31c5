"""The inputs of a time-step table, by what the table does with them.

Each input has a **role** (launch mass, propellant, burnout mass, impulse or thrust, burn
time, Cd, rho, area or diameter, g, Δt). The roles are read off the table's program, from
the row's cells inwards:

* Δt is what the speed and height increments multiply by;
* the thrust is the value the thrust cell takes while the engine burns, the burn time what it
  compares the time with; the launch and burnout masses are the values of the mass (or what
  the acceleration divides by) in a burning and a coasting row; g is what the weight
  multiplies the mass by; Cd, rho and the area are the factors of the drag beside V²;
* a cell that computes one of these (a launch mass = rest + payload, mb = mo - mp, an area
  from a diameter, T = I / Bt, k = 1/2 rho Cd A, a conversion from grams) is followed to the
  typed numbers it reads, each with its own role and unit;
* what the program leaves open, labels in any language (:mod:`.vocabulary`) and plausible
  values decide, and the report says so.

Each role's value is the typed number in SI (its unit from the conversion the sheet applies).
The behavioural checks (:mod:`.behaviour`) then confirm the roles: the table run again on
other inputs, substituted into these cells, must follow the reference.
"""

from __future__ import annotations

from . import trees as T
from .derive import Decompose, Role, Roles, _num, label_of, plausible_g
from .massroles import MassRoles


class RoleFinder(MassRoles, Decompose):
    """The roles of one table's inputs (see the module docstring)."""

    def __init__(self, program, table):
        self.p, self.t = program, table
        self.table_cells = table.all_cells()
        self.roles = Roles()

    # -- following a computed cell to the numbers it reads ---------------------------

    def _outside(self, x) -> bool:
        return x not in self.table_cells

    def find(self, burn: int | None, coast: int | None) -> Roles:
        """The roles, from a burning row ``burn`` and a coasting row ``coast`` of the table."""
        t, p = self.t, self.p
        for x in t.dt_cells[:1]:        # a second: the coast's own step, a stated variant
            self.assign("dt", x)
        for i in (burn, coast):
            if i is None:
                continue
            self._thrust_slot(i, burning=i == burn)
            self._mass_slot(i, "m0" if i == burn else "mb")
            self._drag_slot(i)
            self._rho_slot(i)
            self._g_slot(i)
        if not t.dt_cells:
            self._dt_literal()
        f = self.roles.found
        m0 = {r.cell for r in f.get("m0", ())}
        mb_cells = {r.cell for r in f.get("mb", ())} | {r.cell for r in f.get("mb_part", ())}
        d = self.roles.derived
        if (f.get("mb") or f.get("mb_part")) and (mb_cells <= m0 or d.get("mb") == d.get("m0")
                                                  and d.get("mb") is not None):
            f.pop("mb", None)           # the coasting rows use the launch mass: not reduced
            f.pop("mb_part", None)
            if d.get("mb") is not None and d.get("mb") == d.get("m0"):
                d.pop("mb")
            self.roles.notes.append(("mass_not_reduced", None))
        return self.roles

    def _row(self, key, i):
        col = self.t.cells.get(key)
        return col[i] if col and 0 <= i < len(col) else None

    def _row_tree(self, key, i):
        """The formula tree of column ``key``'s cell in row ``i``; None for no formula."""
        x = self._row(key, i)
        return self.p.tree(x) if x is not None and self.p.is_formula(x) else None

    def _thrust_slot(self, i, burning: bool, x=None) -> None:
        """The thrust and burn time from row ``i``'s thrust cell (``x``, else the thrust
        column's)."""
        x = x if x is not None else self._row("thrust", i)
        if x is None or not self.p.is_formula(x):
            return
        tree = self.p.tree(x)
        parts = T.if_parts(tree)
        tcell = self._row("time", i)
        # the time as the cell, or as what it computes (IF(n*dt <= Bt): n and dt)
        timely = {tcell} | (set(self.p.reads(tcell)) if tcell is not None and
                            self.p.is_formula(tcell) else set())
        if parts is not None:
            cond, then, other = parts
            # a cell the next row's thrust does not read moves with the row: a column (an
            # impulse left, IF(I_left > 0, ...)), not the burn time
            after = self._row_tree("thrust", i + 1)
            fixed = set(T.cells(after)) if after is not None else None
            # a condition on another column of the row (impulse left > T dt / 2) is no
            # cut-off in time: its numbers are the thrust's, not a burn time
            other_row = fixed is not None and any(
                y not in timely and y not in fixed for y in T.cells(cond))
            for y in [] if other_row else T.cells(cond):
                if y not in timely and self._outside(y) and y not in self.t.dt_cells:
                    self.assign("burn_time", y)
            lits = [v for v in T.numbers(cond) if v > 0.05 and v not in (1000.0,)]
            if not any(y not in timely and self._outside(y) for y in T.cells(cond)) and lits:
                self.assign("burn_time", lits[0])
            value = other if then == ("num", 0.0) else then
            if T.is_cell(value):
                if self._outside(T.cell_of(value)):
                    self.assign("thrust", T.cell_of(value))
            elif not self._thrust(None, value, 1.0, "", 0):
                for y in T.cells(value):
                    if self._outside(y) and y not in self.t.dt_cells and \
                            (fixed is None or y in fixed):
                        self.assign("thrust", y)
            return
        if burning:
            v = _num(self.p.value(x))
            for y in self._value_source(x, v):
                self.assign("thrust", y)

    def _value_source(self, x, v) -> list:
        """The cells outside the table that the formula x reads (directly, or through a
        lookup's range) holding x's own value ``v``: where a looked-up value comes from."""
        if v is None:
            return []
        out = []
        for y in self.p.reads(x):
            if self._outside(y) and _num(self.p.value(y)) is not None and \
                    abs(_num(self.p.value(y)) - v) <= 1e-12 * max(1.0, abs(v)):
                out.append(y)
        return out[:1]

    def _rho_slot(self, i) -> None:
        """Figure 31's density column: rho0 x EXP(-y / H)."""
        x = self._row("rho", i)
        if x is None or not self.p.is_formula(x):
            return
        tree = self.p.tree(x)
        num, _ = T.factors(tree)
        for f in num:
            if T.is_cell(f) and self._outside(T.cell_of(f)):
                self.assign("rho", T.cell_of(f))
            elif f[0] == "fn" and f[1] == "EXP" and f[2]:
                _, den = T.factors(f[2][0])
                for d in den:
                    if T.is_cell(d) and self._outside(T.cell_of(d)):
                        self.assign("scale_height", T.cell_of(d))
                    elif d[0] == "num":
                        self.assign("scale_height", float(d[1]))

    def _drag_slot(self, i) -> None:
        x = self._row("drag", i)
        if x is None or not self.p.is_formula(x):
            term = self._inline_drag(i) if x is None else None
            if term is None:
                return
            num, den = T.factors(term)
        else:
            num, den = T.factors(self.p.tree(x))
        for f in num:
            if T.is_cell(f) and self._outside(T.cell_of(f)) and \
                    not self._squares_speed(T.cell_of(f)):
                self.assign("drag_factor", T.cell_of(f))
            elif f[0] == "num" and abs(f[1]) not in (0.5, 1.0, 2.0):
                self.assign("drag_factor", float(f[1]))
        for f in den:
            if T.is_cell(f) and self._outside(T.cell_of(f)):
                self.assign("drag_divisor", T.cell_of(f))

    def _squares_speed(self, y) -> bool:
        """Whether y is a V^2 helper cell (=N3^2 of the speed column): no input."""
        tree = self.p.tree(y) if self.p.is_formula(y) else None
        speed = set(self.t.column("speed"))
        return tree is not None and any(T.squares(tree, v) for v in T.cells(tree)
                                        if v in speed)

    def _g_slot(self, i) -> None:
        """g: what the weight multiplies the mass by, in the net force or a weight cell."""
        x = self._row("net", i)
        if x is None or not self.p.is_formula(x):
            self._g_inline(i)
            return
        from .columns import sum_branch
        for sign, term in T.terms(sum_branch(self.p.tree(x))):
            if T.is_cell(term):
                y = T.cell_of(term)
                if self._outside(y) and self.p.is_formula(y):
                    self.assign("weight", y)
                elif not self._outside(y) and self.p.is_formula(y) and \
                        y not in (self._row(k, i) for k in ("thrust", "drag", "mass")):
                    wt = self.p.tree(y)                        # a weight column
                    for z in T.cells(wt):
                        if self._outside(z) and plausible_g(self.p.value(z)):
                            self.assign("g", z)
                continue
            num, _ = T.factors(term)
            for f in num:
                if T.is_cell(f) and self._outside(T.cell_of(f)):
                    v = _num(self.p.value(T.cell_of(f)))
                    if plausible_g(v):
                        self.assign("g", T.cell_of(f))
                elif f[0] == "num" and plausible_g(f[1]):
                    self.assign("g", float(f[1]))
        acc = self._row("acc", i)
        if "g" not in self.roles.found and acc is not None and self.p.is_formula(acc):
            for f in T.numbers(self.p.tree(acc)):
                if plausible_g(f):
                    self.assign("g", float(f))

    def _g_inline(self, i) -> None:
        """g in an acceleration written in one formula, (T - D)/m - g or (T - D - m g)/m:
        the number outside the table that a term holds, or multiplies the mass by, with a
        value g may have."""
        from .columns import inline_forces
        if self._row("acc", i) is not None:
            tree = self._row_tree("acc", i)
            if tree is None or not inline_forces(tree):
                return
        else:                                    # V + dt (T - D - m g)/m: the speed's own
            tree = self._row_tree("speed", i)
            if tree is None or self._row("mass", i) is None:
                return
        for y in T.cells(tree):
            if self._outside(y) and plausible_g(self.p.value(y)):
                self.assign("g", y)
                return

    def _inline_drag(self, i):
        """The drag term of an acceleration written in one formula (k V_prev^2), or None."""
        tree = self._row_tree("acc", i)
        if tree is None:
            return None
        from .columns import inline_forces
        speed = self.t.cells.get("speed") or []
        prev = speed[i - 1] if 0 < i < len(speed) else None
        for term in inline_forces(tree):
            if prev is not None and T.squares(term, prev):
                return term
        return None

    def _dt_literal(self) -> None:
        """A step typed in the increments (0.05 in V + a*0.05)."""
        i = self.t.blocks[0][2] if self.t.blocks else 1
        x = self.t.cells["speed"][i]
        tree = self.p.tree(x)
        for v in T.numbers(tree) if tree is not None else ():
            if 0 < v < 1:
                self.assign("dt", v)
                return
