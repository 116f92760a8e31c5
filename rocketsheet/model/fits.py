"""Fitting the model to Table 1's flights, and how well a fit predicts a flight it has not seen.

A fit chooses one number to minimise the RMS apogee residual over the launches used: the drag
coefficient (the model's impulse kept), or the impulse (the Cd given kept). The two are two
readings of the same shortfall; neither is a measurement of the rocket (:data:`MEANING`).

**Leave-one-out cross-validation.** For each launch used, the same fit on the other launches,
and its residual on the launch left out. The RMS of those residuals is the error to expect on a
launch the fit has not seen; the in-sample RMS, over the launches the fit was made on, is
smaller by construction. Beside the refits, the linearised leave-one-out the Flights sheet
computes: from the fit x, one Gauss-Newton step without the launch, dx = -SUM'(r A')/SUM'(A'^2)
(SUM' over the other launches, A' = d apogee/dx by central differences of step
:data:`LINEARISED_STEP`), and the launch's residual predicted linearly, r + A' dx. At the
minimum that residual is r/(1 - h), h = A'^2/SUM(A'^2): the PRESS residual, exact for a model
linear in x; on Table 1's flights its RMS is within 1e-4 m of the refits'.

**The residual study.** For each input a launch brings (its launch mass and its thrust time):
the measured apogee's least-squares slope on that input, the model's own sensitivity to it,
and the fit's RMS with that input held at the mean of the launches used: where holding it
lowers the RMS, taking each launch's own value makes the fit worse.

Every fit is one vectorised search, run for many sets of launches at once (the full fit and
every leave-one-out fit together): a scan of the parameter, then a golden-section search of the
bracket around the best scan point until it is narrower than FIT_TOLERANCE.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .flights import (CD_RANGE, FIT_SCAN, FIT_TOLERANCE, Comparison, FieldFlights, FlightModel,
                      MonteCarlo, compare, field_flights, monte_carlo)

#: The impulse fit's scan, as a share of the model's impulse: (first, last, step).
IMPULSE_SCAN = (0.5, 2.0, 0.01)
#: Step of the central differences for an uncertainty, in the fitted parameter's units.
DERIVATIVE_STEP = 1e-5
#: Relative step of the central differences of the model's sensitivity to an input.
INPUT_STEP = 1e-4
#: Step of the central differences of the linearised leave-one-out (Cd; impulse, N*s): the
#: Flights sheet's.
LINEARISED_STEP = {"cd": 1e-4, "impulse": 1e-3}

#: What a fitted value means, said wherever one is reported (CLI, JSON, the Flights sheet).
MEANING = {
    "cd": ("an effective drag coefficient, not the rocket's: it absorbs all the model leaves "
           "out (the engines' impulse shortfall, launch-rod friction, weathercocking, the "
           "altimeter's bias). A finned model rocket's Cd is 0.4-0.8, and a flat disk's about "
           "1.2: a fitted Cd above that is not a drag coefficient of this rocket."),
    "impulse": ("the same flights read the other way: the rocket's Cd kept, and the impulse "
                "the engines would have had to deliver. The data cannot tell the two readings "
                "apart."),
    "loo": ("leave-one-out: each launch used is predicted by the fit to the others; the RMS "
            "of those residuals is the error to expect on a launch the fit has not seen."),
}


@dataclass(frozen=True)
class LeftOut:
    """One leave-one-out fit: the parameter fitted without a launch, and that launch's
    residual under it."""

    launch: int
    value: float                  #: the fitted parameter (Cd, or impulse N*s) without it
    predicted_apogee_m: float
    residual_m: float             #: predicted - measured
    linearised_value: float = math.nan       #: one Gauss-Newton step from the fit, without it
    linearised_residual_m: float = math.nan  #: its residual predicted linearly, r + A' dx


@dataclass(frozen=True)
class CdFit:
    """The drag coefficient that minimises the RMS apogee residual, the impulse kept."""

    cd: float
    uncertainty: float            #: 1-sigma, from the residual spread (linearised)
    rms_residual_m: float         #: in sample: over the launches the fit was made on
    mean_residual_m: float
    correlation: float
    iterations: int               #: golden-section steps after the scan
    bracket_width: float          #: final bracket width in Cd
    cd_zero_mean: float           #: the Cd at which the mean residual is zero
    method: str
    impulse_ns: float             #: the impulse the fit keeps, N*s
    launches_used: int
    loo_rms_residual_m: float     #: leave-one-out RMS residual, the refits'
    linearised_loo_rms_residual_m: float  #: the linearised leave-one-out's
    left_out: tuple[LeftOut, ...] = ()


@dataclass(frozen=True)
class ImpulseFit:
    """The impulse that minimises the RMS apogee residual, the Cd kept."""

    impulse_ns: float
    uncertainty_ns: float         #: 1-sigma, as for the Cd
    cd: float                     #: the Cd the fit keeps
    rms_residual_m: float
    mean_residual_m: float
    correlation: float
    iterations: int
    bracket_width_ns: float
    method: str
    launches_used: int
    loo_rms_residual_m: float
    linearised_loo_rms_residual_m: float
    left_out: tuple[LeftOut, ...] = ()


@dataclass(frozen=True)
class InputEffect:
    """What one input of a launch does to the fit."""

    key: str                      #: launch_mass_kg or thrust_time_s
    label: str
    unit: str
    measured_slope: float         #: measured apogee per unit of the input, least squares, m/unit
    model_slope: float            #: the model's d(apogee)/d(input) at the mean launch, m/unit
    rms_own_m: float              #: the Cd fit's RMS, each launch's own value
    rms_held_m: float             #: the RMS with the input held at the mean, Cd refitted
    cd_held: float                #: that refitted Cd
    improves: bool                #: each launch's own value lowers the RMS


def search(predict, measured: np.ndarray, weights: np.ndarray, scan: tuple[float, float, float],
           tolerance: float = FIT_TOLERANCE) -> tuple[np.ndarray, int, np.ndarray]:
    """For each row p of ``weights`` (P x n, 0 or 1), the x minimising
    sum_j w_pj (predict(x)_j - measured_j)^2. ``predict`` maps x of shape (k,) to apogees of
    shape (k, n). A scan on ``scan`` (first, last, step), then golden-section search of the
    bracket around each problem's best point until every bracket is narrower than
    ``tolerance``. Returns (x, golden-section steps, bracket widths)."""
    lo, hi, step = scan
    grid = np.arange(lo, hi + step / 2, step)
    ok = np.isfinite(measured)
    w = weights * ok
    meas = np.where(ok, measured, 0.0)

    def cost(pred: np.ndarray, rows) -> np.ndarray:
        with np.errstate(invalid="ignore", over="ignore"):
            r2 = (pred - meas) ** 2
        r2 = np.where(np.isfinite(r2), r2, 1e300)      # a flight the inputs cannot make
        return np.sum(rows * r2, axis=-1)

    scanned = cost(predict(grid)[None, :, :], w[:, None, :])          # (P, G)
    b = np.argmin(scanned, axis=1)
    a, c = grid[np.maximum(b - 1, 0)], grid[np.minimum(b + 1, len(grid) - 1)]
    ratio = (math.sqrt(5) - 1) / 2
    x1, x2 = c - ratio * (c - a), a + ratio * (c - a)
    f1, f2 = cost(predict(x1), w), cost(predict(x2), w)
    iterations = 0
    while np.max(c - a) > tolerance:
        iterations += 1
        left = f1 < f2              # the minimum is in [a, x2]
        c = np.where(left, x2, c)
        a = np.where(left, a, x1)
        new = np.where(left, c - ratio * (c - a), a + ratio * (c - a))
        fn = cost(predict(new), w)
        x1, x2, f1, f2 = (np.where(left, new, x2), np.where(left, x1, new),
                          np.where(left, fn, f2), np.where(left, f1, fn))
    return (a + c) / 2, iterations, c - a


def _weights(field: FieldFlights) -> tuple[np.ndarray, list[int]]:
    """Rows of weights: the fit on every launch used, then one per launch used, left out."""
    used = field.used.astype(float)
    rows = [used]
    left = [i for i in range(len(used)) if used[i]]
    for i in left:
        w = used.copy()
        w[i] = 0.0
        rows.append(w)
    return np.array(rows), left


def _cross_validated(predict, field: FieldFlights, scan, unit: float, step: float):
    """(fitted x, iterations, width, LeftOut tuple, LOO RMS, linearised LOO RMS) of the fit on
    the launches used and of each leave-one-out fit, in one search; ``unit`` scales x to the
    reported value, ``step`` (reported units) is the linearised leave-one-out's central
    difference."""
    weights, left = _weights(field)
    x, iterations, width = search(predict, field.apogee_m, weights, scan)
    out = []
    h = step / unit
    at = predict(np.array([x[0], x[0] + h, x[0] - h]))
    r = at[0] - field.apogee_m
    slope = (at[1] - at[2]) / (2 * h)
    u = field.used
    s_rd, s_dd = float(np.sum(r[u] * slope[u])), float(np.sum(slope[u] ** 2))
    if left:
        pred = predict(x[1:])
        for p, i in enumerate(left):
            a = float(pred[p, i])
            dx = -(s_rd - r[i] * slope[i]) / (s_dd - slope[i] ** 2)
            out.append(LeftOut(field.launches[i].sequence, float(x[1 + p] * unit), a,
                               a - float(field.apogee_m[i]), float((x[0] + dx) * unit),
                               float(r[i] + slope[i] * dx)))
    loo = math.sqrt(sum(o.residual_m ** 2 for o in out) / len(out)) if out else math.nan
    lin = math.sqrt(sum(o.linearised_residual_m ** 2 for o in out) / len(out)) if out \
        else math.nan
    return float(x[0]), iterations, float(width[0]), tuple(out), loo, lin


def _uncertainty(predict, field: FieldFlights, x: float) -> float:
    """s / sqrt(sum (d apogee_i/dx)^2) over the launches used, s = sqrt(sum r^2 / (n - 1)),
    the derivative by central differences."""
    u = field.used
    h = DERIVATIVE_STEP
    at = predict(np.array([x - h, x, x + h]))[:, u]
    r = at[1] - field.apogee_m[u]
    slope = (at[2] - at[0]) / (2 * h)
    n = r.size
    s = math.sqrt(float(np.sum(r * r)) / (n - 1)) if n > 1 else math.nan
    return s / math.sqrt(float(np.sum(slope * slope)))


def _method(scan, what: str) -> str:
    lo, hi, step = scan
    return (f"scan of {what} {lo:g}..{hi:g} in steps of {step:g}, then golden-section search "
            f"of the bracket around the best point to a width of {FIT_TOLERANCE:g}")


def fit_cd(model: FlightModel, field: FieldFlights | None = None) -> CdFit:
    """The Cd minimising the RMS apogee residual over the launches used (the model's impulse),
    cross-validated. Uncertainty: s / sqrt(sum (d apogee_i/d Cd)^2), s = sqrt(sum r_i^2 /
    (n - 1)), the derivative by central differences (h = DERIVATIVE_STEP)."""
    field = field_flights() if field is None else field
    model = model.with_converged_steps(field)
    m, bt = field.launch_mass_kg[None, :], field.thrust_time_s[None, :]

    def predict(cd):
        return model.predict(m, bt, np.asarray(cd)[:, None])["apogee_m"]
    cd, iterations, width, left, loo, lin = _cross_validated(predict, field, FIT_SCAN, 1.0,
                                                             LINEARISED_STEP["cd"])
    st = compare(model, cd, field).stats["apogee_m"]
    return CdFit(cd, _uncertainty(predict, field, cd), st.rms_residual, st.mean_residual,
                 st.correlation, iterations, width, cd_for_zero_mean(model, field),
                 _method(FIT_SCAN, "Cd"), model.impulse_ns, st.count, loo, lin, left)


def fit_impulse(model: FlightModel, field: FieldFlights | None = None,
                cd: float | None = None) -> ImpulseFit:
    """The impulse minimising the RMS apogee residual over the launches used, at ``cd`` (the
    rocket's by default), cross-validated: the model's impulse scaled (the thrust curve's
    shape kept)."""
    field = field_flights() if field is None else field
    model = model.with_converged_steps(field)
    cd = model.inputs.drag_coefficient if cd is None else cd
    m, bt = field.launch_mass_kg[None, :], field.thrust_time_s[None, :]
    i0 = model.impulse_ns

    def predict(share):
        return model.predict(m, bt, cd, np.asarray(share)[:, None])["apogee_m"]
    share, iterations, width, left, loo, lin = _cross_validated(
        predict, field, IMPULSE_SCAN, i0, LINEARISED_STEP["impulse"])
    st = compare(model, cd, field, share).stats["apogee_m"]
    return ImpulseFit(share * i0, _uncertainty(predict, field, share) * i0, float(cd),
                      st.rms_residual, st.mean_residual, st.correlation, iterations,
                      width * i0, _method(IMPULSE_SCAN, f"the impulse share of {i0:g} N*s"),
                      st.count, loo, lin, left)


def cd_for_zero_mean(model: FlightModel, field: FieldFlights) -> float:
    """The Cd at which the mean apogee residual over the launches used is 0: the Illinois
    variant of regula falsi on FIT_SCAN's interval (the mean falls with Cd), to a Cd step
    below FIT_TOLERANCE."""
    u = field.used

    def mean(cd):
        return float(np.mean(model.predict(field.launch_mass_kg[u], field.thrust_time_s[u],
                                           cd)["apogee_m"] - field.apogee_m[u]))
    a, b = FIT_SCAN[0], FIT_SCAN[1]
    fa, fb = mean(a), mean(b)
    if fa < 0 or fb > 0:
        return math.nan
    side = 0
    c = a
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


#: The inputs of a launch the residual study holds at their mean: (key, label, unit).
STUDY_INPUTS = (("launch_mass_kg", "launch mass", "kg"), ("thrust_time_s", "thrust time", "s"))
#: Half-width and step of the scan of a residual-study fit, around the Cd fit's value.
STUDY_SCAN = (0.25, 0.01)


def residual_study(model: FlightModel, field: FieldFlights, fit: CdFit) -> tuple[InputEffect, ...]:
    """For each of :data:`STUDY_INPUTS`: the measured apogee's slope on it over the launches
    used (least squares), the model's d(apogee)/d(input) at their mean mass and thrust time
    and the fitted Cd (central differences, relative step INPUT_STEP), and the Cd fit with the
    input held at its mean (both such fits in one search: the launches of each side by side)."""
    model = model.with_converged_steps(field)
    u = field.used
    n = len(u)
    means = {key: float(np.mean(getattr(field, key)[u])) for key, _, _ in STUDY_INPUTS}
    held = {"launch_mass_kg": [], "thrust_time_s": []}
    for key, _, _ in STUDY_INPUTS:
        for k in held:
            held[k].append(np.full(n, means[k]) if k == key else getattr(field, k))
    m = np.concatenate(held["launch_mass_kg"])[None, :]
    bt = np.concatenate(held["thrust_time_s"])[None, :]
    weights = np.zeros((len(STUDY_INPUTS), n * len(STUDY_INPUTS)))
    for i in range(len(STUDY_INPUTS)):
        weights[i, i * n:(i + 1) * n] = u

    def predict(cd):
        return model.predict(m, bt, np.asarray(cd)[:, None])["apogee_m"]
    half, step = STUDY_SCAN
    cds, _, _ = search(predict, np.tile(field.apogee_m, len(STUDY_INPUTS)), weights,
                       (max(fit.cd - half, step), fit.cd + half, step))
    pred = predict(cds)
    out = []
    for i, (key, label, unit) in enumerate(STUDY_INPUTS):
        x = getattr(field, key)[u]
        y = field.apogee_m[u]
        measured = float(np.sum((x - x.mean()) * (y - y.mean())) / np.sum((x - x.mean()) ** 2))
        h = INPUT_STEP * means[key]
        at = dict(means)
        pts = []
        for sign in (1, -1):
            at[key] = means[key] + sign * h
            pts.append(float(np.ravel(model.predict(at["launch_mass_kg"], at["thrust_time_s"],
                                                    fit.cd)["apogee_m"])[0]))
        r = pred[i, i * n:(i + 1) * n][u] - y
        rms = math.sqrt(float(np.mean(r * r)))
        out.append(InputEffect(key, label, unit, measured, (pts[0] - pts[1]) / (2 * h),
                               fit.rms_residual_m, rms, float(cds[i]), fit.rms_residual_m < rms))
    return tuple(out)


@dataclass(frozen=True)
class FlightsResult:
    """What `rocketsheet flights` reports."""

    comparison: Comparison
    cd_fit: CdFit | None = None
    impulse_fit: ImpulseFit | None = None
    residual_study: tuple[InputEffect, ...] = ()    #: per input
    monte_carlo: MonteCarlo | None = None


def run(model: FlightModel, cd: float | None = None, fit: str | None = None,
        samples: int | None = None, seed: int = 1,
        cd_range: tuple[float, float] = CD_RANGE, exclude=(),
        exclude_flagged: bool = False) -> FlightsResult:
    """What `rocketsheet flights` prints. Without ``fit``: the comparison at ``cd`` (the
    rocket's Cd by default). With ``fit`` "cd" or "impulse": both fits, the Cd with the
    model's impulse and the impulse at ``cd``, each cross-validated, the residual study, and
    the comparison at the fit asked for. A Monte Carlo run of ``samples``."""
    field = field_flights(exclude=exclude, exclude_flagged=exclude_flagged)
    cd = model.inputs.drag_coefficient if cd is None else cd
    cd_fit = impulse_fit = None
    study: tuple = ()
    if fit is not None:
        cd_fit = fit_cd(model, field)
        impulse_fit = fit_impulse(model, field, cd)
        study = residual_study(model, field, cd_fit)
    mc = monte_carlo(model, samples, seed, cd_range) if samples else None
    if fit == "cd":
        cmp = compare(model, cd_fit.cd, field)
    elif fit == "impulse":
        cmp = compare(model, cd, field, impulse_fit.impulse_ns / model.impulse_ns)
    else:
        cmp = compare(model, cd, field)
    return FlightsResult(cmp, cd_fit, impulse_fit, study, mc)
