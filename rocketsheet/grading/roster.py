"""The class roster: one row per team, its own inputs, and a workbook per team.

A roster is a CSV with a ``team`` column (the id, also the file name) and a ``name`` column,
and optionally any input as a column named by its option (``rest-mass``, ``burn-time``, ... as
``rocketsheet inputs`` lists them, in the same SI units) that overrides the assignment's value
for that team; an empty cell keeps the assignment's value. ``members``, ``email``, ``section``
``student_ids`` (LMS ids, separated by ``;``) and ``rocket_id`` (the team's rocket in the
field log, Table 1, for its measured apogee) are informative columns.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InvalidInputs, RosterError
from ..model.params import Inputs, Scenario
from ..xlsx.textfile import read_text
from . import integrity

#: A team id: also a file name, so letters, digits, '.', '_' and '-' only, up to 40 characters.
TEAM_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,39}$")
INFO_COLUMNS = ("members", "email", "section", "student_ids", "rocket_id")
MAX_TEAMS = 5000
#: Inputs field name by CLI option name (``rest-mass`` -> ``rest_mass_kg``).
OPTION_FIELDS = {f.metadata["cli"]: f for f in dataclasses.fields(Inputs)}


@dataclass(frozen=True)
class Team:
    team: str                     #: the id
    name: str
    overrides: dict               #: Inputs field name -> value, in SI units
    student_ids: tuple = ()
    info: dict = field(default_factory=dict)

    @property
    def members(self) -> tuple:
        """The members' names (the roster's ``members`` column, separated by ``;``)."""
        return tuple(x.strip() for x in str(self.info.get("members") or "").split(";")
                     if x.strip())


@dataclass(frozen=True)
class Roster:
    teams: tuple                  #: Team, in roster order
    base: Scenario                #: the assignment's scenario
    assignment: str               #: signed into every token

    def get(self, team_id: str | None) -> Team | None:
        if team_id is None:
            return None
        for t in self.teams:
            if t.team.lower() == str(team_id).lower():
                return t
        return None

    def scenario(self, team: Team) -> Scenario:
        """The assignment's scenario (same name) with the team's overrides applied to every
        method."""
        if not team.overrides:
            return self.base
        return self.base.map(lambda p: p.replace(**team.overrides))

    def signed_inputs(self, team: Team) -> dict:
        s = self.scenario(team)
        return {"simplified": s.simplified.as_dict(), "numerical": s.numerical.as_dict(),
                "web_numerical": s.web_numerical.as_dict()}

    def token(self, secret: bytes, team: Team) -> str:
        return integrity.make_token(secret, team.team, self.signed_inputs(team), self.assignment)


def _convert(f: dataclasses.Field, text: str, where: str):
    if isinstance(f.default, str):
        return text
    try:
        return float(text)
    except ValueError:
        raise RosterError(f"{where}: {f.metadata['cli']} must be a number in "
                          f"{f.metadata['unit'] or 'no unit'}, not {text[:40]!r}") from None


def parse_roster(text: str, base: Scenario, assignment: str | None = None,
                 where: str = "roster") -> Roster:
    """A roster from CSV text; every team's inputs are validated here."""
    rows = list(csv.reader(io.StringIO(text.lstrip("\ufeff"))))
    rows = [r for r in rows if any(c.strip() for c in r)]
    if not rows:
        raise RosterError(f"{where} is empty: it needs a header with team and name columns")
    head = [h.strip().lower() for h in rows[0]]
    for need in ("team", "name"):
        if need not in head:
            raise RosterError(f"{where} has no {need!r} column (the header is "
                              f"{', '.join(head)[:120]})")
    for h in head:
        if h not in ("team", "name") + INFO_COLUMNS and h not in OPTION_FIELDS:
            raise RosterError(f"{where}: unknown column {h[:40]!r}; an input column is named by "
                              "its option (see `rocketsheet inputs`), e.g. rest-mass")
    if len(set(head)) != len(head):
        raise RosterError(f"{where}: a column appears twice in the header")
    if len(rows) - 1 > MAX_TEAMS:
        raise RosterError(f"{where} has {len(rows) - 1} teams, more than {MAX_TEAMS}")
    teams, seen = [], set()
    for n, row in enumerate(rows[1:], start=2):
        cells = {h: (row[i].strip() if i < len(row) else "") for i, h in enumerate(head)}
        tid = cells["team"]
        here = f"{where} line {n}"
        if not TEAM_ID.match(tid):
            raise RosterError(f"{here}: team id {tid[:40]!r} must be 1-40 letters, digits, "
                              "'.', '_' or '-' (it names the team's files)")
        if tid.lower() in seen:
            raise RosterError(f"{here}: team {tid} appears twice")
        seen.add(tid.lower())
        overrides = {}
        for h, v in cells.items():
            if h in OPTION_FIELDS and v:
                f = OPTION_FIELDS[h]
                overrides[f.name] = _convert(f, v, f"{here}, team {tid}")
        ids = tuple(x.strip() for x in cells.get("student_ids", "").split(";") if x.strip())
        team = Team(tid, cells["name"], overrides, ids,
                    {h: cells[h] for h in INFO_COLUMNS if h in cells and h != "student_ids"})
        teams.append(team)
    if not teams:
        raise RosterError(f"{where} lists no teams")
    roster = Roster(tuple(teams), base, assignment or base.name)
    for t in teams:
        try:
            roster.scenario(t)
        except InvalidInputs as e:
            raise RosterError(f"{where}, team {t.team}: {e}") from None
    return roster


