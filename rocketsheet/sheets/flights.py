"""The Flights sheet, defined as data: the model against the launches of Table 1, live.

Per launch: the measured values of Table 1 (blue, as on the Field Log sheet), whether the
launch is used (blue, 1 or 0) and what Table 1 notes about it, the Fehskens-Malewicki closed
form on that launch's own launch mass and thrust time (one row of formulas), the residuals
(predicted - measured), and their statistics over the launches used. The sheet's Cd and the
share f of the propellant counted as burned while thrusting are blue inputs: f = 0 is the
numerical method's physics solved exactly (what `rocketsheet flights` computes by default),
f = 0.5 the appendix's m = mo - mp/2 (`rocketsheet flights --model fm`). Below them, the fits
of :mod:`rocketsheet.model.fits`, live (their formulas: :mod:`rocketsheet.sheets.flights_fits`),
and a chart of predicted against measured apogee with y = x.

The layout is defined once, here: the inputs, the blocks, the table columns and the statistics,
and where each cell is. The builder (:mod:`rocketsheet.sheets.flights_sheet`) writes them;
:func:`reference_values` and :func:`fit_reference_values` say what they must show, by address,
from the model's own computation; the tests read the same definitions.
"""

from __future__ import annotations

from dataclasses import dataclass

from openpyxl.utils import get_column_letter

from ..engine.address import abs_ref
from ..model.params import Inputs
from . import layout

TITLE = layout.FLIGHTS_TITLE
#: the chart's title and axis titles (words the print test looks for on one page)
CHART_TITLE = "Predicted against measured apogee"
CHART_AXES = ("Measured apogee, m", "Predicted apogee, m")


@dataclass(frozen=True)
class FlightInput:
    key: str
    ref: str
    label: str
    unit: str
    name: str
    param: str | None = None      #: Inputs field the value comes from
    value: float | None = None    #: or a fixed default
    formula: str | None = None    #: a result (black) instead of an input
    number_format: str = "0.000"


INPUTS = (
    FlightInput("cd", "B4", "C (drag coefficient)", "no unit", "Flights_Cd", "drag_coefficient",
                number_format="0.00"),
    FlightInput("f", "B5", "Propellant share f burned (thrusting)", "",
                "Flights_PropellantShare", value=0.0, number_format="0.00"),
    FlightInput("impulse", "B6", "Engine impulse", "N-s", "Flights_Impulse", "total_impulse_ns",
                number_format="0.00"),
    FlightInput("mp", "B7", "Propellant", "kg", "Flights_PropellantMass", "propellant_mass_kg"),
    FlightInput("diameter", "B8", "Diameter", "m", "Flights_Diameter", "diameter_m"),
    FlightInput("rho", "B9", "rho (air density)", "kg/m^3", "Flights_AirDensity",
                "air_density_kgm3", number_format="0.00"),
    FlightInput("g", "B10", "Gravity Acceleration", "m/sec^2", "Flights_Gravity", "g_mps2",
                number_format="0.00"),
    FlightInput("area", "B11", "Area", "m^2", "Flights_Area", formula="=PI()*({diameter}/2)^2",
                number_format="0.0000000"),
    FlightInput("k", "B12", "k = 1/2 rho Cd A", "kg/m", "Flights_k",
                formula="=0.5*{rho}*{cd}*{area}", number_format="0.0000000"),
)


@dataclass(frozen=True)
class FlightColumn:
    key: str
    header: str
    formula: str                  #: template: {key} of an input, {col} of this row
    number_format: str = "0.000"
    measured: bool = False        #: given data (blue, or a formula over it), not programmed
    source: str | None = None     #: Field Log value copied (blue): a fieldlog.COLUMNS key,
    #: or "sequence" / "rocket_id" / "used" / "note"



