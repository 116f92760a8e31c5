"""The command line: thin wrappers over the library.

Exit codes: 0 success (and, for validate, every check passed); 1 a validated workbook has
failed checks; 2 a bad option, unusable inputs, or a file that cannot be read or evaluated.
"""

from __future__ import annotations

import dataclasses
import json
import sys
from typing import Any

import click

from .params import THRUST_CUTOFFS, Inputs

EXIT_OK, EXIT_FAILED, EXIT_UNUSABLE = 0, 1, 2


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
        raise _fail(e.inputs_error.for_cli() if e.inputs_error else str(e)) from None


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
@click.option("--motor", "motor_spec", default=None, metavar="FILE.eng|PRESET",
              help="Also fly a RASP thrust curve (a .eng file or a preset such as "
                   "Estes_D12) beside the constant thrust.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def solve(preset, config, burn_times, motor_spec, as_json, **kwargs):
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
    motor, per_column = None, None
    if motor_spec:  # issue 12: the thrust curve beside the constant thrust, each column
        from .errors import RocketsheetError
        from .model.curve import compare_motor
        from .model.motors import load_motor
        try:
            motor = load_motor(motor_spec)
            per_column = [compare_motor(res.scenario.numerical, motor) for _, res in columns]
        except (RocketsheetError, ValueError) as e:
            raise _fail(str(e)) from None
    from . import report_flights
    if as_json:
        out = report_flights.add_motor_to_solve_json(report.solve_json(columns), motor,
                                                     per_column)
        click.echo(json.dumps(out, indent=2))
    else:
        click.echo(report.solve_table(columns))
        for (bt, res), mc in zip(columns, per_column or ()):
            click.echo(report_flights.motor_table(mc, motor, res.scenario.numerical.dt_s))


@cli.command()
@input_options()
@click.option("--student", is_flag=True,
              help="Write the student template: results left empty and shaded.")
@click.option("-o", "--output", "output", type=click.Path(), default=None,
              help="Output file [default: output/rocketsheet.xlsx, or "
                   "output/rocketsheet-student.xlsx with --student].")
@click.option("--force", is_flag=True, help="Overwrite an existing output file.")
@click.option("--motor", "motor_spec", default=None, metavar="FILE.eng|PRESET",
              help="Fly the Numerical sheet on a RASP thrust curve (a .eng file or a preset "
                   "such as Estes_D12).")
def build(preset, config, student, output, force, motor_spec, **kwargs):
    """Write the workbook: answer key (default) or student template."""
    from .builder import build_workbook, write_workbook
    from .errors import RocketsheetError
    scenario = _scenario(preset, config, _split_overrides(kwargs))
    motor = None
    if motor_spec:  # issue 12
        from .model.motors import load_motor
        try:
            motor = load_motor(motor_spec)
        except RocketsheetError as e:
            raise _fail(str(e)) from None
    if output is None:
        output = "output/rocketsheet-student.xlsx" if student else "output/rocketsheet.xlsx"
        from pathlib import Path
        Path("output").mkdir(exist_ok=True)
    try:
        wb = build_workbook(scenario, student=student, motor=motor,
                            progress=lambda m: click.echo(f"build: {m}", err=True))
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
def validate(path, engine, rel_tol, abs_tol, scheme_tol, convert_ods, as_json):
    """Check one submitted workbook against the reference solver.

    Exit code 0: every check passed; 1: some check failed; 2: the file cannot be read or
    evaluated.
    """
    from . import report
    from .grade import check_file
    from .validate import Tolerances
    rep, error = check_file(path, engine, Tolerances(rel_tol, abs_tol, scheme_tol),
                            convert_ods=convert_ods)
    if error:
        if as_json:
            click.echo(json.dumps({"file": path, "passed": False, "checks": [],
                                   "apogee_m": {"found": None, "expected": None},
                                   "errors": [error]}, indent=2))
        raise _fail(error)
    click.echo(json.dumps(report.validation_json(rep), indent=2) if as_json
               else report.validation_text(rep))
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
    """Grade workbooks (files or folders) into one CSV, a row per file.

    Every workbook in PATHS is graded; a folder's files in name order."""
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
@click.option("--cd", type=click.FloatRange(0, min_open=True), default=None,
              help="Drag coefficient Cd [default: the rocket's, 0.95].")
@click.option("--fit", type=click.Choice(["cd"]), default=None,
              help="Fit Cd to minimise the RMS apogee residual, and report it there.")
@click.option("--model", "model_name", type=click.Choice(["numerical", "fm"]),
              default="numerical", show_default=True,
              help="numerical: the numerical method's physics, exact (mass mo while burning); "
                   "fm: the appendix's Fehskens-Malewicki equations (mo - mp/2).")
@click.option("--motor", "motor_spec", default=None, metavar="FILE.eng|PRESET",
              help="Fly a RASP thrust curve, stretched to each launch's thrust time.")
@click.option("--monte-carlo", "samples", type=click.IntRange(1, 10_000_000), default=None,
              metavar="N", help="Draw N sets of inputs and report the apogee distribution.")
@click.option("--seed", type=int, default=1, show_default=True,
              help="Seed of the Monte Carlo generator.")
@click.option("--cd-range", nargs=2, type=click.FloatRange(0, min_open=True), default=None,
              metavar="LO HI", help="Monte Carlo Cd range [default: 0.77 0.95].")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def flights(cd, fit, model_name, motor_spec, samples, seed, cd_range, as_json):
    """The model against the flights of Table 1, with residuals.

    Predicted beside measured for each launch, the residuals and their statistics."""
    from . import report_flights
    from .errors import RocketsheetError
    from .model import flights as fl
    from .presets import load_preset
    if cd_range and not cd_range[0] <= cd_range[1]:
        raise _fail(f"--cd-range {cd_range[0]:g} {cd_range[1]:g}: LO must not exceed HI")
    try:
        motor = None
        if motor_spec:
            from .model.motors import load_motor
            motor = load_motor(motor_spec)
        model = fl.FlightModel(load_preset("figure23"), model_name, motor)
        cmp, result, mc = fl.run(model, cd, fit == "cd", samples, seed,
                                 tuple(cd_range) if cd_range else fl.CD_RANGE)
    except (RocketsheetError, ValueError) as e:
        raise _fail(str(e)) from None
    if as_json:
        click.echo(json.dumps(report_flights.flights_json(cmp, result, mc), indent=2))
    else:
        click.echo(report_flights.flights_text(cmp, result, mc))


@cli.command()
def presets():
    """List the presets shipped in templates/."""
    from .presets import list_presets
    for kind in ("scenarios", "engines", "rockets", "payloads"):
        click.echo(f"{kind}: {', '.join(list_presets(kind))}")


@cli.command()
def inputs():
    """List every input with its option, unit, default and meaning."""
    from .presets import input_defaults
    click.echo(input_defaults())


def main() -> None:  # pragma: no cover - the console script
    try:
        cli.main(prog_name="rocketsheet", standalone_mode=True)
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        sys.exit(130)
