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

#: fewest cells of a chain that make a table
MIN_ROWS = 8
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


def _accumulation(tree):
    """(the one-cell term the formula adds to, [(sign, increment term)]) of a formula that
    is a cell plus something, else None. ``IF(c, V + a dt, V)``: the cell both branches add
    to."""
    parts = T.if_parts(tree)
    if parts is not None:
        a, b = _accumulation(parts[1]), _accumulation(parts[2])
        bare = [x for x in (parts[1], parts[2]) if T.is_cell(x)]
        preds = {x[0] for x in (a, b) if x} | {T.cell_of(x) for x in bare}
        if len(preds) == 1 and (a or b):
            return (preds.pop(), (a or b)[1])
        return None
    ts = T.terms(tree)
    if len(ts) < 2:
        return None
    bare = [x for s, x in ts if s > 0 and T.is_cell(x)]
    if not bare:
        return None
    if len(bare) > 1:
        moving = [x for x in bare if not all(x[6])]     # relative: the row before
        if len(moving) != 1:
            return None
        pred = moving[0]
    else:
        pred = bare[0]
    rest = [(s, x) for s, x in ts if x is not pred]
    return (T.cell_of(pred), rest)


def find_chains(program) -> list:
    """Every chain of MIN_ROWS cells or more: [(cells, increments)] where ``cells`` starts
    with the seed (the cell the first formula adds to) and ``increments[i]`` holds the
    increment terms of cells[i] (None for the seed)."""
    pred: dict = {}
    inc: dict = {}
    for sheet, cs in program.cells.items():
        for (r, c) in cs:
            x = (sheet, r, c)
            t = program.tree(x)
            if t is None:
                continue
            acc = _accumulation(t)
            if acc is None or acc[0] == x:
                continue
            pred[x], inc[x] = acc
    succ: dict = {}
    for x, p in pred.items():
        succ.setdefault(p, []).append(x)
    chains = []
    for p, xs in succ.items():
        if p in pred and p in succ:
            continue                         # not a start: p is inside a chain
        if p in pred:
            continue
        for x in xs:
            cells, incs = [p, x], [None, inc[x]]
            seen = {p, x}
            cur = x
            while cur in succ:
                nxt = _next(program, cur, succ[cur])
                if nxt is None or nxt in seen:
                    break
                seen.add(nxt)
                cells.append(nxt)
                incs.append(inc[nxt])
                cur = nxt
            chains.append((cells, incs))
    chains = _merge(program, chains)
    return [c for c in chains if len(c[0]) >= MIN_ROWS]


def _merge(program, chains) -> list:
    """Chains that continue one another across a hole of a cell or two (a deleted or wrong
    cell breaks the recurrence there): joined, the hole's cells included."""
    def step(cells):
        d = Counter((b[1] - a[1], b[2] - a[2]) for a, b in zip(cells, cells[1:]) if a[0] == b[0])
        return d.most_common(1)[0][0] if d else None
    starts = {}
    for i, (cells, _) in enumerate(chains):
        starts.setdefault(cells[0], i)
    merged, used = [], set()
    for i, (cells, incs) in enumerate(chains):
        if i in used:
            continue
        cells, incs = list(cells), list(incs)
        while True:
            st = step(cells)
            if st is None:
                break
            last = cells[-1]
            nxt = None
            for gap in (1, 2, 3):
                x = (last[0], last[1] + gap * st[0], last[2] + gap * st[1])
                j = starts.get(x)
                if j is not None and j not in used and j != i and step(chains[j][0]) == st:
                    nxt = (j, gap)
                    break
            if nxt is None:
                break
            j, gap = nxt
            holes = [(last[0], last[1] + k * st[0], last[2] + k * st[1]) for k in range(1, gap)]
            cells += holes + list(chains[j][0])
            incs += [None] * len(holes) + list(chains[j][1])
            used.add(j)
        used.add(i)
        merged.append((cells, incs))
    return merged


def _next(program, cur, options):
    if len(options) == 1:
        return options[0]
    sid = program.shape_id(cur)
    same = [x for x in options if program.shape_id(x) == sid and x[0] == cur[0]]
    if same:
        return min(same, key=lambda x: abs(x[1] - cur[1]) + abs(x[2] - cur[2]))
    return min(options, key=lambda x: (x[0] != cur[0], abs(x[1] - cur[1]) + abs(x[2] - cur[2])))


