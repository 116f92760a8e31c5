"""Fehskens-Malewicki part (method 3): the appendix's closed form, found as a small program.

Its results are recognised by their functions: vb holds a TANH, yb the LN of a COSH (either
may be written out with EXP), tc an ATAN, yc the LN of k vb²/(mb g) + 1; the apogee adds yb
and yc, its time adds tc to the burn time. Its inputs are found by what they do: each typed number the results read is moved by a
little and the results' response compared with the reference's response to each input (the
launch mass, the propellant, the impulse, the burn time, the drag factors, g); Cd, rho and
the area move the results alike (only k = 1/2 rho Cd A matters), so labels and values tell
them apart. The intermediate cells (m, mb, the area, k, F) are found by their values; one a
team did not lay out takes the verdict of the results that use it.
"""

from __future__ import annotations

import dataclasses
import math

from ...errors import InvalidInputs, NoSolution
from ...model import solver
from .. import perturbation, rubric
from .. import trees as T
from .. import diagnose as M
from ..diagnose import near
from ..locate import normalise
from ..report import is_num
from ..resolve import g_in_feet
from ..roles import label_of
from ..typedpi import note as pi_note, typed_pi, with_pi
from ..vocabulary import names
from . import smallpart
from .fmforms import functions_of, holds, label_overrules, labelled, looked_at, two_logs

PART = "fm"
TITLE = "Fehskens-Malewicki"
RESULTS = (("m0", "Launch Mass (mo)", "launch_mass_kg", "kg"),
           ("m", "Average thrusting mass m = mo - mp/2", "thrusting_mass_kg", "kg"),
           ("mb", "Burnout mass mb = mo - mp", "burnout_mass_kg", "kg"),
           ("area", "Frontal area A", "area_m2", "m^2"),
           ("k", "k = 1/2 rho Cd A", "drag_constant_kg_per_m", "kg/m"),
           ("f", "Average thrust F = I / tb", "thrust_n", "N"),
           ("vb", "Burnout velocity vb", "burnout_velocity_mps", "m/s"),
           ("yb", "Burnout altitude yb", "burnout_altitude_m", "m"),
           ("yc", "Coast altitude yc", "coast_altitude_m", "m"),
           ("tc", "Coast time tc", "coast_time_s", "s"),
           ("apogee", "Apogee = yb + yc", "apogee_m", "m"),
           ("apogee_time", "Time of apogee = tb + tc", "apogee_time_s", "s"))
#: intermediate cells: optional (a team may fold them into the results' formulas)
OPTIONAL = ("m0", "m", "mb", "area", "k", "f", "apogee_time")
STEP = perturbation.STEP


def _moves():
    def scale(**fields):
        return lambda p: p.replace(**{f: getattr(p, f) * (1 + STEP) for f in fields})
    return {"mo": scale(rest_mass_kg=1, payload_mass_kg=1), "mp": scale(propellant_mass_kg=1),
            "impulse": scale(total_impulse_ns=1), "burn_time": scale(burn_time_s=1),
            "k": scale(drag_coefficient=1), "g": scale(g_mps2=1),
            # a burn time read beside a thrust cell computed from it (F = I / Bt linked from
            # another sheet, held while the burn time moves): a longer burn at that thrust
            "burn_time_at_thrust": scale(burn_time_s=1, total_impulse_ns=1)}


#: the results whose response to each input tells the inputs apart, and their solver fields
ANCHORS = {"vb": "burnout_velocity_mps", "yb": "burnout_altitude_m",
           "yc": "coast_altitude_m", "tc": "coast_time_s", "apogee": "apogee_m"}


def _outputs(keys):
    """The reference's values of the anchor results ``keys``, in that order, as a function of
    the inputs (aligned with the sheet's cells of those results)."""
    def outputs(p):
        r = solver.fehskens_malewicki(p)
        return [getattr(r, ANCHORS[k]) for k in keys]
    return outputs


