"""Acceptance: `rocketsheet solve` against an outside simulator and against the paper's
equations written out here.

RocketPy 1.13 (3-DOF point mass on a vertical rail, no wind, constant air density 1.22 kg/m^3,
Cd 0.95, Figure 23's rocket of 0.246 kg and 0.051 m, the shipped Estes D12 curve with its
0.0211 kg of propellant burned in proportion to the impulse delivered) flies: apogee
121.3556 m at 5.282 s, max speed 47.187 m/s, burnout speed 46.762 m/s at 1.650 s. Those are
RocketPy's figures, stated as facts here; our converged thrust-curve flight must agree within
0.01 %.
"""

from __future__ import annotations

import json
import math

import pytest
from click.testing import CliRunner

from rocketsheet.cli import cli

#: RocketPy 1.13's flight of the physical reference (see the module docstring).
ROCKETPY = {"apogee_m": 121.3556, "max_speed_mps": 47.187, "burnout_velocity_mps": 46.762,
            "burn_time_s": 1.650, "apogee_time_s": 5.282}
#: Figure 23 (REFERENCE.md): the rocket every method 2 variant flies.
MO, MP, DIAMETER, RHO, CD, G, IMPULSE, BT = 0.246, 0.021, 0.051, 1.22, 0.95, 9.81, 17.0, 1.65
K = 0.5 * RHO * CD * math.pi * (DIAMETER / 2) ** 2


@pytest.fixture(scope="module")
def solved():
    r = CliRunner().invoke(cli, ["solve", "--json"])
    assert r.exit_code == 0, r.output
    return json.loads(r.output)["columns"][0]["methods"]


def test_physical_reference_is_rocketpys_flight(solved):
    ref = solved["reference"]
    assert ref["motor"] == "Estes D12" and ref["inputs"]["launch_mass_kg"] == MO
    for key in ("apogee_m", "max_speed_mps", "burnout_velocity_mps", "apogee_time_s"):
        assert abs(ref[key] - ROCKETPY[key]) <= 1e-4 * ROCKETPY[key], (key, ref[key])
    assert ref["inputs"]["burn_time_s"] == ROCKETPY["burn_time_s"]
    assert "burned with the impulse" in ref["mass_model"]


def _constant_thrust_burning(dt=1e-4):
    """Figure 23's inputs with the propellant burned as the impulse is delivered (constant
    thrust: m = mo - mp t/Bt), by the midpoint rule at a fine step, then the drag-only coast
    integrated the same way until the speed turns negative."""
    thrust = IMPULSE / BT

    def acc(t, v):
        m = MO - MP * min(t, BT) / BT
        f = thrust if t < BT else 0.0
        return (f - m * G - K * v * abs(v)) / m
    t = v = h = 0.0
    n = round(BT / dt)
    for i in range(n):                      # steps that end exactly at burnout
        t = i * dt
        vm = v + 0.5 * dt * acc(t, v)
        h += dt * vm
        v += dt * acc(t + 0.5 * dt, vm)
    t = BT
    while True:
        vm = v + 0.5 * dt * acc(t + dt, v)
        v_new = v + dt * acc(t + dt, vm)
        if v_new < 0:                       # the top of a parabola through this step
            return h + v * v / (2 * (v - v_new) / dt)
        h += dt * vm
        v, t = v_new, t + dt


def test_converged_is_converged_for_its_mass_model(solved):
    """2* keeps the propellant until burnout (the sheet's model); burned as it is, the same
    inputs fly 5.4 % higher, about a hundred times the time-step error of dt = 0.05 s."""
    conv, burning = solved["converged"], solved["converged_burning"]
    assert abs(conv["apogee_m"] - 114.2345) < 0.002          # REFERENCE.md, dt -> 0
    assert "kept until burnout" in conv["mass_model"]
    ours = _constant_thrust_burning()
    assert abs(burning["apogee_m"] - ours) < 2e-3, (burning["apogee_m"], ours)
    assert 0.053 < burning["apogee_m"] / conv["apogee_m"] - 1 < 0.055
    step_error = solved["numerical"]["discretisation_error_m"]
    assert 100 < -conv["mass_model_error_m"] / step_error < 150


def _figure31_scheme(mo, mp=0.0211, bt=17 / 10.21, dt=0.05, g=9.8):
    """Figure 31's scheme as REFERENCE.md reads it off the rows: mass mo - (mp/Bt) t down to
    mo - mp, thrust I/Bt while t < Bt, density 1.22 exp(-y/9500) of the previous row, drag
    from the previous speed, y(n) = y(n-1) + v(n) dt + a dt^2/2. Returns (apogee, impulse
    delivered by the thrust rows)."""
    area = math.pi * (DIAMETER / 2) ** 2
    v = y = 0.0
    top = delivered = 0.0
    n = 0
    while True:
        t = n * dt
        m = max(mo - mp / bt * t, mo - mp)
        thrust = IMPULSE / bt if t < bt else 0.0
        delivered += thrust * dt
        rho = 1.22 * math.exp(-y / 9500)
        a = (thrust - m * g - 0.5 * CD * rho * area * v * abs(v)) / m
        v += a * dt
        y += v * dt + 0.5 * a * dt * dt
        if v < 0:
            return top, delivered
        top = max(top, y)
        n += 1


def test_method4_on_table2s_launch_mass(solved):
    """Figure 31 flies 0.2902 kg (100.347 m, REFERENCE.md); on Table 2's 0.246 kg the same
    scheme gives 123.98 m, and its 34 rows of 0.05 s before Bt = 1.665 s deliver
    34 x 0.05 x 10.21 = 17.357 N*s, 2.1 % more than the 17 N*s impulse."""
    fig31, table2 = solved["web_numerical"], solved["web_table2"]
    assert abs(fig31["apogee_m"] - 100.347) < 0.001
    apogee, delivered = _figure31_scheme(0.246)
    assert round(table2["apogee_m"], 2) == 123.98
    assert abs(table2["apogee_m"] - apogee) < 1e-6
    assert table2["inputs"]["launch_mass_kg"] == MO
    assert math.isclose(fig31["delivered_impulse_ns"], 34 * 0.05 * 10.21, rel_tol=1e-9)
    assert math.isclose(fig31["delivered_impulse_ns"], delivered, rel_tol=1e-9)
    assert 0.020 < fig31["delivered_impulse_ns"] / 17 - 1 < 0.022


def test_paper_values_beside_each_burn_time():
    r = CliRunner().invoke(cli, ["solve", "--json", "--burn-time", "2.16", "--burn-time",
                                 "1.65"])
    d = json.loads(r.output)
    m216, m165 = (c["methods"] for c in d["columns"])
    # REFERENCE.md, Table 2
    assert [m216[k]["paper_table2_m"] for k in ("simplified", "numerical",
                                                 "fehskens_malewicki", "web_numerical")] == \
        [96, 106, 118, None]
    assert [m165[k]["paper_table2_m"] for k in ("simplified", "numerical",
                                                 "fehskens_malewicki", "web_numerical")] == \
        [105, 110, 122, 100]
    assert round(m216["fehskens_malewicki"]["apogee_m"], 2) == 116.75   # REFERENCE.md
    assert set(d["table2_notes"]) >= {"numerical", "web_numerical"}
    text = CliRunner().invoke(cli, ["solve", "--burn-time", "2.16"]).output
    assert "paper" in text.splitlines()[1] and "counts the engine twice" in text
