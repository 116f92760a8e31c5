"""The model against the flights of Table 1: `rocketsheet flights`, the Cd fit,
the Monte Carlo, and the built Flights and curve Numerical sheets recalculated by LibreOffice."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import run_cli
from fresh_imports import imported_after
from lobatch import only, reads_the_run
from rocketsheet.model.flights import FlightModel, compare, monte_carlo
from rocketsheet.model.presets import load_preset


def _flights(*args, cwd=None):
    """`rocketsheet flights --json ARGS`: in a subprocess from ``cwd``, else in-process."""
    if cwd is None:
        from click.testing import CliRunner

        from rocketsheet.cli import cli
        r = CliRunner().invoke(cli, ["flights", "--json", *args])
        assert r.exit_code == 0, r.output
        return json.loads(r.output)
    r = run_cli("flights", "--json", *args, cwd=cwd)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def _paper_scheme_apogee(mo, bt, cd, dt=0.001, impulse=17.0):
    """The paper's numerical scheme (REFERENCE.md, Figures 23-26) written here, at a small dt:
    thrust impulse/bt while t <= bt, mass mo then mo - 0.021, drag from the previous speed."""
    k = 0.5 * 1.22 * cd * math.pi * (0.051 / 2) ** 2
    v = h = 0.0
    n = 0
    while True:
        n += 1
        on = n * dt <= bt + dt * 1e-6
        m = mo if on else mo - 0.021
        a = ((impulse / bt if on else 0.0) - m * 9.81 - k * v * v) / m
        v += a * dt
        if v < 0:
            return h
        h += v * dt


def test_predictions_against_the_paper_scheme(tmp_path):
    """Each launch's prediction is the numerical method's physics solved exactly: the
    paper's scheme written here converges to it (dt 0.001 s: within ~2 mm per launch)."""
    d = _flights(cwd=tmp_path)
    assert d["drag_coefficient"] == 0.95 and len(d["launches"]) == 26   # launch 1: no mass
    for row in d["launches"][::5]:
        want = _paper_scheme_apogee(row["launch_mass_kg"], row["thrust_time_s"], 0.95)
        assert abs(row["apogee_m"]["predicted"] - want) < 0.01, row["launch"]
    # the independent calculation, for scale: Cd 0.95 predicts a mean of about 113 m
    assert 112 < d["statistics"]["apogee_m"]["mean_predicted"] < 115
    # residuals and statistics, recomputed here from the rows
    pred = np.array([r["apogee_m"]["predicted"] for r in d["launches"]])
    meas = np.array([r["apogee_m"]["measured"] for r in d["launches"]])
    st = d["statistics"]["apogee_m"]
    assert math.isclose(st["mean_residual"], float(np.mean(pred - meas)), rel_tol=1e-12)
    assert math.isclose(st["rms_residual"], float(np.sqrt(np.mean((pred - meas) ** 2))),
                        rel_tol=1e-12)
    assert math.isclose(st["correlation"], float(np.corrcoef(pred, meas)[0, 1]), rel_tol=1e-12)
    assert st["mean_measured"] == pytest.approx(sum(meas) / 26)
    assert d["statistics"]["apogee_time_s"]["count"] == 25          # launch 27: coast "?"


def test_fit_reproduces_its_own_optimum(tmp_path):
    d = _flights("--fit", "cd", cwd=tmp_path)
    fit = d["fit"]
    cd, rms = fit["cd"], fit["rms_residual_m"]
    assert d["drag_coefficient"] == cd
    assert abs(fit["mean_residual_m"]) < 1.0
    for step in (-0.05, 0.05):
        other = _flights("--cd", repr(cd + step))
        assert other["statistics"]["apogee_m"]["rms_residual"] > rms
    # the independent calculation: best Cd ~1.5, RMS ~7.8 m, correlation ~0.43
    assert 1.4 < cd < 1.6 and 7.5 < rms < 8.1 and 0.38 < fit["correlation"] < 0.48
    assert 0 < fit["uncertainty"] < 0.2 and fit["bracket_width"] < 1e-8


@pytest.mark.parametrize("which", ["fm", pytest.param("curve", marks=pytest.mark.slow)])
def test_fit_with_the_appendix_model_and_the_curve(which):
    p = load_preset("figure23")
    from rocketsheet.model.fits import fit_cd
    from rocketsheet.model.motors import preset_motor
    model = FlightModel(p, "fm") if which == "fm" else \
        FlightModel(p, motor=preset_motor("Estes_D12"))
    fit = fit_cd(model)
    assert abs(fit.mean_residual_m) < 1.0
    for step in (-0.05, 0.05):
        assert compare(model, fit.cd + step).stats["apogee_m"].rms_residual > fit.rms_residual_m