class FehskensMalewicki(smallpart.SmallPart):
    part, title = PART, TITLE
    results = RESULTS
    weights = rubric.FM_CHECKS
    LOOKED_FOR = "a burnout velocity with TANH, a burnout altitude with LN(COSH(...)), a coast " \
                 "time with ATAN"
    TYPED_SLOTS = ("vb", "yb", "yc", "tc", "apogee")
    #: (value, cell) of the π the part types by hand (typedpi), else None
    own_pi = None
    NEEDED = {"total_impulse_ns": "the impulse", "burn_time_s": "the burn time",
              "rest_mass_kg": "the launch mass", "propellant_mass_kg": "the propellant mass",
              "diameter_m": "the diameter (or the area)", "drag_coefficient": "Cd",
              "air_density_kgm3": "the air density ρ", "g_mps2": "g"}

    def slot_weight(self, key) -> float:
        return self.weights["apogee"] if key == "apogee" else self.weights["result"]

    def find(self):
        prog = self.program
        skip = {x for t in self.ctx.tables_found() for x in t.all_cells()}
        best = None
        looked = looked_at(prog, self.ctx.report_sheets)
        for sheet, cs in prog.cells.items():
            if sheet in self.ctx.report_sheets:
                continue
            cells, ln_cells = {}, []
            for (r, c) in (sorted(cs) if looked is None else looked.get(sheet, ())):
                x = (sheet, r, c)
                if x in skip:
                    continue
                t = prog.tree(x)
                if t is None:
                    continue
                fns = functions_of(t)
                logs = "LN" in fns or "LOG" in fns
                if "COSH" in fns and logs and ("TANH" in fns or two_logs(t)):
                    cells.setdefault("whole", x)      # yb + yc in one formula (or a LET)
                elif "COSH" in fns and logs:
                    cells.setdefault("yb", x)
                elif "ATAN" in fns:           # vb's TANH inside it: tc in one formula
                    cells.setdefault("tc", x)
                elif "TANH" in fns:
                    cells.setdefault("vb", x)
                elif "LN" in fns or "LOG" in fns or "LOG10" in fns:
                    cells.setdefault("yc", x)
                    ln_cells.append(x)
            if "vb" in cells and "yb" not in cells and "whole" not in cells:
                cells.update(_force_ratio_logs(prog, ln_cells, cells["vb"]))
            if "tc" in cells:
                cells["tc"] = _scaled_angle(prog, cells["tc"])
            if "yb" not in cells and "vb" not in cells and "whole" in cells and any(
                    y[0] != sheet for y in T.cells(prog.tree(cells["whole"]))):
                continue        # one formula over another sheet's inputs: a comparison
            if ("yb" in cells or "whole" in cells) and ("vb" in cells or "whole" in cells) \
                    and (best is None or len(cells) > len(best)):
                best = cells
        by_value = best is None
        if by_value:
            # no TANH, COSH or ATAN the finder knows: the results by their values, if two of
            # them are there (the inputs are found by behaviour below, in any case)
            best = self.cells_by_value(("vb", "yb", "yc", "tc", "apogee"), skip)
            if len(best) < 2 or not {"vb", "yb", "apogee"} & set(best):
                return None
        whole = best.pop("whole", None)
        self.folded = ()
        if "yb" not in best and whole is not None:   # the apogee in one formula: yb, yc in it
            best["apogee"] = whole
            self.folded = tuple(k for k in ("yb", "yc") if k not in best)
            for key in ("vb", "tc"):
                if key not in best and holds(prog, whole, key):
                    self.folded += (key,)
        for x in sorted(prog.readers([best["yb"]])) if "yb" in best else ():
            if "yc" in best and best["yc"] in prog.reads(x) and len(prog.reads(x)) == 2:
                best.setdefault("apogee", x)
        for x in sorted(prog.readers([best["yb"]])) if "yb" in best and "yc" in best else ():
            # yb + yc + tc: a sum over both altitudes and one other result, the apogee
            # written wrong (judged, and its slip named, as the apogee)
            if "apogee" not in best and best["yc"] in prog.reads(x) and \
                    len(prog.reads(x)) == 3 and best.get("tc") in prog.reads(x):
                best["apogee"] = x
        if "apogee" not in best and "yb" in best and "yc" in best:
            hit = _apogee_by_value(prog, best, skip)
            if hit is not None:
                best["apogee"] = hit
        if "tc" in best:
            for x in sorted(prog.readers([best["tc"]])):
                if len(prog.reads(x)) == 2:
                    best.setdefault("apogee_time", x)
        keys = [k for k in ("vb", "yb", "yc", "tc") if k in best] + \
            (["apogee"] if self.folded else [])
        anchors = [best[k] for k in keys]
        outputs = _outputs(keys)
        cands = _opened(prog, perturbation.leaves(prog, anchors, skip), anchors, skip)
        p0 = self.base
        found = perturbation.perturbation_roles(prog, cands, anchors, _moves(), p0, outputs,
                                             threshold=0.9)
        if len(found) < len(self.NEEDED) - 1 and len(keys) > 2:
            # one wrong result moves unlike the reference whatever moves: the others tell
            for drop in range(len(keys)):
                sub = [k for i, k in enumerate(keys) if i != drop]
                less = perturbation.perturbation_roles(
                    prog, cands, [best[k] for k in sub], _moves(), p0, _outputs(sub), 0.9)
                if len(less) > len(found):
                    found, anchors, outputs = less, [best[k] for k in sub], _outputs(sub)
        inputs = self._inputs(found)
        labelled(prog, cands, inputs)
        self._thrust(inputs)
        label_overrules(prog, cands, inputs)
        try:                 # once more, the directions taken at the sheet's own inputs
            p1 = self.base.replace(**self.inputs_of(
                {k: float(prog.value(x)) for k, x in inputs.items()}))
            again = perturbation.perturbation_roles(prog, cands, anchors, _moves(), p1, outputs)
            if len(again) >= len(found) - 1:
                inputs = self._inputs(again)
                labelled(prog, cands, inputs)
                self._thrust(inputs)
                label_overrules(prog, cands, inputs)
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError,
                TypeError):
            pass
        if by_value and len(inputs) < 4:
            return None          # values that follow no inputs: links to typed numbers
        # 3.14159 for π: the reference uses it too, where the diameter is the input (a typed
        # area holds its own π)
        self.own_pi = typed_pi(prog, anchors) if "diameter" in inputs else None
        if self.own_pi is not None:
            self.rep.notes.append(pi_note(self.title, *self.own_pi))
        return best, inputs

    def _inputs(self, found) -> dict:
        prog = self.program
        inputs = {}
        imperial = any(role == "g" and is_num(prog.value(x)) and g_in_feet(prog.value(x))
                       for x, (role, share, cos) in found.items())
        for x, (role, share, cos) in sorted(found.items()):
            if role == "k":
                role = self._drag_role(x, share, imperial)
            if role == "burn_time_at_thrust":
                role = "burn_time"
            if role == "mo":
                inputs.setdefault("mo_parts", []).append(x)
                continue
            inputs.setdefault(role, x)
        parts = inputs.pop("mo_parts", [])
        if len(parts) == 1:
            inputs["mo"] = parts[0]
        elif parts:
            parts.sort(key=lambda x: -abs(prog.value(x)))
            inputs["model_mass"], inputs["payload"] = parts[0], parts[1]
        self.extra_parts = parts[2:]
        return inputs

    def _thrust(self, inputs) -> None:
        """The impulse's cell renamed the thrust where it is the thrust I / Bt (_is_thrust)."""
        if "impulse" in inputs and "burn_time" in inputs and \
                self._is_thrust(inputs["impulse"], inputs["burn_time"]):
            inputs["thrust"] = inputs.pop("impulse")

    def _is_thrust(self, x, bt) -> bool:
        """Whether ``x`` (what moves the results as the impulse does) is the thrust I / Bt
        computed elsewhere (F = Numerical!B14, itself =B12/B13) over the burn time ``bt`` the
        sheet reads too: the same response, the impulse divided by the burn time."""
        prog = self.program

        def target(y):
            seen = set()
            while y not in seen:
                seen.add(y)
                t = prog.tree(y)
                if t is None or not T.is_cell(t):
                    return y, t
                y = T.cell_of(t)
            return y, None
        z, t = target(x)
        if t is None:
            return False
        num, den = T.factors(t)
        cells = [target(T.cell_of(f))[0] for f in den if T.is_cell(f)]
        return len(num) == 1 and T.is_cell(num[0]) and target(bt)[0] in cells

    def _drag_role(self, x, share, imperial=False) -> str:
        """Cd, rho, the diameter or the area among what moves the results as k does: by its
        label (or the unit beside it), else by its value (in slug/ft^3 and ft^2 on a sheet
        in imperial units: rho about 0.0024, a model's area 0.005 to 0.1)."""
        if abs(share - 2) < 0.2:
            return "diameter"
        text = label_of(self.program, x) or ""
        lab = normalise(text)[0]
        for role in ("rho", "cd", "area", "diameter"):
            if names(role, lab):
                return role
        unit = text.replace(" ", "").lower().replace("^", "").replace("³", "3").replace("²", "2")
        if unit in ("kg/m3", "slug/ft3", "lb/ft3", "g/cm3"):
            return "rho"
        if unit in ("m2", "ft2", "in2", "cm2", "mm2"):
            return "area"
        v = abs(self.program.value(x))
        if imperial:
            return "rho" if v < 0.004 else "area" if v < 0.5 else "cd"
        return "area" if v < 0.05 else "rho" if abs(v - 1.22) < abs(v - 0.95) else "cd"

    def inputs_of(self, values: dict) -> dict:
        ch = {}
        if "model_mass" in values:
            ch["rest_mass_kg"] = values["model_mass"] + sum(
                self.program.value(x) for x in getattr(self, "extra_parts", []))
            ch["payload_mass_kg"] = values.get("payload", 0.0)
        elif "mo" in values:
            ch["rest_mass_kg"], ch["payload_mass_kg"] = values["mo"], 0.0
        for key, field in (("mp", "propellant_mass_kg"), ("g", "g_mps2"),
                           ("impulse", "total_impulse_ns"), ("burn_time", "burn_time_s"),
                           ("cd", "drag_coefficient"), ("rho", "air_density_kgm3"),
                           ("diameter", "diameter_m")):
            if key in values:
                ch[field] = abs(values[key])
        if "thrust" in values and "burn_time" in values:     # F = I / Bt, linked
            ch["total_impulse_ns"] = abs(values["thrust"] * values["burn_time"])
        if "diameter" not in values and "area" in values and values["area"] > 0:
            ch["diameter_m"] = 2 * math.sqrt(values["area"] / math.pi)
        return ch

    def reference(self, p) -> dict:
        if self.own_pi is not None:         # 3.14159 for π: the reference uses it too
            p = with_pi(p, self.own_pi[0])
        r = solver.fehskens_malewicki(p)
        return dataclasses.asdict(r) | {"launch_mass_kg": p.launch_mass_kg, "area_m2": p.area_m2}

    def result_checks(self, cells, expected, p) -> None:
        """The intermediate cells by their values, then the slots."""
        prog = self.program
        sheets = {cells[k][0] for k in ("vb", "yb", "yc", "tc") if k in cells}
        pool = [x for x in prog.precedents([cells[k] for k in ("vb", "yb", "yc", "tc")
                                            if k in cells])
                if prog.is_formula(x) and x[0] in sheets and not perturbation._link(prog, x)]
        for key, label, attr, unit in self.results:
            if key in cells or key not in OPTIONAL:
                continue
            hit = next((x for x in sorted(pool) if self.ctx.tol.close(prog.value(x),
                                                                      expected[attr])), None)
            if hit is None:
                # a cell computing it with a usual mistake (k without its 1/2) is that
                # result, to be named where it is wrong
                hit = next((x for x in sorted(pool) if x not in cells.values() and any(
                    near(prog.value(x), v) for _, v in self.diagnoses(key, p))), None)
            if hit is not None:
                cells[key] = hit
        super().result_checks(cells, expected, p)
        for key, label, attr, unit in self.results:
            if key in OPTIONAL and key not in cells:
                feeds = self.checks.get("vb") if key in ("m", "area", "k", "f") else \
                    self.checks.get("yc") if key in ("mb", "m0") else self.checks.get("tc")
                c = next((c for c in reversed(self.rep.checks)
                          if c.name == f"{self.title}: {label}"), None)
                if c is not None:
                    self.rep.checks.remove(c)
                self.ctx.follow(self.part, self.title, label, feeds, self.weights["result"],
                                f"{label.split(' ')[0].lower()} cell")

    def mistakes(self, key, p) -> list:
        out = M.fm_drag_slips(key, p, _attr(key))
        if key not in ("vb", "yb", "yc", "tc", "apogee", "apogee_time"):
            return out
        try:
            mo_burn = solver.fehskens_malewicki(p, thrusting_mass_kg=p.launch_mass_kg)
            out.append(("The burn phase uses the launch mass mo instead of the average thrusting "
                        "mass m = mo - mp/2.", getattr(mo_burn, _attr(key))))
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError):
            pass
        r = solver.fehskens_malewicki(p)
        m = p.launch_mass_kg - p.propellant_mass_kg / 2
        k, g = p.drag_constant_kg_per_m, p.g_mps2
        if key in ("yc", "apogee"):
            yc_m = m / (2 * k) * math.log(k * r.burnout_velocity_mps ** 2 / (m * g) + 1)
            out.append(("The coast altitude yc uses the average thrusting mass m = mo - mp/2 "
                        "instead of the burnout mass mb = mo - mp.",
                        yc_m if key == "yc" else r.burnout_altitude_m + yc_m))
            mb = p.launch_mass_kg - p.propellant_mass_kg
            arg = k * r.burnout_velocity_mps ** 2 / (mb * g)
            if arg > 0:
                yc1 = mb / (2 * k) * math.log(arg)
                out.append(("The coast altitude yc leaves out the + 1 inside the logarithm: "
                            "yc = mb/(2k) ln(k vb^2/(mb g) + 1).",
                            yc1 if key == "yc" else r.burnout_altitude_m + yc1))
            yc_v = mb / (2 * k) * math.log(k * r.burnout_velocity_mps / (mb * g) + 1)
            out.append(("The coast altitude yc does not square vb inside the logarithm: yc = "
                        "mb/(2k) ln(k vb^2/(mb g) + 1).",
                        yc_v if key == "yc" else r.burnout_altitude_m + yc_v))
            yc10 = r.coast_altitude_m / math.log(10)
            out.append(("The altitudes use LOG (base 10) instead of LN (the natural "
                        "logarithm).", yc10 if key == "yc" else
                        (r.burnout_altitude_m + r.coast_altitude_m) / math.log(10)))
        if key == "vb":
            out += M.fm_vb_slips(p)
        if key in ("vb", "yb"):                     # SQRT(k)*(F - mg) for SQRT(k (F - mg))
            f = p.total_impulse_ns / p.burn_time_s
            q = math.sqrt(k) * (f - m * g)
            x = p.burn_time_s / m * q
            out.append(("The tanh's argument takes SQRT(k) x (F - m g) where the square root "
                        "belongs over the whole of k (F - m g): tb/m x SQRT(k (F - m g)).",
                        math.sqrt((f - m * g) / k) * math.tanh(x) if key == "vb" else
                        m / k * math.log(math.cosh(x)) if x < 700 else None))
        if key == "apogee":
            out.append(("The apogee is the coast altitude yc alone: the burnout altitude yb, "
                        "reached during the burn, is left out (apogee = yb + yc).",
                        r.coast_altitude_m))
            out.append(("The apogee adds the coast time tc (seconds) to yb + yc: the apogee "
                        "is an altitude, yb + yc.", r.burnout_altitude_m + r.coast_altitude_m +
                        r.coast_time_s))
        if key == "yb":
            out.append(("The altitudes use LOG (base 10) instead of LN (the natural "
                        "logarithm).", r.burnout_altitude_m / math.log(10)))
        if key in ("tc", "apogee_time"):
            for name, mass in (("the average thrusting mass m = mo - mp/2", m),
                               ("the launch mass mo", p.launch_mass_kg)):
                tc = math.sqrt(mass / (g * k)) * math.atan(
                    r.burnout_velocity_mps * math.sqrt(k / (g * mass)))
                out.append((f"The coast time tc uses {name} instead of the burnout mass "
                            "mb = mo - mp.", tc if key == "tc" else p.burn_time_s + tc))
            mb = p.launch_mass_kg - p.propellant_mass_kg
            for where, (m1, m2) in (("inside the arctangent", (mb, m)),
                                    ("in the square root before the arctangent", (m, mb))):
                tc = math.sqrt(m1 / (g * k)) * math.atan(
                    r.burnout_velocity_mps * math.sqrt(k / (g * m2)))
                out.append((f"The coast time tc uses the average thrusting mass m = mo - mp/2 "
                            f"{where}, where the burnout mass mb = mo - mp belongs.",
                            tc if key == "tc" else p.burn_time_s + tc))
            tc = math.degrees(r.coast_time_s)
            out.append((M.DEGREES, tc if key == "tc" else p.burn_time_s + tc))
        return [x for x in out if x[1] is not None]


