"""A workbook graded on other inputs typed into its own input cells: a team's (course mode).

With a roster, the workbook is graded on the team's own inputs: the validator's first pass
finds each part's input cells (by their roles, with their units), the team's values are
typed into those cells in the cell's own unit, the workbook is evaluated again and graded as
if the team had typed them. A changed input can therefore never hide a mistake: a propellant
set to 1e-9 to mask a mass that is never reduced is put back to the team's value, and the
mistake shows. The inputs the file changed are still reported (the "team inputs" check).
"""

from __future__ import annotations

import dataclasses

from ..engine.address import parse_ref
from ..engine.core import evaluate
from .behaviour import ratios

#: each part's inputs in the team's scenario
SCENARIO_OF = {"numerical": "numerical", "fm": "numerical", "simplified": "simplified",
               "web": "web_numerical"}
#: role keys of the small parts, as behaviour.ratios names them
ALIASES = {"model_mass": "rest", "mo": "m0", "d": "drag_factor"}


def _cell(text: str):
    sheet, _, ref = text.rpartition("!")
    r, c = parse_ref(ref)
    return sheet, r, c


def team_values(rep, scenario) -> dict:
    """{cell: value} to type into the workbook for the team's inputs (only cells whose value
    changes; typed numbers only, each in its own unit)."""
    out: dict = {}
    for part, field in SCENARIO_OF.items():
        p = rep.inputs_used.get(part)
        roles = rep.input_roles.get(part)
        q = getattr(scenario, field, None)
        if p is None or not roles or q is None:
            continue
        rs = ratios(p, q)
        rs["drag_factor"] = q.drag_factor_d / p.drag_factor_d if p.drag_factor_d else 1.0
        for r in roles:
            if not r.get("cell") or not isinstance(r.get("value"), (int, float)):
                continue
            f = rs.get(ALIASES.get(r["role"], r["role"]))
            if f is None or abs(f - 1.0) < 1e-12:
                continue
            out.setdefault(_cell(r["cell"]), r["value"] * f)
    return out


def regrade(wb, ev, rep, scenario, tol, rubric, validate_workbook):
    """The report of ``wb`` graded with the team's inputs typed into its input cells, or None
    when the file holds the team's inputs already (or none of its inputs was found)."""
    values = team_values(rep, scenario)
    sheets = dict(wb.sheets)
    changed = {}
    for (sheet, r, c), v in values.items():
        sd = sheets.get(sheet)
        if sd is None or (r, c) in sd.formulas or (r, c) not in sd.constants:
            continue                  # computed on the sheet: it follows the typed ones
        if sheet not in changed:
            sd = changed[sheet] = dataclasses.replace(sd, constants=dict(sd.constants))
            sheets[sheet] = sd
        sd.constants[(r, c)] = float(v)
    if not changed:
        return None
    # the cached values are the file's, for its own inputs: its integrity is the first pass's
    sheets = {t: dataclasses.replace(sd, cached={}) for t, sd in sheets.items()}
    wb2 = dataclasses.replace(wb, sheets=sheets)
    ev2 = evaluate(wb2, ev.engine if ev.engine in ("fast", "formulas") else "auto")
    rep2 = validate_workbook(wb2, ev2, tol, rubric=rubric)
    rep2.checks = [c for c in rep2.checks if c.part != "integrity"] + \
        [c for c in rep.checks if c.part == "integrity"]
    n = sum(1 for _ in values)
    rep2.notes.append(f"graded on the team's own inputs: {n} input cell(s) set to the team's "
                      "values, as if typed in")
    return rep2
