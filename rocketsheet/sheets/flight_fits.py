"""The Flights sheet's fits, live: the Cd (the impulse kept) and the impulse (the Cd kept) that
minimise the RMS apogee residual over the launches used, each with its leave-one-out error,
and the residual study (:mod:`rocketsheet.model.fits` computes the same numbers its own way).

**The fits** are columns of steps, each step a cell: for a Cd, Gauss-Newton,
x <- x - SUM(w r A')/SUM(w A'^2); for the impulse, Newton, x <- x - SUM(w r A')/SUM(w (A'^2 +
r A'')) (its apogee curves too much for Gauss-Newton to settle in a few steps); each sum a
SUMPRODUCT of the closed form over the launches, A' and A'' by central differences, w = 1 for
a launch used, r = A(x) - measured.

**Leave-one-out, linearised.** Each launch's row holds its residual r at the fit and
D = A(x+h) - A(x-h) = 2h A'. Without the launch, one Gauss-Newton step from the fit,
dx = -2h (SUM(w r D) - r D)/(SUM(w D^2) - D^2), and the launch's residual predicted
linearly, r + A' dx: at the minimum r/(1 - h_ii), the PRESS residual, exact for a model linear
in x. `rocketsheet flights` refits without each launch as well; on Table 1's flights the two
RMS agree within 1e-4 m. (Refitting on the sheet costs 26 times the closed forms of a fit.)

The closed form reads helper columns that do not depend on the fitted value: with D = F - m g,
beta = tb/m SQRT(D) and delta = D/(mb g), A(k) = m/k LN(COSH(beta SQRT(k))) + mb/(2k)
LN(1 + delta TANH(beta SQRT(k))^2), k = 1/2 rho Cd A.

The block's layout is data, here, read by the builder, :func:`fit_reference_values` and the
tests.
"""

from __future__ import annotations

from openpyxl.utils import get_column_letter

from . import flights as fl
from . import style

FIT_HEADER_ROW = fl.FITS_ROW + 1
FIT_ROWS = {"cd": fl.FITS_ROW + 2, "impulse": fl.FITS_ROW + 3}
#: (key, header, number format) of the fit table's columns, from B
FIT_COLUMNS = (("cd", "Cd", "0.0000"), ("impulse", "Impulse (N-s)", "0.000"),
               ("n", "Launches used", "0"), ("rms", "RMS residual, in sample (m)", "0.000"),
               ("loo", "RMS residual, leave-one-out, linearised (m)", "0.000"),
               ("mean", "Mean residual (m)", "+0.000;-0.000"))
FIT_LABELS = {"cd": "Effective Cd (the impulse above kept)",
              "impulse": "Impulse (the Cd above kept)"}
MEANING_ROWS = {"cd": fl.FITS_ROW + 4, "impulse": fl.FITS_ROW + 5, "loo": fl.FITS_ROW + 6}
STUDY_ROW = fl.FITS_ROW + 8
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
assert ITER_HEADER_ROW + 1 + FIT_STEPS <= fl.FITS_LAST_ROW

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
TITLE_ROWS = (fl.FITS_ROW, STUDY_ROW, ITER_ROW)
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


_abs = fl._abs
#: the means the residual study holds an input at, for the table's helper columns
HELD = {"held_mass": _abs(study_ref("launch_mass_kg", "mean")),
        "held_bt": _abs(study_ref("thrust_time_s", "mean"))}



