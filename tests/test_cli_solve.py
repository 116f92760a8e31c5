"""`rocketsheet solve`, run as a user would, from a folder outside the repo."""

from __future__ import annotations

import json

from conftest import run_cli


def test_solve_from_any_folder(tmp_path):
    r = run_cli("solve", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "105.05" in r.stdout and "114.28" in r.stdout and "120.97" in r.stdout
    assert "100.35" in r.stdout and "97.67 ± 8.63" in r.stdout
    assert "discretisation error +0.0499 m" in r.stdout


def test_solve_json_two_burn_times(tmp_path):
    r = run_cli("solve", "--burn-time", "2.16", "--burn-time", "1.65", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert set(d) >= {"simplified", "numerical", "fehskens_malewicki", "web_numerical",
                      "converged"}
    assert round(d["simplified"]["2.16"]["apogee_m"], 2) == 95.77     # Table 2 method 1
    assert round(d["numerical"]["2.16"]["apogee_m"], 3) == 108.998    # REFERENCE.md
    assert round(d["numerical"]["1.65"]["apogee_m"], 3) == 114.283
    assert round(d["fehskens_malewicki"]["1.65"]["coast_time_s"], 2) == 3.72


def test_solve_json_single(tmp_path):
    d = json.loads(run_cli("solve", "--json", "--thrust-cutoff", "before", cwd=tmp_path).stdout)
    assert round(d["numerical"]["apogee_m"], 3) == 109.582
    assert round(d["numerical"]["max_speed_mps"], 3) == 45.684
    assert abs(d["web_numerical"]["apogee_m"] - 100.347) < 0.01


def test_solve_preset_applies_to_every_method(tmp_path):
    d = json.loads(run_cli("solve", "--preset", "figure26", "--json", cwd=tmp_path).stdout)
    assert all(d[k]["burn_time_s"] == 2.16 for k in ("simplified", "numerical", "web_numerical"))


def test_solve_bad_options_exit_2(tmp_path):
    for args, msg in [
        (("--dt", "0"), "Error: dt_s = 0 s: it must be > 0"),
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
