"""A time-step table found by what its formulas compute, wherever its cells sit.

A table is a program with two recurrences: the speed adds itself to something x Δt, the
height adds itself to the speed x Δt (+ 1/2 a Δt² on the Web sheet). Both are **chains** on
the cell graph: each cell's formula is the previous cell plus an increment. A chain may run
down a column, across a row, over several sheets, or be cut into blocks (a burn table and a
coast table, one under the other or side by side): the first cell of each block reads the
last one of the block before, so it is still one chain.

Index n of the table is the n-th cell of the speed chain (its seed, V0, is index 0). The other
columns of a row are found by dependence from the speed cell of the row (what speed multiplies
by Δt is the acceleration; what that divides is the net force and the mass; the net force's
terms are the thrust, the weight and the drag, which reads the previous speed squared ...),
once per block, and each is then the cell at the same place relative to the speed cell in
every row of the block. Headers and labels are not read here.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from . import trees as T
from .chains import (MIN_ROWS, _Moved, alignment, extend, find_chains, inc_cells, orientation,
                     seed_apart, step_of)
from .columns import classify, fill
from .timecolumn import time_by_chain

#: the columns of a numerical table, in dependency order
KEYS = ("time", "thrust", "mass", "rho", "drag", "net", "acc", "speed", "height")


@dataclass
class Table:
    """One time-step table: ``cells[key][n]`` is the cell of column ``key`` at index n (None
    where the row has none). ``dt_cells``: what the speed and height increments multiply by."""

    sheet: str
    cells: dict
    dt_cells: list = field(default_factory=list)
    #: the height reads the speed of the row before (explicit Euler), not its own row's
    euler_height: bool = False
    #: the speed reads the acceleration of the row before (explicit Euler)
    euler_speed: bool = False
    #: the height increment holds 1/2 a dt^2 (Figure 31's scheme)
    web: bool = False
    #: (first index, last index, representative index) of each block
    blocks: list = field(default_factory=list)
    #: the accumulator chains of the table other than speed and height (time, impulse ...)
    chains: list = field(default_factory=list)

    @property
    def n(self) -> int:
        return len(self.cells["speed"])

    def column(self, key) -> list:
        return self.cells.get(key) or [None] * self.n

    def all_cells(self) -> set:
        return {x for col in self.cells.values() for x in col if x is not None}

    def where(self, key: str) -> str:
        from ..engine.address import cell_name
        col = [x for x in self.column(key) if x is not None]
        if not col:
            return self.sheet
        a, b = col[0], col[-1]
        if a[0] != b[0]:
            return cell_name(*a)
        from ..engine.address import cell_ref
        return f"{a[0]}!{cell_ref(a[1], a[2])}:{cell_ref(b[1], b[2])}"


# ----------------------------------------------------------------------------------------
# Chains


def find_tables(program, skip=()) -> list:
    """Every table of the workbook, the longest first; with ``skip``, none on those sheets
    (their chains are paired all the same, so the other tables are the ones found without
    it)."""
    chains = find_chains(program)
    where = {}
    for i, (cells, _) in enumerate(chains):
        for n, x in enumerate(cells):
            where.setdefault(x, (i, n))
    chains = [_inline_helpers(program, cells, incs, where) for cells, incs in chains]
    pairs = []
    get = where.get
    for h, (hcells, hincs) in enumerate(chains):
        # (chain, index offset) of each cell of another chain an increment reads, counted
        # in one C pass (the order of first meeting kept: most_common breaks ties by it)
        reads = Counter([(w[0], w[1] - n) for n in range(1, len(hcells))
                         for x in inc_cells(hincs[n]) for w in (get(x),)
                         if w is not None and w[0] != h])
        for (s, d), k in reads.most_common(2):
            if d == 1 and k >= 0.7 * (len(hcells) - 1) and s != h and \
                    _lag_seed(chains[s][0]):
                # the speed's seed is the first cell of a "V previous" column (typed 0 beside
                # V = V_prev + a dt) and the height's is inside its first formula (0 + V dt):
                # the speed starts at its first computed cell, as the height does
                cells, incs = chains[s]
                chains[s] = (cells[1:], [None] + incs[2:])
                for n, x in enumerate(chains[s][0]):
                    where[x] = (s, n)
                where.pop(cells[0], None)
                d = 0
            if k >= 0.7 * (len(hcells) - 1) and d in (0, -1) and s != h:
                # the speed must not add the height the same way (height reads speed)
                back = sum(1 for n in range(1, len(chains[s][0]))
                           for x in inc_cells(chains[s][1][n]) if where.get(x, (None,))[0] == h)
                if back < 0.5 * len(chains[s][0]):
                    pairs.append((s, h, d))
                break
    tables = []
    used: set = set()
    for s, h, d in sorted(pairs, key=lambda p: -len(chains[p[0]][0])):
        if s in used or h in used:
            continue
        used |= {s, h}
        t = _table(program, chains, s, h, d, where, skip)
        if t is not None:
            tables.append(t)
    return tables


def _lag_seed(cells) -> bool:
    """Whether a chain's seed sits off the line of the rest (a column of its own beside a
    column chain, a row of its own beside a row chain): a lag column's first cell."""
    if len(cells) < 3 or cells[0][0] != cells[1][0]:
        return False
    (_, r0, c0), (_, r1, c1), (_, r2, c2) = cells[:3]
    if c1 == c2:                                  # the chain runs down a column
        return c0 != c1
    return r1 == r2 and r0 != r1                  # across a row


