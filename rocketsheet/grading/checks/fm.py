"""Fehskens-Malewicki part (method 3): the closed-form results from the sheet's own inputs."""

from __future__ import annotations

import dataclasses
import re

from ...errors import InvalidInputs, NoSolution
from ...model import solver
from ...sheets import layout
from .. import formula, rubric
from .common import given_as_input, no_sheet, read_inputs, sheet_for
from .simplified import _by_value, mark_downstream

PART = "fm"
TITLE = "Fehskens-Malewicki"


def check(ctx, base) -> None:
    L = layout.FEHSKENS_MALEWICKI
    W = rubric.FM_CHECKS
    rep = ctx.report
    sheet = sheet_for(ctx, L, ("fehskens", "malewicki", "method 3", "metodo 3",
                               "closed form"))
    s_sheet, roles = by_structure(ctx)
    if s_sheet is not None and (sheet is None or ctx.labels.by_name("Apogee_FM") is None):
        sheet = s_sheet
    results = [c for c in L.results() if c.result]
    if sheet is None:
        no_sheet(rep, PART, [(f"{TITLE}: {c.label}",
                              W["apogee"] if c.key == "apogee" else W["result"])
                             for c in results],
                 "no Fehskens-Malewicki sheet found: looked for the defined names of the "
                 "template and a sheet named Fehskens-Malewicki.",
                 "not checked: no Fehskens-Malewicki sheet.")
        rep.add(f"{TITLE}: inputs", None, None, None, None, False, "not checked: no sheet.",
                category=PART, part=PART, weight=W["inputs"]).downstream = True
        return
    p, found, missing = read_inputs(ctx, sheet, L, base, roles=roles, needed=(
        "total_impulse_ns", "burn_time_s", "rest_mass_kg", "propellant_mass_kg",
        "diameter_m", "drag_coefficient", "air_density_kgm3", "g_mps2"))
    ok_inputs = p is not None and not missing
    reads = any(ctx.is_formula(f) for k, f in found.items() if k in {c.key for c in results})
    rep.add(f"{TITLE}: inputs", sheet, None, None, None, ok_inputs and reads,
            (f"could not read {', '.join(missing)} on sheet {sheet!r}" if not ok_inputs else
             "inputs read" if reads else "no result is programmed yet."),
            category=PART, part=PART, weight=W["inputs"])
    p = p or base
    try:
        r = solver.fehskens_malewicki(p)
    except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError):
        r = solver.fehskens_malewicki(base)
    values = dataclasses.asdict(r) | {"launch_mass_kg": p.launch_mass_kg, "area_m2": p.area_m2}
    claimed = {(f.sheet, f.row, f.col) for f in found.values()}
    wrong: dict = {}
    for c in results:
        f = found.get(c.key)
        if f is not None and given_as_input(L, c, found):
            continue
        if c.key in ("m0", "area") and f is None:
            continue        # given directly as inputs
        expected = values[c.result]
        if f is None:
            f = _by_value(ctx, sheet, expected, claimed)
            if f is not None:
                claimed.add((f.sheet, f.row, f.col))
        if f is None and c.key == "apogee_time":
            tc = next((x for x in rep.checks if x.name == f"{TITLE}: Coast time tc"), None)
            ctx.follow(PART, TITLE, c.label, tc, W["result"], "time-of-apogee cell")
            continue
        if c.key == "apogee" and f is not None:
            ctx.apogees[PART] = f
        chk = ctx.check_value(PART, TITLE, c.label, f, expected, c.unit,
                              weight=W["apogee"] if c.key == "apogee" else W["result"])
        if f is not None and not chk.passed:
            mark_downstream(ctx, chk, f, wrong)
            wrong[(f.sheet, f.row, f.col)] = chk


