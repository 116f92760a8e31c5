"""Correct parts in forms a team may choose, each laid out here by hand, with its numbers
from REFERENCE.md or worked out here:

* Figure 22's Eq 4 as impulse and momentum, Vmax = (I - W Bt)/mb (the same Vmax);
* Figure 31's table with lag columns, V_prev = V of the row before and Y_prev, that the
  speed and the altitude add to (100.347 m at 5.05 s);
* Eq 6 as the mean of the speeds at lift-off and burnout, AVERAGE(0, Vmax);
* a Numerical table of accelerations, T/m - g - k V^2/m, with no force or mass column
  (114.283 m, tests/helpers/figure23.flight);
* the Fehskens-Malewicki coast through the angle θ = atan(vb sqrt(k/(mb g))): tc = sqrt(mb/
  (g k)) θ and yc = -(mb/k) ln cos θ, the appendix's coast in other words (120.97 m)."""

from __future__ import annotations

import openpyxl
import pytest
from openpyxl import load_workbook

from conftest import copy_into
from figure23 import BURN_ROWS, COAST_ROWS, flight, write_inputs
from figure31 import validated_figure31, web_sheet
from fm_appendix import appendix_apogee
from handmade import numerical_sheet
from rocketsheet.grading import Rubric, validate
from rowtable import fill_down, labelled


def _figure22(path, vmax="=(B9/B8-1)*B4*B2", vav="=B10/2", mo=0.246):
    """Figure 22 in B1:B15 (inputs B1:B6, Eq 1 to Eq 10 below; no Eq 5), Eq 4 and Eq 6 as
    given, validated alone."""
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Simplified"
    labelled(ws, [("Total impulse", 17.0), ("Thrust duration", 1.65), ("Propellant mass", 0.025),
                  ("g", 9.81), ("Drag effect factor d", 0.5), ("Lift-off mass mo", mo),
                  ("Eq 1 mb", "=B6-B3/2"), ("Eq 2 W", "=B7*B4"), ("Eq 3 T", "=B1/B2"),
                  ("Eq 4 Vmax", vmax), ("Eq 6 Vav", vav), ("Eq 7 Sb", "=B11*B2"),
                  ("Eq 8 Sc", "=B10^2/(2*B4)"), ("Eq 9 St", "=B12+B13"), ("Eq 10 S", "=B14*B5")])
    wb.save(path)
    return validate(path, rubric=Rubric(parts=("simplified",)))


@pytest.mark.parametrize("mo", [0.246, 0.25])      # the paper's lift-off mass; a team's own
def test_vmax_by_impulse_and_momentum(tmp_path, mo):
    rep = _figure22(tmp_path / "s.xlsx", vmax="=(B1-B8*B2)/B7", mo=mo)    # (I - W Bt)/mb
    assert rep.passed, [c.message for c in rep.failed]
    by = {c.name.split(" ")[2]: c for c in rep.checks if c.name.startswith("Simplified: Eq ")}
    assert by["3"].cell == "B9" and by["4"].cell == "B10"
    mb = mo - 0.025 / 2
    vmax = (17.0 - mb * 9.81 * 1.65) / mb                  # = (T/(mb g) - 1) g Bt
    s = 0.5 * (vmax / 2 * 1.65 + vmax ** 2 / (2 * 9.81))
    assert mo != 0.246 or round(s, 2) == 105.05             # REFERENCE.md, Figure 22
    assert by["10"].found == pytest.approx(s, rel=1e-12)


def test_web_table_with_lag_columns(tmp_path):
    wb, ws = web_sheet("Web", dict(zip("DEFGHIJKLMN", ("t", "V prev", "Y prev", "M", "Thrust",
                                                       "rho", "Fd", "F", "a", "V", "Y"))), "N")
    fill_down(ws, 21, 161, {
        "D": ("=0", "=D{q}+$B$9"), "E": ("=0", "=M{q}"), "F": ("=0", "=N{q}"),
        "G": "=MAX($B$1-$B$12*D{r},$B$13)", "H": "=IF(D{r}<$B$11,$B$3,0)",
        "I": "=$B$6*EXP(-F{r}/$B$10)", "J": "=0.5*$B$7*I{r}*$B$14*E{r}*ABS(E{r})",
        "K": "=H{r}-G{r}*$B$8-J{r}", "L": "=K{r}/G{r}", "M": "=E{r}+L{r}*$B$9",
        "N": "=F{r}+M{r}*$B$9+0.5*L{r}*$B$9^2"})
    validated_figure31(wb, tmp_path / "w.xlsx")


def _fm_key(tmp_path, method_key_file, cells: dict):
    """The key's Fehskens-Malewicki sheet alone, with ``cells`` ({ref: value}) written over
    it, validated alone (the key's sheet: B13 g, B16 m, B17 mb, B19 k, B20 F, B22 vb, B23 yb,
    B24 yc, B25 tc). It starts from the method key (conftest), the same sheet in a smaller
    file to load."""
    path = copy_into(method_key_file, tmp_path)
    wb = load_workbook(path)
    ws = wb["Fehskens-Malewicki"]
    for other in [w for w in wb.worksheets if w is not ws]:
        wb.remove(other)
    for ref, value in cells.items():
        ws[ref] = value
    wb.save(path)
    return validate(path, rubric=Rubric(parts=("fm",)))