class Fits:
    """Formula text of the fits, over the table's rows ``first``..``last``."""

    def __init__(self, first: int, last: int):
        self.first, self.last = first, last
        self.i = {c.key: _abs(c.ref) for c in fl.INPUTS}

    def col(self, key: str) -> str:
        c = fl.column_letter(key)
        return f"${c}${self.first}:${c}${self.last}"

    @property
    def w(self) -> str:
        """The weights: 1 where a launch is used."""
        return f"({self.col('used')}=1)*1"

    @property
    def n(self) -> str:
        return f"SUMPRODUCT({self.w})"

    def _k(self, cd: str) -> str:
        return f"(0.5*{self.i['rho']}*{self.i['area']}*({cd}))"

    def array_apogee(self, fit: str, x: str, variant: str = "own") -> str:
        """The closed form over the launches at ``x``: the Cd (with the launch mass or the
        thrust time held at the mean for the residual study's), or the impulse."""
        if fit == "impulse":
            m, mb, bt, mg, gamma = (self.col(c) for c in ("m", "mb", "bt", "mg", "gamma"))
            k, g = self.i["k"], self.i["g"]
            d = f"(({x})/{bt}-{mg})"
            u = f"{gamma}*SQRT({k}*{d})"
            return f"({m}/{k}*LN(COSH({u}))+{mb}/(2*{k})*LN(1+{d}*TANH({u})^2/({mb}*{g})))"
        i = self.i
        m, mb, beta, delta = (self.col(c) for c in ("m", "mb", "beta", "delta"))
        if variant == "launch_mass_kg":           # m and mb of the mean launch mass
            mo = HELD["held_mass"]
            m, mb = f"({mo}-{i['f']}*{i['mp']})", f"({mo}-{i['mp']})"
            d = f"({self.col('thrust')}-{m}*{i['g']})"
            beta, delta = f"{self.col('bt')}/{m}*SQRT({d})", f"{d}/({mb}*{i['g']})"
        elif variant == "thrust_time_s":          # the thrust I/tb of the mean thrust time
            tb = HELD["held_bt"]
            d = f"({i['impulse']}/{tb}-{m}*{i['g']})"
            beta, delta = f"{tb}/{m}*SQRT({d})", f"{d}/({mb}*{i['g']})"
        k = self._k(x)
        return (f"({m}/{k}*LN(COSH({beta}*SQRT({k})))+{mb}/(2*{k})*LN(1+{delta}*TANH({beta}*"
                f"SQRT({k}))^2))")

    def one_apogee(self, fit: str, x: str, row: int) -> str:
        """One launch's closed form (its ``row``) at ``x``."""
        c = {k: f"{fl.column_letter(k)}{row}" for k in
             ("m", "mb", "beta", "delta", "mg", "gamma", "inv_bt")}
        if fit == "impulse":
            k, g = self.i["k"], self.i["g"]
            d = f"(({x})*{c['inv_bt']}-{c['mg']})"
            u = f"{c['gamma']}*SQRT({k}*{d})"
            return (f"({c['m']}/{k}*LN(COSH({u}))+{c['mb']}/(2*{k})*LN(1+{d}*TANH({u})^2/"
                    f"({c['mb']}*{g})))")
        k = self._k(x)
        return (f"({c['m']}/{k}*LN(COSH({c['beta']}*SQRT({k})))+{c['mb']}/(2*{k})*LN(1+"
                f"{c['delta']}*TANH({c['beta']}*SQRT({k}))^2))")

    def iteration(self, fit: str, k: int) -> str:
        """Step ``k`` >= 1 of a fit, from step k - 1 (x): D = A(x+h) - A(x-h) = 2h A' and
        S = A(x+h) - 2 A(x) + A(x-h) = h^2 A'' over the launches; Gauss-Newton
        x - 2h SUM(w r D)/SUM(w D^2), or for the impulse Newton x - 2h SUM(w r D)/
        SUM(w (D^2 + 4 r S)); clamped to [x/2, 2x], so that a start far from the minimum
        cannot jump past 0."""
        x = iteration_ref(fit, k - 1)
        kind = "impulse" if fit == "impulse" else "cd"
        variant = fit if fit in STUDY_ROWS else "own"
        h = STEP_IMPULSE if kind == "impulse" else STEP_CD
        a0 = self.array_apogee(kind, x, variant)
        up = self.array_apogee(kind, f"{x}+{h}", variant)
        down = self.array_apogee(kind, f"{x}-{h}", variant)
        r, d = f"({a0}-{self.col('apogee_meas')})", f"({up}-{down})"
        curve = f"+4*{r}*({up}-2*{a0}+{down})" if kind == "impulse" else ""
        return (f"=MEDIAN({x}/2,{x}-2*{h}*SUMPRODUCT({self.w}*{r}*{d})/SUMPRODUCT({self.w}*"
                f"({d}^2{curve})),2*{x})")

    def column_formula(self, marker: str, row: int) -> str:
        """A cell of the table's fit columns (the markers of sheets.flights.COLUMNS):
        ``fit:r:FIT`` and ``fit:d:FIT`` (this launch's residual and A(x+h) - A(x-h) at the
        fit), ``fit:loo:FIT`` (one Gauss-Newton step from the fit without this launch) and
        ``fit:loo_res:FIT`` (its residual, predicted linearly)."""
        _, what, fit = marker.split(":")
        x = _abs(fit_ref(fit, fit))
        h = STEP_IMPULSE if fit == "impulse" else STEP_CD
        short = "cd" if fit == "cd" else "imp"
        used = f"{fl.column_letter('used')}{row}"
        r, d = (f"{fl.column_letter(f'{c}_{short}')}{row}" for c in ("r", "d"))
        if what in ("r", "d") and fit == "cd":      # at the SQRT(k) and k of the cells above
            def a(at):
                c = {k: f"{fl.column_letter(k)}{row}" for k in ("m", "mb", "beta", "delta")}
                sk, k = at_fit_ref(at, "sqrt_k"), at_fit_ref(at, "k")
                return (f"({c['m']}*LN(COSH({c['beta']}*{sk}))+{c['mb']}/2*LN(1+{c['delta']}*"
                        f"TANH({c['beta']}*{sk})^2))/{k}")
            if what == "r":
                return f"={a('cd')}-{fl.column_letter('apogee_meas')}{row}"
            return f"={a('cd_up')}-{a('cd_down')}"
        if what == "r":
            return f"={self.one_apogee(fit, x, row)}-{fl.column_letter('apogee_meas')}{row}"
        if what == "d":
            up, down = (self.one_apogee(fit, f"{x}{sign}{h}", row) for sign in "+-")
            return f"={up}-{down}"
        s_rd, s_dd = at_fit_ref(fit, "s_rd"), at_fit_ref(fit, "s_dd")
        dx = f"(-2*{h}*({s_rd}-{r}*{d})/({s_dd}-{d}^2))"
        if what == "loo":
            return f'=IF({used}=1,{x}+{dx},"n/a")'
        if what == "loo_res":
            y = f"{fl.column_letter(f'loo_{short}')}{row}"
            return f'=IF({used}=1,{r}+{d}/(2*{h})*({y}-{x}),"n/a")'
        raise ValueError(marker)


