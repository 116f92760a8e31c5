"""Presenting results: text tables and JSON. Computing happens elsewhere."""

from __future__ import annotations

from .compare import METHODS, MethodResults, field_apogee_m


#: Which of a scenario's inputs each method runs on.
_INPUTS_OF = {"simplified": "simplified", "web_numerical": "web_numerical"}


def solve_json(columns: list[tuple[float | None, MethodResults]]) -> dict:
    """One object, a key per method; keyed by burn time when there are several columns."""
    out: dict = {}
    for key, _ in METHODS:
        per = {}
        for bt, res in columns:
            d = res.scalars(key)
            p = getattr(res.scenario, _INPUTS_OF.get(key, "numerical"))
            if key == "numerical":
                d["discretisation_error_m"] = res.discretisation_error_m
                d["dt_s"] = p.dt_s
                d["thrust_cutoff"] = p.thrust_cutoff
            d["burn_time_s"] = p.burn_time_s
            per[f"{bt:g}" if bt is not None else ""] = d
        out[key] = next(iter(per.values())) if len(columns) == 1 else per
    mean, sd, n = field_apogee_m()
    out["field_log"] = {"apogee_mean_m": mean, "apogee_sd_m": sd, "launches": n}
    return out


def solve_table(columns: list[tuple[float | None, MethodResults]]) -> str:
    heads = [f"Bt {bt:g} s" if bt is not None else "own figure" for bt, _ in columns]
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
    for bt, res in columns:
        p = res.scenario.numerical
        lines.append(f"{'Bt ' + format(bt, 'g') + ' s' if bt is not None else 'Numerical'}: "
                     f"dt = {p.dt_s:g} s, thrust {p.thrust_cutoff} Bt, discretisation error "
                     f"{res.discretisation_error_m:+.4f} m against the converged "
                     f"{res.converged.apogee_m:.4f} m")
    return "\n".join(lines)


# ------------------------------------------------------------------------------------------
# Validation reports: moved to rocketsheet.grading.report (re-exported here)


def validation_json(rep, weights=None, expected: bool = True) -> dict:
    from .grading.report import validation_json as f
    return f(rep, weights, expected)


def validation_text(rep, weights=None, expected: bool = True) -> str:
    from .grading.report import validation_text as f
    return f(rep, weights, expected)
