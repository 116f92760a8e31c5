"""The validator on Numerical sheets flown on a thrust curve.

The `build --motor` key passes; a key with one planted mistake fails at the right cell with
the mistake named; an edited curve point moves the expected flight (the curve is an input);
hand-made curve sheets in their own layouts (FORECAST/OFFSET on another sheet, helper columns
with their own interpolation) pass. Every expected number is this file's own calculation:
the curve read from the shipped .eng file and flown row by row below.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import openpyxl
import pytest

from conftest import run_cli
from curveflight import ROCKET, apogee, curve, flight
from lobatch import only, reads_the_run, recalculate_file
from rocketsheet.grading import Rubric, validate

NUMERICAL_ONLY = Rubric().with_parts(("numerical",))


def _numerical_only(path, out):
    """The workbook with its Numerical sheet alone (and the names that point into it)."""
    wb = openpyxl.load_workbook(path)
    for ws in list(wb.worksheets):
        if ws.title != "Numerical":
            wb.remove(ws)
    for name in list(wb.defined_names):
        if "Numerical" not in wb.defined_names[name].attr_text:
            del wb.defined_names[name]
    wb.save(out)
    return out


@pytest.fixture(scope="module")
def key(tmp_path_factory, motor_key_file):
    """The Numerical sheet of the `build --motor Estes_D12` answer key at dt 0.05 s (the
    other sheets cut, to keep each planted mistake quick; the whole key is checked by
    test_motor_key_passes_with_score_100)."""
    return _numerical_only(motor_key_file, tmp_path_factory.mktemp("motor") / "key.xlsx")


def _roots(rep):
    return [c for c in rep.checks if not c.passed and not c.downstream]


def _mutated(key, tmp_path, edit, name="mutated.xlsx"):
    wb = openpyxl.load_workbook(key)
    edit(wb["Numerical"])
    out = tmp_path / name
    wb.save(out)
    return validate(out, rubric=NUMERICAL_ONLY)


def _fill(col, formula, first=26, last=None):
    """An edit writing ``formula(row)`` into every row of a column of the key's table."""
    def edit(ws):
        for r in range(first, (last or ws.max_row) + 1):
            if ws[f"B{r}"].value is None:
                break
            ws[f"{col}{r}"] = formula(r)
    return edit


# ----------------------------------------------------------------------------------------
# The key


@pytest.mark.slow
def test_motor_key_passes_with_score_100(tmp_path):
    assert run_cli("build", "--motor", "Estes_D12", "--dt", "0.05", "-o", "key.xlsx",
                   cwd=tmp_path).returncode == 0
    r = run_cli("validate", "--json", "key.xlsx", cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:]
    out = json.loads(r.stdout)
    assert out["passed"] and out["score"] == 100.0
    t, f = curve()
    want = apogee(t, f)
    assert math.isclose(out["apogee_m"]["expected"], want, rel_tol=1e-9)
    assert math.isclose(out["apogee_m"]["found"], want, rel_tol=1e-9)
    assert 120 < want < 122          # the curve flies higher than the constant 114.283 m
    inputs = [c for c in out["checks"] if c["name"] == "Numerical: inputs"][0]
    assert "thrust curve of 21 points at Numerical!Y26:Y46 (time) and Z26:Z46" in \
        inputs["message"]
    names = {c["name"] for c in out["checks"] if c["part"] == "numerical"}
    assert {"Numerical: Thrust column", "Numerical: Mass column", "Numerical: Engine impulse",
            "Numerical: Burn time"} <= names


def test_motor_key_rows_are_the_independent_flight(key):
    """The table the validator accepted is this test's flight, row by row."""
    from rocketsheet.engine.core import evaluate
    from rocketsheet.xlsx.reader import read_workbook
    wb = read_workbook(key)
    ev = evaluate(wb, "fast")
    t, f = curve()
    cols, _ = flight(t, f, 0.05, 120)
    for letter, k in (("D", "thrust"), ("E", "impulse"), ("F", "mass"), ("H", "net"),
                      ("J", "speed"), ("K", "height")):
        for n in range(120):
            got = ev.get("Numerical", 26 + n, openpyxl.utils.column_index_from_string(letter))
            assert math.isclose(got, cols[k][n], rel_tol=1e-9, abs_tol=1e-12), (k, n)


