"""The reference solver: every method of the paper in NumPy.

This module imports neither openpyxl nor formulas. Each method is one function that takes
:class:`~rocketsheet.model.params.Inputs` and returns a frozen result dataclass; the time-stepped
methods return one array per column of their sheet.

The numerical scheme (Figures 23-26), stated once here and followed row for row by the
Numerical sheet:

* row n is at t(n) = n * dt, n = 0, 1, 2, ...
* the engine burns on row n while t(n) <= Bt ("through", the default) or t(n) < Bt ("before"),
  each comparison decided with the tolerance :data:`time_tolerance_s` = dt * 1e-6, so that Excel,
  LibreOffice and the ``formulas`` package take the same branch;
* thrust(n) = I / Bt while burning, else 0;
* mass(n) = mo (launch mass) while burning, else mb = mo - mp;
* drag(n) = -1/2 * Cd * rho * A * V(n-1)^2, with V(-1) = 0 (the sign is kept after apogee,
  as in the paper);
* net(n) = thrust(n) - mass(n) * g + drag(n);  a(n) = net(n) / mass(n);
* V(0) = H(0) = 0; for n >= 1: V(n) = V(n-1) + a(n) * dt and H(n) = H(n-1) + V(n) * dt;
* apogee = the largest H, which is the last height before the speed first becomes negative.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import NoSolution
from .params import Inputs
from .units import FT_PER_M, MPH_PER_MPS

#: Relative tolerance of the burn-time comparison, as a fraction of dt.
TIME_TOLERANCE_PER_DT = 1e-6
#: Hard limit on the rows a time-stepped method computes.
MAX_ROWS = 5_000_000


def time_tolerance_s(dt_s: float) -> float:
    """Tolerance of the t <= Bt comparison, s: far smaller than dt, far larger than rounding."""
    return dt_s * TIME_TOLERANCE_PER_DT


def thrust_on(t_s: np.ndarray, burn_time_s: float, dt_s: float, cutoff: str) -> np.ndarray:
    """Whether the engine burns at times t_s, by the "through" (t <= Bt) or "before" rule."""
    tol = time_tolerance_s(dt_s)
    if cutoff == "through":
        return t_s <= burn_time_s + tol
    return t_s < burn_time_s - tol


# --------------------------------------------------------------------------------------------
# Method 1: simplified analytical (Figure 22, equations 1-10)


@dataclass(frozen=True)
class SimplifiedResult:
    """Figure 22's results, Eq 1 to Eq 10."""

    burnout_mass_kg: float          #: Eq 1, mb = mo - mp/2
    burnout_weight_n: float         #: Eq 2, W = mb * g
    thrust_n: float                 #: Eq 3, T = I / Bt
    burnout_velocity_mps: float     #: Eq 4, Vmax = (T/W - 1) * g * Bt
    burnout_velocity_mph: float     #: Eq 5, Vmax in mph (exact factor 1/0.44704)
    average_velocity_mps: float     #: Eq 6, Vav = Vmax / 2
    burnout_altitude_m: float       #: Eq 7, Sb = Vav * Bt
    coast_altitude_m: float         #: Eq 8, Sc = Vmax^2 / (2 g)
    drag_free_apogee_m: float       #: Eq 9, St = Sb + Sc
    apogee_m: float                 #: Eq 10, S = St * d


def simplified(p: Inputs) -> SimplifiedResult:
    """Method 1, Figure 22: constant mass, no explicit drag, apogee scaled by d."""
    mb = p.launch_mass_kg - p.propellant_mass_kg / 2
    w = mb * p.g_mps2
    thrust = p.total_impulse_ns / p.burn_time_s
    vmax = (thrust / w - 1) * p.g_mps2 * p.burn_time_s
    vav = vmax / 2
    sb = vav * p.burn_time_s
    sc = vmax ** 2 / (2 * p.g_mps2)
    st = sb + sc
    return SimplifiedResult(mb, w, thrust, vmax, vmax * MPH_PER_MPS, vav, sb, sc, st,
                            st * p.drag_factor_d)


