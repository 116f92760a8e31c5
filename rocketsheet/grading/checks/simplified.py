"""Simplified part (Figure 22): Eq 1-10 from the sheet's own inputs.

Each equation is a fixed slot (rubric.SIMPLIFIED_CHECKS); one not found fails. A cell found is
checked as a formula; a wrong one whose formula reads another wrong cell is reported as
downstream of it, so the first wrong equation is the one mistake named.
"""

from __future__ import annotations

import dataclasses
import re

from ...model import solver
from ...model.units import MPH_PER_MPS_FIGURE22
from ...sheets import layout
from .. import formula, rubric
from ..context import link
from ..report import fmt
from .common import given_as_input, no_sheet, read_inputs, sheet_for

PART = "simplified"
TITLE = "Simplified"
EXTRA = {
    "impulse": (r"(total )?impulse.*|i|impulso.*",),
    "burn_time": (r"(burn|thrust|burning)( time| duration).*|bt|tb",),
    "mp": (r"propellant.*|mp|fuel( mass)?",),
    "g": (r"g|gravity.*|gravedad",),
    "d": (r"(estimated )?d|drag (effect )?factor.*|factor d.*",),
    "model_mass": (r"mass at rest.*|rocket mass incl.*|model mass.*|dry mass.*",),
    "payload": (r"payload.*|altimeter.*",),
    "mo": (r"(lift ?off|liftoff|launch|initial|total|starting)( rocket)? mass.*|mo|m0|"
           r"rocket mass( m)?|masa inicial",),
    "mb": (r"burn ?out mass.*|mb|mass at burn ?out.*",),
    "wb": (r"burn ?out weight.*|weight.*|wb|w",),
    "thrust": (r"(average )?thrust( t)?( = .*)?|t|empuje",),
    "vmax": (r"v ?max(imum)?( velocity)?( at burn ?out)?( m s)?|max(imum)? velocity.*|"
             r"burn ?out velocity.*|velocity at burn ?out.*",),
    "vmax_mph": (r"v ?max.*mph.*|.*in mph|.*mph",),
    "vav": (r"v ?av(erage|g)?.*|average velocity.*|v average.*",),
    "sb": (r"sb.*|burn ?out (altitude|height|distance).*|altitude at burn ?out.*",),
    "sc": (r"sc.*|coast(ing)? (distance|altitude|height).*",),
    "st": (r"st.*|total ascen[dt].*|drag free apogee.*|apogee without drag.*",),
    "s": (r"s|expected apogee.*|apogee( with drag)?|predicted apogee.*|s st d.*",),
}


