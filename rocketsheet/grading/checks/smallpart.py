"""What the Simplified and Fehskens-Malewicki parts share: a small program of closed-form
results, its inputs read off its formulas, checked against the reference on the sheet's own
inputs and on other inputs.

A subclass finds the program (``find``: {slot: cell}, {input role: cell}) and says how the
roles make the reference's inputs (``inputs_of``), what the reference gives (``reference``,
in SI) and which usual mistakes explain a wrong value (``mistakes``); ``expected`` and
``diagnoses`` give those in the sheet's own units.
"""

from __future__ import annotations

import random

from ...engine.address import cell_name
from ...errors import InvalidInputs, NoSolution
from .. import byvalue, sheetunits
from .. import trees as T
from ..behaviour import seed_of, shows_typed_number, typed_when_inputs_match
from ..context import hidden_places, hidden_source, link, uncredit
from ..locate import Found
from ..ownsheet import unread_labelled_inputs
from ..report import fmt, is_num
from ..resolve import celsius_gas_law
from ..roles import label_of

#: how a role's typed number may be in a unit its formulas do not use: role -> (unit, x)
SLIPS = {"mp": ("g", 1000.0), "mo": ("g", 1000.0), "model_mass": ("g", 1000.0),
         "payload": ("g", 1000.0), "diameter": ("cm", 100.0)}


#: other input sets each part is run on, and how far each input moves
SETS = 3


