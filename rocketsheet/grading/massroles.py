"""The masses of a time-step table's rows, read off their formulas: a mass column (a cell,
an IF of the burn, mo - mp t / Bt, MAX(mo - dec t, mb), a column kept in grams), or, with no
mass column, what the acceleration divides by (a cell, an IF, a weight turned back into a
mass, a mass looked up in a phase table). A mixin of :class:`.roles.RoleFinder`, which
gives ``p`` (the program), ``t`` (the table), ``roles``, ``assign``, ``_row`` and
``_outside``."""

from __future__ import annotations

from . import trees as T
from .derive import _num, label_of
from .locate import normalise
from .vocabulary import names


#: a mass column kept in grams: its values (g) and what its readers divide them by
GRAMS_RANGE = (20.0, 20000.0)


def _uses(n, x) -> tuple:
    """(converted, bare): how many references to cell ``x`` in tree ``n`` sit in a product
    that takes it from grams to kilograms (x / 1000, x * 0.001, g x / 1000, F / (x / 1000)),
    and how many are x as it is."""
    if T.is_cell(n):
        return (0, 1) if T.cell_of(n) == x else (0, 0)
    if n[0] in ("op", "chain", "un"):
        num, den = T.factors(n)
        if len(num) + len(den) > 1:
            top = [f for f in num if T.is_cell(f) and T.cell_of(f) == x]
            low = [f for f in den if T.is_cell(f) and T.cell_of(f) == x]
            nums = [float(f[1]) for f in num if f[0] == "num"]
            dens = [float(f[1]) for f in den if f[0] == "num"]
            scaled = (1000.0 in dens or 0.001 in nums) if top else \
                (1000.0 in nums or 0.001 in dens) if low else False
            c, b = (1, 0) if len(top) + len(low) == 1 and scaled else \
                (0, len(top) + len(low))
            for f in num + den:
                if not T.is_cell(f):
                    fc, fb = _uses(f, x)
                    c, b = c + fc, b + fb
            return (c, b)
    c = b = 0
    for o in T.children(n):
        oc, ob = _uses(o, x)
        c, b = c + oc, b + ob
    return (c, b)


