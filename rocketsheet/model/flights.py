"""The model held against the 27 flights of Table 1.

For every launch with a launch mass and a thrust time, the model predicts the apogee, the
maximum speed and the time to apogee from that launch's own mass and thrust time; the other
inputs are the rocket's (Figure 23 by default: impulse 17 N*s, propellant 0.021 kg, diameter
0.051 m, rho 1.22 kg/m^3, g 9.81 m/s^2). Residual = predicted - measured. The statistics (and
the fits of :mod:`rocketsheet.model.fits`) use the launches not excluded: Table 1 marks three
flights with letters it does not explain (launch 7 "82 C", 12 "11.9 P", 15 "91 S"), and
launch 22 repeats launch 3 in every value but one (:func:`likely_duplicates`).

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

from ..errors import NoSolution, UnknownLaunch
from .curve import curve_flights
from .fieldlog import COLUMNS, Launch, field_log_stats, read_field_log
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
    used: np.ndarray              #: bool: the launches the statistics and the fits use
    notes: tuple[str, ...]        #: per launch: Table 1's flags, a likely duplicate ("" if none)

    @property
    def sequences(self) -> list[int]:
        return [ln.sequence for ln in self.launches]

    @property
    def excluded(self) -> list[int]:
        return [ln.sequence for ln, u in zip(self.launches, self.used) if not u]


#: Flags of Table 1 that are not letters of a note ("?" unknown, "n/a" not available).
_NOT_NOTES = ("", "?", "n/a")


def table1_flags(launch: Launch) -> list[str]:
    """Table 1's letters after a value (C, S, P; the paper does not say what they mean), as
    "apogee 82 C"."""
    out = []
    for key, label, _unit in COLUMNS:
        flag = launch.flags.get(key, "")
        if flag not in _NOT_NOTES:
            v = launch.values[key]
            out.append(f"{label.lower()} {'' if v is None else f'{v:g} '}{flag}")
    return out


def likely_duplicates(launches: list[Launch]) -> dict[int, int]:
    """Launch -> the earlier launch it repeats: the same rocket ID and every value of Table 1
    equal but at most one (a row typed twice, or a rocket flown twice to identical figures)."""
    out: dict[int, int] = {}
    for i, a in enumerate(launches):
        for b in launches[:i]:
            if a.rocket_id != b.rocket_id or b.sequence in out:
                continue
            differ = sum(a.values[k] != b.values[k] for k in a.values)
            if differ <= 1:
                out[a.sequence] = b.sequence
                break
    return out


def flagged_launches(launches: list[Launch] | None = None) -> list[int]:
    """The launches Table 1 marks with a letter (``flights --exclude-flagged``)."""
    launches = read_field_log() if launches is None else launches
    return [ln.sequence for ln in launches if table1_flags(ln)]


def _notes(launches: list[Launch]) -> dict[int, str]:
    dup = likely_duplicates(launches)
    copies = {v: k for k, v in dup.items()}
    out = {}
    for ln in launches:
        parts = [f"Table 1: {f}" for f in table1_flags(ln)]
        if ln.sequence in dup:
            parts.append(f"repeats launch {dup[ln.sequence]} (all but one value): a likely "
                         "duplicate")
        if ln.sequence in copies:
            parts.append(f"launch {copies[ln.sequence]} repeats it")
        out[ln.sequence] = "; ".join(parts)
    return out


def field_flights(launches: list[Launch] | None = None, exclude=(),
                  exclude_flagged: bool = False) -> FieldFlights:
    """Table 1's launches with a mass and a thrust time; the statistics and fits leave out the
    launches in ``exclude`` and, with ``exclude_flagged``, those Table 1 marks with a letter.
    A launch to exclude that Table 1 does not have, or that has no mass or thrust time,
    raises UnknownLaunch."""
    launches = read_field_log() if launches is None else launches
    use = [ln for ln in launches if ln.values["launch_mass_kg"] is not None
           and ln.values["thrust_time_s"] is not None]
    known = {ln.sequence for ln in launches}
    usable = {ln.sequence for ln in use}
    for n in exclude:
        if n not in known:
            raise UnknownLaunch(f"launch {n} is not in Table 1 (launches {min(known)}-"
                                f"{max(known)})")
        if n not in usable:
            raise UnknownLaunch(f"launch {n} has no launch mass or thrust time: the model "
                                "never uses it")
    out = set(exclude) | (set(flagged_launches(launches)) if exclude_flagged else set())
    notes = _notes(launches)

    def col(key):
        return np.array([math.nan if ln.values[key] is None else ln.values[key] for ln in use])
    return FieldFlights(tuple(use), col("launch_mass_kg"), col("thrust_time_s"),
                        col("apogee_m"), col("max_speed_mps"),
                        col("thrust_time_s") + col("coast_time_s"),
                        np.array([ln.sequence not in out for ln in use]),
                        tuple(notes[ln.sequence] for ln in use))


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
    stats: dict                   #: quantity -> Statistics, over the launches used
    impulse_factor: float = 1.0   #: the impulse flown, as a share of the model's

    @property
    def impulse_ns(self) -> float:
        return self.model.impulse_ns * self.impulse_factor

    def residuals(self, key: str) -> np.ndarray:
        return self.predicted[key] - getattr(self.field, key)


def compare(model: FlightModel, cd: float, field: FieldFlights | None = None,
            impulse_factor: float = 1.0) -> Comparison:
    """Predicted beside measured for every launch, at drag coefficient ``cd`` and the model's
    impulse times ``impulse_factor``; the statistics over the launches used."""
    field = field_flights() if field is None else field
    pred = model.predict(field.launch_mass_kg, field.thrust_time_s, cd, impulse_factor)
    u = field.used
    stats = {key: statistics(pred[key][u], getattr(field, key)[u]) for key, _, _ in QUANTITIES}
    return Comparison(model, float(cd), field, pred, stats, float(impulse_factor))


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
