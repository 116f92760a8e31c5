"""A table's result cells against the reference: the apogee, its time, the maximum speed and
acceleration (each a formula over the table, wherever it sits), the apogee in feet as a
display line, and the likely mistake behind a wrong one.

Mixed into :class:`.tablepart.TablePart`, beside :class:`.tablecheck.Columns` (the columns
row by row).
"""

from __future__ import annotations

import re

from ...engine.address import cell_name, cell_ref
from ...engine.values import XlErr
from ...model.units import FT_PER_M
from .. import diagnose as M
from .. import trees as T
from ..context import link
from ..locate import Found
from ..report import fmt, is_num
from ..roles import label_of


class Results:
    """The result checks of a table part."""

    def in_metres(self, key, x, expected) -> bool:
        """Whether a US-units table's apogee cell ``x`` holds the apogee in metres (a metres
        copy of its heights in feet): it is judged in metres, here and on the other input
        sets."""
        prog = self.program
        hit = bool(self.imperial and key == "apogee" and x is not None and
                   is_num(prog.value(x)) and is_num(expected) and
                   abs(prog.value(x) - expected) <= 1e-6 * abs(expected))
        if hit:
            self.metres_cells = getattr(self, "metres_cells", set()) | {x}
        return hit

    def typed_apogee(self, full):
        """Where no formula reduces the height column: a number on the table's sheet, outside
        the table, that holds the reference's apogee to the digits it shows, as a formula that
        reads no cell (=ApogeeResult, a name for 114.283; =114.283) or typed beside an apogee
        label; a formula that reads no cell beside an apogee label, whatever its number
        (=ApogeeCalc, a name for 110.1); or a formula that shows the apogee without reading a
        cell of the table; else None."""
        from ..byvalue import shown_equal, typed_numbers_of
        mine = self.t.all_cells()
        for x, v in typed_numbers_of(self.ctx):
            if x[0] != self.t.sheet or x in mine:
                continue
            shown = shown_equal(float(v), full.apogee_m)
            labelled = "apogee" in (label_of(self.program, x) or "").lower()
            # a formula of no cell beside the apogee's label is typed whatever it holds
            if (shown or self.program.is_formula(x)) and (labelled or shown and
                                                          self.program.is_formula(x)):
                return x
        # ... or a formula that shows it without reading the table (=Key!B2, a hidden
        # answer sheet; =ROUND(w_tmp!A1,3))
        prog = self.program
        for r, c in sorted(prog.formula_cells(self.t.sheet)):
            x = (self.t.sheet, r, c)
            v = prog.value(x) if x not in mine else None
            if is_num(v) and shown_equal(float(v), full.apogee_m) and prog.reads(x) and \
                    not any(y in mine for y in prog.precedents([x])):
                return x
        return None

    def _apogee_off_table(self, col, top):
        """A formula outside the table that reads the height column (its MAX) but does not
        hold its largest height ``top``: an apogee fixed by a typed number,
        ROUND(MAX(H), 0) + (114.283 - ROUND(MAX(H), 0)); None where there is none."""
        prog, mine = self.program, self.t.all_cells()
        heights = [x for x in self.t.column(col) if x is not None]
        if top is None or not heights:
            return None
        for x in sorted(prog.readers(heights[len(heights) // 2:len(heights) // 2 + 1])):
            v = prog.value(x)
            if x not in mine and x[0] == self.t.sheet and is_num(v) and \
                    "apogee" in (label_of(prog, x) or "").lower() and \
                    abs(float(v) - top) > 1e-3 * max(1.0, abs(top)):
                return x
        return None

    def summary(self, cells, full, results, first_root, roots) -> None:
        ctx, t, prog = self.ctx, self.t, self.program
        for key, attr, unit, label, col in self.SUMMARY:
            if key not in self.weights:
                continue
            x = cells.get(key)
            expected = getattr(full, attr)
            if key == "apogee" and self.kind == "numerical":
                # the apogee of the scheme the sheet is judged on; the reference scheme's beside it
                self.rep.apogee_expected_m = full.apogee_m
                if self.scheme_name:
                    self.rep.apogee_reference_scheme_m = self.reference_full.apogee_m
                shown = prog.value(x) if x is not None else None
                if not (is_num(shown) or isinstance(shown, XlErr)):
                    shown = None
                self.rep.apogee_shown = shown
                scale = 0.3048 if self.imperial and not self.in_metres(key, x, expected) \
                    else 1.0
                self.rep.apogee_found_m = float(shown) * scale if is_num(shown) else None
            if x is None:
                if key == "apogee":
                    hs = [h for h in self.values(col) if is_num(h)]
                    top = max(hs, default=None)
                    msg = ("no apogee cell found: looked for a formula outside the table that "
                           "reads the height column and holds its largest value")
                    odd = self._apogee_off_table(col, top)
                    if odd is not None:
                        msg += (f"; {cell_name(*odd).split('!')[-1]} reads the height column "
                                f"but holds {fmt(prog.value(odd))} whatever the table gives: "
                                "a typed constant in its formula, not the table's result")
                    self.add(key, f"{self.title}: {label}", t.sheet, None, expected, None, False,
                             f"{msg}; expected {fmt(expected, 'm')} (the table's largest "
                             f"height is {fmt(top, 'm')}).",
                             student_message=msg + ".")
                elif key == "apogee_time" and self._labelled_time(expected, label):
                    pass
                elif key in _LABELLED and self._labelled_max(key, expected, label, unit):
                    pass
                else:
                    self.checks[key] = ctx.follow(self.part, self.title, label,
                                                  self.checks.get(col), self.weights[key],
                                                  f"{label.lower()} cell")
                continue
            if key == "apogee":
                ctx.apogees[self.part] = Found(x[0], x[1], x[2], "role")
            f = Found(x[0], x[1], x[2], "role", label_of(prog, x))
            exp_own = expected
            in_metres = self.in_metres(key, x, expected)
            if self.imperial and unit in ("m", "m/s", "m/s^2") and not in_metres:
                exp_own = expected / 0.3048
                unit = {"m": "ft", "m/s": "ft/s", "m/s^2": "ft/s^2"}[unit]
            if key == "apogee_time" and is_num(prog.value(x)) and is_num(expected) and \
                    abs(prog.value(x) - expected * 1000) < 1e-6 * max(1, expected * 1000):
                exp_own, unit = expected * 1000.0, "ms"
            c = ctx.check_value(self.part, self.title, f.label or label, f, exp_own, unit,
                                weight=self.weights[key],
                                diagnoses=lambda k=key, e=exp_own: self.summary_diagnoses(k, e))
            c.name = f"{self.title}: {label}"
            self.checks[key] = c
            if key == "apogee":
                hs = [h for h in self.values(col) if is_num(h)]
                top = max(hs, default=None)
                shown = prog.value(x)
                if is_num(shown) and self.imperial and not in_metres:
                    shown = shown / FT_PER_M          # the heights are read in metres
                fudge = calibration(prog, x, top, shown) if not c.passed else None
                if fudge is None and not c.passed:
                    fudge = self._typed_addend(x)
                if fudge is not None:
                    # =MAX(H:H) * calibration: a wrong apogee made of the table's and a
                    # typed number, so the part's answer is not its own
                    c.message = (f"{c.message}; the table's largest height is "
                                 f"{fmt(top, 'm')}, and the apogee cell {fudge}, so it is "
                                 "not the table's result: hard-coded.")
                    c.diagnosis = "hard-coded: not the table's largest height"
            if key == "apogee" and c.passed:
                if top is not None and is_num(shown) and \
                        abs(shown - top) > 1e-3 * abs(top) + 1e-6:
                    # =MAX(H:H) + 57.12, =MAX(H:H) * 0.613: the right number, not the table's
                    more = shown > top
                    c.passed = False
                    c.message = (f"{c.message}; but the table's largest height is "
                                 f"{fmt(top, 'm')}: the apogee cell "
                                 + ("adds to it what the table does not compute (a typed "
                                    "allowance)" if more else "scales or offsets it by a "
                                    "typed number (a calibration factor)")
                                 + ", so it is not the table's result: hard-coded.")
                    c.diagnosis = ("hard-coded: more than the table's largest height" if more
                                   else "hard-coded: not the table's largest height")
            if key == "apogee" and self.scheme_name and c.passed:
                ref_ap = self.reference_full.apogee_m
                off = abs(full.apogee_m - ref_ap) / abs(ref_ap)
                if off > ctx.tol.scheme_rel:
                    c.passed = False
                    c.message = (f"{c.message}; the sheet follows {self.scheme_name}, whose "
                                 f"apogee is {off:.1%} from the reference scheme's "
                                 f"{fmt(ref_ap, 'm')} (more than {ctx.tol.scheme_rel:.0%})")
            if not c.passed:
                self.summary_root(key, c, x, col, results, first_root, roots)
        ap_check = self.checks.get("apogee")
        if cells.get("apogee_ft") is not None and self.kind == "numerical" and \
                not self.imperial and (ap_check is None or ap_check.passed):
            # the line converts the sheet's own apogee: judged on it, and not where the
            # apogee is wrong (that is the apogee check's mistake, not this line's)
            own = prog.value(cells["apogee"]) if cells.get("apogee") is not None else None
            self.feet_line(cells["apogee_ft"], own if is_num(own) and own else full.apogee_m)

    def feet_line(self, x, apogee_m: float) -> None:
        """Figure 23's apogee in feet, a display line: checked where present, with the
        tolerance of a 4-digit factor (x 3.281 passes; x 3.28 passes with a note); weighs
        nothing, but a wrong one is a mistake to name (metres divided by 3.28084, or metres
        shown as feet)."""
        found = self.program.value(x)
        want = apogee_m * FT_PER_M
        label = "Apogee in feet"
        where = cell_name(*x)
        ok = is_num(found) and want and abs(found / want - 1) <= 1e-4
        rounded = not ok and is_num(found) and want and abs(found / want - 1) <= 1e-3
        if rounded:               # x 3.28: a rounded factor on a display line, with a note
            ok = True
            self.rep.notes.append(f"{self.title}: {label} ({where}) uses a rounded factor "
                                  f"({fmt(found / apogee_m)} ft per m); 1 ft = 0.3048 m gives "
                                  "3.28084.")
        why = ""
        if not ok and is_num(found) and apogee_m and abs(found * FT_PER_M / apogee_m - 1) < 1e-4:
            why = (" The metres are divided by 3.28084: feet are metres x 3.28084 "
                   "(1 ft = 0.3048 m).")
        elif not ok and is_num(found) and apogee_m and abs(found / apogee_m - 1) < 1e-6:
            why = " It holds the apogee in metres, not in feet."
        msg = (f"{label} ({where}) = {fmt(found, 'ft')}" if ok else
               f"{label} ({where}) is {fmt(found)}; expected {fmt(want, 'ft')}.{why}")
        self.add("apogee_ft", f"{self.title}: {label}", x[0], cell_ref(x[1], x[2]), want,
                 found if is_num(found) else None, bool(ok), msg, weight=0.0,
                 diagnosis="feet conversion" if why else None)

    def _max_over(self, result, functions=("MAX", "MAXA", "LARGE")):
        """(cell, tree) of a result cell that is MAX (or one of ``functions``) of a range
        first, else None."""
        x = (getattr(self, "result_cells", None) or {}).get(result)
        tree = self.program.tree(x) if x is not None else None
        if tree is None or tree[0] != "fn" or tree[1] not in functions or not tree[2] or \
                tree[2][0][0] != "ref":
            return None
        return x, tree

    def _short_range(self, result="apogee"):
        """(the words, the value it predicts) of a result cell (the apogee, the max speed)
        whose MAX covers only the first rows of its column; else None."""
        hit = self._max_over(result)
        if hit is None:
            return None
        tree = hit[1]
        ref = tree[2][0]
        key = "speed" if result == "max_speed" else "height" if "height" in self.t.cells \
            else "alt"
        col = self.t.column(key)
        inside = [i for i, c in enumerate(col) if c is not None and c[0] == ref[1] and
                  ref[2] <= c[1] <= ref[4] and ref[3] <= c[2] <= ref[5]]
        if not inside or inside[-1] == max(i for i, c in enumerate(col) if c is not None):
            return None
        hs = [h for i in inside if is_num(h := self.program.value(col[i]))]
        if not hs:
            return None
        times = self.values("time")
        i = inside[-1]
        at = f" (t = {fmt(times[i], 's')})" if i < len(times) and is_num(times[i]) else ""
        span = f"{cell_name(*col[inside[0]])}:{cell_ref(col[i][1], col[i][2])}"
        what, when = ("max speed", "burnout") if key == "speed" else ("apogee", "apogee")
        return (f"The {what}'s {tree[1]} range ({span}) stops at {cell_name(*col[i])}{at}, "
                f"before the rocket reaches {when}: the range must cover every row of the "
                f"{key if key != 'alt' else 'altitude'} column.", max(hs))

    def _wide_range(self, result):
        """(the words, the value it predicts) of a result cell whose MAX reads several
        columns (the speed, the height and the feet: the largest of them all); else None."""
        from ..context import spans_lines
        hit = self._max_over(result, ("MAX", "MAXA"))
        if hit is None:
            return None
        x, tree = hit
        _, sh, r1, c1, r2, c2, _ = tree[2][0]
        sh = sh or x[0]
        words = spans_lines(self.program, sh, min(r1, r2), min(c1, c2), max(r1, r2),
                            max(c1, c2)) if (abs(r2 - r1) + 1) * (abs(c2 - c1) + 1) <= 50_000 \
            else ""
        if not words:
            return None
        vals = [v for r in range(min(r1, r2), max(r1, r2) + 1)
                for c in range(min(c1, c2), max(c1, c2) + 1)
                if is_num(v := self.program.value((sh, r, c)))]
        what = {"max_speed": "max speed", "max_acc": "max acceleration"}.get(result, result)
        return (f"The {what}'s {tree[1]} range {words}: it takes the largest number of them "
                f"all, where the range must cover one column.", max(vals) if vals else None)

    def summary_diagnoses(self, key, expected=None):
        tv = [t for t in self.values("time") if is_num(t)]
        out = M.step_off(expected, tv[1] - tv[0]) if key == "apogee_time" and \
            is_num(expected) and len(tv) > 1 else []
        short = self._short_range(key) if key in ("apogee", "max_speed") else None
        if short is not None:
            out.append(short)
        wide = self._wide_range(key) if key in ("apogee", "max_speed", "max_acc") else None
        if wide is not None:
            out.append(wide)
        if key == "apogee":
            hs = [h for h in self.values("height" if "height" in self.t.cells else "alt")]
            last = next((h for h in reversed(hs) if is_num(h)), None)
            if last is not None:
                t_last = self.values("time")[-1]
                out.append((f"The apogee is taken from the last row of the table (t = "
                            f"{fmt(t_last, 's')}, the rocket already falling) instead of the "
                            "maximum height.", last))
        return out

    def _labelled_time(self, expected, label) -> bool:
        """A formula labelled as the time of apogee that reads no height (the results did not
        take it for one): checked as the time of apogee, and named when it holds the time of
        the max speed (MATCH of the speed's MAX). True when such a cell was checked."""
        ctx = self.ctx
        f = self._labelled_cell(r"time (of|at|to) (the )?apogee|apogee time|t apogee")
        if f is None or not is_num(expected):
            return False
        speeds, times = self.values("speed"), self.values("time")
        idx = [i for i, v in enumerate(speeds) if is_num(v)]
        diagnoses = []
        if idx:
            top = max(idx, key=lambda i: speeds[i])
            if top < len(times) and is_num(times[top]):
                diagnoses.append(("The time of apogee is taken at the row of the max speed "
                                  "(the burnout), not at the row of the max height.",
                                  float(times[top])))
        c = ctx.check_value(self.part, self.title, f.label or label, f, expected, "s",
                            weight=self.weights["apogee_time"], diagnoses=diagnoses)
        c.name = f"{self.title}: {label}"
        self.checks["apogee_time"] = c
        return True

    def _labelled_cell(self, pattern: str, unit: str | None = None) -> Found | None:
        """The one formula cell of a number beside the table, on its sheet, whose label
        matches ``pattern`` (and, with ``unit``, names no other unit), else None."""
        prog, mine = self.program, self.t.all_cells()
        hits = [f for f in self.ctx.labels.find(self.t.sheet, [pattern])
                if (f.sheet, f.row, f.col) not in mine
                and (unit is None or f.unit.replace("^", "") in ("", unit.replace("^", "")))
                and prog.is_formula((f.sheet, f.row, f.col))
                and is_num(prog.value((f.sheet, f.row, f.col)))]
        return hits[0] if len(hits) == 1 else None

    def _typed_addend(self, x) -> str | None:
        """A wrong apogee cell that reads a typed number no cell of the table reads (a
        "coast gain" added to the burnout height), in words, or None."""
        prog, mine = self.program, self.t.all_cells()
        for y in prog.reads(x):
            v = prog.value(y)
            if y in mine or prog.is_formula(y) or not is_num(v) or not v or \
                    _unit_factor(float(v)) or any(z in mine for z in prog.readers([y])):
                continue
            lab = label_of(prog, y)
            return (f"adds {cell_name(*y)} ({lab + ', ' if lab else ''}{fmt(v)}), a typed "
                    "number no formula of the table reads")
        return None

    def _labelled_max(self, key, expected, label, unit) -> bool:
        """A formula labelled as the max speed or max acceleration (in SI) that the results
        did not take for one, beside the table: checked as that result (MAX over another
        column is named by its formula). True when such a cell was checked."""
        ctx = self.ctx
        f = self._labelled_cell(_LABELLED[key], unit)
        if f is None or not is_num(expected) or self.imperial:
            return False
        c = ctx.check_value(self.part, self.title, f.label or label, f, expected, unit,
                            weight=self.weights[key])
        c.name = f"{self.title}: {label}"
        self.checks[key] = c
        return True

    def summary_root(self, key, c, x, col, results, first_root, roots):
        """A wrong result that only reflects a wrong column (or a short table)."""
        v = self.program.value(x)
        if isinstance(v, XlErr) and (roots or first_root):
            owner = roots[0] if roots else first_root[1]
            if owner is not c:
                link(owner, c, c.name.split(": ")[-1] + f" ({c.sheet}!{c.cell}, {v})")
            return
        vals = [y for y in self.values(col) if is_num(y)]
        if self.imperial:
            vals = [y / 0.3048 for y in vals]
        shown = None
        if key in ("apogee", "max_speed", "max_acc") and vals:
            shown = max(vals)
        if key == "apogee_time":
            hs = self.values("height" if "height" in self.t.cells else "alt")
            idx = [i for i, h in enumerate(hs) if is_num(h)]
            if idx:
                top = max(idx, key=lambda i: hs[i])
                tv = self.values("time")
                shown = tv[top] if top < len(tv) else None
                if is_num(shown) and is_num(v) and abs(v - shown * 1000) < 1e-6 * max(1, abs(v)):
                    shown = v
        if not (is_num(v) and is_num(shown) and abs(v - shown) <= 1e-9 * max(1, abs(v))):
            return
        short = self.checks.get("reaches_apogee")
        owner = None
        if short is not None and not short.passed:
            owner = short
        elif roots:
            owner = roots[0]
        elif first_root is not None:
            owner = first_root[1]
        if owner is None or owner is c:
            return
        link(owner, c, c.name.split(": ")[-1] + f" ({c.sheet}!{c.cell})")


#: factors a formula types for the unit of a height (feet, centimetres): a unit slip, named
#: as one, never a calibration
_UNIT_FACTORS = (1.0, 0.3048, 3.28084, 3.2808, 3.281, 3.28, 100.0, 0.01, 1000.0, 0.001)


def _unit_factor(n: float) -> bool:
    """Whether ``n`` is one of _UNIT_FACTORS (either sign): a conversion, not a fudge."""
    return any(abs(abs(n) - f) <= 1e-9 * f for f in _UNIT_FACTORS)


#: the labels of the summary results a team may compute from another column by mistake
_LABELLED = {"max_speed": r"max(imum)? (speed|velocity)|top speed|peak (speed|velocity)|v ?max",
             "max_acc": r"max(imum)? acc(eleration|el)?\b.*|peak acc(eleration)?\b.*"}


def calibration(prog, x, top, shown) -> str | None:
    """How the apogee cell ``x`` changes the table's largest height ``top`` by a number
    typed in its formula, a defined name or a typed cell it reads
    (``=MAX(H:H)*drag_calibration``, ``=MAX(H:H)*T2``, ``=MAX(H:H)-4.18``) to show
    ``shown``, in words, or None."""
    tree = prog.tree(x)
    if tree is None or not is_num(top) or not is_num(shown) or not top or \
            abs(shown - top) <= 1e-6 * abs(top):
        return None
    formula = prog.formula(x) or ""
    typed = {y: prog.value(y) for y in T.cells(tree)
             if not prog.is_formula(y) and is_num(prog.value(y))}
    for n in T.numbers(tree) + list(typed.values()):
        if not n or _unit_factor(n):
            continue
        scaled = abs(shown - top * n) <= 1e-9 * abs(shown)
        offset = abs(abs(shown - top) - abs(n)) <= 1e-9 * max(1.0, abs(n))
        if scaled or offset:
            how = "scales it by" if scaled else "offsets it by"
            cell = next((y for y, v in typed.items() if v == n), None)
            typed_here = any(abs(float(t) - abs(n)) <= 1e-12 * abs(n)
                             for t in re.findall(r"\d+\.?\d*(?:[eE][-+]?\d+)?", formula))
            hidden = getattr(prog.wb, "hidden_names", None) or set()
            names_in = {w.upper() for w in re.findall(r"[A-Za-z_][\w.]*", formula)}
            where = (f", typed in {cell_name(*cell)}" if cell is not None else
                     "" if typed_here else ", from a hidden defined name"
                     if names_in & hidden else ", from a defined name")
            return f"{how} a typed number ({fmt(n)}{where}; a calibration factor)"
    return None

