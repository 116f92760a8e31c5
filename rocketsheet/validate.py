"""The validator: a workbook's recomputed values against the reference solver.

The reference runs on the workbook's own inputs, as read from the workbook. Each check names
its cell, the expected and the found value, and, for a wrong value, the usual mistake that
explains it (found by running the reference with that mistake applied).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import layout, solver
from .evaluate import Evaluation, EvaluationError, evaluate
from .fastcalc import XlErr
from .fieldlog import COLUMNS as LOG_COLUMNS
from .fieldlog import column_stats
from .locate import Found, Locator, cell_ref
from .params import Inputs, InvalidInputs
from .refs import parse_ref
from .units import FT_PER_M, MPH_PER_MPS, MPH_PER_MPS_FIGURE22
from .workbook import WorkbookData, read_workbook

#: Default tolerances: |found - expected| <= max(ABS_TOL, REL_TOL * |expected|).
REL_TOL = 1e-6
ABS_TOL = 1e-6
#: A scheme the paper's own teams used ("before" cut-off, explicit Euler) is judged on its
#: apogee, which must be within this fraction of the reference apogee.
SCHEME_REL_TOL = 0.05
#: How close a mistake's prediction must be to the found value to name it.
DIAGNOSIS_REL_TOL = 1e-4


@dataclass(frozen=True)
class Tolerances:
    rel: float = REL_TOL
    abs: float = ABS_TOL
    scheme_rel: float = SCHEME_REL_TOL

    def close(self, found, expected) -> bool:
        if not _is_num(found) or not _is_num(expected):
            return False
        return abs(found - expected) <= max(self.abs, self.rel * abs(expected))


@dataclass
class Check:
    """One check. ``category`` picks its score weight."""

    name: str
    sheet: str | None
    cell: str | None
    expected: object
    found: object
    passed: bool
    message: str
    category: str = "structure"

    def as_dict(self) -> dict:
        return {"name": self.name, "sheet": self.sheet, "cell": self.cell,
                "expected": _json_value(self.expected), "found": _json_value(self.found),
                "passed": self.passed, "message": self.message, "category": self.category}


@dataclass
class Report:
    path: Path
    checks: list = field(default_factory=list)
    errors: list = field(default_factory=list)      #: why the file could not be checked
    notes: list = field(default_factory=list)
    engine: str = ""
    programmer: str = ""
    apogee_found_m: float | None = None
    apogee_expected_m: float | None = None
    scheme: str = "reference"

    @property
    def passed(self) -> bool:
        return not self.errors and bool(self.checks) and all(c.passed for c in self.checks)

    @property
    def failed(self) -> list:
        return [c for c in self.checks if not c.passed]

    def score(self, weights: dict | None = None) -> float:
        """0-100: passed checks weighted by category (see DEFAULT_WEIGHTS)."""
        w = dict(DEFAULT_WEIGHTS, **(weights or {}))
        total = sum(w.get(c.category, 1.0) for c in self.checks)
        if self.errors or total == 0:
            return 0.0
        got = sum(w.get(c.category, 1.0) for c in self.checks if c.passed)
        return round(100.0 * got / total, 1)

    def add(self, *args, **kw) -> Check:
        c = Check(*args, **kw)
        self.checks.append(c)
        return c


#: Score weight of one check, by category. Override with a TOML file's [weights] table.
DEFAULT_WEIGHTS = {
    "inputs": 0.5,        # an input found and plausible
    "simplified": 1.0,    # each of Eq 1-10
    "numerical": 2.0,     # each column of the time-step table
    "summary": 2.0,       # apogee, its time, max speed, max acceleration
    "fm": 1.0,            # each Fehskens-Malewicki result
    "web": 1.0,           # method 4 columns and results
    "fieldlog": 0.5,      # each field-log statistic
    "structure": 1.0,     # hard-coded numbers, error values, time step, table length, cache
}


def _is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _json_value(v):
    if isinstance(v, XlErr):
        return str(v)
    if isinstance(v, (np.floating, np.integer)):
        return float(v)
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def fmt(v, unit: str = "") -> str:
    if isinstance(v, XlErr):
        return str(v)
    if not _is_num(v):
        return "empty" if v is None else repr(v)
    a = abs(v)
    s = f"{v:.6g}" if (a >= 1e-3 or a == 0) else f"{v:.4g}"
    return f"{s} {unit}".strip()


# ------------------------------------------------------------------------------------------


class _Context:
    def __init__(self, wb: WorkbookData, ev: Evaluation, tol: Tolerances, report: Report):
        self.wb, self.ev, self.tol, self.report = wb, ev, tol, report
        self.loc = Locator(wb)

    def value(self, f: Found | None):
        if f is None:
            return None
        return self.ev.get(f.sheet, f.row, f.col)

    def is_formula(self, f: Found) -> bool:
        return (f.row, f.col) in self.wb.sheets[f.sheet].formulas


def _read_inputs(ctx: _Context, sheet: str, sheet_layout: layout.SheetLayout,
                 base: Inputs) -> tuple[Inputs | None, dict]:
    """The method's inputs as the workbook holds them, checked for plausibility."""
    found: dict[str, Found] = {}
    for c in sheet_layout.cells:
        f = ctx.loc.cell(sheet, c)
        if f is not None:
            found[c.key] = f
    vals = {k: ctx.value(f) for k, f in found.items()}
    rep = ctx.report

    def num(key):
        v = vals.get(key)
        return float(v) if _is_num(v) else None

    changes: dict = {}
    for c in sheet_layout.inputs():
        if c.param is None or c.kind == "text-input":
            continue
        v = num(c.key)
        if v is not None:
            changes[c.param] = v
            if c.param.endswith("_kg") and v > 2:
                rep.add(f"{sheet_layout.title}: {c.label}", found[c.key].sheet,
                        found[c.key].ref, v / 1000, v, False,
                        f"{c.label} ({found[c.key].where}) is {fmt(v)}; expected kilograms. "
                        f"{fmt(v)} g is {fmt(v / 1000)} kg: grams entered as kilograms.",
                        category="inputs")
    # derived inputs a student's layout may give instead of the primary ones
    m0 = num("m0")
    if "rest_mass_kg" not in changes and m0 is not None:
        changes["rest_mass_kg"], changes["payload_mass_kg"] = m0, 0.0
    elif "rest_mass_kg" in changes and "payload_mass_kg" not in changes:
        changes["payload_mass_kg"] = 0.0
    mb = num("mb")
    if "propellant_mass_kg" not in changes and mb is not None and m0 is not None:
        changes["propellant_mass_kg"] = m0 - mb
    area = num("area")
    if "diameter_m" not in changes and area is not None and area > 0:
        changes["diameter_m"] = 2 * math.sqrt(area / math.pi)
    thrust = num("thrust_n") if "thrust_n" in vals else num("thrust")
    if "total_impulse_ns" not in changes and thrust and "burn_time_s" in changes:
        changes["total_impulse_ns"] = thrust * changes["burn_time_s"]
    if "burn_time_s" not in changes and thrust and "total_impulse_ns" in changes:
        changes["burn_time_s"] = changes["total_impulse_ns"] / thrust
    needed = {"total_impulse_ns", "burn_time_s", "rest_mass_kg"}
    if sheet_layout is not layout.SIMPLIFIED:
        needed |= {"drag_coefficient", "air_density_kgm3", "diameter_m"}
    missing = sorted(needed - set(changes))
    if missing:
        labels = [c.label for c in sheet_layout.inputs() if c.param in missing]
        rep.add(f"{sheet_layout.title}: inputs", sheet, None, None, None, False,
                f"could not find {', '.join(labels)} on sheet {sheet!r}: looked for the "
                f"defined names and labels of the paper's figure", category="inputs")
        return None, found
    try:
        p = base.replace(**changes)
    except InvalidInputs as e:
        rep.add(f"{sheet_layout.title}: inputs", sheet, None, None, None, False,
                f"the inputs on sheet {sheet!r} describe no flight: {e}", category="inputs")
        return None, found
    rep.add(f"{sheet_layout.title}: inputs", sheet, None, None, None, True,
            f"{len(changes)} inputs read", category="inputs")
    return p, found


