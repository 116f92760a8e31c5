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

import math
from dataclasses import dataclass, field

from . import trees as T
from .locate import normalise
from .vocabulary import names

Cell = tuple

#: unit conversions a formula may apply to a typed number: factor -> unit of the number
CONVERSIONS = {1000.0: "1/1000", 100.0: "1/100", 3.28084: "ft", 3.2808399: "ft",
               0.3048: "ft", 2.20462: "lb", 0.453592: "lb", 0.45359237: "lb",
               39.3701: "in", 0.0254: "in"}


@dataclass
class Role:
    """One input of the table: the typed number and what it is."""

    key: str
    cell: Cell | None            #: None: typed inside a formula
    raw: float                   #: the number as typed
    factor: float = 1.0          #: SI per unit of the typed number (0.001: grams)
    unit: str = ""               #: its unit when not SI ("g", "cm", "ms", "ft")
    how: str = "structure"       #: "structure", "label", "literal", "tie-break"
    label: str = ""

    @property
    def si(self) -> float:
        return self.raw * self.factor


@dataclass
class Roles:
    """The inputs of one table by role (a role may have several cells: rest + payload)."""

    found: dict = field(default_factory=dict)        #: key -> [Role]
    problems: list = field(default_factory=list)     #: (Role, message)
    notes: list = field(default_factory=list)
    #: key -> the formula cell that computes a parameter from the inputs (a launch mass,
    #: a burnout mass, an area, a thrust): checked on its own
    derived: dict = field(default_factory=dict)

    def add(self, role: Role) -> None:
        lst = self.found.setdefault(role.key, [])
        if role.cell is None and any(r.cell is None and r.raw == role.raw for r in lst):
            return
        if role.cell is None or all(r.cell != role.cell for r in lst):
            lst.append(role)

    def value(self, key):
        lst = self.found.get(key)
        if not lst:
            return None
        return sum(r.si for r in lst)

    def cells(self) -> dict:
        """cell -> Role of every typed input cell."""
        return {r.cell: r for lst in self.found.values() for r in lst if r.cell is not None}

    def first(self, key):
        lst = self.found.get(key)
        return lst[0] if lst else None


def label_of(program, cell) -> str:
    """The label text beside a cell: left of it, else above it."""
    sheet, r, c = cell
    for dr, dc in ((0, -1), (-1, 0), (0, -2)):
        v = program.constant((sheet, r + dr, c + dc))
        if isinstance(v, str) and v.strip():
            return v.strip()
    return ""


