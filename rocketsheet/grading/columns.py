"""The columns of a time-step table, by what each cell of a row computes.

From the speed cell of a row inwards: what the speed multiplies by Δt is the acceleration;
what that divides is the net force and the mass; the net force's terms are the thrust, the
weight and the drag (which reads the previous speed squared); the thrust (or the mass)
compares the row's time with the burn time; Figure 31's density reads the height before
with EXP. A cell counts only when it sits on the row of its speed cell and repeats in the
rows beside it. Each column is then the cell at the same place relative to the speed cell
in every row of its block.
"""

from __future__ import annotations

from . import trees as T
from .chains import line


def classify(program, t, m, scells, sincs, where, orient, memo=None) -> dict:
    """The row cells of index m by what they compute: {key: cell}; a cell counts only when
    it sits on the row of the speed cell (or the row before) and repeats in the rows beside
    it (a parameter cell is not a column). ``memo``: a dict kept across the rows of one
    table, for what does not depend on the row."""
    out = _classify_any(program, t, m, scells, sincs, where, {} if memo is None else memo)
    return {k: x for k, x in out.items() if k.startswith("_") or
            _row_cell(program, x, m, scells, orient)}


#: a cell named by the formulas of more rows than this is a parameter, not a column's cell
PARAMETER_READERS = 6


def _row_cell(program, x, m, scells, orient) -> bool:
    """Whether x is a cell of the table's row m: on the speed cell's row (or the row before)
    and repeated in the rows beside it: a formula beside formulas, a typed number beside
    typed numbers (a parameter cell is not a column)."""
    lines = {line(scells[m], orient)[1]}
    if m >= 1:
        lines.add(line(scells[m - 1], orient)[1])
    if line(x, orient)[1] not in lines:
        return False
    base = scells[m]
    d = (x[1] - base[1], x[2] - base[2])

    def at(nb):
        if 0 <= nb < len(scells) and scells[nb][0] == base[0]:
            return (x[0], scells[nb][1] + d[0], scells[nb][2] + d[1])
        return None
    if program.is_formula(x):
        beside = any(y is not None and program.is_formula(y) for y in (at(m + 1), at(m - 1)))
    else:
        near = [y for y in (at(m - 2), at(m - 1), at(m + 1), at(m + 2)) if y is not None]
        beside = len(near) >= 2 and all(isinstance(program.value(y), float) and
                                        not program.is_formula(y) for y in near)
    # a cell that the formulas of many rows name is a parameter, even in a block of cells
    # that happens to sit on the row (an inputs block beside the table, T = I / Bt in it): a
    # column's cell is named by its own row and the next one (a result's MAX(H:H) reads it
    # through a range, which does not count)
    return beside and len({line(y, orient)[1] for y in program.readers([x])
                           if y[0] == base[0] and (t := program.tree(y)) is not None and
                           x in T.cells(t)}) <= PARAMETER_READERS


def _classify_any(program, t, m, scells, sincs, where, memo) -> dict:
    out: dict = {}
    if m < 1 or m >= len(scells):
        return out
    chain_cells = where              # a cell of a chain: the index's keys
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
            dm = _row_formulas(program, den, chain_cells)
            if inner and dm and "mass" not in out:
                # V + dt (T - D - m g)/m, the acceleration in the speed's own formula: the
                # forces are the sum's terms, the mass what it divides by
                out["mass"] = dm[0]
                forces = [x for f in inner for _, x in T.terms(f)]
                for x in _row_formulas(program, forces, chain_cells, but=dm[0]):
                    _term(program, x, out, prev, sp)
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
            if out.get("net") is None:
                for x in _inline_forces(program, tree, out, chain_cells):
                    _term(program, x, out, prev, sp)
    net = out.get("net")
    if net is not None:
        tree = sum_branch(program.tree(net))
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
    # the time: a cell the thrust or the mass compares (IF t <= Bt), else any cell they read,
    # else one a phase cell they read compares (IF(t <= Bt, "burn", "coast"))
    known = set(out.values())      # a mass that switches on the thrust reads no time
    trees = [program.tree(out[k]) for k in ("thrust", "mass") if out.get(k) is not None]
    trees = [tr for tr in trees if tr is not None]

    def compared(tree):
        parts = T.if_parts(tree) if tree is not None else None
        if parts is not None:
            return T.cells(parts[0])
        # a comparison outside an IF: T * (t < Bt)
        return [y for c in T.nodes(tree, _is_comparison) for y in T.cells(c)] \
            if tree is not None else ()

    passes = (compared,
              lambda tr: (y for y in T.cells(tr) if y not in t.dt_cells),
              lambda tr: (z for y in T.cells(tr) if y not in known and program.is_formula(y)
                          for z in compared(program.tree(y))))
    for candidates in passes:
        hit = next((y for tr in trees for y in candidates(tr) if y not in known and
                    _time_like(program, y, scells, chain_cells, where) and
                    _rises(program, y, scells, m)), None)
        if hit is not None:
            out["time"] = hit
            break
    # IF(n*dt <= Bt, ...) compares the step n: the time is the row's cell that holds n x dt
    hit = out.get("time")
    for z in _products_reading(program, hit, memo) if hit is not None and t.dt_cells else ():
        tz = program.tree(z) if z not in known else None
        if tz is not None and T.monomial(tz) == (1.0, {hit: 1.0, t.dt_cells[0]: 1.0}):
            out["time"] = z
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


