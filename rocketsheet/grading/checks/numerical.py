"""Numerical part (Figures 23-26) and the table machinery the Web Numerical part shares.

Checks, each a fixed slot of the rubric (rubric.NUMERICAL_CHECKS): the inputs the table reads,
the parameter cells (launch mass, burnout mass, area, thrust), every column of the time-step
table row by row up to the first row past apogee, every computed cell a formula, the table
reaching apogee, and the summary (apogee, its time, max speed, max acceleration). A column or
summary cell the team did not lay out (no mass column, no max-acceleration cell) takes the
verdict of what it feeds; a required one (time, speed, height, apogee) that is missing fails.

The report names one root cause per mistake: the first wrong cell in dependency order, with
the cells wrong only because of it summarised in one line.

A sheet flown on a thrust curve (``build --motor``, or a team's own, found by
:func:`~rocketsheet.grading.inputs.find_curve`) is checked the same way against the curve
scheme of :mod:`rocketsheet.model.curve`, flown on the curve the workbook itself holds (the
curve is an input: edit a point and the expected table changes with it). Its thrust column is
checked against the interpolated curve, its mass column against the propellant burned in
proportion to the impulse delivered, its net force against the pad hold; the impulse and burn
time cells the table reads are checked against the curve's; its mistakes are named from the
curve's own list (:func:`curve_mistakes`).
"""

from __future__ import annotations

import math
import re
from itertools import repeat

import numpy as np

from ...engine.values import XlErr
from ...errors import InvalidInputs, NoSolution
from ...model import solver
from ...model.curve import curve_numerical
from .. import formula, rubric
from ..context import link
from ..diagnose import match_mistake, numerical_mistakes
from ..inputs import UNIT_MISTAKES, RoleFinder, to_inputs
from ..locate import words
from ..report import InputWarning, fmt, is_num
from ..table import locate_table
from .summary import SummaryChecks

PART = "numerical"
TITLE = "Numerical"
#: columns in dependency order: (key, solver attribute, unit, label)
COLUMNS = (("time", "time_s", "s", "Time"), ("thrust", "thrust_n", "N", "Thrust"),
           ("mass", "mass_kg", "kg", "Mass"), ("drag", "drag_n", "N", "Drag"),
           ("net", "net_force_n", "N", "Net force"),
           ("acc", "acceleration_mps2", "m/s^2", "Acceleration"),
           ("speed", "speed_mps", "m/s", "Speed"), ("height", "height_m", "m", "Height"))
REQUIRED = ("time", "speed", "height")
#: the row-0 cells a team may leave blank or type
ROW0_FREE = ("thrust", "drag", "net", "acc", "mass", "time", "speed", "height")
#: how far an input may be from the assignment's value before a warning (fraction)
PLAUSIBLE = 0.15
ASSIGNED = {"dt": ("dt_s", "s"), "burn_time": ("burn_time_s", "s"),
            "impulse": ("total_impulse_ns", "N-s"), "cd": ("drag_coefficient", ""),
            "rho": ("air_density_kgm3", "kg/m^3"), "diameter": ("diameter_m", "m"),
            "mp": ("propellant_mass_kg", "kg"), "g": ("g_mps2", "m/s^2")}
INPUT_NAMES = {"dt": "Δt", "burn_time": "Burn time", "impulse": "Impulse", "cd": "Cd",
               "rho": "Air density", "diameter": "Diameter", "mp": "Propellant mass",
               "g": "g", "m0": "Launch mass", "mb": "Burnout mass", "rest": "Rocket mass",
               "payload": "Payload", "thrust": "Thrust", "area": "Area"}


def find_sheet_table(ctx, kind: str, names: tuple, title_words: tuple, avoid_words: tuple):
    """(sheet, table) of a method: by our defined names, the sheet's title, else the content
    of each sheet (the time-step table its formulas make)."""
    order = []
    for n in names:
        f = ctx.labels.by_name(n)
        if f and f.sheet not in order:
            order.append(f.sheet)
    for t in ctx.wb.sheets:
        w = words(t)
        if any(x in w for x in title_words) and not any(x in w for x in avoid_words) \
                and t not in order:
            order.append(t)
    order += [t for t in ctx.wb.sheets if t not in order]
    fallback = None
    for t in order:
        key = (t, kind)
        if key not in ctx.tables:
            tab = locate_table(ctx.wb, ctx.ev, t, kind)
            if tab is not None and is_web_table(tab) != (kind == "web") and tab.how == "formulas":
                tab = None
            ctx.tables[key] = tab
        tab = ctx.tables[key]
        if tab is not None:
            if tab.how == "formulas":
                return t, tab
            fallback = fallback or (t, tab)
    if fallback:
        return fallback
    return (order[0] if order and (names or title_words) and _named(ctx, order[0], names,
                                                                     title_words) else None), None


def _named(ctx, sheet, names, title_words) -> bool:
    return any((f := ctx.labels.by_name(n)) and f.sheet == sheet for n in names) or \
        any(x in words(sheet) for x in title_words)


def is_web_table(tab) -> bool:
    if "rho" in tab.columns:
        return True
    h = tab.rep.get("height") or tab.rep.get("alt")
    return bool(h and re.search(r"\^\s*2", h[1]) and ("0.5" in h[1] or "/2" in h[1]))


