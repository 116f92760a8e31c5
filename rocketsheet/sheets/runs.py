"""The Runs sheet: the flights Table 2 needs that no method sheet flies, live.

* Method 2 at Table 2's other burn time (the Comparison sheet's blue input, 2.16 s): the
  Numerical sheet's scheme and inputs, the burn time replaced.
* Method 4 (Figure 31's scheme, the Web Numerical sheet's inputs) on Table 2's launch mass (the
  Comparison sheet's blue input, 0.246 kg) instead of Figure 31's 0.2902 kg: at the Web
  sheet's burn time, and at the other burn time.
* The physical reference: the thrust curve (a blue table here: the shipped Estes D12, or the
  build's --motor) on the Numerical sheet's rocket, its propellant burned in proportion to the
  impulse delivered, by classical RK4 in REFERENCE_STEPS steps per curve segment from the
  lift-off (the root of thrust = weight in its segment, a quadratic), the coast in closed form.
  :func:`rocketsheet.model.curve.curve_flights` flies the same steps; they are within 2e-5 m of
  the converged flight.

Each speed and height is a running sum (V(n) = dt * SUM of the accelerations to row n): the
schemes' own recurrences, written so that no column reads its own previous row, and the
validator never takes these tables for a team's own method 2 or 4. The tables stand side by
side on one header row, each with its time column first; three print ranges (methods 2 and 4'
side by side, 4' at the other burn time, the reference and its curve), each one page wide. The
layout is data, here, read by the builder, :func:`reference_values` and the tests.
"""

from __future__ import annotations

from dataclasses import dataclass

from openpyxl.utils import get_column_letter
from openpyxl.workbook.defined_name import DefinedName

from ..engine.address import abs_ref
from ..model import solver
from ..model.params import Scenario
from . import layout, style
from .layout import RUNS_HEADING
from .schema import SheetLayout

TITLE = layout.RUNS_TITLE
HEADER_ROW = 8
FIRST_ROW = HEADER_ROW + 1
#: column widths (Excel units): every table's, the curve's
WIDTH, CURVE_WIDTH = 9.5, 11.0
#: RK4 steps per segment of the thrust curve (within 2e-5 m of the converged apogee)
REFERENCE_STEPS = 2
#: the Comparison sheet's inputs the runs read: Table 2's other burn time and launch mass
OTHER_BURN_TIME, TABLE2_MASS = "$B$4", "$B$5"   # (sheets/comparison.py writes them)


@dataclass(frozen=True)
class RunColumn:
    key: str
    header: str
    first: str          #: formula template of the first row
    formula: str        #: of the next rows; {x_r} this row's column x, {x_p} the previous row's
    number_format: str = "0.000"


@dataclass(frozen=True)
class Run:
    key: str
    title: str
    first_col: int
    columns: tuple[RunColumn, ...]
    apogee_col: str     #: the key of the column whose largest value is the apogee
    speed_col: str

    def letter(self, key: str) -> str:
        return get_column_letter(self.first_col + [c.key for c in self.columns].index(key))


_STEP = RunColumn("step", "Step (n)", "=0", "={step_p}+1", "0")
_TIME = RunColumn("time", "Time t (s)", "={step_r}*{dt}", "={step_r}*{dt}", "0.00")

#: Method 2's scheme (the Numerical sheet's), the engine on while t <= Bt (or t < Bt):
#: a(n) = (thrust - m g - 1/2 Cd rho A V(n-1)^2)/m, V(n) = V(n-1) + a(n) dt, H(n) = H(n-1) + V(n) dt
#: (recurrences, as the method sheets are: a running SUM from the first row would read n cells
#: in row n, n^2/2 in all, minutes at dt = 0.001 s)
_MASS = "IF({thrust_r}>0,{m0},{mb})"
NUMERICAL_RUN = Run("numerical", "2 Numerical at the other burn time", 1, (
    _STEP, _TIME,
    RunColumn("thrust", "Engine Thrust (N)", "=IF({on},{impulse}/{bt},0)",
              "=IF({on},{impulse}/{bt},0)"),
    RunColumn("acc", "Acc. a (m/s^2)", f"=({{thrust_r}}-{_MASS}*{{g}})/{_MASS}",
              f"=({{thrust_r}}-{_MASS}*{{g}}-0.5*{{cd}}*{{rho}}*{{area}}*{{speed_p}}^2)/{_MASS}"),
    RunColumn("speed", "Speed V (m/s)", "=0", "={speed_p}+{acc_r}*{dt}"),
    RunColumn("height", "Height H (m)", "=0", "={height_p}+{speed_r}*{dt}"),
), "height", "speed")