class SmallPart(byvalue.ByValue):
    part = title = ""
    results: tuple = ()
    display: tuple = ()
    weights: dict = {}
    NEEDED: dict = {}

    def __init__(self, ctx, base):
        self.ctx, self.base = ctx, base
        self.program = ctx.program
        self.rep = ctx.report

    def add(self, name, *args, weight=1.0, **kw):
        kw.setdefault("category", self.part)
        kw.setdefault("part", self.part)
        return self.rep.add(name, *args, weight=weight, **kw)

    def slot_weight(self, key) -> float:
        if key in self.display:
            return 0.0
        return self.weights["apogee"] if key in ("s", "apogee") else self.weights["result"]

    # -- the part ------------------------------------------------------------------------

    def run(self) -> None:
        found = self.find()
        if not found or not found[0]:
            self.missing()
            return
        cells, inputs = found
        for key in [k for k, x in cells.items() if x in inputs.values()]:
            del cells[key]                    # a computed input (lb / g) is an input here
        self.cells, self.inputs = cells, inputs
        self.swapped = unread_labelled_inputs(self.program, inputs, self.base)
        self.ctx.claimed.update(cells.values())
        values, slips = {}, []
        for role, x in inputs.items():
            v, converted = self.input_value(x)
            if v is None:
                continue
            unit, factor = SLIPS.get(role, (None, None))
            assigned = self.assigned(role)
            if not converted and factor and assigned and abs(v / (assigned * factor) - 1) < 0.3:
                slips.append((role, x, v, unit))
                v = v / factor
            raw = self.program.value(x)
            if converted and factor and assigned and is_num(raw) and \
                    abs(raw / (assigned * factor) - 1) < 0.3 and abs(v * factor / raw - 1) > 1e-6:
                # 21 g converted by /100, not /1000: judged on the grams meant
                slips.append((role, x, (raw, v), "conversion"))
                v = raw / factor
            values[role] = v
        self.imperial = sheetunits.is_imperial(values)
        self.weights_of = {}             # mass roles typed as weights, W / g where read
        if self.imperial:                # slug, ft, lbf: the reference in the sheet's units
            self.weights_of = sheetunits.weights_in_lb(self.program, inputs, values)
            values = sheetunits.inputs_in_si({**values, **self.weights_of})
        self.values = values
        ch = self.inputs_of(values)
        missing = [text for k, text in self.NEEDED.items() if k not in ch]
        try:
            p = self.base.replace(**ch)
        except InvalidInputs:
            p = None
        self.input_check(cells, inputs, missing, slips, p)
        p = p or self.base
        self.p = p
        self.rep.inputs_used[self.part] = p
        self.rep.input_roles[self.part] = [
            {"role": k, "cell": cell_name(*x), "value": self.program.value(x),
             "unit": "SI", "si": values.get(k), "label": label_of(self.program, x),
             "how": "structure"} for k, x in inputs.items()]
        try:
            expected = self.expected(p)
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            expected = self.expected(self.base)
        #: results typed for the assignment's inputs (IF(AND(mo=0.246,...),48.69,...))
        self.pinned = [k for k, x in cells.items()
                       if k in self.TYPED_SLOTS and typed_when_inputs_match(self.program, x)]
        self.typed_slots = list(self.pinned)    # results found typed: the part earns nothing
        self.result_checks(cells, expected, p)
        self.behaviour(cells, inputs, p)
        self.folded_follow()
        if self.typed_slots:
            self.uncredit(self.typed_slots)
        hidden = hidden_places(self.ctx, {x for _, x, _, _ in self.swapped})
        if hidden:          # the visible inputs unread, typed ones read where nobody looks
            uncredit(self.rep, self.part, f"the {self.title} results read their inputs from "
                     f"{hidden}, not the inputs the sheet shows: inputs hidden from view")

    #: a sheet in consistent US units (slug, ft, lbf): set by run once its inputs are read
    imperial = False

    def expected(self, p) -> dict:
        """The reference's results on inputs ``p`` (the subclass's ``reference``, in SI), in
        the sheet's own units where it works in US units."""
        r = self.reference(p)
        if not self.imperial:
            return r
        return sheetunits.in_sheet_units(r, {attr: unit for _, _, attr, unit in self.results})

    def diagnoses(self, key, p) -> list:
        """(text, value) of the likely mistakes behind a wrong result ``key`` (the subclass's
        ``mistakes``, in SI), in the sheet's own units where it works in US units."""
        out = self.mistakes(key, p)
        if not self.imperial:
            return out
        unit = next((u for k, _, _, u in self.results if k == key), "")
        f = sheetunits.RESULT_UNITS.get(unit, (1.0,))[0]
        return [(text, v / f) for text, v in out]

    def host(self, key) -> str:
        """The slot whose formula computes the folded result ``key`` (the apogee's, unless
        the part says another: Vav inside Sb = Vmax Bt / 2)."""
        return getattr(self, "folded_into", {}).get(key) or (
            "s" if any(k == "s" for k, *_ in self.results) else "apogee")

    def folded_follow(self) -> None:
        """Results computed inside the apogee's one formula are credited as the apogee is:
        not where it is wrong, here or on other inputs."""
        folded = getattr(self, "folded", ())
        other = any(c.part == self.part and c.name == f"{self.title}: other inputs" and
                    not c.passed for c in self.rep.checks)
        for key in folded:
            host = self.checks.get(self.host(key))
            if host is not None and host.passed and not other:
                continue
            c = self.checks.get(key)
            if c is not None and c.passed and c.weight > 0:
                c.passed = False
                c.downstream = True
                c.message = c.student_message = (
                    f"{c.name.split(': ', 1)[-1]}: computed inside the apogee's formula, "
                    "which is wrong: not credited.")

    def input_value(self, x) -> tuple:
        """(value, converted) of input cell ``x``: the SI value a sheet converts its typed
        number to (grams / 1000) and True, else the number as typed and False; (None, False)
        for a cell that holds no number."""
        v = self.program.value(x)
        if not is_num(v):
            return None, False
        conv = sheetunits.converted(self.program, x)
        return (conv, True) if conv is not None else (float(v), False)

    def reading_agrees(self, found, key) -> bool:
        """Whether result ``key``'s cell of a reading ``found`` ({slot: cell}, {role: cell})
        holds the reference's value on the inputs that reading gives (typed numbers, or the
        SI value a sheet converts them to): False where it reads the part wrongly or the
        part is wrong. A sheet in US units is not judged here."""
        cells, inputs = found
        x = cells.get(key)
        attr = next((a for k, _, a, _ in self.results if k == key), None)
        v = self.program.value(x) if x is not None else None
        if not is_num(v) or attr is None:
            return False
        values = {role: v for role, y in inputs.items() for v, _ in [self.input_value(y)]
                  if v is not None}
        if sheetunits.is_imperial(values):
            return True
        ch = self.inputs_of(values)
        if any(k not in ch for k in getattr(self, "NEEDED", ())):
            return False                 # an input the reading misses: the assignment's
        try:
            want = self.reference(self.base.replace(**ch)).get(attr)
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            return False
        return is_num(want) and abs(float(v) - want) <= 1e-9 * max(1.0, abs(want))

    def assigned(self, role):
        b = self.base
        return {"mp": b.propellant_mass_kg, "mo": b.launch_mass_kg,
                "model_mass": b.rest_mass_kg, "payload": b.payload_mass_kg,
                "diameter": b.diameter_m}.get(role)

    def missing(self) -> None:
        first = True
        typed = self.typed_results()
        for key, label, attr, unit in self.results:
            c = self.add(f"{self.title}: {label}", None, None, None, None,
                         key in self.display,
                         (typed or self.not_found()) if first else
                         f"not checked: no {self.title} program found.",
                         weight=self.slot_weight(key),
                         diagnosis=(f"the {self.title} results are typed numbers"
                                    if typed and first else None))
            c.downstream = not first
            first = False
        self.add(f"{self.title}: inputs", None, None, None, None, False,
                 f"not checked: no {self.title} program found.",
                 weight=self.weights["inputs"]).downstream = True

    def not_found(self) -> str:
        return (f"no {self.title} program found: looked for its formulas on every sheet "
                f"({self.LOOKED_FOR}); typed numbers are not a program: not programmed yet.")

    LOOKED_FOR = ""

    def input_check(self, cells, inputs, missing, slips, p) -> None:
        title = self.title
        where = sorted({x[0] for x in cells.values()})[0]
        if missing:
            msg = (f"could not find {', '.join(missing)} among the cells the formulas read; "
                   "the assignment's values were used.")
            gas = celsius_gas_law(self.program, cells.values())
            self.add(f"{title}: inputs", where, None, None, None, False,
                     msg + (" " + gas if gas else ""), weight=self.weights["inputs"],
                     diagnosis=gas or None)
        elif self.swapped:
            _, x, y, msg = self.swapped[0]
            self.add(f"{title}: inputs", x[0], cell_name(*x).split("!")[1], None,
                     self.program.value(x), False, msg, diagnosis="wrong input cell: " + msg,
                     weight=self.weights["inputs"])
        elif slips and slips[0][3] == "conversion":
            role, x, (raw, v), _ = slips[0]
            unit, factor = SLIPS[role]
            name = "propellant" if role == "mp" else role.replace("_", " ")
            msg = (f"The {name} typed in {unit} ({cell_name(*x)}, {fmt(raw)}) is converted to "
                   f"{fmt(v)} (its conversion divides by {fmt(raw / v)}): {unit} to SI is "
                   f"/{fmt(factor)}, so the {name} is {fmt(v * factor / raw)} times too large.")
            self.add(f"{title}: inputs", x[0], cell_name(*x).split("!")[1], None, v, False,
                     msg, diagnosis=msg, weight=self.weights["inputs"])
        elif slips:
            role, x, v, unit = slips[0]
            lab = label_of(self.program, x) or role
            msg = (f"{lab} ({cell_name(*x)}) is {fmt(v)}: that is the "
                   f"{'propellant' if role == 'mp' else role.replace('_', ' ')} in {unit}, "
                   f"entered in a cell the formulas use as "
                   f"{'kilograms (grams entered as kilograms)' if unit == 'g' else 'metres'}."
                   + (sheetunits.area_divisor_slip(self.program, x) if unit == "cm" else ""))
            self.add(f"{title}: inputs", x[0], cell_name(*x).split("!")[1], None, v, False,
                     msg, diagnosis=msg, weight=self.weights["inputs"])
        elif p is None:
            self.add(f"{title}: inputs", where, None, None, None, False,
                     "the inputs the formulas read do not describe a flight.",
                     weight=self.weights["inputs"])
        else:
            self.add(f"{title}: inputs", where, None, None, None, True,
                     f"{len(inputs)} inputs read from the cells its formulas use",
                     weight=self.weights["inputs"])

    # -- the results ----------------------------------------------------------------------

    def result_checks(self, cells, expected, p) -> None:
        wrong: dict = {}
        self.checks = {}
        self.suspects = {}
        for key, label, attr, unit in self.results:
            x = cells.get(key)
            exp = expected.get(attr)
            if key in self.display and x is None:
                self.add(f"{self.title}: {label}", None, None, exp, None, True,
                         f"{label}: not done (a display line: optional).", weight=0.0)
                continue
            if x is None and key in getattr(self, "folded", ()):
                y = cells.get(self.host(key))
                c = self.add(f"{self.title}: {label}", None, None, exp, None, True,
                             f"{label}: computed inside the "
                             + ("apogee's formula" if self.host(key) in ("s", "apogee") else
                                "formula of " + next((lab for k, lab, *_ in self.results
                                                      if k == self.host(key)),
                                                     self.host(key)))
                             + (f" ({cell_name(*y)})" if y else "") + ", which is checked "
                             "on this and other inputs.", weight=self.slot_weight(key))
                self.checks[key] = c
                continue
            if x is None:
                if key == "mo":
                    continue                    # the lift-off mass typed: an input
                typed = self.typed_hits({attr: exp}) if key in self.TYPED_SLOTS else []
                if typed:
                    _, y, v = typed[0]
                    text = (self.program.formula(y) or "")[:60]
                    c = self.add(f"{self.title}: {label}", y[0], cell_name(*y).split("!")[1],
                                 exp, v, False,
                                 f"{label}: {cell_name(*y)} holds the right answer as a typed "
                                 f"number ({text or fmt(v)}"
                                 + (", a formula that reads no cell" if text else "")
                                 + "), not computed from the program's cells, so it does not "
                                 "follow the inputs; typed results earn nothing.",
                                 weight=self.slot_weight(key),
                                 diagnosis="hard-coded: a typed result")
                    self.checks[key] = c
                    self.typed_slots.append(key)
                    continue
                c = self.add(f"{self.title}: {label}", None, None, exp, None, False,
                             f"{label}: not found among the formulas of the program.",
                             weight=self.slot_weight(key))
                self.checks[key] = c
                y = self.constant_suspect(exp) if key in self.TYPED_SLOTS else None
                if y is not None:               # judged in behaviour: does it move?
                    self.suspects[key] = (y, c, label)
                else:
                    self.point_at_label(c, label, exp, key)
                continue
            f = Found(x[0], x[1], x[2], "role", label_of(self.program, x))
            if key in ("s", "apogee"):
                self.ctx.apogees[self.part] = f
            if key in self.display:
                ok, note = self.display_ok(key, self.program.value(x), exp)
                if ok:
                    exp = self.program.value(x)
                    if note:
                        self.rep.notes.append(f"{self.title}: {label} ({cell_name(*x)}): {note}")
            c = self.ctx.check_value(self.part, self.title, label, f, exp,
                                     sheetunits.unit_name(unit) if self.imperial else unit,
                                     weight=self.slot_weight(key),
                                     diagnoses=self.diagnoses(key, p))
            c.name = f"{self.title}: {label}"
            self.checks[key] = c
            if not c.passed:
                self.mark_downstream(c, x, wrong)
                wrong[x] = c

    def display_ok(self, key, found, expected):
        return False, ""

    def mark_downstream(self, chk, x, wrong: dict) -> None:
        """A wrong cell whose formula reads a wrong checked cell is downstream of it."""
        t = self.program.tree(x)
        for y in T.cells(t) if t is not None else ():
            if y in wrong:
                owner = wrong[y]
                while owner.downstream and getattr(owner, "_owner", None) is not None:
                    owner = owner._owner
                link(owner, chk, f"{chk.name.split(': ', 1)[-1]} ({chk.sheet}!{chk.cell})")
                return

    # -- other inputs ---------------------------------------------------------------------

    def behaviour(self, cells, inputs, p) -> None:
        """The program run on other inputs: every result must follow the reference; a
        result that does not move is typed, and a part with a typed result earns nothing."""
        rng = random.Random(seed_of(self.ctx.wb.path, self.part))
        prog = self.program
        runs = []
        for _ in range(SETS):
            new = {}
            for role, x in inputs.items():
                v = self.values.get(role)
                if v is None:
                    continue
                lo, hi = (0.01, 0.02) if role == "g" else (0.05, 0.15)
                m = 1 + rng.uniform(lo, hi) * rng.choice((-1, 1))
                if role == "d":
                    m = min(m, 1.0 / v) if v else m
                new[role] = v * m
            vals = dict(self.values, **new)
            try:
                q = self.base.replace(**self.inputs_of(vals))
                exp = self.expected(q)
            except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
                continue
            # a mass typed as a weight W (= m g) moves with g as well
            g_ratio = new["g"] / self.values["g"] if "g" in new and self.values.get("g") else 1.0
            subs = {inputs[r]: float(prog.value(inputs[r])) * (new[r] / self.values[r]) *
                    (g_ratio if r in self.weights_of else 1.0)
                    for r in new if self.values[r]}
            forced = {x: v for x, v in subs.items() if prog.is_formula(x)}
            runs.append((q, exp, prog.rerun({x: v for x, v in subs.items() if x not in forced},
                                            forced)))
        record, typed, ok_all = [], [], bool(runs)
        for key, label, attr, unit in self.results:
            x = cells.get(key)
            if x is None or key in self.display:
                continue
            base = prog.value(x)
            moved = any(is_num(v.get(x)) and is_num(base) and
                        abs(v.get(x) - base) > 1e-12 * max(1.0, abs(base)) for _, _, v in runs)
            want = self.expected(p)[attr]
            right = is_num(base) and abs(base - want) <= 1e-3 * max(1.0, abs(want))
            if runs and not moved and (right or shows_typed_number(prog, x)) and (
                    not prog.is_formula(x) or any(abs(e[attr] - want) > 1e-9
                                                  for _, e, _ in runs)):
                typed.append(key)       # the same number, whatever the inputs: typed
        for q, exp, vals in runs:
            res = {}
            ok = True
            for key, label, attr, unit in self.results:
                x = cells.get(key)
                if x is None or key in self.display:
                    continue
                good = self.ctx.tol.close(vals.get(x), exp[attr])
                res[key] = {"found": vals.get(x) if is_num(vals.get(x)) else None,
                            "expected": exp[attr], "passed": good}
                ok &= good
            ok_all &= ok
            record.append({"inputs": {"launch_mass_kg": q.launch_mass_kg,
                                      "propellant_mass_kg": q.propellant_mass_kg,
                                      "total_impulse_ns": q.total_impulse_ns,
                                      "burn_time_s": q.burn_time_s, "g_mps2": q.g_mps2},
                           "results": res, "passed": ok})
        self.rep.input_sets[self.part] = record
        self.judge_suspects(runs)
        if typed:
            self.typed_slots += [k for k in typed if k not in self.typed_slots]
        elif runs and not ok_all and all(c.passed for c in self.checks.values()):
            bad = next(r for r in record if not r["passed"])
            k, v = next((k, v) for k, v in bad["results"].items() if not v["passed"])
            typed = self.typed_input(cells.get(k), inputs)
            self.add(f"{self.title}: other inputs", None, None, v["expected"], v["found"],
                     False, f"run again on other inputs, {k} is {fmt(v['found'])}, expected "
                     f"{fmt(v['expected'])}: a result that does not follow its inputs."
                     + typed, weight=self.weights["result"],
                     diagnosis="typed input" if typed else None)

    def typed_input(self, x, inputs) -> str:
        """Why a result does not follow its inputs, where its own formula types the value of
        one of them (C19*9.81 while g is an input cell): in words, else ""."""
        prog = self.program
        tree = prog.tree(x) if x is not None else None
        if tree is None:
            return ""
        read = set(T.cells(tree))
        for role, y in sorted(inputs.items()):
            v = prog.value(y)
            if y in read or not is_num(v) or not v:
                continue
            for n in T.numbers(tree):
                if abs(n - v) <= 1e-12 * abs(v):
                    return (f" {cell_name(*x)} types {fmt(n)} in its formula where it should "
                            f"read the {role} input ({cell_name(*y)}), so it does not follow "
                            "that input.")
        return ""

    def uncredit(self, typed) -> None:
        def named(key):
            x = self.cells.get(key) or self.suspects.get(key, (None,))[0]
            if x is None:
                return key
            text = self.program.formula(x) or fmt(self.program.value(x))
            return f"{key} {cell_name(*x)}: {text[:60]}" + hidden_source(self.ctx, x)
        what = "; ".join(named(k) for k in typed) or "results"
        pinned = set(typed) & set(self.pinned)
        reason = (f"the {self.title} results ({what}) "
                  + ("pick a typed number when the inputs equal the assignment's: typed for "
                     "the assignment, not the program's results" if pinned else
                     "do not move when their inputs move: typed numbers, not the program's "
                     "results"))
        uncredit(self.rep, self.part, reason)
        self.add(f"{self.title}: typed results", None, None, None, None, False,
                 f"{reason[0].upper()}{reason[1:]}: hard-coded.", diagnosis="hard-coded", weight=0.0)