def sum_branch(tree):
    """The sum a formula computes: itself, or the branch of an IF that is a sum (a net
    force held at 0 on the pad: IF(on the pad, 0, thrust - weight + drag))."""
    parts = T.if_parts(tree) if tree is not None else None
    if parts is None:
        return tree
    return max(parts[1:], key=lambda b: len(T.terms(b)))


def _products_reading(program, cell, memo: dict) -> list:
    """The readers of ``cell``, in order, less the cells of shapes that are no product of
    cells anywhere (a thrust column's IF reading the burn time): found once per table, in
    ``memo``, for every row it classifies."""
    hit = memo.get(cell)
    if hit is not None:
        return hit
    not_products: set = set()
    seen: set = set()
    out = []
    for z in sorted(program.readers([cell])):
        key = program.shape_key(z)
        if key in not_products:
            continue
        if key not in seen:
            seen.add(key)
            tz = program.tree(z)
            if tz is None or T.monomial(tz) is None and _moves_alike(tz):
                not_products.add(key)
                continue
        out.append(z)
    memo[cell] = out
    return out


def _moves_alike(tree) -> bool:
    """Whether each reference of ``tree`` is one cell at every place the tree is moved to, or
    at none (its two corners are both fixed or both move, in rows and in columns): then
    whether trees.monomial finds a product is the same for every cell of its shape."""
    return all(n[6][0] == n[6][2] and n[6][1] == n[6][3]
               for n in T.nodes(tree, lambda x: x[0] == "ref"))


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
    if dfm and weight_over_g(program, dfm[0], nums) is not None:
        out.setdefault("_weight", dfm[0])       # a = F / (W / g): a weight, not a mass
    elif dfm:
        out.setdefault("mass", dfm[0])
    parts = [f for f in den if T.if_parts(f)]
    if parts and "mass" not in out:
        out.setdefault("_mass_tree", parts[0])


def inline_forces(tree):
    """The force terms of an acceleration written in one formula, with no net-force cell:
    (T - D - m g)/m, or (T - D)/m - g; [] for any other form."""
    num, den = T.factors(tree)
    if len(num) == 1 and num[0][0] in ("op", "chain") and den:
        return [x for _, x in T.terms(num[0])]             # (T - D - m g) / m
    out = []
    for _, term in T.terms(tree):                          # (T - D)/m - g
        n, d = T.factors(term)
        if d and len(n) == 1 and n[0][0] in ("op", "chain"):
            out.extend(x for _, x in T.terms(n[0]))
        elif d and len(n) == 1:
            out.append(n[0])                               # T/m - D/m - g
    return out


def _inline_forces(program, tree, out, chain_cells) -> list:
    """The row cells among an inline acceleration's force terms (the thrust column), and its
    mass: what the force terms divide by."""
    forces = inline_forces(tree)
    if not forces:
        return []
    if "mass" not in out:
        for _, term in T.terms(tree):
            cells = _row_formulas(program, T.factors(term)[1], chain_cells)
            if cells:
                out["mass"] = cells[0]
                break
    return _row_formulas(program, forces, chain_cells, but=out.get("mass"))


def _row_formulas(program, nodes, chain_cells, but=None) -> list:
    """The formula cells among ``nodes`` (tree nodes) that are no chain's and not ``but``."""
    return [T.cell_of(f) for f in nodes if T.is_cell(f) and program.is_formula(T.cell_of(f))
            and T.cell_of(f) not in chain_cells and T.cell_of(f) != but]


