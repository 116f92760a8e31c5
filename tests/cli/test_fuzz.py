"""Fuzzing, seeded and time-boxed: `validate` and `calc` on generated formulas, and the CLI on
generated grader-side files, each either finishing within its bound or refused with one
`Error:` line and exit code 2, never a traceback or an internal error (exit code 3).

The time box of each test is ROCKETSHEET_FUZZ_SECONDS (a few seconds by default, for CI); its
seed ROCKETSHEET_FUZZ_SEED. Outside CI, run each for 20 minutes or more:

    ROCKETSHEET_FUZZ_SECONDS=1200 ROCKETSHEET_FUZZ_SEED=7 \
        pytest tests/cli/test_fuzz.py -n 0 -k formulas

Every failing input is kept under the test's tmp_path and named in the assertion."""

from __future__ import annotations

import json
import os
import random
import subprocess
import time
from pathlib import Path

import pytest

import fuzzing
from conftest import run_cli
from handmade import team_workbook

SECONDS = float(os.environ.get("ROCKETSHEET_FUZZ_SECONDS", "4"))
SEED = int(os.environ.get("ROCKETSHEET_FUZZ_SEED", "23"))
#: The bound a generated case must finish within (the CLI's own limit is set to it).
BOUND_S = 15


def _run(*args):
    """run_cli, or None when the command gave no answer within its bound and a minute."""
    try:
        return run_cli(*args, timeout=BOUND_S + 60)
    except subprocess.TimeoutExpired:
        return None


def _problem(r, allowed=(0, 1, 2)) -> str | None:
    """What is wrong with one CLI run, or None."""
    if r is None:
        return f"no answer within {BOUND_S + 60} s"
    if "Traceback" in r.stderr or "Traceback" in r.stdout:
        return "a traceback"
    if r.returncode not in allowed:
        return f"exit code {r.returncode}: {r.stderr.strip()[:300]}"
    if r.returncode == 2:
        lines = r.stderr.strip().splitlines()
        errors = [ln for ln in lines if ln.startswith("Error: ")]
        if len(errors) != 1:
            return f"not one Error: line: {r.stderr.strip()[:300]}"
        if "timed out" in errors[0] or "internal error" in errors[0]:
            return errors[0][:300]
    if r.seconds > BOUND_S + 5:
        return f"took {r.seconds:.1f} s"
    return None


def _loop(tmp_path: Path, name: str, one):
    """Run ``one(rnd, folder) -> [(what, problem)]`` until the time box is over (at least
    once); every problem found, with the folder of its input."""
    rnd = random.Random(f"{SEED}-{name}")
    found, i = [], 0
    stop = time.monotonic() + SECONDS
    while i == 0 or time.monotonic() < stop:
        folder = tmp_path / f"{name}{i:05d}"
        folder.mkdir()
        for what, problem in one(rnd, folder):
            if problem:
                found.append(f"{folder}: {what}: {problem}")
        i += 1
    return i, found


@pytest.mark.slow
def test_fuzz_formulas_validate_and_calc(tmp_path):
    def one(rnd, folder):
        path = folder / "f.xlsx"
        texts = fuzzing.formula_workbook(path, rnd)
        (folder / "formulas.txt").write_text("\n".join(texts) + "\n")
        out = []
        for cmd in (["calc", str(path), "--json"], ["validate", str(path), "--json"]):
            r = _run(*cmd, "--timeout", str(BOUND_S))
            out.append((cmd[0], _problem(r, (0, 2) if cmd[0] == "calc" else (0, 1, 2))))
        return out
    n, found = _loop(tmp_path, "formulas", one)
    assert not found, f"{len(found)} of {n} workbooks:\n" + "\n".join(found[:20])


def _not_json(constant):
    raise ValueError(constant)


@pytest.fixture(scope="module")
def key_workbook(tmp_path_factory):
    return team_workbook(tmp_path_factory.mktemp("fuzzkey") / "t01.xlsx")


def _write(path: Path, content) -> Path:
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


@pytest.mark.slow
def test_fuzz_grader_files(tmp_path, key_workbook):
    secret = _write(tmp_path / "secret", "course-secret-for-the-fuzzer-0123456789")

    def one(rnd, folder):
        kind = rnd.choice(["config", "weights", "roster", "eng"])
        if kind == "config":
            f = _write(folder / "c.toml", fuzzing.config_text(rnd))
            cmd = [rnd.choice(["solve", "build"]), "--config", str(f)]
            if cmd[0] == "build":
                cmd += ["-o", str(folder / "k.xlsx")]
        elif kind == "weights":
            f = _write(folder / "w.toml", fuzzing.weights_text(rnd))
            cmd = ["validate", str(key_workbook), "--json", "--weights", str(f)]
        elif kind == "roster":
            f = _write(folder / "r.csv", fuzzing.roster_text(rnd))
            cmd = ["validate", str(key_workbook), "--json", "--roster", str(f),
                   "--secret-file", str(secret)]
        else:
            f = _write(folder / "m.eng", fuzzing.eng_text(rnd))
            cmd = [rnd.choice(["solve", "flights"]), "--motor", str(f)]
        r = _run(*cmd)
        problem = _problem(r)
        if problem is None and "--json" in cmd and r.returncode in (0, 1):
            try:
                json.loads(r.stdout, parse_constant=_not_json)
            except ValueError:
                problem = "its output is not strict JSON (NaN or Infinity)"
        return [(f"{kind}: {cmd[0]}", problem)]
    n, found = _loop(tmp_path, "files", one)
    assert not found, f"{len(found)} of {n} files:\n" + "\n".join(found[:20])