def _check_value(ctx, title: str, label: str, f: Found | None, expected, unit: str,
                 category: str, diagnoses=(), must_be_formula: bool = True) -> Check | None:
    rep = ctx.report
    if f is None:
        return rep.add(f"{title}: {label}", None, None, expected, None, False,
                       f"{label}: not found (looked for its defined name and label)",
                       category=category)
    found = ctx.value(f)
    name = f"{title}: {label}"
    if isinstance(found, XlErr):
        return rep.add(name, f.sheet, f.ref, expected, found, False,
                       f"{label} ({f.where}) is {found}"
                       + (f", from {found.origin}" if found.origin and found.origin !=
                          f.where else "") + f"; expected {fmt(expected, unit)}.",
                       category=category)
    if must_be_formula and not ctx.is_formula(f) and found is None:
        return rep.add(name, f.sheet, f.ref, expected, None, False,
                       f"{label} ({f.where}) is empty: not programmed yet; expected "
                       f"{fmt(expected, unit)}.", category=category)
    if must_be_formula and not ctx.is_formula(f):
        ok = ctx.tol.close(found, expected)
        return rep.add(name, f.sheet, f.ref, expected, found, False,
                       f"{label} ({f.where}) is a typed number ({fmt(found)}), not a formula: "
                       "hard-coded" + ("" if ok else f"; expected {fmt(expected, unit)}") + ".",
                       category=category)
    if ctx.tol.close(found, expected):
        return rep.add(name, f.sheet, f.ref, expected, found, True,
                       f"{label} ({f.where}) = {fmt(found, unit)}", category=category)
    msg = f"{label} ({f.where}) is {fmt(found)}; expected {fmt(expected, unit)}."
    why = _diagnose(found, expected, unit, diagnoses() if callable(diagnoses) else diagnoses)
    if why:
        msg += " " + why
    return rep.add(name, f.sheet, f.ref, expected, found, False, msg, category=category)