# ----------------------------------------------------------------------------------------
# One planted mistake: FAIL, at the cell, named

MISTAKES = {
    "thrust constant": (_fill("D", lambda r: f"=IF(B{r}>=$B$20,0,$B$21)"),
                        "Numerical: Thrust column", "D26", "constant (the curve's average"),
    "thrust not interpolated": (_fill("D", lambda r: f"=IF(B{r}>=$B$20,0,INDEX(CurveThrust,C{r}))"),
                                "Numerical: Thrust column", "D27", "not interpolated"),
    "mass not reduced": (_fill("F", lambda r: "=$B$8"), "Numerical: Mass column", "F27",
                         "never reduced"),
    "mass by time": (_fill("F", lambda r: f"=$B$8-$B$9*MIN(B{r},$B$20)/$B$20"),
                     "Numerical: Mass column", "F27", "proportion to time"),
    "drag sign": (_fill("G", lambda r: f"=0.5*$B$15*$B$13*$B$12*J{r - 1}^2", first=27),
                  "Numerical: Drag column", "G28", "wrong sign"),
    "no pad hold": (_fill("H", lambda r: f"=D{r}-F{r}*$B$14+G{r}"),
                    "Numerical: Net force column", "H26", "not held on the pad"),
    "impulse typed": (lambda ws: ws.__setitem__("B19", 17), "Numerical: Engine impulse", "B19",
                      "curve's"),
    "curve times out of order": (lambda ws: ws.__setitem__("Y31", 0.2),     # 0.282 s before
                                 "Numerical: thrust curve", "Y31", "do not increase"),
}


@pytest.mark.slow
@pytest.mark.parametrize("mistake", list(MISTAKES))
def test_planted_mistake_is_named(key, tmp_path, mistake):
    edit, name, cell, words = MISTAKES[mistake]
    rep = _mutated(key, tmp_path, edit)
    assert not rep.passed
    roots = _roots(rep)
    assert [(c.name, c.cell) for c in roots] == [(name, cell)], \
        [(c.name, c.cell, c.message) for c in roots]
    assert words in (roots[0].diagnosis or ""), roots[0].message
    if mistake != "no pad hold":       # the whole flight follows from it
        assert "Height" in (roots[0].dependents or ""), roots[0].dependents


def test_hard_coded_height_is_named(key, tmp_path):
    t, f = curve()
    cols, _ = flight(t, f, 0.05, 40)
    typed = round(cols["height"][34], 3)          # K60 is row 34: t = 1.7 s
    rep = _mutated(key, tmp_path, lambda ws: ws.__setitem__("K60", typed))
    assert not rep.passed
    roots = {(c.name, c.cell): c for c in _roots(rep)}
    assert set(roots) == {("Numerical: Height column", "K60"),
                          ("Numerical: hard-coded table cells", "K60")}
    assert "typed number" in roots[("Numerical: Height column", "K60")].diagnosis


def test_edited_curve_point_moves_the_expected_flight(key, tmp_path):
    """The curve is the sheet's input: a point changed by the team is flown, not flagged."""
    rep = _mutated(key, tmp_path, lambda ws: ws.__setitem__("Z30", 20.0))   # 24.258 N before
    assert rep.passed, [(c.name, c.message) for c in _roots(rep)]
    t, f = curve()
    before = apogee(t, f)
    f[4] = 20.0                                    # Z30 is the curve's fifth point (0.237 s)
    after = apogee(t, f)
    assert math.isclose(rep.apogee_expected_m, after, rel_tol=1e-9)
    assert before - after > 1.0


# ----------------------------------------------------------------------------------------
# Curve sheets laid out by hand


def _motor_sheet(wb, t, f, title="Motor"):
    ws = wb.create_sheet(title)
    ws.append(["Time [s]", "Thrust [N]", "Cumulative impulse [N s]"])
    for n, (a, b) in enumerate(zip(t, f)):
        r = n + 2
        ws.append([a, b, 0 if n == 0 else f"=C{r - 1}+(A{r}-A{r - 1})*(B{r}+B{r - 1})/2"])
    return ws


