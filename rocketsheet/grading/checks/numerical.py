"""Numerical part (Figures 23-26): the time-step table, judged as a program.

The table is found by its recurrences wherever it sits (:mod:`rocketsheet.grading.table`),
its inputs by their roles (:mod:`rocketsheet.grading.roles`), its results by what they read
(:mod:`rocketsheet.grading.results`); the checks are :class:`.tablepart.TablePart`'s. A table
that follows a stated variant (the thrust cut-off before Bt, explicit Euler, the propellant
burned in proportion to time) is judged on that variant's own numbers and reported by name.

A sheet flown on a thrust curve the workbook holds (:mod:`rocketsheet.grading.curve`) is
checked against the curve scheme of :mod:`rocketsheet.model.curve`: its thrust against the
interpolated curve, its mass against the propellant burned in proportion to the impulse
delivered, its net force against the pad hold; the impulse and burn time cells the table
reads against the curve's own; its mistakes from the curve's list. The impulse delivered
summed over the rows (a running trapezoid) is a stated variant.
"""

from __future__ import annotations

import dataclasses

from ...engine.address import cell_name, cell_ref
from ...model import variants as V
from ...model.curve import curve_numerical
from .. import diagnose as M
from .. import rubric
from .. import trees as T
from ..curve import curve_mistakes
from ..locate import Found, normalise
from ..report import fmt, is_num
from ..roles import label_of
from .tablepart import TablePart

PART = "numerical"
TITLE = "Numerical"
#: columns in dependency order: (key, solver attribute, unit, label)
COLUMNS = (("time", "time_s", "s", "Time"), ("thrust", "thrust_n", "N", "Thrust"),
           ("mass", "mass_kg", "kg", "Mass"), ("drag", "drag_n", "N", "Drag"),
           ("net", "net_force_n", "N", "Net force"),
           ("acc", "acceleration_mps2", "m/s^2", "Acceleration"),
           ("speed", "speed_mps", "m/s", "Speed"), ("height", "height_m", "m", "Height"))
#: words of a sheet name that say it holds this method
SHEET_WORDS = ("numerical", "numeric", "method 2", "metodo 2", "numerisch", "numerique",
               "part 2")


