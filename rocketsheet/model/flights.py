"""The model held against the 27 flights of Table 1.

For every launch with a launch mass and a thrust time, the model predicts the apogee, the
maximum speed and the time to apogee from that launch's own mass and thrust time; the other
inputs are the rocket's (Figure 23 by default: impulse 17 N*s, propellant 0.021 kg, diameter
0.051 m, rho 1.22 kg/m^3, g 9.81 m/s^2). Residual = predicted - measured.

Models:

* ``numerical`` (default): the physics of the paper's numerical method (constant thrust I/Bt,
  mass mo while burning and mb = mo - mp after, drag k V^2) solved exactly. For that physics
  the Fehskens-Malewicki closed form with thrusting mass m = mo is the exact solution (it is
  what the numerical sheet converges to as dt -> 0; a test checks it against the converged
  RK4 of :func:`rocketsheet.model.solver.converged`).
* ``fm``: the appendix's Fehskens-Malewicki equations, thrusting mass m = mo - mp/2.
* a thrust curve (``motor``): the curve stretched in time to the launch's thrust time, its
  impulse kept, integrated to convergence (:func:`rocketsheet.model.curve.curve_flights`).

The closed form, with F = I/Bt, k = 1/2 rho Cd A, m = mo - f*mp (f = 0 or 1/2), mb = mo - mp:
q = sqrt(k (F - m g)); vb = sqrt((F - m g)/k) tanh(Bt q/m); yb = m/k ln cosh(Bt q/m);
yc = mb/(2k) ln(1 + k vb^2/(mb g)); tc = sqrt(mb/(g k)) atan(vb sqrt(k/(g mb)));
apogee = yb + yc, time to apogee = Bt + tc, max speed = vb.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import NoSolution
from .curve import curve_flights
from .fieldlog import Launch, field_log_stats, read_field_log
from .motors import Motor
from .params import Inputs

MODELS = {"numerical": 0.0, "fm": 0.5}  #: model -> share f of the propellant counted burned
#: The paper's drag coefficients: 0.77 for the body alone, 0.95 with 25 % for the launch lug.
CD_RANGE = (0.77, 0.95)
#: SD of the D12's impulse, N*s: the spread the paper measured (16.84 +/- 0.53 N*s).
IMPULSE_SD_NS = 0.53
#: Cd interval of the fit's coarse scan, and its step.
FIT_SCAN = (0.05, 5.0, 0.05)
FIT_TOLERANCE = 1e-8      #: golden-section bracket width at which the fit stops (below it
#: the RMS is flat to double precision)


@dataclass(frozen=True)
class FlightModel:
    """What predicts a flight: the rocket's inputs, the model and optionally a curve."""

    inputs: Inputs
    model: str = "numerical"
    motor: Motor | None = None
    #: RK4 steps per curve segment; None doubles them until every apogee moves < 1e-6 m
    curve_steps: int | None = None

    def with_converged_steps(self, field: "FieldFlights", cds=(FIT_SCAN[0], FIT_SCAN[1])):
        """This model with ``curve_steps`` fixed at what converges the field's flights at the
        given Cd values (a fit calls the model many times)."""
        if self.motor is None:
            return self
        p = self.inputs
        k = 0.5 * p.air_density_kgm3 * np.asarray(cds, dtype=float)[:, None] * p.area_m2
        _, steps = _converged_curve(self.motor, field.launch_mass_kg[None, :], k, p.g_mps2,
                                    field.thrust_time_s[None, :], 1.0)
        return replace(self, curve_steps=steps)

    def describe(self) -> str:
        p = self.inputs
        rocket = (f"diameter {p.diameter_m:g} m, rho {p.air_density_kgm3:g} kg/m^3, "
                  f"g {p.g_mps2:g} m/s^2")
        if self.motor is not None:
            return (f"thrust curve {self.motor.maker} {self.motor.name} "
                    f"({self.motor.total_impulse_ns:.3f} N*s, stretched to each thrust time), "
                    f"propellant {self.motor.propellant_mass_kg:g} kg burned with the impulse, "
                    f"RK4 to convergence; {rocket}")
        what = ("numerical method physics, exact (closed form, mass mo while burning)"
                if self.model == "numerical" else
                "Fehskens-Malewicki appendix equations (mass mo - mp/2 while burning)")
        return (f"{what}; impulse {p.total_impulse_ns:g} N*s, propellant "
                f"{p.propellant_mass_kg:g} kg, {rocket}")

    @property
    def impulse_ns(self) -> float:
        return self.motor.total_impulse_ns if self.motor else self.inputs.total_impulse_ns

    def predict(self, launch_mass_kg, burn_time_s, cd, impulse_factor=1.0) -> dict:
        """Apogee (m), max speed (m/s) and time to apogee (s), arrays broadcast."""
        p = self.inputs
        k = 0.5 * p.air_density_kgm3 * np.asarray(cd, dtype=float) * p.area_m2
        if self.motor is not None:
            if self.curve_steps:
                r = curve_flights(self.motor, launch_mass_kg, k, self.motor.propellant_mass_kg,
                                  p.g_mps2, burn_time_s, impulse_factor, self.curve_steps)
            else:
                r, _ = _converged_curve(self.motor, launch_mass_kg, k, p.g_mps2, burn_time_s,
                                        impulse_factor)
            return {"apogee_m": r.apogee_m, "max_speed_mps": r.max_speed_mps,
                    "apogee_time_s": r.apogee_time_s}
        return closed_form(launch_mass_kg, burn_time_s, p.total_impulse_ns * impulse_factor,
                           p.propellant_mass_kg, k, p.g_mps2, MODELS[self.model])