COLUMNS = (
    FlightColumn("launch", "Launch", "", "0", True, "sequence"),
    FlightColumn("rocket", "Rocket ID", "", "General", True, "rocket_id"),
    FlightColumn("used", "Used in the statistics and fits (1/0)", "", "0", True, "used"),
    FlightColumn("mass", "Launch mass mo (kg)", "", "0.000", True, "launch_mass_kg"),
    FlightColumn("bt", "Thrust time tb (s)", "", "0.00", True, "thrust_time_s"),
    FlightColumn("apogee_meas", "Measured apogee (m)", "", "0", True, "apogee_m"),
    FlightColumn("speed_meas", "Measured max speed (m/s)", "", "0", True, "max_speed_mps"),
    FlightColumn("coast_meas", "Measured coast time (s)", "", "0.00", True, "coast_time_s"),
    FlightColumn("time_meas", "Measured time to apogee (s)",
                 '=IF(ISNUMBER({coast_meas}),{bt}+{coast_meas},"n/a")', "0.00", True),
    FlightColumn("thrust", "Thrust F = I/tb (N)", "={impulse}/{bt}"),
    FlightColumn("m", "Thrusting mass m = mo - f mp (kg)", "={mass}-{f}*{mp}", "0.0000"),
    FlightColumn("mb", "Burnout mass mb (kg)", "={mass}-{mp}", "0.0000"),
    FlightColumn("q", "q = SQRT(k (F - m g))", "=SQRT({k}*({thrust}-{m}*{g}))", "0.00000"),
    FlightColumn("vb", "Predicted max speed vb (m/s)",
                 "=SQRT(({thrust}-{m}*{g})/{k})*TANH({bt}/{m}*{q})", "0.00"),
    FlightColumn("yb", "Burnout altitude yb (m)", "={m}/{k}*LN(COSH({bt}/{m}*{q}))", "0.00"),
    FlightColumn("yc", "Coast altitude yc (m)", "={mb}/(2*{k})*LN({k}*{vb}^2/({mb}*{g})+1)",
                 "0.00"),
    FlightColumn("tc", "Coast time tc (s)",
                 "=SQRT({mb}/({g}*{k}))*ATAN({vb}*SQRT({k}/({g}*{mb})))", "0.00"),
    FlightColumn("apogee", "Predicted apogee (m)", "={yb}+{yc}", "0.00"),
    FlightColumn("time", "Predicted time to apogee (s)", "={bt}+{tc}", "0.00"),
    FlightColumn("res_apogee", "Apogee residual (m)", "={apogee}-{apogee_meas}", "+0.00;-0.00"),
    FlightColumn("res_speed", "Max speed residual (m/s)", "={vb}-{speed_meas}", "+0.00;-0.00"),
    FlightColumn("res_time", "Time residual (s)",
                 '=IF(ISNUMBER({time_meas}),{time}-{time_meas},"n/a")', "+0.00;-0.00"),
    FlightColumn("loo_cd", "Cd without this launch (one Gauss-Newton step)", "fit:loo:cd",
                 "0.0000"),
    FlightColumn("loo_cd_res", "Leave-one-out residual, Cd fit, linearised (m)",
                 "fit:loo_res:cd", "+0.00;-0.00"),
    FlightColumn("loo_imp", "Impulse without this launch (one step, N-s)", "fit:loo:impulse",
                 "0.000"),
    FlightColumn("loo_imp_res", "Leave-one-out residual, impulse fit, linearised (m)",
                 "fit:loo_res:impulse", "+0.00;-0.00"),
    FlightColumn("note", "Table 1's note", "", "General", True, "note"),
    # an empty column before the hidden helpers: LibreOffice prints a hidden column's "###"
    # at the edge of the print range when the helpers follow the last printed column
    FlightColumn("gap", "", "", "General", True, "gap"),
    # helpers of the fits: grouped and collapsed, last
    # what the fits' closed form needs of each launch, whatever the Cd
    FlightColumn("d", "Excess thrust D = F - m g (N)", "={thrust}-{m}*{g}", "0.0000"),
    FlightColumn("beta", "tb/m SQRT(D): the closed form's TANH argument is beta SQRT(k)",
                 "={bt}/{m}*SQRT({d})", "0.00000"),
    FlightColumn("delta", "D/(mb g)", "={d}/({mb}*{g})", "0.00000"),
    FlightColumn("mg", "m g (N)", "={m}*{g}", "0.0000"),
    FlightColumn("gamma", "tb/m (s/kg)", "={bt}/{m}", "0.00000"),
    FlightColumn("inv_bt", "1/tb (1/s)", "=1/{bt}", "0.00000"),
    # each launch at the fits: residual r, and D = A(x + h) - A(x - h) = 2h A'
    FlightColumn("r_cd", "Residual at the fitted Cd (m)", "fit:r:cd", "0.0000"),
    FlightColumn("d_cd", "A(Cd + h) - A(Cd - h) (m)", "fit:d:cd", "0.000000"),
    FlightColumn("r_imp", "Residual at the fitted impulse (m)", "fit:r:impulse", "0.0000"),
    FlightColumn("d_imp", "A(I + h) - A(I - h) (m)", "fit:d:impulse", "0.000000"),
)
#: The first helper column: it and the columns after it are grouped and collapsed.
FIRST_HELPER = "d"
HELPER_COLUMNS = tuple(c.key for c in COLUMNS[[c.key for c in COLUMNS].index(FIRST_HELPER):])

