"""Simplified part (Figure 22): Eq 1-10, found as a small program, whatever its labels.

The program is recognised by what its formulas compute: Eq 8, Sc, is a cell squared over
twice something (Vmax²/(2 g)); its squared cell is Vmax (Eq 4), which reads the thrust
(Eq 3, I / Bt), the weight (Eq 2, mb x g; mb = mo - mp/2 is Eq 1) and the burn time; Vav
(Eq 6) halves Vmax, Sb (Eq 7) multiplies Vav by the burn time, St (Eq 9) adds Sb and Sc,
S (Eq 10) multiplies St by d. The inputs are the typed numbers those formulas read, each by
its place in them. Each equation is a fixed slot of the rubric; a wrong one whose formula
reads another wrong cell is reported as downstream of it. Eq 5 (Vmax in mph) is a display
line: checked where present (a 4-digit factor passes; the paper's x 2.25 gets a note), never
failing the verdict where absent. The part is then run on other inputs
(:mod:`..behaviour`): results that do not move are typed, and earn nothing.
"""

from __future__ import annotations

import dataclasses

from ...engine.address import cell_name
from ...model import solver
from ...model.units import FT_PER_M, MPH_PER_MPS, MPH_PER_MPS_FIGURE22
from .. import perturbation, rubric
from .. import trees as T
from ..locate import Found
from ..report import fmt, is_num
from ..roles import label_of
from . import smallpart
from .simplifiedforms import inline_sc_candidates, sc_candidates
from .vmaxforms import (acceleration, impulse_momentum, inline_mass, inline_tw, mass_terms,
                        product_of, thrust_and_weight)

PART = "simplified"
TITLE = "Simplified"
#: (key, label, solver attribute, unit) of each result slot, in dependency order
RESULTS = (("mo", "Lift-off mass of model (mo)", "launch_mass_kg", "kg"),
           ("mb", "Eq 1 Burnout mass of model (mb) = mo - (mp/2)", "burnout_mass_kg", "kg"),
           ("wb", "Eq 2 Burnout mass as weight = mass x g", "burnout_weight_n", "N"),
           ("thrust", "Eq 3 Thrust (T)", "thrust_n", "N"),
           ("vmax", "Eq 4 Vmax - Max Velocity at Burn out", "burnout_velocity_mps", "m/sec"),
           ("vmax_mph", "Eq 5 Vmax in more familiar MPH units", "burnout_velocity_mph", "MPH"),
           ("vav", "Eq 6 V-average", "average_velocity_mps", "m/sec"),
           ("sb", "Eq 7 Sb = where the burnout occurs", "burnout_altitude_m", "m"),
           ("sc", "Eq 8 Sc = Coasting distance above the burn-out point", "coast_altitude_m",
            "m"),
           ("st", "Eq 9 St (total ascend, no air)", "drag_free_apogee_m", "m"),
           ("s", "Eq 10 S = expected apogee", "apogee_m", "m"))
#: display-only lines: checked where present, never failing the verdict where absent
DISPLAY = ("vmax_mph",)

#: the labels of Figure 22's drag factor d ("Drag effect factor "d"", "Estimated d")
DRAG_FACTOR_WORDS = (r"(estimated )?(drag )?(effect )?factor( d)?( for drag)?|drag effect.*|"
                     r"drag (effect )?factor.*|(estimated )?d( for drag| in equation 10.*)?")


