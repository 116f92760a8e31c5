"""The workbook builder: the paper's sheets, with live formulas over marked inputs.

The workbook is a list of sheet builders (:data:`SHEET_BUILDERS`), each a function
``(wb, ctx) -> worksheet`` run in order; another sheet (a Flights sheet, a roster) is one more
entry. The method sheets are written from :mod:`rocketsheet.sheets.layout`; the time-step
tables are sized from the solver. Imports neither ``formulas`` nor LibreOffice.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from openpyxl import Workbook

from .. import __version__
from ..errors import OutputExists, RocketsheetError, TableTooLarge
from ..model import solver
from ..model.params import Inputs, Scenario
from ..xlsx.atomic import staged
from ..xlsx.cache import write_cached_values
from ..xlsx.limits import MAX_CELLS, MAX_FILE_BYTES
from . import layout, style
from .comparison import build_comparison
from .fieldlog_sheet import build_field_log
from .methods import build_method_sheet
from .schema import SheetLayout
from .values import workbook_values

#: Rows of margin the time-step tables run past the first negative speed, in seconds.
TABLE_MARGIN_S = 1.0
#: Cells outside the time-step tables, at most (labels, notes, Table 1, Table 2, the Flights
#: sheet, the physical reference of the Runs sheet), for the size check.
FIXED_CELLS = 6_000
#: A build with more table cells than this reports its progress.
PROGRESS_MIN_CELLS = 100_000


@dataclass
class BuildContext:
    """What every sheet builder may read: the scenario, the template flag, table sizes."""

    scenario: Scenario
    student: bool
    rows: dict[str, int] = field(default_factory=dict)    #: sheet title -> table rows
    progress: Callable[[str], None] | None = None
    #: a :class:`rocketsheet.model.motors.Motor`: the Numerical sheet flies its thrust curve
    motor: object | None = None
    #: the rocket's inputs before a motor replaced them (the Flights sheet's)
    flights_inputs: Inputs | None = None


def table_rows(sheet: SheetLayout, p: Inputs) -> int:
    """Table length: the solver's rows to the first negative speed, plus the margin."""
    if sheet is layout.NUMERICAL:
        rows = solver.numerical_rows_needed(p, TABLE_MARGIN_S)
    else:
        rows = solver.web_numerical_rows_needed(p, TABLE_MARGIN_S)
    if sheet.table.first_row + rows > 1_048_576:
        raise TableTooLarge(f"--dt {p.dt_s:g} s needs {rows} rows, more than a sheet holds")
    return rows


def _inputs_of(scenario: Scenario, sheet: SheetLayout) -> Inputs:
    if sheet is layout.SIMPLIFIED:
        return scenario.simplified
    if sheet is layout.WEB_NUMERICAL:
        return scenario.web_numerical
    return scenario.numerical


def _estimated_rows(sheet: SheetLayout, p: Inputs) -> int:
    """Rows of a table from the flight time at a coarse step (cheap, within a few %)."""
    coarse = p.replace(dt_s=min(max(p.dt_s, 0.01), p.burn_time_s))
    rows = table_rows(sheet, coarse)
    return math.ceil(rows * coarse.dt_s / p.dt_s)


def _too_large(p: Inputs, rows: int, cells: int) -> TableTooLarge:
    fine = max(p.dt_s * cells / MAX_CELLS, p.dt_s)
    return TableTooLarge(
        f"--dt {p.dt_s:g} s needs {rows:,} table rows ({cells:,} cells), more than the "
        f"{MAX_CELLS:,} cells `rocketsheet validate` reads; use --dt {_round_up(fine):g} or "
        f"larger")


def _round_up(x: float) -> float:
    """x rounded up to 1, 2 or 5 times a power of ten."""
    e = math.floor(math.log10(x))
    for m in (1, 2, 5, 10):
        if m * 10 ** e >= x * (1 - 1e-12):
            return m * 10 ** e
    return 10 ** (e + 1)