def test_fm_coast_through_its_angle(tmp_path, method_key_file):
    rep = _fm_key(tmp_path, method_key_file, {
        "A28": "theta", "B28": "=ATAN($B$22*SQRT($B$19/($B$17*$B$13)))",
        "B24": "=-$B$17/$B$19*LN(COS($B$28))",                 # yc = -(mb/k) ln cos θ
        "B25": "=SQRT($B$17/($B$13*$B$19))*$B$28"})            # tc = sqrt(mb/(g k)) θ
    assert rep.passed, [c.message for c in rep.failed]
    tc = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Coast time tc")
    assert tc.cell == "B25" and round(tc.found, 2) == 3.72              # REFERENCE.md
    want = appendix_apogee(0.246, 0.021, 17.0, 1.65, 0.051, 1.22, 0.95, 9.81)
    apogee = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Apogee = yb + yc")
    assert round(want, 2) == 120.97 and apogee.found == pytest.approx(want, rel=1e-9)


def test_vav_as_the_mean_of_the_speeds_at_lift_off_and_burnout(tmp_path):
    rep = _figure22(tmp_path / "s.xlsx", vav="=AVERAGE(0,B10)")
    assert rep.passed, [c.message for c in rep.failed]
    vav = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 6"))
    mb = 0.246 - 0.025 / 2
    assert vav.cell == "B11" and vav.found == pytest.approx((17 / 1.65 / (mb * 9.81) - 1) *
                                                            9.81 * 1.65 / 2)


def test_a_table_of_accelerations_with_no_force_column(tmp_path):
    # a = T/m - g - k V^2/m, the mass of the row's phase inside the thrust's and the drag's
    # acceleration columns; no mass, force or net-force column
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    dt, cd, rho, g, d, rest, pay, mp, imp, bt = write_inputs(ws)
    m = f"IF(A{{r}}<={bt},{rest}+{pay},{rest}+{pay}-{mp})"
    k = f"0.5*{rho}*{cd}*PI()*({d}/2)^2"
    fill_down(ws, 21, BURN_ROWS + COAST_ROWS, {
        "A": ("=0", f"=A{{q}}+{dt}"), "B": f"=IF(A{{r}}<={bt},{imp}/{bt},0)",
        "C": f"=B{{r}}/{m}", "D": ("=0", f"={k}*F{{q}}^2/{m}"), "E": f"=C{{r}}-{g}-D{{r}}",
        "F": ("=0", f"=F{{q}}+E{{r}}*{dt}"), "G": ("=0", f"=G{{q}}+F{{r}}*{dt}")})
    ws["D1"], ws["E1"] = "Apogee (m)", f"=MAX(G21:G{20 + BURN_ROWS + COAST_ROWS})"
    wb.save(tmp_path / "a.xlsx")
    rep = validate(tmp_path / "a.xlsx", rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    heights, _ = flight()
    assert round(max(heights), 3) == 114.283                        # REFERENCE.md
    assert next(c for c in rep.checks if c.name == "Numerical: Apogee").found == \
        pytest.approx(max(heights), rel=1e-12)


def test_vmax_by_impulse_and_momentum_with_the_weight_inside(tmp_path):
    # (I - mb g Bt)/mb with no weight or thrust cell; a team's own lift-off mass
    rep = _figure22(tmp_path / "s.xlsx", vmax="=(B1-B7*B4*B2)/B7", mo=0.25)
    assert rep.passed, [c.message for c in rep.failed]
    mb = 0.25 - 0.025 / 2
    vmax = (17.0 - mb * 9.81 * 1.65) / mb
    s = next(c for c in rep.checks if c.name.startswith("Simplified: Eq 10"))
    assert s.found == pytest.approx(0.5 * (vmax / 2 * 1.65 + vmax ** 2 / (2 * 9.81)), rel=1e-12)


def test_fm_coast_over_the_terminal_velocity(tmp_path, method_key_file):
    # yb as a log of forces, yc = mb/(2k) LN(1 + (vb/vt)^2) with vt = sqrt(mb g/k) in a cell
    rep = _fm_key(tmp_path, method_key_file, {
        "A28": "vt", "B28": "=SQRT($B$17*$B$13/$B$19)",
        "B23": "=-$B$16/(2*$B$19)*LN(($B$20-$B$16*$B$13-$B$19*$B$22^2)/($B$20-$B$16*$B$13))",
        "B24": "=$B$17/(2*$B$19)*LN(1+($B$22/$B$28)^2)"})
    assert rep.passed, [c.message for c in rep.failed]
    yc = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Coast altitude yc")
    assert yc.cell == "B24"
    want = appendix_apogee(0.246, 0.021, 17.0, 1.65, 0.051, 1.22, 0.95, 9.81)
    apogee = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Apogee = yb + yc")
    assert round(want, 2) == 120.97 and apogee.found == pytest.approx(want, rel=1e-9)


def test_an_apogee_linked_to_a_running_maximum_column(tmp_path):
    # H = the highest so far, MAX(H_prev, h), down the table; the apogee cell links its last
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    addr = numerical_sheet(ws, columns=("time", "thrust", "drag", "net", "acc", "speed",
                                        "height"))
    last = 20 + 140
    fill_down(ws, 21, 140, {"H": ("=G21", "=MAX(H{q},G{r})")})
    ws[addr["apogee"]] = f"=H{last}"
    wb.save(tmp_path / "m.xlsx")
    rep = validate(tmp_path / "m.xlsx", rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    apogee = next(c for c in rep.checks if c.name == "Numerical: Apogee")
    assert apogee.cell == addr["apogee"] and round(apogee.found, 3) == 114.283   # REFERENCE.md
    assert all(run["passed"] for run in rep.input_sets["numerical"])