def _write_at_fit(ws, f: Fits, student: bool) -> None:
    for j, (_k, head) in enumerate(AT_FIT_COLUMNS):
        style.style_header(ws.cell(ITER_HEADER_ROW, AT_FIT_COL + j, head))
    cd = _abs(fit_ref("cd", "cd"))
    xs = {"cd": cd, "cd_up": f"{cd}+{STEP_CD}", "cd_down": f"{cd}-{STEP_CD}"}
    for row, label in AT_FIT_LABELS.items():
        ws.cell(AT_FIT_ROWS[row], AT_FIT_COL, label)
        values = {}
        if row in xs:
            values = {"sqrt_k": f"=SQRT({f._k(xs[row])})", "k": f"={f._k(xs[row])}"}
        if row in ("cd", "impulse"):
            short = "cd" if row == "cd" else "imp"
            rs, ds = f.col(f"r_{short}"), f.col(f"d_{short}")
            values.update(s_rd=f"=SUMPRODUCT({f.w},{rs},{ds})",
                          s_dd=f"=SUMPRODUCT({f.w},{ds},{ds})")
        for key, text in values.items():
            cell = ws[at_fit_ref(row, key).replace("$", "")]
            cell.number_format = "0.0000000" if key in ("sqrt_k", "k") else "0.000000"
            if student:
                style.style_student(cell)
            else:
                cell.value = text