_WEB_ACC = ("=(IF({time_r}<{bt}-{dt}*1E-6,{impulse}/{bt},0)-{mass_r}*{g}-0.5*{cd}*{rho0}*"
            "EXP(-{prev_alt}/{scale})*{area}*{prev_speed}*ABS({prev_speed}))/{mass_r}")



HEADING = RUNS_HEADING

def _web_run(key: str, title: str, first_col: int) -> Run:
    """Figure 31's scheme: V(n) = V(n-1) + a(n) dt, Y(n) = Y(n-1) + V(n) dt + a(n) dt^2/2."""
    return Run(key, title, first_col, (
        _STEP, _TIME,
        RunColumn("mass", "Mass M (kg)", "=MAX({m0}-{mp}/{bt}*{time_r},{m0}-{mp})",
                  "=MAX({m0}-{mp}/{bt}*{time_r},{m0}-{mp})", "0.00000"),
        RunColumn("acc", "Acc. a (m/s^2)",
                  _WEB_ACC.replace("{prev_alt}", "0").replace("{prev_speed}", "0"),
                  _WEB_ACC.replace("{prev_alt}", "{alt_p}").replace("{prev_speed}",
                                                                     "{speed_p}"), "0.00000"),
        RunColumn("speed", "Velocity V (m/s)", "={acc_r}*{dt}", "={speed_p}+{acc_r}*{dt}",
                  "0.00000"),
        RunColumn("alt", "Altitude Y (m)", "={speed_r}*{dt}+0.5*{acc_r}*{dt}^2",
                  "={alt_p}+{speed_r}*{dt}+0.5*{acc_r}*{dt}^2", "0.00000"),
    ), "alt", "speed")


WEB_RUN = _web_run("web", "4' Figure 31's scheme on Table 2's launch mass", 7)
WEB_OTHER_RUN = _web_run("web_other", "4' the same, at the other burn time", 14)
TIME_STEP_RUNS = (NUMERICAL_RUN, WEB_RUN, WEB_OTHER_RUN)

# ----------------------------------------------------------------------------------------
# The physical reference: RK4 on the curve

REFERENCE_COL = 22          #: its first column (V)
#: (key, header, number format, formula): {x_r} this row's column x, {x_p} the previous row's;
#: the curve point i's time, thrust, impulse to it and the segment's slope are helper columns,
#: and so are the thrust and the mass at each RK4 stage's time (start, middle, end)
_F = "={Fi_r}+({at}-{ti_r})*{si_r}"
_M = "={m0}-{mp}*({Ji_r}+({at}-{ti_r})*({Fi_r}+{F})/2)/{impulse}"
_ACC = "=({F}-{M}*{g}-{k}*{v}*ABS({v}))/{M}"
#: the stages: (name, time, speed); k1 at the start, k2 and k3 at the middle, k4 at the end
_STAGES = (("a1", "0", "{speed_r}"), ("a2", "h", "({speed_r}+{dt_r}/2*{a1_r})"),
           ("a3", "h", "({speed_r}+{dt_r}/2*{a2_r})"), ("a4", "1", "({speed_r}+{dt_r}*{a3_r})"))
_AT = {"0": "{time_r}", "h": "({time_r}+{dt_r}/2)", "1": "({time_r}+{dt_r})"}