def _apogee_by_value(prog, best, skip):
    """An apogee that computes yb + yc again rather than adding the two cells (one LET, or
    one long formula): the formula cell on the results' sheet whose value is yb + yc and
    which reads the inputs yb reads; the re-runs on other inputs then confirm it follows
    them."""
    yb, yc = prog.value(best["yb"]), prog.value(best["yc"])
    if not (is_num(yb) and is_num(yc)):
        return None
    want = float(yb) + float(yc)
    taken = set(best.values())
    inputs = {x for x in prog.precedents([best["yb"]]) if not prog.is_formula(x)}
    for x in sorted(prog.cells.get(best["yb"][0], ())):
        x = (best["yb"][0],) + x
        v = prog.value(x)
        if x in taken or x in skip or not is_num(v) or \
                abs(float(v) - want) > 1e-9 * max(1.0, abs(want)):
            continue
        if inputs & {y for y in prog.precedents([x]) if not prog.is_formula(y)}:
            return x
    return None


def _opened(prog, cands, anchors, skip) -> list:
    """The leaves with each one computed on another sheet as a product of three or more
    cells (k = 1/2 rho Cd A on a Constants sheet, read by a name) replaced by the numbers it
    is made of: those are the inputs a team sets. A link, a two-cell thrust I / Bt and a mass
    from weights, (W1 + W2) / g in US units, stay as they are."""
    sheets = {x[0] for x in anchors}
    out = []
    for c in cands:
        tree = prog.tree(c) if prog.is_formula(c) else None
        m = T.monomial(tree) if tree is not None else None
        refs = list(m[1]) if m is not None else []
        if c[0] in sheets or len(refs) < 3 or any(y in skip for y in refs):
            out.append(c)
            continue
        out += perturbation.leaves(prog, [c], skip)
    return sorted(set(out))


