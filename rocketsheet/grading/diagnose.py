"""Naming the usual mistake behind a wrong value.

Each mistake is the reference run with that mistake applied. A mistake is named only when its
prediction matches the student's numbers at several cells (``MIN_MATCHES`` rows of a column
where the reference and the mistake differ), never on one coincidence: a drag-sign mistake is
not named on rows where the drag is 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputs, NoSolution
from ..model import solver
from ..model.params import Inputs
from ..model.units import FT_PER_M, MPH_PER_MPS
from .report import fmt, is_num

#: How close a mistake's prediction must be to the found value to name it.
DIAGNOSIS_REL_TOL = 1e-4
#: Rows at which a mistake's prediction must match (and differ from the reference).
MIN_MATCHES = 3


def near(a, b, rel: float = DIAGNOSIS_REL_TOL) -> bool:
    return is_num(a) and is_num(b) and abs(a - b) <= rel * max(abs(b), 1e-9)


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


@dataclass
class Mistake:
    key: str
    text: str
    result: object      #: a NumericalResult-like object with the table's columns


def _gravity_added(p: Inputs, rows: int) -> solver.NumericalResult:
    """g entered as -9.81 and still subtracted: the weight pushes the rocket up."""
    r = solver.numerical(p, rows)
    g = -p.g_mps2
    k, dt = p.drag_constant_kg_per_m, p.dt_s
    thr, ms = r.thrust_n.tolist(), r.mass_kg.tolist()
    n = len(thr)
    drag, net, acc, v, h = (np.zeros(n) for _ in range(5))
    net[0] = thr[0] - ms[0] * g
    acc[0] = net[0] / ms[0]
    vp = hp = 0.0
    for i in range(1, n):
        d = -k * vp * vp
        f = thr[i] - ms[i] * g + d
        a = f / ms[i]
        vn = vp + a * dt
        hn = hp + vn * dt
        drag[i], net[i], acc[i], v[i], h[i] = d, f, a, vn, hn
        vp, hp = vn, hn
        if not math.isfinite(vn) or abs(vn) > 1e12:
            break
    top = int(np.argmax(h))
    import dataclasses
    return dataclasses.replace(r, drag_n=drag, net_force_n=net, acceleration_mps2=acc,
                               speed_mps=v, height_m=h, height_ft=h * FT_PER_M,
                               apogee_m=float(h[top]), apogee_time_s=float(r.time_s[top]),
                               max_speed_mps=float(v.max()),
                               max_acceleration_mps2=float(acc.max()))


def numerical_mistakes(p: Inputs, rows: int) -> list[Mistake]:
    """The usual mistakes of the numerical sheet, each a reference run with it applied."""
    out: list[Mistake] = []

    def run(key, text, q=p, **kw):
        try:
            out.append(Mistake(key, text, solver.numerical(q, rows, **kw)))
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            pass
    run("drag_sign", "The drag has the wrong sign: it pushes the rocket up "
        "(drag = +1/2 Cd rho A V^2).", drag_sign=+1.0)
    run("no_drag", "The drag is left out.", drag_sign=0.0)
    try:
        run("diameter_as_radius", "The diameter is used as the radius: the area is 4 times "
            "too large.", p.replace(diameter_m=2 * p.diameter_m))
    except InvalidInputs:
        pass
    run("no_mass_drop", "The mass is not reduced at burnout (mass after burnout = launch "
        "mass).", mass_drop="never")
    try:
        run("fig22_burnout", "The burnout mass of Figure 22 (mo - mp/2) is used: mass after "
            "burnout should be mo - mp.", p.replace(propellant_mass_kg=p.propellant_mass_kg / 2))
    except InvalidInputs:
        pass
    try:
        out.append(Mistake("gravity_twice", "g is entered as negative and still subtracted "
                           "(the wrong sign applied twice): the weight pushes the rocket up.",
                           _gravity_added(p, rows)))
    except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
        pass
    return out


def match_mistake(found: list, expected: np.ndarray, mistakes: list[Mistake], attr: str,
                  tol) -> Mistake | None:
    """The mistake whose column ``attr`` matches the student's values at MIN_MATCHES rows or
    more where the reference differs, and nowhere contradicts them by much."""
    best = None
    for m in mistakes:
        pred = getattr(m.result, attr, None)
        if pred is None:
            continue
        hits = misses = 0
        for i, v in enumerate(found):
            if i >= len(pred) or i >= len(expected) or not is_num(v):
                continue
            e, q = float(expected[i]), float(pred[i])
            if tol.close(q, e):
                continue            # the mistake changes nothing on this row
            if near(v, q, 1e-6) or tol.close(v, q):
                hits += 1
            else:
                misses += 1
        if hits >= MIN_MATCHES and misses <= hits // 10 and (best is None or hits > best[0]):
            best = (hits, m)
    return best[1] if best else None
