"""Presenting results: text tables and JSON. Computing happens elsewhere."""

from __future__ import annotations

from .compare import (MASS_MODELS, METHODS, TABLE2_NOTES, MethodResults, field_apogee_m,
                      paper_table2_m)

#: The inputs each method reads, as (Inputs field, short label, unit) for the reports.
_USED = {
    "simplified": (("burn_time_s", "Bt", "s"), ("total_impulse_ns", "I", "N s"),
                   ("launch_mass_kg", "mo", "kg"), ("propellant_mass_kg", "mp", "kg"),
                   ("drag_factor_d", "d", "")),
    "numerical": (("burn_time_s", "Bt", "s"), ("total_impulse_ns", "I", "N s"),
                  ("launch_mass_kg", "mo", "kg"), ("propellant_mass_kg", "mp", "kg"),
                  ("diameter_m", "diameter", "m"), ("drag_coefficient", "Cd", ""),
                  ("air_density_kgm3", "rho", "kg/m^3"), ("dt_s", "dt", "s"),
                  ("thrust_cutoff", "thrust", "")),
    "web_numerical": (("burn_time_s", "Bt", "s"), ("total_impulse_ns", "I", "N s"),
                      ("launch_mass_kg", "mo", "kg"), ("propellant_mass_kg", "mp", "kg"),
                      ("diameter_m", "diameter", "m"), ("drag_coefficient", "Cd", ""),
                      ("air_density_kgm3", "rho0", "kg/m^3"),
                      ("density_scale_height_m", "H", "m"), ("dt_s", "dt", "s")),
}


def _burn_time(bt: float | None, res: MethodResults) -> float:
    """The burn time of a column: its --burn-time, else method 2's."""
    return bt if bt is not None else res.scenario.numerical.burn_time_s


def _heading(bt: float | None, res: MethodResults) -> str:
    """A column's heading: the burn time every method used, or the scenario's name."""
    if bt is not None:
        return f"Bt {bt:g} s"
    s = res.scenario
    times = {s.simplified.burn_time_s, s.numerical.burn_time_s, s.web_numerical.burn_time_s}
    return f"Bt {times.pop():g} s" if len(times) == 1 else ("own figures" if s.sources else s.name)


def _used(p, which: str) -> dict:
    return {name: getattr(p, name) for name, _, _ in _USED[which]}


def solve_json(columns: list[tuple[float | None, MethodResults]]) -> dict:
    """One shape for any number of columns: ``{"scenario", "columns": [{"heading",
    "burn_time_s", "methods": {method: {results..., "mass_model", "paper_table2_m",
    "inputs": {"source", fields...}}}}], "field_log"}``; ``burn_time_s`` is the --burn-time
    of the column, or null; ``paper_table2_m`` the paper's Table 2 at the column's burn time,
    or null."""
    out: dict = {"scenario": columns[0][1].scenario.name, "columns": []}
    for bt, res in columns:
        methods = {}
        for key, label in METHODS:
            d = {"label": label, **res.scalars(key), "mass_model": MASS_MODELS[key],
                 "paper_table2_m": paper_table2_m(key, _burn_time(bt, res))}
            which, p = res.inputs_of(key)
            if key == "numerical":
                d["discretisation_error_m"] = res.discretisation_error_m
            if key == "converged":
                d["mass_model_error_m"] = res.mass_model_error_m
            if key == "reference":
                d["motor"] = f"{res.motor.maker} {res.motor.name}"
            d["inputs"] = {"source": res.scenario.source(which), **_used(p, which)}
            methods[key] = d
        out["columns"].append({"heading": _heading(bt, res), "burn_time_s": bt,
                               "methods": methods})
    mean, sd, n = field_apogee_m()
    out["field_log"] = {"apogee_mean_m": mean, "apogee_sd_m": sd, "launches": n}
    out["table2_notes"] = dict(TABLE2_NOTES)
    return out


def _inputs_line(p, which: str) -> str:
    parts = []
    for name, short, unit in _USED[which]:
        v = getattr(p, name)
        parts.append(f"{short} {v}" if isinstance(v, str) else
                     f"{short} {v:.4g}{' ' + unit if unit else ''}")
    return ", ".join(parts)


