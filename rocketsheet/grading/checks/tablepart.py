"""What the Numerical and Web Numerical parts share: a time-step table judged as a program.

The part's checks, each a fixed slot of the rubric: the inputs the table reads, the parameter
cells it computes from them (launch mass, burnout mass, area, thrust), every column row by
row against the reference flown on the workbook's own inputs with the scheme the table
follows, the table programmed (its cells move when its inputs move), the table reaching
apogee, the results (apogee, its time, max speed, max acceleration), and the table run again
on other inputs (:mod:`..behaviour`). A result or column that does not move when its inputs
move is typed: it earns nothing; a part whose apogee is typed earns nothing at all.

One root cause is named per mistake: the first wrong column in dependency order, the cells
wrong only because of it summarised in one line.
"""

from __future__ import annotations


from ...engine.address import cell_name
from ...errors import InvalidInputs, NoSolution
from .. import behaviour
from ..context import link
from ..locate import Found, normalise
from ..report import InputWarning, fmt, is_num
from ..resolve import (IMPERIAL_COLUMNS, PLAUSIBLE, ROLE_NAMES, SCALE_HEIGHT_M,
                       cutoff_problems, density_problems, radius_problems, read)
from ..diagnose import parameter_mistakes
from ..ownsheet import own_sheet_inputs
from ..results import find_results
from ..massroles import mass_factor
from ..roles import RoleFinder, label_of
from ..typedpi import note as pi_note, typed_pi, with_pi
from . import tablecheck, tableresults


