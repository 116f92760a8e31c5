"""Presenting `solve --motor` and `flights`, as text and JSON."""

from __future__ import annotations

import dataclasses
import math

from .fits import MEANING, FlightsResult
from .flights import QUANTITIES


def _num(x):
    """A JSON number, or null for NaN."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def motor_info(motor) -> dict:
    """The motor's description, for ``solve --json``'s top-level ``"motor"``."""
    return motor_json((), motor)["motor"]


def add_motor_to_solve_json(out: dict, motor, per_column) -> dict:
    """``solve --json`` keeps one shape: a top-level ``"motor"`` (null without --motor, else
    the motor's description) and, in each column, ``"motor_comparison"`` (null, or the three
    columns of :func:`rocketsheet.model.curve.compare_motor` for that column's inputs)."""
    out["motor"] = motor_info(motor) if motor is not None else None
    for col, mc in zip(out["columns"], per_column or [None] * len(out["columns"])):
        col["motor_comparison"] = ([dataclasses.asdict(c) for c in mc] if mc is not None
                                   else None)
    return out


def motor_json(columns, motor) -> dict:
    return {
        "motor": {"name": motor.name, "maker": motor.maker, "source": motor.source,
                  "total_impulse_ns": motor.total_impulse_ns, "burn_time_s": motor.burn_time_s,
                  "peak_thrust_n": motor.peak_thrust_n,
                  "propellant_mass_kg": motor.propellant_mass_kg,
                  "total_mass_kg": motor.total_mass_kg, "points": len(motor.time_s)},
        "columns": [dataclasses.asdict(c) for c in columns],
    }


def motor_table(columns, motor, dt_s: float) -> str:
    width = 34
    lines = ["", f"Constant thrust and the thrust curve side by side ({motor.describe()})",
             f"{'':<{width}}" + "".join(f"{c.label:>26}" for c in columns)]
    rows = (("impulse, N*s", "total_impulse_ns", "{:.3f}"),
            ("burn time, s", "burn_time_s", "{:.3f}"),
            ("propellant, kg", "propellant_mass_kg", "{:.4f}"),
            (f"2 Numerical (dt {dt_s:g} s) apogee, m", "numerical_apogee_m", "{:.3f}"),
            ("  max speed, m/s", "numerical_max_speed_mps", "{:.3f}"),
            ("  time of apogee, s", "numerical_apogee_time_s", "{:.2f}"),
            ("2* converged (own mass model), m", "converged_apogee_m", "{:.3f}"),
            ("  time of apogee, s", "converged_apogee_time_s", "{:.3f}"))
    for label, attr, f in rows:
        lines.append(f"{label:<{width}}" + "".join(
            f"{f.format(getattr(c, attr)):>26}" for c in columns))
    lines.append("Curve: thrust interpolated linearly, propellant burned in proportion to the "
                 "impulse delivered, the rocket held on the pad until thrust exceeds weight.")
    lines.append("Converged for each column's own mass model: constant thrust keeps the "
                 "propellant until burnout (the sheet's), the curve burns it with the impulse.")
    return "\n".join(lines)


def _stats_json(st) -> dict:
    return {k: _num(v) for k, v in dataclasses.asdict(st).items()}


def _fit_json(fit) -> dict:
    d = {k: _num(v) for k, v in dataclasses.asdict(fit).items() if k != "left_out"}
    d["left_out"] = [{k: _num(v) for k, v in dataclasses.asdict(o).items()}
                     for o in fit.left_out]
    return d


def flights_json(result: FlightsResult) -> dict:
    cmp = result.comparison
    f = cmp.field
    launches = []
    for i, ln in enumerate(f.launches):
        row = {"launch": ln.sequence, "rocket_id": ln.rocket_id, "used": bool(f.used[i]),
               "launch_mass_kg": float(f.launch_mass_kg[i]),
               "thrust_time_s": float(f.thrust_time_s[i])}
        for key, _, _ in QUANTITIES:
            measured = float(getattr(f, key)[i])
            predicted = float(cmp.predicted[key][i])
            row[key] = {"measured": _num(measured), "predicted": predicted,
                        "residual": _num(predicted - measured)}
        flags = {k: v for k, v in ln.flags.items() if v}
        if flags:
            row["flags"] = flags
        if f.notes[i]:
            row["note"] = f.notes[i]
        launches.append(row)
    out = {"model": cmp.model.describe(), "drag_coefficient": cmp.cd,
           "impulse_ns": cmp.impulse_ns, "residual": "predicted - measured",
           "excluded": f.excluded, "launches_used": int(f.used.sum()), "launches": launches,
           "statistics": {key: _stats_json(cmp.stats[key]) for key, _, _ in QUANTITIES}}
    if result.cd_fit is not None:
        out["fit"] = dict(_fit_json(result.cd_fit), meaning=MEANING["cd"])
        out["impulse_fit"] = dict(_fit_json(result.impulse_fit), meaning=MEANING["impulse"])
        out["cross_validation"] = MEANING["loo"]
        out["residual_study"] = [{k: _num(v) for k, v in dataclasses.asdict(e).items()}
                                 for e in result.residual_study]
    if result.monte_carlo is not None:
        d = dataclasses.asdict(result.monte_carlo)
        d.pop("apogee_m")
        out["monte_carlo"] = d
    return out


def _wrap(text: str, indent: str = "  ", width: int = 96) -> list[str]:
    import textwrap
    return textwrap.wrap(text, width, initial_indent=indent, subsequent_indent=indent)


def _sentence(text: str) -> str:
    return text[:1].upper() + text[1:]


def flights_text(result: FlightsResult) -> str:
    cmp, fit, ifit = result.comparison, result.cd_fit, result.impulse_fit
    f = cmp.field
    lines = [f"Table 1's flights against the model, Cd = {cmp.cd:.6g}, impulse "
             f"{cmp.impulse_ns:.6g} N*s",
             f"model: {cmp.model.describe()}",
             "each launch's own launch mass and thrust time; residual = predicted - measured; "
             "* = not used",
             "",
             f"{'launch':>6} {'rocket':<7}{'mass kg':>8}{'thrust s':>9}   "
             f"{'apogee m: meas':>14}{'pred':>8}{'resid':>8}   "
             f"{'speed m/s: meas':>15}{'pred':>7}{'resid':>7}   "
             f"{'t apogee s: meas':>16}{'pred':>6}{'resid':>7}   note"]
    for i, ln in enumerate(f.launches):
        flag = ln.flags["apogee_m"]
        meas_a = f"{f.apogee_m[i]:.0f}{' ' + flag if flag else ''}"
        t_meas = f.apogee_time_s[i]
        mark = " " if f.used[i] else "*"
        lines.append(
            f"{ln.sequence:>5}{mark} {ln.rocket_id[:6]:<7}{f.launch_mass_kg[i]:>8.3f}"
            f"{f.thrust_time_s[i]:>9.2f}   {meas_a:>14}{cmp.predicted['apogee_m'][i]:>8.2f}"
            f"{cmp.residuals('apogee_m')[i]:>+8.2f}   {f.max_speed_mps[i]:>15.0f}"
            f"{cmp.predicted['max_speed_mps'][i]:>7.2f}{cmp.residuals('max_speed_mps')[i]:>+7.2f}"
            f"   {('?' if math.isnan(t_meas) else f'{t_meas:.2f}'):>16}"
            f"{cmp.predicted['apogee_time_s'][i]:>6.2f}"
            + (f"{cmp.residuals('apogee_time_s')[i]:>+7.2f}" if not math.isnan(t_meas)
               else f"{'':>7}") + (f"   {f.notes[i]}" if f.notes[i] else ""))
    used = int(f.used.sum())
    lines += ["", f"Statistics over the {used} launches used"
              + (f" (not used: {', '.join(map(str, f.excluded))})" if f.excluded else "")
              + ":",
              f"{'':<18}{'n':>4}{'mean resid':>12}{'RMS':>9}{'SD':>9}{'r':>8}"
              f"{'mean meas':>11}{'mean pred':>11}"]
    for key, label, unit in QUANTITIES:
        s = cmp.stats[key]
        lines.append(f"{label + ', ' + unit:<18}{s.count:>4}{s.mean_residual:>+12.3f}"
                     f"{s.rms_residual:>9.3f}{s.sd_residual:>9.3f}{s.correlation:>8.3f}"
                     f"{s.mean_measured:>11.3f}{s.mean_predicted:>11.3f}")
    if fit is not None:
        lines += ["", f"Fit: Cd = {fit.cd:.4f} ± {fit.uncertainty:.4f} minimises the RMS apogee "
                  f"residual over {fit.launches_used} launches at {fit.impulse_ns:.6g} N*s: "
                  f"{fit.rms_residual_m:.3f} m in sample, {fit.loo_rms_residual_m:.3f} m "
                  f"leave-one-out ({fit.launches_used} refits; linearised, as the Flights "
                  f"sheet computes it, {fit.linearised_loo_rms_residual_m:.4f} m) "
                  f"(mean residual {fit.mean_residual_m:+.3f} m, "
                  f"r = {fit.correlation:.3f}); the mean residual is 0 at Cd = "
                  f"{fit.cd_zero_mean:.4f}."]
        lines += _wrap(f"This Cd is {MEANING['cd']}")
        lines += [f"Alternative reading: impulse = {ifit.impulse_ns:.3f} ± "
                  f"{ifit.uncertainty_ns:.3f} N*s at Cd = {ifit.cd:.4g}: "
                  f"{ifit.rms_residual_m:.3f} m in sample, {ifit.loo_rms_residual_m:.3f} m "
                  f"leave-one-out (linearised {ifit.linearised_loo_rms_residual_m:.4f} m; mean "
                  f"residual {ifit.mean_residual_m:+.3f} m)."]
        lines += _wrap(_sentence(MEANING["impulse"]))
        lines += _wrap(_sentence(MEANING["loo"]) + " Each launch without it:")
        lines += _wrap(", ".join(f"{o.launch}: Cd {o.value:.4f}, {o.residual_m:+.2f} m"
                                 for o in fit.left_out), "    ")
        lines += [f"  method: {fit.method}; {fit.iterations} golden-section steps, final "
                  f"bracket {fit.bracket_width:.1e}.",
                  "  ± is 1 sigma: the residuals' spread s = sqrt(sum r^2/(n-1)) over "
                  "sqrt(sum (d apogee/d Cd)^2)."]
        lines += ["", "Residual study (which inputs of a launch help the fit):",
                  f"  {'input':<13}{'measured slope':>22}{'model slope':>22}"
                  f"{'RMS, own values':>17}{'RMS, held at mean':>19}"]
        for e in result.residual_study:
            per = f"m/{e.unit}"
            lines.append(f"  {e.label:<13}{e.measured_slope:>+16.2f} {per:<5}"
                         f"{e.model_slope:>+16.2f} {per:<5}{e.rms_own_m:>15.3f} m"
                         f"{e.rms_held_m:>17.3f} m  "
                         + ("improves the fit" if e.improves else "WORSENS the fit"))
        lines += _wrap("measured slope: least squares of the measured apogee on the input, "
                       "over the launches used; model slope: the model's d(apogee)/d(input) at "
                       "their mean launch and the fitted Cd; RMS held at mean: the Cd refitted "
                       "with every launch given the mean value of that input.")
    mc = result.monte_carlo
    if mc is not None:
        lines += ["", f"Monte Carlo: {mc.samples} draws, seed {mc.seed} (NumPy PCG64)"]
        for key, text in mc.distributions.items():
            lines.append(f"  {key}: {text}")
        lines.append(f"  predicted apogee: mean {mc.mean_m:.3f} m, SD {mc.sd_m:.3f} m, "
                     f"5-95 % {mc.p5_m:.3f}-{mc.p95_m:.3f} m (median {mc.p50_m:.3f} m)")
        lines.append(f"  measured (Table 1): {mc.measured_mean_m:.2f} ± {mc.measured_sd_m:.2f} "
                     f"m; {100 * mc.below_measured_mean:.1f} % of the predictions are below "
                     "the measured mean")
    return "\n".join(lines)


def flights_output(result: FlightsResult, as_json: bool = False) -> str:
    """What `flights` prints: one JSON object, or the text report."""
    if as_json:
        import json
        return json.dumps(flights_json(result), indent=2)
    return flights_text(result)