def _motor_rows(wb, t, f, title="Motor"):
    """The curve across the rows of its own sheet: times in row 1, thrusts in row 2, the
    impulse to each point in row 3 (from column B)."""
    from openpyxl.utils import get_column_letter as L
    ws = wb.create_sheet(title)
    ws["A1"], ws["A2"], ws["A3"] = "t", "F", "I"
    for n, (a, b) in enumerate(zip(t, f)):
        c, p = L(n + 2), L(n + 1)
        ws[f"{c}1"], ws[f"{c}2"] = a, b
        ws[f"{c}3"] = 0 if n == 0 else f"={p}3+({c}1-{p}1)*({c}2+{p}2)/2"
    return ws


def _forecast_workbook(path, last=160, mass=None, horizontal=False, iferror=False):
    """A team's sheet: inputs in A/B with their own labels, the curve on a sheet of its own,
    FORECAST over the two bracketing points (OFFSET), the time adding Δt row by row. With
    ``horizontal`` the curve runs across rows and the thrust is the team's own interpolation
    in one formula (INDEX/MATCH, no FORECAST). With ``iferror`` the thrust has no IF (IFERROR
    turns the FORECAST past the last point into 0), and the impulse column is the one that
    compares the time in an IF."""
    t, f = curve()
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Flight"
    if horizontal:
        from openpyxl.utils import get_column_letter
        _motor_rows(wb, t, f)
        end = get_column_letter(len(t) + 1)
        T, F, J = (f"Motor!$B${r}:${end}${r}" for r in (1, 2, 3))
    else:
        _motor_sheet(wb, t, f)
        n = len(t) + 1                               # the curve's last row on Motor
        T, F, J = (f"Motor!${c}$2:${c}${n}" for c in "ABC")
    ws["A1"] = "Our D12 flight"
    for r, (label, value) in enumerate((
            ("Launch mass (kg)", ROCKET["mo"]), ("Propellant mass (kg)", ROCKET["mp"]),
            ("Body diameter (m)", ROCKET["d"]), ("Drag coefficient Cd", ROCKET["cd"]),
            ("Air density (kg/m3)", ROCKET["rho"]), ("g (m/s2)", ROCKET["g"]),
            ("Time step (s)", 0.05), ("Total impulse (N s)", f"=MAX({J})"),
            ("Burn time (s)", f"=MAX({T})"), ("Max altitude (m)", f"=MAX(I15:I{last})")),
            start=3):
        ws[f"A{r}"], ws[f"B{r}"] = label, value
    for c, head in zip("ABCDEFGHI", ("t (s)", "F (N)", "J (N s)", "m (kg)", "D (N)",
                                     "Fnet (N)", "a (m/s2)", "v (m/s)", "h (m)")):
        ws[f"{c}14"] = head
    for r in range(15, last + 1):
        i = f"MATCH(A{r},{T},1)"
        ws[f"A{r}"] = 0 if r == 15 else f"=A{r - 1}+$B$9"
        ws[f"B{r}"] = (f"=IF(A{r}>=$B$11,0,FORECAST(A{r},OFFSET(Motor!$B$1,{i},0,2,1),"
                       f"OFFSET(Motor!$A$1,{i},0,2,1)))")
        if iferror:
            ws[f"B{r}"] = (f"=IFERROR(FORECAST(A{r},OFFSET(Motor!$B$1,{i},0,2,1),"
                           f"OFFSET(Motor!$A$1,{i},0,2,1)),0)")
        if horizontal:
            ws[f"B{r}"] = (f"=IF(A{r}>=$B$11,0,INDEX({F},{i})+(INDEX({F},{i}+1)-INDEX({F},{i}))"
                           f"*(A{r}-INDEX({T},{i}))/(INDEX({T},{i}+1)-INDEX({T},{i})))")
        ws[f"C{r}"] = (f"=IF(A{r}>=$B$11,$B$10,INDEX({J},{i})+(A{r}-INDEX({T},{i}))*"
                       f"(INDEX({F},{i})+B{r})/2)")
        ws[f"D{r}"] = mass(r) if mass else f"=$B$3-$B$4*C{r}/$B$10"
        ws[f"E{r}"] = 0 if r == 15 else f"=-0.5*$B$6*$B$7*PI()*($B$5/2)^2*H{r - 1}^2"
        ws[f"F{r}"] = (f"=IF(B{r}<=D{r}*$B$8,0,B{r}-D{r}*$B$8+E{r})" if r == 15 else
                       f"=IF(AND(I{r - 1}<=0,B{r}<=D{r}*$B$8),0,B{r}-D{r}*$B$8+E{r})")
        ws[f"G{r}"] = f"=F{r}/D{r}"
        ws[f"H{r}"] = 0 if r == 15 else f"=H{r - 1}+G{r}*$B$9"
        ws[f"I{r}"] = 0 if r == 15 else f"=I{r - 1}+H{r}*$B$9"
    wb.save(path)
    return path


