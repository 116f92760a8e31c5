"""One submission, checked for the course: validation, its team, token and copy evidence.

:func:`check_submission` is what a grading worker runs for a file when course features are on:
the validator's report, plus the checks against the team's own inputs and token (with a
roster), plus what the batch-level features need later (the altitude and speed series for the
feedback chart, the structural fingerprint of grading/structure.py, and the document
metadata).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

from ..errors import InvalidInputs, NoSolution
from ..model import solver
from ..model.params import Inputs
from . import integrity, structure
from .roster import Roster, Team, team_from_name

#: Points of a chart series kept (longer tables are thinned evenly).
MAX_SERIES_POINTS = 400
#: Relative difference under which a number typed in a file is the team's value.
INPUT_REL_TOL = 1e-9


@dataclass(frozen=True)
class CourseOptions:
    """What the course features need of each file."""

    roster: Roster | None = None
    secret: bytes | None = None
    team: str | None = None          #: the team the file belongs to (else from its name)
    student_id: str | None = None    #: an LMS id from the file name, to match roster student_ids
    lms: str | None = None           #: "canvas" or "moodle": how file names carry student ids
    regrade_all: bool = True         #: every file needs its report (feedback, LMS, roster)
    #: a failed token or team-input check holds the recorded score for review (Gradescope 0,
    #: the LMS cell blank, the reason given); False: a plain failed check, worth no points
    hold_integrity: bool = True

    def for_file(self, path) -> "CourseOptions":
        """These options for one file: its LMS student id read from its name."""
        if self.lms is None:
            return self
        from .lms import parse_name
        return dataclasses.replace(self, student_id=parse_name(self.lms, str(path)).student_id)


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _fmt(v) -> str:
    return f"{v:.6g}" if _num(v) else ("empty" if v is None else repr(v)[:60])


#: The inputs compared with a team's values: (Inputs field or derived quantity, label, unit,
#: the input roles whose cell is cited). The launch mass is compared whole, so a team that
#: types it directly instead of rest + payload is not "changed".
COMPARED_INPUTS = (
    ("launch_mass_kg", "launch mass", "kg", ("m0", "rest", "payload")),
    ("propellant_mass_kg", "propellant mass", "kg", ("mp", "mb")),
    ("diameter_m", "diameter", "m", ("diameter", "radius", "area")),
    ("drag_coefficient", "Cd", "", ("cd",)),
    ("air_density_kgm3", "air density", "kg/m^3", ("rho",)),
    ("g_mps2", "g", "m/s^2", ("g",)),
    ("total_impulse_ns", "impulse", "N s", ("impulse", "thrust")),
    ("burn_time_s", "burn time", "s", ("burn_time",)),
    ("dt_s", "time step", "s", ("dt",)),
)


def read_file_inputs(rep) -> list[tuple]:
    """(quantity, label, unit, Found or None, value) of the Numerical sheet's inputs, as the
    validator read them (by their role in the formulas) and ran the reference on."""
    p = rep.inputs_used.get("numerical")
    if p is None:
        return []
    cells = rep.input_cells.get("numerical", {})
    compared = COMPARED_INPUTS
    if "rest" in cells and "payload" in cells:      # the paper's breakdown: each on its own
        compared = (("rest_mass_kg", "mass at rest", "kg", ("rest",)),
                    ("payload_mass_kg", "payload mass", "kg", ("payload",))) + compared[1:]
    out = []
    for quantity, label, unit, roles in compared:
        found = next((cells[r] for r in roles if r in cells), None)
        out.append((quantity, label, unit, found, getattr(p, quantity)))
    return out


def _same(found, expected) -> bool:
    if isinstance(expected, str):
        return isinstance(found, str) and found.strip().lower() == expected.strip().lower()
    return _num(found) and abs(found - expected) <= max(1e-12, INPUT_REL_TOL * abs(expected))


_TOKENS: dict = {}


def _tokens(roster: Roster, secret: bytes) -> dict[str, str]:
    """Every team's token, computed once per roster and secret."""
    key = (id(roster), secret)
    if key not in _TOKENS:
        _TOKENS.clear()
        _TOKENS[key] = {t.team: roster.token(secret, t) for t in roster.teams}
    return _TOKENS[key]