def load_roster(path: str | Path, base: Scenario, assignment: str | None = None) -> Roster:
    return parse_roster(read_text(path, "roster"), base, assignment,
                        where=f"roster {Path(path).name}")


# ------------------------------------------------------------------------------------------
# Building


@dataclass(frozen=True)
class Built:
    team: str
    template: Path
    key: Path | None


def roster_targets(roster: Roster, outdir: Path, keys: bool) -> list[tuple[Team, Path, Path | None]]:
    """Where each team's files go: DIR/<team>.xlsx, and DIR/keys/<team>.xlsx for keys."""
    return [(t, outdir / f"{t.team}.xlsx", (outdir / "keys" / f"{t.team}.xlsx") if keys else None)
            for t in roster.teams]


def _sheet_methods():
    """Each method sheet and the scenario inputs its figure uses (as the builder writes them)."""
    from ..sheets import layout
    return ((layout.SIMPLIFIED, "simplified"), (layout.NUMERICAL, "numerical"),
            (layout.FEHSKENS_MALEWICKI, "numerical"), (layout.WEB_NUMERICAL, "web_numerical"))


def structure_key(scenario: Scenario, student: bool) -> tuple:
    """What a built workbook depends on besides its input cells and its table lengths: the
    kind, the time steps and thrust cut-offs (formulas, keywords) and the text inputs (column
    widths)."""
    texts = tuple(getattr(getattr(scenario, m), f.name) for m in ("simplified", "numerical",
                                                                   "web_numerical")
                  for f in dataclasses.fields(Inputs) if isinstance(f.default, str))
    return (student, scenario.numerical.dt_s, scenario.web_numerical.dt_s, texts)


def table_lengths(scenario: Scenario) -> tuple[int, int]:
    """Rows of the Numerical and Web Numerical tables the builder gives a scenario."""
    from ..sheets import layout
    from ..sheets.builder import table_rows
    return (table_rows(layout.NUMERICAL, scenario.numerical),
            table_rows(layout.WEB_NUMERICAL, scenario.web_numerical))


def plan_builds(roster: Roster) -> dict[str, str]:
    """Team id -> the team whose built workbook it reuses.

    Teams of one structure share the workbook of the team with the longest tables, as long as
    both its tables are at least as long as theirs: a longer table only runs further past
    apogee (the validator checks every row, whatever the length).
    """
    groups: dict = {}
    for t in roster.teams:
        s = roster.scenario(t)
        groups.setdefault(structure_key(s, False), []).append((table_lengths(s), t.team))
    plan: dict[str, str] = {}
    for members in groups.values():
        leaders: list = []
        for lengths, tid in sorted(members, key=lambda m: m[0], reverse=True):
            lead = next((lt for lt in leaders if lt[0][0] >= lengths[0] and
                         lt[0][1] >= lengths[1]), None)
            if lead is None:
                leaders.append((lengths, tid))
                lead = leaders[-1]
            plan[tid] = lead[1]
    return plan