class Simplified(smallpart.SmallPart):
    part, title = PART, TITLE
    results = RESULTS
    display = DISPLAY
    weights = rubric.SIMPLIFIED_CHECKS
    LOOKED_FOR = "Eq 8, Sc = Vmax^2/(2 g), over Eq 4's Vmax = ((T/W) - 1) g Bt"
    TYPED_SLOTS = ("vmax", "sb", "sc", "st", "s")

    def find(self):
        """{slot: cell} of the program's cells, {role: cell} of its inputs; None if none."""
        prog = self.program
        skip = {x for t in self.ctx.tables_found() for x in t.all_cells()}
        skip |= {(s, r, c) for s in self.ctx.report_sheets for (r, c) in prog.formula_cells(s)}
        best = None
        self.folded, self.folded_into = (), {}
        for sc, vmax, g in sc_candidates(prog, skip, self.ctx.report_sheets):
            cells, inputs = self.trace(sc, vmax, g)
            if best is None or len(cells) > len(best[0]):
                best = (cells, inputs)
        if best is None:
            for s, vmax, g in inline_sc_candidates(prog, skip, self.ctx.report_sheets):
                cells, inputs = self.trace(None, vmax, g, s)
                if "s" in cells and (best is None or len(cells) > len(best[0])):
                    best = (cells, inputs)
            if best is not None:    # the equations S computes inside its one formula
                self.folded = tuple(k for k in ("wb", "vav", "sb", "sc", "st")
                                    if k not in best[0])
        if best is None:
            best = self._by_value_on_its_sheet(skip)
            if best is not None:
                self.folded, self.folded_into = _unheld(best[0]), {}
        elif not self.reading_agrees(best, "s"):
            # the formulas read in a way that gives another S than the sheet's: where its
            # results are the reference's by value and follow their inputs, it is a form the
            # finder misreads, and the steps no cell holds are S's (checked with it)
            alt = self._by_value_on_its_sheet(skip)
            if alt is not None and self.reading_agrees(alt, "s"):
                best = alt
                self.folded, self.folded_into = _unheld(alt[0]), {}
        if best is not None and "_folded" in best[0]:   # Eq 2, Eq 3 inside a T/W cell
            self.folded = tuple(dict.fromkeys(tuple(self.folded) + best[0].pop("_folded")))
            self.folded_into.update({k: "vmax" for k in self.folded
                                     if k in ("wb", "thrust", "mb")})
        if best is not None and "sb" in best[0] and "vav" not in best[0]:
            sb, vmax = best[0]["sb"], best[0]["vmax"]
            m = T.monomial(prog.tree(sb)) if prog.tree(sb) is not None else None
            if m is not None and abs(m[0] - 0.5) < 1e-12 and m[1].get(vmax) == 1.0:
                self.folded_into["vav"] = "sb"         # Sb = Vmax Bt / 2: Vav inside it
                self.folded = tuple(self.folded) + ("vav",)
        if best is not None and {"s", "sb", "sc"} <= set(best[0]) and "st" not in best[0] \
                and "st" not in self.folded:
            t = prog.tree(best[0]["s"])
            if t is not None and any(set(T.cells(f)) == {best[0]["sb"], best[0]["sc"]}
                                     for f in T.factors(t)[0]):
                self.folded = tuple(self.folded) + ("st",)   # S = d (Sb + Sc): St inside S
        return best

    def _by_value_on_its_sheet(self, skip):
        """The program found by its values (_by_value), its results on S's own sheet (a
        cell of another part that holds one of them, the Numerical sheet's thrust, is not
        this part's); None."""
        found = self._by_value(skip)
        if found is None or "s" not in found[0]:
            return found
        return {k: x for k, x in found[0].items() if x[0] == found[0]["s"][0]}, found[1]

    def _by_value(self, skip):
        """The program found by its values (smallpart.cells_by_value) where no form of Eq 8
        over Eq 4 is recognised: Vmax and S at least, the inputs by behaviour."""
        prog = self.program
        cells = self.cells_by_value([k for k, *_ in RESULTS if k not in DISPLAY + ("mo",)],
                                    skip)
        if not {"vmax", "s"} <= set(cells):
            return None
        keys = [k for k in ("vmax", "sc", "sb", "s") if k in cells]
        anchors = [cells[k] for k in keys]
        attr = {k: a for k, _, a, _ in RESULTS}

        def outputs(p):
            r = solver.simplified(p)
            return [getattr(r, attr[k]) for k in keys]

        def scale(**fields):
            return lambda p: p.replace(**{f: getattr(p, f) * (1 + perturbation.STEP)
                                          for f in fields})
        moves = {"mo": scale(rest_mass_kg=1, payload_mass_kg=1), "mp": scale(propellant_mass_kg=1),
                 "impulse": scale(total_impulse_ns=1), "burn_time": scale(burn_time_s=1),
                 "g": scale(g_mps2=1), "d": scale(drag_factor_d=1)}
        found = perturbation.perturbation_roles(prog, perturbation.leaves(prog, anchors, skip),
                                                anchors, moves, self.base, outputs, 0.9)
        inputs = {}
        for x, (role, share, cos) in sorted(found.items()):
            inputs.setdefault(role, x)
        masses = sorted((x for x, (role, *_) in found.items() if role == "mo"),
                        key=lambda x: -abs(float(prog.value(x))))
        if len(masses) == 2:            # a model mass and a payload, moved as one
            del inputs["mo"]
            inputs["model_mass"], inputs["payload"] = masses
        if len(inputs) < 4:
            return None          # values that follow no inputs: links to typed numbers
        return cells, inputs

    def trace(self, sc, vmax, g, s=None):
        prog = self.program
        mph = _mph_line(prog, vmax)
        if mph is not None:              # Eq 8 squares Eq 5's Vmax in mph: Vmax is below it
            vmax = mph[1]
        cells = {"sc": sc, "vmax": vmax} if sc is not None else {"vmax": vmax}
        inputs = {"g": g}
        vt = prog.tree(vmax)
        num, den = T.factors(vt)
        facs = [T.cell_of(f) for f in num if T.is_cell(f) and T.cell_of(f) != g]
        acc = [y for y in facs if prog.is_formula(y) and acceleration(prog, y, g, cells)]
        facs = [y for y in facs if y not in acc]       # Vmax = a Bt, a = (T - mb g)/mb
        thrust_and_weight(prog, vt, g, cells)
        inner = [f for f in num if f[0] in ("op", "chain") and T.terms(f) != [(1.0, f)]]
        if impulse_momentum(prog, vt, g, cells, inputs):
            inner = []
        if facs:
            inputs["burn_time"] = facs[0]
        for term in inner[:1]:
            for sign, x in T.terms(term):
                if inline_tw(prog, x, g, cells, inputs):
                    continue
                if inline_mass(prog, x, g, cells, inputs):
                    continue
                tn, td = T.factors(x)
                for f in tn:
                    if T.is_cell(f) and T.cell_of(f) not in inputs.values():
                        cells.setdefault("thrust", T.cell_of(f))
                for f in td:
                    if T.is_cell(f):
                        cells.setdefault("wb", T.cell_of(f))
        th = cells.get("thrust")
        if th is not None and prog.is_formula(th):
            tn, td = T.factors(prog.tree(th))
            if len(tn) == 1 and len(td) == 1 and T.is_cell(tn[0]) and T.is_cell(td[0]):
                inputs["impulse"] = T.cell_of(tn[0])
                inputs.setdefault("burn_time", T.cell_of(td[0]))
        elif th is not None:
            imp = self._labelled(th[0], "impulse")
            if imp is not None:            # Eq 3 typed while the impulse is an input
                inputs["impulse"] = imp
            else:
                inputs["thrust"] = th
                del cells["thrust"]
        if "mb" in cells:
            self._mass(cells["mb"], cells, inputs)
        wb = cells.get("wb")
        if wb is not None and prog.is_formula(wb) and len(T.terms(prog.tree(wb))) > 1:
            # Vmax = (T/m - g) Bt divides by the mass itself (mo - mp/2), not by a weight:
            # that is Eq 1, and Eq 2 is the mass times g, wherever it sits
            del cells["wb"]
            self._mass(wb, cells, inputs)
            for y in sorted(prog.readers([wb])):
                m = T.monomial(prog.tree(y)) if prog.tree(y) is not None else None
                if m is not None and m[1] == {wb: 1.0, g: 1.0} and abs(m[0] - 1.0) < 1e-12:
                    cells["wb"] = y
                    break
            wb = None
        if wb is not None and prog.is_formula(wb):
            wn, _ = T.factors(prog.tree(wb))
            ms = [T.cell_of(f) for f in wn if T.is_cell(f) and T.cell_of(f) != g]
            if ms:
                self._mass(ms[0], cells, inputs)
        readers = lambda x: sorted(prog.readers([x]))  # noqa: E731
        for y in readers(vmax):
            t = prog.tree(y)
            if y == sc or t is None:
                continue
            ys = T.cells(t)
            nums = T.numbers(t)
            # Vmax/2, or the mean of the speeds at lift-off and burnout: AVERAGE(0, Vmax)
            mean_of = t[0] == "fn" and t[1] == "AVERAGE" and len(t[2]) == 2 and \
                sorted(a[0] for a in t[2]) == ["num", "ref"] and 0.0 in nums
            if ys == [vmax] and (2.0 in nums or 0.5 in nums or mean_of) and \
                    "vav" not in cells and \
                    not any(abs(n - 2.237) < 0.02 or abs(n - 0.447) < 0.001 for n in nums):
                cells["vav"] = y
            elif ys == [vmax] and "vmax_mph" not in cells and \
                    (nums or "CONVERT" in (prog.formula(y) or "").upper()):
                cells["vmax_mph"] = y         # a conversion factor, not a link (a summary)
        if s is not None:
            # S = (Vmax/2 Bt + Vmax^2/(2 g)) d: the typed factor outside the sum is d
            sn, sd = T.factors(prog.tree(s))
            typed = [T.cell_of(f) for f in sn if T.is_cell(f) and not prog.is_formula(
                T.cell_of(f))]
            if len(sn) == 2 and not sd and any(len(T.terms(f)) == 2 for f in sn):
                cells["s"] = s
                if len(typed) == 1:
                    inputs["d"] = typed[0]
            return cells, inputs
        vav = cells.get("vav")
        for y in readers(vav) if vav else ():
            if product_of(prog, y, vav):          # Sb = Vav Bt, not Vav - 28.31 (a check)
                cells.setdefault("sb", y)
        bt = inputs.get("burn_time")
        for y in readers(vmax) if "sb" not in cells and bt else ():
            m = T.monomial(prog.tree(y)) if prog.tree(y) is not None else None
            if m is not None and abs(m[0] - 0.5) < 1e-12 and m[1] == {vmax: 1.0, bt: 1.0}:
                cells["sb"] = y               # Sb = Vmax Bt / 2, without the Vav cell
                break
        sb = cells.get("sb")
        for y in readers(sc) if sb is None else ():
            # Eq 9 adds Sb to Sc: the formula it adds is Sb, whatever Eq 7 multiplies
            t = prog.tree(y)
            ts = T.terms(t) if t is not None else []
            adds = [T.cell_of(x) for sign, x in ts if sign > 0 and T.is_cell(x)]
            if len(ts) == 2 and len(adds) == 2 and sc in adds:
                other = next(z for z in adds if z != sc)
                if prog.is_formula(other) and other not in cells.values():
                    cells["sb"] = sb = other
                    break
        both = set(readers(sb)) & set(readers(sc)) if sb else set(readers(sc))
        for y in sorted(both):
            t = prog.tree(y)
            num, den = T.factors(t) if t is not None else ([], [])
            typed = [T.cell_of(f) for f in num if T.is_cell(f) and not prog.is_formula(
                T.cell_of(f))]
            sums = [f for f in num if len(T.terms(f)) == 2]
            if sb and len(num) == 2 and not den and len(typed) == 1 and len(sums) == 1 and \
                    set(T.cells(sums[0])) == {sb, sc}:
                cells["s"], inputs["d"] = y, typed[0]     # S = d (Sb + Sc), no St cell
                continue
            cells.setdefault("st", y)
        st = cells.get("st")
        for y in readers(st) if st else ():
            t = prog.tree(y)
            others = [z for z in T.cells(t) if z != st] if t is not None else []
            if len(others) == 1 and not prog.is_formula(others[0]) and product_of(prog, y, st):
                cells["s"] = y
                inputs["d"] = others[0]
                break
            m = T.monomial(t) if t is not None and not others else None
            d = self._labelled(st[0], "d") if m is not None and m[1] == {st: 1.0} else None
            if d is not None and 0 < m[0] < 1 and m[0] != prog.value(d):
                # S = St x 0.5 typed while the sheet's d cell says 0.45: judged on the d cell
                cells["s"], inputs["d"], self.typed_d = y, d, m[0]
                break
        return cells, inputs

    #: Eq 10's factor typed in its formula while the sheet's d cell is read by no formula
    typed_d = None

    def _labelled(self, sheet, role):
        """A typed number labelled as ``role`` on ``sheet`` that no formula reads."""
        from ..vocabulary import ROLE_WORDS
        words = DRAG_FACTOR_WORDS if role == "d" else ROLE_WORDS[role]
        for h in self.ctx.labels.find(sheet, [words]):
            x = (h.sheet, h.row, h.col)
            if not self.program.is_formula(x) and is_num(self.program.value(x)) and \
                    not self.program.readers([x]):
                return x
        return None

    def _mass(self, mb, cells, inputs) -> None:
        prog = self.program
        if not prog.is_formula(mb):
            inputs["mb"] = mb
            return
        cells["mb"] = mb
        mass_terms(prog, prog.tree(mb), cells, inputs)

    def inputs_of(self, values: dict) -> dict:
        """Inputs fields from the values of the input roles."""
        ch = {}
        if "model_mass" in values:
            ch["rest_mass_kg"] = values["model_mass"]
            ch["payload_mass_kg"] = values.get("payload", 0.0)
        elif "mo" in values:
            ch["rest_mass_kg"], ch["payload_mass_kg"] = values["mo"], 0.0
        for key, field in (("mp", "propellant_mass_kg"), ("g", "g_mps2"),
                           ("d", "drag_factor_d"), ("impulse", "total_impulse_ns"),
                           ("burn_time", "burn_time_s")):
            if key in values:
                ch[field] = abs(values[key]) if key == "g" else values[key]
        if "impulse" not in values and "thrust" in values and "burn_time" in values:
            ch["total_impulse_ns"] = values["thrust"] * values["burn_time"]
        return ch

    NEEDED = {"total_impulse_ns": "the impulse", "burn_time_s": "the burn time",
              "rest_mass_kg": "the lift-off mass", "propellant_mass_kg": "the propellant mass",
              "g_mps2": "g", "drag_factor_d": "the drag factor d"}

    def reference(self, p) -> dict:
        r = solver.simplified(p)
        return dataclasses.asdict(r) | {"launch_mass_kg": p.launch_mass_kg}

    def mistakes(self, key, p) -> list:
        r = solver.simplified(p)
        if key == "vmax_mph":
            out = [(f"{fmt(r.burnout_velocity_mps)} m/s x 2.25 is the rounded factor of "
                    f"Figure 22's sheet; the exact factor is 1/0.44704 = 2.23694 mph per m/s.",
                    r.burnout_velocity_mps * MPH_PER_MPS_FIGURE22)]
            for factor, what in ((1.609, "1.609 (km per mile)"), (1.609344, "1.609 (km per "
                                 "mile)"), (1 / 1.609344, "1/1.609 (miles per km)"),
                                 (3.6, "3.6 (km/h per m/s)"), (FT_PER_M, "3.28084 (ft per m)")):
                out.append((f"Eq 5 converts Vmax with {what} instead of 2.23694 mph per m/s "
                            "(1/0.44704): the mph factor is wrong.",
                            r.burnout_velocity_mps * factor))
            if self.imperial:                  # US customary units: Vmax in ft/s
                ftps = r.burnout_velocity_mps * FT_PER_M
                out.append((f"Vmax is in ft/s here ({fmt(ftps)} ft/s), and "
                            "Eq 5 converts it with the factor for m/s (/0.44704 or x 2.237): "
                            "ft/s to mph is x 3600/5280 = 0.681818.", ftps * MPH_PER_MPS))
            return out
        if key == "mb":
            read = next((x for role, x, _, _ in getattr(self, "swapped", ()) if role == "mp"),
                        None)
            if read is not None:        # Eq 1 reads another cell where mp belongs
                lab, v = label_of(self.program, read), float(self.program.value(read))
                return [(f"Eq 1 subtracts the whole engine mass ({cell_name(*read)}, {lab}, "
                         f"{fmt(v)} kg) from mo: the burnout mass is mo - mp/2, half the "
                         "propellant burned, not the engine.", p.launch_mass_kg - v)] * \
                    ("engine" in lab.lower()) + \
                    [(f"Eq 1 reads {lab} ({cell_name(*read)}, {fmt(v)} kg) where the "
                      "propellant mass belongs: mb = mo - mp/2 with the sheet's propellant.",
                      p.launch_mass_kg - v / 2)]
            prop = next((r for r in self.rep.input_roles.get(self.part, ())
                         if r["role"] == "mp"), None)
            words = (prop or {}).get("label", "").lower()
            if prop is not None and "engine" in words and "propel" not in words:
                # the cell Eq 1 subtracts is labelled the engine's mass
                return [(f"Eq 1 subtracts the whole engine mass ({prop['cell']}, "
                         f"{prop['label']}, {fmt(prop['si'])} kg) from mo: the burnout mass "
                         "is mo - mp/2, half the propellant burned, not the engine.",
                         p.launch_mass_kg - p.propellant_mass_kg)]
            return [("Eq 1 uses mo - mp (the numerical sheet's burnout mass); Figure 22's "
                     "burnout mass is mo - mp/2.", p.launch_mass_kg - p.propellant_mass_kg)]
        if key == "sc":
            v2 = r.burnout_velocity_mps ** 2
            mph = _mph_line(self.program, self.cells.get("vmax_mph"))
            f = mph[0] if mph is not None else MPH_PER_MPS      # the sheet's own factor
            return [("Eq 8 is typed as Vmax^2/2*g, which is (Vmax^2/2) x g: the parentheses "
                     "around 2g are missing (Vmax^2/(2*g)).", v2 / 2 * p.g_mps2),
                    ("Eq 8 divides Vmax^2 by g instead of 2g: the coasting distance Sc = "
                     "Vmax^2/(2 g) comes out twice what it is.", v2 / p.g_mps2),
                    (f"Eq 8 squares Vmax in mph (Eq 5, x {fmt(f)}) instead of Vmax in m/s: the "
                     f"units do not mix, and Sc comes out {fmt(f * f)} times what it is.",
                     v2 * f * f / (2 * p.g_mps2))]
        if key == "thrust" and p.delay_time_s:
            return [(f"Eq 3 divides the impulse by the delay time ({fmt(p.delay_time_s)} s) "
                     "instead of the thrust duration (the burn time): T = I / Bt.",
                     p.total_impulse_ns / p.delay_time_s)]
        if key == "vav":            # the sheet's own Eq 5, whatever factor it uses
            y = getattr(self, "cells", {}).get("vmax_mph")
            mph = self.program.value(y) if y is not None else r.burnout_velocity_mph
            return [("Eq 6 halves the mph speed (Eq 5) instead of Vmax in m/s (Eq 4): Vav = "
                     "Vmax/2 in m/sec.", mph / 2 if is_num(mph) else None)]
        if key == "s" and p.drag_factor_d:
            d = getattr(self, "inputs", {}).get("d")
            typed = [] if self.typed_d is None or d is None else [
                (f"Eq 10 multiplies St by a typed {fmt(self.typed_d)} instead of referring to "
                 f"the drag factor d ({cell_name(*d)}, {fmt(p.drag_factor_d)}), which no "
                 "formula reads: S = St x d, with d from its cell.",
                 r.drag_free_apogee_m * self.typed_d)]
            return typed + [("Eq 10 divides St by the drag factor d instead of multiplying by "
                             "it: S = St x d.", r.drag_free_apogee_m / p.drag_factor_d)]
        if key == "vmax":
            return [("Eq 4 divides the thrust by the burnout mass (kg) instead of the burnout "
                     "weight (N, Eq 2's mb x g): Vmax = (T/W - 1) x g x Bt.",
                     (r.thrust_n / r.burnout_mass_kg - 1) * p.g_mps2 * p.burn_time_s),
                    ("Eq 4 adds 1 to T/W where it subtracts it, a sign slip: Vmax = (T/W - 1) "
                     "x g x Bt.", (r.thrust_n / r.burnout_weight_n + 1) * p.g_mps2 *
                     p.burn_time_s),
                    ("Eq 4 leaves out the parentheses around T/W - 1, so only the 1 is "
                     "multiplied by g x Bt: Vmax = (T/W - 1) x g x Bt.",
                     r.thrust_n / r.burnout_weight_n - p.g_mps2 * p.burn_time_s),
                    ("Eq 4 multiplies by the burn time squared (Bt^2) instead of Bt: Vmax = "
                     "(T/W - 1) x g x Bt.", (r.thrust_n / r.burnout_weight_n - 1) * p.g_mps2 *
                     p.burn_time_s ** 2)]
        if key == "wb" and p.drag_factor_d:
            return [("Eq 2 multiplies the burnout mass by the drag factor d instead of g: the "
                     "weight is W = mb x g.", r.burnout_mass_kg * p.drag_factor_d)]
        if key == "st":
            return [("Eq 9 is Sc alone: the burn distance Sb is not added (St = Sb + Sc).",
                     r.coast_altitude_m),
                    ("Eq 9 is Sb alone: the coasting distance Sc is not added (St = Sb + Sc).",
                     r.burnout_altitude_m)]
        if key == "sb":
            return [("Eq 7 multiplies the burnout speed Vmax by the burn time instead of the "
                     "average speed Vav = Vmax/2: Sb = Vav x Bt comes out twice what it is.",
                     r.burnout_velocity_mps * p.burn_time_s)]
        return []

    def display_ok(self, key, found, expected):
        """A display line right to 4 digits of its factor, or with the paper's x 2.25."""
        if not (is_num(found) and is_num(expected)) or not expected:
            return False, ""
        if abs(found / expected - 1) <= 1e-4:
            return True, ""
        if abs(found / (expected / MPH_PER_MPS * MPH_PER_MPS_FIGURE22) - 1) <= 1e-4:
            return True, ("x 2.25 is Figure 22's rounded factor; the exact one is 1/0.44704 = "
                          "2.23694 mph per m/s")
        return False, ""


def _mph_line(prog, x):
    """(factor, the m/s cell) where formula x is Eq 5, a cell times an mph factor (2.23694,
    2.237, 1/0.447, 2.25); None for anything else."""
    t = prog.tree(x) if x is not None and prog.is_formula(x) else None
    m = T.monomial(t) if t is not None else None
    if m is None or len(m[1]) != 1 or list(m[1].values()) != [1.0]:
        return None
    (y,) = m[1]
    if prog.is_formula(y) and any(abs(m[0] / f - 1) < 2e-3 for f in
                                  (MPH_PER_MPS, MPH_PER_MPS_FIGURE22)):
        return m[0], y
    return None


def check(ctx, base) -> None:
    Simplified(ctx, base).run()


__all__ = ["check", "Found", "label_of"]


def _unheld(cells) -> tuple:
    """The steps of S that no cell of a program found by value holds: S's (checked with it)."""
    return tuple(k for k in ("mb", "wb", "thrust", "vav", "sb", "sc", "st") if k not in cells)