def check(ctx, base) -> None:
    W = rubric.NUMERICAL_CHECKS
    rep = ctx.report
    sheet, t = find_sheet_table(ctx, "numerical", ("Apogee_Numerical", "Deltat"),
                                ("numerical", "numeric", "method 2"), ("web",))
    if t is None:
        where = f"on sheet {sheet!r}" if sheet else "on any sheet"
        msg = (f"no time-step table found {where}: looked for rows whose formulas repeat down "
               "their columns (speed adding acceleration x Δt to the row above, height adding "
               "speed x Δt) and for a header row with Time, Speed and Height")
        first = True
        for key, w in W.items():
            c = rep.add(f"{TITLE}: {key.replace('_', ' ')}", sheet, None, None, None, False,
                        msg + "." if first else "not checked: no time-step table.",
                        category=PART, part=PART, weight=w)
            c.downstream = not first
            first = False
        return
    _Numerical(ctx, base, sheet, t).run()


class _Numerical(SummaryChecks):
    kind = "numerical"
    part = PART
    title = TITLE
    columns = COLUMNS
    weights = rubric.NUMERICAL_CHECKS

    curve = None    #: the thrust curve the table interpolates (inputs.Curve), if any

    def __init__(self, ctx, base, sheet, t):
        self.ctx, self.base, self.sheet, self.t = ctx, base, sheet, t
        self.rep = ctx.report
        self.checks: dict = {}

    # -- inputs --------------------------------------------------------------------------

    def inputs(self):
        si = RoleFinder(self.ctx, self.sheet, self.t).find()
        self.curve = si.curve
        if si.curve is not None:
            self.ctx.claimed.update(si.curve.cells())
        for key, r in si.roles.items():
            for unit, factor in UNIT_MISTAKES.get(key, ()):
                ref = self._assigned(key)
                if r.value and ref and r.found and abs(r.value / (ref * factor) - 1) < 0.3:
                    r.original = r.value          # grade with the value meant; the input
                    r.value = r.value / factor    # check names the slip
                    break
        try:
            p, missing, ch = to_inputs(si, self.base)
        except InvalidInputs:
            # a unit slip (21 for 0.021 kg) makes no flight: grade with the value meant,
            # the input check names the slip
            for key, r in si.roles.items():
                for unit, factor in UNIT_MISTAKES.get(key, ()):
                    ref = self._assigned(key)
                    if r.value and ref and abs(r.value / (ref * factor) - 1) < 0.3:
                        r.original = r.value
                        r.value = r.value / factor
            try:
                p, missing, ch = to_inputs(si, self.base)
            except InvalidInputs as e:
                return si, None, [f"inputs that describe a flight ({e})"]
        if p is not None:            # what the course checks compare with a team's inputs
            self.rep.inputs_used[self.part] = p
            self.rep.input_cells[self.part] = {k: r.found for k, r in si.roles.items()
                                               if r.found is not None}
            self.rep.tables[self.part] = self.t
        return si, p, missing

    def add(self, key, *args, **kw):
        kw.setdefault("category", self.part)
        kw.setdefault("part", self.part)
        kw.setdefault("weight", self.weights.get(key, 1.0))
        c = self.rep.add(*args, **kw)
        self.checks[key] = c
        return c

    def input_checks(self, si, p, missing):
        title = self.title
        problems = []
        for key, r in si.roles.items():
            if key.startswith("_") or r.value is None:
                continue
            value = getattr(r, "original", r.value)
            for unit, factor in UNIT_MISTAKES.get(key, ()):
                ref = self._assigned(key)
                if ref and abs(value / (ref * factor) - 1) < 0.3 and r.found:
                    problems.append((r, f"{r.found.label or INPUT_NAMES.get(key, key)} "
                                     f"({r.found.where}) is {fmt(value)}: that is the "
                                     f"{INPUT_NAMES.get(key, key).lower()} in {unit}, entered in a "
                                     f"cell the formulas use as "
                                     f"{'kilograms' if unit == 'g' else 'metres' if unit in ('cm', 'mm', 'in') else 'seconds'}"
                                     f" ({'grams entered as kilograms' if unit == 'g' else f'{unit} in a ' + ('metre' if unit != 'ms' else 'second') + ' cell'})."))
                    break
            else:
                if r.found and r.found.how == "role" and r.found.unit in ("g", "cm", "mm") and \
                        SI_OF.get(key) and r.found.unit != SI_OF[key]:
                    problems.append((r, f"{r.found.label} ({r.found.where}) is in "
                                     f"{r.found.unit}, and the formulas use it as "
                                     f"{SI_OF[key]}: convert it first."))
        for key, (param, unit) in ASSIGNED.items():
            r = si.roles.get(key)
            ref = getattr(self.base, param)
            if self.curve is not None and key in ("burn_time", "impulse"):
                continue        # the curve's, checked as parameters
            if r is None or r.value is None or not ref:
                continue
            v = abs(r.value) if key == "g" else r.value
            self.rep.inputs_compared += 1
            if abs(v / ref - 1) > PLAUSIBLE and not any(x[0] is r for x in problems):
                where = f" ({r.found.where})" if r.found else ""
                self.rep.warnings.append(InputWarning(
                    self.part, r.found.sheet if r.found else None,
                    r.found.ref if r.found else None, r.value, ref,
                    f"{title}: {INPUT_NAMES[key]}{where} is {fmt(r.value, unit)}; the "
                    f"assignment's value is {fmt(ref, unit)}. The sheet is checked against "
                    "its own value."))
        sd = self.ctx.wb.sheets[self.t.sheet]
        has_formulas = any((r, c) in sd.formulas for r in self.t.rows[1:]
                           for c in self.t.columns.values())
        if not has_formulas:
            self.add("inputs", f"{title}: inputs", self.sheet, None, None, None, False,
                     "no formula of the table reads the inputs yet: not programmed yet.")
        elif missing:
            self.add("inputs", f"{title}: inputs", self.sheet, None, None, None, False,
                     f"could not find {', '.join(missing)} among the cells the table's "
                     f"formulas read, nor by label on sheet {self.sheet!r}; the assignment's "
                     "values were used for them.")
        elif self.curve is not None and self.curve.problem:
            s_, r_, c_ = self.curve.problem_cell
            from ...engine.address import cell_ref
            msg = self.curve.problem[0].upper() + self.curve.problem[1:] + "."
            self.add("inputs", f"{title}: thrust curve", s_, cell_ref(r_, c_), None,
                     self.ctx.ev.get(s_, r_, c_), False, msg, diagnosis=msg)
        elif problems:
            r, msg = problems[0]
            self.add("inputs", f"{title}: {INPUT_NAMES.get(r.key, r.key)}", r.found.sheet,
                     r.found.ref, None, r.value, False, msg, diagnosis=msg)
        else:
            n = len([k for k in si.roles if not k.startswith("_")])
            curve = "" if self.curve is None else (
                f", and the thrust curve of {len(self.curve.time_s)} points at "
                f"{self.curve.where}")
            self.add("inputs", f"{title}: inputs", self.sheet, None, None, None, True,
                     f"{n} inputs read from the cells the table's formulas use{curve}")

    def _assigned(self, key):
        param = {"diameter": "diameter_m", "mp": "propellant_mass_kg", "dt": "dt_s",
                 "burn_time": "burn_time_s", "payload": "payload_mass_kg",
                 "rest": "rest_mass_kg"}.get(key)
        if key == "m0":
            return self.base.launch_mass_kg
        if key == "mb":
            return self.base.burnout_mass_kg
        return getattr(self.base, param) if param else None

    # -- parameters ----------------------------------------------------------------------

    def parameter_checks(self, si, p):
        """Derived cells the table reads: launch mass, burnout mass, area, thrust."""
        out = []
        spec = (("m0", "Launch mass", p.launch_mass_kg, "kg", ("rest", "payload")),
                ("mb", "Burnout mass", p.burnout_mass_kg, "kg", ("mp",)),
                ("area", "Area", p.area_m2, "m^2", ("diameter", "radius")),
                ("thrust", "Thrust", p.thrust_n, "N", ("impulse",)))
        for key, label, expected, unit, sources in spec:
            r = si.roles.get(key)
            if r is None or r.found is None or not self.ctx.is_formula(r.found):
                continue        # typed in as an input: read as one
            if not any(s in si.roles for s in sources):
                continue
            diag = []
            if key == "mb":
                diag.append(("The burnout mass of Figure 22 (mo - mp/2) is used: mass after "
                             "burnout should be mo - mp.",
                             p.launch_mass_kg - p.propellant_mass_kg / 2))
            if key == "area" and "radius" not in si.roles:
                diag.append(("The diameter is used as the radius: the area is 4 times too "
                             "large.", math.pi * p.diameter_m ** 2))
            c = self.ctx.check_value(self.part, self.title, r.found.label or label, r.found,
                                     expected, unit, weight=self.weights["parameters"],
                                     diagnoses=diag)
            out.append((key, r, c))
        if self.curve is not None:
            out.extend(self.curve_parameter_checks(si))
        return out

    def curve_parameter_checks(self, si):
        """The impulse the mass column divides by and the burn time the thrust column cuts
        off at: the curve's own (its integral; its last time), typed or computed."""
        motor = self.curve.motor
        out = []
        for key, label, expected, unit, why in (
                ("impulse", "Engine impulse", motor.total_impulse_ns, "N-s",
                 "the propellant burns in proportion to the impulse delivered, so the mass "
                 "must divide by the curve's own impulse (the integral of its table, "
                 f"{fmt(motor.total_impulse_ns, 'N-s')}), or the mass after burnout is not "
                 "mo - mp"),
                ("burn_time", "Burn time", motor.burn_time_s, "s",
                 f"the thrust must follow the curve to its last point "
                 f"({fmt(motor.burn_time_s, 's')})")):
            r = si.roles.get(key)
            if r is None or r.found is None:
                continue
            c = self.ctx.check_value(self.part, self.title, r.found.label or label, r.found,
                                     expected, unit, weight=self.weights["parameters"],
                                     must_be_formula=False)
            c.name = f"{self.title}: {label}"
            if not c.passed and not c.diagnosis:
                c.diagnosis = f"not the thrust curve's {label.lower()}: {why}"
                c.message += f" It is not the thrust curve's: {why}."
            out.append((key, r, c))
        return out

    # -- the table -----------------------------------------------------------------------

    off = 0         #: 1 when the table's first row is t = Δt (row 0 left out)

    def values(self, key):
        t = self.t
        col = t.columns[key]
        ev = self.ctx.ev
        vals = ev.column(t.sheet, col, t.rows) if hasattr(ev, "column") else \
            [ev.get(t.sheet, r, col) for r in t.rows]
        if key == "time" and self.time_in_ms(vals):
            vals = [v / 1000.0 if is_num(v) else v for v in vals]
        return [None] * self.off + vals

    def time_in_ms(self, vals) -> bool:
        if self.t.units.get("time") == "ms":
            return True
        dt = getattr(self, "dt", None)
        nums = [v for v in vals[:3] if is_num(v)]
        return bool(dt and len(nums) >= 2 and abs((nums[1] - nums[0]) / (1000 * dt) - 1) < 1e-6)

    def starts_at_dt(self, p) -> int:
        if "time" not in self.t.columns:
            return 0
        self.dt = p.dt_s
        v = [self.ctx.ev.get(self.t.sheet, r, self.t.columns["time"]) for r in self.t.rows[:2]]
        if not all(is_num(x) for x in v):
            return 0
        scale = 1000.0 if self.time_in_ms(v) else 1.0
        return 1 if abs(v[0] / scale - p.dt_s) < 1e-9 and abs(v[1] / scale - 2 * p.dt_s) \
            < 1e-9 else 0

    def compare(self, key, attr, ref, limit):
        """Row indices (up to ``limit``) where the column differs from ``ref``."""
        memo = self.__dict__.setdefault("_compared", {})     # pick_scheme, then run: once
        mk = (key, attr, id(ref), limit, self.off, getattr(self, "dt", None))
        hit = memo.get(mk)
        if hit is not None and hit[0] is ref:
            return list(hit[1]), list(hit[2])
        bad, vals = self._compare(key, attr, ref, limit)
        memo[mk] = (ref, list(bad), list(vals))
        return bad, vals

    def _compare(self, key, attr, ref, limit):
        expected = getattr(ref, attr)
        vals = self.values(key)
        bad = []
        sign_free = key == "drag"
        head = vals[:limit][:len(expected)]
        if head and all(type(v) is float for v in head):
            return self._compare_floats(key, head, expected, sign_free), vals
        if hasattr(expected, "tolist"):
            expected = expected.tolist()       # Python floats, as float(expected[i]) gives
        for i, v in enumerate(vals[:limit]):
            if i >= len(expected):
                break
            e = float(expected[i])
            if i == 0 and key in ROW0_FREE and (v is None or (is_num(v) and (
                    self.ctx.tol.close(v, e) or v == 0))):
                continue
            if self.ctx.tol.close(v, e) or (sign_free and is_num(v) and
                                            self.ctx.tol.close(-v, e)):
                continue
            bad.append(i)
        return bad, vals

    def _compare_floats(self, key, head, expected, sign_free):
        """_compare's loop for a column of floats, in NumPy: the same IEEE operations as
        Tolerances.close (|found - expected| <= max(abs, rel |expected|), both finite), so
        the same rows."""
        tol = self.ctx.tol
        f = np.array(head, dtype=float)
        e = np.asarray(expected[:len(head)], dtype=float)
        finite = np.isfinite(f) & np.isfinite(e)
        allowed = np.maximum(tol.abs, tol.rel * np.abs(e))
        ok = finite & (np.abs(f - e) <= allowed)
        if sign_free:
            ok |= finite & (np.abs(-f - e) <= allowed)
        if key in ROW0_FREE and f[0] == 0.0:
            ok[0] = True                        # row 0 typed as 0 (or left blank)
        return np.flatnonzero(~ok).tolist()

    def run(self):
        ctx, t = self.ctx, self.t
        for c in t.columns.values():
            ctx.claimed.update(zip(repeat(t.sheet), t.rows, repeat(c)))
        si, p, missing = self.inputs()
        if p is None:
            p = self.base
        if si is not None:
            ctx.input_cells = {(r.found.sheet, r.found.row, r.found.col): k
                               for k, r in si.roles.items() if r.found and not k.startswith("_")}
        self.input_checks(si, p, missing)
        params = self.parameter_checks(si, p)
        self.off = self.starts_at_dt(p)
        rows = len(t.rows) + self.off
        try:
            full = self.reference(p, None)
        except (InvalidInputs, NoSolution, ValueError):
            full = self.reference(p, max(rows, 2))
        ref = self.reference(p, rows)
        self.rep.reference_flights[self.part] = full     # the feedback page's reference curve
        limit = self.limit(full, rows)
        scheme_ref, scheme = self.pick_scheme(p, ref, rows, limit)
        results = {}
        for key, attr, unit, label in self.columns:
            if key not in t.columns:
                continue
            bad, vals = self.compare(key, attr, scheme_ref, limit)
            if len(t.rows) < 3:
                bad = list(range(max(limit, 3)))      # an empty table: nothing programmed
                vals = vals + [None] * (len(bad) - len(vals))
            results[key] = (bad, vals, attr, unit, label)
        # root causes: an input in the wrong unit, then parameter cells, then columns by first
        # bad row, in dependency order
        roots = [c for _, _, c in params if not c.passed]
        inp = self.checks.get("inputs")
        if inp is not None and not inp.passed and inp.diagnosis:
            for c in roots:
                link(inp, c, f"{c.name.split(': ', 1)[-1]} ({c.sheet}!{c.cell})")
            roots = [inp]
        col_checks = {}
        order = [k for k, *_ in self.columns]
        failing = sorted((b[0], order.index(k), k) for k, (b, *_ ) in results.items() if b)
        first_root = None
        for _, _, key in failing:
            bad, vals, attr, unit, label = results[key]
            down = bool(roots or (first_root is not None and self.depends(key, first_root[0])))
            c = self.column_failure(key, bad, vals, attr, unit, label, scheme_ref, p, rows,
                                    lambda: self.mistakes(p, rows), diagnose=not down)
            col_checks[key] = c
            if down:
                link(roots[0] if roots else first_root[1], c,
                     f"{label} ({len(bad)} row{'s' if len(bad) > 1 else ''})")
            else:
                if first_root is None:
                    first_root = (key, c)
        for key, attr, unit, label in self.columns:
            if key in col_checks:
                self.checks[key] = col_checks[key]
                continue
            if key in results:
                n = min(limit, len(t.rows))
                c = self.add(key, f"{self.title}: {label} column", t.sheet,
                             self.span(key), None, None, True,
                             f"{label} column: all {n} rows match" + (
                                 f" (scheme: {scheme})" if scheme else ""))
                continue
            if key in REQUIRED or (self.kind == "web" and key in ("alt",)):
                self.add(key, f"{self.title}: {label} column", t.sheet, None, None, None, False,
                         f"no {label.lower()} column found in the table at {t.sheet}!"
                         f"{self.anchor()}: looked for a column whose formulas "
                         + self.what_column(key) + " and for a header such as "
                         f"'{label}'.")
            else:
                self.checks[key] = None
        for key, attr, unit, label in self.columns:
            if key in self.checks and self.checks[key] is None:
                self.checks[key] = self.ctx.follow(self.part, self.title, f"{label} column",
                                                   self.checks.get("speed"),
                                                   self.weights.get(key, 1.0),
                                                   f"{label.lower()} column")
        self.hardcoded()
        self.reaches_apogee(full, ref)
        owner = roots[0] if roots else (first_root[1] if first_root else None)
        pending = getattr(self, "_pending_downstream", None)
        if pending is not None and owner is not None:
            link(owner, pending, "the table never reaching apogee")
        self.summary(full, scheme_ref, scheme, results, first_root, roots)

    def reference(self, p, rows, **variant):
        if self.curve is not None:
            return curve_numerical(p, self.curve.motor, rows, **variant)
        return solver.numerical(p, rows)

    def mistakes(self, p, rows):
        if self.curve is not None:
            return curve_mistakes(p, self.curve.motor, rows)
        return mistakes_cache(self, p, rows)

    def limit(self, full, rows):
        """Rows compared: through the first row past apogee (the paper keeps the drag's sign
        after apogee; a team that turns it is not wrong about the apogee)."""
        if full.first_negative_row >= 0:
            return min(rows, full.first_negative_row + 1)
        return rows

    def pick_scheme(self, p, ref, rows, limit):
        """The reference, else the schemes of the paper's own teams if the whole table
        follows one of them."""
        if self.follows(ref, limit) or self.kind != "numerical":
            return ref, ""
        if self.curve is not None:
            return self.pick_curve_scheme(p, ref, rows, limit)
        for name, kw, q in (
                ("the 'before' thrust cut-off (t < Bt), as the paper's own sheet", {},
                 p.replace(thrust_cutoff="before")),
                ("explicit Euler (H from the previous speed)", {"integrator": "explicit"}, p),
                ("the 'before' cut-off with explicit Euler", {"integrator": "explicit"},
                 p.replace(thrust_cutoff="before"))):
            if q.thrust_cutoff == p.thrust_cutoff and q is not p and "before" in name:
                continue
            variant = solver.numerical(q, rows, **kw)
            if self.follows(variant, limit):
                self.adopt_scheme(name, solver.numerical(q, None, **kw))
                return variant, name
        return ref, ""

    def follows(self, variant, limit) -> bool:
        """Whether every column the table has matches ``variant`` (a reference flight)."""
        return all(not self.compare(k, a, variant, limit)[0] for k, a, *_ in self.columns
                   if k in self.t.columns)

    def adopt_scheme(self, name: str, full) -> None:
        """Judge the sheet on the named scheme (whose whole flight is ``full``), and say so."""
        self.ctx.report.scheme = name
        self.ctx.report.notes.append(
            f"{self.title} sheet follows {name}; judged on its apogee (within "
            f"{self.ctx.tol.scheme_rel:.0%} of the reference).")
        self.scheme_full = full

    def pick_curve_scheme(self, p, ref, rows, limit):
        """The curve scheme with the impulse delivered summed over the time steps (the
        trapezoid rule on the thrust column) instead of integrated along the curve: judged on
        its apogee, as the paper teams' schemes are."""
        name = ("the impulse delivered as a running trapezoid sum of the thrust column (not "
                "the exact integral of the curve)")
        variant = self.reference(p, rows, impulse="steps")
        if self.follows(variant, limit):
            full = self.reference(p, None)
            self.adopt_scheme(name, self.reference(p, len(full.time_s), impulse="steps"))
            return variant, name
        return ref, ""

    def anchor(self):
        t = self.t
        c0 = min(t.columns.values())
        return formula.where(t.sheet, t.rows[0], c0).split("!")[1]

    def span(self, key):
        t = self.t
        c = t.columns[key]
        from ...engine.address import cell_ref
        return f"{cell_ref(t.rows[0], c)}:{cell_ref(t.rows[-1], c)}"

    @staticmethod
    def what_column(key):
        return {"time": "step by Δt (previous + Δt, or n x Δt)",
                "speed": "add acceleration x Δt to the row above",
                "height": "add speed x Δt to the row above",
                "alt": "add speed x Δt (+ 1/2 a Δt²) to the row above"}.get(key, "compute it")

    def depends(self, key, on):
        """Does column ``key`` read column ``on`` (in any row), directly or through others?"""
        if self.curve is not None:
            return self.depends_through_helpers(key, on)
        t = self.t
        graph = {}
        for k, (r, text) in t.rep.items():
            cols = {ref.c1 for ref in formula.refs(self.ctx.wb, t.sheet, text)
                    if ref.sheet == t.sheet and ref.is_cell}
            graph[k] = {kk for kk, cc in t.columns.items() if cc in cols and kk != k}
        seen, todo = set(), [key]
        while todo:
            k = todo.pop()
            for d in graph.get(k, ()):
                if d == on:
                    return True
                if d not in seen:
                    seen.add(d)
                    todo.append(d)
        # a column with no formula of its own (typed) depends on nothing
        return False

    def depends_through_helpers(self, key, on):
        """:meth:`depends` through the columns the table holds beside the ones it checks (a
        curve sheet's curve point and impulse delivered): by column, in one row's formulas."""
        t = self.t
        if key not in t.rep or on not in t.columns:
            return False
        row = t.rep[key][0]
        sd = self.ctx.wb.sheets[t.sheet]
        target = t.columns[on]
        seen, todo = set(), [t.columns[key]]
        while todo:
            c = todo.pop()
            text = sd.formulas.get((row, c))
            if not text:
                continue
            for ref in formula.refs(self.ctx.wb, t.sheet, text):
                if ref.sheet != t.sheet or not ref.is_cell or ref.row_abs or \
                        abs(ref.r1 - row) > 2:
                    continue
                if ref.c1 == target and ref.c1 != t.columns[key]:
                    return True
                if ref.c1 not in seen:
                    seen.add(ref.c1)
                    todo.append(ref.c1)
        return False

    def summary_cells(self) -> dict:
        """:meth:`SummaryChecks.summary_cells`, without the cells of a curve sheet's own helper
        columns (its impulse delivered reads the time through INDEX, like an apogee time)."""
        out = super().summary_cells()
        if self.curve is not None:
            t = self.t
            sd = self.ctx.wb.sheets[t.sheet]
            mid = t.rows[len(t.rows) // 2]
            for k, f in list(out.items()):
                if f.sheet == t.sheet and f.how == "role" and \
                        t.rows[0] <= f.row <= t.rows[-1] and (mid, f.col) in sd.formulas:
                    del out[k]
        return out

    def summary_root(self, key, c, f, col, results, first_root, roots):
        # a curve sheet's time of apogee follows its height column: a wrong height is its cause
        if self.curve is not None and key == "apogee_time" and not results.get("time", [[]])[0] \
                and results.get("height", [[]])[0] and first_root is not None:
            v, shown = self.ctx.value(f), None
            hs, tv = self.values("height"), self.values("time")
            idx = [i for i, h in enumerate(hs) if is_num(h)]
            if idx:
                top = max(idx, key=lambda i: hs[i])
                shown = tv[top] if top < len(tv) else None
            if is_num(v) and is_num(shown) and abs(v - shown) <= 1e-9 * max(1, abs(v)):
                owner = roots[0] if roots else first_root[1]
                if owner is not c:
                    link(owner, c, c.name.split(": ")[-1] + f" ({c.sheet}!{c.cell})")
                return
        super().summary_root(key, c, f, col, results, first_root, roots)

    def column_failure(self, key, bad, vals, attr, unit, label, ref, p, rows, mistakes,
                       diagnose: bool = True):
        t, ctx = self.t, self.ctx
        i = bad[0]
        r = t.rows[max(i - self.off, 0)]
        col = t.columns[key]
        where = formula.where(t.sheet, r, col)
        cell = where.split("!")[1]
        expected = getattr(ref, attr)
        e = float(expected[i]) if i < len(expected) else None
        v = vals[i]
        sd = ctx.wb.sheets[t.sheet]
        text = sd.formulas.get((r, col))
        tsec = float(ref.time_s[i]) if i < len(ref.time_s) else None
        if len(t.rows) < 3:      # an empty table: say so, not "3 of 1 rows differ"
            n = len(t.rows)
            head = (f"{label} column: not programmed ({n} row{'' if n == 1 else 's'} of the "
                    f"table found); first at {where} (t = {fmt(tsec)} s)")
        else:
            head = (f"{label} column: {len(bad)} of {min(len(vals), self.limit_rows(ref))} "
                    f"rows differ; first at {where} (t = {fmt(tsec)} s)")
        diag = None
        shp = t.shapes.get(key)
        rep_row, rep_text = t.rep.get(key, (None, None))
        if text is None and not is_num(sd.constants.get((r, col))):
            diag = f"{cell} is empty"
        elif text is None:
            diag = f"{cell} is a typed number ({fmt(v)}), not a formula: hard-coded"
        elif shp and formula.shape(text, r, col) != shp and rep_text:
            want = formula.shifted(rep_text, rep_row, col, r)
            diag = (f"{cell}'s formula differs from the rows above and below it ({text} "
                    f"instead of {want})")
        if isinstance(v, XlErr):
            diag = (diag + "; " if diag else "") + f"{cell} is {v}{ctx.error_reason(v, where)}"
        if diag is None and key == "time":
            si_lit = self.time_literal()
            if si_lit is not None:
                diag = (f"the time column steps by a typed {fmt(si_lit)} instead of "
                        f"referring to Δt ({fmt(p.dt_s)} s)")
            elif i > 0 and is_num(v) and is_num(vals[i - 1]):
                diag = (f"the time step is not uniform: {where} is {fmt(v - vals[i - 1])} s "
                        f"after the row above; Deltat is {fmt(p.dt_s)} s")
        if diag is None and diagnose:
            diag = _factor(vals, expected, unit, bad)
        if diag is None and diagnose:
            m = match_mistake(vals, expected, mistakes(), attr, ctx.tol)
            if m is not None:
                diag = m.text
        if diag is None and diagnose and self.curve is not None and key == "net" and \
                e == 0 and is_num(v) and i < len(ref.thrust_n):
            weight = float(ref.mass_kg[i]) * p.g_mps2
            if ctx.tol.close(v, float(ref.thrust_n[i]) - weight + float(ref.drag_n[i])):
                diag = (f"The rocket is not held on the pad: the thrust "
                        f"({fmt(float(ref.thrust_n[i]), 'N')}) does not exceed the weight "
                        f"({fmt(weight, 'N')}) yet, so the net force is 0 (IF(AND(height <= 0, "
                        "thrust <= mass x g), 0, ...))")
        msg = f"{head}: {fmt(v)}, expected {fmt(e, unit)}." + (f" {diag}." if diag and
                                                                 not diag.endswith(".") else
                                                                 f" {diag}" if diag else "")
        hint = diag.split(": ", 1)[-1] if diag and (" in feet: " in diag or
                                                    " in mph: " in diag) else diag
        smsg = f"{head}: {fmt(v)}." + (f" {hint}." if hint and not hint.endswith(".")
                                       else f" {hint}" if hint else "")
        name = f"{self.title}: {label} column"
        if key == "time":
            name = f"{self.title}: uniform time step" if diag and "not uniform" in diag \
                else name
        c = self.add(key, name, t.sheet, cell, e, v, False, msg, diagnosis=diag,
                     student_message=smsg)
        return c

    def limit_rows(self, ref):
        return len(self.t.rows)

    def time_literal(self):
        t = self.t
        rr = t.rep.get("time")
        if not rr:
            return None
        refs = [x for x in formula.refs(self.ctx.wb, t.sheet, rr[1]) if x.is_cell and not (
            x.sheet == t.sheet and x.c1 in t.columns.values() and not x.row_abs)]
        if refs:
            return None
        nums = [x for x in formula.numbers(rr[1]) if x not in (0.0, 1.0)]
        return nums[0] if nums else None

    def hardcoded(self):
        t, sd = self.t, self.ctx.wb.sheets[self.t.sheet]
        typed, formulas_n = [], 0
        from ...engine.address import cell_ref
        for key, col in t.columns.items():
            if key in ("step",):
                continue
            cells = list(zip(t.rows, repeat(col)))
            is_formula = list(map(sd.formulas.__contains__, cells))
            n = sum(is_formula)
            formulas_n += n
            if n < len(cells):
                for i, (rc, f) in enumerate(zip(cells, is_formula)):
                    if not f and i > 0 and is_num(sd.constants.get(rc)):
                        typed.append(cell_ref(*rc))
        if typed:
            self.add("formulas", f"{self.title}: hard-coded table cells", t.sheet, typed[0],
                     "formula", sd.constants.get(_rc(typed[0])), False,
                     f"{len(typed)} cells of the table hold typed numbers, not formulas "
                     f"(first {t.sheet}!{typed[0]}): hard-coded.", diagnosis="hard-coded")
        elif formulas_n == 0:
            self.add("formulas", f"{self.title}: formulas in the table", t.sheet, None, None,
                     None, False, "the table has no formulas: not programmed yet.")
        else:
            self.add("formulas", f"{self.title}: formulas in the table", t.sheet, None, None,
                     None, True, "every computed table cell is a formula")

    def reaches_apogee(self, full, ref):
        t = self.t
        speeds = self.values("speed") if "speed" in t.columns else []
        need = full.first_negative_row + 1 if full.first_negative_row >= 0 else None
        if not any(is_num(v) for v in speeds):
            self.add("reaches_apogee", f"{self.title}: table reaches apogee", t.sheet, None,
                     None, None, False, "the table has no speeds: not programmed yet.")
            return
        last = t.rows[-1]
        from ...engine.address import cell_ref
        at = cell_ref(last, t.columns["speed"])
        if need is None or len(t.rows) + self.off >= need:
            # long enough for the reference flight. Judged on the length alone, not on the
            # sign of the speeds: a mistake upstream (or a deleted cell, which restarts the
            # speed from 0) changes the signs, and is reported by the column checks as the
            # cause; a sign test here would let removing work raise the score.
            self.add("reaches_apogee", f"{self.title}: table reaches apogee", t.sheet, None,
                     None, None, True,
                     f"the table has the {need or len(t.rows)} rows the reference flight "
                     "needs to reach apogee")
            return
        more = (f"; it needs {need} rows (the reference apogee is "
                f"{fmt(full.apogee_m, 'm')} at {fmt(full.apogee_time_s, 's')})") if need else ""
        sign = "" if any(is_num(v) and v < 0 for v in speeds) else \
            " (the speed never turns negative)"
        self.add("reaches_apogee", f"{self.title}: table reaches apogee", t.sheet, at,
                 "a negative speed", speeds[-1], False,
                 f"the table is too short: it ends at {t.sheet}!{at} (row {len(t.rows)}) "
                 f"before apogee{sign}{more}: extend the table.",
                 student_message=f"the table is too short: it ends at {t.sheet}!{at} before "
                 f"apogee{sign}: extend the table.",
                 diagnosis="table too short")


def _factor(vals, expected, unit, bad):
    """A column that is the reference times a unit factor (feet, mph) at every wrong row."""
    ratios = [vals[i] / float(expected[i]) for i in bad if i < len(expected) and is_num(vals[i])
              and abs(float(expected[i])) > 1e-9]
    if len(ratios) < 3:
        return None
    for factor, text in ((3.28084, "the column holds feet, not metres"),
                         (2.23694, "the column holds mph, not m/s"),
                         (-1.0, "the sign is reversed")):
        if all(abs(r / factor - 1) < 1e-4 for r in ratios):
            if factor > 0 and unit not in ("m", "m/s"):
                continue
            return f"{fmt(vals[bad[0]])} is {fmt(float(expected[bad[0]]), unit)} in " \
                f"{'feet' if factor > 3 else 'mph'}: {text}" if factor > 0 else text.capitalize()
    return None


SI_OF = {"diameter": "m", "mp": "kg", "m0": "kg", "mb": "kg", "rest": "kg", "payload": "kg"}


def _rc(ref):
    from ...engine.address import parse_ref
    return parse_ref(ref)


def curve_mistakes(p, motor, rows):
    """The usual mistakes of a sheet flown on a thrust curve, each the curve scheme with it
    applied (cached for one sheet). The mass mistakes come first: a constant thrust burns the
    propellant in proportion to time too, and a wrong mass column is named by its own."""
    key = ("curve", p, motor, rows)
    if key in _MISTAKES:
        return _MISTAKES[key]
    from ..diagnose import Mistake
    out = []
    for mkey, text, kw in (
            ("no_mass_drop", "The mass is never reduced: the propellant should burn in "
             "proportion to the impulse delivered (mass = mo - mp x delivered / total).",
             {"mass": "constant"}),
            ("mass_by_time", "The propellant burns in proportion to time (mo - mp x t / Bt), "
             "not to the impulse delivered.", {"mass": "time"}),
            ("mass_at_burnout", "The mass drops from mo to mo - mp at burnout: with a curve "
             "the propellant burns in proportion to the impulse delivered.",
             {"mass": "burnout"}),
            ("constant_thrust", "The thrust is constant (the curve's average, impulse / burn "
             "time): it should interpolate the thrust curve between the two points around t.",
             {"thrust": "average"}),
            ("thrust_not_interpolated", "The thrust is the curve point at or before t, not "
             "interpolated between the two points around it.", {"thrust": "step"}),
            ("drag_sign", "The drag has the wrong sign: it pushes the rocket up "
             "(drag = +1/2 Cd rho A V^2).", {"drag_sign": +1.0}),
            ("no_drag", "The drag is left out.", {"drag_sign": 0.0}),
            ("no_pad_hold", "The rocket is not held on the pad: the net force must be 0 until "
             "the thrust exceeds the weight (height 0 and thrust <= mass x g).",
             {"pad_hold": False})):
        try:
            out.append(Mistake(mkey, text, curve_numerical(p, motor, rows, **kw)))
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            pass
    try:
        out.append(Mistake("diameter_as_radius", "The diameter is used as the radius: the "
                           "area is 4 times too large.",
                           curve_numerical(p.replace(diameter_m=2 * p.diameter_m), motor,
                                           rows)))
    except (InvalidInputs, NoSolution, ValueError):
        pass
    _MISTAKES.clear()
    _MISTAKES[key] = out
    return out


_MISTAKES: dict = {}


def mistakes_cache(obj, p, rows):
    key = (id(obj), rows)
    if key not in _MISTAKES:
        _MISTAKES.clear()
        _MISTAKES[key] = numerical_mistakes(p, rows)
    return _MISTAKES[key]
