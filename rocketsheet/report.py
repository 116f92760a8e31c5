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