def _diagnose(found, expected, unit, diagnoses) -> str:
    if not _is_num(found):
        return ""

    def near(a, b):
        return _is_num(b) and abs(a - b) <= DIAGNOSIS_REL_TOL * max(abs(b), 1e-9)
    if unit in ("m", "meters") and near(found, expected * FT_PER_M):
        return f"{fmt(found)} is {fmt(expected, 'm')} in feet: the cell holds feet, not metres."
    if unit in ("m/s", "m/sec") and near(found, expected * MPH_PER_MPS):
        return f"{fmt(found)} is {fmt(expected, 'm/s')} in mph: the cell holds mph, not m/s."
    for text, value in diagnoses:
        if near(found, value):
            return text
    if near(found, -expected):
        return "The sign is reversed."
    return ""


def _mistakes_numerical(p: Inputs, rows: int) -> list[tuple[str, solver.NumericalResult]]:
    """The usual mistakes, each a reference run with it applied."""
    out = []

    def run(text, q=p, **kw):
        try:
            out.append((text, solver.numerical(q, rows, **kw)))
        except (InvalidInputs, ValueError, ZeroDivisionError, OverflowError):
            pass
    run("The drag has the wrong sign: it pushes the rocket up (drag = +1/2 Cd rho A V^2).",
        drag_sign=+1.0)
    run("The drag is left out.", drag_sign=0.0)
    try:
        run("The diameter is used as the radius: the area is 4 times too large.",
            p.replace(diameter_m=2 * p.diameter_m))
        run("The mass is not reduced at burnout (mass after burnout = launch mass).",
            mass_drop="never")
        run("The burnout mass of Figure 22 (mo - mp/2) is used: mass after burnout should be "
            "mo - mp.", p.replace(propellant_mass_kg=p.propellant_mass_kg / 2))
    except InvalidInputs:
        pass
    return out


#: (column key, solver attribute, unit) of the Numerical table.
def _columns(table: layout.Table):
    return [(c.key, c.result, c.unit, c.header) for c in table.columns if c.result]


