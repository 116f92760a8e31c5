"""The result of grading one workbook: its checks, its score, and the text and JSON reports.

A check belongs to one part of the rubric and carries a weight inside that part. The score is
the parts' weighted pass fractions (see :mod:`rocketsheet.grading.rubric`). Presenting only:
nothing here reads a workbook.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..engine.values import XlErr
from . import rubric

#: Default tolerances: |found - expected| <= max(ABS_TOL, REL_TOL * |expected|).
REL_TOL = 1e-6
ABS_TOL = 1e-6
#: A stated variant (the "before" cut-off, explicit Euler, the propellant burned in
#: proportion to time) is judged on its own numbers; its apogee must be within this
#: fraction of the reference scheme's (a variant further off is not the assignment's method).
SCHEME_REL_TOL = 0.10


def is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


@dataclass(frozen=True)
class Tolerances:
    rel: float = REL_TOL
    abs: float = ABS_TOL
    scheme_rel: float = SCHEME_REL_TOL

    def close(self, found, expected) -> bool:
        if type(found) is float and type(expected) is float:     # the common case, faster
            if found - found == 0.0 and expected - expected == 0.0:     # both finite
                return abs(found - expected) <= max(self.abs, self.rel * abs(expected))
            return False
        if not is_num(found) or not is_num(expected):
            return False
        return abs(found - expected) <= max(self.abs, self.rel * abs(expected))


def fmt(v, unit: str = "") -> str:
    """A value as a report shows it: 6 significant digits, error values as such."""
    if isinstance(v, XlErr):
        return str(v)
    if isinstance(v, (np.floating, np.integer)):
        v = float(v)
    if not is_num(v):
        if v is None:
            return "empty"
        if isinstance(v, bool):
            return "TRUE" if v else "FALSE"
        return repr(v)
    a = abs(v)
    s = f"{v:.6g}" if (a >= 1e-3 or a == 0) else f"{v:.4g}"
    return f"{s} {unit}".strip()


def json_value(v):
    if isinstance(v, XlErr):
        return str(v)
    if isinstance(v, (np.floating, np.integer)):
        v = float(v)
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


@dataclass
class Check:
    """One check of the rubric. ``part`` picks the rubric part, ``weight`` its share there."""

    name: str
    sheet: str | None
    cell: str | None
    expected: object
    found: object
    passed: bool
    message: str
    category: str = "structure"
    part: str = ""
    weight: float = 1.0
    #: the usual mistake that explains a wrong value, in words (None when none matched)
    diagnosis: str | None = None
    #: the message without the expected value (reports returned before the deadline)
    student_message: str | None = None
    #: one line naming the cells that are wrong only because they depend on this one
    dependents: str | None = None
    #: True for a check whose failure is explained by another check's root cause
    downstream: bool = False

    def as_dict(self, expected: bool = True) -> dict:
        msg = self.message if expected else (self.student_message or self.message)
        return {"name": self.name, "sheet": self.sheet, "cell": self.cell,
                "expected": json_value(self.expected) if expected else None,
                "found": json_value(self.found), "passed": self.passed, "message": msg,
                "category": self.category, "part": self.part, "weight": self.weight,
                "diagnosis": self.diagnosis, "dependents": self.dependents,
                "downstream": self.downstream}


@dataclass
class InputWarning:
    """An input far from the assignment's value: the work is judged on its own inputs."""

    part: str
    sheet: str | None
    cell: str | None
    found: object
    assigned: object
    message: str

    def as_dict(self) -> dict:
        return {"part": self.part, "sheet": self.sheet, "cell": self.cell,
                "found": json_value(self.found), "assigned": json_value(self.assigned),
                "message": self.message}