def plan_tables(scenario: Scenario, columns: dict[str, int] | None = None) -> dict[str, int]:
    """Rows of each time-step table; refuses a workbook `validate` would refuse (over
    MAX_CELLS cells), before any row is written. ``columns`` overrides a table's column count
    (the thrust-curve Numerical table is wider)."""
    from .runs import ROWS_FACTOR, TIME_STEP_RUNS
    tables = [s for s in layout.SHEETS if s.table]
    width = {s.title: (columns or {}).get(s.title, len(s.table.columns)) for s in tables}
    estimate = {s.title: _estimated_rows(s, _inputs_of(scenario, s)) for s in tables}
    # the Runs sheet's time-step tables: each about as long as the longest method table
    runs_width = sum(len(r.columns) for r in TIME_STEP_RUNS) * ROWS_FACTOR
    cells = FIXED_CELLS + sum(estimate[s.title] * width[s.title] for s in tables) + \
        runs_width * max(estimate.values())
    p = scenario.numerical
    if cells > 1.1 * MAX_CELLS:
        raise _too_large(p, sum(estimate.values()), cells)
    rows = {s.title: table_rows(s, _inputs_of(scenario, s)) for s in tables}
    cells = FIXED_CELLS + sum(rows[s.title] * width[s.title] for s in tables) + \
        runs_width * max(rows.values())
    if cells > MAX_CELLS:
        raise _too_large(p, sum(rows.values()), cells)
    return rows


def table_cells(rows: dict[str, int]) -> int:
    by_title = {s.title: s for s in layout.SHEETS}
    return sum(n * len(by_title[t].table.columns) for t, n in rows.items())


def _method(sheet: SheetLayout):
    def build(wb, ctx: BuildContext):
        return build_method_sheet(wb, sheet, _inputs_of(ctx.scenario, sheet), ctx.student,
                                  ctx.rows.get(sheet.title, 0), ctx.progress)
    build.__name__ = f"build_{sheet.title.lower().replace(' ', '_').replace('-', '_')}"
    return build


def build_numerical(wb, ctx: BuildContext):
    """The Numerical sheet: constant thrust, or with a motor its thrust curve
    (:mod:`rocketsheet.sheets.motor`), whose impulse, burn time and propellant the sheets
    after it then use."""
    if ctx.motor is None:
        return _method(layout.NUMERICAL)(wb, ctx)
    from .motor import build_numerical_curve
    ctx.scenario = build_numerical_curve(wb, ctx.scenario, ctx.motor, ctx.student,
                                         TABLE_MARGIN_S, ctx.progress)
    return wb[layout.NUMERICAL.title]


def build_flights_sheet(wb, ctx: BuildContext):
    """The model against the launches of Table 1 (:mod:`rocketsheet.sheets.flights_sheet`)."""
    from .flights_sheet import build_flights
    return build_flights(wb, ctx.flights_inputs or ctx.scenario.numerical, ctx.student)


def build_runs_sheet(wb, ctx: BuildContext):
    """The flights Table 2 needs that no method sheet flies (:mod:`rocketsheet.sheets.runs`):
    the physical reference flies the build's motor, else the shipped Estes D12."""
    from ..model.motors import preset_motor
    from .comparison import OTHER_BURN_TIME_S, TABLE2_MASS_KG
    from .runs import build_runs
    motor = ctx.motor if ctx.motor is not None else preset_motor("Estes_D12")
    return build_runs(wb, ctx.scenario, motor, ctx.student, TABLE2_MASS_KG, OTHER_BURN_TIME_S,
                      ctx.rows)