def token_status(roster: Roster, secret: bytes, team: Team,
                 stamp: integrity.Stamp) -> tuple[str, str | None]:
    """("ok" | "missing" | "other team" | "altered", the team the token belongs to)."""
    tokens = _tokens(roster, secret)
    values = [v for v in (stamp.token_property, stamp.token_name) if v]
    if not values:
        return "missing", None
    owners = []
    for v in values:
        owners.append(next((tid for tid, tok in tokens.items()
                            if integrity.tokens_equal(tok, v)), None))
    if all(o == team.team for o in owners) and stamp.consistent:
        return "ok", team.team
    other = next((o for o in owners if o and o != team.team), None)
    if other:
        return "other team", other
    return "altered", None


def roster_checks(rep, inputs_found: list, stamp: integrity.Stamp, roster: Roster,
                  secret: bytes, team: Team | None, how: str) -> dict:
    """Add the token check and one input check per sheet against the team's values."""
    if team is None:
        claim = f"team id {stamp.team!r}" if stamp.team else "no team id"
        rep.add("Roster: team", None, None, None, stamp.team, False,
                f"not matched to any roster team: the file name names none and the file carries "
                f"{claim}", category="integrity", part="integrity")
        return {"team": None, "token": "not checked", "token_team": None, "input_changes": []}
    status, owner = token_status(roster, secret, team, stamp)
    t = team.team
    msg = {
        "ok": f"integrity token of team {t}",
        "missing": (f"no integrity token (document property {integrity.PROP_TOKEN}, hidden "
                    f"name {integrity.NAME_TOKEN}): not built from team {t}'s template, or the "
                    "token was removed"),
        "other team": (f"the integrity token belongs to team {owner}, not team {t}: the "
                       f"workbook was built for team {owner}"),
        "altered": ("the integrity token is altered: it matches no team of the roster (or the "
                    "roster's inputs changed since the files were built)"),
    }[status]
    rep.add("Roster: integrity token", None, None, f"team {t}",
            f"team {owner}" if owner else status, status == "ok", msg, category="integrity", part="integrity")
    reference = roster.scenario(team).numerical
    changes, bad = [], []
    for quantity, label, unit, f, value in inputs_found:
        expected = getattr(reference, quantity)
        if _same(value, expected):
            continue
        where = f" ({f.where})" if f is not None else ""
        bad.append((f, value, expected, f"{label}{where} is {_fmt(value)} {unit}".rstrip()
                    + f"; team {t}'s value is {_fmt(expected)} {unit}".rstrip()))
        changes.append({"sheet": f.sheet if f else None, "cell": f.ref if f else None,
                        "input": quantity, "found": value if _num(value) else None,
                        "expected": expected})
    if not inputs_found:
        rep.add("Numerical: team inputs", None, None, None, None, False,
                "the Numerical sheet's inputs were not found, so they cannot be compared with "
                f"team {t}'s", category="integrity", part="integrity")
    elif not bad:
        rep.add("Numerical: team inputs", None, None, None, None, True,
                f"the inputs are team {t}'s", category="integrity", part="integrity")
    else:
        f, value, expected, _ = bad[0]
        rep.add("Numerical: team inputs", f.sheet if f else None, f.ref if f else None,
                expected, value, False,
                f"{len(bad)} input(s) changed from team {t}'s values: "
                + "; ".join(b[3] for b in bad), category="integrity", part="integrity")
    return {"team": t, "team_from": how, "token": status, "token_team": owner,
            "input_changes": changes}


def _thin(xs: list, n: int = MAX_SERIES_POINTS) -> list:
    if len(xs) <= n:
        return xs
    step = (len(xs) - 1) / (n - 1)
    return [xs[round(i * step)] for i in range(n)]


def flight_series(ev, ft, reference: Inputs | None, flight=None) -> dict:
    """The file's altitude and speed by time (the Numerical table ``ft`` the validator found)
    and the reference's: ``flight`` (the flight the validator compared the table with, a
    thrust curve's included) when given, else the constant-thrust flight of ``reference``."""
    out: dict = {}
    if ft is not None and any(x is not None for x in ft.column("time")):
        pts = []
        get = (lambda x: ev.get(*x) if x is not None else None)
        for tc, hc, vc in zip(ft.column("time"), ft.column("height"), ft.column("speed")):
            t, h, v = get(tc), get(hc), get(vc)
            if _num(t):
                pts.append((float(t), float(h) if _num(h) else None,
                            float(v) if _num(v) else None))
        pts = _thin(pts)
        out["found"] = {"time_s": [p[0] for p in pts], "height_m": [p[1] for p in pts],
                        "speed_mps": [p[2] for p in pts]}
    r = flight
    if r is None and reference is not None:
        try:
            r = solver.numerical(reference)
        except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError, OverflowError):
            r = None
    if r is not None:
        idx = _thin(list(range(len(r.time_s))))
        out["reference"] = {"time_s": [float(r.time_s[i]) for i in idx],
                            "height_m": [float(r.height_m[i]) for i in idx],
                            "speed_mps": [float(r.speed_mps[i]) for i in idx],
                            "apogee_m": float(r.apogee_m)}
    return out


