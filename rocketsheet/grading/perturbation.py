"""Inputs by behaviour: which typed number of a small program plays which role, found by
what it does to the results. Each candidate (a typed number the program reads) is moved by a
small step and the program run again; the direction its results move in is compared with the
direction the reference's results move in when each role moves: the role whose direction it
follows (cosine above a threshold) is its role, its share of the move says its unit."""

from __future__ import annotations

import math

from ..errors import InvalidInputs, NoSolution
from . import trees as T
from .report import is_num


#: the values a typed number may have for each role, in any unit a team types it in
#: (kg or g, m or cm or in, SI or US customary)
RANGES = {"mo": (0.005, 5000.0), "mp": (0.0005, 500.0), "impulse": (0.5, 2000.0),
          "burn_time": (0.05, 20.0), "g": (9.0, 33.5), "k": (1e-7, 5.0)}


def _plausible(role, v) -> bool:
    lo, hi = RANGES.get(role, (0.0, float("inf")))
    return lo <= abs(v) <= hi


def leaves(program, anchors, skip=()) -> list:
    """The inputs of a small program: the cells its formulas read that it does not compute
    itself (typed numbers; a formula that reads no cell, ``=51/1000``, which is a typed
    number written as a formula; cells computed on another sheet, taken as they are there: a
    link to the numerical sheet's launch mass is the launch mass)."""
    sheets = {x[0] for x in anchors}
    region, todo, out = set(), list(anchors), set()
    while todo:
        x = todo.pop()
        if x in region:
            continue
        region.add(x)
        for y in program.reads(x):
            if y in skip:
                continue
            if program.is_formula(y) and not program.reads(y):
                if is_num(program.value(y)):
                    out.add(y)
            elif program.is_formula(y) and y[0] in sheets and not _link(program, y):
                todo.append(y)
            elif is_num(program.value(y)):
                out.add(y)
    # a link whose cell the program also reads directly is that cell, not an input of its
    # own (tb = Numerical!B11 beside F = Numerical!B10/Numerical!B11): moving the cell moves
    # the link with it, as it moves the burn time on every row that reads it
    linked = {y for y in out if _link(program, y) and T.cell_of(program.tree(y)) in out}
    return sorted(out - linked)


def _link(program, y) -> bool:
    t = program.tree(y)
    return t is not None and T.is_cell(t) and t[1] != y[0]

#: relative step of each perturbation
STEP = 1e-3


#: a response this many times larger or smaller than the reference's is not that role's
SIZE_RATIO = 3.0


def perturbation_roles(program, candidates, outputs, roles: dict, p0, base_outputs,
                       threshold: float = 0.97) -> dict:
    """{cell: (role, share, similarity)} of the typed numbers whose perturbation moves the
    outputs as the reference's role does. ``roles``: role -> a function of Inputs giving the
    Inputs with that role moved by STEP (relative); ``base_outputs(p)``: the reference's
    outputs (aligned with the ``outputs`` cells)."""
    ref0 = base_outputs(p0)
    dirs = {}
    for role, move in roles.items():
        try:
            r1 = base_outputs(move(p0))
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            continue
        dirs[role] = [(b - a) / a / STEP if a else 0.0 for a, b in zip(ref0, r1)]
    own = [program.value(x) for x in outputs]
    # a candidate computed from another (a mass = weight / g on an inputs sheet in US units)
    # is held at its value while that other one moves: each response is the candidate's own
    feeds = {y: program.precedents([y]) for y in candidates if program.is_formula(y)}
    out = {}
    for c in candidates:
        v = program.value(c)
        if not is_num(v) or v == 0:
            continue
        moved = {c: v * (1 + STEP)}
        hold = {y: program.value(y) for y, pre in feeds.items() if y != c and c in pre}
        vals = program.rerun({}, {**hold, **moved}) if program.is_formula(c) else \
            program.rerun(moved, hold or None)
        resp = []
        for x, a in zip(outputs, own):
            b = vals.get(x)
            resp.append((b - a) / a / STEP if is_num(a) and is_num(b) and a else 0.0)
        norm = math.sqrt(sum(x * x for x in resp))
        if norm < 1e-6:
            continue
        fits = []
        for role, d in dirs.items():
            dn = math.sqrt(sum(x * x for x in d))
            if dn < 1e-9 or not _plausible(role, v):
                continue
            cos = sum(a * b for a, b in zip(resp, d)) / (norm * dn)
            share = sum(a * b for a, b in zip(resp, d)) / (dn * dn)
            fits.append((role, share, cos))
        # outputs that all move one way (every Simplified result grows with the impulse and
        # shrinks with the mass) leave several roles at the same direction: of those, the one
        # whose response is as large as the reference's (relative moves and responses, so
        # whatever the unit) is the role; the direction alone decides among the others
        aligned = [f for f in fits if f[2] > threshold]
        sized = [f for f in aligned if 1 / SIZE_RATIO <= f[1] <= SIZE_RATIO]
        best = max(sized or aligned, key=lambda f: f[2], default=None)
        if best is not None:
            out[c] = best
    return out
