"""The command line: thin wrappers over the library.

Exit codes: 0 success (and, for validate, every check passed); 1 a validated workbook has
failed checks; 2 a bad option, unusable inputs, or a file that cannot be read or evaluated
(any :class:`~rocketsheet.errors.RocketsheetError`); 3 an internal error (any other exception
inside rocketsheet: a bug).

Every line printed here passes through rocketsheet.xlsx.safetext (no escape sequences or control
characters from a student's file reach the terminal).
"""

from __future__ import annotations

import dataclasses
import errno
import os
import sys

# One BLAS thread unless the user says otherwise: nothing here multiplies large matrices,
# `grade` runs one worker per CPU, and starting OpenBLAS's thread pool cost about 0.07 s of
# CPU in every process (numpy is imported below, through the library).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
from typing import Any

import click

from .errors import PresetError, RocketsheetError, UnknownLaunch
from .model.params import THRUST_CUTOFFS, Inputs, cli_message

EXIT_OK, EXIT_FAILED, EXIT_UNUSABLE, EXIT_INTERNAL = 0, 1, 2, 3
#: An output that cannot be written for want of room: one line and exit code 2.
_DISK_FULL = (errno.ENOSPC, errno.EDQUOT, errno.EIO)


def _fail(message: str, code: int = EXIT_UNUSABLE) -> "click.exceptions.Exit":
    """One line on stderr (control characters removed, length capped) and exit code 2."""
    from .xlsx.safetext import terminal
    click.echo(f"Error: {terminal(message, 1000)}", err=True)
    return click.exceptions.Exit(code)


def _internal(e: Exception) -> "click.exceptions.Exit":
    """One line for an exception inside rocketsheet (a bug), and exit code 3."""
    from .grading.worker import origin
    text = str(e).splitlines()[0][:200] if str(e) else ""
    return _fail(f"internal error: {type(e).__name__}{': ' + text if text else ''}"
                 f"{origin(e)} (a bug in rocketsheet; please report it)", EXIT_INTERNAL)


class _Commands(click.Group):
    """Runs a command: a RocketsheetError it raises is one line and exit code 2, any other
    exception (a bug of ours) one line and exit code 3."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except PresetError as e:            # an input refused: named by its option (--dt)
            raise _fail(cli_message(e.inputs_error) if e.inputs_error else str(e)) from None
        except RocketsheetError as e:
            raise _fail(str(e)) from None
        except (click.exceptions.Exit, click.exceptions.Abort, click.ClickException):
            raise
        except OSError as e:
            if e.errno in _DISK_FULL or e.errno == errno.EPIPE:     # main() ends these
                raise
            raise _internal(e) from None
        except Exception as e:              # noqa: BLE001 - a bug, reported as one
            raise _internal(e) from None


def _echo(text: str) -> None:
    """Print text we laid out, which may quote a student's strings: no control characters."""
    from .xlsx.safetext import terminal_block
    click.echo(terminal_block(text))


def input_options(*, skip: tuple[str, ...] = ()):
    """One ``--NAME`` option per physical input, plus --preset and --config."""
    def decorate(func):
        for f in reversed(dataclasses.fields(Inputs)):
            if f.name in skip:
                continue
            cli, unit, doc = f.metadata["cli"], f.metadata["unit"], f.metadata["doc"]
            if f.name == "thrust_cutoff":
                kind: Any = click.Choice(THRUST_CUTOFFS)
            elif isinstance(f.default, str):
                kind = str
            else:
                kind = float
            unit_text = f" [{unit}]" if unit not in ("", "1") else ""
            func = click.option(f"--{cli}", f.name, type=kind, default=None,
                                help=f"Override: {doc}{unit_text}.")(func)
        func = click.option("--config", "config", type=click.Path(dir_okay=False),
                            help="A TOML file of inputs (same form as a scenario preset).")(func)
        func = click.option("--preset", "preset", default=None,
                            help="A scenario preset (see `rocketsheet presets`).")(func)
        return func
    return decorate


def _split_overrides(kwargs: dict) -> dict:
    names = set(Inputs.field_names())
    return {k: kwargs.pop(k) for k in list(kwargs) if k in names}


@click.group(cls=_Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="rocketsheet")
def cli() -> None:
    """Build, solve and grade the model-rocket apogee spreadsheets of the paper."""


@cli.command()
@input_options(skip=("burn_time_s",))
@click.option("--burn-time", "burn_times", type=float, multiple=True,
              help="Burn time Bt [s]; repeat for several columns (e.g. 2.16 and 1.65).")