def _num(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and \
        math.isfinite(v) else None


class RoleFinder:
    """The roles of one table's inputs (see the module docstring)."""

    def __init__(self, program, table):
        self.p, self.t = program, table
        self.table_cells = table.all_cells()
        self.roles = Roles()

    # -- following a computed cell to the numbers it reads ---------------------------

    def _outside(self, x) -> bool:
        return x not in self.table_cells

    def assign(self, key: str, x, factor: float = 1.0, unit: str = "", depth: int = 0) -> None:
        """Role ``key`` for cell (or literal) ``x``; a formula cell is followed inwards."""
        p = self.p
        if depth > 6 or x is None:
            return
        if isinstance(x, float):
            self.roles.add(Role(key, None, x, factor, unit, "literal"))
            return
        if not p.is_formula(x):
            v = _num(p.value(x))
            if v is None:
                return
            self.roles.add(Role(key, x, v, factor, unit, "structure", label_of(p, x)))
            return
        tree = p.tree(x)
        if tree is None:
            return
        if T.is_cell(tree):                          # =$B$19: the cell it copies
            self.assign(key, T.cell_of(tree), factor, unit, depth + 1)
            return
        conv = _conversion(tree)
        if conv is not None:
            inner, f, u = conv
            self.assign(key, inner, factor * f, u or unit, depth + 1)
            return
        split = getattr(self, "_" + key, None)
        if split is not None and split(x, tree, factor, unit, depth):
            self.roles.derived.setdefault("area" if key == "drag_factor" and
                                          _squared(tree) else key, x)
            return
        # a formula this role does not decompose: the value it holds stands for the input
        v = _num(p.value(x))
        if v is not None:
            self.roles.add(Role(key, x, v, factor, unit, "structure", label_of(p, x)))

    def _sum_parts(self, tree):
        ts = T.terms(tree)
        cells = [(s, T.cell_of(x)) for s, x in ts if T.is_cell(x)]
        lits = [(s, float(x[1])) for s, x in ts if x[0] == "num"]
        return ts, cells, lits

    def _m0(self, x, tree, factor, unit, depth) -> bool:
        """Launch mass = the sum of the masses it adds (rest + payload; Figure 31's dry mass
        + casing + propellant)."""
        ts, cells, lits = self._sum_parts(tree)
        if len(ts) >= 2 and len(cells) == len(ts) and all(s > 0 for s, _ in cells):
            for _, c in cells:
                self.assign("m0_part", c, factor, unit, depth + 1)
            return True
        return False

    def _mb(self, x, tree, factor, unit, depth) -> bool:
        """Burnout mass = launch mass - propellant."""
        ts, cells, lits = self._sum_parts(tree)
        pos = [c for s, c in cells if s > 0]
        neg = [c for s, c in cells if s < 0]
        if len(ts) == 2 and len(pos) == 1 and len(neg) == 1:
            self.assign("m0", pos[0], factor, unit, depth + 1)
            self.assign("mp", neg[0], factor, unit, depth + 1)
            return True
        if len(ts) == 2 and len(pos) == 1 and not neg:       # mo - mp/2: what it subtracts
            other = [x for s, x in ts if s < 0]
            inner = T.cells(other[0]) if other else []
            if len(inner) == 1:
                self.assign("m0", pos[0], factor, unit, depth + 1)
                self.assign("mp", inner[0], factor, unit, depth + 1)
                return True
        if len(ts) >= 2 and len(pos) == len(ts):          # dry + casing
            for c in pos:
                self.assign("mb_part", c, factor, unit, depth + 1)
            return True
        return False

    def _thrust(self, x, tree, factor, unit, depth) -> bool:
        """Thrust = impulse / burn time."""
        num, den = T.factors(tree)
        if len(num) == 1 and len(den) == 1 and T.is_cell(num[0]) and T.is_cell(den[0]):
            self.assign("impulse", T.cell_of(num[0]), 1.0, "", depth + 1)
            self.assign("burn_time", T.cell_of(den[0]), 1.0, "", depth + 1)
            return True
        return False

    def _burn_time(self, x, tree, factor, unit, depth) -> bool:
        """Burn time = impulse / thrust (Figure 31)."""
        num, den = T.factors(tree)
        if len(num) == 1 and len(den) == 1 and T.is_cell(num[0]) and T.is_cell(den[0]):
            self.assign("impulse", T.cell_of(num[0]), 1.0, "", depth + 1)
            self.assign("thrust", T.cell_of(den[0]), 1.0, "", depth + 1)
            return True
        return False

    def _decrement(self, x, tree, factor, unit, depth) -> bool:
        """Mass decrement = propellant / burn time (Figure 31)."""
        num, den = T.factors(tree)
        if len(num) == 1 and len(den) == 1 and T.is_cell(num[0]) and T.is_cell(den[0]):
            self.assign("mp", T.cell_of(num[0]), 1.0, "", depth + 1)
            self.assign("burn_time", T.cell_of(den[0]), 1.0, "", depth + 1)
            return True
        return False

    def _area(self, x, tree, factor, unit, depth) -> bool:
        """Area = pi (D/2)^2, pi D^2/4 or pi r^2: the diameter (or the radius)."""
        inner = _squared(tree)
        if inner is None:
            return False
        cell, halved = inner
        lab = normalise(label_of(self.p, cell))[0] if cell else ""
        if names("radius", lab) and not names("diameter", lab):
            key = "radius"
        elif halved or names("diameter", lab):
            key = "diameter"
        else:
            key = "radius"
        role_factor = 1.0
        if not halved and key == "diameter":
            self.roles.notes.append(("area_of_diameter", cell))
        self.assign(key, cell, role_factor, "", depth + 1)
        return True

    def _k(self, x, tree, factor, unit, depth) -> bool:
        """k = 1/2 rho Cd A: its factors."""
        num, den = T.factors(tree)
        cells = [T.cell_of(f) for f in num if T.is_cell(f)]
        if len(cells) >= 2:
            for c in cells:
                self.assign("drag_factor", c, 1.0, "", depth + 1)
            return True
        return False

    def _drag_factor(self, x, tree, factor, unit, depth) -> bool:
        """A computed factor of the drag: an area (from a diameter) or a k cell."""
        if _squared(tree) is not None:
            return self._area(x, tree, factor, unit, depth)
        return self._k(x, tree, factor, unit, depth)

    def _weight(self, x, tree, factor, unit, depth) -> bool:
        """Weight = mass x g."""
        num, den = T.factors(tree)
        cells = [T.cell_of(f) for f in num if T.is_cell(f)]
        if len(cells) == 2:
            a, b = (_num(self.p.value(c)) for c in cells)
            if a is not None and b is not None:
                gcell, mcell = (cells[0], cells[1]) if abs(a) > abs(b) else (cells[1], cells[0])
                self.assign("g", gcell, 1.0, "", depth + 1)
                self.assign("weight_mass", mcell, 1.0, "", depth + 1)
                return True
        return False

    # -- the table's slots -------------------------------------------------------------

    def find(self, burn: int | None, coast: int | None) -> Roles:
        """The roles, from a burning row ``burn`` and a coasting row ``coast`` of the table."""
        t, p = self.t, self.p
        for x in t.dt_cells:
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
            if d.get("mb") == d.get("m0"):
                d.pop("mb")
            self.roles.notes.append(("mass_not_reduced", None))
        return self.roles

    def _row(self, key, i):
        col = self.t.cells.get(key)
        return col[i] if col and 0 <= i < len(col) else None

    def _outside_reads(self, x) -> list:
        return [y for y in T.cells(self.p.tree(x)) if self._outside(y)] \
            if x is not None and self.p.is_formula(x) else []

    def _thrust_slot(self, i, burning: bool) -> None:
        x = self._row("thrust", i)
        if x is None or not self.p.is_formula(x):
            return
        tree = self.p.tree(x)
        parts = T.if_parts(tree)
        tcell = self._row("time", i)
        if parts is not None:
            cond, then, other = parts
            for y in T.cells(cond):
                if y != tcell and self._outside(y) and y not in self.t.dt_cells:
                    self.assign("burn_time", y)
            lits = [v for v in T.numbers(cond) if v > 0.05 and v not in (1000.0,)]
            if not any(y != tcell and self._outside(y) for y in T.cells(cond)) and lits:
                self.assign("burn_time", lits[0])
            value = other if then == ("num", 0.0) else then
            if T.is_cell(value):
                if self._outside(T.cell_of(value)):
                    self.assign("thrust", T.cell_of(value))
            elif not self._thrust(None, value, 1.0, "", 0):
                for y in T.cells(value):
                    if self._outside(y):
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

    def _mass_slot(self, i, key) -> None:
        x = self._row("mass", i)
        if key == "mb" and x is not None and self._same_mass(i):
            self.roles.notes.append(("mass_not_reduced", x))
            return
        if x is not None and self.p.is_formula(x):
            v = _num(self.p.value(x))
            src = self._value_source(x, v)
            if src:
                self.assign(key, src[0])
                return
            tree = self.p.tree(x)
            parts = T.if_parts(tree)
            if parts is not None:
                self._mass_if(parts)
            else:
                self._mass_formula(x, tree, key)
            return
        if x is not None:
            return                           # typed masses: data of the table
        # no mass column: what the acceleration divides by
        acc = self._row("acc", i)
        if acc is not None and self.p.is_formula(acc):
            _, den = T.factors(self.p.tree(acc))
            for f in den:
                if T.is_cell(f) and self._outside(T.cell_of(f)):
                    self.assign(key, T.cell_of(f))
                parts = T.if_parts(f)
                if parts is not None:          # IF(t <= Bt, mo, mb) inside the formula
                    self._mass_if(parts)

    def _same_mass(self, i) -> bool:
        """The coasting row's mass is the burning row's (never reduced)."""
        col = self.t.cells.get("mass") or []
        vals = [_num(self.p.value(x)) if x is not None else None for x in col]
        burn = next((v for v in vals[1:] if v is not None), None)
        return burn is not None and vals[i] is not None and abs(vals[i] - burn) <= 1e-12 and \
            len({v for v in vals if v is not None}) == 1

    def _mass_if(self, parts) -> None:
        """IF(burning, mo, mb), or IF(t > Bt, mb, mo): the larger branch is the launch mass."""
        a, b = parts[1], parts[2]
        if T.is_cell(a) and T.is_cell(b) and T.cell_of(a) == T.cell_of(b):
            self._mass_branch(a, "m0")           # the same mass either way: never reduced
            self.roles.notes.append(("mass_not_reduced", T.cell_of(a)))
            return
        if T.is_cell(a) and T.is_cell(b):
            va, vb = _num(self.p.value(T.cell_of(a))), _num(self.p.value(T.cell_of(b)))
            if va is not None and vb is not None and va < vb:
                a, b = b, a
        self._mass_branch(a, "m0")
        self._mass_branch(b, "mb")

    def _mass_branch(self, branch, key) -> None:
        """One branch of the mass IF: a cell (the mass), or mo - mp t / Bt."""
        if T.is_cell(branch):
            if self._outside(T.cell_of(branch)):
                self.assign(key, T.cell_of(branch))
            return
        for sign, term in T.terms(branch):
            if T.is_cell(term) and sign > 0 and self._outside(T.cell_of(term)):
                self.assign(key, T.cell_of(term))
            elif sign < 0:
                self._burning(term)

    def _burning(self, term) -> None:
        """The term a mass formula subtracts while burning: mp x t / Bt, or a decrement
        cell (mp / Bt) x t."""
        num, den = T.factors(term)
        for f in num + den:
            if not (T.is_cell(f) and self._outside(T.cell_of(f))):
                continue
            y = T.cell_of(f)
            if self.p.is_formula(y):
                self.assign("decrement", y)
                continue
            v = _num(self.p.value(y))
            if v is None:
                continue
            lab = normalise(label_of(self.p, y))[0]
            if names("burn_time", lab) or f in den:
                self.assign("burn_time", y)
            elif names("mp", lab) or v < 0.5:
                self.assign("mp", y)

    def _mass_formula(self, x, tree, key) -> None:
        """A mass column computed in the row (mo - mp t/Bt, MAX(mo - dec t, mb))."""
        if tree[0] == "fn" and tree[1] == "MAX" and len(tree[2]) == 2:
            falling, floor = tree[2]
            for sign, term in T.terms(falling):
                if sign > 0 and T.is_cell(term) and self._outside(T.cell_of(term)):
                    self.assign("m0", T.cell_of(term))
                elif sign < 0:
                    self._burning(term)
            if T.is_cell(floor) and self._outside(T.cell_of(floor)):
                self.assign("mb", T.cell_of(floor))
            return
        for y in T.cells(tree):
            if not self._outside(y):
                continue
            v = _num(self.p.value(y))
            if v is None:
                continue
            lab = normalise(label_of(self.p, y))[0]
            for k in ("m0", "mb", "mp", "burn_time"):
                if names(k, lab):
                    self.assign(k, y)
                    break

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
            return
        num, den = T.factors(self.p.tree(x))
        for f in num:
            if T.is_cell(f) and self._outside(T.cell_of(f)):
                self.assign("drag_factor", T.cell_of(f))
            elif f[0] == "num" and abs(f[1]) not in (0.5, 1.0, 2.0):
                self.assign("drag_factor", float(f[1]))
        for f in den:
            if T.is_cell(f) and self._outside(T.cell_of(f)):
                self.assign("drag_divisor", T.cell_of(f))

    def _g_slot(self, i) -> None:
        """g: what the weight multiplies the mass by, in the net force or a weight cell."""
        x = self._row("net", i)
        if x is None or not self.p.is_formula(x):
            return
        from .table import _sum_branch
        for sign, term in T.terms(_sum_branch(self.p.tree(x))):
            if T.is_cell(term):
                y = T.cell_of(term)
                if self._outside(y) and self.p.is_formula(y):
                    self.assign("weight", y)
                elif not self._outside(y) and self.p.is_formula(y) and \
                        y not in (self._row(k, i) for k in ("thrust", "drag", "mass")):
                    wt = self.p.tree(y)                        # a weight column
                    for z in T.cells(wt):
                        if self._outside(z) and _plausible_g(self.p.value(z)):
                            self.assign("g", z)
                continue
            num, _ = T.factors(term)
            for f in num:
                if T.is_cell(f) and self._outside(T.cell_of(f)):
                    v = _num(self.p.value(T.cell_of(f)))
                    if _plausible_g(v):
                        self.assign("g", T.cell_of(f))
                elif f[0] == "num" and _plausible_g(f[1]):
                    self.assign("g", float(f[1]))
        acc = self._row("acc", i)
        if "g" not in self.roles.found and acc is not None and self.p.is_formula(acc):
            for f in T.numbers(self.p.tree(acc)):
                if _plausible_g(f):
                    self.assign("g", float(f))

    def _dt_literal(self) -> None:
        """A step typed in the increments (0.05 in V + a*0.05)."""
        i = self.t.blocks[0][2] if self.t.blocks else 1
        x = self.t.cells["speed"][i]
        tree = self.p.tree(x)
        for v in T.numbers(tree) if tree is not None else ():
            if 0 < v < 1:
                self.assign("dt", v)
                return


def _plausible_g(v) -> bool:
    v = _num(v)
    return v is not None and (9.0 < abs(v) < 10.5 or 31.0 < abs(v) < 33.5)


def _conversion(tree):
    """(cell, factor to SI, unit) of a formula that converts one typed number: X/1000,
    X*0.001, X/100, X*0.3048, X/3.28084, X/2.20462 ..."""
    num, den = T.factors(tree)
    cells = [f for f in num if T.is_cell(f)]
    if len(cells) != 1 or len(num) + len(den) != 2:
        return None
    other = [f for f in num if not T.is_cell(f)] + den
    if len(other) != 1 or other[0][0] != "num":
        return None
    c = float(other[0][1])
    if c == 0:
        return None
    f = 1.0 / c if den else c
    for known, unit in CONVERSIONS.items():
        if abs(f / known - 1) < 1e-4 or abs(f * known - 1) < 1e-4:
            if unit == "1/1000":
                unit = "g|mm|ms"
            elif unit == "1/100":
                unit = "cm"
            return T.cell_of(cells[0]), f, unit
    return None


def _squared(tree):
    """(cell, halved) of an area formula: pi (D/2)^2 -> (D, True); pi D^2 / 4 -> (D, True);
    pi r^2 -> (r, False)."""
    num, den = T.factors(tree)
    pi = [f for f in num if f[0] == "fn" and f[1] == "PI" or
          f[0] == "num" and abs(f[1] - math.pi) < 1e-3]
    sq = [f for f in num if f[0] == "op" and f[1] == "^" and f[3] == ("num", 2.0)]
    if not pi or len(sq) != 1:
        return None
    base = sq[0][2]
    quarter = any(f == ("num", 4.0) for f in den)
    if T.is_cell(base):
        return T.cell_of(base), quarter
    bn, bd = T.factors(base)
    if len(bn) == 1 and T.is_cell(bn[0]) and bd == [("num", 2.0)]:
        return T.cell_of(bn[0]), True
    return None