class Numerical(TablePart):
    kind = "numerical"
    part = PART
    title = TITLE
    columns = COLUMNS
    weights = rubric.NUMERICAL_CHECKS
    REFERENCE = V.REFERENCE
    SUMMARY = (("apogee", "apogee_m", "m", "Apogee", "height"),
               ("apogee_time", "apogee_time_s", "s", "Time of apogee", "time"),
               ("max_speed", "max_speed_mps", "m/s", "Max speed", "speed"),
               ("max_acc", "max_acceleration_mps2", "m/s^2", "Max acceleration", "acc"))

    def flight(self, p, rows, scheme=None):
        scheme = self.own_drag(scheme or self.REFERENCE)
        return V.numerical_variant(p, rows or V.rows_needed(p, scheme), scheme)

    def own_drag(self, scheme):
        """The scheme with the sheet's own drag convention: a drag written -k V|V| (or with
        SIGN(V)) opposes the motion after apogee too, where the paper's -k V^2 points down;
        the rows differ only once the speed a row's drag reads is negative (the apogee row
        of explicit Euler, which reads its own row's speed)."""
        if scheme.drag_opposes_motion or not self._drag_follows_speed_sign():
            return scheme
        return dataclasses.replace(scheme, drag_opposes_motion=True)

    def _drag_follows_speed_sign(self) -> bool:
        hit = getattr(self, "_drag_abs", None)
        if hit is None:
            col = [x for x in self.t.column("drag") if x is not None] \
                if getattr(self, "t", None) is not None else []
            tree = self.program.tree(col[len(col) // 2]) if col else None
            hit = self._drag_abs = tree is not None and \
                bool({"ABS", "SIGN"} & set(T.functions(tree)))
        return hit

    def variants(self, p):
        before = p.replace(thrust_cutoff="before")
        yield "the 'before' thrust cut-off (t < Bt), as the paper's own sheet", before, \
            self.REFERENCE
        yield "explicit Euler for the height (H from the previous speed)", p, \
            V.Scheme(integrator="explicit")
        yield "the 'before' cut-off with explicit Euler for the height", before, \
            V.Scheme(integrator="explicit")
        yield "explicit Euler (every force from the row's own speed)", p, \
            V.Scheme(integrator="euler")
        yield "explicit Euler (every force from the row's own speed), thrust while t < Bt", \
            before, V.Scheme(integrator="euler")
        yield "explicit Euler for the speed (every force from the row's own speed), the " \
            "height from the new speed", p, V.Scheme(integrator="euler_new_height")
        yield "the mass burned in proportion to time during the burn", p, \
            V.Scheme(mass="linear")
        yield "the trapezoid rule for the height (H from the mean of the two speeds)", p, \
            V.Scheme(integrator="trapezoid")
        averaged = ("the thrust averaged over each step (T times the share of the step "
                    "before the burn time: the whole impulse, the last step a part of it)")
        yield averaged, p, V.Scheme(thrust="averaged")
        yield averaged + ", the launch mass while t <= Bt", p, V.Scheme(thrust="averaged_time")
        if self._rounded_steps():
            yield "the thrust while the step number is at most ROUND(Bt/Δt), the burn " \
                "rounded to whole steps", p, V.Scheme(thrust="nearest")
        coast = self._stated_coast_step(p)
        if coast is not None:
            two = (f"two stated time steps ({fmt(p.dt_s)} s while burning, {fmt(coast)} s "
                   "coasting, from their own input cells)")
            yield two, p, V.Scheme(coast_dt=coast)
            yield two + ", the coast step from the last burning row", p, \
                V.Scheme(coast_dt=coast, coast_switch="rows")
        # the stated schemes with the paper's own cut-off too
        yield "the mass burned in proportion to time during the burn, thrust while t < Bt", \
            before, V.Scheme(mass="linear")
        yield "the trapezoid rule for the height, thrust while t < Bt", before, \
            V.Scheme(integrator="trapezoid")

    def _rounded_steps(self) -> bool:
        """Whether the thrust compares a step number with a cell ROUND(Bt/Δt, 0)."""
        t = getattr(self, "t", None)
        col = [x for x in t.column("thrust") if x is not None] if t is not None else []
        tree = self.program.tree(col[len(col) // 2]) if col else None
        return tree is not None and any(
            (self.program.formula(y) or "").upper().replace(" ", "").startswith("=ROUND(")
            for y in T.cells(tree))

    def _stated_coast_step(self, p):
        """The coast rows' own time step, s, where the time column steps by Δt during the burn
        and by another input cell's value after it (two steps a team states); None where it
        steps by one Δt, or by a number typed inside its formulas (a mistake, named so)."""
        t = getattr(self, "t", None)
        col = [x for x in t.column("time") if x is not None] if t is not None else []
        vals = [self.program.value(x) for x in col]
        if len(vals) < 8 or not all(is_num(v) for v in vals):
            return None
        step = float(vals[-1]) - float(vals[-2])
        if abs(step - p.dt_s) <= 1e-9 * max(1.0, p.dt_s) or step <= 0:
            return None
        mine = t.all_cells()
        for x in col[-3:]:
            tree = self.program.tree(x)
            if tree is None or [v for v in T.numbers(tree) if v not in (0.0, 1.0)]:
                return None
        held = {y for x in col[-3:] for y in T.cells(self.program.tree(x)) if y not in mine}
        # a step column of its own (IF(t < Bt, dt, dt_coast)): the inputs its cells read
        held |= {z for y in list(held) if self.program.is_formula(y)
                 for z in T.cells(self.program.tree(y)) if z not in mine}
        for y in sorted(held):
            v = self.program.value(y)
            if is_num(v) and not self.program.is_formula(y) and \
                    abs(float(v) - step) <= 1e-9 * max(1.0, step):
                return float(v)
        return None

    def mistakes(self, p, rows):
        return M.numerical_mistakes(p, rows, self.own_drag(self.scheme))


# ----------------------------------------------------------------------------------------
# A sheet flown on a thrust curve (``build --motor``, or a team's own)


STEPS = ("the impulse delivered as a running trapezoid sum of the thrust column (not the exact "
         "integral of the curve)")


class CurveNumerical(Numerical):
    """A numerical table whose thrust interpolates a curve the workbook holds."""

    def __init__(self, ctx, base, table, curve):
        super().__init__(ctx, base, table)
        self.curve = curve
        ctx.claimed.update(curve.cells())

    def flight(self, p, rows, scheme=None):
        motor = self.curve.motor
        kw = {} if scheme in (None, self.REFERENCE) else scheme
        if rows is None:
            rows = len(curve_numerical(p, motor, None).time_s)
        return curve_numerical(p, motor, rows, **kw)

    def variants(self, p):
        yield STEPS, p, {"impulse": "steps"}

    def mistakes(self, p, rows):
        return curve_mistakes(p, self.curve.motor, rows)

    def inputs(self):
        roles, reading = super().inputs()
        motor = self.curve.motor
        self.curve_cells = {k: reading.cells.pop(k, None) for k in ("impulse", "burn_time",
                                                                     "thrust")}
        self.curve_cells.update(self._curve_cells(roles))
        reading.values["total_impulse_ns"] = motor.total_impulse_ns
        reading.values["burn_time_s"] = motor.burn_time_s
        reading.missing = [m for m in reading.missing if "impulse" not in m and
                           "burn time" not in m]
        return roles, reading

    def _curve_cells(self, roles) -> dict:
        """The impulse the mass column divides by and the burn time the thrust cuts off at:
        the cells the table reads for them."""
        prog, t = self.program, self.t
        total = self.curve.motor.total_impulse_ns
        out = {}
        mine, curve = t.all_cells(), self.curve.cells()
        burn, _ = self.burn_coast()
        for key, col in (("impulse", "mass"), ("burn_time", "thrust"), ("burn_time", "impulse")):
            x = t.column(col)[burn] if col in t.cells else None
            tree = prog.tree(x) if x is not None else None
            if tree is None or key in out:
                continue
            parts = T.if_parts(tree)
            scope = parts[0] if key == "burn_time" and parts else tree
            for y in T.cells(scope):
                if y in mine or y in curve or y in (t.dt_cells or []):
                    continue
                v = prog.value(y)
                if not is_num(v):
                    continue
                if key == "impulse" and v > 1 and abs(v / total - 1) < 0.5:
                    out[key] = y
                elif key == "burn_time" and 0 < v <= 1000:
                    out[key] = y
        return out

    def input_checks(self, roles, reading, p) -> None:
        super().input_checks(roles, reading, p)
        c = self.checks.get("inputs")
        if self.curve.problem:
            s_, r_, c_ = self.curve.problem_cell
            msg = self.curve.problem[0].upper() + self.curve.problem[1:] + "."
            if c is not None:
                self.rep.checks.remove(c)
            self.add("inputs", f"{self.title}: thrust curve", s_, cell_ref(r_, c_), None,
                     prog_value(self.program, (s_, r_, c_)), False, msg, diagnosis=msg)
        elif c is not None and c.passed:
            c.message += (f", and the thrust curve of {len(self.curve.time_s)} points at "
                          f"{self.curve.where}")

    def parameter_checks(self, roles, p) -> None:
        super().parameter_checks(roles, p)
        self.params = [c for c in self.params if not c.name.endswith(": Thrust")]
        motor = self.curve.motor
        for key, label, expected, unit, why in (
                ("impulse", "Engine impulse", motor.total_impulse_ns, "N-s",
                 "the propellant burns in proportion to the impulse delivered, so the mass "
                 "must divide by the curve's own impulse (the integral of its table, "
                 f"{fmt(motor.total_impulse_ns, 'N-s')}), or the mass after burnout is not "
                 "mo - mp"),
                ("burn_time", "Burn time", motor.burn_time_s, "s",
                 f"the thrust must follow the curve to its last point "
                 f"({fmt(motor.burn_time_s, 's')})")):
            x = self.curve_cells.get(key)
            if isinstance(x, list):
                x = x[0].cell if x and x[0].cell else None
            if x is None:
                continue
            f = Found(x[0], x[1], x[2], "role", label_of(self.program, x))
            c = self.ctx.check_value(self.part, self.title, f.label or label, f, expected, unit,
                                     weight=self.weights["parameters"], must_be_formula=False)
            c.name = f"{self.title}: {label}"
            if not c.passed and not c.diagnosis:
                c.diagnosis = f"not the thrust curve's {label.lower()}: {why}"
                c.message += f" It is not the thrust curve's: {why}."
            self.params.append(c)

    def column_failure(self, key, bad, vals, attr, unit, label, ref, p, rows, diagnose=True):
        c = super().column_failure(key, bad, vals, attr, unit, label, ref, p, rows, diagnose)
        i = bad[0]
        v = vals[i]
        if diagnose and not c.diagnosis and key == "net" and i < len(ref.thrust_n) and \
                float(ref.net_force_n[i]) == 0 and is_num(v):
            weight = float(ref.mass_kg[i]) * p.g_mps2
            if self.ctx.tol.close(v, float(ref.thrust_n[i]) - weight + float(ref.drag_n[i])):
                diag = (f"The rocket is not held on the pad: the thrust "
                        f"({fmt(float(ref.thrust_n[i]), 'N')}) does not exceed the weight "
                        f"({fmt(weight, 'N')}) yet, so the net force is 0 (IF(AND(height <= 0, "
                        "thrust <= mass x g), 0, ...))")
                c.diagnosis = diag
                c.message += f" {diag}."
        return c


def prog_value(program, cell):
    return program.value(cell)


def pick(tables, web: bool):
    """The table of a part among the workbook's: by its scheme, then the sheet's name."""
    mine = [t for t in tables if t.web == web]
    if not mine:
        return None
    web_words = ("web", "method 4", "metodo 4", "simulator")
    words = SHEET_WORDS if not web else web_words
    other = web_words if not web else ()

    def rank(t):          # "Web Numerical" is the web sheet's name, not the numerical's
        w = normalise(t.sheet)[0]
        return (any(x in w for x in other), not any(x in w for x in words), -t.n)
    return sorted(mine, key=rank)[0]


def typed_table(ctx, words) -> str:
    """What a sheet holds where a table should be: typed values (pasted), or formulas that
    only link typed numbers on another sheet; "" when neither."""
    from .. import trees as T
    prog = ctx.program
    order = sorted(ctx.wb.sheets, key=lambda t: not any(w in normalise(t)[0] for w in words))
    for sheet in order:
        sd = ctx.wb.sheets[sheet]
        cols: dict = {}
        for (r, c), v in sd.constants.items():
            if isinstance(v, float):
                cols.setdefault(c, []).append(r)
        typed = [c for c, rows in cols.items() if len(rows) >= 30]
        links: dict = {}
        for (r, c) in sd.formulas:
            t = prog.tree((sheet, r, c))
            if t is not None and T.is_cell(t) and t[1] != sheet and \
                    not prog.is_formula(T.cell_of(t)):
                links.setdefault(t[1], 0)
                links[t[1]] += 1
        zeroed = [(r, c) for (r, c) in sorted(sd.formulas)
                  if "0*" in (text := prog.formula((sheet, r, c)) or "") or "*0" in text
                  if _zeroed(prog.tree((sheet, r, c)))]
        if len(zeroed) >= 30:
            r, c = zeroed[0]
            adds = sorted({y for rc in zeroed for y in _added(prog.tree((sheet,) + rc))
                           if not prog.is_formula(y)})
            where = f" ({cell_name(*adds[0])} ...)" if adds else ""
            return (f" On sheet {sheet!r}, {len(zeroed)} formulas multiply their computation "
                    f"by 0 ({cell_name(sheet, r, c)}: {prog.formula((sheet, r, c))}) and add a "
                    f"typed number{where}: the values are typed numbers, not computed; "
                    "nothing is programmed.")
        if links and max(links.values()) >= 30:
            other = max(links, key=links.get)
            return (f" The table on sheet {sheet!r} is {links[other]} links (=\'{other}\'!...) "
                    f"to typed numbers on the (hidden) sheet {other!r}: not computed, nothing "
                    "is programmed.")
        if len(typed) >= 4:
            return (f" Sheet {sheet!r} holds a table of typed values, no formulas (pasted as "
                    "values?): it computes nothing.")
    return ""


def _zeroed(t) -> bool:
    """Whether formula tree t adds a term multiplied by a literal 0 to a cell
    (=Z26+0*(G25+F26*dt)): a computation switched off, the value the cell's."""
    if t is None or t[0] not in ("op", "chain"):
        return False
    ts = T.terms(t)
    return len(ts) >= 2 and any(T.is_cell(z) for _, z in ts) and any(
        any(f == ("num", 0.0) for f in T.factors(z)[0]) for _, z in ts)


def _added(t) -> list:
    """The cells a formula tree adds as terms of its own."""
    return [T.cell_of(z) for _, z in T.terms(t) if T.is_cell(z)] if t is not None else []


def no_table(ctx, part, title, weights, what, columns=COLUMNS) -> None:
    rep = ctx.report
    what += typed_table(ctx, SHEET_WORDS if part == "numerical" else
                        ("web", "method 4", "part 4", "metodo 4")) or \
        ": not programmed yet."
    names = {k: f"{label} column" for k, _, _, label in columns}
    first = True
    for key, w in weights.items():
        c = rep.add(f"{title}: {names.get(key, key.replace('_', ' '))}", None, None, None, None,
                    False, what if first else "not programmed: no time-step table.",
                    category=part, part=part, weight=w)
        c.downstream = not first
        first = False


def check(ctx, base) -> None:
    t = pick(ctx.tables_found(), web=False)
    if t is None:
        no_table(ctx, PART, TITLE, rubric.NUMERICAL_CHECKS,
                 "no time-step table found on any sheet: looked for a speed that adds "
                 "acceleration x Δt to itself row after row and a height that adds speed x Δt "
                 "(formulas, in any layout; typed or pasted numbers are not a table).")
        return
    from ..curve import find_curve
    th = [ctx.program.value(x) if x is not None else None for x in t.column("thrust")]
    m = next((i for i, v in enumerate(th) if i and isinstance(v, float) and v > 0),
             t.blocks[0][2] if t.blocks else 1)
    curve = find_curve(ctx, t, m)
    if curve is not None:
        CurveNumerical(ctx, base, t, curve).run()
        return
    Numerical(ctx, base, t).run()