# --------------------------------------------------------------------------------------------
# Method 2: numerical (Figures 23-26)


@dataclass(frozen=True)
class NumericalResult:
    """Every column of the Numerical sheet, and its summary cells."""

    time_s: np.ndarray
    thrust_n: np.ndarray
    drag_n: np.ndarray
    net_force_n: np.ndarray
    mass_kg: np.ndarray
    acceleration_mps2: np.ndarray
    speed_mps: np.ndarray
    height_m: np.ndarray
    height_ft: np.ndarray
    apogee_m: float
    apogee_time_s: float
    apogee_row: int              #: row index n of the apogee
    first_negative_row: int      #: first row with V < 0 (-1 if none)
    max_speed_mps: float
    max_acceleration_mps2: float
    max_acceleration_g: float
    thrust_rows: int             #: rows n >= 1 with the engine on

    @classmethod
    def from_table(cls, t, on, thrust, drag, net, mass, acc, v, h,
                   g: float) -> "NumericalResult":
        """A table's columns (time s, thrust N, drag N, net force N, mass kg, acceleration
        m/s^2, speed m/s, height m) and the summary read from them: ``on`` marks the rows with
        the engine on, and an acceleration in g is one over ``g`` (m/s^2)."""
        neg = np.flatnonzero(v < 0)
        first_neg = int(neg[0]) if neg.size else -1
        top = int(np.argmax(h))
        return cls(
            time_s=t, thrust_n=thrust, drag_n=drag, net_force_n=net, mass_kg=mass,
            acceleration_mps2=acc, speed_mps=v, height_m=h, height_ft=h * FT_PER_M,
            apogee_m=float(h[top]), apogee_time_s=float(t[top]), apogee_row=top,
            first_negative_row=first_neg, max_speed_mps=float(v.max()),
            max_acceleration_mps2=float(acc.max()), max_acceleration_g=float(acc.max() / g),
            thrust_rows=int(on[1:].sum()))


def first_rows_to_try(p: Inputs) -> int:
    """How many rows to fly first when looking for the apogee: to just past the drag-free
    apogee of the lightest rocket (the burn at I/Bt over the burnout mass, then gravity
    alone), which neither scheme passes; 64 where the inputs give no such bound, and at most
    16 384 (a bound far past a very draggy flight's apogee wastes no more than that).

    Only a first try: each scheme's row n depends on rows before it alone, so the first
    negative speed is the same row in any run long enough to hold it, and a run too short
    is followed by longer ones."""
    try:
        v = max(p.thrust_n / p.burnout_mass_kg - p.g_mps2, 0.0) * p.burn_time_s
        rows = (p.burn_time_s + v / p.g_mps2) / p.dt_s + 2
    except (ArithmeticError, ValueError):
        return 64
    if not rows == rows or rows < 64:
        return 64
    return int(min(rows, 16_384))


def rows_to_apogee(first_negative_row, dt_s: float, margin_s: float, start: int) -> int:
    """Rows to the first negative speed plus ``margin_s``: ``first_negative_row(rows)`` flies
    that many rows of a scheme (-1: no negative speed; it may raise for a flight that cannot
    get there), first ``start`` rows, then four times as many until one holds it."""
    rows = start
    while True:
        i = first_negative_row(rows)
        if i >= 0:
            return i + 1 + int(math.ceil(margin_s / dt_s))
        if rows >= MAX_ROWS:
            raise NoSolution("the flight does not reach apogee within "
                             f"{MAX_ROWS} rows of dt = {dt_s:g} s")
        rows = min(rows * 4, MAX_ROWS)


