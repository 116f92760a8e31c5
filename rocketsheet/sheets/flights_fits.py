"""The formulas of the Flights sheet's fits, and the block that holds them.

The fits of :mod:`rocketsheet.model.fits`, live (the model computes the same numbers its own
way): the Cd (the impulse kept) and the impulse (the Cd kept) that minimise the RMS apogee
residual over the launches used, each cross-validated leave-one-out (a column per launch: the
fit without it, its prediction and residual); the residual study (the Cd refitted with the
launch mass, then the thrust time, held at the mean).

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

Where each cell of the block is: :mod:`rocketsheet.sheets.flights`.
"""

from __future__ import annotations

from openpyxl.styles import Alignment

from ..engine.address import abs_ref
from . import style
from .flights import (AT_FIT_COL, AT_FIT_COLUMNS, AT_FIT_LABELS, AT_FIT_ROWS, FIT_COLUMNS,
                      FIT_HEADER_ROW, FIT_LABELS, FIT_ROWS, FIT_STEPS, FITS_ROW, HELD, INPUTS,
                      ITER_COLUMNS, ITER_HEADER_ROW, ITER_ROW, MEANING_ROWS, STEP_CD,
                      STEP_IMPULSE, STEP_INPUT, STEPS, STUDY_COLUMNS, STUDY_HEADER_ROW,
                      STUDY_LABELS, STUDY_NOTE_ROW, STUDY_ROW, STUDY_ROWS, at_fit_ref,
                      column_letter, fit_ref, iteration_ref, study_ref)

CENTER = Alignment(horizontal="center")


class Fits:
    """Formula text of the fits, over the table's rows ``first``..``last``."""

    def __init__(self, first: int, last: int):
        self.first, self.last = first, last
        self.i = {c.key: abs_ref(c.ref) for c in INPUTS}

    def col(self, key: str) -> str:
        c = column_letter(key)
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
        c = {k: f"{column_letter(k)}{row}" for k in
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
        x = abs_ref(fit_ref(fit, fit))
        h = STEP_IMPULSE if fit == "impulse" else STEP_CD
        short = "cd" if fit == "cd" else "imp"
        used = f"{column_letter('used')}{row}"
        r, d = (f"{column_letter(f'{c}_{short}')}{row}" for c in ("r", "d"))
        if what in ("r", "d") and fit == "cd":      # at the SQRT(k) and k of the cells above
            def a(at):
                c = {k: f"{column_letter(k)}{row}" for k in ("m", "mb", "beta", "delta")}
                sk, k = at_fit_ref(at, "sqrt_k"), at_fit_ref(at, "k")
                return (f"({c['m']}*LN(COSH({c['beta']}*{sk}))+{c['mb']}/2*LN(1+{c['delta']}*"
                        f"TANH({c['beta']}*{sk})^2))/{k}")
            if what == "r":
                return f"={a('cd')}-{column_letter('apogee_meas')}{row}"
            return f"={a('cd_up')}-{a('cd_down')}"
        if what == "r":
            return f"={self.one_apogee(fit, x, row)}-{column_letter('apogee_meas')}{row}"
        if what == "d":
            up, down = (self.one_apogee(fit, f"{x}{sign}{h}", row) for sign in "+-")
            return f"={up}-{down}"
        s_rd, s_dd = at_fit_ref(fit, "s_rd"), at_fit_ref(fit, "s_dd")
        dx = f"(-2*{h}*({s_rd}-{r}*{d})/({s_dd}-{d}^2))"
        if what == "loo":
            return f'=IF({used}=1,{x}+{dx},"n/a")'
        if what == "loo_res":
            y = f"{column_letter(f'loo_{short}')}{row}"
            return f'=IF({used}=1,{r}+{d}/(2*{h})*({y}-{x}),"n/a")'
        raise ValueError(marker)


def _write_at_fit(ws, f: Fits, student: bool) -> None:
    for j, (_k, head) in enumerate(AT_FIT_COLUMNS):
        style.style_header(ws.cell(ITER_HEADER_ROW, AT_FIT_COL + j, head))
    cd = abs_ref(fit_ref("cd", "cd"))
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
    ws.cell(FITS_ROW, 1, "WHAT THE FLIGHTS SAY: two fits over the launches used, each "
                            "cross-validated leave-one-out").font = bold
    style.style_header(ws.cell(FIT_HEADER_ROW, 1, "Fit"))
    for j, (_k, head, _fmt) in enumerate(FIT_COLUMNS, start=2):
        style.style_header(ws.cell(FIT_HEADER_ROW, j, head))
    last_step = {fit: abs_ref(iteration_ref(fit, STEPS[fit])) for fit, _ in ITER_COLUMNS}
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
    cd = abs_ref(fit_ref("cd", "cd"))
    for key, row in STUDY_ROWS.items():
        ws.cell(row, 1, STUDY_LABELS[key])
        x = f.col("mass" if key == "launch_mass_kg" else "bt")
        mean = abs_ref(study_ref(key, "mean"))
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
        held = abs_ref(iteration_ref(key, STEPS[key]))
        formulas = {
            "mean": f"=SUMPRODUCT({f.w},{x})/{f.n}",
            "measured": f"=SUMPRODUCT({f.w},{x}-{mean},{y}-{ybar})/"
                        f"SUMPRODUCT({f.w},({x}-{mean})^2)",
            "model": f"=({mean_launch('+' + h)}-{mean_launch('-' + h)})/(2*{h})",
            "own": f"={abs_ref(fit_ref('cd', 'rms'))}",
            "held": _held_rms(f, held, key),
            "cd_held": f"={held}",
            "verdict": f'=IF({abs_ref(study_ref(key, "own"))}<{abs_ref(study_ref(key, "held"))},'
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
        ws.cell(ITER_HEADER_ROW + 1 + k, 1, k).alignment = CENTER
        for fit, _h in ITER_COLUMNS:
            if k > STEPS[fit]:
                continue
            cell = ws[iteration_ref(fit, k)]
            cell.number_format = "0.000" if fit == "impulse" else "0.0000"
            if student:
                style.style_student(cell)
            elif k == 0:
                cell.value = starts[fit]
            else:
                cell.value = f.iteration(fit, k)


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
