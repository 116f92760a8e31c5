"""The README's recipes, taken from the README as written and run: the install line, Gradescope's
setup.sh and run_autograder (in a fake /autograder tree, with and without a roster, apt-get a
stub on PATH), and the Moodle gradebook command.

Only paths are substituted (/autograder and /opt/rs into a temporary folder). pip is told by
its environment (PIP_NO_DEPS) to install the package alone; the dependencies come from the
test's own environment (PYTHONPATH). The build backend (setuptools and wheel, in pip's
isolated build environment) comes from the package index, as in a user's own install.
"""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from conftest import console_script, copy_into, run_cli
from course_files import SECRET, roster_text

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text(encoding="utf-8")


def block(label: str) -> str:
    """The code block that follows ``label`` in the README."""
    m = re.search(re.escape(label) + r"\s*\n\s*```[a-z]*\n(.*?)```", README, re.S)
    assert m, f"no code block after {label!r} in the README"
    return m.group(1)


def source_copy(dest: Path) -> Path:
    """What an instructor zips as the rocketsheet source (no venv, no tests)."""
    dest.mkdir(parents=True)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(REPO / name, dest / name)
    for name in ("rocketsheet", "templates"):
        shutil.copytree(REPO / name, dest / name,
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    return dest


def offline_env(tmp: Path) -> dict:
    env = dict(os.environ, PIP_NO_DEPS="1", PIP_DISABLE_PIP_VERSION_CHECK="1",
               PYTHONPATH=sysconfig.get_paths()["purelib"])
    stubs = tmp / "stubs"
    stubs.mkdir(exist_ok=True)
    apt = stubs / "apt-get"
    apt.write_text(f'#!/bin/sh\necho "$@" >> {tmp / "apt-get.log"}\n')
    apt.chmod(0o755)
    env["PATH"] = f"{stubs}{os.pathsep}{env['PATH']}"
    return env


#: On demand: a fresh venv and a non-editable ``pip install`` of a bare source copy is what
#: setup.sh does below in the default run (and .ci/run itself on the repository); this line's
#: own build command is held by tests/sheets/test_builder.py.
@pytest.mark.slow
@pytest.mark.on_demand
def test_the_install_recipe(tmp_path):
    line = re.search(r"Install and build the default workbook.*?\n\n\s+(python3 -m venv [^\n]*)\n",
                     README, re.S).group(1)
    src = source_copy(tmp_path / "rocketsheet")
    r = subprocess.run(["bash", "-c", line], cwd=src, env=offline_env(tmp_path),
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert (src / "output" / "rocketsheet.xlsx").stat().st_size > 10_000


@pytest.fixture(scope="module")
def autograder(tmp_path_factory):
    """A fake /autograder tree after the README's setup.sh ran in it."""
    if shutil.which("python3.11") is None:
        pytest.skip("python3.11 (what setup.sh installs on Ubuntu 22.04) is not here")
    tmp = tmp_path_factory.mktemp("gradescope")
    root, opt = tmp / "autograder", tmp / "opt-rs"

    def script(label: str, name: str) -> Path:
        text = block(label).replace("/autograder", str(root)).replace("/opt/rs", str(opt))
        p = tmp / name
        p.write_text(text)
        p.chmod(0o755)
        return p
    setup, run = script("`setup.sh`:", "setup.sh"), script("`run_autograder`:", "run_autograder")
    src = source_copy(root / "source" / "rocketsheet")
    env = offline_env(tmp)
    r = subprocess.run([str(setup)], env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "install -y python3.11 python3.11-venv" in (tmp / "apt-get.log").read_text()
    return {"root": root, "run": run, "env": env, "source": src.parent, "tmp": tmp}


def _run_autograder(ag) -> dict:
    results = ag["root"] / "results" / "results.json"
    if results.exists():
        results.unlink()
    r = subprocess.run([str(ag["run"])], env=ag["env"], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(results.read_text())


@pytest.mark.slow
def test_gradescope_without_a_roster_as_written(autograder, paper_key_file):
    sub = autograder["root"] / "submission"
    sub.mkdir(parents=True, exist_ok=True)
    copy_into(paper_key_file, sub, "rocket.xlsx")       # what `rocketsheet build` writes
    results = _run_autograder(autograder)
    # an answer key passes every check: 100 of 100, each rubric part a passed test
    assert results["score"] == 100.0, results["output"]
    assert results["tests"] and all(t["status"] == "passed" for t in results["tests"])
    assert "Submitted by team" not in results["output"]


@pytest.mark.slow
def test_gradescope_with_a_roster_as_written(autograder):
    """The submitter (sid 2002, team t02's) uploads t02's key, then t01's key."""
    src, root, tmp = autograder["source"], autograder["root"], autograder["tmp"]
    (src / "teams.csv").write_text(
        roster_text(2).replace("rocket_id\n", "rocket_id,student_ids\n", 1)
        .replace("W1\n", "W1,1001\n").replace("W2\n", "W2,2002\n"))
    (src / "secret").write_bytes(SECRET)
    built = run_cli("build", "--roster", str(src / "teams.csv"), "--secret-file",
                    str(src / "secret"), "--outdir", str(tmp / "built"), "--key")
    assert built.returncode == 0, built.stderr
    sub = root / "submission"
    if sub.exists():
        shutil.rmtree(sub)
    sub.mkdir(parents=True)
    (root / "submission_metadata.json").write_text(json.dumps(
        {"users": [{"email": "b@example.org", "id": 7, "name": "B", "sid": "2002"}]}))
    shutil.copy(tmp / "built" / "keys" / "t02.xlsx", sub / "rocket.xlsx")
    results = _run_autograder(autograder)
    assert results["score"] == 100.0 and "Submitted by team t02." in results["output"]
    (sub / "rocket.xlsx").unlink()
    shutil.copy(tmp / "built" / "keys" / "t01.xlsx", sub / "t02.xlsx")   # another team's
    results = _run_autograder(autograder)
    assert results["score"] == 0.0 and "held for review" in results["output"]


def test_the_moodle_recipe(tmp_path):
    cmd = block("The recipe, run by `tests/cli/test_readme_recipes.py`:").strip()
    (tmp_path / "submissions").mkdir()
    (tmp_path / "submissions" / "Jane Smith_4567_assignsubmission_file_rocket.xlsx"
     ).write_bytes(b"")
    env = dict(os.environ, PATH=f"{Path(console_script()).parent}{os.pathsep}"
                                f"{os.environ['PATH']}")
    r = subprocess.run(["bash", "-c", cmd], cwd=tmp_path, env=env, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader((tmp_path / "moodle-grades.csv").open(encoding="utf-8")))
    assert [(x["Identifier"], x["Grade"]) for x in rows] == [("Participant 4567", "0.00")]
    assert sys.version_info >= (3, 11)          # what pyproject.toml asks for