def _two_levels(program, x) -> bool:
    t = program.tree(x)
    return t is not None and T.if_parts(t) is not None


def _term(program, x, out, prev, sp) -> None:
    """One cell term of the net force: the drag (reads the previous speed squared), the
    thrust (an IF on the time, or a positive value), a weight cell."""
    tree = T.unwrap(program.tree(x))         # a display guard's condition is no input
    if tree is None:
        return
    if "drag" not in out and (T.squares(tree, prev) or T.squares(tree, sp)):
        out["drag"] = x
        return
    if "drag" not in out and prev in T.cells(tree):
        out["drag"] = x          # drag proportional to V: named by the comparison
        return
    if "drag" not in out and any(                     # -k V2 over a V^2 helper column
            program.is_formula(y) and T.squares(program.tree(y), prev)
            for y in T.cells(tree) if y[0] == x[0] and program.tree(y) is not None):
        out["drag"] = x
        return
    v = program.value(x)
    if "thrust" not in out and (isinstance(v, float) and v >= 0 or T.if_parts(tree)) and \
            not _mass_times_g(program, tree):
        out["thrust"] = x
        return
    out.setdefault("_weight", x)


def weight_over_g(program, x, nums):
    """The g cell where the acceleration's divisor x is a weight it turns back into a mass,
    F g / W: x multiplies by the g cell the acceleration also multiplies by (``nums``, its
    numerator's cells); else None."""
    tree = program.tree(x)
    if tree is None:
        return None
    mine = {T.cell_of(f) for f in T.factors(tree)[0] if T.is_cell(f)}
    return next((y for y in nums if _g_like(program.value(y)) and y in mine), None)


#: the values g may be typed with (m/s^2, ft/s^2)
G_VALUES = ((9.7, 9.9), (32.0, 32.3))


def _g_like(v) -> bool:
    return isinstance(v, float) and any(lo <= abs(v) <= hi for lo, hi in G_VALUES)


def _mass_times_g(program, tree) -> bool:
    """Whether a net-force term is a mass times g, whatever its sign (+m g in a coast table
    is the weight with the wrong sign, not the thrust): a product of two cells, one of them
    holding a value of g."""
    m = T.monomial(tree)
    if m is None or abs(abs(m[0]) - 1.0) > 1e-12 or len(m[1]) != 2 or \
            any(e != 1.0 for e in m[1].values()):
        return False
    vals = [program.value(c) for c in m[1]]
    if not all(isinstance(v, float) for v in vals):
        return False
    g_like = [_g_like(v) for v in vals]
    return g_like.count(True) == 1


def _reads_square(program, tree, prev, sp):
    if tree is None:
        return None
    for y in T.cells(tree):
        if program.is_formula(y):
            yt = program.tree(y)
            if yt is not None and (T.squares(yt, prev) or T.squares(yt, sp)):
                return y
    return None


def _is_comparison(n) -> bool:
    return n[0] == "op" and n[1] in ("<", "<=", ">", ">=")


def _rises(program, y, scells, m) -> bool:
    """Whether the cell at y's place in the next row holds more than y: a time rises, an
    impulse left (the thrust's IF compares it too) falls. True where the next row has no
    number there (the table's last row, another sheet's layout)."""
    if m + 1 >= len(scells) or scells[m + 1][0] != scells[m][0]:
        return True
    dr, dc = scells[m + 1][1] - scells[m][1], scells[m + 1][2] - scells[m][2]
    a, b = program.value(y), program.value((y[0], y[1] + dr, y[2] + dc))
    return not (isinstance(a, float) and isinstance(b, float)) or b > a


def _time_like(program, y, scells, chain_cells, where) -> bool:
    """A cell holding this row's time: rising with the index (a chain, n x dt, typed)."""
    if y in scells:
        return False
    v = program.value(y)
    return isinstance(v, float) and v >= 0


def fill(program, t, key, cell, m, a, b, orient) -> None:
    """Column ``key`` of indices a..b: the cell at cell's place relative to the speed cell
    of index m, on the speed cell's own row (a column found on the row before, as the
    acceleration an explicit Euler speed reads, is moved to the row of its speed)."""
    if key.startswith("_"):
        return
    spd = t.cells["speed"]
    s0 = spd[m]
    if m >= 1 and line(cell, orient)[1] == line(spd[m - 1], orient)[1] and \
            line(cell, orient)[1] != line(s0, orient)[1]:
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