REFERENCE_COLUMNS = (
    ("time", "Time t (s)", "0.0000", "={start_r}+MOD({step_r},{N})*{dt_r}"),
    ("point", "Curve point i", "0", "=INT({step_r}/{N})+1"),
    ("dt", "Step (s)", "0.00000", "=MAX(INDEX({T},{point_r}+1)-{start_r},0)/{N}"),
    ("speed", "Speed V (m/s)", "0.00000", "speed"),
    ("height", "Height H (m)", "0.00000", "height"),
    *((a, f"k{a[1]} (m/s^2)", "0.0000",
       _ACC.replace("{F}", f"{{F{at}_r}}").replace("{M}", f"{{M{at}_r}}").replace("{v}", v))
      for a, at, v in _STAGES),
    ("dv", "dV of the step (m/s)", "0.000000",
     "={dt_r}/6*({a1_r}+2*{a2_r}+2*{a3_r}+{a4_r})"),
    ("dh", "dH of the step (m)", "0.000000",
     "={dt_r}*({speed_r}+{dt_r}*({a1_r}+{a2_r}+{a3_r})/6)"),
    # helpers: the step, the curve point's values, the stages' thrust and mass (grouped and
    # collapsed)
    ("step", "Step (n)", "0", "step"),
    ("ti", "t(i) (s)", "0.000", "=INDEX({T},{point_r})"),
    ("Fi", "F(i) (N)", "0.000", "=INDEX({Fc},{point_r})"),
    ("Ji", "J(i) (N-s)", "0.0000", "=INDEX({J},{point_r})"),
    ("si", "Slope (N/s)", "0.000",
     "=(INDEX({Fc},{point_r}+1)-{Fi_r})/(INDEX({T},{point_r}+1)-{ti_r})"),
    ("start", "Segment start (s)", "0.00000", "=MAX({ti_r},{liftoff})"),
    *((f"F{at}", f"Thrust at stage {at} (N)", "0.000", _F.replace("{at}", _AT[at]))
      for at in ("0", "h", "1")),
    *((f"M{at}", f"Mass at stage {at} (kg)", "0.00000",
       _M.replace("{at}", _AT[at]).replace("{F}", f"{{F{at}_r}}")) for at in ("0", "h", "1")),
)
REFERENCE_HELPERS = ("dv", "dh", "step", "ti", "Fi", "Ji", "si", "start", "F0", "Fh", "F1", "M0",
                     "Mh", "M1")
#: the curve table, right of the reference (blue time and thrust; impulse and the lift-off
#: test live)
CURVE_COL = REFERENCE_COL + len(REFERENCE_COLUMNS) + 1
CURVE_HEADERS = ("Curve time (s)", "Curve thrust (N)", "Impulse to here (N-s)",
                 "Thrust - weight (N)", "Lifted off by here")
CURVE_NAMES = ("Reference_CurveTime", "Reference_CurveThrust", "Reference_CurveImpulse")
#: the reference's summary cells, under its title: (key, label, number format)
REFERENCE_SUMMARY = (
    ("propellant", "Curve's propellant (kg)", "0.0000"),
    ("impulse", "Curve's impulse I (N-s)", "0.0000"),
    ("k", "k = 1/2 rho Cd A (kg/m)", "0.0000000"),
    ("liftoff_point", "Lift-off: segment to point", "0"),
    ("liftoff", "Lift-off time (s)", "0.00000"),
    ("burnout_speed", "Burnout speed (m/s)", "0.0000"),
    ("max_speed", "Max speed (m/s)", "0.0000"),
    ("coast", "Coast altitude yc (m)", "0.0000"),
    ("apogee", "Apogee (m)", "0.0000"),
    ("apogee_time", "Time of apogee (s)", "0.000"),
)
#: the time-step runs' summary cells, under each title
RUN_SUMMARY = (("apogee", "Apogee (m)", "0.00000"), ("apogee_time", "Time of apogee (s)", "0.00"),
               ("max_speed", "Max speed (m/s)", "0.00000"))


def reference_letter(key: str) -> str:
    return get_column_letter(REFERENCE_COL + [k for k, *_ in REFERENCE_COLUMNS].index(key))