def measured_apogee_m(rocket_id: str) -> float | None:
    """Mean apogee of the field log's launches of one rocket (Table 1), m; None if none."""
    from ..model.fieldlog import read_field_log
    if not rocket_id:
        return None
    hits = [ln.values["apogee_m"] for ln in read_field_log()
            if ln.rocket_id.strip().lower() == rocket_id.strip().lower()
            and ln.values["apogee_m"] is not None]
    return sum(hits) / len(hits) if hits else None


def _file_reference(rep) -> Inputs | None:
    """The Numerical sheet's inputs as the validator read them (its reference flight)."""
    return rep.inputs_used.get("numerical")


def check_submission(path: str | Path, engine: str = "auto", tol=None,
                     options: CourseOptions = CourseOptions(), rubric=None):
    """(report, course extras) of one file, checked by the one validator
    (``grading.validate``) with the course checks looking at the same evaluation. Raises
    what the validator raises."""
    from .. import grading
    path = Path(path)
    tol = tol or grading.Tolerances()

    def inspect(wb, ev, rep):
        extras = _course_extras(path, wb, ev, rep, options)
        scenario = extras.pop("_scenario", None)
        if scenario is None:
            return extras, rep
        # graded on the team's own inputs: a changed input cannot hide a mistake
        from .substitute import regrade
        rep2 = regrade(wb, ev, rep, scenario, tol, rubric, grading.validate_workbook)
        if rep2 is None:
            return extras, rep
        return extras, rep2
    _, (extras, rep) = grading.validate(path, engine, tol, rubric, inspect=inspect)
    return rep, extras


def _course_extras(path: Path, wb, ev, rep, options: CourseOptions) -> dict:
    """The team's token and inputs (added to ``rep`` as checks), the chart series, the
    fingerprint and the document metadata."""
    stamp, meta = integrity.read_stamp_and_metadata(path, wb.names)
    inputs_found = read_file_inputs(rep)
    extras: dict = {"stamp": {"team": stamp.team}, "metadata": dataclasses.asdict(meta)}
    reference = _file_reference(rep)
    flight = rep.reference_flights.get("numerical")   # the flight the validator compared with
    roster = options.roster
    if roster is not None and options.secret is not None:
        if options.team is not None:
            team, how = roster.get(options.team), "given"
        else:
            team, how = team_from_name(roster, path.name, options.student_id), "file name"
            if team is None and stamp.team:
                team, how = roster.get(stamp.team), "the file's team id"
        extras["roster"] = roster_checks(rep, inputs_found, stamp, roster, options.secret,
                                         team, how)
        if team is not None:
            extras["_scenario"] = roster.scenario(team)
            reference, flight = roster.scenario(team).numerical, None   # the team's inputs
            extras["roster"]["name"] = team.name
            measured = measured_apogee_m(team.info.get("rocket_id", ""))
            if measured is not None:
                extras["roster"]["measured_apogee_m"] = measured
            try:
                extras["roster"]["reference_apogee_m"] = solver.numerical(reference).apogee_m
            except (InvalidInputs, NoSolution, ValueError, ZeroDivisionError,
                    OverflowError):
                pass
        if options.hold_integrity:
            extras["held"] = held_reason(rep)
    extras["series"] = flight_series(ev, rep.tables.get("numerical"), reference, flight)
    extras["fingerprint"] = structure.fingerprint(wb, rep, getattr(ev, "shape_keys", None))
    return extras


def held_reason(rep) -> str:
    """Why the recorded score is held for review: the failed roster checks (team, token,
    team inputs) in one line, or "" when they passed."""
    failed = [c for c in rep.checks if c.part == "integrity" and not c.passed
              and c.name.startswith(("Roster:", "Numerical: team inputs"))]
    return "; ".join(f"{c.name}: {c.message}" for c in failed)


def submission_json(rep, extras: dict, expected: bool = True) -> dict:
    """The validate --json dict with the course extras under "course"."""
    from .report import validation_json
    d = validation_json(rep, expected=expected)
    d["course"] = extras
    return d