def write_fits(ws, f: Fits, student: bool) -> None:
    """The fit table, what it means, the residual study and the fits' steps."""
    from ..model.fits import MEANING
    bold = style.BOLD
    ws.cell(fl.FITS_ROW, 1, "WHAT THE FLIGHTS SAY: two fits over the launches used, each "
                            "cross-validated leave-one-out").font = bold
    style.style_header(ws.cell(FIT_HEADER_ROW, 1, "Fit"))
    for j, (_k, head, _fmt) in enumerate(FIT_COLUMNS, start=2):
        style.style_header(ws.cell(FIT_HEADER_ROW, j, head))
    last_step = {fit: _abs(iteration_ref(fit, _steps(fit))) for fit, _ in ITER_COLUMNS}
    for fit, row in FIT_ROWS.items():
        ws.cell(row, 1, FIT_LABELS[fit])
        short = "cd" if fit == "cd" else "imp"
        r = f.col(f"r_{short}")
        formulas = {"cd": f"={last_step['cd']}" if fit == "cd" else f"={f.i['cd']}",
                    "impulse": f"={last_step['impulse']}" if fit == "impulse"
                    else f"={f.i['impulse']}",
                    "n": f"={f.n}", "rms": f"=SQRT(SUMPRODUCT({f.w},{r}^2)/{f.n})",
                    "loo": f"=SQRT(SUMPRODUCT({f.w},{f.col(f'loo_{short}_res')},"
                           f"{f.col(f'loo_{short}_res')})/{f.n})",
                    "mean": f"=SUMPRODUCT({f.w},{r})/{f.n}"}
        _cells(ws, row, FIT_COLUMNS, formulas, student)
    for key, row in MEANING_ROWS.items():
        lead = {"cd": "The fitted Cd is ", "impulse": "The impulse fit: ", "loo": ""}[key]
        text = lead + MEANING[key]
        ws.cell(row, 1, text[:1].upper() + text[1:])
    ws.cell(STUDY_ROW, 1, "RESIDUAL STUDY: which inputs of a launch help the fit").font = bold
    style.style_header(ws.cell(STUDY_HEADER_ROW, 1, "Input"))
    for j, (_k, head, _fmt) in enumerate(STUDY_COLUMNS, start=2):
        style.style_header(ws.cell(STUDY_HEADER_ROW, j, head))
    i = f.i
    cd = _abs(fit_ref("cd", "cd"))
    for key, row in STUDY_ROWS.items():
        ws.cell(row, 1, STUDY_LABELS[key])
        x = f.col("mass" if key == "launch_mass_kg" else "bt")
        mean = _abs(study_ref(key, "mean"))
        y = f.col("apogee_meas")
        ybar = f"SUMPRODUCT({f.w},{y})/{f.n}"
        at = {"launch_mass_kg": HELD["held_mass"], "thrust_time_s": HELD["held_bt"]}

        def mean_launch(shift: str) -> str:
            mo = f"({mean}{shift})" if key == "launch_mass_kg" else at["launch_mass_kg"]
            tb = f"({mean}{shift})" if key == "thrust_time_s" else at["thrust_time_s"]
            m, mb = f"({mo}-{i['f']}*{i['mp']})", f"({mo}-{i['mp']})"
            k = f._k(cd)
            d = f"({i['impulse']}/{tb}-{m}*{i['g']})"
            u = f"{tb}/{m}*SQRT({k}*{d})"
            return (f"({m}/{k}*LN(COSH({u}))+{mb}/(2*{k})*LN(1+{d}*TANH({u})^2/"
                    f"({mb}*{i['g']})))")
        h = f"{STEP_INPUT}*{mean}"
        held = _abs(iteration_ref(key, _steps(key)))
        formulas = {
            "mean": f"=SUMPRODUCT({f.w},{x})/{f.n}",
            "measured": f"=SUMPRODUCT({f.w},{x}-{mean},{y}-{ybar})/"
                        f"SUMPRODUCT({f.w},({x}-{mean})^2)",
            "model": f"=({mean_launch('+' + h)}-{mean_launch('-' + h)})/(2*{h})",
            "own": f"={_abs(fit_ref('cd', 'rms'))}",
            "held": _held_rms(f, held, key),
            "cd_held": f"={held}",
            "verdict": f'=IF({_abs(study_ref(key, "own"))}<{_abs(study_ref(key, "held"))},'
                       f'"improves the fit","worsens the fit")'}
        _cells(ws, row, STUDY_COLUMNS, formulas, student)
    ws.cell(STUDY_NOTE_ROW, 1, "Held at the mean: every launch given the mean launch mass (or "
                               "thrust time) of the launches used, and Cd refitted. Where that "
                               "RMS is the smaller, the launches' own values make the fit worse.")
    ws.cell(ITER_ROW, 1, "THE FITS' STEPS: Cd by Gauss-Newton, x <- x - SUM(w r A')/SUM(w A'^2); "
                         "the impulse by Newton, x <- x - SUM(w r A')/SUM(w (A'^2 + r A'')); "
                         "A' and A'' by central differences, w = 1 for a launch used, r = "
                         "A(x) - measured").font = bold
    style.style_header(ws.cell(ITER_HEADER_ROW, 1, "Step"))
    for j, (_k, head) in enumerate(ITER_COLUMNS, start=2):
        style.style_header(ws.cell(ITER_HEADER_ROW, j, head))
    _write_at_fit(ws, f, student)
    starts = {"cd": f"={i['cd']}", "impulse": f"={i['impulse']}",
              "launch_mass_kg": f"={last_step['cd']}", "thrust_time_s": f"={last_step['cd']}"}
    for k in range(FIT_STEPS + 1):
        ws.cell(ITER_HEADER_ROW + 1 + k, 1, k).alignment = fl.CENTER
        for fit, _h in ITER_COLUMNS:
            if k > _steps(fit):
                continue
            cell = ws[iteration_ref(fit, k)]
            cell.number_format = "0.000" if fit == "impulse" else "0.0000"
            if student:
                style.style_student(cell)
            elif k == 0:
                cell.value = starts[fit]
            else:
                cell.value = f.iteration(fit, k)