#: The sheets, in workbook order. Append (or insert) a builder to add a sheet.
SHEET_BUILDERS: list[Callable] = [
    _method(layout.SIMPLIFIED),
    build_numerical,
    lambda wb, ctx: build_field_log(wb, ctx.student),
    _method(layout.FEHSKENS_MALEWICKI),
    _method(layout.WEB_NUMERICAL),
    lambda wb, ctx: build_comparison(wb, ctx.scenario, ctx.student, ctx.rows),
    build_runs_sheet,
    build_flights_sheet,
]


def build_workbook(scenario: Scenario, student: bool = False,
                   progress: Callable[[str], None] | None = None, motor=None) -> Workbook:
    """The whole workbook for a scenario: the answer key, or the student template.

    ``progress(message)`` is called at each step of a large build. Raises TableTooLarge for
    a time step whose tables `validate` would refuse. ``motor`` (a
    :class:`rocketsheet.model.motors.Motor`) flies the Numerical sheet on its thrust curve.
    """
    wider = None
    if motor is not None:
        from .motor import CURVE_TABLE
        wider = {layout.NUMERICAL.title: len(CURVE_TABLE.columns)}
    rows = plan_tables(scenario, wider)
    if progress and table_cells(rows) < PROGRESS_MIN_CELLS:
        progress = None
    ctx = BuildContext(scenario, student, rows, progress, motor, scenario.numerical)
    wb = Workbook()
    wb.remove(wb.active)
    style.set_default_font(wb)
    for build in SHEET_BUILDERS:
        if progress:
            progress(f"writing sheet {len(wb.worksheets) + 1} of {len(SHEET_BUILDERS)}")
        build(wb, ctx)
    for ws in wb.worksheets:
        style.unify_fonts(ws)
    wb.calculation.fullCalcOnLoad = True
    wb.calculation.calcMode = "auto"
    props = wb.properties
    props.title = "rocketsheet: model rocket apogee" + (" (student template)" if student
                                                       else " (answer key)")
    props.subject = "Apogee of an Estes D12-5 in a Quest Big Dog: methods 1-4, Table 1, Table 2"
    props.creator = f"rocketsheet {__version__}"
    props.keywords = f"rocketsheet; scenario={scenario.name}; dt={scenario.numerical.dt_s:g}"
    props.description = ("Inputs are blue on a pale blue boxed cell; every computed number is "
                         "a live formula. Scheme: see the Numerical sheet notes.")
    wb._rocketsheet_progress = progress
    return wb


def write_workbook(wb: Workbook, path: str | Path, force: bool = False,
                   cached_values: bool = True) -> Path:
    """Save atomically: to a temporary file beside ``path``, then renamed into place.

    With ``cached_values`` each formula cell also holds its value, computed by the fast
    engine's compiler (:mod:`rocketsheet.sheets.values`), so that readers which do not
    recalculate see the numbers; the file still asks for a full recalculation on load.

    Without ``force`` an existing file is never replaced (the final step is a hard link, which
    fails if the name exists, so even a race cannot overwrite it).
    """
    path = Path(path)
    if path.is_dir():
        raise RocketsheetError(f"{path} is a directory; give a file name such as {path}/rocketsheet.xlsx")
    if path.exists() and not force:
        raise OutputExists(f"{path} exists; use --force to overwrite it")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise RocketsheetError(f"folder {parent} does not exist")
    progress = getattr(wb, "_rocketsheet_progress", None)
    with staged(path, prefix=".rocketsheet-", suffix=".xlsx.part", replace=force) as tmp:
        if progress and cached_values:
            progress("computing the cached values")
        values = workbook_values(wb) if cached_values else None
        if progress:
            progress(f"saving {path.name}")
        wb.save(tmp)
        if values is not None:
            write_cached_values(tmp, values)
        size = os.path.getsize(tmp)
        if size > MAX_FILE_BYTES:
            raise TableTooLarge(f"the workbook would be {size / 2**20:.0f} MB, more than the "
                                f"{MAX_FILE_BYTES // 2**20} MB `rocketsheet validate` reads; "
                                "use a larger --dt")
    return path
