"""`rocketsheet solve`, run as a user would, from a folder outside the repo."""

from __future__ import annotations

import json

from click.testing import CliRunner

from conftest import run_cli as run_process
from rocketsheet.cli import cli


class _Result:
    def __init__(self, r):
        self.returncode, self.stdout, self.stderr = r.exit_code, r.stdout, r.stderr


def run_cli(*args, cwd=None):
    """In-process (no interpreter start-up per call); test_solve_from_any_folder runs the
    installed script as a user would."""
    return _Result(CliRunner().invoke(cli, list(args)))


def test_solve_from_any_folder(tmp_path):
    r = run_process("solve", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "105.05" in r.stdout and "114.28" in r.stdout and "120.97" in r.stdout
    assert "100.35" in r.stdout and "97.67 ± 8.63" in r.stdout
    assert "discretisation error +0.0499 m" in r.stdout


def _methods(d, heading):
    return next(c["methods"] for c in d["columns"] if c["heading"] == heading)


def test_solve_json_two_burn_times(tmp_path):
    r = run_cli("solve", "--burn-time", "2.16", "--burn-time", "1.65", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    m216, m165 = _methods(d, "Bt 2.16 s"), _methods(d, "Bt 1.65 s")
    assert set(m216) == {"simplified", "numerical", "fehskens_malewicki", "web_numerical",
                         "converged", "converged_burning", "web_table2", "reference"}
    assert round(m216["simplified"]["apogee_m"], 2) == 95.77     # Table 2 method 1
    assert round(m216["numerical"]["apogee_m"], 3) == 108.998    # REFERENCE.md
    assert round(m165["numerical"]["apogee_m"], 3) == 114.283
    assert round(m165["fehskens_malewicki"]["coast_time_s"], 2) == 3.72
    assert m216["simplified"]["inputs"]["source"] == "figure22"
    assert m216["simplified"]["inputs"]["propellant_mass_kg"] == 0.025   # Figure 22's own


def test_solve_json_has_one_shape(tmp_path):
    """One burn time or several: the same keys at every level."""
    one = json.loads(run_cli("solve", "--json", "--thrust-cutoff", "before", cwd=tmp_path).stdout)
    two = json.loads(run_cli("solve", "--json", "--burn-time", "2.16", "--burn-time", "1.65",
                             cwd=tmp_path).stdout)
    curve = json.loads(run_cli("solve", "--json", "--motor", "Estes_D12", "--burn-time", "2.16",
                               "--burn-time", "1.65", cwd=tmp_path).stdout)
    assert set(one) == set(two) == set(curve) == {"scenario", "columns", "field_log", "motor",
                                                  "table2_notes"}
    assert one["motor"] is None and curve["motor"]["name"] == "D12"
    assert len(one["columns"]) == 1 and len(two["columns"]) == 2 == len(curve["columns"])
    for c in one["columns"] + two["columns"] + curve["columns"]:
        assert set(c) == {"heading", "burn_time_s", "methods", "motor_comparison"}
        assert (c["motor_comparison"] is None) == (c not in curve["columns"])
    # each column's constant-thrust comparison flies that column's burn time
    assert [c["motor_comparison"][0]["burn_time_s"] for c in curve["columns"]] == [2.16, 1.65]
    m = one["columns"][0]["methods"]
    assert set(m) == set(two["columns"][0]["methods"])
    for key in m:
        assert set(m[key]) == set(two["columns"][0]["methods"][key]), key
    assert round(m["numerical"]["apogee_m"], 3) == 109.582
    assert round(m["numerical"]["max_speed_mps"], 3) == 45.684
    assert abs(m["web_numerical"]["apogee_m"] - 100.347) < 0.01


def test_solve_preset_applies_to_every_method(tmp_path):
    """--preset figure26 gives every method Figure 26's inputs, so method 1 runs on mp = 0.021
    kg (93.82 m), not Figure 22's 0.025 kg (95.77 m, Table 2's 96): the report says so."""
    d = json.loads(run_cli("solve", "--preset", "figure26", "--json", cwd=tmp_path).stdout)
    m = d["columns"][0]["methods"]
    # the physical reference flies its motor's own curve (1.65 s), on the preset's rocket
    assert all(m[k]["inputs"]["burn_time_s"] == 2.16 for k in m if k != "reference")
    assert m["reference"]["inputs"]["burn_time_s"] == 1.65
    assert {m[k]["inputs"]["source"] for k in m} == {"figure26"}
    text = run_cli("solve", "--preset", "figure26", cwd=tmp_path).stdout
    assert "own figure" not in text.splitlines()[1]
    assert "Bt 2.16 s" in text.splitlines()[1]
    assert "method 1: figure26: Bt 2.16 s, I 17 N s, mo 0.246 kg, mp 0.021 kg" in text
    default = run_cli("solve", "--burn-time", "2.16", cwd=tmp_path).stdout
    assert "method 1: figure22 with --burn-time 2.16: Bt 2.16 s" in default
    assert "mp 0.025 kg" in default and "95.77" in default


def test_solve_bad_options_exit_2(tmp_path):
    for args, msg in [
        (("--dt", "0"), "Error: --dt = 0 s: it must be >= 0.0001 and <= 1"),
        (("--air-density", "0"), "Error: --air-density = 0 kg/m^3: it must be >= 1e-09 and "
                                 "<= 1000"),
        (("--drag-coefficient", "0"), "Error: --drag-coefficient = 0: it must be >= 1e-09 and "
                                      "<= 100"),
        (("--dt", "0.05", "--burn-time", "0.01"), "Error: --dt = 0.05 s is longer than "
                                                    "--burn-time = 0.01 s"),
        (("--burn-time", "-1"), "Error: --burn-time must be > 0 s, not -1"),
        (("--preset", "nope"), "Error: no scenario preset 'nope'"),
        (("--rest-mass", "3"), "Error: the rocket does not leave the pad"),
        (("--config", str(tmp_path / "missing.toml")), "Error: cannot read config"),
        (("--dt", "abc"), "Invalid value for '--dt'"),
    ]:
        r = run_cli("solve", *args, cwd=tmp_path)
        assert r.returncode == 2, (args, r.stdout, r.stderr)
        assert msg in r.stderr, (args, r.stderr)
        assert "Traceback" not in r.stderr
        assert sum(ln.startswith("Error:") for ln in r.stderr.splitlines()) == 1