#: quantity key of model.flights.QUANTITIES -> (label, predicted, measured, residual column):
#: the statistics weigh each launch by {w}, 1 where it is used (and for the time measured)
STAT_QUANTITIES = (
    ("apogee_m", "Apogee (m)", "apogee", "apogee_meas", "res_apogee"),
    ("max_speed_mps", "Max speed (m/s)", "vb", "speed_meas", "res_speed"),
    ("apogee_time_s", "Time to apogee (s)", "time", "time_meas", "res_time"),
)
STATS_HEADER_ROW = 3
STATS_FIRST_COL = 4   # D
#: (Statistics attribute, header, formula template over the ranges {p} {m} {r}, the weights
#: {w} and the cells {n} {mean} {pbar} {mbar}); SUMPRODUCT takes the "n/a" of a launch
#: without a measured time as 0, and its weight is 0
STATS = (
    ("count", "n", "=SUMPRODUCT({w})"),
    ("mean_residual", "Mean residual", "=SUMPRODUCT({w},{r})/{n}"),
    ("rms_residual", "RMS residual", "=SQRT(SUMPRODUCT({w},{r},{r})/{n})"),
    ("sd_residual", "SD of residuals", "=SQRT((SUMPRODUCT({w},{r},{r})-{n}*{mean}^2)/({n}-1))"),
    ("correlation", "Correlation r (pred, meas)",
     "=(SUMPRODUCT({w},{p},{m})-{n}*{pbar}*{mbar})/SQRT((SUMPRODUCT({w},{p},{p})-{n}*{pbar}^2)"
     "*(SUMPRODUCT({w},{m},{m})-{n}*{mbar}^2))"),
    ("mean_measured", "Mean measured", "=SUMPRODUCT({w},{m})/{n}"),
    ("mean_predicted", "Mean predicted", "=SUMPRODUCT({w},{p})/{n}"),
)
LINE_ROWS = (9, 10)   #: the two points of the y = x line, in D:E
CHART_AXIS_M = (60, 140)  #: both axes of the chart, m (Cd from about 0.7 to 3 stays inside)

#: Rows of the block between the statistics and the table: the fits (below), then the
#: chart, each a page.
FITS_ROW = 16
FITS_LAST_ROW = 38
CHART_ROW = FITS_LAST_ROW + 3     #: a row of margin above it, on the page of the chart
CHART_ROWS = 25

HEADER_ROW = CHART_ROW + CHART_ROWS + 1
FIRST_COL = 1


_LETTERS = {c.key: get_column_letter(FIRST_COL + j) for j, c in enumerate(COLUMNS)}


def column_letter(key: str) -> str:
    return _LETTERS[key]


def stat_ref(quantity: str, attr: str) -> str:
    """Address of one statistic, e.g. stat_ref("apogee_m", "rms_residual") -> "F4"."""
    row = STATS_HEADER_ROW + 1 + [q[0] for q in STAT_QUANTITIES].index(quantity)
    col = STATS_FIRST_COL + 1 + [s[0] for s in STATS].index(attr)
    return f"{get_column_letter(col)}{row}"


def stat_name(quantity: str, attr: str) -> str:
    return f"Flights_{quantity}_{attr}"


def launch_rows(launches) -> list[tuple[int, object]]:
    """(Field Log row, launch) of each launch the sheet predicts: those with a launch mass and
    a thrust time, as ``rocketsheet flights`` takes them."""
    out = []
    for i, ln in enumerate(launches):
        if ln.values["launch_mass_kg"] is not None and ln.values["thrust_time_s"] is not None:
            out.append((layout.FIELD_LOG_HEADER_ROW + 1 + i, ln))
    return out


# ------------------------------------------------------------------------------------------
# The fits block

FIT_HEADER_ROW = FITS_ROW + 1
FIT_ROWS = {"cd": FITS_ROW + 2, "impulse": FITS_ROW + 3}
#: (key, header, number format) of the fit table's columns, from B
FIT_COLUMNS = (("cd", "Cd", "0.0000"), ("impulse", "Impulse (N-s)", "0.000"),
               ("n", "Launches used", "0"), ("rms", "RMS residual, in sample (m)", "0.000"),
               ("loo", "RMS residual, leave-one-out, linearised (m)", "0.000"),
               ("mean", "Mean residual (m)", "+0.000;-0.000"))