def _inc_cells(incs) -> list:
    out = []
    for _, t in incs or ():
        T.cells(t, out)
    return out


# ----------------------------------------------------------------------------------------
# Tables: a speed chain and the height chain that reads it


def find_tables(program) -> list:
    """Every table of the workbook, the longest first."""
    chains = find_chains(program)
    where = {}
    for i, (cells, _) in enumerate(chains):
        for n, x in enumerate(cells):
            where.setdefault(x, (i, n))
    pairs = []
    for h, (hcells, hincs) in enumerate(chains):
        reads = Counter()
        for n in range(1, len(hcells)):
            for x in _inc_cells(hincs[n]):
                w = where.get(x)
                if w is not None and w[0] != h:
                    reads[(w[0], w[1] - n)] += 1
        for (s, d), k in reads.most_common(2):
            if k >= 0.7 * (len(hcells) - 1) and d in (0, -1) and s != h:
                # the speed must not add the height the same way (height reads speed)
                back = sum(1 for n in range(1, len(chains[s][0]))
                           for x in _inc_cells(chains[s][1][n]) if where.get(x, (None,))[0] == h)
                if back < 0.5 * len(chains[s][0]):
                    pairs.append((s, h, d))
                break
    tables = []
    used: set = set()
    for s, h, d in sorted(pairs, key=lambda p: -len(chains[p[0]][0])):
        if s in used or h in used:
            continue
        used |= {s, h}
        t = _table(program, chains, s, h, d, where)
        if t is not None:
            tables.append(t)
    return tables


