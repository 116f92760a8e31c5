"""Comparison part (Table 2): each method's apogee linked live from its sheet.

A row passes when its cell is a formula that refers to the cell the method's part found as its
apogee (directly, or through a defined name); its value is graded in that method's part.
"""

from __future__ import annotations

from ...sheets import layout
from .. import formula, rubric
from ..locate import words

PART = "comparison"
TITLE = "Comparison"


def check(ctx, base) -> None:
    W = rubric.COMPARISON_CHECKS["row"]
    rep = ctx.report
    sheet = sheet_for(ctx, None, ("comparison", "comparacion", "table 2", "tabla 2",
                                  "summary", "results", "resumen"))
    rows = layout.COMPARISON_ROWS
    if sheet is None:
        no_sheet(rep, PART, [(f"{TITLE}: {label}", W) for label, *_ in rows],
                 "no Comparison sheet found: looked for a sheet named Comparison (Table 2).",
                 "not checked: no Comparison sheet.")
        return
    sd = ctx.wb.sheets[sheet]
    parts = {"Apogee_Simplified": "simplified", "Apogee_Numerical": "numerical",
             "Apogee_FM": "fm", "Apogee_Web": "web"}
    for label, name, *_ in rows:
        target = ctx.apogees.get(parts[name]) or ctx.labels.by_name(name)
        cell = None
        for (r, c), text in sorted(sd.formulas.items()):
            if target is None:
                break
            for ref in formula.refs(ctx.wb, sheet, text):
                if ref.is_cell and (ref.sheet, ref.r1, ref.c1) == (target.sheet, target.row,
                                                                   target.col):
                    cell = (r, c)
                    break
            if cell:
                break
        if target is None:
            rep.add(f"{TITLE}: {label}", sheet, None, None, None, False,
                    f"{label}: the method's apogee cell ({name}) was not found, so the row "
                    "cannot link it.", category=PART, part=PART, weight=W)
        elif cell is None:
            rep.add(f"{TITLE}: {label}", sheet, None, None, None, False,
                    f"{label}: no formula on sheet {sheet!r} refers to {target.where} "
                    f"({name}): not linked.", category=PART, part=PART, weight=W)
        else:
            ref = formula.where(sheet, *cell)
            rep.add(f"{TITLE}: {label}", sheet, ref.split("!")[1], None, None, True,
                    f"{label}: {ref} links {target.where}", category=PART, part=PART,
                    weight=W)


def sheet_for(ctx, sheet_layout, title_words: tuple, avoid=()) -> str | None:
    """The Comparison sheet: by its title (Table 2 is a sheet of links, found by name)."""
    for t in ctx.wb.sheets:
        w = words(t)
        if any(x in w for x in title_words) and not any(x in w for x in avoid):
            return t
    return None


def no_sheet(rep, part: str, slots, first: str, rest: str) -> None:
    """No Comparison sheet: one failing check per slot, the first saying what was looked
    for and the others marked as wrong only because of it."""
    for i, (name, weight) in enumerate(slots):
        c = rep.add(name, None, None, None, None, False, rest if i else first, category=part,
                    part=part, weight=weight)
        c.downstream = i > 0