def closed_form(mo, bt, impulse, mp, k, g, f) -> dict:
    """The closed form of the module docstring, vectorised (NumPy arrays broadcast)."""
    mo, bt, impulse, k = (np.asarray(x, dtype=float) for x in (mo, bt, impulse, k))
    thrust = impulse / bt
    m = mo - f * mp
    mb = mo - mp
    q = np.sqrt(k * (thrust - m * g))
    vb = np.sqrt((thrust - m * g) / k) * np.tanh(bt / m * q)
    yb = m / k * np.log(np.cosh(bt / m * q))
    yc = mb / (2 * k) * np.log(k * vb ** 2 / (mb * g) + 1)
    tc = np.sqrt(mb / (g * k)) * np.arctan(vb * np.sqrt(k / (g * mb)))
    return {"apogee_m": yb + yc, "max_speed_mps": vb, "apogee_time_s": bt + tc}


def _converged_curve(motor, mo, k, g, bt, factor, tolerance_m: float = 1e-6):
    steps, previous = 4, None
    while True:
        r = curve_flights(motor, mo, k, motor.propellant_mass_kg, g, bt, factor, steps)
        if previous is not None and np.nanmax(np.abs(r.apogee_m - previous)) < tolerance_m:
            return r, steps
        previous, steps = r.apogee_m, steps * 2
        if steps > 1 << 12:
            raise NoSolution("the thrust-curve flights did not converge")


# ----------------------------------------------------------------------------------------
# The flights of Table 1


@dataclass(frozen=True)
class FieldFlights:
    """The launches of Table 1 that have a launch mass and a thrust time."""

    launches: tuple[Launch, ...]
    launch_mass_kg: np.ndarray
    thrust_time_s: np.ndarray
    apogee_m: np.ndarray
    max_speed_mps: np.ndarray
    apogee_time_s: np.ndarray     #: thrust time + coast time; NaN where the coast is unknown


def field_flights(launches: list[Launch] | None = None) -> FieldFlights:
    launches = read_field_log() if launches is None else launches
    use = [ln for ln in launches if ln.values["launch_mass_kg"] is not None
           and ln.values["thrust_time_s"] is not None]

    def col(key):
        return np.array([math.nan if ln.values[key] is None else ln.values[key] for ln in use])
    return FieldFlights(tuple(use), col("launch_mass_kg"), col("thrust_time_s"),
                        col("apogee_m"), col("max_speed_mps"),
                        col("thrust_time_s") + col("coast_time_s"))


QUANTITIES = (("apogee_m", "apogee", "m"), ("max_speed_mps", "max speed", "m/s"),
              ("apogee_time_s", "time to apogee", "s"))


@dataclass(frozen=True)
class Statistics:
    """Residuals (predicted - measured) of one quantity, over the launches that measured it."""

    count: int
    mean_residual: float
    rms_residual: float
    sd_residual: float            #: sample SD of the residuals
    correlation: float            #: Pearson r of predicted and measured
    mean_measured: float
    mean_predicted: float


def statistics(predicted: np.ndarray, measured: np.ndarray) -> Statistics:
    ok = ~np.isnan(measured) & ~np.isnan(predicted)
    p, m = predicted[ok], measured[ok]
    r = p - m
    n = int(ok.sum())
    corr = float(np.corrcoef(p, m)[0, 1]) if n > 2 else math.nan
    return Statistics(n, float(r.mean()), float(np.sqrt(np.mean(r * r))),
                      float(r.std(ddof=1)) if n > 1 else math.nan, corr, float(m.mean()),
                      float(p.mean()))


