"""Reading a method's labelled cells by our defined names, else by label (the paper's label,
its aliases, and the patterns a team's own words take), and its inputs from them."""

from __future__ import annotations

import math
import re

from ...errors import InvalidInputs
from ...sheets import layout
from ..locate import Found, words
from ..report import is_num


def label_patterns(c: layout.Cell, extra=()) -> list[str]:
    pats = [re.escape(words(x)) for x in (c.label,) + c.aliases if words(x)]
    return pats + list(extra)


def find_cell(ctx, sheet: str | None, c: layout.Cell, extra=(), exclude_unit=None,
              taken=None) -> Found | None:
    f = ctx.labels.by_name(c.name)
    if f is not None and (sheet is None or f.sheet == sheet):
        return f
    if sheet is None:
        return None
    unit = c.unit.lower()
    hits = [h for h in ctx.labels.find(sheet, label_patterns(c, extra), exclude_unit=exclude_unit)
            if (taken is None or (h.sheet, h.row, h.col) not in taken)
            and not (h.unit == "mph" and unit != "mph") and not (unit == "mph" and h.unit
                                                                  not in ("mph", ""))]
    si = {"kg": "kg", "m": "m", "seconds": "s", "s": "s"}.get(unit)
    hits.sort(key=lambda h: 0 if h.unit == si else 1 if not h.unit else 2)
    return hits[0] if hits else None


def sheet_for(ctx, sheet_layout, title_words: tuple, avoid=()) -> str | None:
    """The sheet holding a method: by our defined names, else by its title."""
    if sheet_layout is not None:
        for c in sheet_layout.cells:
            f = ctx.labels.by_name(c.name)
            if f is not None:
                return f.sheet
    for t in ctx.wb.sheets:
        w = words(t)
        if any(x in w for x in title_words) and not any(x in w for x in avoid):
            return t
    return None


def no_sheet(rep, part: str, slots, first: str, rest: str) -> None:
    """The part's sheet was not found: one failing check per (name, weight) of ``slots``.
    The first says ``first`` (what was looked for); the others say ``rest`` and are marked
    as wrong only because of it."""
    for i, (name, weight) in enumerate(slots):
        c = rep.add(name, None, None, None, None, False, rest if i else first, category=part,
                    part=part, weight=weight)
        c.downstream = i > 0


def read_inputs(ctx, sheet, sheet_layout, base, extra: dict | None = None,
                needed=("total_impulse_ns", "burn_time_s", "rest_mass_kg"), roles=None):
    """(Inputs or None, found cells, missing labels) as the sheet holds them: cells found by
    their role in the formulas (``roles``) first, then by name and label."""
    extra = extra or {}
    found: dict[str, Found] = {}
    for c in sheet_layout.cells:         # our defined names first: they are exact
        f = ctx.labels.by_name(c.name)
        if f is not None and f.sheet == sheet:
            found[c.key] = f
    taken: set = {(f.sheet, f.row, f.col) for f in found.values()}
    for k, f in (roles or {}).items():
        if k not in found and (f.sheet, f.row, f.col) not in taken:
            found[k] = f
            taken.add((f.sheet, f.row, f.col))
    for c in sheet_layout.cells:
        if c.key in found:
            continue
        f = find_cell(ctx, sheet, c, extra.get(c.key, ()),
                      exclude_unit="ft" if c.unit not in ("ft", "feet") else None, taken=taken)
        if f is not None:
            found[c.key] = f
            taken.add((f.sheet, f.row, f.col))
    vals = {k: ctx.value(f) for k, f in found.items()}

    def num(key):
        v = vals.get(key)
        return float(v) if is_num(v) else None
    ch: dict = {}
    for c in sheet_layout.inputs():
        if c.param is None or c.kind == "text-input":
            continue
        v = num(c.key)
        if v is not None:
            u = found[c.key].unit
            v = v / {"g": 1000.0, "cm": 100.0, "mm": 1000.0, "ms": 1000.0}.get(u, 1.0) \
                if u in ("g", "cm", "mm", "ms") and c.unit in ("kg", "m", "s", "Seconds") else v
            ch[c.param] = abs(v) if c.param == "g_mps2" else v
    m0 = num("mo") if "mo" in vals else num("m0")
    if m0 is not None and m0 > 0 and "rest_mass_kg" in ch and abs(
            ch["rest_mass_kg"] + ch.get("payload_mass_kg", 0.0) - m0) > 1e-9 * m0 and \
            not _is_sum_of(ctx, found.get("mo") or found.get("m0"), found):
        # the launch mass cell adds more than the rest mass and payload found (Figure 31's
        # dry mass + casing + propellant): it is the launch mass
        ch["rest_mass_kg"], ch["payload_mass_kg"] = m0, 0.0
    if "rest_mass_kg" not in ch and m0 is not None:
        ch["rest_mass_kg"], ch["payload_mass_kg"] = m0, 0.0
    elif "rest_mass_kg" in ch and "payload_mass_kg" not in ch:
        ch["payload_mass_kg"] = 0.0
    mb = num("mb")
    if "propellant_mass_kg" not in ch and mb is not None and m0 is not None and \
            sheet_layout is not layout.SIMPLIFIED:
        ch["propellant_mass_kg"] = m0 - mb
    area = num("area")
    if "diameter_m" not in ch and area is not None and area > 0:
        ch["diameter_m"] = 2 * math.sqrt(area / math.pi)
    thrust = num("thrust_n") if "thrust_n" in vals else num("thrust")
    if "total_impulse_ns" not in ch and thrust and "burn_time_s" in ch:
        ch["total_impulse_ns"] = thrust * ch["burn_time_s"]
    if "burn_time_s" not in ch and thrust and "total_impulse_ns" in ch:
        ch["burn_time_s"] = ch["total_impulse_ns"] / thrust
    missing = [c.label for c in sheet_layout.inputs() if c.param in set(needed) - set(ch)]
    missing = list(dict.fromkeys(missing))
    try:
        p = base.replace(**ch)
    except InvalidInputs as e:
        return None, found, [f"inputs that describe a flight ({e})"]
    return p, found, missing


def given_as_input(sheet_layout, c, found: dict) -> bool:
    """A derived cell (launch mass, area, ...) whose sources the workbook does not have: the
    student typed it as an input, which is fine; its value is read as an input."""
    if not c.formula:
        return False
    keys = {x.key for x in sheet_layout.cells}
    sources = [k for k in re.findall(r"\{(\w+)\}", c.formula) if k in keys]
    return any(k not in found for k in sources)


def _is_sum_of(ctx, f, found) -> bool:
    """Is the launch-mass cell a formula over the rest-mass and payload cells found?"""
    if f is None:
        return False
    text = ctx.formula_text(f)
    if not text:
        return False
    from .. import formula
    refs = set(formula.cell_refs(ctx.wb, f.sheet, text))
    want = {(x.sheet, x.row, x.col) for k, x in found.items()
            if k in ("m_rest", "model_mass", "payload")}
    return bool(want) and want <= refs and len(refs) == len(want)