def _check_table(ctx, title: str, ft, ref_result, sheet_table: layout.Table, category: str,
                 mistakes=(), variant_note: str = "") -> bool:
    """Every column of the time-step table, row by row; one check per column."""
    rep = ctx.report
    all_ok = True
    for key, attr, unit, header in _columns(sheet_table):
        if key not in ft.columns:
            continue
        col = ft.columns[key]
        expected = getattr(ref_result, attr)
        bad = []
        for i, r in enumerate(ft.rows):
            v = ctx.ev.get(ft.sheet, r, col)
            if i >= len(expected) or not ctx.tol.close(v, float(expected[i])):
                bad.append((i, r, v))
        label = f"{header} column"
        if not bad:
            rep.add(f"{title}: {label}", ft.sheet, f"{cell_ref(ft.rows[0], col)}:"
                    f"{cell_ref(ft.rows[-1], col)}", None, None, True,
                    f"{label}: all {len(ft.rows)} rows match{variant_note}", category=category)
            continue
        all_ok = False
        i, r, v = bad[0]
        exp = float(expected[i]) if i < len(expected) else None
        where = f"{ft.sheet}!{cell_ref(r, col)}"
        msg = (f"{label}: {len(bad)} of {len(ft.rows)} rows differ; first at {where} (t = "
               f"{fmt(float(ref_result.time_s[i]))} s): {fmt(v)}, expected {fmt(exp, unit)}.")
        ms = mistakes() if callable(mistakes) else mistakes
        why = _diagnose(v, exp, unit, [(text, float(getattr(m, attr)[i]))
                                       for text, m in ms if i < len(getattr(m, attr))])
        if why:
            msg += " " + why
        rep.add(f"{title}: {label}", ft.sheet, cell_ref(r, col), exp, v, False, msg,
                category=category)
    return all_ok


def _hardcoded_cells(ctx, ft, title: str):
    """Typed numbers in the table's computed columns (beyond the initial row)."""
    rep = ctx.report
    sd = ctx.wb.sheets[ft.sheet]
    typed = []
    for key, col in ft.columns.items():
        if key in ("step",):
            continue
        for i, r in enumerate(ft.rows):
            if i == 0 and key in ("speed", "height", "drag", "time", "alt"):
                continue   # initial conditions may be typed
            if (r, col) not in sd.formulas and _is_num(sd.constants.get((r, col))):
                typed.append(cell_ref(r, col))
    if typed:
        rep.add(f"{title}: hard-coded table cells", ft.sheet, typed[0], "formula",
                sd.constants.get(_rc(typed[0])), False,
                f"{len(typed)} cells of the table hold typed numbers, not formulas "
                f"(first {ft.sheet}!{typed[0]}): hard-coded.", category="structure")
    else:
        rep.add(f"{title}: formulas in the table", ft.sheet, None, None, None, True,
                "every computed table cell is a formula", category="structure")


def _rc(ref: str) -> tuple[int, int]:
    return parse_ref(ref)


def _time_step_checks(ctx, ft, dt: float, title: str) -> None:
    rep = ctx.report
    t = [ctx.ev.get(ft.sheet, r, ft.columns["time"]) for r in ft.rows]
    nums = [x for x in t if _is_num(x)]
    if len(nums) == len(t) and len(t) > 1:
        d = np.diff(np.array(nums, dtype=float))
        worst = int(np.argmax(np.abs(d - dt)))
        if abs(d[worst] - dt) > max(1e-9, 1e-6 * dt):
            r = ft.rows[worst + 1]
            rep.add(f"{title}: uniform time step", ft.sheet,
                    cell_ref(r, ft.columns["time"]), dt, float(d[worst]), False,
                    f"the time step is not uniform: {ft.sheet}!{cell_ref(r, ft.columns['time'])}"
                    f" is {fmt(float(d[worst]))} s after the row above; Deltat is {fmt(dt)} s.",
                    category="structure")
        else:
            rep.add(f"{title}: uniform time step", ft.sheet, None, dt, dt, True,
                    f"time step {fmt(dt)} s on every row", category="structure")
    speeds = [ctx.ev.get(ft.sheet, r, ft.columns["speed"]) for r in ft.rows] \
        if "speed" in ft.columns else []
    if speeds and not any(_is_num(v) and v < 0 for v in speeds):
        last = ft.rows[-1]
        rep.add(f"{title}: table reaches apogee", ft.sheet,
                cell_ref(last, ft.columns["speed"]), "a negative speed", speeds[-1], False,
                f"the table ends at {ft.sheet}!{cell_ref(last, ft.columns['speed'])} before "
                f"apogee (the speed never turns negative): extend the table.",
                category="structure")
    elif speeds:
        rep.add(f"{title}: table reaches apogee", ft.sheet, None, None, None, True,
                "the speed turns negative within the table", category="structure")