def solve_table(columns: list[tuple[float | None, MethodResults]]) -> str:
    """Table 2 as text: each column's apogees, and the paper's beside a column whose burn
    time is one of Table 2's."""
    heads, papers = [], []
    for bt, res in columns:
        heads.append(_heading(bt, res))
        papers.append(any(paper_table2_m(k, _burn_time(bt, res)) is not None
                          for k, _ in METHODS))
    width = max(len(label) for _, label in METHODS) + 2
    lines = [f"Apogee by method, m (scenario: {columns[0][1].scenario.name})",
             f"{'method':<{width}}" + "".join(
                 f"{h:>14}" + (f"{'paper':>7}" if paper else "")
                 for h, paper in zip(heads, papers))]
    for key, label in METHODS:
        row = f"{label:<{width}}"
        for (bt, res), paper in zip(columns, papers):
            row += f"{res.apogees_m()[key]:>14.2f}"
            if paper:
                v = paper_table2_m(key, _burn_time(bt, res))
                row += f"{'' if v is None else v:>7}"
        lines.append(row)
    mean, sd, n = field_apogee_m()
    lines.append(f"{'Field log, Table 1 (' + str(n) + ' launches)':<{width}}"
                 + f"{f'{mean:.2f} ± {sd:.2f}':>14}")
    if any(papers):
        lines += ["", "Where the paper's Table 2 differs (5 RockSim: 126 m, not computed here):"]
        for key, note in TABLE2_NOTES.items():
            if key != "rocksim":
                lines.append(f"  {dict(METHODS)[key].split(' (')[0]}: {note}")
    lines += ["", "Mass models (each converged answer is converged for its own):"]
    for key, label in METHODS:
        lines.append(f"  {label.split(' (')[0]}: {MASS_MODELS[key]}")
    lines.append("")
    lines.append("Inputs each method used" + (
        " (a preset or config gives every method the same inputs; without one each method "
        "uses its own figure's):" if not columns[0][1].scenario.sources else ":"))
    groups = (("1", "simplified"), ("2, 2*, 2+, 3", "numerical"), ("4", "web_numerical"))
    for bt, res in columns:
        if len(columns) > 1:
            lines.append(f"  {_heading(bt, res)}:")
        for methods, which in groups:
            p = getattr(res.scenario, which)
            extra = f" with --burn-time {bt:g}" if bt is not None else ""
            lines.append(f"    method {methods}: {res.scenario.source(which)}{extra}: "
                         f"{_inputs_line(p, which)}")
        lines.append(f"    method 4': method 4's, on method 2's launch mass "
                     f"{res.web_table2_inputs.launch_mass_kg:g} kg")
        m = res.motor
        lines.append(f"    reference: method 2's rocket on the {m.maker} {m.name} curve "
                     f"({m.total_impulse_ns:.3f} N s, {m.burn_time_s:g} s, propellant "
                     f"{m.propellant_mass_kg:g} kg), RK4 to 1e-6 m")
    lines.append("")
    for bt, res in columns:
        p = res.scenario.numerical
        err = res.discretisation_error_m
        mass = res.mass_model_error_m
        lines.append(f"{_heading(bt, res)}, numerical: dt = {p.dt_s:g} s, thrust "
                     f"{p.thrust_cutoff} Bt, discretisation error {err:+.4f} m against the "
                     f"converged {res.converged.apogee_m:.4f} m, converged for the sheet's "
                     f"mass model; burning the propellant with the impulse moves it "
                     f"{-mass:+.4f} m ({-mass / res.converged.apogee_m:+.1%}, "
                     f"{abs(mass / err) if err else float('inf'):.0f} times the "
                     f"discretisation error), to {res.converged_burning.apogee_m:.4f} m; the "
                     f"physical reference flies {res.reference.apogee_m:.4f} m")
    return "\n".join(lines)


def solve_output(columns, motor=None, per_column=None, as_json: bool = False) -> str:
    """What `solve` prints (:func:`~rocketsheet.model.compare.solve_columns`' columns): one
    JSON object, or Table 2 and, with a thrust curve, its table per column."""
    from . import report_flights
    if as_json:
        import json
        return json.dumps(report_flights.add_motor_to_solve_json(solve_json(columns), motor,
                                                                 per_column), indent=2)
    return "\n".join([solve_table(columns)]
                     + [report_flights.motor_table(mc, motor, res.scenario.numerical.dt_s)
                        for (_bt, res), mc in zip(columns, per_column or ())])
