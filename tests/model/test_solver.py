"""The reference solver against the paper's printed numbers (REFERENCE.md, cited by figure)."""

from __future__ import annotations

import math

import pytest

from conftest import shown
from fresh_imports import imported_after
from rocketsheet.model import solver
from rocketsheet.model.presets import load_preset
from rocketsheet.model.units import MPH_PER_MPS_FIGURE22


@pytest.fixture(scope="module")
def fig22():
    return load_preset("figure22")


@pytest.fixture(scope="module")
def fig23():
    return load_preset("figure23")


@pytest.fixture(scope="module")
def fig31():
    return load_preset("figure31")


def test_figure22_ten_results_at_printed_precision(fig22):
    """Figure 22: Eq 1-10 as printed (3 decimals for Eq 1-3, 2 for the rest)."""
    r = solver.simplified(fig22)
    assert shown(r.burnout_mass_kg, 3) == 0.234 and math.isclose(r.burnout_mass_kg, 0.2335)
    assert round(r.burnout_weight_n, 3) == 2.291
    assert round(r.thrust_n, 3) == 10.303
    assert round(r.burnout_velocity_mps, 2) == 56.62
    # Eq 5: the paper's 127.39 mph is 56.62 x 2.25, a rounded factor; the exact 1/0.44704
    # mph per m/s gives 126.65 (REFERENCE.md, note under Figure 22).
    assert round(r.burnout_velocity_mph, 2) == 126.65
    assert round(round(r.burnout_velocity_mps, 2) * MPH_PER_MPS_FIGURE22, 2) == 127.39
    assert round(r.average_velocity_mps, 2) == 28.31
    assert round(r.burnout_altitude_m, 2) == 46.71
    assert round(r.coast_altitude_m, 2) == 163.39
    assert round(r.drag_free_apogee_m, 2) == 210.10
    assert round(r.apogee_m, 2) == 105.05


def test_table2_method1(fig22):
    """Table 2, method 1: 96 (2.16 s) and 105 (1.65 s); worked out: 95.77 and 105.05."""
    at = {bt: solver.simplified(fig22.replace(burn_time_s=bt)).apogee_m for bt in (2.16, 1.65)}
    assert round(at[2.16]) == 96 and round(at[2.16], 2) == 95.77
    assert round(at[1.65]) == 105 and round(at[1.65], 2) == 105.05


FIGURE23_ROWS = [  # t, thrust, drag, net, a, V, H (m), H (ft): Figure 23, 3 decimals
    (0.00, 10.303, 0.000, 7.890, 32.072, 0.000, 0.000, 0.000),
    (0.05, 10.303, 0.000, 7.890, 32.072, 1.604, 0.080, 0.263),
    (0.10, 10.303, -0.003, 7.887, 32.060, 3.207, 0.241, 0.789),
    (0.15, 10.303, -0.012, 7.878, 32.023, 4.808, 0.481, 1.578),
    (0.20, 10.303, -0.027, 7.862, 31.961, 6.406, 0.801, 2.629),
    (0.25, 10.303, -0.049, 7.841, 31.875, 8.000, 1.201, 3.941),
    (0.30, 10.303, -0.076, 7.814, 31.764, 9.588, 1.681, 5.514),
    (0.35, 10.303, -0.109, 7.781, 31.630, 11.169, 2.239, 7.346),
    (0.40, 10.303, -0.148, 7.742, 31.472, 12.743, 2.876, 9.436),
    (0.45, 10.303, -0.192, 7.698, 31.291, 14.307, 3.592, 11.783),
]


def test_figure23_first_ten_rows(fig23):
    r = solver.numerical(fig23)
    for n, row in enumerate(FIGURE23_ROWS):
        got = (r.time_s[n], r.thrust_n[n], r.drag_n[n], r.net_force_n[n],
               r.acceleration_mps2[n], r.speed_mps[n], r.height_m[n], r.height_ft[n])
        for g, want in zip(got, row):
            assert abs(round(g, 3) - want) < 1e-9 or (want == 0 and abs(g) < 5e-4), (n, got, row)