FIT_LABELS = {"cd": "Effective Cd (the impulse above kept)",
              "impulse": "Impulse (the Cd above kept)"}
MEANING_ROWS = {"cd": FITS_ROW + 4, "impulse": FITS_ROW + 5, "loo": FITS_ROW + 6}
STUDY_ROW = FITS_ROW + 8
STUDY_HEADER_ROW = STUDY_ROW + 1
STUDY_ROWS = {"launch_mass_kg": STUDY_ROW + 2, "thrust_time_s": STUDY_ROW + 3}
STUDY_COLUMNS = (("mean", "Mean over the launches used", "0.000"),
                 ("measured", "Measured slope, least squares (m per unit)", "+0.00;-0.00"),
                 ("model", "The model's d(apogee)/d(input), mean launch, Cd fitted",
                  "+0.00;-0.00"),
                 ("own", "RMS, each launch's own value (m)", "0.000"),
                 ("held", "RMS, the input held at the mean, Cd refitted (m)", "0.000"),
                 ("cd_held", "That Cd", "0.0000"), ("verdict", "Each launch's own value", "@"))
STUDY_LABELS = {"launch_mass_kg": "Launch mass (kg)", "thrust_time_s": "Thrust time (s)"}
STUDY_NOTE_ROW = STUDY_ROW + 4
ITER_ROW = STUDY_ROW + 6
ITER_HEADER_ROW = ITER_ROW + 1
#: the fits' columns of steps, from B: (key, header)
ITER_COLUMNS = (("cd", "Cd fit"), ("impulse", "Impulse fit (N-s)"),
                ("launch_mass_kg", "Cd, launch mass held at the mean"),
                ("thrust_time_s", "Cd, thrust time held at the mean"))
#: steps of each fit from its start: Gauss-Newton for a Cd (from the sheet's Cd, or for the
#: residual study's from the fitted Cd, a few thousandths away), Newton for the impulse
STEPS = {"cd": 5, "impulse": 4, "launch_mass_kg": 2, "thrust_time_s": 2}
FIT_STEPS = max(STEPS.values())
#: central-difference steps of A' (Cd, N*s: the model's LINEARISED_STEP) and of the model's
#: slope (relative)
STEP_CD, STEP_IMPULSE, STEP_INPUT = "1E-4", "1E-3", "1E-4"
assert ITER_HEADER_ROW + 1 + FIT_STEPS <= FITS_LAST_ROW

#: At the fits, beside their steps: for the Cd fit SQRT(k) and k at Cd, Cd + h and Cd - h (the
#: table's closed forms read them), and each fit's SUM(w r D) and SUM(w D^2) (its
#: leave-one-out steps read them): (key, header), from column G
AT_FIT_COLUMNS = (("label", "At the fit"), ("sqrt_k", "SQRT(k)"), ("k", "k (kg/m)"),
                  ("s_rd", "SUM(w r D)"), ("s_dd", "SUM(w D^2)"))
AT_FIT_ROWS = {"cd": ITER_HEADER_ROW + 1, "cd_up": ITER_HEADER_ROW + 2,
               "cd_down": ITER_HEADER_ROW + 3, "impulse": ITER_HEADER_ROW + 4}
AT_FIT_LABELS = {"cd": "Cd", "cd_up": "Cd + h", "cd_down": "Cd - h", "impulse": "Impulse"}
AT_FIT_COL = 7


def at_fit_ref(row: str, key: str) -> str:
    col = AT_FIT_COL + [k for k, _ in AT_FIT_COLUMNS].index(key)
    return f"${get_column_letter(col)}${AT_FIT_ROWS[row]}"


#: Cells that are zero at a converged fit up to rounding (its gradient SUM(w r D), 26 terms of
#: some hundreds each): two engines agree on them to about 1e-12 absolute, not relatively
ZERO_AT_FIT = tuple(at_fit_ref(row, "s_rd").replace("$", "") for row in ("cd", "impulse"))
#: the absolute difference allowed on them between engines (m^2 per unit of the fitted value)
ZERO_AT_FIT_TOLERANCE = 1e-9


#: the rows of this block that hold a title (bold), a note (wrapped) or a table header
TITLE_ROWS = (FITS_ROW, STUDY_ROW, ITER_ROW)
NOTE_ROWS = (*MEANING_ROWS.values(), STUDY_NOTE_ROW)
HEADER_ROWS = (FIT_HEADER_ROW, STUDY_HEADER_ROW, ITER_HEADER_ROW)