@dataclass(frozen=True)
class Comparison:
    model: FlightModel
    cd: float
    field: FieldFlights
    predicted: dict               #: quantity -> array over the launches
    stats: dict                   #: quantity -> Statistics

    def residuals(self, key: str) -> np.ndarray:
        return self.predicted[key] - getattr(self.field, key)


def compare(model: FlightModel, cd: float, field: FieldFlights | None = None) -> Comparison:
    """Predicted beside measured for every usable launch, at drag coefficient ``cd``."""
    field = field_flights() if field is None else field
    pred = model.predict(field.launch_mass_kg, field.thrust_time_s, cd)
    stats = {key: statistics(pred[key], getattr(field, key)) for key, _, _ in QUANTITIES}
    return Comparison(model, float(cd), field, pred, stats)


@dataclass(frozen=True)
class CdFit:
    """The drag coefficient that minimises the RMS apogee residual."""

    cd: float
    uncertainty: float            #: 1-sigma, from the residual spread (linearised)
    rms_residual_m: float
    mean_residual_m: float
    correlation: float
    iterations: int               #: golden-section steps after the scan
    bracket_width: float          #: final bracket width in Cd
    cd_zero_mean: float           #: the Cd at which the mean residual is zero
    method: str


def _rms(model, field, cd) -> float:
    r = model.predict(field.launch_mass_kg, field.thrust_time_s, cd)["apogee_m"] - field.apogee_m
    return float(np.sqrt(np.mean(r * r)))


def fit_cd(model: FlightModel, field: FieldFlights | None = None) -> CdFit:
    """Scan Cd on FIT_SCAN, then golden-section search the best scan point's neighbours until
    the bracket is narrower than FIT_TOLERANCE. Uncertainty: s / sqrt(sum (d apogee_i/d Cd)^2),
    s = sqrt(sum r_i^2 / (n - 1)), the derivative by central differences (h = 1e-5)."""
    field = field_flights() if field is None else field
    model = model.with_converged_steps(field)
    lo, hi, step = FIT_SCAN
    grid = np.arange(lo, hi + step / 2, step)
    scan = model.predict(field.launch_mass_kg[None, :], field.thrust_time_s[None, :],
                         grid[:, None])["apogee_m"] - field.apogee_m[None, :]
    rms = np.sqrt(np.mean(scan * scan, axis=1))
    b = int(np.argmin(rms))
    a, c = grid[max(b - 1, 0)], grid[min(b + 1, len(grid) - 1)]
    ratio = (math.sqrt(5) - 1) / 2
    x1, x2 = c - ratio * (c - a), a + ratio * (c - a)
    f1, f2 = _rms(model, field, x1), _rms(model, field, x2)
    iterations = 0
    while c - a > FIT_TOLERANCE:
        iterations += 1
        if f1 < f2:
            c, x2, f2 = x2, x1, f1
            x1 = c - ratio * (c - a)
            f1 = _rms(model, field, x1)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + ratio * (c - a)
            f2 = _rms(model, field, x2)
    cd = (a + c) / 2
    at = compare(model, cd, field)
    r = at.residuals("apogee_m")
    n = r.size
    h = 1e-5
    up = model.predict(field.launch_mass_kg, field.thrust_time_s, cd + h)["apogee_m"]
    down = model.predict(field.launch_mass_kg, field.thrust_time_s, cd - h)["apogee_m"]
    slope = (up - down) / (2 * h)
    s = math.sqrt(float(np.sum(r * r)) / (n - 1))
    sigma = s / math.sqrt(float(np.sum(slope * slope)))
    st = at.stats["apogee_m"]
    method = (f"scan of Cd {lo:g}..{hi:g} in steps of {step:g}, then golden-section search "
              f"of the bracket around the best point to a width of {FIT_TOLERANCE:g}")
    return CdFit(float(cd), sigma, st.rms_residual, st.mean_residual, st.correlation, iterations,
                 float(c - a), cd_for_zero_mean(model, field), method)