def _attr(key):
    return {"vb": "burnout_velocity_mps", "yb": "burnout_altitude_m", "yc": "coast_altitude_m",
            "tc": "coast_time_s", "apogee": "apogee_m", "apogee_time": "apogee_time_s"}.get(
        key, "apogee_m")


def check(ctx, base) -> None:
    FehskensMalewicki(ctx, base).run()


def _force_ratio_logs(prog, logs, vb) -> dict:
    """yb and yc written as logs of force ratios beside a vb (the appendix's q, x form):
    yb = -m/(2k) LN((F - m g - k vb^2)/(F - m g)) takes vb^2 away inside its log, yc =
    mb/(2k) LN((mb g + k vb^2)/(mb g)) adds it. {} where the logs are not of that shape."""
    out = {}
    for x in logs:
        for node in T.nodes(prog.tree(x), lambda n: n[0] == "fn" and n[1] in ("LN", "LOG")):
            if not node[2]:
                continue
            num, den = T.factors(node[2][0])
            signs = {s for f in num + den for s, term in T.terms(f) if T.squares(term, vb)}
            if signs == {-1.0}:
                out.setdefault("yb", x)
            elif signs == {1.0}:
                out.setdefault("yc", x)
    other = next((x for x in logs if x != out.get("yb")), None)
    if "yb" in out and "yc" not in out and other is not None:
        out["yc"] = other                 # LN(1 + (vb/vt)^2): the other log is the coast's
    return out if "yb" in out else {}


def _scaled_angle(prog, x):
    """tc where the ATAN cell is the coast angle θ = atan(vb sqrt(k/(mb g))) that the coast
    time scales, tc = sqrt(mb/(g k)) θ: the cell on the same sheet that multiplies θ by
    other factors; else ``x``."""
    for y in sorted(prog.readers([x])):
        t = prog.tree(y)
        m = T.monomial(t) if t is not None and y[0] == x[0] else None
        if m is not None and m[1].get(x) == 1.0 and len(m[1]) >= 2 and \
                not {"LN", "LOG", "ATAN", "TANH"} & set(T.functions(t)):
            return y
    return x