@dataclass
class Report:
    path: Path
    checks: list = field(default_factory=list)
    errors: list = field(default_factory=list)      #: why the file could not be checked
    notes: list = field(default_factory=list)
    warnings: list = field(default_factory=list)    #: InputWarning objects
    engine: str = ""
    programmer: str = ""
    apogee_found_m: float | None = None
    #: the expected apogee on the scheme the Numerical sheet is judged on (a stated variant's)
    apogee_expected_m: float | None = None
    #: ... and on the reference scheme (the paper's, or a curve's exact impulse), where the
    #: sheet follows a stated variant
    apogee_reference_scheme_m: float | None = None
    scheme: str = "reference"
    #: what the workbook shows as its apogee: a number, an error value (#NUM!) or None
    apogee_shown: object = None
    #: inputs compared with the assignment's values (for the plausibility weight)
    inputs_compared: int = 0
    #: the rubric's parts this report grades, in order, and their weights
    parts: tuple = rubric.DEFAULT_PARTS
    part_weights: dict = field(default_factory=lambda: dict(rubric.DEFAULT_WEIGHTS))
    #: part -> the Inputs its checks ran the reference on (the sheet's own inputs, SI)
    inputs_used: dict = field(default_factory=dict)
    #: part -> {input role: Found} of the input cells it identified
    input_cells: dict = field(default_factory=dict)
    #: part -> the FoundTable of its time-step table (numerical, web)
    tables: dict = field(default_factory=dict)
    #: part -> the whole reference flight its table was compared with (constant thrust or
    #: the workbook's own thrust curve)
    reference_flights: dict = field(default_factory=dict)
    #: part -> [{role, cell, value, unit, si, label, how}] of the inputs it identified
    input_roles: dict = field(default_factory=dict)
    #: part -> [{inputs, results, passed}] of each other input set it was run on
    input_sets: dict = field(default_factory=dict)
    #: part -> the scheme (stated variant) it was judged on, by name ("" for the reference)
    schemes: dict = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        graded = [c for c in self.checks if c.part in self.parts or c.part == "integrity"]
        return not self.errors and bool(graded) and all(c.passed for c in graded)

    @property
    def failed(self) -> list:
        return [c for c in self.checks if not c.passed
                and (c.part in self.parts or c.part == "integrity")]

    def part_fraction(self, part: str) -> float:
        if part == "plausibility":
            # the share of the inputs compared with the assignment that drew no warning
            if self.inputs_compared <= 0:
                return 1.0
            return max(0.0, 1.0 - len(self.warnings) / self.inputs_compared)
        cs = [c for c in self.checks if c.part == part]
        total = sum(c.weight for c in cs)
        if total <= 0:
            return 0.0
        return sum(c.weight for c in cs if c.passed) / total

    def weights(self, weights: dict | None = None) -> dict:
        w = dict(self.part_weights)
        for k, v in (weights or {}).items():
            if k in rubric.DEFAULT_WEIGHTS:
                w[k] = float(v)
        return w

    def score(self, weights: dict | None = None) -> float:
        """0-100: each graded part's weight times the fraction of its checks passed."""
        if self.errors:
            return 0.0
        w = self.weights(weights)
        keys = [p for p in self.parts if w.get(p, 0) > 0]
        keys += [k for k in rubric.EXTRA_KEYS if w.get(k, 0) > 0]
        total = sum(w[k] for k in keys)
        if total <= 0:
            return 0.0
        got = sum(w[k] * self.part_fraction(k) for k in keys)
        return round(100.0 * got / total, 1)

    def part_scores(self, weights: dict | None = None) -> dict:
        w = self.weights(weights)
        return {p: {"title": rubric.PART_TITLES[p], "weight": w.get(p, 0.0),
                    "fraction": round(self.part_fraction(p), 4),
                    "checks": sum(1 for c in self.checks if c.part == p),
                    "passed": sum(1 for c in self.checks if c.part == p and c.passed)}
                for p in self.parts}

    def add(self, *args, **kw) -> Check:
        c = Check(*args, **kw)
        self.checks.append(c)
        return c

    def mistakes(self) -> list:
        """Failed checks that are a root cause (not only downstream of another one)."""
        return [c for c in self.failed if not c.downstream]


# ------------------------------------------------------------------------------------------
# Presenting


def validation_json(rep: Report, weights: dict | None = None, expected: bool = True) -> dict:
    """The stable --json schema of `rocketsheet validate` (documented in the README)."""
    return {
        "file": str(rep.path),
        "passed": rep.passed,
        "score": rep.score(weights),
        "engine": rep.engine,
        "scheme": rep.scheme,
        "programmer": rep.programmer,
        "parts": rep.part_scores(weights),
        "apogee_m": {"found": json_value(rep.apogee_found_m),
                     "shown": json_value(rep.apogee_shown),
                     "expected": json_value(rep.apogee_expected_m) if expected else None,
                     "reference_scheme": json_value(rep.apogee_reference_scheme_m)
                     if expected else None},
        "checks": [c.as_dict(expected) for c in rep.checks],
        "warnings": [w.as_dict() for w in rep.warnings],
        "errors": list(rep.errors),
        "notes": list(rep.notes),
        "inputs": {p: [{k: json_value(v) for k, v in r.items()} for r in rs]
                   for p, rs in rep.input_roles.items()},
        "input_sets": {p: [_set_json(s) for s in ss] for p, ss in rep.input_sets.items()},
        "schemes": dict(rep.schemes),
    }


def _set_json(s: dict) -> dict:
    return {"inputs": {k: json_value(v) for k, v in s.get("inputs", {}).items()},
            "results": {k: {kk: json_value(vv) for kk, vv in v.items()}
                        for k, v in s.get("results", {}).items()},
            "passed": s.get("passed", False)}


