"""The command line: thin wrappers over the library.

Exit codes: 0 success (and, for validate, every check passed); 1 a validated workbook has
failed checks; 2 a bad option, unusable inputs, or a file that cannot be read or evaluated;
3 an internal error of the validator (a bug).
"""

from __future__ import annotations

import dataclasses
import json
import sys
from typing import Any

import click

from .params import THRUST_CUTOFFS, Inputs

EXIT_OK, EXIT_FAILED, EXIT_UNUSABLE, EXIT_BUG = 0, 1, 2, 3


def _fail(message: str) -> "click.exceptions.Exit":
    """One line on stderr and exit code 2."""
    click.echo(f"Error: {message}", err=True)
    return click.exceptions.Exit(EXIT_UNUSABLE)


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


def _scenario(preset, config, overrides):
    from .presets import PresetError, resolve_scenario
    try:
        return resolve_scenario(preset, config, {k: v for k, v in overrides.items()
                                                 if v is not None})
    except PresetError as e:
        raise _fail(str(e)) from None


def _split_overrides(kwargs: dict) -> dict:
    names = set(Inputs.field_names())
    return {k: kwargs.pop(k) for k in list(kwargs) if k in names}


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="rocketsheet")
def cli() -> None:
    """Build, solve and grade the model-rocket apogee spreadsheets of the paper."""