def numerical_rows_needed(p: Inputs, margin_s: float = 1.0) -> int:
    """Rows the table needs: to the first negative speed, plus ``margin_s`` of margin."""
    return rows_to_apogee(lambda rows: numerical(p, rows).first_negative_row, p.dt_s, margin_s,
                          first_rows_to_try(p))


def numerical(p: Inputs, rows: int | None = None, *, mass_drop: str = "burnout",
              integrator: str = "semi-implicit", drag_sign: float = -1.0) -> NumericalResult:
    """Method 2, the scheme of Figures 23-26 (stated in this module's docstring).

    ``rows`` fixes the table length; by default it runs to apogee plus a margin. The other
    keywords apply the variants the validator's diagnosis tries: ``mass_drop="never"`` keeps the
    launch mass, ``integrator="explicit"`` uses H(n) = H(n-1) + V(n-1)*dt, and ``drag_sign`` of
    +1 or 0 gives the wrong sign of drag or none.
    """
    if rows is None:
        rows = numerical_rows_needed(p)
    n = np.arange(rows)
    t = n * p.dt_s
    on = thrust_on(t, p.burn_time_s, p.dt_s, p.thrust_cutoff)
    thrust = np.where(on, p.thrust_n, 0.0)
    if mass_drop == "never":
        mass = np.full(rows, p.launch_mass_kg)
    else:
        mass = np.where(on, p.launch_mass_kg, p.burnout_mass_kg)
    k = p.drag_constant_kg_per_m
    g = p.g_mps2
    dt = p.dt_s
    v = np.zeros(rows)
    h = np.zeros(rows)
    drag = np.zeros(rows)
    net = np.zeros(rows)
    acc = np.zeros(rows)
    net[0] = thrust[0] - mass[0] * g
    acc[0] = net[0] / mass[0]
    # A recurrence: each row needs the previous speed. Plain floats keep it exact and fast.
    vp = 0.0
    hp = 0.0
    thr = thrust.tolist()
    ms = mass.tolist()
    for i in range(1, rows):
        d = drag_sign * k * vp * vp
        f = thr[i] - ms[i] * g + d
        a = f / ms[i]
        vn = vp + a * dt
        hn = hp + (vn if integrator == "semi-implicit" else vp) * dt
        drag[i], net[i], acc[i], v[i], h[i] = d, f, a, vn, hn
        vp, hp = vn, hn
    return NumericalResult.from_table(t, on, thrust, drag, net, mass, acc, v, h, g)


# --------------------------------------------------------------------------------------------
# Method 3: Fehskens-Malewicki closed form (appendix)


@dataclass(frozen=True)
class FehskensMalewickiResult:
    """The appendix's single-stage equations."""

    thrusting_mass_kg: float     #: m = mo - mp/2, average mass while thrusting
    burnout_mass_kg: float       #: mb = mo - mp
    drag_constant_kg_per_m: float  #: k = 1/2 rho Cd A
    thrust_n: float              #: F = I / Bt
    burnout_velocity_mps: float  #: vb
    burnout_altitude_m: float    #: yb
    coast_altitude_m: float      #: yc
    coast_time_s: float          #: tc
    apogee_m: float              #: yb + yc
    apogee_time_s: float         #: Bt + tc


def fehskens_malewicki(p: Inputs, thrusting_mass_kg: float | None = None) -> FehskensMalewickiResult:
    """Method 3. ``thrusting_mass_kg`` defaults to the appendix's mo - mp/2."""
    m = p.launch_mass_kg - p.propellant_mass_kg / 2 if thrusting_mass_kg is None \
        else thrusting_mass_kg
    mb = p.burnout_mass_kg
    k = p.drag_constant_kg_per_m
    g = p.g_mps2
    f = p.thrust_n
    tb = p.burn_time_s
    q = math.sqrt(k * (f - m * g))
    vb = math.sqrt((f - m * g) / k) * math.tanh(tb / m * q)
    yb = m / k * math.log(math.cosh(tb / m * q))
    yc = mb / (2 * k) * math.log(k * vb ** 2 / (mb * g) + 1)
    tc = math.sqrt(mb / (g * k)) * math.atan(vb * math.sqrt(k / (g * mb)))
    return FehskensMalewickiResult(m, mb, k, f, vb, yb, yc, tc, yb + yc, tb + tc)