def test_monte_carlo_reproducible(tmp_path):
    a = run_cli("flights", "--monte-carlo", "10000", "--seed", "1", "--json", cwd=tmp_path)
    b = run_cli("flights", "--monte-carlo", "10000", "--seed", "1", "--json", cwd=tmp_path)
    assert a.returncode == 0, a.stderr
    assert a.stdout == b.stdout                      # to the last digit
    mc = json.loads(a.stdout)["monte_carlo"]
    assert mc["samples"] == 10000 and mc["p5_m"] < mc["p50_m"] < mc["p95_m"]
    assert mc["measured_mean_m"] == pytest.approx(97.67, abs=0.005)   # REFERENCE.md, Table 1
    assert mc["measured_sd_m"] == pytest.approx(8.63, abs=0.005)
    other = _flights("--monte-carlo", "10000", "--seed", "2")["monte_carlo"]
    assert other["mean_m"] != mc["mean_m"]


def test_monte_carlo_draws_are_the_stated_distributions():
    model = FlightModel(load_preset("figure23"))
    mc = monte_carlo(model, 20000, 7)
    rng = np.random.default_rng(7)   # the stated order: mass, thrust time, impulse, Cd
    mass = rng.normal(0.2397308, 0.0058485, 20000)
    bt = rng.normal(2.153333, 0.2018948, 20000)
    impulse = rng.normal(17, 0.53, 20000)
    cd = rng.uniform(0.77, 0.95, 20000)
    one = model.predict(mass[:3], bt[:3], cd[:3], impulse[:3] / 17)["apogee_m"]
    assert np.allclose(mc.apogee_m[:3], one, rtol=1e-5)
    for i in range(3):
        step = bt[i] / round(bt[i] / 0.0005)     # a step that ends the burn exactly on a row
        assert abs(mc.apogee_m[i] - _paper_scheme_apogee(mass[i], bt[i], cd[i], step,
                                                         impulse[i])) < 0.02


def test_flights_text_and_bad_options(tmp_path):
    r = run_cli("flights", "--fit", "cd", "--cd-range", "1", "0.5", cwd=tmp_path)
    assert r.returncode == 2 and "Error: --cd-range 1 0.5: LO must not exceed HI" in r.stderr
    assert "Traceback" not in r.stderr
    from click.testing import CliRunner

    from rocketsheet.cli import cli
    r = CliRunner().invoke(cli, ["flights", "--fit", "cd"])
    assert r.exit_code == 0 and "Fit: Cd = " in r.output and "golden-section" in r.output
    for args, msg in [(("--cd", "0"), "Invalid value for '--cd'"),
                      (("--monte-carlo", "0"), "Invalid value for '--monte-carlo'"),
                      (("--fit", "rho"), "Invalid value for '--fit'")]:
        r = CliRunner().invoke(cli, ["flights", *args])
        assert r.exit_code == 2 and msg in r.output, (args, r.output)


# --------------------------------------------------------------------------------------
# One LibreOffice run: the curve Numerical sheet and the Flights sheet


def _close(a, b, rel=1e-9):
    return isinstance(a, (int, float)) and (abs(a - b) <= rel * max(abs(a), abs(b))
                                            or abs(a - b) < 1e-12)