def _summary_cells(run: str, key: str) -> tuple[int, int, int]:
    """(row, label column, value column) of a summary cell: the reference's two groups of five
    rows, a time-step run's three rows under its title."""
    if run == "reference":
        k = [x for x, *_ in REFERENCE_SUMMARY].index(key)
        col = REFERENCE_COL + 4 * (k // 5)
        return 3 + k % 5, col, col + 3
    r = next(x for x in TIME_STEP_RUNS if x.key == run)
    return 4 + [x for x, *_ in RUN_SUMMARY].index(key), r.first_col, r.first_col + 3


def summary_ref(run: str, key: str) -> str:
    """Address of a summary cell: of a time-step run (by its key) or of "reference"."""
    row, _label, col = _summary_cells(run, key)
    return f"{get_column_letter(col)}{row}"


def _sheet_ref(sheet: SheetLayout, key: str) -> str:
    return f"'{sheet.title}'!{abs_ref(sheet.cell(key).ref)}"


def _inputs(run: Run) -> dict[str, str]:
    """The cells a run reads: its method sheet's inputs (and results of inputs), Table 2's."""
    comparison = f"'{layout.COMPARISON_TITLE}'!"
    if run is NUMERICAL_RUN:
        n = layout.NUMERICAL
        out = {k: _sheet_ref(n, k) for k in ("m0", "mb", "g", "cd", "rho", "area", "impulse",
                                             "dt")}
        out["bt"] = comparison + OTHER_BURN_TIME
        return out
    w = layout.WEB_NUMERICAL
    out = {k: _sheet_ref(w, k) for k in ("mp", "g", "cd", "rho0", "scale", "area", "impulse",
                                         "dt")}
    out["m0"] = comparison + TABLE2_MASS
    out["bt"] = _sheet_ref(w, "burn_time") if run is WEB_RUN else comparison + OTHER_BURN_TIME
    return out


#: Rows of a run: this share of its method sheet's table (which runs 1 s past apogee), or
#: more if the run needs more. A length that depends on the method tables' alone keeps two
#: builds of equal tables equal (a roster reuses a built workbook for every such team).
ROWS_FACTOR = 1.2


def rows_of(scenario: Scenario, table2_mass_kg: float, other_bt_s: float,
            table_rows: dict[str, int]) -> dict[str, int]:
    """Rows of each time-step run: ROWS_FACTOR times its method table's ``table_rows`` (by
    sheet title), or the solver's rows to the first negative speed plus 1 s if more."""
    import math

    from ..model.compare import table2_inputs
    p = scenario.numerical.replace(burn_time_s=other_bt_s)
    web = table2_inputs(scenario.web_numerical, table2_mass_kg)
    base = {"numerical": table_rows.get(layout.NUMERICAL.title, 0),
            "web": table_rows.get(layout.WEB_NUMERICAL.title, 0)}
    need = {"numerical": solver.numerical_rows_needed(p),
            "web": solver.web_numerical_rows_needed(web),
            "web_other": solver.web_numerical_rows_needed(web.replace(burn_time_s=other_bt_s))}
    return {k: max(n, math.ceil(ROWS_FACTOR * base["numerical" if k == "numerical" else "web"]))
            for k, n in need.items()}


def build_runs(wb, scenario: Scenario, motor, student: bool, table2_mass_kg: float,
               other_bt_s: float, table_rows: dict[str, int]):
    """Add the Runs sheet (after the Comparison sheet, whose inputs it reads); ``table_rows``:
    the method tables' rows, by sheet title."""
    ws = wb.create_sheet(TITLE)
    ws["A1"] = HEADING
    ws["A2"] = ("Each table: its method sheet's inputs, with Table 2's burn time or launch mass "
                "from the Comparison sheet (blue there). The physical reference: the blue "
                "thrust curve on the Numerical sheet's rocket, RK4.")
    rows = rows_of(scenario, table2_mass_kg, other_bt_s, table_rows)
    cutoff = scenario.numerical.thrust_cutoff
    for run in TIME_STEP_RUNS:
        _write_run(ws, run, rows[run.key], cutoff, student)
    last_time_col = WEB_OTHER_RUN.first_col + len(WEB_OTHER_RUN.columns) - 1
    ref_last = _write_reference(wb, ws, motor, student)
    for col in range(1, CURVE_COL + len(CURVE_HEADERS)):
        ws.column_dimensions[get_column_letter(col)].width = WIDTH
    for col in range(CURVE_COL, CURVE_COL + len(CURVE_HEADERS)):
        ws.column_dimensions[get_column_letter(col)].width = CURVE_WIDTH
    curve_helpers = [get_column_letter(CURVE_COL + j) for j in (3, 4)]   # the lift-off test
    ws.column_dimensions.group(*curve_helpers, hidden=True, outline_level=1)
    ws.row_dimensions[HEADER_ROW].height = 3 * style.LINE_PT + 4
    helpers = [reference_letter(k) for k in REFERENCE_HELPERS]
    ws.column_dimensions.group(helpers[0], helpers[-1], hidden=True, outline_level=1)
    pair_last = WEB_RUN.first_col + len(WEB_RUN.columns) - 1
    style.fit_notes(ws, (("A2", ws["A2"].value),), pair_last)
    ws["A1"].font = style.TITLE
    end = {run.key: FIRST_ROW + rows[run.key] - 1 for run in TIME_STEP_RUNS}
    web2 = WEB_OTHER_RUN
    areas = [  # methods 2 and 4' side by side; 4' at the other burn time; the reference
        f"A1:{get_column_letter(pair_last)}{max(end['numerical'], end['web'])}",
        f"{get_column_letter(web2.first_col)}1:{get_column_letter(last_time_col)}"
        f"{end['web_other']}",
        f"{get_column_letter(REFERENCE_COL)}1:{get_column_letter(CURVE_COL + 2)}{ref_last}"]
    scale = style.print_setup(ws, pair_last, print_area=areas[0],
                              title_rows=f"{HEADER_ROW}:{HEADER_ROW}")
    visible = (len(REFERENCE_COLUMNS) - len(REFERENCE_HELPERS) + 1) * WIDTH + 3 * CURVE_WIDTH
    widest = visible * style.POINTS_PER_CHAR + 13 * 3.75
    ws.page_setup.scale = max(style.MIN_SCALE, min(scale, int(100 * style.PAGE_WIDTH_PT /
                                                               widest)))
    ws.print_area = areas
    _page_breaks(ws, max(end.values()) - FIRST_ROW + 1, ws.page_setup.scale)
    ws.freeze_panes = f"A{FIRST_ROW}"
    return ws


def _page_breaks(ws, rows: int, scale: int) -> None:
    """Every print range breaks at the same rows: the first page under the titles, then pages
    of equal length (no last page of a few stray rows); the header row on each."""
    from openpyxl.worksheet.pagebreak import Break
    page = style.PAGE_HEIGHT_PT * 100 / scale
    header = ws.row_dimensions[HEADER_ROW].height or style.ROW_PT
    first = int((page - style.rows_pt(ws, 1, HEADER_ROW)) / style.ROW_PT)
    if rows <= first:
        return
    capacity = int((page - header) / style.ROW_PT)
    more = -(-(rows - first) // capacity)
    per = -(-(rows - first) // more)
    for k in range(more):
        ws.row_breaks.append(Break(id=FIRST_ROW - 1 + first + k * per))


def _names(run: Run, rows: int, row: int | None, cutoff: str) -> dict[str, str]:
    names = dict(_inputs(run))
    for c in run.columns:
        letter = run.letter(c.key)
        names[f"{c.key}_col"] = f"${letter}${FIRST_ROW}:${letter}${FIRST_ROW + rows - 1}"
        names[f"{c.key}_row0"], names[f"{c.key}_row1"] = (f"${letter}${FIRST_ROW + k}"
                                                          for k in (0, 1))
        if row is not None:
            names[f"{c.key}_r"], names[f"{c.key}_p"] = f"{letter}{row}", f"{letter}{row - 1}"
    if row is not None:
        names["on"] = layout.THRUST_ON[cutoff].format(time_r=names["time_r"], burn_time=names["bt"],
                                                      dt=names["dt"])
    return names


def _write_run(ws, run: Run, rows: int, cutoff: str, student: bool) -> None:
    from .methods import fill_template
    ws.cell(3, run.first_col, run.title).font = style.BOLD
    for c in run.columns:
        style.style_header(ws.cell(HEADER_ROW, run.first_col + [x.key for x in run.columns]
                                   .index(c.key), c.header))
    names = _names(run, rows, None, cutoff)
    for key, label, fmt in RUN_SUMMARY:
        row, label_col, _ = _summary_cells(run.key, key)
        ws.cell(row, label_col, label)
        cell = ws[summary_ref(run.key, key)]
        cell.number_format = fmt
        if student:
            style.style_student(cell)
            continue
        col = names[f"{run.apogee_col}_col"]
        cell.value = {"apogee": f"=MAX({col})",
                      "apogee_time": f"=INDEX({names['time_col']},MATCH({abs_ref(summary_ref(run.key, 'apogee'))},{col},0))",
                      "max_speed": f"=MAX({names[f'{run.speed_col}_col']})"}[key]
    if student:
        return
    for n in range(rows):
        row = FIRST_ROW + n
        names = _names(run, rows, row, cutoff)
        for c in run.columns:
            cell = ws[f"{run.letter(c.key)}{row}"]
            cell.value = fill_template(c.first if n == 0 else c.formula, names)
            cell.number_format = c.number_format


def _write_reference(wb, ws, motor, student: bool) -> int:
    """The reference's table, its summary and its curve; returns its last row."""
    from .methods import fill_template
    n = layout.NUMERICAL
    ws.cell(1, REFERENCE_COL, "Physical reference: the thrust curve, propellant burned with "
                              "the impulse delivered (RK4)").font = style.BOLD
    points = len(motor.time_s)
    first_pt, last_pt = FIRST_ROW, FIRST_ROW + points - 1
    cc = [get_column_letter(CURVE_COL + j) for j in range(len(CURVE_HEADERS))]
    rng = {k: f"${c}${first_pt}:${c}${last_pt}" for k, c in zip(("T", "Fc", "J", "S", "L"), cc)}
    inputs = {k: _sheet_ref(n, k) for k in ("m0", "g", "cd", "rho", "area")}
    summary = {k: abs_ref(summary_ref("reference", k)) for k, *_ in REFERENCE_SUMMARY}
    names = dict(inputs, N=str(REFERENCE_STEPS), mp=summary["propellant"],
                 impulse=summary["impulse"], liftoff=summary["liftoff"], k=summary["k"], **rng)
    # the curve
    for j, head in enumerate(CURVE_HEADERS):
        style.style_header(ws.cell(HEADER_ROW, CURVE_COL + j, head))
    t, f, jc, sc, lc = cc
    for i, (time_s, thrust_n) in enumerate(zip(motor.time_s, motor.thrust_n)):
        r = first_pt + i
        for col, v in ((t, time_s), (f, thrust_n)):
            cell = ws[f"{col}{r}"]
            cell.value = v
            style.style_input(cell)
            cell.number_format = "0.000"
        formulas = {jc: "=0" if i == 0 else f"={jc}{r - 1}+({t}{r}-{t}{r - 1})*({f}{r}+{f}{r - 1})/2",
                    sc: f"={f}{r}-({names['m0']}-{names['mp']}*{jc}{r}/{names['impulse']})*"
                        f"{names['g']}",
                    lc: f"={sc}{r}>0" if i == 0 else f"=OR({lc}{r - 1},{sc}{r}>0)"}
        for col, text in formulas.items():
            cell = ws[f"{col}{r}"]
            cell.number_format = "0.0000"
            if student:
                style.style_student(cell)
            else:
                cell.value = text
    for name, col in zip(CURVE_NAMES, (t, f, jc)):
        wb.defined_names[name] = DefinedName(name, attr_text=f"'{TITLE}'!${col}${first_pt}:"
                                                              f"${col}${last_pt}")
    note = ws[f"{t}{last_pt + 2}"]
    note.value = (f"Thrust curve (blue): {motor.maker} {motor.name}, {motor.source}"[:100])
    note.font = style.NOTE
    # the summary
    jl = summary["liftoff_point"]
    prev = f"INDEX({rng['T']},{jl}-1)"
    f0, s0 = f"INDEX({rng['Fc']},{jl}-1)", (f"(INDEX({rng['Fc']},{jl})-INDEX({rng['Fc']},{jl}-1))/"
                                           f"(INDEX({rng['T']},{jl})-{prev})")
    j0 = f"INDEX({rng['J']},{jl}-1)"
    gmi = f"{names['g']}*{names['mp']}/{names['impulse']}"
    a2, b, c0 = f"({gmi}*{s0}/2)", f"({s0}+{gmi}*{f0})", f"({f0}-{names['g']}*{names['m0']}+{gmi}*{j0})"
    last_row = FIRST_ROW + REFERENCE_STEPS * (points - 1)
    vb = f"{reference_letter('speed')}{last_row}"
    hb = f"{reference_letter('height')}{last_row}"
    mb = f"({names['m0']}-{names['mp']})"
    k = names["k"]
    summary_formulas = {
        "propellant": None,
        "impulse": f"=MAX({rng['J']})",
        "k": f"=0.5*{inputs['cd']}*{inputs['rho']}*{inputs['area']}",
        "liftoff_point": f"=MATCH(TRUE,{rng['L']},0)",
        "liftoff": f"={prev}-2*{c0}/({b}+SQRT({b}^2-4*{a2}*{c0}))",
        "burnout_speed": f"={vb}",
        "max_speed": f"=MAX({reference_letter('speed')}{FIRST_ROW}:{vb})",
        "coast": f"={mb}/(2*{k})*LN(1+{k}*{vb}^2/({mb}*{names['g']}))",
        "apogee": f"={hb}+{summary['coast']}",
        "apogee_time": f"=MAX({rng['T']})+SQRT({mb}/({names['g']}*{k}))*ATAN({vb}*"
                       f"SQRT({k}/({names['g']}*{mb})))",
    }
    for key, label, fmt in REFERENCE_SUMMARY:
        row, label_col, _ = _summary_cells("reference", key)
        ws.cell(row, label_col, label)
        cell = ws[summary_ref("reference", key)]
        cell.number_format = fmt
        if key == "propellant":
            cell.value = motor.propellant_mass_kg
            style.style_input(cell)
        elif student:
            style.style_student(cell)
        else:
            cell.value = summary_formulas[key]
    # the steps
    letters = {key: reference_letter(key) for key, *_ in REFERENCE_COLUMNS}
    for j, (key, head, fmt, _f) in enumerate(REFERENCE_COLUMNS):
        style.style_header(ws.cell(HEADER_ROW, REFERENCE_COL + j, head))
    if student:
        return last_row
    for step in range(REFERENCE_STEPS * (points - 1) + 1):
        r = FIRST_ROW + step
        row = dict(names, **{f"{k}_r": f"{c}{r}" for k, c in letters.items()},
                   **{f"{k}_p": f"{c}{r - 1}" for k, c in letters.items()})
        end = step == REFERENCE_STEPS * (points - 1)   # the burnout row: its time, V and H
        for key, _h, fmt, formula in REFERENCE_COLUMNS:
            if end and key not in ("speed", "height", "step", "time"):     # no step after
                continue
            if end and key == "time":
                formula = f"=MAX({rng['T']})"
            if formula == "step":
                text = "=0" if step == 0 else f"={row['step_p']}+1"
            elif formula in ("speed", "height"):      # the sum of the steps' increments
                inc = letters["dv" if formula == "speed" else "dh"]
                text = "=0" if step == 0 else f"={letters[formula]}{r - 1}+{inc}{r - 1}"
            else:
                text = fill_template(formula, row)
            cell = ws[f"{letters[key]}{r}"]
            cell.value = text
            cell.number_format = fmt
    return last_row


def reference_values(scenario: Scenario, motor, table2_mass_kg: float,
                     other_bt_s: float) -> dict[str, float]:
    """What the Runs sheet's summary cells must show, from the solver and the curve model."""
    from ..model.compare import table2_inputs
    from ..model.curve import curve_flights, motor_inputs
    p = scenario.numerical
    num = solver.numerical(p.replace(burn_time_s=other_bt_s))
    web = table2_inputs(scenario.web_numerical, table2_mass_kg)
    out = {}
    for key, r in (("numerical", num), ("web", solver.web_numerical(web)),
                   ("web_other", solver.web_numerical(web.replace(burn_time_s=other_bt_s)))):
        out[summary_ref(key, "apogee")] = r.apogee_m
        out[summary_ref(key, "apogee_time")] = r.apogee_time_s
        out[summary_ref(key, "max_speed")] = r.max_speed_mps
    q = motor_inputs(p, motor)
    f = curve_flights(motor, q.launch_mass_kg, q.drag_constant_kg_per_m, q.propellant_mass_kg,
                      q.g_mps2, steps_per_segment=REFERENCE_STEPS)
    out[summary_ref("reference", "liftoff")] = float(f.liftoff_time_s[0])
    out[summary_ref("reference", "burnout_speed")] = float(f.burnout_velocity_mps[0])
    out[summary_ref("reference", "max_speed")] = float(f.max_speed_mps[0])
    out[summary_ref("reference", "apogee")] = float(f.apogee_m[0])
    out[summary_ref("reference", "apogee_time")] = float(f.apogee_time_s[0])
    return out