# --------------------------------------------------------------------------------------------
# Method 4: the web-based numerical tool (Figure 31)


@dataclass(frozen=True)
class WebNumericalResult:
    """Every column of Figure 31's table."""

    time_s: np.ndarray
    drag_n: np.ndarray
    thrust_n: np.ndarray
    net_force_n: np.ndarray
    mass_kg: np.ndarray
    acceleration_mps2: np.ndarray
    speed_mps: np.ndarray
    altitude_m: np.ndarray
    air_density_kgm3: np.ndarray
    mass_decrement_kgps: float
    apogee_m: float
    apogee_time_s: float
    max_speed_mps: float
    #: impulse its rows deliver, sum of thrust * dt, N*s (rows while t < Bt: more than I when
    #: Bt is not a whole number of steps)
    delivered_impulse_ns: float


def web_numerical_rows_needed(p: Inputs, margin_s: float = 1.0) -> int:
    """Rows Figure 31's table needs: to the first negative speed, plus ``margin_s``."""
    def first_negative(rows):
        neg = np.flatnonzero(web_numerical(p, rows).speed_mps < 0)
        return int(neg[0]) if neg.size else -1
    return rows_to_apogee(first_negative, p.dt_s, margin_s, first_rows_to_try(p))


def web_numerical(p: Inputs, rows: int | None = None) -> WebNumericalResult:
    """Method 4, Figure 31: mass falling during the burn, density falling with altitude.

    Row n at t = n*dt: M = max(mo - (mp/Bt)*t, mo - mp); thrust = I/Bt while t < Bt;
    rho = rho0*exp(-Y(n-1)/H); Fd = 1/2*Cd*rho*A*V(n-1)*|V(n-1)|; F = thrust - M*g - Fd;
    a = F/M; V(n) = V(n-1) + a*dt; Y(n) = Y(n-1) + V(n)*dt + 1/2*a*dt^2, with V(-1) = Y(-1) = 0.
    """
    if rows is None:
        rows = web_numerical_rows_needed(p)
    t = np.arange(rows) * p.dt_s
    m0 = p.launch_mass_kg
    dec = p.propellant_mass_kg / p.burn_time_s
    mass = np.maximum(m0 - dec * t, p.burnout_mass_kg)
    on = thrust_on(t, p.burn_time_s, p.dt_s, "before")
    thrust = np.where(on, p.thrust_n, 0.0)
    half_cd_a = 0.5 * p.drag_coefficient * p.area_m2
    g, dt = p.g_mps2, p.dt_s
    drag = np.zeros(rows)
    net = np.zeros(rows)
    acc = np.zeros(rows)
    v = np.zeros(rows)
    y = np.zeros(rows)
    rho = np.zeros(rows)
    vp = yp = 0.0
    ms = mass.tolist()
    thr = thrust.tolist()
    for i in range(rows):
        r = p.air_density_kgm3 * math.exp(-yp / p.density_scale_height_m)
        d = half_cd_a * r * vp * abs(vp)
        f = thr[i] - ms[i] * g - d
        a = f / ms[i]
        vn = vp + a * dt
        yn = yp + vn * dt + 0.5 * a * dt * dt
        rho[i], drag[i], net[i], acc[i], v[i], y[i] = r, d, f, a, vn, yn
        vp, yp = vn, yn
    top = int(np.argmax(y))
    return WebNumericalResult(t, drag, thrust, net, mass, acc, v, y, rho, dec,
                              float(y[top]), float(t[top]), float(v.max()),
                              float(thrust.sum() * dt))