def check(ctx, base) -> None:
    L = layout.SIMPLIFIED
    W = rubric.SIMPLIFIED_CHECKS
    rep = ctx.report
    s_sheet, roles = by_structure(ctx)
    sheet = sheet_for(ctx, L, ("simplified", "simple", "analytical", "method 1"),
                      avoid=("numerical analytical",))
    if s_sheet is not None and (sheet is None or ctx.labels.by_name("Apogee_Simplified") is None):
        sheet = s_sheet
    results = [c for c in L.results() if c.result is not None]
    if sheet is None:
        sheet = _by_content(ctx, base)
    if sheet is None:
        no_sheet(rep, PART, [(f"{TITLE}: {c.eq + ' ' if c.eq else ''}{c.label}",
                              W["apogee"] if c.key == "s" else W["result"])
                             for c in results],
                 "no Simplified sheet found: looked for the defined names of the template, a "
                 "sheet named Simplified, and the labels of Figure 22 (Burnout mass, Vmax, Sb, "
                 "Sc, St, S).", "not checked: no Simplified sheet.")
        rep.add(f"{TITLE}: inputs", None, None, None, None, False,
                "not checked: no Simplified sheet.", category=PART, part=PART,
                weight=W["inputs"]).downstream = True
        return
    p, found, missing = read_inputs(ctx, sheet, L, base, EXTRA, roles=roles,
                                    needed=("total_impulse_ns", "burn_time_s", "rest_mass_kg",
                                            "propellant_mass_kg", "g_mps2", "drag_factor_d"))
    if p is None or missing:
        rep.add(f"{TITLE}: inputs", sheet, None, None, None, False,
                f"could not read {', '.join(missing)} on sheet {sheet!r}"
                + ("; the assignment's values were used." if p is None else "."),
                category=PART, part=PART, weight=W["inputs"])
        p = p or base
    else:
        reads = any(ctx.is_formula(f) for k, f in found.items() if k in
                    {c.key for c in results})
        rep.add(f"{TITLE}: inputs", sheet, None, None, None, reads,
                f"{len([c for c in L.inputs() if c.key in found])} inputs read" if reads else
                "no equation is programmed yet.", category=PART, part=PART,
                weight=W["inputs"])
    r = solver.simplified(p)
    values = dataclasses.asdict(r) | {"launch_mass_kg": p.launch_mass_kg}
    claimed = {(f.sheet, f.row, f.col) for f in found.values()}
    wrong: dict = {}
    for c in results:
        f = found.get(c.key)
        if c.key == "mo" and (f is None or given_as_input(L, c, found)):
            continue        # the lift-off mass given directly is an input
        expected = values[c.result]
        if f is None:
            f = _by_value(ctx, sheet, expected, claimed)
            if f is not None:
                claimed.add((f.sheet, f.row, f.col))
        diag = []
        if c.key == "vmax_mph":
            diag.append((f"{fmt(r.burnout_velocity_mps)} m/s x 2.25 is the rounded factor of "
                         f"Figure 22's sheet; the exact factor is 1/0.44704 = 2.23694 mph per "
                         f"m/s.", r.burnout_velocity_mps * MPH_PER_MPS_FIGURE22))
        if c.key == "mb":
            diag.append(("Eq 1 uses mo - mp (the numerical sheet's burnout mass); Figure 22's "
                         "burnout mass is mo - mp/2.", p.launch_mass_kg - p.propellant_mass_kg))
        label = f"{c.eq + ' ' if c.eq else ''}{c.label}"
        if c.key == "vmax_mph" and f is not None and ctx.is_formula(f) and \
                abs((ctx.value(f) or 0) - expected) <= 1e-5 * abs(expected) \
                if isinstance(ctx.value(f), (int, float)) else False:
            expected = ctx.value(f)     # a 6-digit mph factor (2.23694) is right
        if c.key == "s" and f is not None:
            ctx.apogees[PART] = f
        chk = ctx.check_value(PART, TITLE, label, f, expected, c.unit,
                              weight=W["apogee"] if c.key == "s" else W["result"],
                              diagnoses=diag, looked_for="looked for its defined name "
                              f"{c.name}, its label and a formula with its value on sheet "
                              f"{sheet!r}")
        if f is not None and not chk.passed:
            mark_downstream(ctx, chk, f, wrong)
            wrong[(f.sheet, f.row, f.col)] = chk


def mark_downstream(ctx, chk, f, wrong: dict) -> None:
    """A wrong cell whose formula reads a wrong checked cell is downstream of it."""
    text = ctx.formula_text(f)
    if not text:
        return
    for ref in formula.cell_refs(ctx.wb, f.sheet, text):
        if ref in wrong:
            owner = wrong[ref]
            while owner.downstream and getattr(owner, "_owner", None) is not None:
                owner = owner._owner
            link(owner, chk, f"{chk.name.split(': ', 1)[-1]} ({chk.sheet}!{chk.cell})")
            return


def _by_value(ctx, sheet, expected, claimed):
    """A formula cell on the sheet holding exactly the expected value (no label matched)."""
    from ..locate import Found
    from ..report import is_num
    sd = ctx.wb.sheets[sheet]
    for (r, c) in sorted(sd.formulas):
        if (sheet, r, c) in claimed:
            continue
        v = ctx.ev.get(sheet, r, c)
        if is_num(v) and ctx.tol.close(v, expected):
            label, unit = ctx.labels.label_for(sheet, r, c)
            return Found(sheet, r, c, "value", label, unit)
    return None


def _by_content(ctx, base):
    """A sheet whose labels name Figure 22's quantities (Sb, Sc, Vmax, drag factor d)."""
    best = None
    for t in ctx.wb.sheets:
        n = sum(1 for key in ("sb", "sc", "vmax", "st") if ctx.labels.find(t, EXTRA[key]))
        if n >= 2 and (best is None or n > best[0]):
            best = (n, t)
    return best[1] if best else None


def _refs(ctx, sheet, r, c):
    text = ctx.wb.sheets[sheet].formulas.get((r, c))
    return (text or "", formula.cell_refs(ctx.wb, sheet, text) if text else [])


