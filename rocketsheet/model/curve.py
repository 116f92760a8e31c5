"""The numerical method flown on a thrust curve, and its converged solution.

The sheet's scheme with a curve, stated once here and followed row for row by the curve
variant of the Numerical sheet (:mod:`rocketsheet.sheets.motor`). Row n is at t(n) = n*dt:

* i(n) = the curve point at or before t(n) (the sheet's MATCH(t, CurveTime, 1));
* thrust(n) = F(i) + (t - t(i)) * (F(i+1) - F(i)) / (t(i+1) - t(i)), the curve interpolated
  linearly, and 0 at and after the curve's last time (the burn time);
* impulse J(n) = J(i) + (t - t(i)) * (F(i) + thrust(n)) / 2, the exact integral of the
  interpolated curve from 0 to t(n) (J(i) is the curve table's running trapezoid sum);
* mass(n) = mo - mp * J(n) / I: the propellant burns in proportion to the impulse delivered;
* drag(n) = -1/2 * Cd * rho * A * V(n-1)^2, with V(-1) = 0;
* net(n) = 0 while the rocket sits on the pad, H(n-1) <= 0 and thrust(n) <= mass(n) * g (the
  pad holds it up); else net(n) = thrust(n) - mass(n) * g + drag(n);
* a(n) = net(n) / mass(n); V(0) = H(0) = 0; V(n) = V(n-1) + a(n)*dt; H(n) = H(n-1) + V(n)*dt;
* apogee = the largest H.

The converged solution solves the same physics, dV/dt = (F(t) - m(t) g - k V|V|) / m(t),
dH/dt = V, with classical RK4 in steps that end on every curve point (so that F and m are
smooth inside each step), from the lift-off time (found by bisection where F = m g) to burnout,
and the coast in closed form (constant mass mb, the Fehskens-Malewicki coast equations). The
steps per curve segment double until the apogee moves by less than the tolerance.
:func:`curve_flights` does this for many rockets at once, vectorised over NumPy arrays, each
with its own mass, burn time (the curve stretched in time) and impulse (the curve scaled).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputs, MotorFileError, NoSolution
from .motors import Motor
from .params import Inputs
from .solver import rows_to_apogee
from .units import FT_PER_M



def motor_inputs(p: Inputs, motor: Motor) -> Inputs:
    """``p`` with the motor's name, total impulse, burn time, propellant and motor mass (a
    MotorFileError naming the motor's file when they leave the inputs' physical range)."""
    try:
        return p.replace(engine_name=motor.name, total_impulse_ns=motor.total_impulse_ns,
                         burn_time_s=motor.burn_time_s,
                         propellant_mass_kg=motor.propellant_mass_kg,
                         engine_mass_kg=motor.total_mass_kg)
    except InvalidInputs as e:
        raise MotorFileError(f"{motor.source}: {e}") from None


@dataclass(frozen=True)
class CurveNumericalResult:
    """Every column of the curve Numerical sheet, and its summary cells."""

    time_s: np.ndarray
    curve_point: np.ndarray      #: the 1-based curve row MATCH(t, CurveTime, 1) returns
    thrust_n: np.ndarray
    impulse_ns: np.ndarray
    drag_n: np.ndarray
    mass_kg: np.ndarray
    net_force_n: np.ndarray
    acceleration_mps2: np.ndarray
    speed_mps: np.ndarray
    height_m: np.ndarray
    height_ft: np.ndarray
    apogee_m: float
    apogee_time_s: float
    apogee_row: int
    first_negative_row: int      #: first row with V < 0 (-1 if none)
    max_speed_mps: float
    max_acceleration_mps2: float
    max_acceleration_g: float
    liftoff_time_s: float        #: time of the first row off the pad
    total_impulse_ns: float      #: the curve's impulse I
    burn_time_s: float


def curve_numerical(p: Inputs, motor: Motor, rows: int | None = None, *,
                    thrust: str = "curve", mass: str = "impulse", impulse: str = "exact",
                    drag_sign: float = -1.0, pad_hold: bool = True) -> CurveNumericalResult:
    """The sheet's scheme with the thrust curve (stated in this module's docstring).

    The rocket is ``p`` (launch mass, Cd, area, rho, g, dt); the propellant mass is
    ``p.propellant_mass_kg`` (use :func:`motor_inputs` for the motor's own).

    The keywords are the variants the validator names a team's sheet by (the defaults are the
    scheme): ``thrust`` "average" (the curve's impulse / burn time while it burns) or "step"
    (the thrust of the point at or before t, not interpolated); ``mass`` "constant" (never
    reduced), "time" (burned in proportion to time, mo - mp * t / Bt) or "burnout" (mo until
    the burn time, then mo - mp); ``impulse`` "steps" (the impulse delivered as a running
    trapezoid sum of the thrust column, J(n) = J(n-1) + dt * (F(n-1) + F(n)) / 2);
    ``drag_sign`` +1 (drag pushes up) or 0 (no drag); ``pad_hold`` False (no pad: the weight
    pulls the rocket down from t = 0).
    """
    if rows is None:
        rows = curve_rows_needed(p, motor)
    t = np.arange(rows) * p.dt_s
    total = motor.total_impulse_ns
    bt = motor.burn_time_s
    if thrust == "curve":
        thrust_n = motor.thrust_at(t)
    elif thrust == "average":
        thrust_n = np.where(t < bt, total / bt, 0.0)
    elif thrust == "step":
        thrust_n = np.where(t >= bt, 0.0, motor.thrusts[motor.segment(t)])
    else:
        raise ValueError(f"unknown thrust variant {thrust!r}")
    if impulse == "exact" and thrust == "curve":
        delivered = motor.impulse_at(t)
    elif impulse == "exact" and thrust == "average":
        delivered = np.minimum(t, bt) * total / bt
    else:
        steps = np.concatenate([[0.0], p.dt_s * (thrust_n[1:] + thrust_n[:-1]) / 2])
        delivered = np.cumsum(steps)
    mo, mp = p.launch_mass_kg, p.propellant_mass_kg
    if mass == "impulse":
        mass_kg = mo - mp * delivered / total
    elif mass == "constant":
        mass_kg = np.full(rows, float(mo))
    elif mass == "time":
        mass_kg = mo - mp * np.minimum(t, bt) / bt
    elif mass == "burnout":
        mass_kg = np.where(t < bt, mo, mo - mp)
    else:
        raise ValueError(f"unknown mass variant {mass!r}")
    return _fly(p, t, thrust_n, delivered, mass_kg, motor, drag_sign, pad_hold)


def _fly(p: Inputs, t, thrust, impulse, mass, motor: Motor, drag_sign: float,
         pad_hold: bool) -> CurveNumericalResult:
    """The drag, net force, acceleration, speed and height columns, row by row."""
    rows = len(t)
    total = motor.total_impulse_ns
    g, dt = p.g_mps2, p.dt_s
    k = p.drag_constant_kg_per_m
    drag = np.zeros(rows)
    net = np.zeros(rows)
    acc = np.zeros(rows)
    v = np.zeros(rows)
    h = np.zeros(rows)
    thr, ms = thrust.tolist(), mass.tolist()
    vp = hp = 0.0
    liftoff = math.nan
    for i in range(rows):
        d = drag_sign * k * vp * vp
        if pad_hold and hp <= 0 and thr[i] <= ms[i] * g:
            f = 0.0
        else:
            f = thr[i] - ms[i] * g + d
            if math.isnan(liftoff):
                liftoff = float(t[i])
        a = f / ms[i]
        if i == 0:
            vn = hn = 0.0
        else:
            vn = vp + a * dt
            hn = hp + vn * dt
        drag[i], net[i], acc[i], v[i], h[i] = d, f, a, vn, hn
        vp, hp = vn, hn
    neg = np.flatnonzero(v < 0)
    top = int(np.argmax(h))
    return CurveNumericalResult(
        time_s=t, curve_point=np.searchsorted(motor.times, t, side="right"), thrust_n=thrust,
        impulse_ns=impulse, drag_n=drag,
        mass_kg=mass, net_force_n=net, acceleration_mps2=acc, speed_mps=v, height_m=h,
        height_ft=h * FT_PER_M, apogee_m=float(h[top]), apogee_time_s=float(t[top]),
        apogee_row=top, first_negative_row=int(neg[0]) if neg.size else -1,
        max_speed_mps=float(v.max()), max_acceleration_mps2=float(acc.max()),
        max_acceleration_g=float(acc.max() / g), liftoff_time_s=liftoff,
        total_impulse_ns=total, burn_time_s=motor.burn_time_s)


def curve_rows_needed(p: Inputs, motor: Motor, margin_s: float = 1.0) -> int:
    """Rows the curve table needs: to the first negative speed, plus ``margin_s``."""
    def first_negative(rows):
        r = curve_numerical(p, motor, rows)
        if r.first_negative_row < 0 and r.height_m.max() <= 0 and \
                r.time_s[-1] > motor.burn_time_s:
            raise NoSolution(f"the rocket never leaves the pad: the {motor.name} curve never "
                             f"exceeds its weight {p.launch_mass_kg * p.g_mps2:.4g} N")
        return r.first_negative_row
    return rows_to_apogee(first_negative, p.dt_s, margin_s,
                          max(64, int(math.ceil(motor.burn_time_s / p.dt_s)) + 2))


# ----------------------------------------------------------------------------------------
# The continuous problem, vectorised over rockets


@dataclass(frozen=True)
class CurveFlights:
    """Converged flights on a curve, one array element per rocket."""

    apogee_m: np.ndarray
    apogee_time_s: np.ndarray
    max_speed_mps: np.ndarray
    burnout_velocity_mps: np.ndarray
    liftoff_time_s: np.ndarray   #: NaN where the thrust never exceeds the weight (apogee 0)


def curve_flights(motor: Motor, launch_mass_kg, drag_constant_kg_per_m,
                  propellant_mass_kg: float, g_mps2: float, burn_time_s=None,
                  impulse_factor=1.0, steps_per_segment: int = 32) -> CurveFlights:
    """RK4 flights on ``motor``, stretched in time to ``burn_time_s`` and scaled in thrust by
    ``impulse_factor`` / stretch (arrays broadcast; see the module docstring)."""
    mo = np.atleast_1d(np.asarray(launch_mass_kg, dtype=float))
    k = np.asarray(drag_constant_kg_per_m, dtype=float)
    bt0 = motor.burn_time_s
    c = np.asarray(bt0 if burn_time_s is None else burn_time_s, dtype=float) / bt0
    s = np.asarray(impulse_factor, dtype=float)
    mo, k, c, s = np.broadcast_arrays(mo, k, c, s)
    mp, g = float(propellant_mass_kg), float(g_mps2)
    tau, f0, j0 = motor.times, motor.thrusts, motor.cumulative_impulse_ns
    i0 = motor.total_impulse_ns
    gain = s / c

    def surplus(x, j):   # thrust - weight at base-curve time x inside segment j
        fx = f0[j] + (x - tau[j]) * (f0[j + 1] - f0[j]) / (tau[j + 1] - tau[j])
        jx = j0[j] + (x - tau[j]) * (f0[j] + fx) / 2
        return gain * fx - (mo - mp * jx / i0) * g

    # Lift-off: the first base time where thrust exceeds weight, by bisection in its segment.
    lift = np.full(mo.shape, np.nan)
    for j in range(len(tau) - 1):
        todo = np.isnan(lift) & (surplus(np.full(mo.shape, tau[j + 1]), j) > 0)
        if todo.any():
            lo = np.full(mo.shape, tau[j])
            hi = np.full(mo.shape, tau[j + 1])
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                up = surplus(mid, j) > 0
                hi = np.where(up, mid, hi)
                lo = np.where(up, lo, mid)
            lift = np.where(todo, hi, lift)
    flies = ~np.isnan(lift)
    start = np.where(flies, lift, tau[-1])
    v = np.zeros(mo.shape)
    h = np.zeros(mo.shape)
    vmax = np.zeros(mo.shape)
    m_steps = int(steps_per_segment)
    for j in range(len(tau) - 1):
        a_tau = np.maximum(tau[j], start)
        dtau = np.maximum(tau[j + 1] - a_tau, 0.0) / m_steps
        if not dtau.any():
            continue
        slope = (f0[j + 1] - f0[j]) / (tau[j + 1] - tau[j])
        dt = c * dtau

        def acc(x, vv):
            fx = f0[j] + (x - tau[j]) * slope
            jx = j0[j] + (x - tau[j]) * (f0[j] + fx) / 2
            m = mo - mp * jx / i0
            return (gain * fx - m * g - k * vv * np.abs(vv)) / m

        for n in range(m_steps):
            x = a_tau + n * dtau
            k1 = acc(x, v)
            v2 = v + 0.5 * dt * k1
            k2 = acc(x + 0.5 * dtau, v2)
            v3 = v + 0.5 * dt * k2
            k3 = acc(x + 0.5 * dtau, v3)
            v4 = v + dt * k3
            k4 = acc(x + dtau, v4)
            h = h + dt / 6 * (v + 2 * v2 + 2 * v3 + v4)
            v = v + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            vmax = np.maximum(vmax, v)
    mb = mo - mp
    with np.errstate(divide="ignore", invalid="ignore"):
        yc = np.where(k > 0, mb / (2 * k) * np.log1p(k * v * v / (mb * g)), v * v / (2 * g))
        tc = np.where(k > 0, np.sqrt(mb / (g * k)) * np.arctan(v * np.sqrt(k / (g * mb))),
                      v / g)
    apogee = np.where(flies, h + yc, 0.0)
    return CurveFlights(apogee, np.where(flies, c * bt0 + tc, 0.0), np.where(flies, vmax, 0.0),
                        np.where(flies, v, 0.0), np.where(flies, c * lift, np.nan))


@dataclass(frozen=True)
class CurveConvergedResult:
    """The apogee of the continuous problem behind the curve sheet."""

    apogee_m: float
    apogee_time_s: float
    max_speed_mps: float
    burnout_velocity_mps: float
    liftoff_time_s: float
    steps_per_segment: int       #: RK4 steps per curve segment the answer converged at
    change_m: float              #: apogee change at the last doubling


def curve_converged(p: Inputs, motor: Motor, tolerance_m: float = 1e-6) -> CurveConvergedResult:
    """The converged solution on a curve; the rocket and propellant mass from ``p``."""
    previous = None
    steps = 4
    while True:
        r = curve_flights(motor, p.launch_mass_kg, p.drag_constant_kg_per_m,
                          p.propellant_mass_kg, p.g_mps2, steps_per_segment=steps)
        top = float(r.apogee_m[0])
        if not np.isfinite(r.liftoff_time_s[0]):
            raise NoSolution(f"the rocket never leaves the pad: the {motor.name} curve never "
                             f"exceeds its weight {p.launch_mass_kg * p.g_mps2:.4g} N")
        if previous is not None and abs(top - previous) < tolerance_m:
            return CurveConvergedResult(top, float(r.apogee_time_s[0]),
                                        float(r.max_speed_mps[0]),
                                        float(r.burnout_velocity_mps[0]),
                                        float(r.liftoff_time_s[0]), steps,
                                        abs(top - previous))
        previous = top
        steps *= 2
        if steps > 1 << 16:
            raise NoSolution("the converged curve solution did not converge")


# ----------------------------------------------------------------------------------------
# Constant thrust and the curve side by side (solve --motor)


@dataclass(frozen=True)
class MotorColumn:
    """One column of the side-by-side table."""

    label: str
    total_impulse_ns: float
    burn_time_s: float
    propellant_mass_kg: float
    numerical_apogee_m: float     #: the sheet's scheme at the inputs' dt
    numerical_max_speed_mps: float
    numerical_apogee_time_s: float
    converged_apogee_m: float
    converged_apogee_time_s: float


def compare_motor(p: Inputs, motor: Motor) -> tuple[MotorColumn, MotorColumn, MotorColumn]:
    """Constant thrust with ``p``'s impulse and burn time; constant thrust with the motor's
    impulse, burn time and propellant; and the curve itself. Each by the numerical scheme at
    ``p.dt_s`` and converged."""
    from . import solver
    q = motor_inputs(p, motor)
    out = []
    for label, inputs in ((f"constant, I {p.total_impulse_ns:g} N*s", p),
                          (f"constant, the {motor.name}'s I", q)):
        n = solver.numerical(inputs)
        c = solver.converged(inputs, tolerance_m=1e-6)
        out.append(MotorColumn(label, inputs.total_impulse_ns, inputs.burn_time_s,
                               inputs.propellant_mass_kg, n.apogee_m, n.max_speed_mps,
                               n.apogee_time_s, c.apogee_m, c.apogee_time_s))
    n = curve_numerical(q, motor)
    c = curve_converged(q, motor)
    out.append(MotorColumn(f"curve {motor.name}", motor.total_impulse_ns, motor.burn_time_s,
                           motor.propellant_mass_kg, n.apogee_m, n.max_speed_mps,
                           n.apogee_time_s, c.apogee_m, c.apogee_time_s))
    return tuple(out)
