"""Inputs one part reads from another cell than the rest of the workbook agrees on.

A team that keeps two candidates for one input on the Numerical sheet (the body's Cd and the
Cd with the launch lug) and whose table reads the one that neither the Fehskens-Malewicki nor
the Web part uses, while the other sits unread beside it, has pointed the table at the wrong
input cell. A table that types a number inside its formulas for an input (the burnout mass
as =B5-0.0471) while the input's own labelled cell (the propellant, 0.021 kg) sits unread
on its sheet has typed the wrong number. Judged on its own inputs the table is right, so
only these checks tell.
"""

from __future__ import annotations

from ..engine.address import cell_name, parse_ref
from . import rubric
from . import trees as T
from .locate import normalise
from .report import fmt, is_num
from .roles import label_of
from .vocabulary import names

#: roles every part reads in the same units
SHARED = ("cd", "rho", "diameter")


def check(ctx) -> None:
    roles = ctx.report.input_roles
    mine = roles.get("numerical") or []
    others = [roles.get(p) or [] for p in ("fm", "web")]
    if not mine or not all(others):
        return
    prog = ctx.program
    for role in SHARED:
        used = [r for r in mine if r["role"] == role and r["cell"]]
        theirs = [[r["si"] for r in o if r["role"] == role] for o in others]
        if len(used) != 1 or any(len(t) != 1 or not is_num(t[0]) for t in theirs):
            continue
        v, w = used[0]["si"], theirs[0][0]
        if not (is_num(v) and w) or not _same(theirs[1][0], w) or _same(v, w):
            continue
        sheet = used[0]["cell"].rsplit("!", 1)[0].strip("'")
        sd = ctx.wb.sheets.get(sheet)
        for (r, c), value in sorted(sd.constants.items()) if sd is not None else ():
            x = (sheet, r, c)
            if not is_num(value) or not _same(float(value), w) or any(
                    y[0] not in ctx.report_sheets for y in prog.readers([x])):
                continue
            label = label_of(prog, x) or ""
            words = normalise(label)[0]
            if not (names(role, words) or names(role, words.split(" ")[0])):
                continue
            msg = (f"The table reads the {role_name(role)} from {used[0]['cell']} "
                   f"({used[0]['label'] or role_name(role)}, {fmt(v)}), while "
                   f"{cell_name(*x)} ({label}, {fmt(w)}) beside it is the "
                   f"{role_name(role)} the Fehskens-Malewicki and Web parts use, and no "
                   "formula reads it: the table reads the wrong input cell.")
            ctx.report.add(f"Numerical: {role_name(role)}", x[0], cell_name(*x).split("!")[1],
                           w, v, False, msg, category="numerical", part="numerical",
                           weight=rubric.NUMERICAL_CHECKS["inputs"], diagnosis=msg)
            break


def check_typed(ctx) -> None:
    """The Numerical table's burnout mass, a formula of the launch mass and a typed number
    (=B5-0.0471), where the propellant input's own labelled cell on its sheet, which no
    formula reads, gives another burnout mass: the wrong number typed for the propellant."""
    mine = {r["role"]: r for r in ctx.report.input_roles.get("numerical") or []}
    mb = mine.get("mb")
    prog = ctx.program
    if mb is None or not mb["cell"] or "mp" in mine or not is_num(mb["si"]):
        return
    sheet, ref = mb["cell"].rsplit("!", 1)        # cell_name's "Sheet!B7", unquoted
    x_mb = (sheet,) + parse_ref(ref)
    m0 = sum(r["si"] for k, r in mine.items() if k in ("m0", "rest", "payload"))
    if not prog.is_formula(x_mb) or not m0 or not [
            n for n in T.numbers(prog.tree(x_mb)) if n not in (0.0, 1.0, 2.0)]:
        return
    sd = ctx.wb.sheets.get(sheet)
    for (r, c), value in sorted(sd.constants.items()) if sd is not None else ():
        x = (sheet, r, c)
        if not is_num(value) or prog.readers([x]):
            continue
        label = label_of(prog, x) or ""
        words = normalise(label)[0]
        if not (names("mp", words) or names("mp", words.split(" ")[0])) or \
                _same(m0 - float(value), mb["si"]):
            continue
        text = prog.formula(x_mb) or ""
        text = text if len(text) <= 60 else text[:57] + "..."
        msg = (f"The burnout mass {mb['cell']} ({text}) is {fmt(mb['si'])} kg, "
               f"the launch mass less {fmt(m0 - mb['si'])} kg typed in its formula, while "
               f"the propellant input {cell_name(*x)} ({label}, {fmt(float(value))} kg), "
               f"which no formula reads, gives {fmt(m0 - float(value))} kg: the burnout mass "
               "subtracts a typed number (the engine's whole mass?), not the propellant.")
        ctx.report.add("Numerical: burnout mass", sheet, ref, m0 - float(value), mb["si"],
                       False, msg, category="numerical", part="numerical",
                       weight=rubric.NUMERICAL_CHECKS["inputs"], diagnosis=msg)
        return


def role_name(role) -> str:
    return {"cd": "Cd", "rho": "air density", "diameter": "diameter"}[role]


def _same(a, b) -> bool:
    return abs(a - b) <= 1e-9 * max(1.0, abs(b))
