"""Grader-side files (config and weights TOML, roster CSV, RASP .eng) are checked where they
enter: finite numbers in the physical range, bounded nesting. Each problem is one `Error:`
line naming the file, the key and the allowed range, and exit code 2 (each case was an
OverflowError, a RecursionError or NaN written into JSON)."""

from __future__ import annotations

import pytest

from conftest import run_cli
from handmade import team_workbook

DEEP = "x = " + "[" * 5000 + "]" * 5000 + "\n"


def _one_error(r, *words):
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: ") and "Traceback" not in r.stderr
    for w in words:
        assert w in lines[0], lines[0]


@pytest.mark.parametrize("value", ["1e308", "1e-308"])
def test_config_drag_coefficient_out_of_range(tmp_path, value):
    cfg = tmp_path / "c.toml"
    cfg.write_text(f"[inputs]\ndrag_coefficient = {value}\n")
    _one_error(run_cli("solve", "--config", str(cfg)), "c.toml", "drag_coefficient",
               ">= 1e-09 and <= 100")


def test_config_integer_too_large_for_a_float(tmp_path):
    """TOML integers have no bound: 10**400 is no float (an OverflowError, exit 3, that the
    grader-file fuzzer found); it is out of the range like any too large number."""
    cfg = tmp_path / "c.toml"
    cfg.write_text("[inputs]\ndrag_coefficient = 1" + "0" * 400 + "\n")
    _one_error(run_cli("solve", "--config", str(cfg)), "c.toml", "drag_coefficient",
               "(huge)", ">= 1e-09 and <= 100")


def test_roster_drag_coefficient_out_of_range(tmp_path):
    key = team_workbook(tmp_path / "t01.xlsx")
    roster = tmp_path / "r.csv"
    roster.write_text("team,name,rest-mass,drag-coefficient,rocket_id\nt01,A,0.2,1e308,\n")
    secret = tmp_path / "secret"
    secret.write_text("course-secret-for-the-tests-0123456789")
    _one_error(run_cli("validate", str(key), "--roster", str(roster), "--secret-file",
                       str(secret)), "r.csv", "t01", "drag_coefficient", "<= 100")


def test_toml_nested_5000_deep(tmp_path):
    cfg = tmp_path / "deep.toml"
    cfg.write_text(DEEP)
    _one_error(run_cli("solve", "--config", str(cfg)), "deep.toml", "nested more than 32")
    key = team_workbook(tmp_path / "t01.xlsx")
    _one_error(run_cli("validate", str(key), "--weights", str(cfg)), "deep.toml",
               "nested more than 32")


@pytest.mark.parametrize("value", ["nan", "inf", "1e300", "-1"])
def test_weights_not_a_finite_weight(tmp_path, value):
    w = tmp_path / "w.toml"
    w.write_text(f"[weights]\nnumerical = {value}\n")
    key = team_workbook(tmp_path / "t01.xlsx")
    _one_error(run_cli("validate", str(key), "--weights", str(w), "--json"), "w.toml",
               "numerical", "from 0 to 1e+06")


def test_thrust_curve_out_of_range(tmp_path):
    eng = tmp_path / "m.eng"
    eng.write_text(";x\nD12 24 70 5-0 0.021 0.0426 Estes\n0.1 10\n0.5 1e308\n1.0 0\n")
    _one_error(run_cli("solve", "--motor", str(eng)), "m.eng:4", "thrust from 0 to 1e+07 N")
    eng.write_text(";x\nD12 24 70 5-0 0.021 0.0426 Estes\n0.1 10\n0.5 1e6\n10.0 0\n")
    _one_error(run_cli("solve", "--motor", str(eng)), "m.eng", "total_impulse_ns", "<= 1e+06")
