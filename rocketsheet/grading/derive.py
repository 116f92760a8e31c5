"""Following a computed input to the typed numbers it is made of, each with its role.

A launch mass computed as rest + payload is two inputs, a burnout mass mo - mp is the launch
mass and the propellant, an area pi (D/2)^2 a diameter, a thrust I / Bt an impulse and a burn
time, k = 1/2 rho Cd A its factors, a weight m g a mass and g; a conversion (grams / 1000,
feet x 0.3048) gives the typed number's unit. Mixed into :class:`.roles.RoleFinder`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..engine.address import cell_name
from . import trees as T
from .locate import normalise
from .report import fmt
from .resolve import ROLE_NAMES, g_in_feet
from .vocabulary import names

CONVERSIONS = {1000.0: "1/1000", 100.0: "1/100", 3.28084: "ft", 3.2808399: "ft",
               0.3048: "ft", 2.20462: "lb", 0.453592: "lb", 0.45359237: "lb",
               39.3701: "in", 0.0254: "in"}


def _num(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and \
        math.isfinite(v) else None


def plausible_g(v) -> bool:
    """A value g may have: in m/s^2, or in ft/s^2 for a sheet in imperial units."""
    v = _num(v)
    return v is not None and (9.0 < abs(v) < 10.5 or g_in_feet(v))


def label_of(program, cell) -> str:
    """The label text beside a cell: left of it, else above it."""
    sheet, r, c = cell
    for dr, dc in ((0, -1), (-1, 0), (0, -2)):
        v = program.constant((sheet, r + dr, c + dc))
        if isinstance(v, str) and v.strip():
            return v.strip()
    return ""


@dataclass
class Role:
    """One input of the table: the typed number and what it is."""

    key: str
    cell: tuple | None           #: (sheet, row, col); None: typed inside a formula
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


class Decompose:
    """assign(role, cell): the role of a typed number, or of the numbers a formula reads."""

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
        rounded = _rounded(tree)
        if split is not None and rounded is not None and split(x, rounded, factor, unit, depth):
            # ROUND(I / T, 2): the input is what it rounds; the rounding, a slip, is named
            v = _num(p.value(x))
            self.roles.derived.setdefault(key, x)
            self.roles.problems.append((Role(key, x, v or 0.0, factor, unit, "structure",
                                             label_of(p, x)), _rounded_text(p, x, key)))
            return
        if split is not None and split(x, tree, factor, unit, depth):
            self.roles.derived.setdefault("area" if key == "drag_factor" and (
                _squared(tree) or _pi_left_out(tree) or _divisor_slip(tree, p)) else key, x)
            return
        # a formula this role does not decompose: the value it holds stands for the input
        v = _num(p.value(x))
        if v is not None:
            self.roles.add(Role(key, x, v, factor, unit, "structure", label_of(p, x)))

    def _sum_parts(self, tree):
        ts = T.terms(tree)                   # SUM(B6:B7): the cells of a short range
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
        # dry + casing + 2*mp: a mass counted twice (by its label, the propellant); the parts
        # once each, the slip named where the starting mass is checked
        twice = [(T.monomial(t), t) for s, t in ts if s > 0 and not T.is_cell(t)]
        twice = [(m, t) for m, t in twice if m is not None and len(m[1]) == 1 and
                 list(m[1].values()) == [1.0] and m[0] in (2.0, 3.0)]
        if len(ts) >= 2 and len(twice) == 1 and len(cells) == len(ts) - 1 and \
                all(sg > 0 for sg, _ in cells):
            (m, _), = twice
            y = next(iter(m[1]))
            if names("mp", normalise(label_of(self.p, y))[0]):
                for _, c in cells + [(1, y)]:
                    self.assign("m0_part", c, factor, unit, depth + 1)
                self.roles.problems.append((Role("m0", x, _num(self.p.value(x)) or 0.0,
                                                 factor, unit, "structure", label_of(self.p, x)),
                                            f"The starting mass ({cell_name(*x)}, "
                                            f"{self.p.formula(x)}) counts the propellant "
                                            f"{m[0]:g} times: the rocket holds it once, "
                                            "m0 = dry mass + casing + propellant."))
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
            conv = _conversion(other[0]) if other else None
            if conv is not None:                   # mo - mp/1000: a propellant in grams
                self.assign("m0", pos[0], factor, unit, depth + 1)
                self.assign("mp", conv[0], factor * conv[1], conv[2] or unit, depth + 1)
                return True
            inner = T.cells(other[0]) if other else []
            if len(inner) == 1:
                self.assign("m0", pos[0], factor, unit, depth + 1)
                self.assign("mp", inner[0], factor, unit, depth + 1)
                return True
        if len(ts) == 3 and len(pos) == 1 and len(neg) == 2:
            # mo - mp - payload: the propellant by its label; the burnout mass is checked
            props = [c for c in neg if names("mp", normalise(label_of(self.p, c))[0])]
            if len(props) == 1:
                self.assign("m0", pos[0], factor, unit, depth + 1)
                self.assign("mp", props[0], factor, unit, depth + 1)
                return True
        if len(ts) >= 2 and len(pos) == len(ts):          # dry + casing
            for c in pos:
                self.assign("mb_part", c, factor, unit, depth + 1)
            return True
        return False

    def _cell_over_cell(self, tree, num_key: str, den_key: str, depth: int) -> bool:
        """A quotient of two cells: role ``num_key`` for the one above, ``den_key`` below."""
        num, den = T.factors(tree)
        if len(num) == 1 and len(den) == 1 and T.is_cell(num[0]) and T.is_cell(den[0]):
            self.assign(num_key, T.cell_of(num[0]), 1.0, "", depth + 1)
            self.assign(den_key, T.cell_of(den[0]), 1.0, "", depth + 1)
            return True
        return False

    def _thrust(self, x, tree, factor, unit, depth) -> bool:
        """Thrust = impulse / burn time; impulse x burn time, its slip, reads the same two
        inputs (the impulse the larger number, N s against s), and the thrust cell is then
        checked on its own as a derived parameter."""
        if self._cell_over_cell(tree, "impulse", "burn_time", depth):
            return True
        num, den = T.factors(tree)
        if len(num) != 2 or den or not all(T.is_cell(f) for f in num):
            return False
        a, b = (T.cell_of(f) for f in num)
        va, vb = _num(self.p.value(a)), _num(self.p.value(b))
        if not (va and vb and va > 0 and vb > 0):
            return False
        impulse, burn = (a, b) if va >= vb else (b, a)
        self.assign("impulse", impulse, 1.0, "", depth + 1)
        self.assign("burn_time", burn, 1.0, "", depth + 1)
        return True

    def _burn_time(self, x, tree, factor, unit, depth) -> bool:
        """Burn time = impulse / thrust (Figure 31); or the burn in steps, Bt / Δt or
        ROUND(Bt / Δt, 0), that a step-number column is compared with: the burn time is Bt."""
        dts = getattr(getattr(self, "t", None), "dt_cells", None) or ()
        inner = tree[2][0] if tree[0] == "fn" and tree[1] == "ROUND" and len(tree[2]) == 2 \
            and tree[2][1] == ("num", 0.0) else tree
        num, den = T.factors(inner)
        if len(num) == 1 and len(den) == 1 and T.is_cell(num[0]) and T.is_cell(den[0]) and \
                T.cell_of(den[0]) in dts:
            self.assign("burn_time", T.cell_of(num[0]), factor, unit, depth + 1)
            return True
        return self._cell_over_cell(tree, "impulse", "thrust", depth)

    def _decrement(self, x, tree, factor, unit, depth) -> bool:
        """Mass decrement = propellant / burn time (Figure 31). Over a cell labelled as the
        impulse it is the decrement's slip, not the burn time: only the propellant is read
        here, and the decrement cell is checked on its own as a derived parameter."""
        num, den = T.factors(tree)
        if len(num) == 1 and len(den) == 1 and T.is_cell(num[0]) and T.is_cell(den[0]):
            lab = normalise(label_of(self.p, T.cell_of(den[0])))[0]
            if names("impulse", lab) and not names("burn_time", lab):
                self.assign("mp", T.cell_of(num[0]), 1.0, "", depth + 1)
                return True
        if len(num) == 1 and len(den) == 1 and T.is_cell(den[0]) and not T.is_cell(num[0]):
            # (casing + mp) / Bt: the propellant among what it adds, by its label
            props = [y for y in T.cells(num[0])
                     if names("mp", normalise(label_of(self.p, y))[0])]
            if len(props) == 1:
                self.assign("mp", props[0], 1.0, "", depth + 1)
                self.assign("burn_time", T.cell_of(den[0]), 1.0, "", depth + 1)
                return True
        return self._cell_over_cell(tree, "mp", "burn_time", depth)

    def _area(self, x, tree, factor, unit, depth) -> bool:
        """Area = pi (D/2)^2, pi D^2/4 or pi r^2: the diameter (or the radius)."""
        inner = _squared(tree)
        if inner is None and _pi_left_out(tree):
            # (D/2)^2, D^2/4 or (PI()*D/2)^2: the area of the diameter written wrong, a slip
            # the area's own check names; the diameter is the input
            self.assign("diameter", next(iter(T.monomial(tree)[1])), 1.0, "", depth + 1)
            return True
        slip = _divisor_slip(tree, self.p)
        if inner is None and slip is not None:
            # pi (D/2)^2 / 1000 of a diameter in cm: the diameter is the input, in its unit
            self.assign("diameter", slip[0], slip[1], slip[2], depth + 1)
            return True
        if inner is None:
            return False
        cell, halved, role_factor, length_unit = inner
        lab = normalise(label_of(self.p, cell))[0] if cell else ""
        if names("radius", lab) and not names("diameter", lab):
            key = "radius"
        elif halved or names("diameter", lab):
            key = "diameter"
        else:
            key = "radius"
        if not halved and key == "diameter":
            self.roles.notes.append(("area_of_diameter", cell))
        self.assign(key, cell, role_factor, length_unit, depth + 1)
        return True

    def _k(self, x, tree, factor, unit, depth) -> bool:
        """k = 1/2 rho Cd A: its factors."""
        num, den = T.factors(tree)
        cells = [T.cell_of(f) for f in num if T.is_cell(f)]
        if len(cells) >= 2:
            for c in cells:
                self.assign("drag_factor", c, 1.0, "", depth + 1)
            area = _area_inside(tree)
            if area is not None:      # 0.5 rho Cd PI()*(D/1000)^2/4: the area written in k
                cell, key, f, length_unit = area
                self.assign(key, cell, f, length_unit, depth + 1)
            return True
        return False

    def _drag_factor(self, x, tree, factor, unit, depth) -> bool:
        """A computed factor of the drag: an area (from a diameter) or a k cell."""
        if _squared(tree) is not None or _pi_left_out(tree) or \
                _divisor_slip(tree, self.p) is not None:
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
                if plausible_g(a) != plausible_g(b):   # (m/1000) g: a mass in grams is larger
                    gcell, mcell = (cells[0], cells[1]) if plausible_g(a) else \
                        (cells[1], cells[0])
                self.assign("g", gcell, 1.0, "", depth + 1)
                self.assign("weight_mass", mcell, 1.0, "", depth + 1)
                return True
        # a weight column: the mass of the row's phase, IF(t <= Bt, mo, mb), times g (the
        # masses are the acceleration's to find; g is the one cell beside the IF)
        others = [f for f in num if not T.is_cell(f) and f[0] != "num"]
        if len(cells) == 1 and others and all(f[0] == "fn" and f[1] == "IF" for f in others) \
                and plausible_g(self.p.value(cells[0])):
            self.assign("g", cells[0], 1.0, "", depth + 1)
            return True
        return False

    # -- the table's slots -------------------------------------------------------------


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


#: a length converted to metres inside an area formula (pi (D/100)^2): factor -> unit
LENGTH_FACTORS = {1.0: "", 0.01: "cm", 0.001: "mm", 0.0254: "in", 0.3048: "ft"}


def _area_inside(tree):
    """(cell, "diameter" or "radius", factor to metres, unit) of the one length squared in a
    k written out with its area (0.5*rho*Cd*PI()*(D/1000)^2/4), else None."""
    m = T.monomial(tree)
    if m is None:
        return None
    sq = [c for c, e in m[1].items() if e == 2.0]
    if len(sq) != 1 or any(e != 1.0 for c, e in m[1].items() if c != sq[0]):
        return None
    for f, unit in LENGTH_FACTORS.items():
        for half in (0.5, 1.0):                       # k with or without its 1/2
            for shape, key in ((math.pi / 4, "diameter"), (math.pi, "radius")):
                if abs(m[0] / (half * shape * f * f) - 1) <= 1e-3:
                    return sq[0], key, f, unit
    return None


#: functions that round a value to a number of decimals
_ROUNDING = ("ROUND", "ROUNDUP", "ROUNDDOWN", "TRUNC")


def _rounded(tree):
    """The expression a ROUND(expr, n) (ROUNDDOWN, TRUNC) rounds to n >= 1 decimals, else
    None (rounded to a whole number, it is a count: ROUND(Bt/dt, 0) steps)."""
    if tree[0] == "fn" and tree[1].split(".")[-1].upper() in _ROUNDING and \
            len(tree[2]) == 2 and tree[2][1][0] == "num" and float(tree[2][1][1]) >= 1 and \
            not T.is_cell(tree[2][0]) and tree[2][0][0] != "num":
        return tree[2][0]
    return None


def _rounded_text(program, x, key) -> str:
    name = ROLE_NAMES.get(key, key).lower()
    return (f"The {name} ({cell_name(*x)}, {program.formula(x)}) is rounded: "
            f"{fmt(program.value(x))} where the {name} is the unrounded value; keep every digit "
            "(let the cell's format round what it shows), since the table computes with "
            "what the cell holds.")


def _divisor_slip(tree, program):
    """(cell, factor to metres, unit) of an area pi (D/2)^2 / 10^n whose power of ten is not
    its diameter's unit squared, where the diameter's value is plausible in cm or mm
    (pi (D/2)^2 / 1000 of 5.1 cm), else None: the diameter is the input, the slip the area's
    own check names."""
    m = T.monomial(tree)
    if m is None or len(m[1]) != 1 or list(m[1].values()) != [2.0] or m[0] <= 0:
        return None
    n = math.log10(m[0] * 4 / math.pi)
    if abs(n - round(n)) > 1e-9 or round(n) >= 0 or round(n) in (-4, -6):
        return None                         # not a power of ten, or metres, cm, mm
    cell = next(iter(m[1]))
    v = program.value(cell)
    if not isinstance(v, (int, float)) or isinstance(v, bool):
        return None
    for f, unit in ((0.01, "cm"), (0.001, "mm")):
        if 0.02 <= v * f <= 0.2:            # a model rocket's body, 2 to 20 cm
            return cell, f, unit
    return None


def _pi_left_out(tree) -> bool:
    """Whether an area formula is one cell squared times a number its slips give: (D/2)^2
    or D^2/4 (pi left out), (PI()*D/2)^2 (pi inside the square), PI()*D^2/2 (over 2, not 4):
    pi (D/2)^2 written wrong."""
    m = T.monomial(tree)
    return m is not None and len(m[1]) == 1 and list(m[1].values()) == [2.0] and \
        any(abs(m[0] / c - 1) <= 1e-12 for c in (0.25, math.pi ** 2 / 4, math.pi / 2))


def _squared(tree):
    """(cell, halved, factor to metres, unit) of an area formula, however the product is
    written: pi (D/2)^2, pi D^2 / 4, 0.25*PI()*D*D, POWER(D/2, 2)*3.14159 -> (D, True, 1, "");
    pi r^2 -> (r, False, 1, ""); a length converted inside it, pi (D/100)^2 -> (D, False,
    0.01, "cm")."""
    m = T.monomial(tree)
    if m is None or len(m[1]) != 1:
        return None
    (cell, exponent), = m[1].items()
    if exponent != 2.0:
        return None
    for f, unit in LENGTH_FACTORS.items():
        c = m[0] / (f * f)
        if abs(c * 4 / math.pi - 1) <= 1e-3:
            return cell, True, f, unit
        if abs(c / math.pi - 1) <= 1e-3:
            return cell, False, f, unit
    return None

