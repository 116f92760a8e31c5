"""π as a sheet types it. A team that writes 3.14159 (or 3.1416, 3.14) for π computes an area
that differs from π d²/4 in the sixth digit or so, and every drag, speed and height after it
differs as much: the method is right, the constant is rounded. The part is then judged on a
reference that uses the same π (the diameter scaled so that π d'²/4 is the sheet's p d²/4),
and the report says so; PI() gives every digit."""

from __future__ import annotations

import math

from . import trees as T

#: A number this close to π (relative) in a formula is π typed by hand (3.14 is 5e-4 off);
#: one closer than PI_DIGITS is π to every digit a double holds (3.14159265358979).
PI_CLOSE = 1e-3
PI_DIGITS = 1e-13
#: Cells looked at, at most, walking back from a part's cells (a table's chain is long).
MAX_CELLS = 5000
#: A cell reading more cells than this (a MAX over a column) is not followed back.
MAX_READS = 50


def typed_pi(program, cells) -> tuple[float, tuple] | None:
    """(value, cell) of the one hand-typed approximation of π that the formulas of ``cells``
    and of the formulas they read use; None if they use PI() (or no π), or two different
    ones."""
    seen: set = set()
    todo = list(cells)
    found: dict = {}
    while todo and len(seen) < MAX_CELLS:
        x = todo.pop()
        if x in seen or not program.is_formula(x):
            continue
        seen.add(x)
        tree = program.tree(x)
        if tree is None:
            continue
        for n in T.numbers(tree):
            if n and PI_DIGITS < abs(n / math.pi - 1) <= PI_CLOSE:
                found.setdefault(n, x)
        reads = program.reads(x)
        if len(reads) <= MAX_READS:
            todo.extend(reads)
    if len(found) != 1:
        return None
    return next(iter(found.items()))


def with_pi(p, value: float):
    """``p`` with its diameter scaled so that the reference's area π d²/4 is ``value`` d²/4."""
    return p.replace(diameter_m=p.diameter_m * math.sqrt(value / math.pi))


def note(title: str, value: float, cell: tuple) -> str:
    from ..engine.address import cell_name
    return (f"{title}: π is typed as {value:g} ({cell_name(*cell)}); the reference uses the "
            "same value (PI() gives every digit)")