def set_inputs(wb, scenario: Scenario) -> None:
    """Write a scenario's inputs into the input cells of a built workbook: the method
    sheets' (their layouts) and the Flights sheet's (the Numerical inputs, as the builder
    gives them; sheets/flights.py)."""
    from ..sheets import flights
    for L, method in _sheet_methods():
        ws = wb[L.title]
        p = getattr(scenario, method)
        for c in L.inputs():
            if c.param is not None:
                ws[c.ref].value = getattr(p, c.param)
    if flights.TITLE in wb.sheetnames:
        ws = wb[flights.TITLE]
        for c in flights.INPUTS:
            if c.param is not None and c.formula is None:
                ws[c.ref].value = getattr(scenario.numerical, c.param)


def build_roster(roster: Roster, outdir: str | Path, secret: bytes, keys: bool = False,
                 force: bool = False, progress=None, reuse: bool = True) -> list[Built]:
    """One stamped student template (and answer key) per team, written atomically.

    Every target is checked before the first file is written, so a refused run leaves
    nothing half done. With ``reuse``, one workbook is built per kind and table structure
    (:func:`structure_key`) and only its input cells change from team to team.
    """
    from ..sheets.builder import build_workbook, write_workbook
    from ..errors import OutputExists
    outdir = Path(outdir)
    targets = roster_targets(roster, outdir, keys)
    if not force:
        for _, tpl, key in targets:
            for p in (tpl, key):
                if p is not None and p.exists():
                    raise OutputExists(f"{p} exists; use --force to overwrite it")
    outdir.mkdir(parents=True, exist_ok=True)
    if keys:
        (outdir / "keys").mkdir(exist_ok=True)
    out = []
    plan = plan_builds(roster) if reuse else {}
    built: dict = {}          # (leader team, student) -> (workbook, its own title)
    for team, tpl, key in targets:
        scenario = roster.scenario(team)
        token = roster.token(secret, team)
        for student, path in ((True, tpl), (False, key)):
            if path is None:
                continue
            if reuse:
                lead = (plan[team.team], student)
                if lead not in built:
                    wb = build_workbook(roster.scenario(roster.get(plan[team.team])),
                                        student=student)
                    built[lead] = (wb, wb.properties.title or "")
                wb, title = built[lead]
                set_inputs(wb, scenario)
            else:
                wb = build_workbook(scenario, student=student)
                title = wb.properties.title or ""
            integrity.stamp_workbook(wb, team.team, token)
            wb.properties.title = title + f" - team {team.team}"
            write_workbook(wb, path, force=force)
        out.append(Built(team.team, tpl, key))
        if progress:
            progress(team.team)
    return out


def build_for_roster(roster_file, scenario: Scenario, outdir, secret_file=None,
                     assignment: str | None = None, keys: bool = False,
                     force: bool = False) -> str:
    """`build --roster`: every team's files into ``outdir``; the line that says so (a
    RocketsheetError for a bad roster or secret, or a folder that cannot be written)."""
    from .integrity import load_secret
    r = load_roster(roster_file, scenario, assignment)
    try:
        built = build_roster(r, outdir, load_secret(secret_file), keys=keys, force=force)
    except OSError as e:
        raise RosterError(f"cannot write into {outdir}: {e.strerror}") from None
    return (f"wrote {len(built)} team template(s)"
            + (f" and {len(built)} answer key(s)" if keys else "")
            + f" into {outdir} (assignment {r.assignment!r})")


# ------------------------------------------------------------------------------------------
# Whose submission is this?


def team_from_name(roster: Roster, filename: str, student_id: str | None = None) -> Team | None:
    """The team a submitted file name points to: the stem is a team id, contains exactly one
    team id as a word, or carries an LMS student id listed in the roster."""
    stem = Path(filename).stem
    exact = roster.get(stem)
    if exact:
        return exact
    if student_id:
        for t in roster.teams:
            if student_id in t.student_ids:
                return t
    hits = []
    for t in roster.teams:
        if re.search(rf"(?<![A-Za-z0-9]){re.escape(t.team)}(?![A-Za-z0-9])", stem, re.I):
            hits.append(t)
    if len(hits) > 1:   # "team1" and "team10": keep the longest id that matched
        longest = max(len(t.team) for t in hits)
        hits = [t for t in hits if len(t.team) == longest]
    return hits[0] if len(hits) == 1 else None