def _table(program, chains, s, h, d, where):
    scells, sincs = chains[s]
    hcells, hincs = chains[h]
    # a chain broken by a wrong cell starts again at that cell: the rows above belong too
    scells, sincs = _extend(program, scells, sincs)
    n = len(scells)
    # H(i) reads S(i + d); the two chains' indices line up where their cells share a row
    # (a column layout) or a column (a row layout)
    shift = _alignment(scells, hcells)
    height = [None] * n
    for i, x in enumerate(hcells):
        j = i + shift
        if 0 <= j < n:
            height[j] = x
    _fill_gaps(program, scells, height)
    t = Table(scells[0][0], {"speed": list(scells), "height": height})
    t.euler_height = d - shift == -1
    # dt: what the speed and the height increments both multiply by
    sd = Counter(x for i in range(1, n) for x in _factor_cells(sincs[i], exclude=set(scells)))
    hd = Counter(x for i in range(1, len(hcells)) for x in _factor_cells(
        hincs[i], exclude=set(scells) | set(hcells)))
    common = {x: sd[x] + hd[x] for x in sd if x in hd and x not in where}
    t.dt_cells = [x for x, _ in Counter(common).most_common(1)]
    t.web = _web(program, hcells, hincs)
    t.blocks = _blocks(scells)
    orient = _orientation(scells)
    for key in ("time", "thrust", "mass", "rho", "drag", "net", "acc", "feet"):
        t.cells[key] = [None] * n
    for a, b, m in t.blocks:
        found: dict = {}
        for i in dict.fromkeys((a + 1, m, b - 1, (a + b) // 4 + 1)):
            if a <= i <= b and 1 <= i < n:
                for key, cell in _classify(program, t, i, scells, sincs, where, orient).items():
                    found.setdefault(key, (cell, i))
        for key, (cell, i) in found.items():
            _fill(program, t, key, cell, i, a, b, orient)
    _time_by_chain(program, t, chains, where, s, h)
    mine = t.all_cells()
    t.chains = [chains[i][0] for i in range(len(chains)) if i not in (s, h) and
                any(x in mine for x in chains[i][0])]
    return t


def _extend(program, cells, incs):
    """The chain with the cells before its first one and after its last one (at its own
    step) that hold numbers or formulas, across holes of a cell or two: a chain broken by a
    wrong or deleted cell is still one table."""
    if len(cells) < 3 or cells[1][0] != cells[2][0]:
        return cells, incs
    step = (cells[2][1] - cells[1][1], cells[2][2] - cells[1][2])
    if step == (0, 0):
        return cells, incs

    def walk(x, sign):
        out, holes = [], []
        while len(out) < 100_000:
            x = (x[0], x[1] + sign * step[0], x[2] + sign * step[1])
            if x[1] < 1 or x[2] < 1:
                break
            v = program.value(x)
            if program.is_formula(x) or isinstance(v, float):
                out += holes + [x]
                holes = []
            elif v is None and len(holes) < 2:
                holes.append(x)
            else:
                break
        return out
    before = walk(cells[0], -1)
    after = walk(cells[-1], 1)
    before.reverse()
    return before + list(cells) + after, [None] * len(before) + list(incs) + [None] * len(after)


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


def _orientation(cells) -> str:
    steps = Counter((b[1] - a[1] != 0, b[2] - a[2] != 0) for a, b in zip(cells, cells[1:])
                    if a[0] == b[0])
    return "row" if steps.get((False, True), 0) > steps.get((True, False), 0) else "column"


def _line(x, orient):
    return (x[0], x[1]) if orient == "column" else (x[0], -x[2])


def _alignment(scells, hcells) -> int:
    """j - i for the speed cell S(j) on the line (row, or column) of H(i), the most common."""
    orient = _orientation(scells)
    at = {}
    for j, x in enumerate(scells):
        at.setdefault(_line(x, orient), []).append(j)
    votes = Counter()
    for i, x in enumerate(hcells):
        js = at.get(_line(x, orient), [])
        for j in js:
            votes[j - i] += 1
    return votes.most_common(1)[0][0] if votes else 0


def _in_chain(where, x) -> bool:
    return x in where


def _factor_cells(incs, exclude=()) -> list:
    """The one-cell factors of each increment term (dt in a x dt)."""
    out = []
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
        num, den = T.factors(term)
        if any(f[0] == "op" and f[1] == "^" and f[3] == ("num", 2.0) for f in num) and \
                (any(f == ("num", 0.5) for f in num) or any(f == ("num", 2.0) for f in den)):
            return True
    return False


def _blocks(scells) -> list:
    """(first, last, representative) index of each run of speed cells stepping alike."""
    out = []
    start = 0
    for i in range(1, len(scells) + 1):
        if i == len(scells) or i >= 2 and _step(scells[i - 1], scells[i]) != \
                _step(scells[i - 2], scells[i - 1]) and i - 1 > start:
            end = i - 1
            if i < len(scells) and _step(scells[i - 1], scells[i]) != \
                    _step(scells[i - 2], scells[i - 1]):
                end = i - 1
            out.append((start, end, (start + end + 1) // 2))
            start = end + 1
    return [b for b in out if b[0] <= b[1]]


def _step(a, b):
    return (a[0] == b[0], b[1] - a[1], b[2] - a[2])


def _row_cell(program, x, scells) -> bool:
    return x is not None and program.is_formula(x) and x not in scells


def _classify(program, t, m, scells, sincs, where, orient) -> dict:
    """The row cells of index m by what they compute: {key: cell}; a cell counts only when
    it sits on the row of the speed cell (or the row before) and repeats in the rows beside
    it (a parameter cell is not a column)."""
    out = _classify_any(program, t, m, scells, sincs, where)
    return {k: x for k, x in out.items() if k.startswith("_") or
            _row_cell(program, x, m, scells, orient)}


def _row_cell(program, x, m, scells, orient) -> bool:
    """Whether x is a cell of the table's row m: on the speed cell's row (or the row before)
    and repeated in the rows beside it: a formula beside formulas, a typed number beside
    typed numbers (a parameter cell is not a column)."""
    lines = {_line(scells[m], orient)[1]}
    if m >= 1:
        lines.add(_line(scells[m - 1], orient)[1])
    if _line(x, orient)[1] not in lines:
        return False
    base = scells[m]
    d = (x[1] - base[1], x[2] - base[2])

    def at(nb):
        if 0 <= nb < len(scells) and scells[nb][0] == base[0]:
            return (x[0], scells[nb][1] + d[0], scells[nb][2] + d[1])
        return None
    if program.is_formula(x):
        return any(y is not None and program.is_formula(y) for y in (at(m + 1), at(m - 1)))
    near = [y for y in (at(m - 2), at(m - 1), at(m + 1), at(m + 2)) if y is not None]
    return len(near) >= 2 and all(isinstance(program.value(y), float) and
                                  not program.is_formula(y) for y in near)


def _classify_any(program, t, m, scells, sincs, where) -> dict:
    out: dict = {}
    if m < 1 or m >= len(scells):
        return out
    chain_cells = set(where)
    sp = scells[m]
    prev = scells[m - 1]
    # acceleration: the factor of speed's increment that is a row formula
    for _, term in sincs[m] or ():
        num, den = T.factors(term)
        cells = [T.cell_of(f) for f in num if T.is_cell(f)]
        rows = [x for x in cells if program.is_formula(x) and x not in t.dt_cells and
                x not in chain_cells]
        if len(rows) == 1 and not den:
            out["acc"] = rows[0]
        elif not rows and len(num) + len(den) > 1:
            inner = [f for f in num if f[0] in ("op", "chain")]
            for f in inner:
                _net_mass(program, f, out, chain_cells)
        dens = [T.cell_of(f) for f in den if T.is_cell(f) and program.is_formula(T.cell_of(f))]
        if rows and dens:
            out["net"], out["mass"] = rows[0], dens[0]
        elif rows and len(rows) == 1 and den == []:
            pass
    acc = out.get("acc")
    if acc is not None:
        tree = program.tree(acc)
        if tree is not None:
            _net_mass(program, tree, out, chain_cells)
    net = out.get("net")
    if net is not None:
        tree = _sum_branch(program.tree(net))
        for sign, term in T.terms(tree) if tree is not None else ():
            if T.is_cell(term):
                x = T.cell_of(term)
                if not program.is_formula(x) or x in chain_cells:
                    continue
                _term(program, x, out, prev, sp)
            else:
                num, _ = T.factors(term)
                for f in num:
                    if T.is_cell(f) and program.is_formula(T.cell_of(f)) and \
                            T.cell_of(f) not in chain_cells:
                        x = T.cell_of(f)
                        if "mass" not in out and _two_levels(program, x):
                            out["mass"] = x
        if "drag" not in out:
            d = _reads_square(program, tree, prev, sp)
            if d is not None:
                out["drag"] = d
    # cells any of these read that compare the time: thrust (IF t <= Bt) and time itself
    for key in ("thrust", "mass"):
        x = out.get(key)
        tree = program.tree(x) if x is not None else None
        parts = T.if_parts(tree) if tree is not None else None
        if parts is not None and "time" not in out:
            for y in T.cells(parts[0]):
                if _time_like(program, y, scells, chain_cells, where):
                    out["time"] = y
                    break
    if "time" not in out:
        for key in ("thrust", "mass"):
            x = out.get(key)
            tree = program.tree(x) if x is not None else None
            for y in (T.cells(tree) if tree is not None else ()):
                if y in t.dt_cells:
                    continue
                if _time_like(program, y, scells, chain_cells, where):
                    out["time"] = y
                    break
            if "time" in out:
                break
    # the web sheet's density: a row cell with EXP of the height before
    drag = out.get("drag")
    if drag is not None:
        tree = program.tree(drag)
        for y in T.cells(tree) if tree is not None else ():
            if program.is_formula(y) and y not in chain_cells and y != out.get("acc"):
                yt = program.tree(y)
                if yt is not None and "EXP" in T.functions(yt):
                    out["rho"] = y
    # feet: a row cell reading the height
    hc = t.cells["height"][m]
    if hc is not None:
        for d in _readers_near(program, hc):
            v, hv = program.value(d), program.value(hc)
            if isinstance(v, float) and isinstance(hv, float) and hv and \
                    abs(v / hv - 3.28084) < 0.01:
                out["feet"] = d
                break
    return out


def _sum_branch(tree):
    """The sum a formula computes: itself, or the branch of an IF that is a sum (a net
    force held at 0 on the pad: IF(on the pad, 0, thrust - weight + drag))."""
    parts = T.if_parts(tree) if tree is not None else None
    if parts is None:
        return tree
    return max(parts[1:], key=lambda b: len(T.terms(b)))


def _readers_near(program, cell) -> list:
    """The formula cells beside ``cell`` (same row or column, near) that read it."""
    sheet, r, c = cell
    out = []
    for (rr, cc) in ((r, c + k) for k in (1, 2, -1, 3, -2)):
        x = (sheet, rr, cc)
        if program.is_formula(x) and cell in program.reads(x):
            out.append(x)
    for (rr, cc) in ((r + k, c) for k in (1, 2, -1)):
        x = (sheet, rr, cc)
        if program.is_formula(x) and cell in program.reads(x) and len(program.reads(x)) == 1:
            out.append(x)
    return out


def _net_mass(program, tree, out, chain_cells) -> None:
    """acc = net / mass: the numerator and denominator cells."""
    num, den = T.factors(tree)
    nums = [T.cell_of(f) for f in num if T.is_cell(f)]
    dens = [T.cell_of(f) for f in den if T.is_cell(f)]
    nf = [x for x in nums if program.is_formula(x) and x not in chain_cells]
    if len(nf) == 1:
        out.setdefault("net", nf[0])
    elif not nf and len(num) == 1 and num[0][0] in ("op", "chain"):
        out.setdefault("_net_tree", num[0])
    dfm = [x for x in dens if program.is_formula(x) and x not in chain_cells]
    if dfm:
        out.setdefault("mass", dfm[0])
    parts = [f for f in den if T.if_parts(f)]
    if parts and "mass" not in out:
        out.setdefault("_mass_tree", parts[0])


def _two_levels(program, x) -> bool:
    t = program.tree(x)
    return t is not None and T.if_parts(t) is not None


def _term(program, x, out, prev, sp) -> None:
    """One cell term of the net force: the drag (reads the previous speed squared), the
    thrust (an IF on the time, or a positive value), a weight cell."""
    tree = program.tree(x)
    if tree is None:
        return
    if "drag" not in out and (T.squares(tree, prev) or T.squares(tree, sp)):
        out["drag"] = x
        return
    if "drag" not in out and prev in T.cells(tree):
        out["drag"] = x          # drag proportional to V: named by the comparison
        return
    v = program.value(x)
    if "thrust" not in out and (isinstance(v, float) and v >= 0 or T.if_parts(tree)):
        out["thrust"] = x
        return
    out.setdefault("_weight", x)


def _reads_square(program, tree, prev, sp):
    if tree is None:
        return None
    for y in T.cells(tree):
        if program.is_formula(y):
            yt = program.tree(y)
            if yt is not None and (T.squares(yt, prev) or T.squares(yt, sp)):
                return y
    return None


def _time_like(program, y, scells, chain_cells, where) -> bool:
    """A cell holding this row's time: rising with the index (a chain, n x dt, typed)."""
    if y in scells:
        return False
    v = program.value(y)
    return isinstance(v, float) and v >= 0


def _fill(program, t, key, cell, m, a, b, orient) -> None:
    """Column ``key`` of indices a..b: the cell at cell's place relative to the speed cell
    of index m, on the speed cell's own row (a column found on the row before, as the
    acceleration an explicit Euler speed reads, is moved to the row of its speed)."""
    if key.startswith("_"):
        return
    spd = t.cells["speed"]
    s0 = spd[m]
    if m >= 1 and _line(cell, orient)[1] == _line(spd[m - 1], orient)[1] and \
            _line(cell, orient)[1] != _line(s0, orient)[1]:
        if key == "acc":
            t.euler_speed = True
        step = (s0[1] - spd[m - 1][1], s0[2] - spd[m - 1][2])
        cell = (cell[0], cell[1] + step[0], cell[2] + step[1])
    dr, dc = cell[1] - s0[1], cell[2] - s0[2]
    other = cell[0] != s0[0]
    col = t.cells[key]
    for i in range(a if a > 0 else 0, b + 1):
        sp = spd[i]
        x = (cell[0] if other else sp[0], sp[1] + dr, sp[2] + dc)
        if col[i] is None and x[1] >= 1 and x[2] >= 1:
            col[i] = x            # blank or not: a blank cell in a column is a missing one


def _time_by_chain(program, t, chains, where, s, h) -> None:
    """A time column not read by the row's formulas (a burn table of constant thrust): the
    chain beside the speed cells that steps by dt, or the cells beside them that hold n x dt."""
    col = t.cells["time"]
    if sum(1 for x in col if x is not None) >= 0.8 * len(col):
        return
    spd = t.cells["speed"]
    for i, (cells, incs) in enumerate(chains):
        if i in (s, h):
            continue
        if not any(x in t.dt_cells for inc in incs[1:3] for x in _inc_cells(inc)):
            continue
        shift = _alignment(spd, cells)          # T(n - shift) sits on the row of S(n)
        orient = _orientation(spd)
        hits = 0
        cand = [None] * len(spd)
        for n, sx in enumerate(spd):
            j = n - shift
            if 0 <= j < len(cells) and _line(cells[j], orient) == _line(sx, orient):
                cand[n] = cells[j]
                hits += 1
        if hits >= 0.8 * len(spd):
            t.cells["time"] = [o or c for c, o in zip(cand, col)]
            return
