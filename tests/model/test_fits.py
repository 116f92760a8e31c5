"""`rocketsheet flights --fit`: the Cd and impulse fits, their leave-one-out errors, the
launches left out, and the residual study, each against a computation written here.

The model here is the appendix's closed form (REFERENCE.md, Table 2, method 3) with the
thrusting mass mo, on Figure 23's rocket: what `flights` computes by default. The fits here
are this test's own: a golden-section search on a bracket found by a fine scan.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from rocketsheet.cli import cli

#: Figure 23 (REFERENCE.md)
MP, RHO, G, AREA = 0.021, 1.22, 9.81, math.pi * (0.051 / 2) ** 2


def apogee(mo, bt, cd, impulse=17.0):
    """The appendix's closed form, thrusting mass mo, burnout mass mo - mp."""
    k = 0.5 * RHO * cd * AREA
    f = impulse / bt
    mb = mo - MP
    q = np.sqrt(k * (f - mo * G))
    vb = np.sqrt((f - mo * G) / k) * np.tanh(bt / mo * q)
    yb = mo / k * np.log(np.cosh(bt / mo * q))
    return yb + mb / (2 * k) * np.log(1 + k * vb ** 2 / (mb * G))


def best(cost, lo, hi, step):
    """The minimum of a one-dimensional cost: a scan, then golden section to 1e-11."""
    xs = np.arange(lo, hi, step)
    i = int(np.argmin([cost(x) for x in xs]))
    a, b = xs[max(i - 1, 0)], xs[min(i + 1, len(xs) - 1)]
    r = (math.sqrt(5) - 1) / 2
    while b - a > 1e-11:
        c, d = b - r * (b - a), a + r * (b - a)
        if cost(c) < cost(d):
            b = d
        else:
            a = c
    return (a + b) / 2


def _flights(*args):
    r = CliRunner().invoke(cli, ["flights", "--json", *args])
    assert r.exit_code == 0, r.output
    return json.loads(r.output)


def _table1(d):
    """Each launch's mass, thrust time and measured apogee: Table 1's values, as given."""
    rows = d["launches"]
    return (np.array([r["launch_mass_kg"] for r in rows]),
            np.array([r["thrust_time_s"] for r in rows]),
            np.array([r["apogee_m"]["measured"] for r in rows]),
            [r["launch"] for r in rows])


def _fit_cd(mo, bt, meas):
    return best(lambda c: float(np.sum((apogee(mo, bt, c) - meas) ** 2)), 0.5, 3.0, 0.01)


@pytest.fixture(scope="module")
def fitted():
    return _flights("--fit", "cd")


def test_leave_one_out_against_this_tests_own_loop(fitted):
    mo, bt, meas, launches = _table1(fitted)
    fit = fitted["fit"]
    assert abs(fit["cd"] - _fit_cd(mo, bt, meas)) < 1e-7
    residuals = []
    for i in range(len(meas)):
        keep = np.arange(len(meas)) != i
        cd = _fit_cd(mo[keep], bt[keep], meas[keep])
        residuals.append(float(apogee(mo[i], bt[i], cd) - meas[i]))
        got = fit["left_out"][i]
        assert got["launch"] == launches[i]
        assert abs(got["value"] - cd) < 1e-7 and abs(got["residual_m"] - residuals[-1]) < 1e-5
    loo = math.sqrt(np.mean(np.square(residuals)))
    assert abs(fit["loo_rms_residual_m"] - loo) < 1e-6
    # in sample the fit sees the launch it predicts: its RMS is the smaller
    assert fit["rms_residual_m"] < loo
    assert "not the rocket's" in fit["meaning"] and "0.4-0.8" in fit["meaning"]


def test_linearised_leave_one_out_is_press(fitted):
    """The Flights sheet's leave-one-out: each residual r/(1 - h), h = A'^2/SUM(A'^2) at the
    fit (the PRESS residual), computed here; its RMS within 1e-4 m of the refits'."""
    mo, bt, meas, _ = _table1(fitted)
    fit = fitted["fit"]
    cd = fit["cd"]
    r = apogee(mo, bt, cd) - meas
    slope = (apogee(mo, bt, cd + 1e-6) - apogee(mo, bt, cd - 1e-6)) / 2e-6
    press = r / (1 - slope ** 2 / np.sum(slope ** 2))
    got = np.array([o["linearised_residual_m"] for o in fit["left_out"]])
    assert np.max(np.abs(got - press)) < 1e-6
    assert abs(fit["linearised_loo_rms_residual_m"] - math.sqrt(np.mean(press ** 2))) < 1e-6
    assert abs(fit["linearised_loo_rms_residual_m"] - fit["loo_rms_residual_m"]) < 1e-4