def _given_as_input(sheet_layout: layout.SheetLayout, c: layout.Cell, found: dict) -> bool:
    """A derived cell (launch mass, area, ...) whose sources the workbook does not have: the
    student typed it as an input, which is fine; its value is read as an input."""
    if not c.formula:
        return False
    keys = {x.key for x in sheet_layout.cells}
    sources = [k for k in re.findall(r"\{(\w+)\}", c.formula) if k in keys]
    return any(k not in found for k in sources)


def _derived(p: Inputs) -> dict:
    """The parameter-block quantities every sheet derives from its inputs."""
    return {"launch_mass_kg": p.launch_mass_kg, "burnout_mass_kg": p.burnout_mass_kg,
            "area_m2": p.area_m2, "thrust_n": p.thrust_n,
            "drag_constant_kg_per_m": p.drag_constant_kg_per_m,
            "launch_weight_n": -p.launch_mass_kg * p.g_mps2,
            "weight_after_burnout_n": -p.burnout_mass_kg * p.g_mps2}


def _check_numerical(ctx, base: Inputs) -> None:
    rep = ctx.report
    L = layout.NUMERICAL
    sheet = ctx.loc.sheet_for(L, "Numerical", ("numerical method", "numerical analytical"))
    if sheet is None:
        for t in ctx.wb.sheets:
            ft = ctx.loc.table(t, layout.NUMERICAL_TABLE)
            if ft:
                sheet = t
                break
    if sheet is None:
        rep.add("Numerical: sheet", None, None, None, None, False,
                "no numerical sheet found: looked for a sheet named Numerical, the defined "
                "names of the template, and a time-step table header (Time, Speed, Apogee)",
                category="numerical")
        return
    ft = ctx.loc.table(sheet, layout.NUMERICAL_TABLE)
    if ft is None or len(ft.rows) < 2:
        rep.add("Numerical: time-step table", sheet, None, None, None, False,
                f"no time-step table on sheet {sheet!r}: looked for a header row with Time, "
                "Speed and Apogee (meters) columns, in any order", category="numerical")
        return
    p, found = _read_inputs(ctx, sheet, L, base)
    if p is None:
        return
    if "dt_s" not in {c.param for c in L.inputs() if c.key in found}:
        t0 = ctx.ev.get(sheet, ft.rows[0], ft.columns["time"])
        t1 = ctx.ev.get(sheet, ft.rows[1], ft.columns["time"])
        if _is_num(t0) and _is_num(t1) and t1 > t0:
            p = p.replace(dt_s=t1 - t0)
    rows = len(ft.rows)
    ref = solver.numerical(p, rows)
    # Derived parameter-block cells
    derived = _derived(p)
    for c in L.results():
        if c.result in derived and c.key in found and not _given_as_input(L, c, found):
            _check_value(ctx, "Numerical", c.label, found[c.key], derived[c.result], c.unit,
                         "numerical")
    # Rows: the reference scheme, else the variants the paper's teams used
    scheme_note = ""
    scheme_ref = ref
    trial = Report(rep.path)
    trial_ctx = _Context(ctx.wb, ctx.ev, ctx.tol, trial)
    mistakes = functools.lru_cache(maxsize=1)(lambda: _mistakes_numerical(p, rows))
    follows_reference = _check_table(trial_ctx, "Numerical", ft, ref, layout.NUMERICAL_TABLE,
                                     "numerical")
    if not follows_reference:
        for name, kw, q in (
                ("the 'before' thrust cut-off (t < Bt), as the paper's own sheet", {},
                 p.replace(thrust_cutoff="before")),
                ("explicit Euler (H from the previous speed)", {"integrator": "explicit"}, p),
                ("the 'before' cut-off with explicit Euler", {"integrator": "explicit"},
                 p.replace(thrust_cutoff="before"))):
            variant = solver.numerical(q, rows, **kw)
            t2 = Report(rep.path)
            if _check_table(_Context(ctx.wb, ctx.ev, ctx.tol, t2), "Numerical", ft, variant,
                            layout.NUMERICAL_TABLE, "numerical"):
                scheme_note = f" (scheme: {name})"
                scheme_ref = variant
                rep.scheme = name
                rep.notes.append(f"Numerical sheet follows {name}; judged on its apogee "
                                 f"(within {ctx.tol.scheme_rel:.0%} of the reference).")
                break
    if follows_reference:
        rep.checks.extend(trial.checks)
    else:
        _check_table(ctx, "Numerical", ft, scheme_ref, layout.NUMERICAL_TABLE, "numerical",
                     mistakes if scheme_ref is ref else (), scheme_note)
    _hardcoded_cells(ctx, ft, "Numerical")
    _time_step_checks(ctx, ft, p.dt_s, "Numerical")
    # Summary cells
    summary = {"apogee": ("apogee_m", "m"), "apogee_time": ("apogee_time_s", "s"),
               "max_speed": ("max_speed_mps", "m/s"),
               "max_acc": ("max_acceleration_mps2", "m/s^2")}
    for key, (attr, unit) in summary.items():
        label = "Apogee" if key == "apogee" else L.cell(key).label.rstrip(":")
        f = found.get(key)
        expected = getattr(ref, attr)
        if key == "apogee":
            rep.apogee_expected_m = ref.apogee_m
            rep.apogee_found_m = _apogee_shown(ctx, f, ft)
            if f is None:
                rep.add("Numerical: Apogee", sheet, None, expected, rep.apogee_found_m, False,
                        "no apogee cell found: looked for the defined name Apogee_Numerical "
                        f"and a label such as 'Apogee' on sheet {sheet!r}; the table's largest "
                        f"height is {fmt(rep.apogee_found_m, 'm')}", category="summary")
                continue
        elif f is None:
            continue
        if scheme_ref is ref:
            diag = functools.partial(lambda a: [(text, getattr(m, a)) for text, m in mistakes()],
                                     attr)
            _check_value(ctx, "Numerical", label, f, expected, unit, "summary", diag)
        elif key != "apogee":
            _check_value(ctx, "Numerical", label, f, getattr(scheme_ref, attr), unit, "summary")
        else:
            found_v = ctx.value(f)
            ok = ctx.tol.close(found_v, scheme_ref.apogee_m) and \
                abs(found_v - expected) <= ctx.tol.scheme_rel * abs(expected)
            rep.add("Numerical: Apogee", f.sheet, f.ref, expected, found_v, ok,
                    f"Apogee ({f.where}) is {fmt(found_v, 'm')}{scheme_note}; the reference "
                    f"scheme gives {fmt(expected, 'm')}, "
                    f"{abs(found_v - expected) / expected:.1%} apart" if _is_num(found_v)
                    else f"Apogee ({f.where}) is {fmt(found_v)}", category="summary")


