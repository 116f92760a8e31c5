"""A table's time column where no row formula reads it (a burn table of constant thrust, a
coast table of its own): a chain that steps by a Δt cell beside the speed cells, or the cells
there that hold n x Δt, block by block."""

from __future__ import annotations

from .chains import alignment, inc_cells, line, line_index, orientation


def time_by_chain(program, t, chains, where, s, h) -> None:
    """A time column not read by the row's formulas (a burn table of constant thrust): the
    chain beside the speed cells that steps by dt, or the cells beside them that hold n x dt."""
    col = t.cells["time"]
    if sum(1 for x in col if x is not None) >= 0.8 * len(col):
        return
    spd = t.cells["speed"]
    lines = None                   # the speed cells' lines, made once for every chain
    for i, (cells, incs) in enumerate(chains):
        if i in (s, h):
            continue
        if not any(x in t.dt_cells for inc in incs[1:3] for x in inc_cells(inc)):
            continue
        lines = lines or line_index(spd)
        shift = alignment(spd, cells, lines)   # T(n - shift) sits on the row of S(n)
        # on the line of S(n): the same sheet and row (a column layout) or column
        k = 1 if lines[0] == "column" else 2
        hits = 0
        cand = [None] * len(spd)
        for n in range(max(shift, 0), min(len(spd), len(cells) + shift)):
            sx, x = spd[n], cells[n - shift]
            if x[k] == sx[k] and x[0] == sx[0]:
                cand[n] = x
                hits += 1
        if hits >= 0.8 * len(spd):
            t.cells["time"] = [o or c for c, o in zip(cand, col)]
            return
        for a, b, _ in t.blocks:        # ... or a block's own: a coast table's time chain
            if sum(1 for i in range(a, b + 1) if cand[i] is not None) >= 0.8 * (b - a + 1):
                for i in range(a, b + 1):
                    col[i] = col[i] or cand[i]
    time_by_step(program, t, where)


def time_by_step(program, t, where) -> None:
    """A time column computed from a step column (t = n x dt, n counting 0, 1, 2 ...) that no
    row formula reads: in each block, the formula cells at one place relative to the speed
    cells that read a dt cell and step by its value from row to row (the place and the step
    are the block's own: a coast table beside the burn table has its own time column, and
    may step by a coast step of its own)."""
    col = t.cells["time"]
    dts = [x for x in t.dt_cells if isinstance(program.value(x), float) and program.value(x)]
    if not dts:
        return
    spd = t.cells["speed"]
    orient = orientation(spd)
    mine = t.all_cells() | set(where)
    for a, b, m in t.blocks:
        if b - a < 2 or all(col[i] is not None for i in range(a, b + 1)):
            continue
        for dt_cell in dts:
            best = _block_time(program, t, where, mine, orient, (a, b, m), dt_cell)
            if best is not None:
                for i, x in zip(range(a, b + 1), best):
                    col[i] = col[i] or x
                break


def _block_time(program, t, where, mine, orient, block, dt_cell):
    """The cells of block (a, b, m) that hold its time, stepping by dt_cell's value; None."""
    a, b, m = block
    col, spd, dt = t.cells["time"], t.cells["speed"], program.value(dt_cell)
    s0 = spd[m]
    row = line(s0, orient)
    offsets = [(x[1] - s0[1], x[2] - s0[2])
               for x in ((s0[0], r, c) for r, c in program.formula_cells(s0[0]))
               if line(x, orient) == row and x not in mine and dt_cell in program.reads(x)]
    # ... or typed there, as a fill series (0, 0.05, 0.1 ...) that no formula reads
    offsets += [(x[1] - s0[1], x[2] - s0[2]) for x in _typed_on(program, s0, orient)
                if x not in mine]
    before = program.value(col[a - 1]) if a >= 1 and col[a - 1] is not None else None
    start = before + dt if isinstance(before, float) else 0.0
    best = None
    for dr, dc in set(offsets):
        cells = [(spd[i][0], spd[i][1] + dr, spd[i][2] + dc) for i in range(a, b + 1)]
        vals = [program.value(x) for x in cells]
        # typed or formulas; a typed 0 may start a column of formulas
        typed = not program.is_formula(cells[1])
        if all(program.is_formula(x) != typed and isinstance(v, float) and v >= 0
               for x, v in zip(cells[1:], vals[1:])) and isinstance(vals[0], float) and \
                all(abs(v2 - v1 - dt) <= 1e-9 * max(1.0, abs(v2))
                    for v1, v2 in zip(vals, vals[1:])):
            # the block's time goes on from the block before (the first from 0)
            rank = (abs(vals[0] - start), abs(dr) + abs(dc), (dr, dc))
            if best is None or rank < best[0]:
                best = (rank, cells)
    return best[1] if best is not None else None


def _typed_on(program, s0, orient) -> list:
    """The typed numbers on the line of the speed cell s0 (its row, in a column layout), a
    few cells either side."""
    sheet, r, c = s0
    near = [(sheet, r, c + k) for k in range(-12, 13) if k] if orient == "column" else \
        [(sheet, r + k, c) for k in range(-12, 13) if k]
    return [x for x in near if x[1] >= 1 and x[2] >= 1 and not program.is_formula(x) and
            isinstance(program.value(x), float)]