def test_alternative_reading_is_an_impulse_at_cd_095(fitted):
    mo, bt, meas, _ = _table1(fitted)
    ours = best(lambda i: float(np.sum((apogee(mo, bt, 0.95, i) - meas) ** 2)), 10, 20, 0.05)
    imp = fitted["impulse_fit"]
    assert abs(imp["impulse_ns"] - ours) < 1e-6 and imp["cd"] == 0.95
    assert 15.4 < ours < 15.6                   # the "about 15.5 N*s"
    residuals = []
    for i in range(len(meas)):
        keep = np.arange(len(meas)) != i
        i_fit = best(lambda x: float(np.sum((apogee(mo[keep], bt[keep], 0.95, x)
                                             - meas[keep]) ** 2)), 10, 20, 0.05)
        residuals.append(float(apogee(mo[i], bt[i], 0.95, i_fit) - meas[i]))
    assert abs(imp["loo_rms_residual_m"] - math.sqrt(np.mean(np.square(residuals)))) < 1e-6


def test_flagged_launches_and_the_duplicate(fitted):
    """Table 1 marks launch 7 ("82 C"), 12 ("11.9 P") and 15 ("91 S"); launch 22 repeats
    launch 3 (both W10) in every value but the max speed (REFERENCE.md, Table 1)."""
    rows = {r["launch"]: r for r in fitted["launches"]}
    assert [n for n, r in rows.items() if any(f not in ("?", "n/a")
                                              for f in r.get("flags", {}).values())] == \
        [7, 12, 15]
    assert "duplicate" in rows[22]["note"] and "launch 22" in rows[3]["note"]
    d = _flights("--fit", "cd", "--exclude-flagged")
    assert d["excluded"] == [7, 12, 15] and d["launches_used"] == 23
    assert [r["used"] for r in d["launches"]].count(False) == 3
    mo, bt, meas, launches = _table1(d)
    keep = np.array([n not in (7, 12, 15) for n in launches])
    cd = _fit_cd(mo[keep], bt[keep], meas[keep])
    assert abs(d["fit"]["cd"] - cd) < 1e-7 and round(cd, 3) == 1.457
    res = apogee(mo[keep], bt[keep], d["drag_coefficient"]) - meas[keep]
    assert abs(d["statistics"]["apogee_m"]["rms_residual"]
               - math.sqrt(np.mean(res ** 2))) < 1e-9
    both = _flights("--exclude-flagged", "--exclude", "22")
    assert both["excluded"] == [7, 12, 15, 22]


def test_residual_study(fitted):
    """Launch mass: the fit is better with each launch's own; thrust time: worse (the model
    says a longer burn flies lower, the flights that it flies higher)."""
    mo, bt, meas, _ = _table1(fitted)
    cd = fitted["fit"]["cd"]
    study = {e["key"]: e for e in fitted["residual_study"]}
    for key, x in (("launch_mass_kg", mo), ("thrust_time_s", bt)):
        e = study[key]
        assert abs(e["measured_slope"] - np.polyfit(x, meas, 1)[0]) < 1e-9
        held = (np.full_like(mo, mo.mean()), bt) if key == "launch_mass_kg" else \
            (mo, np.full_like(bt, bt.mean()))
        c = _fit_cd(*held, meas)
        rms = math.sqrt(np.mean((apogee(*held, c) - meas) ** 2))
        assert abs(e["rms_held_m"] - rms) < 1e-6 and abs(e["cd_held"] - c) < 1e-7
        h = 1e-4 * x.mean()
        at = [mo.mean(), bt.mean()]
        j = 0 if key == "launch_mass_kg" else 1
        up, down = list(at), list(at)
        up[j] += h
        down[j] -= h
        slope = (apogee(*up, cd) - apogee(*down, cd)) / (2 * h)
        assert abs(e["model_slope"] - slope) < 1e-4 * abs(slope)
    assert study["launch_mass_kg"]["improves"] and not study["thrust_time_s"]["improves"]
    assert study["thrust_time_s"]["measured_slope"] > 0 > study["thrust_time_s"]["model_slope"]


def test_fit_impulse_flies_the_table_at_the_fitted_impulse(fitted):
    d = _flights("--fit", "impulse")
    assert d["drag_coefficient"] == 0.95
    assert d["impulse_ns"] == fitted["impulse_fit"]["impulse_ns"]
    assert d["statistics"]["apogee_m"]["rms_residual"] == \
        pytest.approx(fitted["impulse_fit"]["rms_residual_m"], abs=1e-12)


def test_text_says_what_the_fit_means():
    out = CliRunner().invoke(cli, ["flights", "--fit", "cd"]).output
    for words in ("leave-one-out", "effective drag coefficient", "Alternative reading: impulse",
                  "WORSENS the fit", "Residual study"):
        assert words in out, words
    out = CliRunner().invoke(cli, ["flights", "--exclude", "7,22"]).output
    assert "not used: 7, 22" in out and "    7* M9" in out


@pytest.mark.parametrize("args, message", [
    (("--exclude", "30"), "Error: --exclude: launch 30 is not in Table 1 (launches 1-27)"),
    (("--exclude", "1"), "Error: --exclude: launch 1 has no launch mass or thrust time"),
    (("--exclude", "7,x"), "Invalid value for '--exclude'"),
    (("--fit", "rho"), "Invalid value for '--fit'"),
])
def test_bad_exclusions_exit_2(args, message):
    r = CliRunner().invoke(cli, ["flights", *args])
    assert r.exit_code == 2 and message in r.output, r.output
    assert "Traceback" not in r.output