class TablePart(tablecheck.Columns, tableresults.Results):
    """One table part (subclasses: the columns, the reference, the schemes, the mistakes)."""

    kind = "numerical"
    part = title = ""
    columns: tuple = ()
    weights: dict = {}
    SUMMARY: tuple = ()
    #: Inputs fields compared with the assignment's values: role -> (field, unit)
    ASSIGNED = {"dt": ("dt_s", "s"), "burn_time": ("burn_time_s", "s"),
                "impulse": ("total_impulse_ns", "N-s"), "cd": ("drag_coefficient", ""),
                "rho": ("air_density_kgm3", "kg/m^3"), "diameter": ("diameter_m", "m"),
                "mp": ("propellant_mass_kg", "kg"), "g": ("g_mps2", "m/s^2")}

    def __init__(self, ctx, base, table):
        self.ctx, self.base, self.t = ctx, base, table
        self.program = ctx.program
        self.rep = ctx.report
        self.checks: dict = {}
        self.scheme_name = ""
        self.imperial = False
        self.conversions: list = []     #: inputs converted from a unit with a wrong factor

    # -- the part -------------------------------------------------------------------------

    def add(self, key, *args, **kw):
        kw.setdefault("category", self.part)
        kw.setdefault("part", self.part)
        kw.setdefault("weight", self.weights.get(key, 1.0))
        c = self.rep.add(*args, **kw)
        self.checks[key] = c
        return c

    def run(self) -> None:
        ctx, t = self.ctx, self.t
        ctx.claimed.update(t.all_cells())
        roles, reading = self.inputs()
        p = reading.inputs(self.base) if reading is not None else None
        self.imperial = bool(reading and reading.imperial)
        self.input_checks(roles, reading, p)
        p = p or self.base
        self.p = p
        self.rep.inputs_used[self.part] = p
        self.rep.input_cells[self.part] = {k: Found(r.cell[0], r.cell[1], r.cell[2], "role",
                                                    r.label) for k, lst in
                                           (reading.cells.items() if reading else ())
                                           for r in lst[:1] if r.cell is not None}
        self.rep.tables[self.part] = t
        own = typed_pi(self.program, [x for k in t.cells for x in t.column(k)[:3]
                                      if x is not None])
        if own is not None and reading is not None and \
                ({"diameter", "radius"} & set(reading.cells)):   # (a typed area holds its π)
            p = with_pi(p, own[0])
            self.rep.notes.append(pi_note(self.title, *own))
        self.dt = p.dt_s
        self.off = self.starts_at_dt(p)
        rows = t.n + self.off
        try:
            full = self.flight(p, None)
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            full = self.flight(p, max(rows, 2))
        self.p_scheme = None
        self.reference_full = full
        self.scheme, self.scheme_name, ref = self.pick_scheme(p, rows)
        if self.scheme_name:
            p = self.p_scheme
            full = self.flight(p, None, self.scheme)
        self.full, self.ref = full, ref
        self.rep.reference_flights[self.part] = full
        self.parameter_checks(roles, p)
        limit = self.limit(full, rows)
        results = self.compare_columns(ref, limit)
        roots = [c for c in self.params if not c.passed]
        inp = self.checks.get("inputs")
        if inp is not None and not inp.passed and inp.diagnosis:
            for c in roots:
                link(inp, c, f"{c.name.split(': ', 1)[-1]} ({c.sheet}!{c.cell})")
            roots = [inp]
        first_root = self.column_checks(results, ref, p, rows, limit, roots)
        self.programmed_check()
        self.reaches_apogee(full)
        cells = find_results(self.program, t)
        if "apogee" not in cells:
            typed = self.typed_apogee(full)
            if typed is not None:        # judged as the apogee: it does not move, so typed
                cells["apogee"] = typed
        self.result_cells = cells
        self.summary(cells, full, results, first_root, roots)
        self.behaviour(roles, reading, p, cells)

    # -- inputs ---------------------------------------------------------------------------

    def burn_coast(self):
        """A burning index and a coasting one, from the thrust column (else the masses)."""
        th = self.values("thrust")
        on = [i for i, v in enumerate(th) if i > 0 and is_num(v) and v > 0]
        if on:
            burn, last = on[0], on[-1]
            return burn, min(last + 2, self.t.n - 1)
        return 1, min(self.t.n - 1, max(2, int(1.7 / max(self.dt_guess(), 1e-9)) + 2))

    def dt_guess(self):
        tv = [v for v in self.raw("time")[:3] if is_num(v)]
        return tv[1] - tv[0] if len(tv) >= 2 and tv[1] > tv[0] else 0.05

    def inputs(self):
        burn, coast = self.burn_coast()
        roles = RoleFinder(self.program, self.t).find(burn, coast)
        reading = read(roles, self.base, self.kind)
        self.fallback(roles, reading)
        self.conversions = wrong_conversions(reading, self.base)
        return roles, reading

    def fallback(self, roles, reading) -> None:
        """Roles the table's program does not give, or gives only as a number typed inside a
        formula: an input cell labelled as that role on the sheets the table reads."""
        ctx = self.ctx
        labels = ctx.labels
        sheets = [self.t.sheet] + sorted({r.cell[0] for lst in reading.cells.values()
                                          for r in lst if r.cell} - {self.t.sheet})
        from ..vocabulary import ROLE_WORDS
        self.unused = []
        missing = set(reading.missing)
        wanted = {"cd": "Cd", "rho": "the air density ρ", "diameter": "the diameter (or the area)",
                  "mp": "the propellant or burnout mass", "g": "g",
                  "impulse": "the impulse (or the thrust)", "burn_time": "the burn time",
                  "dt": "the time step Δt"}
        for key, need in wanted.items():
            have = reading.cells.get(key)
            literal = bool(have) and all(r.cell is None for r in have)
            if need not in missing and not literal:
                continue
            words = [ROLE_WORDS[key]] + ([ROLE_WORDS["mb"]] if key == "mp" else [])
            for s in sheets:
                hits = [h for h in labels.find(s, words) if
                        (h.sheet, h.row, h.col) not in self.t.all_cells() and
                        not ctx.program.is_formula((h.sheet, h.row, h.col))]
                if not hits:
                    continue
                h = hits[0]
                v = ctx.program.value((h.sheet, h.row, h.col))
                if not is_num(v):
                    continue
                from ..roles import Role
                from ..vocabulary import names as _names
                k = "mb" if key == "mp" and _names("mb", normalise(h.label)[0]) else key
                r = Role(k, (h.sheet, h.row, h.col), float(v), 1.0, "", "label", h.label)
                self.unused.append((r, have[0] if have else None))
                reading.cells[k] = [r]
                reading.decided[k] = "label (not read by the table)"
                break
        self.elsewhere = own_sheet_inputs(ctx.program, labels, self.t.sheet,
                                          self.t.all_cells(), reading, self.base)
        self.engine_mass = self._engine_for_propellant(reading, sheets)
        self.casing = None
        if self.kind == "web" and reading.cells.get("dry"):
            mine = {r.cell for lst in reading.cells.values() for r in lst}
            for s in sheets:
                hits = [h for h in labels.find(s, [ROLE_WORDS["casing"]])
                        if (h.sheet, h.row, h.col) not in mine]
                v = ctx.program.value((hits[0].sheet, hits[0].row, hits[0].col)) \
                    if hits else None
                if is_num(v):
                    from ..roles import Role
                    h = hits[0]
                    r = Role("dry", (h.sheet, h.row, h.col), float(v), 1.0, "", "label",
                             h.label)
                    reading.cells["dry"].append(r)      # Figure 31's starting mass adds it
                    self.casing = r
                    break
        from ..resolve import _values
        _values(reading, self.base)

    def _engine_for_propellant(self, reading, sheets):
        """(the cell the table burns as its propellant, the propellant input it leaves unread)
        where the first is labelled as the engine's whole mass (propellant, casing and
        delay charge) and a typed propellant mass with another value sits on the sheets."""
        import re
        from ..vocabulary import ROLE_WORDS, names as _names
        mp = [r for r in reading.cells.get("mp") or () if r.cell is not None]
        if len(mp) != 1 or mp[0].how == "label":
            return None
        lab = normalise(mp[0].label or "")[0]
        if _names("mp", lab) or not re.search(r"\b(engine|motor)\b", lab):
            return None
        ctx = self.ctx
        for s in sheets:
            for h in ctx.labels.find(s, [ROLE_WORDS["mp"]]):
                x = (h.sheet, h.row, h.col)
                v = ctx.program.value(x)
                if x != mp[0].cell and x not in self.t.all_cells() and \
                        not ctx.program.is_formula(x) and is_num(v) and \
                        abs(float(v) - mp[0].raw) > 1e-9 * max(1.0, abs(float(v))):
                    return mp[0], (x, float(v), h.label)
        return None

    def input_checks(self, roles, reading, p) -> None:
        title = self.title
        program = self.program
        programmed = sum(1 for x in self.t.column("speed")[1:] if program.is_formula(x))
        if not programmed:
            self.add("inputs", f"{title}: inputs", self.t.sheet, None, None, None, False,
                     "no formula of the table reads the inputs yet: not programmed yet.")
            return
        problems = list(roles.problems)
        for r, unit, factor in reading.slips:
            name = ROLE_NAMES.get(r.key, r.key)
            meant = "kilograms" if unit == "g" else "seconds" if unit == "ms" else "metres"
            problems.append((r, f"{r.label or name} ({cell_name(*r.cell)}) is {fmt(r.raw)}: "
                             f"that is the {name.lower()} in {unit}, entered in a cell the "
                             f"formulas use as {meant} ("
                             + ("grams entered as kilograms" if unit == "g" else
                                f"{unit} in a {'second' if unit == 'ms' else 'metre'} cell")
                             + ")."))
        for r, unit, used, meant in getattr(self, "conversions", []):
            name = ROLE_NAMES.get(r.key, r.key)
            si = "kg" if unit in ("g", "oz", "kg") else "s" if unit in ("ms", "s") else "m"
            if meant == 1.0:            # a number in SI divided as if it were in cm, g, ms
                was = next(u for u, f in COMMON_UNITS[KIND_OF_ROLE[r.key]] + (("?", used),)
                           if f == used)
                problems.append((r, f"{r.label or name} ({cell_name(*r.cell)}) is {fmt(r.raw, si)}"
                                 f", and the formulas convert it with /{fmt(1 / used)} as if it "
                                 f"were in {was}: the {name.lower()} they use is "
                                 f"{fmt(r.raw * used, si)}, {fmt(1 / used)} times too small."))
                continue
            problems.append((r, f"{r.label or name} ({cell_name(*r.cell)}) is {fmt(r.raw)} "
                             f"{unit}, converted with /{fmt(1 / used)} to "
                             f"{fmt(r.raw * used, si)}: {fmt(r.raw)} {unit} is "
                             f"{fmt(r.raw * meant, si)} (/{fmt(1 / meant)}): the unit "
                             f"conversion of the {name.lower()} is wrong, and the results "
                             f"respond to it as to a {name.lower()} {fmt(meant / used)} times "
                             f"too {'small' if used < meant else 'large'}."))
        for r, literal in getattr(self, "unused", []):
            name = ROLE_NAMES.get(r.key, r.key).lower()
            if literal is not None and literal.cell is None:
                problems.append((r, f"the table uses a typed {fmt(literal.raw)} for the {name} "
                                 f"inside its formulas while the {name} input "
                                 f"({cell_name(*r.cell)}) says {fmt(r.raw)}: the formulas "
                                 "should refer to the input cell."))
        problems += getattr(self, "elsewhere", [])
        for r in reading.cells.get("scale_height") or ():
            h = r.si
            if h and not SCALE_HEIGHT_M[0] <= h <= SCALE_HEIGHT_M[1]:
                where = f" ({cell_name(*r.cell)})" if r.cell else " (typed in its formula)"
                problems.append((r, f"The density's scale height H of rho0 exp(-y/H) is "
                                 f"{fmt(h, 'm')}{where}: the air's is about 8 to 10 km "
                                 f"(Figure 31's tool: {fmt(9500.0, 'm')}), so the air density "
                                 f"falls {fmt(9500.0 / h)} times too fast with the height."))
            elif h and abs(h / self.base.density_scale_height_m - 1) > 1e-3:
                # a model constant of Figure 31's tool, not a team's own input (to 0.1 %: H
                # typed in feet converts to a hair off 9500 m)
                problems.append((r, f"The density's scale height H is {fmt(h, 'm')}"
                                 f"{' (' + cell_name(*r.cell) + ')' if r.cell else ''}, where "
                                 f"Figure 31's tool, which this part follows, uses "
                                 f"{fmt(self.base.density_scale_height_m, 'm')}."))
        problems += density_problems(reading, program) + radius_problems(reading)
        cuts = cutoff_problems(reading)
        problems[:0] = cuts
        if getattr(self, "engine_mass", None):
            r, (x, v, lab) = self.engine_mass
            problems.insert(0, (r, f"The burnout mass subtracts {cell_name(*r.cell)} "
                                f"({r.label}, {fmt(r.raw)}) from the launch mass: that is the "
                                f"whole engine's mass; what burns is the propellant "
                                f"({cell_name(*x)}, {lab}, {fmt(v)}), so the burnout mass is "
                                f"mo - mp."))
        self.warn_plausibility(reading)
        if reading.missing:
            self.add("inputs", f"{title}: inputs", self.t.sheet, None, None, None, False,
                     f"could not find {', '.join(reading.missing)} among the cells the "
                     f"table's formulas read, nor by label on sheet {self.t.sheet!r}; the "
                     "assignment's values were used for them.")
        elif p is None and not cuts:
            self.add("inputs", f"{title}: inputs", self.t.sheet, None, None, None, False,
                     "the inputs the table reads do not describe a flight.")
        elif problems:
            r, msg = problems[0]
            at = r.cell or next((x for x in self.t.column("rho") if x is not None), None) \
                if r.key == "scale_height" else r.cell
            self.add("inputs", f"{title}: {ROLE_NAMES.get(r.key, r.key)}",
                     at[0] if at else self.t.sheet, cell_name(*at).split("!")[1] if at else None,
                     None, r.raw, False, msg, diagnosis=msg)
        else:
            n = sum(len(v) for v in reading.cells.values())
            how = [f"{ROLE_NAMES.get(k, k)} by {v}" for k, v in reading.decided.items()
                   if v != "label"]
            self.add("inputs", f"{title}: inputs", self.t.sheet, None, None, None, True,
                     f"{n} inputs read from the cells the table's formulas use"
                     + (f" ({'; '.join(how)})" if how else ""))
        self.rep.input_roles[self.part] = [
            {"role": k, "cell": cell_name(*r.cell) if r.cell else None, "value": r.raw,
             "unit": r.unit or "SI", "si": r.si, "label": r.label,
             "how": reading.decided.get(k, r.how)}
            for k, lst in reading.cells.items() for r in lst]

    def warn_plausibility(self, reading) -> None:
        if reading.imperial:
            return
        named = {id(x[0]) for x in reading.slips} | {id(x[0]) for x in self.conversions}
        for key, (param, unit) in self.ASSIGNED.items():
            lst = reading.cells.get(key)
            ref = getattr(self.base, param)
            if not lst or not ref or any(id(r) in named for r in lst):
                continue
            r = lst[0]
            v = abs(sum(x.si for x in lst)) if key == "g" else sum(x.si for x in lst)
            self.rep.inputs_compared += 1
            if abs(v / ref - 1) > PLAUSIBLE:
                where = f" ({cell_name(*r.cell)})" if r.cell else ""
                self.rep.warnings.append(InputWarning(
                    self.part, r.cell[0] if r.cell else None,
                    cell_name(*r.cell).split("!")[1] if r.cell else None, v, ref,
                    f"{self.title}: {ROLE_NAMES.get(key, key)}{where} is {fmt(v, unit)}; the "
                    f"assignment's value is {fmt(ref, unit)}. The sheet is checked against "
                    "its own value."))

    # -- the parameter cells ----------------------------------------------------------

    def parameter_checks(self, roles, p) -> None:
        self.params = []
        spec = (("m0", "Launch mass", p.launch_mass_kg, "kg"),
                ("mb", "Burnout mass", p.burnout_mass_kg, "kg"),
                ("area", "Area", p.area_m2, "m^2"), ("thrust", "Thrust", p.thrust_n, "N"),
                ("decrement", "Mass decrement", p.propellant_mass_kg / p.burn_time_s, "kg/s"))
        for key, label, expected, unit in spec:
            x = roles.derived.get(key)
            if x is None or not self.program.is_formula(x) or self.imperial:
                continue
            diag = parameter_mistakes(key, p, expected, getattr(self, "casing", None))
            f = Found(x[0], x[1], x[2], "role", label_of(self.program, x))
            c = self.ctx.check_value(self.part, self.title, f.label or label, f, expected, unit,
                                     weight=self.weights["parameters"], diagnoses=diag)
            c.name = f"{self.title}: {label}"
            self.params.append(c)

    # -- values of the table ---------------------------------------------------------

    def raw(self, key) -> list:
        return [self.program.value(x) if x is not None else None for x in self.t.column(key)]

    def values(self, key) -> list:
        """The column's values in SI, with the reference's row 0 first (None where the
        table starts at t = dt)."""
        vals = self.raw(key)
        f = tablecheck.time_factor(vals, getattr(self, "dt", None)) if key == "time" else 1.0
        if f != 1.0:                 # a time column in ms, or in days (Excel's time serial)
            vals = [v * f if is_num(v) else v for v in vals]
        if self.imperial and key in IMPERIAL_COLUMNS:
            f = IMPERIAL_COLUMNS[key]
            vals = [v * f if is_num(v) else v for v in vals]
        elif key == "mass" and mass_factor(self.program, self.t) != 1.0:
            f = mass_factor(self.program, self.t)        # a mass column kept in grams
            vals = [v * f if is_num(v) else v for v in vals]
        off = getattr(self, "off", 0)
        return [None] * off + vals if off >= 0 else vals[-off:]

    def starts_at_dt(self, p) -> int:
        """The reference row of the table's index 0, minus 0: 1 when the table starts at
        t = dt, -1 when its first row holds the seeds before t = 0 (Figure 31's start row)."""
        vals = self.raw("time")[:4]
        nums = [(i, v) for i, v in enumerate(vals) if is_num(v)]
        if len(nums) < 2:
            return 0
        (i, a), (j, b) = nums[0], nums[1]
        step = (b - a) / (j - i)
        if step <= 0:
            return 0
        scale = 1000.0 if abs(step / (1000 * p.dt_s) - 1) < 1e-6 else 1.0
        row = round(a / scale / p.dt_s)
        if abs(a / scale - row * p.dt_s) > 1e-6 * max(p.dt_s, 1e-9) or abs(row - i) > 2:
            return 0
        return row - i

    def limit(self, full, rows):
        if full.first_negative_row >= 0:
            return min(rows, full.first_negative_row + 1)
        return rows

    # -- schemes ----------------------------------------------------------------------

    def pick_scheme(self, p, rows):
        """(scheme, its name or "", its flight cut to the table) the table follows: the
        reference's, else the stated variant whose speeds and heights the table holds (of
        several, the one most of its other columns match too)."""
        ref = self.flight(p, rows)
        limit = self.limit(ref, rows)
        if self.follows(ref, limit) and not self.mismatches(ref, limit):
            return self.REFERENCE, "", ref
        best = (self.mismatches(ref, limit), 0, self.REFERENCE, "", ref, None) \
            if self.follows(ref, limit) else None
        for n, (name, q, scheme) in enumerate(self.variants(p), 1):
            try:
                v = self.flight(q, rows, scheme)
            except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
                continue
            lim = min(limit, self.limit(v, rows))
            if self.follows(v, lim):
                cand = (self.mismatches(v, lim), n, scheme, name, v, q)
                if best is None or cand[:2] < best[:2]:
                    best = cand
        if best is None or not best[3]:
            return self.REFERENCE, "", ref
        self.p_scheme = best[5]
        self.adopt(best[3])
        return best[2], best[3], best[4]

    def mismatches(self, flight, limit) -> int:
        return sum(len(self.compare(k, flight, limit)[0]) for k, *_ in self.columns
                   if k in self.t.cells and any(x is not None for x in self.t.cells[k]))

    def follows(self, flight, limit) -> bool:
        keys = [k for k in ("speed", "height", "alt") if k in self.t.cells]
        return all(not self.compare(k, flight, limit)[0] for k in keys)

    def adopt(self, name: str) -> None:
        self.rep.scheme = name
        self.rep.schemes[self.part] = name
        self.rep.notes.append(f"{self.title} sheet follows {name}: judged on that scheme's own "
                              "numbers, reported by name.")

    # -- behaviour ---------------------------------------------------------------------

    def behaviour(self, roles, reading, p, cells) -> None:
        behaviour.check_table(self, reading, p, cells)