def cd_for_zero_mean(model: FlightModel, field: FieldFlights) -> float:
    """The Cd at which the mean apogee residual is 0: the Illinois variant of regula falsi on
    FIT_SCAN's interval (the mean falls with Cd), to a Cd step below FIT_TOLERANCE."""
    def mean(cd):
        return float(np.mean(model.predict(field.launch_mass_kg, field.thrust_time_s,
                                           cd)["apogee_m"] - field.apogee_m))
    a, b = FIT_SCAN[0], FIT_SCAN[1]
    fa, fb = mean(a), mean(b)
    if fa < 0 or fb > 0:
        return math.nan
    side = 0
    for _ in range(100):
        c = (a * fb - b * fa) / (fb - fa)
        fc = mean(c)
        if fc == 0 or abs(b - a) < FIT_TOLERANCE:
            return c
        if fc > 0:
            step, a, fa = abs(c - a), c, fc
            if side == 1:
                fb /= 2
            side = 1
        else:
            step, b, fb = abs(c - b), c, fc
            if side == -1:
                fa /= 2
            side = -1
        if step < FIT_TOLERANCE:
            return c
    return c


# ----------------------------------------------------------------------------------------
# Monte Carlo


@dataclass(frozen=True)
class MonteCarlo:
    samples: int
    seed: int
    distributions: dict           #: input -> text stating its distribution
    mean_m: float
    sd_m: float
    p5_m: float
    p50_m: float
    p95_m: float
    measured_mean_m: float
    measured_sd_m: float
    below_measured_mean: float    #: share of predictions below the measured mean apogee
    apogee_m: np.ndarray          #: every predicted apogee, in draw order


def monte_carlo(model: FlightModel, samples: int, seed: int,
                cd_range: tuple[float, float] = CD_RANGE) -> MonteCarlo:
    """Predicted apogee distribution from inputs drawn with NumPy's default generator
    (PCG64) seeded with ``seed``, drawn in this order: launch mass, thrust time, impulse, Cd.

    Launch mass and thrust time: normal with the field log's mean and sample SD (clipped at
    mp + 0.01 kg and 0.2 s, many SD away); impulse: normal with mean the model's impulse and
    SD :data:`IMPULSE_SD_NS`; Cd: uniform on ``cd_range``.
    """
    stats = field_log_stats()
    sm, st, sa = stats["launch_mass_kg"], stats["thrust_time_s"], stats["apogee_m"]
    rng = np.random.default_rng(seed)
    mp = model.motor.propellant_mass_kg if model.motor else model.inputs.propellant_mass_kg
    mass = np.maximum(rng.normal(sm.mean, sm.stdev, samples), mp + 0.01)
    bt = np.maximum(rng.normal(st.mean, st.stdev, samples), 0.2)
    i0 = model.impulse_ns
    factor = np.maximum(rng.normal(i0, IMPULSE_SD_NS, samples), 0.1 * i0) / i0
    lo, hi = cd_range
    cd = rng.uniform(lo, hi, samples)
    apogee = model.predict(mass, bt, cd, factor)["apogee_m"]
    dist = {
        "launch_mass_kg": f"normal, mean {sm.mean:.6g}, SD {sm.stdev:.6g} (Table 1, "
                          f"{sm.count} launches)",
        "thrust_time_s": f"normal, mean {st.mean:.6g}, SD {st.stdev:.6g} (Table 1, "
                         f"{st.count} launches)",
        "impulse_ns": f"normal, mean {i0:.6g}, SD {IMPULSE_SD_NS:g} (the paper's measured "
                      "spread of the D12's impulse)",
        "drag_coefficient": f"uniform on [{lo:g}, {hi:g}]",
    }
    p5, p50, p95 = np.percentile(apogee, [5, 50, 95])
    return MonteCarlo(samples, seed, dist, float(apogee.mean()), float(apogee.std(ddof=1)),
                      float(p5), float(p50), float(p95), sa.mean, sa.stdev,
                      float(np.mean(apogee < sa.mean)), apogee)


def run(model: FlightModel, cd: float | None = None, fit: bool = False,
        samples: int | None = None, seed: int = 1,
        cd_range: tuple[float, float] = CD_RANGE) -> tuple[Comparison, CdFit | None,
                                                            MonteCarlo | None]:
    """What `rocketsheet flights` prints: the comparison at ``cd`` (the rocket's Cd by
    default, the fitted one with ``fit``), the fit, and a Monte Carlo run of ``samples``."""
    field = field_flights()
    result = fit_cd(model, field) if fit else None
    if result is not None:
        cd = result.cd
    elif cd is None:
        cd = model.inputs.drag_coefficient
    mc = monte_carlo(model, samples, seed, cd_range) if samples else None
    return compare(model, cd, field), result, mc