@cli.command()
@input_options(skip=("burn_time_s",))
@click.option("--burn-time", "burn_times", type=float, multiple=True,
              help="Burn time Bt [s]; repeat for several columns (e.g. 2.16 and 1.65).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def solve(preset, config, burn_times, as_json, **kwargs):
    """Print a Table 2 style comparison of every method's apogee."""
    from . import report
    from .compare import solve_all
    overrides = _split_overrides(kwargs)
    for bt in burn_times:
        if not bt > 0:
            raise _fail(f"--burn-time must be > 0 s, not {bt:g}")
    columns = []
    for bt in burn_times or (None,):
        extra = dict(overrides, burn_time_s=bt) if bt is not None else overrides
        scenario = _scenario(preset, config, extra)
        try:
            columns.append((bt, solve_all(scenario)))
        except ValueError as e:
            raise _fail(str(e)) from None
    if as_json:
        click.echo(json.dumps(report.solve_json(columns), indent=2))
    else:
        click.echo(report.solve_table(columns))


@cli.command()
@input_options()
@click.option("--student", is_flag=True,
              help="Write the student template: results left empty and shaded.")
@click.option("-o", "--output", "output", type=click.Path(), default=None,
              help="Output file [default: output/rocketsheet.xlsx, or "
                   "output/rocketsheet-student.xlsx with --student].")
@click.option("--force", is_flag=True, help="Overwrite an existing output file.")
def build(preset, config, student, output, force, **kwargs):
    """Write the workbook: answer key (default) or student template."""
    from .builder import build_workbook, write_workbook
    from .errors import RocketsheetError
    scenario = _scenario(preset, config, _split_overrides(kwargs))
    if output is None:
        output = "output/rocketsheet-student.xlsx" if student else "output/rocketsheet.xlsx"
        from pathlib import Path
        Path("output").mkdir(exist_ok=True)
    try:
        wb = build_workbook(scenario, student=student)
        path = write_workbook(wb, output, force=force)
    except (RocketsheetError, ValueError) as e:
        raise _fail(str(e)) from None
    except OSError as e:
        raise _fail(f"cannot write {output}: {e.strerror}") from None
    what = "student template" if student else "answer key"
    click.echo(f"wrote {path} ({what}, scenario {scenario.name}, "
               f"dt = {scenario.numerical.dt_s:g} s)")


def tolerance_options(func):
    from .validate import ABS_TOL, REL_TOL, SCHEME_REL_TOL
    func = click.option("--scheme-tol", type=click.FloatRange(0, 1), default=SCHEME_REL_TOL,
                        show_default=True,
                        help="Apogee tolerance (fraction) for the paper teams' scheme "
                             "variants ('before' cut-off, explicit Euler).")(func)
    func = click.option("--abs-tol", type=click.FloatRange(0), default=ABS_TOL,
                        show_default=True, help="Absolute tolerance of a value check.")(func)
    func = click.option("--rel-tol", type=click.FloatRange(0), default=REL_TOL,
                        show_default=True, help="Relative tolerance of a value check.")(func)
    func = click.option("--engine", type=click.Choice(("auto", "fast", "formulas")),
                        default="auto", show_default=True,
                        help="Evaluation engine: fast, formulas.ExcelModel, or fast with "
                             "fallback.")(func)
    func = click.option("--convert-ods", is_flag=True,
                        help="Read an .ods file by converting it with LibreOffice first.")(func)
    return func


@cli.command()
@click.argument("path", type=click.Path())
@tolerance_options
@click.option("--json", "as_json", is_flag=True, help="Print the report as JSON.")
@click.option("--parts", default=None,
              help="Grade only these parts, comma-separated: simplified, numerical, "
                   "fieldlog, fm, web, comparison (or 'all') [default: the five parts of the "
                   "student template; comparison only when asked for].")
@click.option("--weights", type=click.Path(dir_okay=False),
              help="TOML file: a [weights] table of part weights, a [parts] table of the "
                   "parts graded.")
@click.option("--no-expected", "no_expected", is_flag=True,
              help="Hide the expected values (a report returned before the deadline).")
def validate(path, engine, rel_tol, abs_tol, scheme_tol, convert_ods, as_json, parts, weights,
             no_expected):
    """Check one submitted workbook against the reference solver.

    Exit code 0: every check passed; 1: some check failed; 2: the file cannot be read or
    evaluated, or a bad option; 3: an internal error of the validator (a bug).
    """
    from .grading import Rubric, RubricError, load_rubric, parse_parts
    from .grading.report import Tolerances, validation_json, validation_text
    from .grading.run import InternalError, run_validate
    try:
        rubric = load_rubric(weights) if weights else Rubric()
        if parts:
            rubric = rubric.with_parts(parse_parts(parts))
    except RubricError as e:
        raise _fail(str(e)) from None
    try:
        rep, error = run_validate(path, engine, Tolerances(rel_tol, abs_tol, scheme_tol),
                                  rubric, convert_ods=convert_ods)
    except InternalError as e:
        click.echo(f"Error: {e}", err=True)
        raise click.exceptions.Exit(EXIT_BUG) from None
    if error:
        if as_json:
            click.echo(json.dumps({"file": path, "passed": False, "checks": [],
                                   "apogee_m": {"found": None, "expected": None},
                                   "warnings": [], "errors": [error]}, indent=2))
        raise _fail(error)
    click.echo(json.dumps(validation_json(rep, expected=not no_expected), indent=2)
               if as_json else validation_text(rep, expected=not no_expected))
    raise click.exceptions.Exit(EXIT_OK if rep.passed else EXIT_FAILED)


@cli.command()
@click.argument("paths", nargs=-1, required=True, type=click.Path())
@click.option("-o", "--output", default="grades.csv", show_default=True,
              type=click.Path(dir_okay=False), help="The grade sheet (CSV).")
@tolerance_options
@click.option("--jobs", "-j", type=click.IntRange(1, 64), default=None,
              help="Files graded at once [default: the number of CPUs].")
@click.option("--timeout", type=click.FloatRange(1), default=60.0, show_default=True,
              help="Seconds one file may take.")
@click.option("--memory-mb", type=click.IntRange(64), default=2048, show_default=True,
              help="Resident memory one file may use, MB.")
@click.option("--weights", type=click.Path(dir_okay=False),
              help="TOML file with a [weights] table of score weights per check category.")
@click.option("--regrade", is_flag=True, help="Grade files already in the CSV again.")
def grade(paths, output, engine, rel_tol, abs_tol, scheme_tol, convert_ods, jobs, timeout,
          memory_mb, weights, regrade):
    """Grade every workbook in PATHS (files or folders) into one CSV, one row per file."""
    from .grade import GradeError, grade_files, load_weights
    from .validate import Tolerances
    try:
        w = load_weights(weights) if weights else None
        summary = grade_files(paths, output, engine=engine,
                              tol=Tolerances(rel_tol, abs_tol, scheme_tol), jobs=jobs,
                              timeout_s=timeout, memory_mb=memory_mb, weights=w,
                              regrade=regrade, convert_ods=convert_ods,
                              progress=sys.stderr.isatty())
    except GradeError as e:
        raise _fail(str(e)) from None
    click.echo(summary)


@cli.command()
def presets():
    """List the presets shipped in templates/."""
    from .presets import list_presets
    for kind in ("scenarios", "engines", "rockets", "payloads"):
        click.echo(f"{kind}: {', '.join(list_presets(kind))}")


@cli.command()
def inputs():
    """List every input with its option, unit and meaning."""
    for name, opt, unit, doc in Inputs.describe():
        click.echo(f"--{opt:<20} {name:<24} {unit:<8} {doc}")


def main() -> None:  # pragma: no cover - the console script
    try:
        cli.main(prog_name="rocketsheet", standalone_mode=True)
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        sys.exit(130)