@pytest.mark.parametrize("layout, where", [
    ("forecast", "Motor!A2:A22 (time) and B2:B22 (thrust)"),
    ("iferror", "Motor!A2:A22 (time) and B2:B22 (thrust)"),
    ("horizontal", "Motor!B1:V1 (time) and B2:V2 (thrust)")])
def test_hand_made_curve_sheet_passes(tmp_path, layout, where):
    rep = validate(_forecast_workbook(tmp_path / "team.xlsx", horizontal=layout == "horizontal",
                                      iferror=layout == "iferror"), rubric=NUMERICAL_ONLY)
    assert rep.passed, [(c.name, c.cell, c.message) for c in _roots(rep)]
    t, f = curve()
    assert math.isclose(rep.apogee_expected_m, apogee(t, f), rel_tol=1e-9)
    assert math.isclose(rep.apogee_found_m, apogee(t, f), rel_tol=1e-6)
    inputs = [c for c in rep.checks if c.name == "Numerical: inputs"][0]
    assert where in inputs.message
    assert rep.scheme == "reference"
    found = {c.name: c.cell for c in rep.checks}
    assert found["Numerical: Engine impulse"] == "B10"
    assert found.get("Numerical: Burn time") == (None if layout == "iferror" else "B11")
    assert found["Numerical: Thrust column"] == "B15:B160"


@pytest.mark.slow
def test_constant_thrust_key_is_not_read_as_a_curve(paper_key_file):
    """The paper's key: no curve, the constant-thrust reference (Figure 23, 114.283 m)."""
    rep = validate(paper_key_file, rubric=NUMERICAL_ONLY)
    assert rep.passed and round(rep.apogee_expected_m, 3) == 114.283
    assert not any("Engine impulse" in c.name or "curve" in c.message for c in rep.checks)


def test_hand_made_forecast_sheet_with_a_mistake_fails(tmp_path):
    """Its own layout, the mass burned with time: named at its own first wrong cell."""
    path = _forecast_workbook(tmp_path / "team.xlsx",
                              mass=lambda r: f"=$B$3-$B$4*MIN(A{r},$B$11)/$B$11")
    rep = validate(path, rubric=NUMERICAL_ONLY)
    roots = _roots(rep)
    assert not rep.passed and [(c.name, c.cell) for c in roots] == \
        [("Numerical: Mass column", "D16")], [(c.name, c.cell, c.message) for c in roots]
    assert "proportion to time" in roots[0].diagnosis