def _steps(fit: str) -> int:
    return STEPS[fit]


def _held_rms(f: Fits, cd: str, key: str) -> str:
    """The RMS at the Cd refitted with an input held at the mean."""
    r = f"({f.array_apogee('cd', cd, key)}-{f.col('apogee_meas')})"
    return f"=SQRT(SUMPRODUCT({f.w}*{r}^2)/{f.n})"


def _cells(ws, row: int, columns, formulas: dict, student: bool) -> None:
    for j, (key, _h, fmt) in enumerate(columns, start=2):
        cell = ws.cell(row, j)
        cell.number_format = "General" if fmt == "@" else fmt
        if student:
            style.style_student(cell)
        else:
            cell.value = formulas[key]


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
    first = fl.HEADER_ROW + 1
    for key, f in (("cd", fit), ("impulse", imp)):
        out[fit_ref(key, key)] = f.cd if key == "cd" else f.impulse_ns
        out[fit_ref(key, "n")] = f.launches_used
        out[fit_ref(key, "rms")] = f.rms_residual_m
        out[fit_ref(key, "loo")] = f.linearised_loo_rms_residual_m
        out[fit_ref(key, "mean")] = f.mean_residual_m
        out[iteration_ref(key, _steps(key))] = f.cd if key == "cd" else f.impulse_ns
        short = "cd" if key == "cd" else "imp"
        for n, o in enumerate(f.left_out):
            out[f"{fl.column_letter('loo_' + short)}{first + n}"] = o.linearised_value
            out[f"{fl.column_letter(f'loo_{short}_res')}{first + n}"] = o.linearised_residual_m
    for e in residual_study(model, field, fit):
        out[study_ref(e.key, "measured")] = e.measured_slope
        out[study_ref(e.key, "model")] = e.model_slope
        out[study_ref(e.key, "own")] = e.rms_own_m
        out[study_ref(e.key, "held")] = e.rms_held_m
        out[study_ref(e.key, "cd_held")] = e.cd_held
        out[iteration_ref(e.key, _steps(e.key))] = e.cd_held
    return out