def test_figure23_parameter_block(fig23):
    """Figure 23's derived parameters."""
    assert math.isclose(fig23.launch_mass_kg, 0.246)
    assert math.isclose(fig23.burnout_mass_kg, 0.225)
    assert round(fig23.area_m2, 7) == 0.0020428
    assert round(-fig23.launch_mass_kg * fig23.g_mps2, 5) == -2.41326
    assert round(-fig23.burnout_mass_kg * fig23.g_mps2, 5) == -2.20725


@pytest.mark.parametrize("bt, cutoff, rows, vmax, apogee", [
    (1.65, "through", 33, 46.785, 114.283),
    (1.65, "before", 32, 45.684, 109.582),
    (2.16, "through", 43, 41.301, 108.998),
    (2.16, "before", 43, 41.301, 108.998),
])
def test_numerical_apogees(fig23, bt, cutoff, rows, vmax, apogee):
    """REFERENCE.md, 'What the scheme gives', dt = 0.05 s."""
    r = solver.numerical(fig23.replace(burn_time_s=bt, thrust_cutoff=cutoff))
    assert r.thrust_rows == rows
    assert round(r.max_speed_mps, 3) == vmax
    assert round(r.apogee_m, 3) == apogee


def test_through_cutoff_delivers_whole_impulse(fig23):
    """33 x 0.05 s x 10.303 N = 17 N*s (REFERENCE.md)."""
    r = solver.numerical(fig23)
    assert math.isclose(r.thrust_n[1:].sum() * fig23.dt_s, 17.0, rel_tol=1e-12)


def test_figure23_summary_and_figure26(fig23):
    """Figure 23: max acceleration 32.072 m/s^2 = 3.269 G, the row-0 acceleration. Figure 26
    (2.16 s) shows the apogee as the last height before the speed turns negative."""
    r = solver.numerical(fig23)
    assert round(r.max_acceleration_mps2, 3) == 32.072
    assert round(r.max_acceleration_g, 3) == 3.269
    r = solver.numerical(fig23.replace(burn_time_s=2.16))
    assert r.speed_mps[r.apogee_row] >= 0 > r.speed_mps[r.apogee_row + 1]
    assert r.first_negative_row == r.apogee_row + 1


def test_numerical_converges_to_about_114_23(fig23):
    """REFERENCE.md: dt = 0.001 gives 114.2345 m; the scheme converges to about 114.23 m."""
    assert round(solver.numerical(fig23.replace(dt_s=0.001)).apogee_m, 4) == 114.2345
    c = solver.converged(fig23)
    assert abs(c.apogee_m - 114.23) < 0.01


def _exact_apogee(p) -> float:
    """Independent closed form of the converged problem: constant thrust and mass mo during
    the burn, constant mass mb after, quadratic drag (the appendix's equations with m = mo)."""
    k = 0.5 * p.air_density_kgm3 * p.drag_coefficient * math.pi * (p.diameter_m / 2) ** 2
    m0 = p.rest_mass_kg + p.payload_mass_kg
    mb = m0 - p.propellant_mass_kg
    f = p.total_impulse_ns / p.burn_time_s
    g = p.g_mps2
    q = math.sqrt(k * (f - m0 * g))
    vb = math.sqrt((f - m0 * g) / k) * math.tanh(p.burn_time_s * q / m0)
    yb = m0 / k * math.log(math.cosh(p.burn_time_s * q / m0))
    return yb + mb / (2 * k) * math.log(1 + k * vb * vb / (mb * g))


@pytest.mark.parametrize("bt", [1.65, 2.16])
def test_converged_matches_closed_form(fig23, bt):
    p = fig23.replace(burn_time_s=bt)
    assert abs(solver.converged(p).apogee_m - _exact_apogee(p)) < 1e-3


def test_discretisation_error_proportional_to_dt(fig23):
    """Numerical minus converged shrinks roughly in proportion to dt."""
    exact = _exact_apogee(fig23)
    errors = [solver.numerical(fig23.replace(dt_s=dt)).apogee_m - exact
              for dt in (0.05, 0.025, 0.0125)]
    assert all(e > 0 for e in errors)
    for big, small in zip(errors, errors[1:]):
        assert 1.6 < big / small < 2.4, errors


