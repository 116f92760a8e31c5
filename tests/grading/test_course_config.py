"""A course whose assignment is a config file: --roster with --config reads the file at that
path (the path itself is not TOML), and a key built for that assignment is the team's own."""

from __future__ import annotations

import json

import pytest

from conftest import run_cli
from course_files import SECRET, roster_text

pytestmark = pytest.mark.slow

# Figure 22's propellant mass (0.025 kg), not the default assignment's, so that a key built
# without the config differs from the assignment in exactly that input.
CONFIG = 'engine = "d12-5_paper"\nrocket = "skytrax"\npayload = "altimeter_two"\n' \
         '[inputs]\npropellant_mass_kg = 0.025\n'


def test_validate_with_roster_and_config(tmp_path):
    (tmp_path / "r.csv").write_text(roster_text(1))      # t01 is the team both keys are for
    (tmp_path / "s").write_bytes(SECRET)
    (tmp_path / "c.toml").write_text(CONFIG)
    course = ("--roster", str(tmp_path / "r.csv"), "--secret-file", str(tmp_path / "s"))
    p = run_cli("build", *course, "--config", str(tmp_path / "c.toml"), "--key",
                "--outdir", str(tmp_path / "cfg"))
    assert p.returncode == 0, p.stderr
    p = run_cli("build", *course, "--key", "--outdir", str(tmp_path / "plain"))
    assert p.returncode == 0, p.stderr

    own = run_cli("validate", *course, "--config", str(tmp_path / "c.toml"), "--json",
                  str(tmp_path / "cfg" / "keys" / "t01.xlsx"))
    assert own.returncode == 0, own.stderr
    rep = json.loads(own.stdout)
    assert rep["passed"] and rep["score"] == 100.0

    other = run_cli("validate", *course, "--config", str(tmp_path / "c.toml"),
                    str(tmp_path / "plain" / "keys" / "t01.xlsx"))
    assert other.returncode == 1, other.stderr
    assert "1 input(s) changed" in other.stdout
