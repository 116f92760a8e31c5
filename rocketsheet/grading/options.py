"""What a `grade` run is asked to do, as one value, and the run itself.

:class:`GradeOptions` holds every option of the command under the command's own names, so the
command line builds it in one call; :func:`run_grade` turns it into the course policy (the
roster and secret, the rubric, the feedback pages, the LMS gradebook, the copies, Gradescope)
and grades. Nothing here prints: the run's text and exit code come back in a
:class:`GradeRun`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from ..errors import GradeError, PresetError
from ..model.params import cli_message
from .report import ABS_TOL, REL_TOL, SCHEME_REL_TOL, Tolerances

#: Exit codes of a run (the command line's, README "Exit codes").
EXIT_OK, EXIT_FAILED, EXIT_UNUSABLE, EXIT_INTERNAL = 0, 1, 2, 3


def rubric_of(parts: str | None, weights: str | None):
    """The rubric of --weights and --parts (a RubricError for a bad one)."""
    from .rubric import Rubric, load_rubric, parse_parts
    rubric = load_rubric(weights) if weights else Rubric()
    return rubric.with_parts(parse_parts(parts)) if parts else rubric


def assignment_scenario(preset: str | None, config: str | None):
    """The assignment's scenario of --preset/--config (GradeError naming the option)."""
    from ..xlsx.textfile import load_scenario
    try:
        return load_scenario(preset, config, {})
    except PresetError as e:
        raise GradeError(cli_message(e.inputs_error) if e.inputs_error else str(e)) from None


def course_options(roster, secret_file, assignment, preset, config, team=None):
    """The course options of validate/grade: the roster against the assignment's scenario,
    the course secret, and with ``team`` the team every file is checked against (a
    RocketsheetError for a bad roster, secret or team)."""
    from .integrity import load_secret
    from .roster import load_roster
    from .submission import CourseOptions
    r = load_roster(roster, assignment_scenario(preset, config), assignment)
    secret = load_secret(secret_file)
    if team is not None and r.get(team) is None:
        raise GradeError(f"--team {team}: no such team in the roster")
    return CourseOptions(r, secret, r.get(team).team if team else None)


@dataclass(frozen=True)
class ValidateOptions:
    """Every option of `rocketsheet validate`, named as the command names them."""

    engine: str = "auto"
    rel_tol: float = REL_TOL
    abs_tol: float = ABS_TOL
    scheme_tol: float = SCHEME_REL_TOL
    convert_ods: bool = False
    timeout: float = 60.0               #: seconds the file may take
    memory_mb: int = 2048               #: resident memory the file may use, MB
    as_json: bool = False
    roster: str | None = None
    secret_file: str | None = None
    assignment: str | None = None
    preset: str | None = None
    config: str | None = None
    team: str | None = None
    parts: str | None = None
    weights: str | None = None
    no_expected: bool = False


@dataclass(frozen=True)
class GradeOptions:
    """Every option of `rocketsheet grade`, named as the command names them."""

    paths: tuple = ()
    output: str = "grades.csv"
    engine: str = "auto"
    rel_tol: float = REL_TOL
    abs_tol: float = ABS_TOL
    scheme_tol: float = SCHEME_REL_TOL
    convert_ods: bool = False
    jobs: int | None = None
    timeout: float = 60.0               #: seconds one file may take
    memory_mb: int = 2048               #: resident memory one file may use, MB
    parts: str | None = None
    weights: str | None = None
    regrade: bool = False
    roster: str | None = None
    secret_file: str | None = None
    assignment: str | None = None
    preset: str | None = None
    config: str | None = None
    feedback_dir: str | None = None
    no_expected: bool = False
    gradescope: bool = False
    submission_dir: str = "/autograder/submission"
    results_path: str = "/autograder/results/results.json"
    metadata: str | None = None         #: submission_metadata.json [beside submission_dir]
    lms: str | None = None
    lms_output: str | None = None
    lms_column: str = "Rocket apogee"
    points: float = 100.0
    copies: bool = True
    plain_integrity: bool = False       #: a failed token/team-input check holds no score

    @property
    def tolerances(self) -> Tolerances:
        return Tolerances(self.rel_tol, self.abs_tol, self.scheme_tol)


@dataclass(frozen=True)
class GradeRun:
    """What a run says: the text for the terminal, its exit code, and the error line (one
    line, for stderr) when the code is not 0."""

    text: str = ""
    exit_code: int = EXIT_OK
    error: str = ""