def test_fehskens_malewicki_against_table2(fig23):
    """Table 2, method 3: 118 (2.16 s) and 122 (1.65 s). The appendix's equations with Figure
    23's inputs give 116.75 and 120.97 m, coast time 3.72 s (REFERENCE.md). The paper's online
    calculator used inputs it does not print, so the gap of 1-1.3 m is expected; within 1.5 m."""
    r165 = solver.fehskens_malewicki(fig23)
    r216 = solver.fehskens_malewicki(fig23.replace(burn_time_s=2.16))
    assert round(r165.apogee_m, 2) == 120.97 and round(r216.apogee_m, 2) == 116.75
    assert round(r165.coast_time_s, 2) == 3.72
    assert abs(r165.apogee_m - 122) < 1.5 and abs(r216.apogee_m - 118) < 1.5
    assert math.isclose(r165.apogee_m, r165.burnout_altitude_m + r165.coast_altitude_m)


FIGURE31_ROWS = [  # t, Fd, thrust, F, M, a, V, Y, rho: Figure 31, 5 decimals
    (0.00, 0.00000, 10.21, 7.36604, 0.29020, 25.38263, 1.26913, 0.09518, 1.22000),
    (0.05, 0.00191, 10.21, 7.37034, 0.28957, 25.45303, 2.54178, 0.25409, 1.21999),
    (0.10, 0.00765, 10.21, 7.37081, 0.28893, 25.51047, 3.81731, 0.47684, 1.21997),
    (4.85, 0.00999, 0.00, -2.64717, 0.26910, -9.83712, 2.42836, 100.15583, 1.20721),
    (4.90, 0.00691, 0.00, -2.64409, 0.26910, -9.82567, 1.93708, 100.24040, 1.20719),
    (5.00, 0.00245, 0.00, -2.63963, 0.26910, -9.80910, 0.95581, 100.33598, 1.20718),
    # The OCR text reads V = 0.46501 here; the printed neighbours give V(5.00) + a(5.05)*dt =
    # 0.95581 - 9.80398*0.05 = 0.46561, and Y(5.05) = 100.34700 agrees with 0.46561.
    (5.05, 0.00107, 0.00, -2.63825, 0.26910, -9.80398, 0.46561, 100.34700, 1.20717),
    (5.10, 0.00025, 0.00, -2.63743, 0.26910, -9.80094, -0.02444, 100.33353, 1.20717),
]


def test_figure31_rows(fig31):
    """Figure 31's printed rows within 1e-4 relative. The relative error is taken against the
    column's scale (its largest printed magnitude): the density model reproduces the printed
    densities to about 1e-5, which leaves 4e-5 m/s in V near apogee, where V itself is ~0."""
    r = solver.web_numerical(fig31)
    cols = (r.time_s, r.drag_n, r.thrust_n, r.net_force_n, r.mass_kg, r.acceleration_mps2,
            r.speed_mps, r.altitude_m, r.air_density_kgm3)
    scale = [max(abs(row[j]) for row in FIGURE31_ROWS) for j in range(9)]
    for row in FIGURE31_ROWS:
        n = round(row[0] / 0.05)
        for j, want in enumerate(row):
            got = cols[j][n]
            assert abs(got - want) <= 1e-4 * scale[j] + 5e-6, (row[0], j, got, want)


def test_figure31_apogee_and_derived(fig31):
    """Figure 31: apogee 100.347 m at 5.05 s; burn time 1.66503 s; decrement 0.0126724 kg/s."""
    r = solver.web_numerical(fig31)
    assert abs(r.apogee_m - 100.347) < 0.01
    assert round(r.apogee_time_s, 2) == 5.05
    assert round(fig31.burn_time_s, 5) == 1.66503
    assert round(r.mass_decrement_kgps, 7) == 0.0126724
    assert math.isclose(fig31.thrust_n, 10.21, rel_tol=1e-9)


def test_solver_imports_neither_openpyxl_nor_formulas():
    assert imported_after(("rocketsheet.model.solver", "rocketsheet.model.compare",
                           "rocketsheet.model.presets"), ("openpyxl", "formulas")) == []