def test_hand_made_interpolation_of_their_own_passes_as_a_scheme(tmp_path):
    """Helper columns (i, the two bracketing points) and the team's own interpolation; the
    impulse delivered summed over the rows by the trapezoid rule: the stated scheme variant,
    judged on its apogee."""
    t, f = curve()
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical method"
    n0 = 5
    n1 = n0 + len(t) - 1
    ws["R4"], ws["S4"] = "curve t", "curve F"
    for k, (a, b) in enumerate(zip(t, f)):
        ws[f"R{n0 + k}"], ws[f"S{n0 + k}"] = a, b
    T, F = f"$R${n0}:$R${n1}", f"$S${n0}:$S${n1}"
    inputs = {"mo": ("Liftoff mass", ROCKET["mo"]), "mp": ("Fuel mass", ROCKET["mp"]),
              "area": ("Frontal area", f"=PI()*{ROCKET['d']}^2/4"),
              "cd": ("Cd", ROCKET["cd"]), "rho": ("rho", ROCKET["rho"]),
              "g": ("gravity", ROCKET["g"]), "dt": ("dt", 0.05),
              "imp": ("Impulse", f"=SUMPRODUCT(($R${n0 + 1}:$R${n1}-$R${n0}:$R${n1 - 1})*"
                                 f"($S${n0 + 1}:$S${n1}+$S${n0}:$S${n1 - 1}))/2")}
    at = {}
    for r, (k, (label, value)) in enumerate(inputs.items(), start=2):
        ws[f"A{r}"], ws[f"B{r}"] = label, value
        at[k] = f"$B${r}"
    heads = ("time", "i", "t1", "t2", "F1", "F2", "thrust", "impulse", "mass", "drag", "net",
             "acc", "velocity", "altitude")
    for c, head in zip("ABCDEFGHIJKLMN", heads):
        ws[f"{c}30"] = head
    last = 31 + 150
    for r in range(31, last + 1):
        first = r == 31
        ws[f"A{r}"] = f"=(ROW()-31)*{at['dt']}"
        ws[f"B{r}"] = f"=MATCH(A{r},{T},1)"
        ws[f"C{r}"] = f"=INDEX({T},B{r})"
        ws[f"D{r}"] = f"=INDEX({T},MIN(B{r}+1,{len(t)}))"
        ws[f"E{r}"] = f"=INDEX({F},B{r})"
        ws[f"F{r}"] = f"=INDEX({F},MIN(B{r}+1,{len(t)}))"
        ws[f"G{r}"] = f"=IF(A{r}>=$R${n1},0,E{r}+(A{r}-C{r})*(F{r}-E{r})/(D{r}-C{r}))"
        ws[f"H{r}"] = 0 if first else f"=H{r - 1}+(A{r}-A{r - 1})*(G{r - 1}+G{r})/2"
        ws[f"I{r}"] = f"={at['mo']}-{at['mp']}*H{r}/{at['imp']}"
        ws[f"J{r}"] = 0 if first else f"=-0.5*{at['cd']}*{at['rho']}*{at['area']}*M{r - 1}^2"
        ws[f"K{r}"] = (f"=IF(G{r}>I{r}*{at['g']},G{r}-I{r}*{at['g']}+J{r},0)" if first else
                       f"=IF(AND(N{r - 1}<=0,G{r}<=I{r}*{at['g']}),0,"
                       f"G{r}-I{r}*{at['g']}+J{r})")
        ws[f"L{r}"] = f"=K{r}/I{r}"
        ws[f"M{r}"] = 0 if first else f"=M{r - 1}+L{r}*{at['dt']}"
        ws[f"N{r}"] = 0 if first else f"=N{r - 1}+M{r}*{at['dt']}"
    ws["P2"], ws["Q2"] = "Apogee", f"=MAX(N31:N{last})"
    wb.save(tmp_path / "own.xlsx")
    rep = validate(tmp_path / "own.xlsx", rubric=NUMERICAL_ONLY)
    assert rep.passed, [(c.name, c.cell, c.message) for c in _roots(rep)]
    assert "running trapezoid" in rep.scheme
    exact, steps = apogee(t, f), apogee(t, f, impulse="steps")
    assert math.isclose(rep.apogee_found_m, steps, rel_tol=1e-6)
    # expected on the sheet's own scheme, with the exact integral's apogee beside it
    assert math.isclose(rep.apogee_expected_m, steps, rel_tol=1e-6)
    assert math.isclose(rep.apogee_reference_scheme_m, exact, rel_tol=1e-9)
    assert 0 < abs(steps - exact) < 0.05 * exact


