"""The numerical scheme of Figures 23-26 with its stated variants and its usual mistakes.

:func:`numerical_variant` flies the scheme of :func:`rocketsheet.model.solver.numerical` row by
row with one or more switches; with none it is that scheme, operation for operation (the same
floats). A **variant** is a scheme a team may state and follow (judged on its own numbers):

* ``mass="linear"``: the propellant burns in proportion to time during the burn,
  m(n) = mo - mp t(n)/Bt while the engine burns, mb after;
* ``integrator="euler"``: explicit Euler, every force of row n from row n's speed, and
  V(n+1) = V(n) + a(n) dt, H(n+1) = H(n) + V(n) dt;
* ``integrator="euler_new_height"``: that explicit Euler for the speed, the height from the
  new speed, H(n+1) = H(n) + V(n+1) dt (as the reference scheme's height);
* ``integrator="explicit"``: the height from the previous row's speed (a paper team's sheet);
* ``integrator="trapezoid"``: the height from the mean of the two rows' speeds,
  H(n) = H(n-1) + (V(n-1) + V(n))/2 dt (the trapezoid rule);
* the thrust cut-off "before" (t < Bt), through ``Inputs.thrust_cutoff``;
* ``coast_dt``: two time steps, dt while the engine burns and ``coast_dt`` after: each row
  steps by dt from a time before the burn time, by ``coast_dt`` from one at or after it, and V
  and H use the row's own step, t(n) - t(n-1);
* ``thrust="averaged"``: each row's thrust averaged over its step, T times the share of
  (t(n-1), t(n)] before Bt: the rows deliver the whole impulse, the last burning row a part
  of it (a row of T x 0.2 at Bt = 2.16 s, dt = 0.05 s); the mass is mo while a row's thrust
  is above zero (``"averaged_time"``: while t <= Bt);
* ``drag_opposes_motion``: the drag written -k V|V|, against the motion after apogee too (the
  paper's -k V^2 points down in every row); the same rows until the speed turns negative.

The other switches are **mistakes** the diagnosis names by what they predict: ``drag_sign``
(+1: drag pushes up, 0: left out), ``drag_power`` 1 (drag proportional to V), ``mass``
"never" (not reduced at burnout) or "fig22" (mo - mp/2 after burnout), ``burn_weight`` False
(gravity left out during the burn), ``launch_weight`` True (the weight of the launch mass in
every row), ``burnout_weight`` True (of the burnout mass in every row), ``gravity_added`` (g
entered as negative and still subtracted), ``coast_gravity_added`` (the weight's sign
reversed in the coast rows only: +m g after burnout).

NumPy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .params import Inputs
from .solver import NumericalResult, thrust_on, time_tolerance_s


@dataclass(frozen=True)
class Scheme:
    """One way of flying the table: a stated variant (or the reference) and any mistakes."""

    mass: str = "step"             #: "step" (mo, then mb), "linear", "never", "fig22"
    #: "semi-implicit", "explicit", "euler", "euler_new_height", "trapezoid"
    integrator: str = "semi-implicit"
    drag_sign: float = -1.0
    drag_power: int = 2
    burn_weight: bool = True
    launch_weight: bool = False
    burnout_weight: bool = False
    coast_dt: float | None = None
    #: with ``coast_dt``: "time" (the row after one before the burn time steps by dt) or
    #: "rows" (a burn table's rows step by dt while the next row still burns, a coast
    #: table's by coast_dt from the last burning row)
    coast_switch: str = "time"
    gravity_added: bool = False
    #: a mistake: +m g in the coast rows (gravity pushes up after burnout)
    coast_gravity_added: bool = False
    #: the drag -k V|V| (opposes the motion) instead of -k V^2 (always down)
    drag_opposes_motion: bool = False
    #: a mistake: the acceleration divides by the burnout mass ("burnout") or the launch mass
    #: ("launch") in every row
    divide_mass: str = "row"
    #: "step" (T while the engine burns, by the cut-off rule), "nearest" (T while the step
    #: number is at most ROUND(Bt / dt): the burn rounded to whole steps), "averaged" (each row's
    #: thrust averaged over its step: T times the share of (t(n-1), t(n)] before Bt; mo
    #: while a row's thrust is above zero) or "averaged_time" (the same thrust, mo while
    #: t <= Bt)
    thrust: str = "step"


REFERENCE = Scheme()


def numerical_variant(p: Inputs, rows: int, scheme: Scheme = REFERENCE) -> NumericalResult:
    """The table of ``rows`` rows flown with ``scheme`` (columns as solver.numerical's)."""
    n = np.arange(rows)
    t = n * p.dt_s
    if scheme.coast_dt is not None:
        t = _coast_times(p, rows, scheme.coast_dt, scheme.coast_switch)
    on = thrust_on(t, p.burn_time_s, p.dt_s, p.thrust_cutoff)
    if scheme.thrust == "nearest":     # step n while n <= ROUND(Bt / dt), Excel's rounding
        on = n <= math.floor(p.burn_time_s / p.dt_s + 0.5)
    thrust = np.where(on, p.thrust_n, 0.0)
    if scheme.thrust in ("averaged", "averaged_time"):
        thrust, burning = _averaged_thrust(p, t)
        on = burning if scheme.thrust == "averaged" else on
    m0, mb = p.launch_mass_kg, p.burnout_mass_kg
    if scheme.mass == "never":
        mass = np.full(rows, m0)

    elif scheme.mass == "fig22":
        mass = np.where(on, m0, m0 - p.propellant_mass_kg / 2)
    elif scheme.mass == "linear":
        mass = np.where(on, m0 - p.propellant_mass_kg * t / p.burn_time_s, mb)
    else:
        mass = np.where(on, m0, mb)
    k = p.drag_constant_kg_per_m
    g = -p.g_mps2 if scheme.gravity_added else p.g_mps2
    dt = p.dt_s
    thr, ms = thrust.tolist(), mass.tolist()
    div = [mb] * rows if scheme.divide_mass == "burnout" else \
        [m0] * rows if scheme.divide_mass == "launch" else ms
    wms = [m0] * rows if scheme.launch_weight else [mb] * rows if scheme.burnout_weight else ms
    drag, net, acc, v, h = (np.zeros(rows) for _ in range(5))
    sign, power = scheme.drag_sign, scheme.drag_power
    opp = scheme.drag_opposes_motion      # -k V|V| against the motion, not -k V^2 down
    coast_up = scheme.coast_gravity_added
    if scheme.integrator in ("euler", "euler_new_height"):
        new_height = scheme.integrator == "euler_new_height"
        vp = hp = 0.0
        for i in range(rows):
            d = (sign * k * vp * (abs(vp) if opp else vp) if power == 2 else
                 sign * k * (vp if opp else abs(vp))) if i or vp else 0.0
            w = wms[i] * (
                -g if coast_up and not on[i] else g)
            f = thr[i] - (w if scheme.burn_weight or not on[i] else 0.0) + d
            a = f / div[i]
            drag[i], net[i], acc[i], v[i], h[i] = d, f, a, vp, hp
            vn = vp + a * dt
            vp, hp = vn, hp + (vn if new_height else vp) * dt
    else:
        w0 = wms[0] * g
        net[0] = thr[0] - (w0 if scheme.burn_weight or not on[0] else 0.0)
        acc[0] = net[0] / div[0]
        vp = hp = 0.0
        explicit = scheme.integrator == "explicit"
        trapezoid = scheme.integrator == "trapezoid"
        for i in range(1, rows):
            d = sign * k * vp * (abs(vp) if opp else vp) if power == 2 else \
                sign * k * (vp if opp else abs(vp))
            w = wms[i] * (
                -g if coast_up and not on[i] else g)
            f = thr[i] - (w if scheme.burn_weight or not on[i] else 0.0) + d
            a = f / div[i]
            step = dt if scheme.coast_dt is None else t[i] - t[i - 1]
            vn = vp + a * step
            hn = hp + (vp + vn) / 2 * step if trapezoid else hp + (vp if explicit else vn) * step
            drag[i], net[i], acc[i], v[i], h[i] = d, f, a, vn, hn
            vp, hp = vn, hn
            if not math.isfinite(vn) or abs(vn) > 1e12:
                break
    return NumericalResult.from_table(t, on, thrust, drag, net, mass, acc, v, h, g)


def _averaged_thrust(p: Inputs, t: np.ndarray):
    """(thrust, N; burning) of each row with the thrust averaged over the row's step: T
    times the share of (t(n-1), t(n)] before the burn time, so the rows deliver the whole
    impulse and the last burning row a part of it (T (min(t, Bt) - min(t - dt, Bt)) / dt, or
    MIN(T, impulse left / dt)). Row 0 holds T, as the reference's does; a row burns while
    its thrust is above zero (a share under the time tolerance is none)."""
    tol = time_tolerance_s(p.dt_s)
    before = np.empty_like(t)
    before[0], before[1:] = t[0], t[:-1]
    share = np.clip((p.burn_time_s - before) / np.maximum(t - before, tol), 0.0, 1.0)
    share[(p.burn_time_s - before) <= tol] = 0.0
    share[(t - p.burn_time_s) <= tol] = 1.0
    share[0] = 1.0 if p.burn_time_s > tol else 0.0
    thrust = p.thrust_n * share
    return thrust, thrust > 0


def _coast_times(p: Inputs, rows: int, coast_dt: float, switch: str = "time") -> np.ndarray:
    """Times of a table that steps by dt from a time before the burn time and by
    ``coast_dt`` from one at or after it (t(n) = t(n-1) + IF(t(n-1) < Bt, dt, dt_coast));
    ``switch="rows"``: by dt while the row it reaches still burns (the thrust's cut-off
    rule), by ``coast_dt`` after the last burning row."""
    out = [0.0] * rows
    tol = time_tolerance_s(p.dt_s)
    for i in range(1, rows):
        if switch == "rows":
            burning = bool(thrust_on(np.array([out[i - 1] + p.dt_s]), p.burn_time_s, p.dt_s,
                                     p.thrust_cutoff)[0])
        else:
            burning = out[i - 1] < p.burn_time_s - tol
        out[i] = out[i - 1] + (p.dt_s if burning else coast_dt)
    return np.array(out)


def rows_needed(p: Inputs, scheme: Scheme = REFERENCE, margin_s: float = 1.0,
                limit: int = 200_000) -> int:
    """Rows to the first negative speed of ``scheme`` plus ``margin_s`` (at most ``limit``)."""
    rows = max(64, int((p.burn_time_s + 30.0) / p.dt_s) // 4)
    while True:
        r = numerical_variant(p, min(rows, limit), scheme)
        if r.first_negative_row >= 0:
            return r.first_negative_row + 1 + int(math.ceil(margin_s / p.dt_s))
        if rows >= limit:
            return limit
        rows *= 4


@dataclass(frozen=True)
class WebScheme:
    """Figure 31's scheme, a stated variant of it, or a mistake in it."""

    #: "varying" (rho0 exp(-y/H), the height before), "constant", or "rising" (rho0 exp(+y/H):
    #: the exponent's sign reversed, a mistake)
    density: str = "varying"
    mass_floor: bool = True       #: the mass stops falling at mo - mp (False: a mistake)
    #: the mass falls during the burn (False: the launch mass in every row, a mistake)
    mass_falls: bool = True
    #: the factor of the altitude step's a dt^2 term: Figure 31's 1/2; 0 (y + v dt), 1
    #: (a dt^2, without its 1/2) and -1/2 (the term subtracted) are mistakes
    dt2_factor: float = 0.5
    #: the mass decrement: "per" (mp / burn time, kg/s), "times" (mp x burn time, a mistake)
    #: or "row" (mp / burn time times the row's number, not its time: a mistake)
    decrement: str = "per"
    #: the power of dt in the altitude step's a dt^2 term (1: 1/2 a dt, a mistake)
    dt2_power: int = 2
    #: what the altitude step's 1/2 a dt^2 term multiplies: the row's acceleration "a", or
    #: "g" (1/2 g dt^2, a mistake)
    dt2_term: str = "a"
    #: the mass as MIN(mo - decrement t, mo - mp): the burnout mass from the first row, then
    #: falling on (True: a mistake, MIN written for MAX)
    mass_min: bool = False


WEB_REFERENCE = WebScheme()


def web_variant(p: Inputs, rows: int, scheme: WebScheme = WEB_REFERENCE):
    """Figure 31's table (solver.web_numerical's columns) flown with ``scheme``."""
    from .solver import WebNumericalResult
    t = np.arange(rows) * p.dt_s
    m0 = p.launch_mass_kg
    dec = p.propellant_mass_kg * p.burn_time_s if scheme.decrement == "times" else \
        p.propellant_mass_kg / p.burn_time_s
    clock = np.arange(rows, dtype=float) if scheme.decrement == "row" else t
    mass = np.maximum(m0 - dec * clock, p.burnout_mass_kg) if scheme.mass_floor else \
        m0 - dec * clock
    if scheme.mass_min:
        mass = np.minimum(m0 - dec * clock, p.burnout_mass_kg)
    if not scheme.mass_falls:
        mass = np.full(rows, m0)
    on = thrust_on(t, p.burn_time_s, p.dt_s, "before")
    thrust = np.where(on, p.thrust_n, 0.0)
    half_cd_a = 0.5 * p.drag_coefficient * p.area_m2
    g, dt = p.g_mps2, p.dt_s
    drag, net, acc, v, y, rho = (np.zeros(rows) for _ in range(6))
    vp = yp = 0.0
    ms = mass.tolist()
    thr = thrust.tolist()
    constant = scheme.density == "constant"
    sign = 1.0 if scheme.density == "rising" else -1.0
    for i in range(rows):
        r = p.air_density_kgm3 if constant else \
            p.air_density_kgm3 * math.exp(sign * yp / p.density_scale_height_m)
        d = half_cd_a * r * vp * abs(vp)
        f = thr[i] - ms[i] * g - d
        a = f / ms[i] if ms[i] else math.inf
        vn = vp + a * dt
        at = g if scheme.dt2_term == "g" else a
        yn = yp + vn * dt + (scheme.dt2_factor * at * dt * (dt if scheme.dt2_power == 2 else 1.0)
                             if scheme.dt2_factor else 0.0)
        rho[i], drag[i], net[i], acc[i], v[i], y[i] = r, d, f, a, vn, yn
        vp, yp = vn, yn
        if not math.isfinite(vn) or abs(vn) > 1e12:
            break
    top = int(np.argmax(y))
    return WebNumericalResult(t, drag, thrust, net, mass, acc, v, y, rho, dec,
                              float(y[top]), float(t[top]), float(v.max()),
                              float(thrust.sum() * dt))