def _apogee_shown(ctx, f, ft) -> float | None:
    """The apogee the workbook shows: its apogee cell, else the table's largest height."""
    if f is not None:
        v = ctx.value(f)
        return float(v) if _is_num(v) else None
    if "height" not in ft.columns:
        return None
    hs = [ctx.ev.get(ft.sheet, r, ft.columns["height"]) for r in ft.rows]
    hs = [h for h in hs if _is_num(h)]
    return max(hs) if hs else None


def _check_simplified(ctx, base: Inputs) -> None:
    L = layout.SIMPLIFIED
    sheet = ctx.loc.sheet_for(L, "Simplified", ("simplified analytical", "method 1",
                                                 "simple analytical", "analytical"))
    if sheet is None:
        return
    p, found = _read_inputs(ctx, sheet, L, base)
    if p is None:
        return
    r = solver.simplified(p)
    values = dataclasses.asdict(r) | {"launch_mass_kg": p.launch_mass_kg}
    for c in L.results():
        if c.result is None:
            continue
        f = found.get(c.key)
        if (f is None and c.key == "mo" and "model_mass" not in found) or \
                (f is not None and _given_as_input(L, c, found)):
            continue
        expected = values[c.result]
        diag = []
        if c.key == "vmax_mph":
            diag.append((f"{fmt(r.burnout_velocity_mps)} m/s x 2.25 is the rounded factor of "
                         f"Figure 22's sheet; the exact factor is 1/0.44704 = 2.23694 mph per "
                         f"m/s.", r.burnout_velocity_mps * MPH_PER_MPS_FIGURE22))
        if c.key == "mb":
            diag.append(("The burnout mass is mo - mp; Figure 22 uses mo - mp/2.",
                         p.launch_mass_kg - p.propellant_mass_kg))
        _check_value(ctx, "Simplified", f"{c.eq + ' ' if c.eq else ''}{c.label}", f, expected,
                     c.unit, "simplified", diag)