@reads_the_run
def test_libreoffice_recalculates_curve_and_flights_sheets(recalculated, tmp_path):
    """The key on the Estes D12 curve (lobatch.motor_key, which sheets/test_libreoffice reads
    too) as LibreOffice recalculates it."""
    from rocketsheet.xlsx.libreoffice import values_of
    from rocketsheet.model.curve import curve_numerical, motor_inputs
    from rocketsheet.model.motors import preset_motor
    from rocketsheet.model.presets import paper_scenario
    from rocketsheet.sheets import flights as fs
    from rocketsheet.sheets import motor as ms
    motor = preset_motor("Estes_D12")
    scenario = paper_scenario()
    theirs = only(recalculated, "motor_key")[1]
    lo = values_of(theirs)
    for title, cells in lo.items():
        bad = [(r, v) for r, v in cells.items() if isinstance(v, str) and v.startswith("#")]
        assert not bad, (title, bad[:5])
    # the curve Numerical sheet, row by row, against the solver
    p = motor_inputs(scenario.numerical, motor)
    ref = curve_numerical(p, motor)
    t = ms.CURVE_TABLE
    num = lo["Numerical"]
    for col in t.columns:
        if col.result:
            arr = getattr(ref, col.result)
            for n in range(len(arr)):
                got = num[f"{t.col_letter(col.key)}{t.first_row + n}"]
                assert _close(got, float(arr[n])), (col.key, n, got, arr[n])
    assert _close(num["I9"], ref.apogee_m) and _close(num["I8"], ref.max_speed_mps)
    assert _close(num["B19"], motor.total_impulse_ns) and num["B20"] == 1.65
    # the validator's entry point reads the curve back from the recalculated cells
    from openpyxl.utils import get_column_letter
    names = ms.curve_refs(len(motor.time_s))
    again = ms.reference_for_workbook(
        lambda sheet, r, c: lo[sheet].get(f"{get_column_letter(c)}{r}"), names, p,
        len(ref.time_s))
    assert np.array_equal(again.height_m, ref.height_m)
    # the Flights sheet against `rocketsheet flights` (the same numbers as its --json)
    d = _flights(cwd=tmp_path)
    fl = lo["Flights"]
    expected = fs.reference_values(scenario.numerical)
    assert len(expected) > 150
    for ref_cell, want in expected.items():
        assert _close(fl[ref_cell], want), (ref_cell, fl[ref_cell], want)
    # the fits: the sheet's Newton steps against model.fits' golden-section search
    from rocketsheet.sheets import flights as ff
    fitted = ff.fit_reference_values(scenario.numerical)
    assert len(fitted) > 100
    for ref_cell, want in fitted.items():
        got = fl[ref_cell]
        assert abs(got - want) < 1e-6 * max(1.0, abs(want)), (ref_cell, got, want)
    assert fl[ff.study_ref("thrust_time_s", "verdict")] == "worsens the fit"
    assert fl[ff.study_ref("launch_mass_kg", "verdict")] == "improves the fit"
    first = fs.HEADER_ROW + 1
    for n, row in enumerate(d["launches"]):
        assert _close(fl[f"{fs.column_letter('apogee')}{first + n}"],
                      row["apogee_m"]["predicted"])
    st = d["statistics"]["apogee_m"]
    assert _close(fl[fs.stat_ref("apogee_m", "rms_residual")], st["rms_residual"])
    assert _close(fl[fs.stat_ref("apogee_m", "correlation")], st["correlation"])


def test_model_modules_import_neither_openpyxl_nor_formulas_nor_click():
    assert imported_after(("rocketsheet.model.flights", "rocketsheet.model.curve",
                           "rocketsheet.model.motors"), ("openpyxl", "formulas", "click")) == []


def test_student_template_with_a_motor():
    from rocketsheet.sheets.builder import build_workbook
    from rocketsheet.model.motors import preset_motor
    from rocketsheet.model.presets import paper_scenario
    from rocketsheet.sheets import flights as fs
    from rocketsheet.sheets import motor as ms
    wb = build_workbook(paper_scenario(), student=True, motor=preset_motor("Estes_D12"))
    num, fl = wb["Numerical"], wb["Flights"]
    # the curve is given (blue inputs), the impulse column and the table are the student's
    first = ms.CURVE_HEADER_ROW + 1
    t, f, j = ms.CURVE_COLUMNS
    assert num[f"{t}{first + 1}"].value == 0.049 and num[f"{f}{first + 1}"].value == 2.569
    assert num[f"{j}{first + 1}"].value is None and num["B19"].value is None
    assert num["B22"].value == "D12" and num["A26"].value is None
    assert {"CurveTime", "CurveThrust", "CurveImpulse", "TotalImpulse"} <= set(wb.defined_names)
    # Flights: the measured values given, predictions and statistics left to program
    r = fs.HEADER_ROW + 1
    assert fl[f"{fs.column_letter('apogee_meas')}{r}"].value == 99     # launch 2, Table 1
    assert fl[f"{fs.column_letter('apogee')}{r}"].value is None
    assert fl[fs.stat_ref("apogee_m", "rms_residual")].value is None
    assert fl["B4"].value == 0.95 and fl["B4"].font.color.rgb.endswith("0000FF")