#: FM result cells by what their formula does (applied in order; first match wins)
_SHAPES = (("yb", r"LN\(COSH\("), ("vb", r"TANH\("), ("tc", r"ATAN\("),
           ("q", r"^=(SQRT\(|\().*-.*(\)|\^\(?0?\.5\)?)$"),
           ("yc", r"LN\("))
#: what each of _SHAPES needs: a formula with none of these matches none of them
_ANY_SHAPE = re.compile(r"LN\(|TANH\(|ATAN\(|^=(SQRT\(|\()")


def by_structure(ctx):
    """The appendix's cells by their functions (LN(COSH(...)) is yb, TANH vb, ATAN tc, ...),
    and its inputs as the cells those formulas read that the numerical part identified."""
    from ..locate import Found
    for sheet, sd in ctx.wb.sheets.items():
        cells = {}
        # only a formula the prefilter admits can match a shape (stripping string literals
        # never makes a match, so it is tested on the text before that)
        candidates = [(k, text) for k, text in sd.formulas.items()
                      if "(" in text and _ANY_SHAPE.search(text.upper().replace(" ", ""))]
        for (r, c), text in sorted(candidates):
            t = formula.strip_strings(text).upper().replace(" ", "")
            for key, pat in _SHAPES:
                if key not in cells and re.search(pat, t):
                    cells[key] = (sheet, r, c)
                    break
        if "yb" not in cells or "vb" not in cells:
            continue
        refs = {k: formula.cell_refs(ctx.wb, sheet, sd.formulas[(v[1], v[2])])
                for k, v in cells.items()}
        # apogee = yb + yc; time = tb + tc
        for (r, c), text in sorted(sd.formulas.items()):
            rr = formula.cell_refs(ctx.wb, sheet, text)
            if cells.get("yc") and cells["yb"] in rr and cells["yc"] in rr and len(rr) == 2:
                cells.setdefault("apogee", (sheet, r, c))
            if cells.get("tc") and cells["tc"] in rr and len(rr) == 2:
                cells.setdefault("apogee_time", (sheet, r, c))
        derived = {}
        for x in {y for v in refs.values() for y in v}:
            if x[0] == sheet and (x[1], x[2]) in sd.formulas and x not in cells.values():
                derived[x] = sd.formulas[(x[1], x[2])]
        for x, text in derived.items():
            t = text.upper().replace(" ", "")
            if ("0.5" in t or "/2" in t) and "*" in t and "-" not in t and "^" not in t:
                cells.setdefault("k", x)
            elif "/2" in t and "-" in t:
                cells.setdefault("m", x)
            elif "-" in t:
                cells.setdefault("mb", x)
            elif "/" in t:
                cells.setdefault("f", x)
        out = {}
        for k, x in cells.items():
            lab, un = ctx.labels.label_for(*x)
            out[k] = Found(x[0], x[1], x[2], "role", lab, un)
        # inputs: the cells these formulas read that the numerical part knows by role
        known = getattr(ctx, "input_cells", {})
        keymap = {"rest": "m_rest", "payload": "payload", "mp": "mp", "impulse": "impulse",
                  "burn_time": "burn_time", "diameter": "diameter", "rho": "rho", "cd": "cd",
                  "g": "g", "m0": "m0", "area": "area"}
        todo = [y for v in cells.values() for y in formula.cell_refs(
            ctx.wb, v[0], ctx.wb.sheets[v[0]].formulas.get((v[1], v[2]), ""))]
        seen = set()
        while todo:
            x = todo.pop()
            if x in seen:
                continue
            seen.add(x)
            if x in known and keymap.get(known[x]) and keymap[known[x]] not in out:
                lab, un = ctx.labels.label_for(*x)
                out[keymap[known[x]]] = Found(x[0], x[1], x[2], "role", lab, un)
            text = ctx.wb.sheets[x[0]].formulas.get((x[1], x[2])) if x[0] in ctx.wb.sheets \
                else None
            if text:
                todo.extend(formula.cell_refs(ctx.wb, x[0], text))
        return sheet, out
    return None, {}
