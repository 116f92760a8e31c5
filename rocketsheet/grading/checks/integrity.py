"""Integrity: cached values that differ from the recomputed ones, references to other files.

These fail the verdict and are reported; they weigh nothing in the score by default (the
recomputed values are what is graded), a grader may give ``integrity`` a weight.
"""

from __future__ import annotations

from ...engine.address import cell_ref
from ..report import fmt, is_num

PART = "integrity"


def _values_at(ev, sheet, keys) -> list:
    """[ev.get(sheet, r, c) for (r, c) in keys]."""
    at = getattr(ev, "values_at", None)
    return at(sheet, keys) if at is not None else [ev.get(sheet, r, c) for r, c in keys]


def check(ctx) -> None:
    rep = ctx.report
    stale = []
    for title, sd in ctx.wb.sheets.items():
        cached_of = sd.cached
        keys = list(cached_of)
        values = _values_at(ctx.ev, title, keys)
        if list(cached_of.values()) == values:
            continue        # every cell equal (==, which the loop's tests all imply)
        for key, v in zip(keys, values):
            cached = cached_of[key]
            if cached is None:
                continue
            if type(cached) is type(v) and cached == v:     # the common case: agreed
                continue
            if is_num(cached) and is_num(v):
                if abs(cached - v) > max(1e-9, 1e-9 * abs(v)):
                    stale.append((title, key, cached, v))
            elif isinstance(cached, str) and isinstance(v, str) and cached != v:
                stale.append((title, key, cached, v))
    if stale:
        t, (r, c), cached, v = stale[0]
        rep.add("cached values", t, cell_ref(r, c), v, cached, False,
                f"{len(stale)} cached value(s) differ from the recomputed ones (first "
                f"{t}!{cell_ref(r, c)}: stored {fmt(cached)}, recomputed {fmt(v)}): stale, or "
                "edited by hand.", category="integrity", part=PART,
                diagnosis="cached values edited or stale")
    elif any(v is not None for sd in ctx.wb.sheets.values() for v in sd.cached.values()):
        rep.add("cached values", None, None, None, None, True,
                "cached values agree with the recomputed ones", category="integrity",
                part=PART)
    for sheet, ref, text in ctx.ev.external_refs:
        where = f"{sheet}!{ref}" if sheet and ref else "the workbook"   # names, link parts
        rep.add("external reference", sheet, ref, None, text, False,
                f"{where} refers to another file ({text[:80]}); it was not opened and "
                "evaluates to #REF!", category="integrity", part=PART)
    if ctx.wb.external_links and not ctx.ev.external_refs:
        rep.add("external links", None, None, None, len(ctx.wb.external_links), False,
                f"the workbook links {len(ctx.wb.external_links)} other file(s) "
                "(xl/externalLinks); they were not opened", category="integrity", part=PART)