@click.option("--motor", "motor_spec", default=None, metavar="FILE.eng|PRESET",
              help="Also fly a RASP thrust curve (a .eng file or a preset such as "
                   "Estes_D12) beside the constant thrust; it is also the physical "
                   "reference [default reference: Estes_D12].")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def solve(preset, config, burn_times, motor_spec, as_json, **kwargs):
    """Print Table 2: each method's apogee beside the paper's.

    Also each method's mass model, and the physical reference: a thrust curve (the
    shipped Estes D12, or --motor) with its propellant burned as the impulse is delivered."""
    from .model.compare import solve_columns
    from .model.report import solve_output
    from .xlsx.textfile import load_motor, load_scenario
    overrides = _split_overrides(kwargs)
    for bt in burn_times:
        if not bt > 0:
            raise _fail(f"--burn-time must be > 0 s, not {bt:g}")
    motor = load_motor(motor_spec) if motor_spec else None
    scenarios = ((bt, load_scenario(preset, config, dict(overrides, burn_time_s=bt)
                                    if bt is not None else overrides))
                 for bt in burn_times or (None,))
    columns, per_column = solve_columns(scenarios, motor)
    click.echo(solve_output(columns, motor, per_column, as_json))


@cli.command()
@input_options()
@click.option("--student", is_flag=True,
              help="Write the student template: results left empty and shaded.")
@click.option("-o", "--output", "output", type=click.Path(), default=None,
              help="Output file [default: output/rocketsheet.xlsx, or "
                   "output/rocketsheet-student.xlsx with --student].")
@click.option("--force", is_flag=True, help="Overwrite an existing output file.")
@click.option("--roster", type=click.Path(dir_okay=False),
              help="A roster CSV: one stamped student template per team (see README).")
@click.option("--outdir", type=click.Path(file_okay=False), default="output/roster",
              show_default=True, help="With --roster: the folder of the team files.")
@click.option("--key", "keys", is_flag=True,
              help="With --roster: also one answer key per team, in OUTDIR/keys/.")
@click.option("--secret-file", type=click.Path(dir_okay=False),
              help="The course secret of the integrity tokens [default: $ROCKETSHEET_SECRET].")
@click.option("--assignment", default=None,
              help="Assignment name signed into the tokens [default: the scenario name].")
@click.option("--motor", "motor_spec", default=None, metavar="FILE.eng|PRESET",
              help="Fly the Numerical sheet on a RASP thrust curve (a .eng file or a preset "
                   "such as Estes_D12).")
def build(preset, config, student, output, force, roster, outdir, keys, secret_file,
          assignment, motor_spec, **kwargs):
    """Write the workbook: answer key (default) or student template.

    With --roster: one student template per team (and with --key one answer key), each
    stamped with the team id and an integrity token.
    """
    from .sheets.builder import build_workbook, write_workbook
    from .xlsx.textfile import load_motor, load_scenario
    scenario = load_scenario(preset, config, _split_overrides(kwargs))
    motor = load_motor(motor_spec) if motor_spec else None
    if roster:      # course: a workbook per roster team
        from .grading.roster import build_for_roster
        if output or student or motor:
            raise _fail("--roster writes one file per team into --outdir; leave out "
                        "-o/--output, --student and --motor")
        click.echo(build_for_roster(roster, scenario, outdir, secret_file, assignment,
                                    keys=keys, force=force))
        return
    if output is None:
        output = "output/rocketsheet-student.xlsx" if student else "output/rocketsheet.xlsx"
        from pathlib import Path
        Path("output").mkdir(exist_ok=True)
    try:
        wb = build_workbook(scenario, student=student, motor=motor,
                            progress=lambda m: click.echo(f"build: {m}", err=True))
        path = write_workbook(wb, output, force=force)
    except OSError as e:
        raise _fail(f"cannot write {output}: {e.strerror}") from None
    what = "student template" if student else "answer key"
    click.echo(f"wrote {path} ({what}, scenario {scenario.name}, "
               f"dt = {scenario.numerical.dt_s:g} s)")


def _options(*options):
    """One decorator of several click options, listed in the order --help shows them."""
    def decorate(func):
        for option in reversed(options):
            func = option(func)
        return func
    return decorate


from .grading.report import ABS_TOL, REL_TOL, SCHEME_REL_TOL  # noqa: E402 - the defaults shown