#: SI per unit of the units a measured input is commonly typed in, by role
COMMON_UNITS = {"length": (("cm", 0.01), ("mm", 0.001), ("in", 0.0254), ("m", 1.0)),
                "mass": (("g", 0.001), ("kg", 1.0)), "time": (("ms", 0.001), ("s", 1.0))}
KIND_OF_ROLE = {"diameter": "length", "radius": "length", "mp": "mass", "m0": "mass",
                "mb": "mass", "rest": "mass", "payload": "mass", "dt": "time",
                "burn_time": "time"}


def wrong_conversions(reading, base) -> list:
    """(Role, unit, factor used, factor meant) of each input the sheet converts (5.1 /1000,
    0.051 /100) to a value far from the assignment's while the typed number in a common unit
    (5.1 cm, 0.051 m) is the assignment's: the reference runs on the value meant."""
    from ..resolve import _assigned, _values
    out = []
    if reading is None or reading.imperial:
        return out
    for key, lst in reading.cells.items():
        assigned = _assigned(base, key)
        kind = KIND_OF_ROLE.get(key)
        if not assigned or kind is None:
            continue
        for r in lst:
            if r.factor == 1.0 or r.cell is None or not r.raw or \
                    abs(r.si / assigned - 1) < 0.5:
                continue
            for unit, factor in COMMON_UNITS[kind]:
                if factor != r.factor and abs(r.raw * factor / assigned - 1) < 0.3:
                    out.append((r, unit, r.factor, factor))
                    r.factor, r.unit = factor, unit
                    break
    if out:
        _values(reading, base)
    return out