def _check_fm(ctx, base: Inputs) -> None:
    L = layout.FEHSKENS_MALEWICKI
    sheet = ctx.loc.sheet_for(L, "Fehskens-Malewicki", ("fehskens", "malewicki", "method 3"))
    if sheet is None:
        return
    p, found = _read_inputs(ctx, sheet, L, base)
    if p is None:
        return
    try:
        r = solver.fehskens_malewicki(p)
    except (ValueError, ZeroDivisionError):
        return
    values = dataclasses.asdict(r) | {"launch_mass_kg": p.launch_mass_kg, "area_m2": p.area_m2}
    for c in L.results():
        if c.result and c.key in found and not _given_as_input(L, c, found):
            _check_value(ctx, "Fehskens-Malewicki", c.label, found[c.key], values[c.result],
                         c.unit, "fm")


def _check_web(ctx, base: Inputs) -> None:
    L = layout.WEB_NUMERICAL
    sheet = ctx.loc.sheet_for(L, "Web Numerical", ("web based numerical", "method 4"))
    if sheet is None:
        return
    ft = ctx.loc.table(sheet, layout.WEB_TABLE, required=("time", "speed", "alt"))
    p, found = _read_inputs(ctx, sheet, L, base)
    if p is None or ft is None or len(ft.rows) < 2:
        return
    ref = solver.web_numerical(p, len(ft.rows))
    _check_table(ctx, "Web Numerical", ft, ref, layout.WEB_TABLE, "web")
    _hardcoded_cells(ctx, ft, "Web Numerical")
    values = _derived(p) | {k: v for k, v in dataclasses.asdict(ref).items()
                            if not isinstance(v, np.ndarray)}
    for c in L.results():
        if c.result and c.key in found and c.result in values and \
                not _given_as_input(L, c, found):
            _check_value(ctx, "Web Numerical", c.label.rstrip(":"), found[c.key],
                         values[c.result], c.unit, "web")


def _check_field_log(ctx) -> None:
    """Each statistic against the same statistic of the sheet's own data column."""
    from .layout import field_log_name
    sheet = ctx.loc.sheet_for(None, layout.FIELD_LOG_TITLE, ("field data", "launch data",
                                                             "table 1"))
    if sheet is None:
        return
    sd = ctx.wb.sheets[sheet]
    for key, label, unit in LOG_COLUMNS:
        for stat_label, func, attr in layout.FIELD_LOG_STATS:
            f = ctx.loc.by_name(field_log_name(key, attr))
            if f is None or f.sheet != sheet:
                continue
            # the data: the numbers above the statistics block in the same column
            values = []
            for r in range(layout.FIELD_LOG_HEADER_ROW + 1, f.row):
                v = sd.constants.get((r, f.col))
                if (r, f.col) in sd.formulas:
                    v = ctx.ev.get(sheet, r, f.col)
                if _is_num(v):
                    values.append(float(v))
                elif v is None and values and r > f.row - len(layout.FIELD_LOG_STATS) - 2:
                    break
            expected = getattr(column_stats(values), attr)
            if isinstance(expected, float) and not math.isfinite(expected):
                continue
            _check_value(ctx, "Field Log", f"{label} {stat_label.lower()}", f, float(expected),
                         "" if attr == "count" else unit, "fieldlog")


