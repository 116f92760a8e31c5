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


# ------------------------------------------------------------------------------------------
# Validation reports

def validation_json(rep) -> dict:
    """The stable --json schema of `rocketsheet validate` (documented in the README)."""
    return {
        "file": str(rep.path),
        "passed": rep.passed,
        "score": rep.score(),
        "engine": rep.engine,
        "scheme": rep.scheme,
        "programmer": rep.programmer,
        "apogee_m": {"found": rep.apogee_found_m, "expected": rep.apogee_expected_m},
        "checks": [c.as_dict() for c in rep.checks],
        "errors": list(rep.errors),
        "notes": list(rep.notes),
    }


def validation_text(rep) -> str:
    """Summary line first, then each failed check, then the passed checks in brief. Every
    string from the file goes through safetext.terminal (one line, no control characters)."""
    from collections import Counter

    from .safetext import terminal as t
    from .validate import fmt
    failed = rep.failed
    name = t(rep.path.name)
    apogee = ""
    if rep.apogee_expected_m is not None:
        apogee = (f"; apogee {t(fmt(rep.apogee_found_m, 'm'))} found, "
                  f"{fmt(rep.apogee_expected_m, 'm')} expected")
    verdict = "PASS" if rep.passed else "FAIL"
    lines = [f"{name}: {verdict}, {len(rep.checks) - len(failed)} of {len(rep.checks)} checks "
             f"passed, score {rep.score():g}{apogee} (engine: {rep.engine})"]
    if rep.programmer:
        lines.append(f"programmer: {t(rep.programmer)}")
    for note in rep.notes:
        lines.append(f"note: {t(note, 1000)}")
    if failed:
        lines.append("")
        lines.append("Failed:")
        for c in failed:
            where = f"{c.sheet}!{c.cell}" if c.sheet and c.cell else (c.sheet or "-")
            lines.append(f"  x {t(c.name)} [{t(where)}]")
            lines.append(f"      {t(c.message, 1000)}")
    passed = [c for c in rep.checks if c.passed]
    if passed:
        by = Counter(c.name.split(":")[0] if ":" in c.name else "Structure" for c in passed)
        lines.append("")
        lines.append("Passed: " + ", ".join(f"{t(k)} {v}" for k, v in by.items()))
    return "\n".join(lines)