def by_structure(ctx) -> tuple[str | None, dict]:
    """Figure 22's cells by the chain of its formulas, whatever their labels: Sc is the cell
    holding Vmax^2/(2 g); Vav halves Vmax; Sb = Vav x Bt; St = Sb + Sc; S = St x d; Vmax reads
    the thrust T = I/Bt and the weight W = mb x g; mb = mo - mp/2."""
    from ..locate import Found
    for sheet, sd in ctx.wb.sheets.items():
        for (r, c), text in sd.formulas.items():
            if "^" not in text or "/" not in text:
                continue        # what the pattern below needs, tested first (faster)
            t = formula.strip_strings(text).replace(" ", "")
            if not re.search(r"\^2\)?/\(?(2\*|\$?[A-Za-z]{1,3}\$?\d+\*2\b)", t):
                continue        # Sc = Vmax^2/(2*g)
            _, refs = _refs(ctx, sheet, r, c)
            if len(refs) != 2:
                continue
            m = re.search(r"(\$?[A-Za-z]{1,3}\$?\d+)\)?\^2", t)
            if not m:
                continue
            vm = formula.cell_refs(ctx.wb, sheet, "=" + m.group(1))
            if not vm:
                continue
            vmax = vm[0]
            g = next(x for x in refs if x != vmax) if any(x != vmax for x in refs) else None
            vtext, vrefs = _refs(ctx, *vmax)
            if len(vrefs) < 3:
                continue
            cells = {"sc": (sheet, r, c), "vmax": vmax, "g": g}
            rest = [x for x in vrefs if x != g]
            for x in rest:
                xt, xr = _refs(ctx, *x)
                if xt and g in xr and len(xr) == 2:
                    cells["wb"] = x
                    cells["mb"] = next(y for y in xr if y != g)
                elif xt and "/" in xt and len(xr) == 2:
                    cells["thrust"] = x
                elif not xt:
                    cells["burn_time"] = x
            if "thrust" in cells:
                _, tr = _refs(ctx, *cells["thrust"])
                bt = cells.get("burn_time")
                if bt in tr:
                    cells["impulse"] = next(y for y in tr if y != bt)
            if "mb" in cells:
                mt, mr = _refs(ctx, *cells["mb"])
                if len(mr) == 2:
                    cells["mo"], cells["mp"] = mr[0], mr[1]
                    ot, orf = _refs(ctx, *cells["mo"])
                    if ot and len(orf) == 2 and "+" in ot:
                        cells["model_mass"], cells["payload"] = orf
            # the cells that read Vmax, Vav, Sb, Sc, St
            readers = _readers(ctx, sheet)
            for x in readers.get(vmax, []):
                xt, xr = _refs(ctx, *x)
                if x == cells["sc"] or len(xr) != 1:
                    continue
                v = ctx.ev.get(*x)
                vv = ctx.ev.get(*vmax)
                if isinstance(v, (int, float)) and isinstance(vv, (int, float)) and vv:
                    if abs(v / vv - 0.5) < 1e-9:
                        cells["vav"] = x
                    elif abs(v / vv - 2.237) < 0.02 or abs(v / vv - 2.25) < 1e-9:
                        cells["vmax_mph"] = x
            if "vav" in cells:
                for x in readers.get(cells["vav"], []):
                    cells.setdefault("sb", x)
            if "sb" in cells:
                for x in readers.get(cells["sb"], []):
                    if x in readers.get(cells["sc"], []):
                        cells["st"] = x
            if "st" in cells:
                for x in readers.get(cells["st"], []):
                    xt, xr = _refs(ctx, *x)
                    if "*" in xt and len(xr) == 2:
                        cells["s"] = x
                        cells["d"] = next(y for y in xr if y != cells["st"])
                        break
            out = {}
            for k, x in cells.items():
                if x is None:
                    continue
                lab, un = ctx.labels.label_for(*x)
                out[k] = Found(x[0], x[1], x[2], "role", lab, un)
            return sheet, out
    return None, {}


def _readers(ctx, sheet) -> dict:
    """cell -> the formula cells of ``sheet`` that read it (built once per sheet)."""
    cache = ctx.__dict__.setdefault("_readers", {})
    if sheet not in cache:
        readers: dict = {}
        for (r2, c2), t2 in ctx.wb.sheets[sheet].formulas.items():
            for x in formula.cell_refs(ctx.wb, sheet, t2):
                readers.setdefault(x, []).append((sheet, r2, c2))
        cache[sheet] = readers
    return cache[sheet]