# ----------------------------------------------------------------------------------------
# FORECAST in the fast engine, and the slow cross-checks


def test_forecast_is_the_least_squares_line():
    from rocketsheet.engine.core import evaluate_fast
    from rocketsheet.engine.values import XlErr
    from rocketsheet.xlsx.sheet import SheetData
    from rocketsheet.xlsx.reader import WorkbookData
    sd = SheetData("S")
    for r, (x, y) in enumerate(((1.0, 2.0), (2.0, 3.0), (4.0, 7.0)), start=1):
        sd.constants[(r, 1)], sd.constants[(r, 2)] = x, y
    sd.constants[(4, 1)] = "text"              # a pair with text is left out
    sd.constants[(4, 2)] = 100.0
    sd.constants[(1, 3)] = sd.constants[(2, 3)] = 5.0      # a vertical line
    # through (1,2), (2,3), (4,7): mean x 7/3, mean y 4, Sxy 8, Sxx 14/3: 4 + 12/7 (x - 7/3)
    formulas = {"FORECAST(3,B1:B4,A1:A4)": 4 + 12 / 7 * (3 - 7 / 3),
                "_xlfn.FORECAST.LINEAR(1.5,B1:B2,A1:A2)": 2.5,
                "FORECAST(1,B1:B3,A1:A2)": "#N/A", "FORECAST(1,B1:B2,C1:C2)": "#DIV/0!"}
    for n, text in enumerate(formulas, start=1):
        sd.formulas[(10 + n, 5)] = "=" + text
    ev = evaluate_fast(WorkbookData(Path("unit.xlsx"), {"S": sd}, {}))
    for n, (text, want) in enumerate(formulas.items(), start=1):
        got = ev.get("S", 10 + n, 5)
        if isinstance(want, str):
            assert isinstance(got, XlErr) and str(got) == want, (text, got)
        else:
            assert math.isclose(got, want, rel_tol=1e-12), (text, got, want)


@pytest.mark.slow
@pytest.mark.on_demand
def test_motor_key_passes_on_the_formulas_engine(tmp_path):
    """The independent engine (formulas.ExcelModel) on the key's Numerical sheet alone (the
    other sheets cut: the engine takes ~20 s on the whole book), at dt 0.2 s. On demand: the
    default run's ExcelModel cross-check of a key is the whole one in
    tests/sheets/test_libreoffice.py, whose Runs sheet flies the D12 curve (INDEX over the
    curve's points), and the curve key's cached values are held to LibreOffice's there."""
    assert run_cli("build", "--motor", "Estes_D12", "--dt", "0.2", "-o", "key.xlsx",
                   cwd=tmp_path).returncode == 0
    path = _numerical_only(tmp_path / "key.xlsx", tmp_path / "numerical.xlsx")
    rep = validate(path, engine="formulas", rubric=NUMERICAL_ONLY)
    assert rep.engine == "formulas"
    assert rep.passed and rep.score() == 100.0, [(c.name, c.message) for c in _roots(rep)]
    t, f = curve()
    assert math.isclose(rep.apogee_expected_m, apogee(t, f, dt=0.2), rel_tol=1e-9)


recalculate_file("forecast_sheet", _forecast_workbook, "team.xlsx")


@reads_the_run
def test_libreoffice_agrees_with_the_hand_made_forecast_sheet(recalculated):
    """FORECAST and OFFSET as LibreOffice computes them: the fast engine's thrust and height
    columns of the hand-made sheet within 1e-9."""
    from rocketsheet.engine.core import evaluate
    from rocketsheet.xlsx.libreoffice import values_of
    from rocketsheet.xlsx.reader import read_workbook
    path, theirs = only(recalculated, "forecast_sheet")
    lo = values_of(theirs)["Flight"]
    ev = evaluate(read_workbook(path), "fast")
    for r in range(15, 161):
        for col, c in (("B", 2), ("D", 4), ("I", 9)):
            got, want = ev.get("Flight", r, c), lo[f"{col}{r}"]
            assert abs(got - want) <= 1e-9 * max(1.0, abs(want)), (col, r, got, want)