def fit_ref(fit: str, key: str) -> str:
    """Address of a cell of the fit table, e.g. fit_ref("cd", "loo")."""
    return f"{get_column_letter(2 + [k for k, _, _ in FIT_COLUMNS].index(key))}{FIT_ROWS[fit]}"


def study_ref(key: str, column: str) -> str:
    col = 2 + [k for k, _, _ in STUDY_COLUMNS].index(column)
    return f"{get_column_letter(col)}{STUDY_ROWS[key]}"


def iteration_ref(fit: str, step: int) -> str:
    """Address of step ``step`` (0 = the start) of one fit."""
    col = 2 + [k for k, _ in ITER_COLUMNS].index(fit)
    return f"{get_column_letter(col)}{ITER_HEADER_ROW + 1 + step}"


#: the means the residual study holds an input at, for the table's helper columns
HELD = {"held_mass": abs_ref(study_ref("launch_mass_kg", "mean")),
        "held_bt": abs_ref(study_ref("thrust_time_s", "mean"))}


def reference_values(p: Inputs, cd: float | None = None) -> dict[str, float]:
    """What the Flights sheet must show, by cell address, from ``rocketsheet flights``'s own
    computation (model ``numerical``, the sheet's default f = 0, every launch used): the
    predictions, residuals and statistics, to rounding."""
    from ..model.flights import FlightModel, compare, field_flights
    field = field_flights()
    cmp = compare(FlightModel(p), p.drag_coefficient if cd is None else cd, field)
    out: dict[str, float] = {}
    first = HEADER_ROW + 1
    for n in range(len(field.launches)):
        r = first + n
        for key, quantity in (("apogee", "apogee_m"), ("vb", "max_speed_mps"),
                              ("time", "apogee_time_s")):
            out[f"{column_letter(key)}{r}"] = float(cmp.predicted[quantity][n])
        out[f"{column_letter('res_apogee')}{r}"] = float(cmp.residuals("apogee_m")[n])
        out[f"{column_letter('res_speed')}{r}"] = float(cmp.residuals("max_speed_mps")[n])
    for quantity, *_ in STAT_QUANTITIES:
        st = cmp.stats[quantity]
        for attr, _h, _f in STATS:
            out[stat_ref(quantity, attr)] = float(getattr(st, attr))
    return out


def fit_reference_values(p, cd: float | None = None) -> dict[str, float]:
    """What the fits of the Flights sheet must show, by cell address, from
    :mod:`rocketsheet.model.fits` (golden-section search to a bracket of FIT_TOLERANCE: the
    sheet's steps reach the same minimum, so the two agree to about 1e-8 in the fitted value
    and 1e-6 m in a residual)."""
    from ..model.fits import fit_cd, fit_impulse, residual_study
    from ..model.flights import FlightModel, field_flights
    model = FlightModel(p)
    field = field_flights()
    fit = fit_cd(model, field)
    imp = fit_impulse(model, field, p.drag_coefficient if cd is None else cd)
    out: dict[str, float] = {}
    first = HEADER_ROW + 1
    for key, f in (("cd", fit), ("impulse", imp)):
        out[fit_ref(key, key)] = f.cd if key == "cd" else f.impulse_ns
        out[fit_ref(key, "n")] = f.launches_used
        out[fit_ref(key, "rms")] = f.rms_residual_m
        out[fit_ref(key, "loo")] = f.linearised_loo_rms_residual_m
        out[fit_ref(key, "mean")] = f.mean_residual_m
        out[iteration_ref(key, STEPS[key])] = f.cd if key == "cd" else f.impulse_ns
        short = "cd" if key == "cd" else "imp"
        for n, o in enumerate(f.left_out):
            out[f"{column_letter('loo_' + short)}{first + n}"] = o.linearised_value
            out[f"{column_letter(f'loo_{short}_res')}{first + n}"] = o.linearised_residual_m
    for e in residual_study(model, field, fit):
        out[study_ref(e.key, "measured")] = e.measured_slope
        out[study_ref(e.key, "model")] = e.model_slope
        out[study_ref(e.key, "own")] = e.rms_own_m
        out[study_ref(e.key, "held")] = e.rms_held_m
        out[study_ref(e.key, "cd_held")] = e.cd_held
        out[iteration_ref(e.key, STEPS[e.key])] = e.cd_held
    return out