tolerance_options = _options(
    click.option("--convert-ods", is_flag=True,
                 help="Read an .ods file by converting it with LibreOffice first."),
    click.option("--engine", type=click.Choice(("auto", "fast", "formulas")), default="auto",
                 show_default=True,
                 help="Evaluation engine: fast, formulas.ExcelModel, or fast with fallback."),
    click.option("--rel-tol", type=click.FloatRange(0), default=REL_TOL, show_default=True,
                 help="Relative tolerance of a value check."),
    click.option("--abs-tol", type=click.FloatRange(0), default=ABS_TOL, show_default=True,
                 help="Absolute tolerance of a value check."),
    click.option("--scheme-tol", type=click.FloatRange(0, 1), default=SCHEME_REL_TOL,
                 show_default=True,
                 help="Apogee tolerance (fraction) for the paper teams' scheme variants "
                      "('before' cut-off, explicit Euler)."))
limit_options = _options(
    click.option("--timeout", type=click.FloatRange(1), default=60.0, show_default=True,
                 help="Seconds one file may take."),
    click.option("--memory-mb", type=click.IntRange(64), default=2048, show_default=True,
                 help="Resident memory one file may use, MB."))
#: --parts and --weights: what is graded and what each part weighs (grading/rubric.py).
rubric_options = _options(
    click.option("--parts", default=None,
                 help="Grade only these parts, comma-separated: simplified, numerical, "
                      "fieldlog, fm, web, comparison (or 'all') [default: the five parts of "
                      "the student template; comparison only when asked for]."),
    click.option("--weights", type=click.Path(dir_okay=False),
                 help="TOML file: a [weights] table of part weights, a [parts] table of the "
                      "parts graded."))
#: --roster, --secret-file, --assignment and the assignment's --preset/--config.
roster_options = _options(
    click.option("--roster", type=click.Path(dir_okay=False),
                 help="The roster CSV: check each file against its team's inputs and "
                      "integrity token."),
    click.option("--secret-file", type=click.Path(dir_okay=False),
                 help="With --roster: the course secret [default: $ROCKETSHEET_SECRET]."),
    click.option("--assignment", default=None,
                 help="With --roster: the assignment name signed into the tokens."),
    click.option("--preset", "preset", default=None,
                 help="With --roster: the assignment's scenario preset."),
    click.option("--config", "config", type=click.Path(dir_okay=False),
                 help="With --roster: the assignment's TOML inputs."))


@cli.command()
@click.argument("path", type=click.Path())
@tolerance_options
@limit_options
@click.option("--json", "as_json", is_flag=True, help="Print the report as JSON.")
@roster_options
@click.option("--team", default=None,
              help="With --roster: the team the file belongs to [default: from its name, "
                   "else the team id it carries].")
@rubric_options
@click.option("--no-expected", "no_expected", is_flag=True,
              help="Hide the expected values (a report returned before the deadline).")
def validate(path, **options):
    """Check one submitted workbook against the reference solver.

    Exit code 0: every check passed; 1: some check failed; 2: the file cannot be read or
    evaluated (or took too long or too much memory), or a bad option; 3: a bug of ours.
    """
    from .grading.options import ValidateOptions, run_validate
    run = run_validate(path, ValidateOptions(**options))
    if run.error:
        if run.text:                        # --json: the failure as a report
            click.echo(run.text)
        raise _fail(run.error, run.exit_code)
    _echo(run.text)
    raise click.exceptions.Exit(run.exit_code)


@cli.command()
@click.argument("paths", nargs=-1, type=click.Path())
@click.option("-o", "--output", default="grades.csv", show_default=True,
              type=click.Path(dir_okay=False), help="The grade sheet (CSV).")
@tolerance_options
@click.option("--jobs", "-j", type=click.IntRange(1, 64), default=None,
              help="Files graded at once [default: the number of CPUs].")
@limit_options
@rubric_options
@click.option("--regrade", is_flag=True, help="Grade files already in the CSV again.")
@roster_options
@click.option("--feedback", "feedback_dir", type=click.Path(file_okay=False),
              help="Write one HTML and one text feedback page per file, and summary.html.")
@click.option("--no-expected", is_flag=True,
              help="Feedback without the expected values.")
@click.option("--gradescope", is_flag=True,
              help="Autograder mode: grade the newest workbook of --submission-dir and write "
                   "Gradescope's results.json.")
