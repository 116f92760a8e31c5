"""Mistakes one cell of a table shows: it reads a row other than the one before it, it reads
the previous row's value where the scheme takes its own row's, or it converts to feet or mph
inside a formula that works in metres.

A table cut into blocks (a burn table, then a coast table under its own heading) is one table
joined through the first cell of each block: that cell must read the last row of the block
before. A first coast row that reads the speed two rows up skips the last burn row; every cell
of the coast block is then right for its own inputs, and only that one cell says why.
"""

from __future__ import annotations

from ...engine.address import cell_name
from ...model.units import FT_PER_M, M_PER_FT, MPH_PER_MPS, MPS_PER_MPH
from ..report import fmt
from .. import trees as T
from ..roles import label_of


def skipped_row(t, prog, key: str, i: int, ref=None) -> str | None:
    """Why cell ``i`` of column ``key`` of table ``t`` is wrong where it reads a column of the
    table at an earlier row than the one before it, while the table's next row reads the row
    before it; None otherwise. ``ref`` (the reference flight) says whether the row coasts."""
    col = t.column(key)
    x = col[i] if 0 <= i < len(col) else None
    if x is None or not prog.is_formula(x) or i < 2:
        return None
    where = {}
    for k, cs in t.cells.items():
        for n, y in enumerate(cs):
            if y is not None:
                where[y] = (k, n)
    for y in T.cells(prog.tree(x)):
        k, n = where.get(y, (None, None))
        if k is None or n >= i - 1:
            continue
        prev = t.column(k)[i - 1]
        if prev is None or not _reads_row_before(t, prog, col, i + 1, k, where):
            continue
        back = i - n
        head = label_of(prog, y) or k
        first = _block_start(col, i)
        block = ("the first row of the coast block" if _coasting(ref, i) else
                 "the first row of its block") if first else "a row of the table"
        return (f"{cell_name(*x).split('!')[1]}, {block}, reads {cell_name(*y).split('!')[1]} "
                f"({head}), {back} rows back, instead of {cell_name(*prev).split('!')[1]}, the "
                f"previous row: it skips the row{'s' if back > 2 else ''} between")
    return None


def _reads_row_before(t, prog, col, j, k, where) -> bool:
    """Whether cell ``j`` of the column reads column ``k`` at row j - 1."""
    x = col[j] if 0 <= j < len(col) else None
    if x is None or not prog.is_formula(x):
        return False
    return any(where.get(y) == (k, j - 1) for y in T.cells(prog.tree(x)))


def _block_start(col, i) -> bool:
    """Whether cell ``i`` is not next to cell i - 1 on the sheet (a new block starts)."""
    a, b = col[i - 1], col[i]
    return a is None or a[0] != b[0] or abs(a[1] - b[1]) + abs(a[2] - b[2]) != 1


def _coasting(ref, i) -> bool:
    thrust = getattr(ref, "thrust_n", None)
    return thrust is not None and i < len(thrust) and float(thrust[i]) == 0.0


#: typed factors of another unit, each within 0.2 % (3.281, 0.305, 2.237, 0.447)
_UNIT_FACTORS = ((FT_PER_M, "metres to feet", "a length in feet"),
                 (M_PER_FT, "feet to metres", "a length in metres taken as feet"),
                 (MPH_PER_MPS, "m/s to mph", "a speed in mph"),
                 (MPS_PER_MPH, "mph to m/s", "a speed in m/s taken as mph"))


def typed_unit_factor(prog, x) -> str | None:
    """Why cell ``x`` is wrong where its formula holds a typed factor of another unit (a
    density of the altitude times 3.281, in feet); None otherwise."""
    if x is None or not prog.is_formula(x):
        return None
    for v in T.numbers(prog.tree(x)):
        for factor, what, wrong in _UNIT_FACTORS:
            if v > 0 and abs(v / factor - 1) < 2e-3:
                return (f"{cell_name(*x).split('!')[1]}'s formula multiplies by a typed "
                        f"{fmt(v)}, {what} ({prog.formula(x)}): {wrong}, where the formula "
                        "works in SI units")
    return None


#: (column, column it reads) that the reference scheme takes from the row's own values
SAME_ROW = {("alt", "acc"), ("alt", "speed"), ("height", "speed"), ("speed", "acc"),
            ("acc", "net"), ("acc", "mass"), ("net", "drag"), ("net", "thrust"),
            ("net", "mass")}
#: a column's quantity in words
WORDS = {"acc": "acceleration", "speed": "speed", "alt": "altitude", "height": "height",
         "net": "net force", "mass": "mass", "drag": "drag", "thrust": "thrust"}


def previous_row_read(t, prog, key: str, i: int) -> str | None:
    """Why cell ``i`` of column ``key`` is wrong where it reads another column's previous
    row that the reference scheme takes from the row's own (Figure 31's 1/2 a dt^2 with the
    acceleration of the row before); None otherwise."""
    col = t.column(key)
    x = col[i] if 0 <= i < len(col) else None
    if x is None or not prog.is_formula(x) or i < 1:
        return None
    refs = T.cells(prog.tree(x))
    for k, cs in t.cells.items():
        if (key, k) not in SAME_ROW or i >= len(cs) or cs[i - 1] is None or cs[i] is None:
            continue
        if cs[i - 1] in refs and cs[i] not in refs:
            y, own = cs[i - 1], cs[i]
            return (f"{cell_name(*x).split('!')[1]} reads {cell_name(*y).split('!')[1]}, the "
                    f"previous row's {WORDS[k]}, where the {WORDS.get(key, key)} takes this "
                    f"row's {WORDS[k]} ({cell_name(*own).split('!')[1]})")
    return None