def mass_factor(program, table) -> float:
    """SI per unit of the table's mass column: 0.001 for a column kept in grams that every
    formula of its row reads as m / 1000 (the weight (m/1000) g, the acceleration
    F / (m/1000)), else 1."""
    f = table.__dict__.get("_mass_factor")
    if f is not None:
        return f
    f = 1.0
    col = table.cells.get("mass") or []
    x = col[len(col) // 2] if col else None
    v = _num(program.value(x)) if x is not None else None
    if v is not None and GRAMS_RANGE[0] < v < GRAMS_RANGE[1]:
        from .chains import orientation
        along = orientation([y for y in table.column("speed") if y]) == "column"
        sheet, r, c = x
        row = [y for y in program.readers([x]) if y[0] == sheet and (
            y[1] == r and 0 < abs(y[2] - c) <= 12 if along else
            y[2] == c and 0 < abs(y[1] - r) <= 12)]        # its row's cells that read it
        conv = bare = 0
        for y in row:
            tree = program.tree(y)
            if tree is not None:
                a, b = _uses(tree, x)
                conv, bare = conv + a, bare + b
        if conv and not bare:
            f = 0.001
    table.__dict__["_mass_factor"] = f
    return f


class MassRoles:
    def _mass_slot(self, i, key) -> None:
        """The masses of row ``i`` (``key``: m0 burning, mb coasting); in a column kept in
        grams, each number they are made of has its factor taken times 0.001."""
        f = mass_factor(self.p, self.t)
        before = {k: list(v) for k, v in self.roles.found.items()} if f != 1.0 else None
        self._mass_roles(i, key)
        if before is None:
            return
        for k, lst in self.roles.found.items():
            for r in lst:
                if k in ("m0", "mb", "mp", "m0_part", "mb_part", "decrement") and \
                        all(r is not b for b in before.get(k, ())):
                    r.factor *= f
                    r.unit = "" if abs(r.factor - 1) < 1e-9 else \
                        "g" if abs(r.factor / 0.001 - 1) < 1e-9 else r.unit

    def _mass_roles(self, i, key) -> None:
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
            if key == "m0":
                self._mass_seed()
            parts = T.if_parts(tree)
            if parts is not None:
                self._mass_if(parts)
            else:
                self._mass_formula(x, tree, key)
            return
        if x is not None:
            return                           # typed masses: data of the table
        # no mass column: what the acceleration divides by, or what the accelerations it
        # adds up divide by (a = T/m - g - k V^2/m over a thrust and a drag column)
        acc = self._row("acc", i)
        if acc is not None and self.p.is_formula(acc):
            _, den = T.factors(self.p.tree(acc))
            if not den:
                for _, term in T.terms(self.p.tree(acc)):
                    y = T.cell_of(term) if T.is_cell(term) else None
                    if y is not None and y[0] == acc[0] and self.p.is_formula(y) and \
                            (y[1] == acc[1] or y[2] == acc[2]):     # a cell of its row
                        num, more = T.factors(self.p.tree(y))
                        den = den + more
                        for z in (T.cell_of(f) for f in num if T.is_cell(f)):
                            if self._row("thrust", i) is None and self.p.is_formula(z) and \
                                    T.if_parts(self.p.tree(z)) is not None:
                                self._thrust_slot(i, key == "m0", z)   # T of T/m
            nums = [T.cell_of(f) for f in T.factors(self.p.tree(acc))[0] if T.is_cell(f)]
            for f in den:
                if T.is_cell(f) and self._outside(T.cell_of(f)):
                    if self._mass_in_weight(T.cell_of(f), nums, key):
                        continue
                    self.assign(key, T.cell_of(f))
                parts = T.if_parts(f)
                if parts is not None:          # IF(t <= Bt, mo, mb) inside the formula
                    self._mass_if(parts)
                elif f[0] == "fn" and T.ranges(f):
                    self._looked_up_mass(acc, f, key)
                elif f[0] in ("op", "chain") and T.cells(f):
                    # the mass written out inside it: mo - mp MIN(t, Bt)/Bt
                    self._mass_formula(acc, f, key)

    def _looked_up_mass(self, acc, f, key) -> None:
        """A mass the acceleration looks up inside its own formula (F / HLOOKUP(phase, table,
        3)): the cell of the looked-up range holding the row's mass, net force over
        acceleration."""
        num, _ = T.factors(self.p.tree(acc))
        net = [T.cell_of(n) for n in num if T.is_cell(n)]
        a, F = _num(self.p.value(acc)), _num(self.p.value(net[0])) if len(net) == 1 else None
        if not a or F is None or len(num) != 1:
            return
        m = F / a
        for sheet, r1, c1, r2, c2 in T.ranges(f)[:2]:
            if (r2 - r1 + 1) * (c2 - c1 + 1) > 400:
                continue
            for y in ((sheet, r, c) for r in range(r1, r2 + 1) for c in range(c1, c2 + 1)):
                v = _num(self.p.value(y))
                if v is not None and self._outside(y) and \
                        abs(v - m) <= 1e-9 * max(1.0, abs(m)):
                    self.assign(key, y)
                    return

    def _mass_in_weight(self, y, nums, key) -> bool:
        """A weight column the acceleration turns back into a mass (a = F g / W, W = m g):
        the mass roles inside W's formula, the g it multiplies by as g."""
        from .columns import weight_over_g
        g = weight_over_g(self.p, y, nums)
        if g is None:
            return False
        self.assign("g", g)
        rest = [f for f in T.factors(self.p.tree(y))[0] if not (T.is_cell(f) and
                                                                 T.cell_of(f) == g)]
        if len(rest) != 1:
            return True
        parts = T.if_parts(rest[0])
        if parts is not None:
            self._mass_if(parts)
        elif T.is_cell(rest[0]):
            if self._outside(T.cell_of(rest[0])):
                self.assign(key, T.cell_of(rest[0]))
        else:
            self._mass_formula(y, rest[0], key)
        return True

    def _mass_seed(self) -> None:
        """A mass column that subtracts from the row before it (m = m_prev - mp/Bt dt while
        burning) starts from the launch mass: its first row's value, read from a cell."""
        col = [x for x in self.t.cells.get("mass") or [] if x is not None]
        if len(col) < 2 or not set(self.p.reads(col[1])) & set(col):
            return
        seed = col[0]
        if self.p.is_formula(seed):
            for y in self._value_source(seed, _num(self.p.value(seed))):
                self.assign("m0", y)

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
        burning = self._burning_branch(parts[0])
        if burning is not None:            # IF(t <= Bt, ...): the condition says which
            if burning == 1:
                a, b = b, a
        elif T.is_cell(a) and T.is_cell(b):
            va, vb = _num(self.p.value(T.cell_of(a))), _num(self.p.value(T.cell_of(b)))
            if va is not None and vb is not None and va < vb:
                a, b = b, a
        self._mass_branch(a, "m0")
        self._mass_branch(b, "mb")

    def _burning_branch(self, cond):
        """0 where the IF's first branch is the burning one (t <= Bt, t < Bt, Bt >= t), 1
        where its second is (t > Bt), None where the condition is no comparison of the
        table's time."""
        cond = T.unwrap(cond)
        if cond[0] != "op" or cond[1] not in ("<", "<=", ">", ">="):
            return None
        times = {x for x in self.t.column("time") if x is not None}
        left, right = (T.cell_of(n) if T.is_cell(n) else None for n in (cond[2], cond[3]))
        if left in times and right not in times:
            return 0 if cond[1] in ("<", "<=") else 1
        if right in times and left not in times:
            return 0 if cond[1] in (">", ">=") else 1
        return None

    def _mass_branch(self, branch, key) -> None:
        """One branch of the mass IF: a cell (the mass), or mo - mp t / Bt."""
        if T.is_cell(branch):
            if self._outside(T.cell_of(branch)):
                self.assign(key, T.cell_of(branch))
            return
        ts = T.terms(branch)
        if key == "mb" and len(ts) == 2 and [s for s, _ in ts] == [1, -1] and \
                all(T.is_cell(x) and self._outside(T.cell_of(x)) for _, x in ts):
            self.assign("m0", T.cell_of(ts[0][1]))       # mo - mp written in the branch
            self.assign("mp", T.cell_of(ts[1][1]))
            return
        for sign, term in ts:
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
            if y in self.t.dt_cells:
                continue                      # (mp / Bt) x dt: the step, a row's burn
            if self.p.is_formula(y):
                if not _accumulates(self.p, y):   # an impulse so far: a column, no input
                    self.assign("decrement", y)
                continue
            v = _num(self.p.value(y))
            if v is None:
                continue
            lab = normalise(label_of(self.p, y))[0]
            if names("impulse", lab):
                continue           # mp x (impulse so far) / I: the propellant burned with it
            if names("burn_time", lab) or f in den:
                self.assign("burn_time", y)
            elif names("mp", lab) or v < 0.5:
                self.assign("mp", y)

    def _mass_formula(self, x, tree, key) -> None:
        """A mass column computed in the row (mo - mp t/Bt, MAX(mo - dec t, mb),
        mo - dec MIN(t, Bt)); MIN(mo - dec t, mb), MAX's slip, has the same roles."""
        if tree[0] == "fn" and tree[1] in ("MAX", "MIN") and len(tree[2]) == 2:
            falling, floor = tree[2]
            if T.is_cell(falling) and not T.is_cell(floor):     # MAX(mb, mo - dec t)
                falling, floor = floor, falling
            for sign, term in T.terms(falling):
                if sign > 0 and T.is_cell(term) and self._outside(T.cell_of(term)):
                    self.assign("m0", T.cell_of(term))
                elif sign < 0:
                    self._burning(term)
            if T.is_cell(floor) and self._outside(T.cell_of(floor)):
                self.assign("mb", T.cell_of(floor))
            return
        ts = T.terms(tree)                  # mo - dec MIN(t, Bt): the burn ends the fall
        # ... or mo - dec t in a burn table of its own, where the table ends the fall
        if len(ts) == 2 and ts[0][0] > 0 and T.is_cell(ts[0][1]) and ts[1][0] < 0 and \
                self._outside(T.cell_of(ts[0][1])) and (key == "m0" or any(
                    f[0] == "fn" and f[1] == "MIN" for f in T.factors(ts[1][1])[0])):
            self.assign("m0", T.cell_of(ts[0][1]))
            self._burning(ts[1][1])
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


def _accumulates(program, y) -> bool:
    """Whether formula y reads the cell above or left of it written as the same formula (a
    running sum filled down, the impulse so far), not an input block's cell above it."""
    sid = program.shape_id(y)
    return sid is not None and any(
        z[0] == y[0] and (z[1], z[2]) in ((y[1] - 1, y[2]), (y[1], y[2] - 1)) and
        program.is_formula(z) and program.shape_id(z) == sid for z in program.reads(y))