def validation_text(rep: Report, weights: dict | None = None, expected: bool = True) -> str:
    """Summary line first, then each mistake once (cell, expected, found, diagnosis), the
    warnings, the part scores, then the passed checks in brief."""
    from collections import Counter

    # student strings: one line, no control characters
    from ..xlsx.safetext import terminal as t
    failed = rep.failed
    roots = rep.mistakes()
    name = t(rep.path.name)
    apogee = ""
    if rep.apogee_expected_m is not None or rep.apogee_found_m is not None:
        shown = rep.apogee_shown if rep.apogee_shown is not None else rep.apogee_found_m
        apogee = f"; apogee {t(fmt(shown, 'm'))} found"
        found = rep.apogee_found_m
        if is_num(shown) and is_num(found) and abs(shown - found) > 1e-9 * abs(found):
            # a sheet in US units shows its apogee in feet: said so, with the metres
            apogee = f"; apogee {t(fmt(shown, 'ft'))} ({fmt(found, 'm')}) found"
        if expected and rep.apogee_expected_m is not None:
            apogee += f", {fmt(rep.apogee_expected_m, 'm')} expected"
            if rep.apogee_reference_scheme_m is not None and \
                    fmt(rep.apogee_reference_scheme_m, 'm') != fmt(rep.apogee_expected_m, 'm'):
                apogee += (f" on the sheet's scheme "
                           f"({fmt(rep.apogee_reference_scheme_m, 'm')} on the reference scheme)")
    verdict = "PASS" if rep.passed else "FAIL"
    graded = [c for c in rep.checks if c.part in rep.parts or c.part == "integrity"]
    n_mistakes = f", {len(roots)} mistake{'s' if len(roots) != 1 else ''}" if roots else ""
    lines = [f"{name}: {verdict}, score {rep.score(weights):g}, "
             f"{len(graded) - len(failed)} of {len(graded)} checks passed{n_mistakes}"
             f"{apogee} (engine: {rep.engine})"]
    if rep.programmer:
        lines.append(f"programmer: {t(rep.programmer)}")
    for note in rep.notes:
        lines.append(f"note: {t(note, 1000)}")
    if roots:
        lines.append("")
        lines.append("Failed:")
        for i, c in enumerate(roots, 1):
            where = f"{c.sheet}!{c.cell}" if c.sheet and c.cell else (c.sheet or "-")
            lines.append(f"  {i}. {t(c.name)} [{t(where)}]")
            lines.append(f"     {t(c.message if expected else (c.student_message or c.message), 1000)}")
            if c.dependents:
                lines.append(f"     {t(c.dependents, 1000)}")
    if rep.warnings:
        lines.append("")
        lines.append("Warnings:")
        for w in rep.warnings:
            lines.append(f"  - {t(w.message, 1000)}")
    lines += _behaviour_lines(rep, expected)
    w = rep.weights(weights)
    parts = [f"{rubric.PART_TITLES[p]} {w[p] * rep.part_fraction(p):.3g} of {w[p]:g}"
             for p in rep.parts if w.get(p, 0) > 0]
    if parts:
        lines.append("")
        lines.append("Parts: " + ", ".join(parts))
    passed = [c for c in graded if c.passed]
    if passed:
        by = Counter(rubric.PART_TITLES.get(c.part, c.part or "Structure") for c in passed)
        lines.append("Passed: " + ", ".join(f"{t(k)} {v}" for k, v in by.items()))
    return "\n".join(lines)


def _behaviour_lines(rep: Report, expected: bool) -> list:
    """The short section of the inputs each part read and the other inputs it was run on."""
    from ..xlsx.safetext import terminal as t
    out = []
    for part in rep.parts:
        roles = rep.input_roles.get(part)
        sets = rep.input_sets.get(part)
        if not roles and not sets:
            continue
        title = rubric.PART_TITLES.get(part, part)
        if roles:
            shown = ", ".join(f"{r['role']} {fmt(r['value'])}{' ' + r['unit'] if r['unit'] not in ('', 'SI') else ''}"
                              f" ({r['cell'] or 'typed in a formula'})" for r in roles[:12])
            out.append(f"{title} inputs: {t(shown, 1000)}")
        if sets:
            ok = sum(1 for s in sets if s.get("passed"))
            line = f"{title} on other inputs: {ok} of {len(sets)} sets follow the reference"
            ap = [s["results"].get("apogee") for s in sets if s["results"].get("apogee")]
            if ap:
                line += " (apogee " + "; ".join(
                    f"{fmt(a['found'], 'm')}" + (f" vs {fmt(a['expected'], 'm')}" if expected
                                                 else "") for a in ap) + ")"
            out.append(line)
    return [""] + out if out else []
