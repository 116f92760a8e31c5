"""The rubric: which parts the assignment has, what each part checks, and what it weighs.

What is checked is decided by the assignment (the answer key and student template we build,
whose sheets are the paper's methods), never by what a submission happens to contain. A part,
cell, column or table the rubric requires and the workbook lacks is a FAILED check saying what
was looked for and where; it never leaves the denominator.

The score is ``100 * sum(W_p * f_p) / sum(W_p)`` over the graded parts, where ``W_p`` is the
part's weight and ``f_p`` the weighted fraction of the part's checks that passed. With the
default weights (they sum to 100) a workbook missing one part loses exactly that part's weight.

Default part weights, and why:

* **Numerical 50**: the numerical method (Figures 23-26) is the core of the assignment; its
  time-step table and its summary (apogee, its time, max speed, max acceleration) carry half
  the grade.
* **Simplified 15**, **Web Numerical 15**, **Fehskens-Malewicki 15**: the other three methods.
* **Field Log 5**: the statistics of Table 1, which students compute over data they copy.
* **Comparison 5**: Table 2, each method's apogee linked live; the student template comes with
  it linked, so it is graded only when a grader asks for it (``--parts ...,comparison``).

The five default parts weigh 100 together.
* **plausibility 0**: inputs far from the assignment's values are warned about, not graded
  (the work is judged on its own inputs); a grader may give them a weight.
* **integrity 0**: cached values edited by hand, links to other files: they fail the verdict
  and are reported; the recomputed values are what is graded.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from ..errors import RubricError
from ..xlsx.textfile import read_text

#: The parts, in report order.
PART_KEYS = ("simplified", "numerical", "fieldlog", "fm", "web", "comparison")
#: The parts graded by default: those the student template leaves for the team to program
#: (its Comparison sheet comes linked already, so it is graded only when asked for).
DEFAULT_PARTS = ("simplified", "numerical", "fieldlog", "fm", "web")
PART_TITLES = {
    "simplified": "Simplified", "numerical": "Numerical", "fieldlog": "Field Log",
    "fm": "Fehskens-Malewicki", "web": "Web Numerical", "comparison": "Comparison",
    "plausibility": "Input plausibility", "integrity": "Integrity",
}
#: Pseudo-parts scored only when a grader gives them a weight.
EXTRA_KEYS = ("plausibility", "integrity")
#: Default weight of each part (points out of 100); see the module docstring for why.
DEFAULT_WEIGHTS = {
    "simplified": 15.0, "numerical": 50.0, "fieldlog": 5.0, "fm": 15.0, "web": 15.0,
    "comparison": 5.0, "plausibility": 0.0, "integrity": 0.0,
}
#: Other spellings a grader may use for a part (``--parts fehskens-malewicki,web-numerical``).
ALIASES = {
    "field-log": "fieldlog", "field_log": "fieldlog", "fieldlog": "fieldlog",
    "fehskens-malewicki": "fm", "fehskens_malewicki": "fm", "fm": "fm",
    "web-numerical": "web", "web_numerical": "web", "web": "web",
    "simplified": "simplified", "numerical": "numerical", "comparison": "comparison",
}

# Weights of the checks inside each part (relative to one another within the part).
NUMERICAL_CHECKS = {
    "inputs": 4.0,          # the table reads the sheet's inputs (found, consistent)
    "parameters": 1.0,      # each derived parameter cell (launch mass, area, thrust, ...)
    "time": 4.0, "thrust": 3.0, "drag": 3.0, "mass": 2.0, "net": 3.0, "acc": 3.0,
    "speed": 8.0, "height": 8.0,
    "formulas": 4.0,        # every computed table cell is a formula
    "reaches_apogee": 4.0,  # the table runs past apogee
    "apogee": 20.0, "apogee_time": 4.0, "max_speed": 4.0, "max_acc": 4.0,
    "behaviour": 8.0,       # run again on other inputs, the table follows the reference
}
WEB_CHECKS = {
    "inputs": 2.0, "parameters": 1.0,
    "time": 3.0, "rho": 2.0, "drag": 3.0, "thrust": 2.0, "mass": 3.0, "net": 2.0,
    "acc": 2.0, "speed": 6.0, "alt": 6.0, "formulas": 3.0,
    "apogee": 12.0, "apogee_time": 3.0, "max_speed": 3.0,
    "behaviour": 6.0,
}
SIMPLIFIED_CHECKS = {"inputs": 1.0, "result": 2.0, "apogee": 4.0}
FM_CHECKS = {"inputs": 1.0, "result": 2.0, "apogee": 4.0}
FIELDLOG_CHECKS = {"statistic": 1.0}
COMPARISON_CHECKS = {"row": 1.0}


@dataclass(frozen=True)
class Rubric:
    """Which parts are graded and the weight of each (points)."""

    parts: tuple = DEFAULT_PARTS
    weights: tuple = tuple(DEFAULT_WEIGHTS.items())

    @property
    def weight(self) -> dict:
        return dict(self.weights)

    def with_parts(self, parts) -> "Rubric":
        return Rubric(tuple(parts), self.weights)

    def with_weights(self, weights: dict) -> "Rubric":
        return Rubric(self.parts, tuple(dict(self.weight, **weights).items()))


def parse_parts(text: str | list | tuple) -> tuple:
    """'numerical,simplified' -> ('simplified', 'numerical') in rubric order."""
    items = [t.strip().lower() for t in (text.split(",") if isinstance(text, str) else text)]
    items = [t for t in items if t]
    if not items:
        raise RubricError("no parts given; parts are " + ", ".join(PART_KEYS))
    if items == ["all"]:
        return PART_KEYS
    out = set()
    for t in items:
        if t not in ALIASES:
            raise RubricError(f"unknown part {t!r}; parts are {', '.join(PART_KEYS)}")
        out.add(ALIASES[t])
    return tuple(p for p in PART_KEYS if p in out)


#: The largest weight a part may have, in points (NaN and infinity are no weight either).
MAX_WEIGHT = 1e6


def load_rubric(path: str | Path, base: Rubric | None = None) -> Rubric:
    """A weights/rubric TOML file: ``[weights]`` part weights (points), ``[parts]`` the parts
    graded (``numerical = true``, or a number: graded with that weight; 0 or false: not
    graded). Parts not listed in ``[parts]`` are not graded when the table is there."""
    base = base or Rubric()
    try:
        data = tomllib.loads(read_text(path, "weights"))
    except tomllib.TOMLDecodeError as e:
        raise RubricError(f"weights {path} is not valid TOML: {e}") from None
    weights = dict(base.weight)
    table = data.get("weights", {} if "parts" in data else data)
    if not isinstance(table, dict):
        raise RubricError(f"weights {path}: [weights] must be a table")
    for k, v in table.items():
        key = ALIASES.get(k, k)
        if key not in DEFAULT_WEIGHTS:
            raise RubricError(f"weights {path}: unknown category {k!r}; categories are "
                              f"{', '.join(DEFAULT_WEIGHTS)}")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 <= v <= MAX_WEIGHT:
            raise RubricError(f"weights {path}: {k} = {v!r}: it must be a number from 0 to "
                              f"{MAX_WEIGHT:g}")
        weights[key] = float(v)
    parts = base.parts
    if "parts" in data:
        pt = data["parts"]
        if not isinstance(pt, dict):
            raise RubricError(f"weights {path}: [parts] must be a table")
        chosen = []
        for k, v in pt.items():
            key = ALIASES.get(k.lower())
            if key is None:
                raise RubricError(f"weights {path}: unknown part {k!r}; parts are "
                                  f"{', '.join(PART_KEYS)}")
            if isinstance(v, bool):
                if v:
                    chosen.append(key)
            elif isinstance(v, (int, float)) and 0 <= v <= MAX_WEIGHT:
                if v > 0:
                    chosen.append(key)
                    weights[key] = float(v)
            else:
                raise RubricError(f"weights {path}: parts.{k} = {v!r}: it must be true, false "
                                  f"or a number from 0 to {MAX_WEIGHT:g}")
        if not chosen:
            raise RubricError(f"weights {path}: [parts] grades no part")
        parts = tuple(p for p in PART_KEYS if p in chosen)
    return Rubric(parts, tuple(weights.items()))


def load_weights(path: str | Path) -> dict:
    """The weights of a TOML file as a plain {part: points} dict (for ``Report.score``)."""
    return load_rubric(path).weight