def run_validate(path: str, opts: ValidateOptions) -> "GradeRun":
    """Validate one file in a limited worker: the report's text (exit code 0 or 1), or the
    reason it could not be checked (exit code 2, or 3 for a bug of ours, with the failure
    as a JSON report in ``text`` under --json)."""
    import json

    from .outcome import validate_course_isolated, validate_isolated
    from .report import validation_json, validation_text
    tol = Tolerances(opts.rel_tol, opts.abs_tol, opts.scheme_tol)
    rubric = rubric_of(opts.parts, opts.weights)
    expected = not opts.no_expected
    if opts.roster:     # against the team's own inputs and token
        course = course_options(opts.roster, opts.secret_file, opts.assignment, opts.preset,
                                opts.config, opts.team)
        out = validate_course_isolated(path, opts.engine, tol, course, opts.as_json,
                                       rubric=rubric, expected=expected,
                                       timeout_s=opts.timeout, memory_mb=opts.memory_mb)
    else:
        def render(rep):
            return rep.passed, (json.dumps(validation_json(rep, expected=expected), indent=2)
                                if opts.as_json else validation_text(rep, expected=expected))
        out = validate_isolated(path, opts.engine, tol, opts.convert_ods,
                                timeout_s=opts.timeout, memory_mb=opts.memory_mb,
                                render=render, rubric=rubric)
    if out.kind != "ok":
        text = json.dumps({"file": path, "passed": False, "checks": [],
                           "apogee_m": {"found": None, "expected": None}, "warnings": [],
                           "errors": [out.message], "kind": out.kind},
                          indent=2) if opts.as_json else ""
        return GradeRun(text, EXIT_INTERNAL if out.is_bug else EXIT_UNUSABLE, out.message)
    passed, text = out.value
    return GradeRun(text, EXIT_OK if passed else EXIT_FAILED)


def run_grade(opts: GradeOptions, on_progress=None, on_wait=None) -> GradeRun:
    """Grade as ``opts`` asks; ``on_progress(done, total)`` as files finish, ``on_wait(line)``
    if another run holds the grade sheet (this one waits for it). Raises a
    RocketsheetError for a bad option or grader-side file (exit code 2)."""
    rubric = rubric_of(opts.parts, opts.weights)
    tol = opts.tolerances
    course = after = None
    if opts.roster:
        course = dataclasses.replace(
            course_options(opts.roster, opts.secret_file, opts.assignment, opts.preset,
                           opts.config), hold_integrity=not opts.plain_integrity)
    if opts.gradescope:
        from .gradescope import run_gradescope
        if opts.paths:
            raise GradeError("--gradescope reads --submission-dir; give no PATHS")
        return GradeRun(run_gradescope(opts.submission_dir, opts.results_path, opts.engine,
                                       tol, course, opts.no_expected, rubric,
                                       metadata_path=opts.metadata, timeout_s=opts.timeout,
                                       memory_mb=opts.memory_mb))
    if not opts.paths:
        raise GradeError("give the files or folders to grade (or --gradescope)")
    if opts.feedback_dir or opts.lms or opts.copies or course:
        from .course import BatchOutputs
        from .submission import CourseOptions
        course = dataclasses.replace(course or CourseOptions(), lms=opts.lms,
                                     regrade_all=bool(opts.feedback_dir or opts.lms
                                                      or opts.roster))
        beside = Path(opts.output).parent
        lms_output = (Path(opts.lms_output) if opts.lms_output else
                      (beside / f"{opts.lms}-grades.csv" if opts.lms else None))
        after = BatchOutputs(Path(opts.feedback_dir) if opts.feedback_dir else None,
                             opts.no_expected, opts.lms, lms_output, opts.lms_column,
                             opts.points, beside / "similar.csv" if opts.copies else None,
                             course.roster)
        if opts.copies:
            from .similarity import check_similar_target
            check_similar_target(beside / "similar.csv")
    from .batch import grade_batch
    try:
        result = grade_batch(opts.paths, opts.output, engine=opts.engine, tol=tol,
                             jobs=opts.jobs, timeout_s=opts.timeout, memory_mb=opts.memory_mb,
                             weights=rubric, regrade=opts.regrade,
                             convert_ods=opts.convert_ods, on_progress=on_progress,
                             course=course, after=after, on_wait=on_wait)
    except OSError as e:                    # course outputs not writable
        raise GradeError(str(e)) from None
    bugs = result.internal_errors
    if bugs:
        return GradeRun(result.summary(), EXIT_INTERNAL, (
            f"internal error (a bug in rocketsheet) while checking {len(bugs)} file(s): "
            f"{', '.join(bugs[:3])}{', ...' if len(bugs) > 3 else ''}; see the error column "
            f"of {opts.output}"))
    failed = after.failed if after is not None else []
    if failed:
        return GradeRun(result.summary(), EXIT_INTERNAL, (
            f"internal error (a bug in rocketsheet): {len(failed)} page(s) could not be "
            "drawn and were written without their content; every other page, the summary "
            "and every export were written (listed above)"))
    return GradeRun(result.summary())
