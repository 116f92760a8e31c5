"""Presenting results: text tables and JSON. Computing happens elsewhere."""

from __future__ import annotations

from .compare import METHODS, MethodResults, field_apogee_m


#: Which of a scenario's inputs each method runs on.
_INPUTS_OF = {"simplified": "simplified", "web_numerical": "web_numerical"}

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


def _inputs_of(res: MethodResults, key: str):
    which = _INPUTS_OF.get(key, "numerical")
    return which, getattr(res.scenario, which)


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
    "burn_time_s", "methods": {method: {results..., "inputs": {"source", fields...}}}}],
    "field_log"}``; ``burn_time_s`` is the --burn-time of the column, or null."""
    out: dict = {"scenario": columns[0][1].scenario.name, "columns": []}
    for bt, res in columns:
        methods = {}
        for key, label in METHODS:
            d = {"label": label, **res.scalars(key)}
            which, p = _inputs_of(res, key)
            if key == "numerical":
                d["discretisation_error_m"] = res.discretisation_error_m
            d["inputs"] = {"source": res.scenario.source(which), **_used(p, which)}
            methods[key] = d
        out["columns"].append({"heading": _heading(bt, res), "burn_time_s": bt,
                               "methods": methods})
    mean, sd, n = field_apogee_m()
    out["field_log"] = {"apogee_mean_m": mean, "apogee_sd_m": sd, "launches": n}
    return out


def _inputs_line(p, which: str) -> str:
    parts = []
    for name, short, unit in _USED[which]:
        v = getattr(p, name)
        parts.append(f"{short} {v}" if isinstance(v, str) else
                     f"{short} {v:.4g}{' ' + unit if unit else ''}")
    return ", ".join(parts)


def solve_table(columns: list[tuple[float | None, MethodResults]]) -> str:
    heads = [_heading(bt, res) for bt, res in columns]
    width = max(len(label) for _, label in METHODS) + 2
    lines = [f"Apogee by method, m (scenario: {columns[0][1].scenario.name})",
             f"{'method':<{width}}" + "".join(f"{h:>14}" for h in heads)]
    for key, label in METHODS:
        lines.append(f"{label:<{width}}" + "".join(
            f"{res.apogees_m()[key]:>14.2f}" for _, res in columns))
    mean, sd, n = field_apogee_m()
    lines.append(f"{'Field log, Table 1 (' + str(n) + ' launches)':<{width}}"
                 + f"{f'{mean:.2f} ± {sd:.2f}':>14}")
    lines.append("")
    lines.append("Inputs each method used" + (
        " (a preset or config gives every method the same inputs; without one each method "
        "uses its own figure's):" if not columns[0][1].scenario.sources else ":"))
    groups = (("1", "simplified"), ("2, 2*, 3", "numerical"), ("4", "web_numerical"))
    for bt, res in columns:
        if len(columns) > 1:
            lines.append(f"  {_heading(bt, res)}:")
        for methods, which in groups:
            p = getattr(res.scenario, which)
            extra = f" with --burn-time {bt:g}" if bt is not None else ""
            lines.append(f"    method {methods}: {res.scenario.source(which)}{extra}: "
                         f"{_inputs_line(p, which)}")
    lines.append("")
    for bt, res in columns:
        p = res.scenario.numerical
        lines.append(f"{_heading(bt, res)}, numerical: dt = {p.dt_s:g} s, thrust "
                     f"{p.thrust_cutoff} Bt, discretisation error "
                     f"{res.discretisation_error_m:+.4f} m against the converged "
                     f"{res.converged.apogee_m:.4f} m")
    return "\n".join(lines)
