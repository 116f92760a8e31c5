"""Naming the usual mistake behind a wrong value: a unit slip in one cell, or a mistake of a
time-step table (each the reference flown with it).

A table's mistake is named only when its prediction matches the student's numbers at several
cells (``MIN_MATCHES`` rows where the reference and the mistake differ), never on one
coincidence: a drag-sign mistake is not named on rows where the drag is 0.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InvalidInputs, NoSolution
from ..model import solver
from ..model import variants as V
from ..model.units import FT_PER_M, MPH_PER_MPS
from .report import fmt, is_num

#: How close a mistake's prediction must be to the found value to name it.
DIAGNOSIS_REL_TOL = 1e-4
#: Rows at which a mistake's prediction must match (and differ from the reference).
MIN_MATCHES = 3


@dataclass
class Mistake:
    key: str
    text: str
    result: object      #: a NumericalResult-like object with the table's columns


def near(a, b, rel: float = DIAGNOSIS_REL_TOL) -> bool:
    return is_num(a) and is_num(b) and abs(a - b) <= rel * max(abs(b), 1e-9)


def step_off(expected_s: float, dt_s: float) -> list:
    """(text, value) of a time of apogee one time step late or early."""
    return [("The time of apogee is one time step late: an off-by-one, as MATCH(apogee, "
             "heights, 0) x Δt gives, MATCH counting rows from 1 while the table starts at "
             "t = 0 (use (MATCH(...) - 1) x Δt or INDEX the time column).", expected_s + dt_s),
            ("The time of apogee is one time step early (an off-by-one in the row it takes).",
             expected_s - dt_s)]


def diagnose_value(found, expected, unit, diagnoses) -> tuple[str, str]:
    """(diagnosis, the same without the expected value) of one wrong value, or ('', '')."""
    if not is_num(found) or not is_num(expected):
        return "", ""
    if unit in ("m", "meters") and near(found, expected * FT_PER_M) and expected:
        return (f"{fmt(found)} is {fmt(expected, 'm')} in feet: the cell holds feet, not "
                "metres.", "The cell holds feet, not metres.")
    if unit in ("m/s", "m/sec") and near(found, expected * MPH_PER_MPS) and expected:
        return (f"{fmt(found)} is {fmt(expected, 'm/s')} in mph: the cell holds mph, not m/s.",
                "The cell holds mph, not m/s.")
    for text, value in diagnoses:
        if near(found, value):
            return text, text
    if expected and near(found, -expected):
        return "The sign is reversed.", "The sign is reversed."
    return "", ""


#: (key, text, scheme changes, input changes as a function of the inputs)
NUMERICAL = (
    ("drag_sign", "The drag has the wrong sign: it pushes the rocket up (drag = "
     "+1/2 Cd rho A V^2).", {"drag_sign": 1.0}, None),
    ("no_drag", "The drag is left out (missing from the net force).", {"drag_sign": 0.0},
     None),
    ("drag_linear", "The drag uses the speed instead of the speed squared (drag "
     "proportional to V, not V^2).", {"drag_power": 1}, None),
    ("drag_times_two", "The drag multiplies the speed by 2 (V*2) instead of taking its "
     "square (V^2): drag = 1/2 Cd rho A V^2.", {"drag_power": 1},
     lambda p: p.replace(drag_coefficient=2 * p.drag_coefficient)),
    ("diameter_as_radius", "The diameter is used as the radius: the area is 4 times too "
     "large.", {}, lambda p: p.replace(diameter_m=2 * p.diameter_m)),
    ("no_mass_drop", "The mass is not reduced at burnout: it stays the launch mass (mass "
     "after burnout = launch mass - propellant).", {"mass": "never"}, None),
    ("fig22_burnout", "The burnout mass of Figure 22 (mo - mp/2) is used (half the "
     "propellant): mass after burnout should be mo - mp.", {"mass": "fig22"}, None),
    ("gravity_twice", "g is entered as negative and still subtracted (the wrong sign applied "
     "twice): the weight pushes the rocket up.", {"gravity_added": True}, None),
    ("coast_gravity_sign", "The weight has the wrong sign in the coast rows (+m g): after "
     "burnout gravity pushes the rocket up, so it never slows down; the weight is -m g in "
     "every row.", {"coast_gravity_added": True}, None),
    ("no_burn_weight", "Gravity is left out during the burn: the net force has no weight "
     "while the engine burns.", {"burn_weight": False}, None),
    ("launch_weight", "The weight is the launch mass's in every row: after burnout it should "
     "be the burnout mass's.", {"launch_weight": True}, None),
    ("drag_half_twice", "The drag applies the factor 1/2 twice (0.5 x 0.5 x Cd rho A V^2): it "
     "is half what it should be, drag = 1/2 Cd rho A V^2.", {},
     lambda p: p.replace(drag_coefficient=p.drag_coefficient / 2)),
    ("burnout_weight", "The weight is the burnout mass's in every row: while the engine burns "
     "it should be the launch mass's (weight = m g of the row's own mass).",
     {"burnout_weight": True}, None),
    ("burnout_divisor", "The acceleration divides the net force by the burnout mass during the "
     "burn: while the engine burns the mass is the launch mass (a = F / mo).",
     {"divide_mass": "burnout"}, None),
    ("divide_launch", "The acceleration divides the net force by the launch mass in every "
     "row: after burnout the rocket's mass is the burnout mass (a = F / mb).",
     {"divide_mass": "launch"}, None),
)

_CACHE: dict = {}


def numerical_mistakes(p, rows: int, scheme=V.REFERENCE) -> list:
    """The usual mistakes of the numerical sheet, each flown on ``p`` (cached per sheet)."""
    key = (p, rows, scheme)
    hit = _CACHE.get(key)
    if hit is not None:
        return hit
    out = []
    for mkey, text, changes, inputs in NUMERICAL:
        try:
            q = inputs(p) if inputs else p
            s = V.Scheme(**{**scheme.__dict__, **changes})
            out.append(Mistake(mkey, text, V.numerical_variant(q, rows, s)))
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            pass
    _CACHE.clear()
    _CACHE[key] = out
    return out


WEB = (
    ("web_no_floor", "The mass keeps falling after burnout (M = m0 - decrement x t, with no "
     "floor at m0 - mp): use MAX(m0 - decrement x t, m0 - mp).", {"mass_floor": False}),
    ("web_mass_min", "The mass takes MIN where MAX belongs: MIN(m0 - decrement x t, m0 - mp) "
     "is the burnout mass from the first row, and falls on after burnout; use MAX(m0 - "
     "decrement x t, m0 - mp).", {"mass_min": True}),
    ("web_constant_density", "The density is constant: Figure 31's density falls with the "
     "altitude of the row before (rho0 exp(-y/9500)).", {"density": "constant"}),
    ("web_density_sign", "The density's exponent has the wrong sign: rho0 exp(+y/9500) makes "
     "the air denser with altitude; Figure 31's density falls, rho0 exp(-y/9500).",
     {"density": "rising"}),
    ("web_mass_never_falls", "The mass never falls: it is the launch mass in every row; "
     "Figure 31's mass falls by the decrement (mp / burn time) each second of the burn, then "
     "stays at m0 - mp.", {"mass_falls": False}),
    ("web_no_half_term", "The altitude step leaves out the 1/2 a dt^2 term: Figure 31's "
     "altitude is y + v dt + 1/2 a dt^2.", {"dt2_factor": 0.0}),
    ("web_whole_term", "The altitude step adds a dt^2 where Figure 31 adds 1/2 a dt^2: the "
     "1/2 (the half) is missing (y + v dt + 1/2 a dt^2).", {"dt2_factor": 1.0}),
    ("web_half_term_sign", "The altitude step subtracts 1/2 a dt^2: the term's sign is wrong; "
     "Figure 31's altitude is y + v dt + 1/2 a dt^2.", {"dt2_factor": -0.5}),
    ("web_half_term_dt", "The altitude step adds 1/2 a dt, not 1/2 a dt^2: the square on "
     "dt is missing (y + v dt + 1/2 a dt^2).", {"dt2_power": 1}),
    ("web_half_term_g", "The altitude step adds 1/2 g dt^2 where Figure 31 adds 1/2 a dt^2: "
     "the term takes gravity g instead of the row's acceleration a.", {"dt2_term": "g"}),
    ("web_decrement_times", "The mass decrement is the propellant mass times the burn time; "
     "Figure 31's decrement is mp / burn time (kg/s), so the propellant burns off over the "
     "burn.", {"decrement": "times"}),
    ("web_decrement_per_row", "The mass decrement multiplies the row's number, not its "
     "time: Figure 31's mass is m0 - decrement x t (kg/s times seconds), so here the "
     "propellant is gone after 1/dt times too few rows.", {"decrement": "row"}),
)


def web_mistakes(p, rows: int, scheme=V.WEB_REFERENCE) -> list:
    out = []
    for mkey, text, changes in WEB:
        s = V.WebScheme(**{**scheme.__dict__, **changes})
        if s == scheme:
            continue
        try:
            out.append(Mistake(mkey, text, V.web_variant(p, rows, s)))
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            pass
    return out


def match_mistake(found: list, expected, mistakes: list, attr: str, tol):
    """The mistake whose column ``attr`` matches the student's values at MIN_MATCHES rows or
    more where the reference differs, and nowhere contradicts them by much."""
    best = None
    for m in mistakes:
        pred = getattr(m.result, attr, None)
        if pred is None:
            continue
        # only the rows up to the mistake's apogee decide it (after it, the drag's sign
        # convention of the falling rows may differ without being a mistake)
        heights = getattr(m.result, "altitude_m", None)
        if heights is None:
            heights = getattr(m.result, "height_m", None)
        last = int(max(range(len(heights)), key=lambda j: heights[j])) + 1 \
            if heights is not None and len(heights) else None
        hits = misses = 0
        for i, v in enumerate(found):
            if last is not None and i > last:
                break
            if i >= len(pred) or i >= len(expected) or not is_num(v):
                continue
            e, q = float(expected[i]), float(pred[i])
            if tol.close(q, e):
                continue            # the mistake changes nothing on this row
            if near(v, q, 1e-6) or tol.close(v, q) or (attr == "drag_n" and near(-v, q, 1e-6)):
                hits += 1
            else:
                misses += 1
        if hits >= MIN_MATCHES and misses <= hits // 10 and (best is None or hits > best[0]):
            best = (hits, m)
    return best[1] if best else None


# -- Fehskens-Malewicki ------------------------------------------------------------------

NO_HALF = ("k is computed as rho Cd A, without the factor 1/2 (the half): k = 1/2 rho Cd A, "
           "so the drag is twice what it is.")
RADIUS = ("The diameter is used as the radius: the frontal area A = pi (d/2)^2 is 4 times too "
          "large, and so is k = 1/2 rho Cd A.")
DEGREES = ("The coast time converts the ATAN to degrees (DEGREES or *180/PI()): tc = SQRT(mb/"
           "(g k)) ATAN(...) needs the angle in radians, as ATAN gives it, so the coast time is "
           "57.3 times too large.")


def fm_drag_slips(key, p, attr) -> list:
    """(text, value) of result ``key`` with k twice what it is (without its 1/2) or 4 times
    (the diameter as the radius: the area too)."""
    if key not in ("area", "k", "vb", "yb", "yc", "tc", "apogee", "apogee_time"):
        return []
    out = []
    for text, field, x in ((NO_HALF, "drag_coefficient", p.drag_coefficient),
                           (RADIUS, "diameter_m", p.diameter_m)):
        if key == "area" and text is NO_HALF:
            continue
        try:
            q = p.replace(**{field: 2 * x})
            out.append((text, q.area_m2 if key == "area" else q.drag_constant_kg_per_m
                        if key == "k" else getattr(solver.fehskens_malewicki(q), attr)))
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError):
            pass
    return out


def fm_vb_slips(p) -> list:
    """(text, value) of the Fehskens-Malewicki burnout velocity vb = sqrt((F - m g)/k)
    tanh(tb q/m), q = sqrt(k (F - m g)), with the weight left out, or its square root."""
    import math
    m = p.launch_mass_kg - p.propellant_mass_kg / 2
    k, f, tb = p.drag_constant_kg_per_m, p.thrust_n, p.burn_time_s
    q0 = math.sqrt(f / k)                           # the weight left out: F - m g -> F
    out = [("The burnout velocity leaves out the weight: q = sqrt((F - m g)/k), not "
            "sqrt(F/k), so vb is too high.", q0 * math.tanh(k * q0 * tb / m))]
    net = f - m * p.g_mps2
    out.append(("The weight has the wrong sign inside the tanh: q = sqrt(k (F - m g)), not "
                "sqrt(k (F + m g)).", math.sqrt(max(net, 0.0) / k) *
                math.tanh(tb * math.sqrt(k * (f + m * p.g_mps2)) / m)))
    if net > 0:
        out.append(("The burnout velocity leaves out the square root: vb = sqrt((F - m g)/k) "
                    "x tanh(tb q/m), not (F - m g)/k x tanh(tb q/m).",
                    net / k * math.tanh(tb * math.sqrt(k * net) / m)))
    return out


def parameter_mistakes(key: str, p, expected: float, casing=None) -> list:
    """(text, value) of the usual mistakes in a table's derived parameter ``key`` (m0, mb,
    area, thrust, decrement) on inputs ``p``; ``casing``: Figure 31's engine casing Role."""
    import math
    from ..engine.address import cell_name
    if key == "mb":
        return [("The burnout mass of Figure 22 (mo - mp/2) is used (half the propellant): "
                 "mass after burnout should be mo - mp.",
                 p.launch_mass_kg - p.propellant_mass_kg / 2),
                ("The burnout mass subtracts the payload as well as the propellant: only the "
                 "propellant burns, mb = mo - mp.",
                 p.launch_mass_kg - p.propellant_mass_kg - p.payload_mass_kg),
                ("The burnout mass adds the propellant to the launch mass instead of "
                 "subtracting it: mb = mo - mp.", p.launch_mass_kg + p.propellant_mass_kg)]
    if key == "area":
        return [("The diameter is used as the radius: the area is 4 times too large.",
                 math.pi * p.diameter_m ** 2),
                ("The area leaves out pi: A = pi (d/2)^2, PI()*(d/2)^2.", p.diameter_m ** 2 / 4),
                ("The area puts pi inside the square: (PI()*d/2)^2 is pi times too large; "
                 "A = PI()*(d/2)^2.", math.pi ** 2 * p.diameter_m ** 2 / 4),
                ("The area divides pi d^2 by 2 instead of 4: it is twice the cross-section, "
                 "A = PI()*d^2/4.", math.pi * p.diameter_m ** 2 / 2)] + [
                (f"The area of the diameter in cm divides its square by {div}: cm^2 to m^2 is "
                 f"10000, so the area is " + (f"{10000 // div} times too large." if div < 10000
                                              else f"{div // 10000} times too small."),
                 math.pi * (p.diameter_m * 100) ** 2 / 4 / div)
                for div in (100, 1000, 100000)]
    if key == "thrust":
        return [("The thrust multiplies the impulse by the burn time (I x Bt): it is I / Bt.",
                 p.total_impulse_ns * p.burn_time_s)]
    if key == "decrement":
        out = [("The mass decrement divides the propellant by the impulse: it is mp / burn "
                "time (kg/s).", p.propellant_mass_kg / p.total_impulse_ns),
               ("The mass decrement divides the propellant by the time step dt instead of the "
                "burn time: all of it is gone after the first step; it is mp / burn time.",
                p.propellant_mass_kg / p.dt_s)]
        if casing is not None:
            out.append(("The mass decrement divides the whole engine mass (casing + "
                        "propellant) by the burn time; only the propellant burns: mp / burn "
                        "time.", (casing.si + p.propellant_mass_kg) / p.burn_time_s))
        return out
    if key == "m0":
        out = [("The launch (starting) mass leaves out the propellant: it is the dry mass "
                "plus the whole engine, casing and propellant.", expected - p.propellant_mass_kg)]
        if casing is not None:
            out.append((f"The starting mass leaves out the engine casing "
                        f"({cell_name(*casing.cell)} = {fmt(casing.si, 'kg')}): m0 = dry mass "
                        "+ casing + propellant.", expected - casing.si))
        return out
    return []