def _structure(ctx) -> None:
    """Error values, cached values that differ from the recomputed ones, external refs."""
    rep = ctx.report
    roots: dict = {}
    for title, sd in ctx.wb.sheets.items():
        for (r, c) in sd.formulas:
            v = ctx.ev.get(title, r, c)
            if isinstance(v, XlErr):
                here = f"{title}!{cell_ref(r, c)}"
                roots.setdefault(v.origin or here, []).append(here)
    for origin, cells in roots.items():
        v = None
        sheet, _, ref = origin.partition("!")
        rep.add("error value", sheet, ref, "a number", None, False,
                f"{origin} evaluates to an error"
                + (f" ({_error_code(ctx, origin)})" if _error_code(ctx, origin) else "")
                + (f", which reaches {len(cells)} cell(s) (e.g. {cells[-1]})" if len(cells) > 1
                   or cells[0] != origin else ""), category="structure")
    if not roots:
        rep.add("no error values", None, None, None, None, True,
                "no formula evaluates to an error", category="structure")
    stale = []
    for title, sd in ctx.wb.sheets.items():
        for key, cached in sd.cached.items():
            if cached is None:
                continue
            v = ctx.ev.get(title, *key)
            if _is_num(cached) and _is_num(v):
                if abs(cached - v) > max(1e-9, 1e-9 * abs(v)):
                    stale.append((title, key, cached, v))
            elif isinstance(cached, str) and isinstance(v, str) and cached != v:
                stale.append((title, key, cached, v))
    if stale:
        t, (r, c), cached, v = stale[0]
        rep.add("cached values", t, cell_ref(r, c), v, cached, False,
                f"{len(stale)} cached value(s) differ from the recomputed ones (first "
                f"{t}!{cell_ref(r, c)}: stored {fmt(cached)}, recomputed {fmt(v)}): stale, or "
                "edited by hand.", category="structure")
    elif any(v is not None for sd in ctx.wb.sheets.values() for v in sd.cached.values()):
        rep.add("cached values", None, None, None, None, True,
                "cached values agree with the recomputed ones", category="structure")
    for sheet, ref, text in ctx.ev.external_refs:
        where = f"{sheet}!{ref}" if sheet and ref else "the workbook"   # names, link parts
        rep.add("external reference", sheet, ref, None, text, False,
                f"{where} refers to another file ({text[:80]}); it was not opened and "
                "evaluates to #REF!", category="structure")
    if ctx.wb.external_links and not ctx.ev.external_refs:
        rep.add("external links", None, None, None, len(ctx.wb.external_links), False,
                f"the workbook links {len(ctx.wb.external_links)} other file(s) "
                "(xl/externalLinks); they were not opened", category="structure")


def _error_code(ctx, origin: str) -> str:
    sheet, _, ref = origin.partition("!")
    if sheet not in ctx.wb.sheets:
        return ""
    v = ctx.ev.get(sheet, *_rc(ref))
    return str(v) if isinstance(v, XlErr) else ""


def validate_workbook(wb: WorkbookData, ev: Evaluation, tol: Tolerances = Tolerances(),
                      base: Inputs | None = None) -> Report:
    """All checks of one evaluated workbook."""
    rep = Report(wb.path, engine=ev.engine)
    rep.notes.extend(ev.notes)
    if wb.macros:
        rep.notes.append("the file contains macros (VBA); they were not run")
    ctx = _Context(wb, ev, tol, rep)
    rep.programmer = _programmer(ctx)
    base = base or Inputs()
    _check_simplified(ctx, base)
    _check_numerical(ctx, base)
    _check_fm(ctx, base)
    _check_web(ctx, base)
    _check_field_log(ctx)
    _structure(ctx)
    return rep


def _programmer(ctx) -> str:
    """PROGRAMMER NAME: by defined name, else the cell right of the label, else the label's
    own text after the colon ("PROGRAMMER NAME: Z. CLARKE", as in Figure 22)."""
    f = ctx.loc.by_name("ProgrammerName")
    if f is not None:
        v = ctx.value(f)
        return "" if v is None or isinstance(v, XlErr) else str(v).strip()
    for t, sd in ctx.wb.sheets.items():
        for (r, c) in ctx.loc._labels.get(t, {}).get("programmer name", []):
            text = sd.constants.get((r, c))
            if isinstance(text, str) and ":" in text and text.split(":", 1)[1].strip():
                return text.split(":", 1)[1].strip()
            for cc in range(c + 1, c + 4):
                v = sd.constants.get((r, cc))
                if isinstance(v, str) and v.strip():
                    return v.strip()
    return ""


def validate(path: str | Path, engine: str = "auto", tol: Tolerances = Tolerances()) -> Report:
    """Read, evaluate and check one file. Raises UnreadableWorkbook / EvaluationError."""
    wb = read_workbook(path)
    ev = evaluate(wb, engine)
    return validate_workbook(wb, ev, tol)


__all__ = ["validate", "validate_workbook", "Report", "Check", "Tolerances", "DEFAULT_WEIGHTS",
           "EvaluationError"]