# --------------------------------------------------------------------------------------------
# Method 5 (ours): the numerical method's physics integrated to convergence


@dataclass(frozen=True)
class ConvergedResult:
    """The apogee of the continuous problem behind the numerical sheet."""

    apogee_m: float
    apogee_time_s: float
    burnout_velocity_mps: float
    step_s: float           #: the RK4 step the answer converged at
    change_m: float         #: apogee change at the last halving


def _rk4_phase(v: float, h: float, duration: float, steps: int, thrust: float, m: float,
               k: float, g: float, mass_rate_kgps: float = 0.0) -> tuple[float, float]:
    """RK4 over ``duration`` s from speed v and height h: thrust constant, mass
    m - mass_rate_kgps * (time since the phase began)."""
    dt = duration / steps

    def acc(tau: float, vv: float) -> float:
        mass = m - mass_rate_kgps * tau
        return (thrust - mass * g - k * vv * abs(vv)) / mass

    for i in range(steps):
        tau = i * dt
        k1v = acc(tau, v); k1h = v
        k2v = acc(tau + 0.5 * dt, v + 0.5 * dt * k1v); k2h = v + 0.5 * dt * k1v
        k3v = acc(tau + 0.5 * dt, v + 0.5 * dt * k2v); k3h = v + 0.5 * dt * k2v
        k4v = acc(tau + dt, v + dt * k3v); k4h = v + dt * k3v
        v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        h += dt / 6 * (k1h + 2 * k2h + 2 * k3h + k4h)
    return v, h


#: The mass models of :func:`converged`: the sheet's, and the propellant burned as it is.
MASS_MODELS = {
    "burnout": "propellant kept until burnout (the sheet's mass model: mo, then mo - mp)",
    "impulse": "propellant burned with the impulse delivered (mo - mp t/Bt at constant "
               "thrust)",
}


def converged(p: Inputs, tolerance_m: float = 1e-3, mass: str = "burnout") -> ConvergedResult:
    """RK4 of dV/dt = (T - m g - k V|V|)/m, dH/dt = V for the numerical sheet's inputs.

    Thrust T on [0, Bt], none after; mass by ``mass`` (:data:`MASS_MODELS`): "burnout", the
    sheet's physics, mo on [0, Bt] and mb after; "impulse", the same inputs with the
    propellant burned in proportion to the impulse delivered, mo - mp t/Bt on [0, Bt]. The
    burn is integrated in equal steps that end exactly at Bt; the coast is integrated to the
    time of zero speed, which the constant-mass coast gives in closed form,
    tc = sqrt(mb/(g k)) * atan(vb*sqrt(k/(g mb))). The step is halved until the apogee moves
    by less than ``tolerance_m``.
    """
    if mass not in MASS_MODELS:
        raise ValueError(f"unknown mass model {mass!r}")
    k = p.drag_constant_kg_per_m
    g = p.g_mps2
    mb = p.burnout_mass_kg
    rate = p.propellant_mass_kg / p.burn_time_s if mass == "impulse" else 0.0
    steps = 16
    previous = None
    while True:
        vb, hb = _rk4_phase(0.0, 0.0, p.burn_time_s, steps, p.thrust_n, p.launch_mass_kg, k, g,
                            rate)
        tc = math.sqrt(mb / (g * k)) * math.atan(vb * math.sqrt(k / (g * mb))) if k > 0 \
            else vb / g
        coast_steps = max(1, int(math.ceil(steps * tc / p.burn_time_s)))
        _, top = _rk4_phase(vb, hb, tc, coast_steps, 0.0, mb, k, g)
        if previous is not None and abs(top - previous) < tolerance_m:
            return ConvergedResult(top, p.burn_time_s + tc, vb, p.burn_time_s / steps,
                                   abs(top - previous))
        previous = top
        steps *= 2
        if steps > 1 << 20:
            raise NoSolution("the converged solution did not converge")
