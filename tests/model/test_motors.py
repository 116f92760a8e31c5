"""Thrust curves: the RASP reader, the D12 curve's impulse and source, and `solve --motor`
against an integration of the same curve written here."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from conftest import DATA, eng_points, run_cli
from rocketsheet.errors import MotorFileError
from rocketsheet.model.motors import list_motors, parse_eng, preset_motor
from rocketsheet.xlsx.textfile import load_motor

#: thrustcurve.org's Estes D12 curve (its source is cited in the file's header).
D12 = DATA / "Estes_D12.eng"


def _points(path):
    """The curve as this test reads it: (0, 0), then every 'time thrust' line."""
    t, f = eng_points(path)
    return np.array(t), np.array(f)


def test_d12_impulse_integrates_to_its_header():
    """The file's own header comment states 16.84 N-s; the trapezoid integral of its points
    (with RASP's implicit (0, 0)) must agree within 0.5 %, and the reader must agree with
    this test's own integral."""
    text = D12.read_text()
    stated = float(re.search(r"total impulse ([\d.]+) N-s", text).group(1))
    assert stated == 16.84
    t, f = _points(D12)
    ours = float(np.sum((t[1:] - t[:-1]) * (f[1:] + f[:-1]) / 2))
    assert abs(ours - stated) / stated < 0.005
    motor = load_motor(D12)
    assert math.isclose(motor.total_impulse_ns, ours, rel_tol=1e-12)
    assert abs(motor.total_impulse_ns - stated) / stated < 0.005
    # REFERENCE.md, "The engine": peak 29.73 N, burn time 1.65 s, propellant 21.1 g
    assert motor.peak_thrust_n == 29.73 and motor.burn_time_s == 1.65
    assert motor.propellant_mass_kg == 0.0211 and motor.total_mass_kg == 0.0426
    assert (motor.name, motor.diameter_mm, motor.length_mm, motor.delays, motor.maker) == \
        ("D12", 24.0, 70.0, "0-3-5-7", "Estes")


def test_shipped_preset_is_the_cited_curve():
    """The preset holds thrustcurve.org's points and header, and says where they come from."""
    assert "Estes_D12" in list_motors()
    shipped = preset_motor("estes_d12")
    assert shipped == load_motor(D12)            # header and points, comments aside
    source = " ".join(shipped.comments)
    assert "thrustcurve.org" in source and "made from NAR published data" in source
    assert "2000-10-03" in source


def test_interpolation_and_delivered_impulse():
    motor = preset_motor("Estes_D12")
    t, f = _points(D12)
    x = np.linspace(-0.1, 2.0, 997)
    want = np.interp(x, t, f, left=0.0, right=0.0)
    assert np.allclose(motor.thrust_at(x), want, rtol=0, atol=1e-12)
    # the delivered impulse against a fine trapezoid sum of np.interp
    for tx in (0.03, 0.282, 0.5, 1.0, 1.6, 1.65, 3.0):
        fine = np.linspace(0, tx, 200_001)
        y = np.interp(fine, t, f, right=0.0)
        want = float(np.sum((fine[1:] - fine[:-1]) * (y[1:] + y[:-1]) / 2))
        assert abs(float(motor.impulse_at(tx)) - want) < 1e-7, tx


BAD = [
    ("", "no header line"),
    ("; only a comment\n", "no header line"),
    ("D12 24 70 0-3-5 0.02 0.04\n0.1 5\n0.2 0\n", ":1: the header needs 7 fields"),
    ("D12 24 70 0 x 0.04 Estes\n0.1 1\n", ":1: the propellant mass (kg) must be a number"),
    ("D12 24 70 0 0.05 0.04 Estes\n0.1 1\n", ":1: the propellant mass 0.05 kg"),
    ("D12 24 70 0 0.02 0.04 Estes\n", "no thrust points"),
    ("D12 24 70 0 0.02 0.04 Estes\n0.1 5\n0.05 0\n", ":3: time 0.05 s does not increase"),
    ("D12 24 70 0 0.02 0.04 Estes\n0.1 5 7\n", ":2: expected 'time thrust'"),
    ("D12 24 70 0 0.02 0.04 Estes\n0.1 -5\n0.2 0\n", ":2: the time must be from 0 to 1000 s and the thrust from 0 to 1e+07 N"),
    ("D12 24 70 0 0.02 0.04 Estes\n0.1 nan\n", ":2: the thrust (N) must be a finite number"),
    ("D12 24 70 0 0.02 0.04 Estes\n0.1 5\n0.2 3\n", "must end at 0 N"),
    ("D12 24 70 0 0.02 0.04 Estes\n0.1 5\n0.2 0\nE9 24 70 0 0.02 0.04 Estes\n",
     ":4: a second motor starts here"),
]


@pytest.mark.parametrize("text, message", BAD)
def test_bad_files_name_the_line(text, message):
    with pytest.raises(MotorFileError) as e:
        parse_eng(text, "bad.eng")
    assert message in str(e.value) and str(e.value).startswith("bad.eng")
    assert "\n" not in str(e.value)


def test_cli_bad_motor_exit_2(tmp_path):
    (tmp_path / "bad.eng").write_text("D12 24 70 0 0.02 0.04 Estes\n0.1 5\n0.05 0\n")
    (tmp_path / "bin.eng").write_bytes(b"\x00\x01\x02")
    for args, msg in [
        (("solve", "--motor", "bad.eng"), "Error: bad.eng:3: time 0.05 s does not increase"),
        (("solve", "--motor", "nope"), "Error: no motor file or preset 'nope'"),
        (("flights", "--motor", "bin.eng"), "Error: bin.eng is not a text file"),
        (("build", "--motor", ".", "-o", "x.xlsx"), "Error: . is a folder"),
    ]:
        r = run_cli(*args, cwd=tmp_path)
        assert r.returncode == 2, (args, r.stderr)
        assert msg in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
    assert not (tmp_path / "x.xlsx").exists()


# --------------------------------------------------------------------------------------
# solve --motor against this test's own integration of the same curve


def _sheet_scheme(t_pts, f_pts, mo, mp, k, g, dt):
    """The curve scheme (README, "Thrust curves") as this test writes it, row by row: thrust
    interpolated, propellant burned with the delivered impulse (a fine trapezoid sum here), pad
    hold."""
    total = float(np.sum((t_pts[1:] - t_pts[:-1]) * (f_pts[1:] + f_pts[:-1]) / 2))
    v = h = 0.0
    best = vmax = 0.0
    n = 0
    while True:
        n += 1
        t = n * dt
        thrust = float(np.interp(t, t_pts, f_pts, right=0.0))
        xs = np.append(t_pts[t_pts < t], t)
        ys = np.interp(xs, t_pts, f_pts, right=0.0)
        delivered = float(np.sum((xs[1:] - xs[:-1]) * (ys[1:] + ys[:-1]) / 2))
        m = mo - mp * min(delivered, total) / total
        if h <= 0 and thrust <= m * g:
            a = 0.0
        else:
            a = (thrust - m * g - k * v * v) / m
        v += a * dt
        h += v * dt
        vmax = max(vmax, v)
        if v < 0:
            return best, vmax
        best = max(best, h)


def _continuous(t_pts, f_pts, mo, mp, k, g, dt):
    """The continuous problem by the midpoint method at a fine step (this test's own)."""
    total = float(np.sum((t_pts[1:] - t_pts[:-1]) * (f_pts[1:] + f_pts[:-1]) / 2))
    steps = (t_pts[1:] - t_pts[:-1]) * (f_pts[1:] + f_pts[:-1]) / 2
    cum = np.concatenate([[0.0], np.cumsum(steps)])

    def accel(t, v, on_pad):
        thrust = np.interp(t, t_pts, f_pts, right=0.0)
        j = np.interp(t, t_pts, cum, right=total)   # piecewise-linear J: fine enough at dt
        m = mo - mp * j / total
        if on_pad and thrust <= m * g:
            return 0.0
        return (thrust - m * g - k * v * abs(v)) / m

    t = v = h = 0.0
    while True:
        pad = h <= 0
        a1 = accel(t, v, pad)
        vm = v + 0.5 * dt * a1
        a2 = accel(t + 0.5 * dt, vm, pad)
        h_new = h + dt * vm
        v_new = v + dt * a2
        if v_new < 0:   # apogee inside this step: the quadratic through the step
            return h + v * v / (2 * max((v - v_new) / dt, 1e-12))
        t, v, h = t + dt, v_new, h_new


def test_solve_motor_against_independent_integration(tmp_path):
    r = run_cli("solve", "--motor", str(D12), "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)     # solve's one shape, the comparison in each column
    assert out["motor"]["name"] == "D12" and out["motor"]["points"] == 21
    cols = out["columns"][0]["motor_comparison"]
    curve = cols[2]
    t_pts, f_pts = _points(D12)
    # Figure 23's rocket (REFERENCE.md): mo 0.246 kg, 0.051 m, rho 1.22, Cd 0.95, g 9.81
    k = 0.5 * 1.22 * 0.95 * math.pi * (0.051 / 2) ** 2
    apogee, vmax = _sheet_scheme(t_pts, f_pts, 0.246, 0.0211, k, 9.81, 0.05)
    assert math.isclose(curve["numerical_apogee_m"], apogee, rel_tol=1e-9)
    assert math.isclose(curve["numerical_max_speed_mps"], vmax, rel_tol=1e-9)
    fine = _continuous(t_pts, f_pts, 0.246, 0.0211, k, 9.81, 2e-4)
    assert abs(curve["converged_apogee_m"] - fine) < 0.01
    # the constant-thrust columns: Figure 23 (114.283 m at dt 0.05, REFERENCE.md) and the
    # curve's own impulse and propellant
    assert round(cols[0]["numerical_apogee_m"], 3) == 114.283
    assert abs(cols[0]["converged_apogee_m"] - 114.2345) < 0.002
    assert math.isclose(cols[1]["total_impulse_ns"], 16.8391395, rel_tol=1e-9)
    text = run_cli("solve", "--motor", "Estes_D12", cwd=tmp_path).stdout
    assert "curve D12" in text and f"{curve['converged_apogee_m']:.3f}" in text