@click.option("--submission-dir", type=click.Path(file_okay=False),
              default="/autograder/submission", show_default=True,
              help="With --gradescope: the folder of the submission.")
@click.option("--results", "results_path", type=click.Path(dir_okay=False),
              default="/autograder/results/results.json", show_default=True,
              help="With --gradescope: where results.json goes.")
@click.option("--metadata", type=click.Path(dir_okay=False), default=None,
              help="With --gradescope and --roster: Gradescope's submission_metadata.json, "
                   "whose submitters name the team [default: beside --submission-dir].")
@click.option("--lms", type=click.Choice(("canvas", "moodle")),
              help="Read student ids from Canvas/Moodle file names; write its gradebook CSV.")
@click.option("--lms-output", type=click.Path(dir_okay=False),
              help="With --lms: the gradebook CSV [default: canvas-grades.csv or "
                   "moodle-grades.csv beside the grade sheet].")
@click.option("--lms-column", default="Rocket apogee", show_default=True,
              help="With --lms canvas: the assignment column, e.g. 'Rocket apogee (12345)'.")
@click.option("--points", type=click.FloatRange(0, min_open=True), default=100.0,
              show_default=True, help="With --lms: the assignment's points possible.")
@click.option("--copies/--no-copies", default=True, show_default=True,
              help="Report possible copies in the summary and similar.csv.")
@click.option("--plain-integrity", is_flag=True,
              help="With --roster: a failed token or team-input check is a plain failed check "
                   "(no points) instead of holding the recorded score for review.")
def grade(**options):
    """Grade workbooks (files or folders) into one CSV, a row per file.

    Every workbook in PATHS is graded, with the files of sub-folders, in name order. Exit
    code 3 when a file met an internal error (a bug)."""
    from .grading.options import GradeOptions, run_grade
    bar = click.progressbar(length=1, label="grading") if sys.stderr.isatty() else None

    def progress(done, total):
        bar.length = max(total, 1)
        bar.update(done - bar.pos)
    try:
        if bar is not None:
            bar.__enter__()
        run = run_grade(GradeOptions(**options), progress if bar is not None else None,
                        on_wait=lambda line: click.echo(line, err=True))
    finally:
        if bar is not None:
            bar.__exit__(None, None, None)
    _echo(run.text)
    if run.exit_code:
        raise _fail(run.error, run.exit_code)


@cli.command()
@click.argument("path", type=click.Path())
@click.option("--json", "as_json", is_flag=True, help="Print {\"Sheet!A1\": value} as JSON.")
@click.option("--csv", "as_csv", is_flag=True, help="Print sheet,cell,value as CSV.")
@click.option("--sheet", default=None, help="Only the formula cells of this sheet.")
@click.option("-o", "--output", type=click.Path(dir_okay=False), default=None,
              help="Write a copy of the workbook with the recomputed values cached.")
@click.option("--force", is_flag=True, help="Overwrite an existing --output file.")
@click.option("--engine", type=click.Choice(("auto", "fast", "formulas")), default="auto",
              show_default=True, help="Evaluation engine.")
@limit_options
def calc(path, as_json, as_csv, sheet, output, force, engine, timeout, memory_mb):
    """Recalculate a workbook headlessly: every formula's value.

    Prints every formula cell's value, or with -o writes a copy with the values cached.
    Errors print as their Excel text (#DIV/0!), booleans as TRUE/FALSE (JSON: true/false).
    The work runs in a worker limited by --timeout and --memory-mb, as validate's does.
    Exit code 0: done; 2: the file cannot be read or evaluated (or took too long or too
    much memory), or a bad option; 3: an internal error (a bug).
    """
    from .grading.outcome import calc_isolated
    if as_json and as_csv:
        raise _fail("give --json or --csv, not both")
    fmt = "json" if as_json else "csv" if as_csv else "text"
    out = calc_isolated(path, sheet, engine, fmt, output, force, timeout_s=timeout,
                        memory_mb=memory_mb)
    if out.kind != "ok":
        raise _fail(out.message, EXIT_INTERNAL if out.is_bug else EXIT_UNUSABLE)
    text, notes, wrote = out.value
    if text is not None:
        click.echo(text, nl=fmt != "csv")
    for note in notes:
        click.echo(f"note: {note}", err=True)
    if wrote:
        click.echo(wrote, err=fmt != "text")


