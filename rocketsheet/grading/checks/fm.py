"""Fehskens-Malewicki part (method 3): the closed-form results from the sheet's own inputs."""

from __future__ import annotations

import dataclasses

from ... import layout, solver
from .. import rubric
from .simplified import _by_value, mark_downstream
from .common import given_as_input, read_inputs, sheet_for

PART = "fm"
TITLE = "Fehskens-Malewicki"


def check(ctx, base) -> None:
    L = layout.FEHSKENS_MALEWICKI
    W = rubric.FM_CHECKS
    rep = ctx.report
    sheet = sheet_for(ctx, L, ("fehskens", "malewicki", "method 3", "closed form"))
    results = [c for c in L.results() if c.result]
    if sheet is None:
        for i, c in enumerate(results):
            x = rep.add(f"{TITLE}: {c.label}", None, None, None, None, False,
                        "no Fehskens-Malewicki sheet found: looked for the defined names of "
                        "the template and a sheet named Fehskens-Malewicki." if i == 0 else
                        "not checked: no Fehskens-Malewicki sheet.", category=PART, part=PART,
                        weight=W["apogee"] if c.key == "apogee" else W["result"])
            x.downstream = i > 0
        rep.add(f"{TITLE}: inputs", None, None, None, None, False, "not checked: no sheet.",
                category=PART, part=PART, weight=W["inputs"]).downstream = True
        return
    p, found, missing = read_inputs(ctx, sheet, L, base, needed=(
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
    except (ValueError, ZeroDivisionError):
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
        chk = ctx.check_value(PART, TITLE, c.label, f, expected, c.unit,
                              weight=W["apogee"] if c.key == "apogee" else W["result"])
        if f is not None and not chk.passed:
            mark_downstream(ctx, chk, f, wrong)
            wrong[(f.sheet, f.row, f.col)] = chk
