"""The Numerical sheet flown on a thrust curve (``build --motor``).

The curve is a blue input table (time, thrust; the impulse to each point a live running
trapezoid sum), named ``CurveTime``, ``CurveThrust`` and ``CurveImpulse``. The time-step table
interpolates it with INDEX/MATCH between the two bracketing points, burns the propellant in
proportion to the impulse delivered and holds the rocket on the pad until thrust exceeds
weight: the scheme of :mod:`rocketsheet.model.curve`, row for row.

The layout is data (:data:`NUMERICAL_CURVE`, :data:`CURVE_TABLE`, the curve table's position),
built on the constant-thrust Numerical layout of :mod:`rocketsheet.sheets.layout`, whose cell
keys, labels, defined names and summary cells it keeps. :func:`reference_for_workbook` gives the
reference columns of such a sheet read by its defined names; the validator finds the curve of
any curve sheet, built or hand-made, by the formulas that read it
(:func:`rocketsheet.grading.curve.find_curve`).
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Mapping

from openpyxl.workbook.defined_name import DefinedName

from ..engine.address import parse_range
from ..errors import TableTooLarge
from ..model.curve import CurveNumericalResult, curve_numerical, curve_rows_needed, motor_inputs
from ..model.motors import Motor
from ..model.params import Inputs, Scenario
from . import layout
from .schema import Column, SheetLayout, Table
from .schema import input_cell as _in
from .schema import result_cell as _out

#: Defined names of the curve table's three columns.
CURVE_NAMES = ("CurveTime", "CurveThrust", "CurveImpulse")
#: Header row and columns of the curve table: right of the charts beside the time-step table
#: (columns N-W), in a print range of its own.
CURVE_HEADER_ROW = 25
CURVE_COLUMNS = ("Y", "Z", "AA")
CURVE_HEADERS = ("Curve time (s)", "Curve thrust (N)", "Impulse to here (N-s)")

_THRUST = ("=IF({time_r}>={burn_time},0,INDEX(CurveThrust,{point_r})+({time_r}-INDEX(CurveTime,"
           "{point_r}))*(INDEX(CurveThrust,{point_r}+1)-INDEX(CurveThrust,{point_r}))/"
           "(INDEX(CurveTime,{point_r}+1)-INDEX(CurveTime,{point_r})))")
_DELIVERED = ("=IF({time_r}>={burn_time},{impulse},INDEX(CurveImpulse,{point_r})+({time_r}-"
              "INDEX(CurveTime,{point_r}))*(INDEX(CurveThrust,{point_r})+{thrust_r})/2)")
_NET_FIRST = "=IF({thrust_r}<={mass_r}*{g},0,{thrust_r}-{mass_r}*{g}+{drag_r})"
_NET = ("=IF(AND({height_p}<=0,{thrust_r}<={mass_r}*{g}),0,"
        "{thrust_r}-{mass_r}*{g}+{drag_r})")

_BY_KEY = {c.key: c for c in layout.NUMERICAL_TABLE.columns}

CURVE_TABLE = Table(
    header_row=layout.NUMERICAL_TABLE.header_row,
    first_col="A",
    columns=(
        _BY_KEY["step"],
        _BY_KEY["time"],
        Column("point", "Curve point i", "", "0", "=MATCH({time_r},CurveTime,1)",
               "=MATCH({time_r},CurveTime,1)", "curve_point", aliases=("i", "Curve point"),
               optional=True),
        Column("thrust", "Engine Thrust (N)", "N", "0.000", _THRUST, _THRUST, "thrust_n",
               aliases=_BY_KEY["thrust"].aliases),
        Column("delivered", "Impulse delivered (N-s)", "N-s", "0.000", _DELIVERED, _DELIVERED,
               "impulse_ns", aliases=("Impulse", "Impulse delivered"), optional=True),
        Column("mass", "Mass (kg)", "kg", "0.0000", "={m0}-{mp}*{delivered_r}/{impulse}",
               "={m0}-{mp}*{delivered_r}/{impulse}", "mass_kg", aliases=("Mass", "m")),
        _BY_KEY["drag"],
        dataclasses.replace(_BY_KEY["net"], first=_NET_FIRST, formula=_NET),
        _BY_KEY["acc"],
        _BY_KEY["speed"],
        _BY_KEY["height"],
        _BY_KEY["feet"],
    ),
)

_CELLS = {c.key: c for c in layout.NUMERICAL.cells}
_CELLS["impulse"] = _out("impulse", "B19", "Engine impulse", "=MAX(CurveImpulse)", "N-s",
                         fmt="0.000", name="TotalImpulse", result="total_impulse_ns",
                         aliases=("Total Impulse", "Impulse"))
_CELLS["burn_time"] = _out("burn_time", "B20", "Burn time", "=MAX(CurveTime)", "s", fmt="0.000",
                           name="BurnTime", result="burn_time_s",
                           aliases=("Thrust Duration", "Thrust Time", "Burn"))
_CELLS["thrust_n"] = dataclasses.replace(_CELLS["thrust_n"],
                                         label="Average Thrust = Impulse/Burn Time")
_CELLS["motor"] = _in("motor", "B22", "Motor (thrust curve)", "engine_name", fmt="@",
                      name="MotorName", aliases=("Motor", "Engine"))

NUMERICAL_CURVE = SheetLayout(
    title=layout.NUMERICAL.title,
    heading="Numerical method on a thrust curve: B&D w/ D12-5 Engine",
    cells=tuple(_CELLS.values()),
    notes=(
        ("A3", "Inputs are in blue"), ("C4", "5.1 cm DIA"), ("B5", "Amount"), ("C5", "UNITS"),
        ("D6", "Incl. engine"), ("D7", "Payload"), ("D8", "Incl. Payload"),
        ("D15", ".77 + 25% (lug effect)"),
        ("E13", "Thrust = the curve (blue table, columns Y-Z) interpolated between the two "
                "points around t: i = MATCH(t, CurveTime, 1)"),
        ("E14", "Impulse delivered = CurveImpulse(i) + (t - t(i)) * (F(i) + Thrust) / 2"),
        ("E15", "Mass = Launch Mass - Propellant * Impulse delivered / Engine impulse"),
        ("E16", "Drag Force = -0.5 Drag Coeff * Air Density * Area * Speed^2 (DOWN or Negative)"),
        ("E17", "Net Force = Thrust - Mass * g + Drag; 0 on the pad (height 0, Thrust <= "
                "Mass * g)"),
        ("E18", "Speed(t) = Speed(t-1) + a * Delta t"),
        ("E19", "Height(t) = Height(t-1) + Speed(t) * Delta t"),
        ("E20", "The curve starts at (0, 0) and ends at thrust 0; its impulse is a running "
                "trapezoid sum."),
    ),
    table=CURVE_TABLE,
)


def curve_refs(points: int) -> dict[str, str]:
    """Defined name -> range of the curve table holding ``points`` points."""
    first = CURVE_HEADER_ROW + 1
    last = first + points - 1
    return {name: f"'{NUMERICAL_CURVE.title}'!${c}${first}:${c}${last}"
            for name, c in zip(CURVE_NAMES, CURVE_COLUMNS)}


def build_numerical_curve(wb, scenario: Scenario, motor: Motor, student: bool,
                          margin_s: float = 1.0, progress=None) -> Scenario:
    """Add the curve Numerical sheet; return the scenario with the motor's impulse, burn time
    and propellant in its numerical inputs (for the sheets that follow).

    Written by :func:`rocketsheet.sheets.methods.build_method_sheet` (the same styles, widths,
    print setup and charts as the constant-thrust sheet), the curve table beside the
    time-step table in the same print area."""
    from .methods import build_method_sheet
    p = motor_inputs(scenario.numerical, motor)
    rows = curve_rows_needed(p, motor, margin_s)
    if CURVE_TABLE.first_row + rows > 1_048_576:
        raise TableTooLarge(f"dt = {p.dt_s:g} s needs {rows} rows, more than a sheet holds")
    ws = build_method_sheet(wb, NUMERICAL_CURVE, p, student, rows, progress)
    _write_curve(ws, motor, student)
    for name, ref in curve_refs(len(motor.time_s)).items():
        wb.defined_names[name] = DefinedName(name, attr_text=ref)
    return dataclasses.replace(scenario, numerical=p)


def _write_curve(ws, motor: Motor, student: bool) -> None:
    """The blue curve table (its headers on the time-step table's header row) with its note,
    and its print range."""
    from openpyxl.styles import Alignment

    from . import style
    first, last = CURVE_COLUMNS[0], CURVE_COLUMNS[-1]
    below = CURVE_HEADER_ROW + len(motor.time_s) + 1     # the note under the table: the
    note = ws[f"{first}{below}"]                          # table's page break is above it
    note.value = (f"Thrust curve (blue): {motor.maker} {motor.name}, {motor.source}; "
                  f"{len(motor.time_s)} points, {motor.total_impulse_ns:.3f} N-s")[:110]
    note.font = style.NOTE
    note.alignment = Alignment(wrap_text=True, vertical="top")
    ws.merge_cells(f"{first}{below}:{last}{below + 2}")
    for c, w in zip(CURVE_COLUMNS, (11, 11, 13)):
        ws.column_dimensions[c].width = w
    for c, head in zip(CURVE_COLUMNS, CURVE_HEADERS):
        style.style_header(ws[f"{c}{CURVE_HEADER_ROW}"])
        ws[f"{c}{CURVE_HEADER_ROW}"].value = head
    t, i, j = CURVE_COLUMNS
    for n, (time_s, thrust_n) in enumerate(zip(motor.time_s, motor.thrust_n)):
        r = CURVE_HEADER_ROW + 1 + n
        for col, v in ((t, time_s), (i, thrust_n)):
            cell = ws[f"{col}{r}"]
            cell.value = v
            style.style_input(cell)
            cell.number_format = "0.000"
        cell = ws[f"{j}{r}"]
        cell.number_format = "0.0000"
        cell.font = style.BLACK
        if student:
            style.style_student(cell)
        else:
            cell.value = ("=0" if n == 0 else
                          f"={j}{r - 1}+({t}{r}-{t}{r - 1})*({i}{r}+{i}{r - 1})/2")
    areas = [a.split("!")[-1] for a in (ws.print_area or "").split(",") if a]
    ws.print_area = areas + [f"{first}{CURVE_HEADER_ROW}:{last}{below + 2}"]


# ----------------------------------------------------------------------------------------
# For the validator


def _range_cells(text: str) -> tuple[str, list[tuple[int, int]]]:
    try:
        sheet, r1, col, r2, c2 = parse_range(text)
    except ValueError:
        sheet = None
    if sheet is None or col != c2:
        raise ValueError(f"not a one-column range: {text[:60]}")
    if r2 - r1 > 10_000:
        raise ValueError(f"a curve of more than 10000 points: {text[:60]}")
    return sheet, [(r, col) for r in range(r1, r2 + 1)]


def curve_from_cells(value: Callable[[str, int, int], object],
                     names: Mapping[str, str]) -> Motor:
    """The thrust curve a workbook holds: its ``CurveTime`` and ``CurveThrust`` ranges, read
    through ``value(sheet, row, col)`` (evaluated cell values)."""
    by_upper = {k.upper(): v for k, v in names.items()}
    cols = []
    for name in CURVE_NAMES[:2]:
        sheet, cells = _range_cells(by_upper[name.upper()])
        cols.append([value(sheet, r, c) for r, c in cells])
    pairs = [(t, f) for t, f in zip(*cols) if isinstance(t, (int, float))
             and isinstance(f, (int, float)) and not isinstance(t, bool)]
    if len(pairs) < 3:
        raise ValueError("the curve table holds fewer than 3 numeric points")
    times = tuple(float(t) for t, _ in pairs)
    if any(b <= a for a, b in zip(times, times[1:])):
        raise ValueError("the curve's times do not increase")
    return Motor("curve", 1.0, 1.0, "", 1.0, 1.0, "workbook", times,
                 tuple(float(f) for _, f in pairs), (), "workbook")


def reference_for_workbook(value: Callable[[str, int, int], object], names: Mapping[str, str],
                           inputs: Inputs, rows: int) -> CurveNumericalResult:
    """The reference columns of a curve Numerical sheet, ``rows`` rows long.

    ``inputs`` are what the validator read from the sheet (launch mass, propellant, Cd, rho,
    diameter, g, dt); the curve is read from the workbook's own curve table. The result has the
    attributes named by :data:`CURVE_TABLE`'s ``Column.result``.
    """
    return curve_numerical(inputs, curve_from_cells(value, names), rows)