class LaunchList(click.ParamType):
    """Launch numbers of Table 1, comma-separated: ``7,12,15``."""

    name = "LAUNCH,..."

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        try:
            out = tuple(int(x) for x in str(value).split(",") if x.strip())
        except ValueError:
            self.fail(f"{value!r}: give launch numbers separated by commas, e.g. 7,12,15",
                      param, ctx)
        if not out:
            self.fail("give at least one launch number", param, ctx)
        return out


@cli.command()
@click.option("--cd", type=click.FloatRange(0, min_open=True), default=None,
              help="Drag coefficient Cd [default: the rocket's, 0.95].")
@click.option("--fit", type=click.Choice(["cd", "impulse"]), default=None,
              help="Fit Cd (the impulse kept) and the impulse (--cd kept), each with its "
                   "leave-one-out error and the residual study; the table at the one named.")
@click.option("--model", "model_name", type=click.Choice(["numerical", "fm"]),
              default="numerical", show_default=True,
              help="numerical: the numerical method's physics, exact (mass mo while burning); "
                   "fm: the appendix's Fehskens-Malewicki equations (mo - mp/2).")
@click.option("--motor", "motor_spec", default=None, metavar="FILE.eng|PRESET",
              help="Fly a RASP thrust curve, stretched to each launch's thrust time.")
@click.option("--exclude", "exclude", type=LaunchList(), default=(),
              help="Leave these launches out of the statistics and fits, e.g. 22.")
@click.option("--exclude-flagged", is_flag=True,
              help="Leave out the launches Table 1 marks with a letter (7 C, 12 P, 15 S).")
@click.option("--monte-carlo", "samples", type=click.IntRange(1, 10_000_000), default=None,
              metavar="N", help="Draw N sets of inputs and report the apogee distribution.")
@click.option("--seed", type=int, default=1, show_default=True,
              help="Seed of the Monte Carlo generator.")
@click.option("--cd-range", nargs=2, type=click.FloatRange(0, min_open=True), default=None,
              metavar="LO HI", help="Monte Carlo Cd range [default: 0.77 0.95].")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def flights(cd, fit, model_name, motor_spec, exclude, exclude_flagged, samples, seed,
            cd_range, as_json):
    """The model against the flights of Table 1, with residuals.

    Predicted beside measured for each launch, the residuals and their statistics."""
    from .model import fits
    from .model import flights as fl
    from .model import report_flights
    from .model.presets import load_preset
    from .xlsx.textfile import load_motor
    if cd_range and not cd_range[0] <= cd_range[1]:
        raise _fail(f"--cd-range {cd_range[0]:g} {cd_range[1]:g}: LO must not exceed HI")
    motor = load_motor(motor_spec) if motor_spec else None
    model = fl.FlightModel(load_preset("figure23"), model_name, motor)
    try:
        result = fits.run(model, cd, fit, samples, seed,
                          tuple(cd_range) if cd_range else fl.CD_RANGE, exclude, exclude_flagged)
    except UnknownLaunch as e:
        raise _fail(f"--exclude: {e}") from None
    click.echo(report_flights.flights_output(result, as_json))


@cli.command()
def presets():
    """List the presets shipped in templates/."""
    from .model.presets import list_presets
    for kind in ("scenarios", "engines", "rockets", "payloads"):
        click.echo(f"{kind}: {', '.join(list_presets(kind))}")


@cli.command()
def inputs():
    """List every input with its option, unit, default and meaning."""
    from .model.presets import input_defaults
    click.echo(input_defaults())


def main() -> None:  # pragma: no cover - the console script
    try:
        cli.main(prog_name="rocketsheet", standalone_mode=True)
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        sys.exit(130)
    except BrokenPipeError:                 # the reader went away (`| head`): end quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(1)
    except OSError as e:
        if e.errno not in _DISK_FULL:
            raise
        click.echo(f"Error: cannot write the output: {e.strerror}", err=True)
        sys.exit(EXIT_UNUSABLE)
    except SystemExit as e:                 # how click ends every command
        _exit_now(e)
        raise


def _exit_now(e: SystemExit) -> None:
    """End the process with ``e``'s status without tearing the interpreter down (about 25 ms
    of freeing modules; every file is already written and closed). Output is flushed and
    atexit handlers run first; where either fails, or the status is not a number, returns."""
    code = 0 if e.code is None else e.code
    if not isinstance(code, int) or isinstance(code, bool):
        return
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):           # a closed pipe: Python's exit reports it
        return
    import atexit
    atexit._run_exitfuncs()
    os._exit(code)