def _table(program, chains, s, h, d, where, skip=()):
    scells, sincs = chains[s]
    hcells, hincs = chains[h]
    # a chain broken by a wrong cell starts again at that cell: the rows above belong too
    scells, sincs = extend(program, scells, sincs)
    if scells[0][0] in skip:
        return None
    n = len(scells)
    # H(i) reads S(i + d); the two chains' indices line up where their cells share a row
    # (a column layout) or a column (a row layout)
    shift = alignment(scells, hcells)
    height = [None] * n
    for i, x in enumerate(hcells):
        j = i + shift
        if 0 <= j < n:
            height[j] = x
    _fill_gaps(program, scells, height)
    t = Table(scells[0][0], {"speed": list(scells), "height": height})
    t.euler_height = d - shift == -1
    # dt: what the speed and the height increments both multiply by
    s_set = set(scells)                    # once: a set per row made this n^2
    sh_set = s_set | set(hcells)
    sd = Counter(x for i in range(1, n) for x in _factor_cells(sincs[i], exclude=s_set))
    hd = Counter(x for i in range(1, len(hcells)) for x in _factor_cells(
        hincs[i], exclude=sh_set))
    common = {x: sd[x] + hd[x] for x in sd if x in hd and x not in where}
    t.dt_cells = [x for x, _ in Counter(common).most_common(1)]
    first = next((x for i in range(1, n) for x in _factor_cells(sincs[i], exclude=s_set)
                  if x in common), None)
    if first is not None and t.dt_cells and first != t.dt_cells[0] and common[first] >= 4:
        # a burn block stepping by a dt cell of its own, the coast by another: the first
        # block's is the table's Δt (the coast's own step a stated variant)
        t.dt_cells = [first, t.dt_cells[0]]
    t.web = _web(program, hcells, hincs)
    t.blocks = _blocks(scells)
    orient = orientation(scells)
    for key in ("time", "thrust", "mass", "rho", "drag", "net", "acc", "feet"):
        t.cells[key] = [None] * n
    memo: dict = {}
    for a, b, m in t.blocks:
        found: dict = {}
        for i in dict.fromkeys((a + 1, m, b - 1, (a + b) // 4 + 1)):
            if a <= i <= b and 1 <= i < n:
                for key, cell in classify(program, t, i, scells, sincs, where, orient,
                                          memo).items():
                    found.setdefault(key, (cell, i))
        for key, (cell, i) in found.items():
            fill(program, t, key, cell, i, a, b, orient)
    time_by_chain(program, t, chains, where, s, h)
    # Figure 31's other mark: a density that falls with the height (EXP of it), so a web
    # sheet that lost its 1/2 a dt^2 term is still the web sheet, with a mistake
    t.web = t.web or any(x is not None for x in t.cells["rho"])
    mine = t.all_cells()
    t.chains = [chains[i][0] for i in range(len(chains)) if i not in (s, h) and
                not mine.isdisjoint(chains[i][0])]
    return t

def _inline_helpers(program, cells, incs, where) -> tuple:
    """A chain that adds a helper column (Y = Y_prev + dY, with dY = V dt + 1/2 a dt^2 in a
    cell of its own in each row): its increments read through that cell, as if its formula
    were written in the chain's. A cell every row adds (a typed or linked Δt) stays."""
    helpers = [_helper(program, inc, where) for inc in incs[1:]]
    named = [y for y in helpers if y is not None]
    if len(named) < 0.7 * len(helpers) or len(set(named)) < 0.7 * len(named):
        return cells, incs
    out = [incs[0]]
    for inc, y in zip(incs[1:], helpers):
        t = program.tree(y) if y is not None else None
        out.append(inc if t is None else T.terms(t))
    return cells, out


def _helper(program, inc, where):
    """The one cell a chain cell adds (+ dY), where it is a formula of no chain; else None.
    A shape's terms are read unmoved and only that reference moved (_Moved.cell_at): a
    chain of thousands of rows is not shifted tree by tree to find that it adds none."""
    if inc is None:
        return None
    moved = type(inc) is _Moved
    terms = inc.terms if moved else list(inc)
    if len(terms) != 1 or terms[0][0] <= 0 or not T.is_cell(terms[0][1]):
        return None
    y = inc.cell_at(terms[0][1]) if moved else T.cell_of(terms[0][1])
    return y if y is not None and y not in where and program.is_formula(y) else None


def _fill_gaps(program, scells, height) -> None:
    """Height cells the chain does not give (a broken row): the cell at the place the
    height sits relative to the speed in the rows around it."""
    disp = Counter((h[0], h[1] - s_[1], h[2] - s_[2]) for s_, h in zip(scells, height)
                   if h is not None and h[0] == s_[0])
    if not disp:
        return
    (sheet, dr, dc), _ = disp.most_common(1)[0]
    for i, (s_, h) in enumerate(zip(scells, height)):
        x = (s_[0], s_[1] + dr, s_[2] + dc)
        if h is None and (program.is_formula(x) or isinstance(program.value(x), float)):
            height[i] = x

def _in_chain(where, x) -> bool:
    return x in where

def _factor_cells(incs, exclude=()) -> list:
    """The one-cell factors of each increment term (dt in a x dt)."""
    out = []
    if type(incs) is _Moved:
        # a product's factors are the same nodes wherever it is moved to; only which of
        # them are one cell there (and which cells) depends on the place
        found = incs.shared.get("factors")
        if found is None:
            found = incs.shared["factors"] = [
                (f[0] == "ref", f if f[0] == "ref" else f[2])
                for _, t in incs.terms for f in T.factors(t)[0]
                if f[0] == "ref" or f[0] == "op" and f[1] == "^" and f[2][0] == "ref"]
        for own, n in found:
            c = incs.cell_at(n)
            if c is not None and (not own or c not in exclude):
                out.append(c)
        return out
    for _, t in incs or ():
        num, den = T.factors(t)
        for f in num:
            if T.is_cell(f) and T.cell_of(f) not in exclude:
                out.append(T.cell_of(f))
            elif f[0] == "op" and f[1] == "^" and T.is_cell(f[2]):
                out.append(T.cell_of(f[2]))
    return out

def _web(program, hcells, hincs) -> bool:
    """Does the height increment hold a 1/2 a dt^2 term (Figure 31's scheme)?"""
    k = len(hincs) // 2
    for _, term in hincs[k] or ():
        m = T.monomial(term)         # a dt^2 / 2, 0.5*a*dt*dt, a*POWER(dt,2)/2, ...
        if m is not None and abs(abs(m[0]) - 0.5) < 1e-12 and \
                sorted(m[1].values()) == [1.0, 2.0]:
            return True
    return False

def _blocks(scells) -> list:
    """(first, last, representative) index of each run of speed cells stepping alike. A seed
    away from the rows (V0 in a header block above a table that starts at t = dt) is a
    block of its own: the cells beside it are not a row of the table."""
    out = []
    start = 0
    if seed_apart(scells):
        out.append((0, 0, 0))
        start = 1
    for i in range(1, len(scells) + 1):
        if i == len(scells) or i >= 2 and step_of(scells[i - 1], scells[i]) != \
                step_of(scells[i - 2], scells[i - 1]) and i - 1 > start:
            end = i - 1
            if i < len(scells) and step_of(scells[i - 1], scells[i]) != \
                    step_of(scells[i - 2], scells[i - 1]):
                end = i - 1
            out.append((start, end, (start + end + 1) // 2))
            start = end + 1
    return [b for b in out if b[0] <= b[1]]
