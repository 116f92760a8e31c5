"""The grade sheet: a rerun trusts only what rocketsheet wrote, one writer at a time, no row
lost, and `-o` into a folder that is not there yet."""

from __future__ import annotations

import csv
import hashlib
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from conftest import console_script, run_cli
from handmade import team_workbook
from rocketsheet.grading import ledger
from rocketsheet.grading.batch import CSV_FIELDS, settings_key
from rocketsheet.grading.report import Tolerances
from rocketsheet.grading.rubric import Rubric


def rows(path: Path) -> list[dict]:
    return list(csv.DictReader(path.open(newline="", encoding="utf-8")))


def forged_sheet(path: Path, victim: Path, as_named: str | None = None) -> None:
    """A grade sheet as a student would forge it: her file's sha256, the settings key of the
    default options (anyone can compute it) and "pass 100"."""
    digest = hashlib.sha256(victim.read_bytes()).hexdigest()
    key = settings_key("auto", Tolerances(), Rubric(), False)
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, CSV_FIELDS)
        w.writeheader()
        w.writerow({"file": as_named or str(victim), "sha256": digest, "programmer": "Mallory",
                    "verdict": "pass", "score": "100.0", "settings": key})


def test_a_grade_sheet_inside_the_graded_folder_is_never_an_earlier_run(tmp_path):
    cls = tmp_path / "class"
    cls.mkdir()
    empty = cls / "mallory.xlsx"
    empty.write_bytes(b"")                       # nothing handed in, a row of its own
    forged_sheet(cls / "grades.csv", empty, "mallory.xlsx")
    r = run_cli("grade", ".", "--no-copies", cwd=cls)
    assert r.returncode == 0, r.stderr
    got = rows(cls / "grades.csv")
    assert [(Path(x["file"]).name, x["verdict"], x["score"]) for x in got] == \
        [("mallory.xlsx", "error", "0.0")], got
    assert "already graded" not in r.stdout
    assert "lies inside a graded folder: not read as an earlier run" in r.stdout
    assert len([ln for ln in r.stdout.splitlines() if "grades.csv" in ln]) == 2  # + the total


def test_a_grade_sheet_rocketsheet_did_not_write_is_not_an_earlier_run(tmp_path):
    cls = tmp_path / "class"
    cls.mkdir()
    victim = cls / "mallory.xlsx"
    victim.write_bytes(b"")
    out = tmp_path / "grades.csv"
    forged_sheet(out, victim)
    r = run_cli("grade", str(cls), "-o", str(out), "--no-copies", cwd=tmp_path)
    assert r.returncode == 2 and "not a grade sheet rocketsheet wrote there" in r.stderr
    assert rows(out)[0]["verdict"] == "pass"                  # refused, left as it was
    r = run_cli("grade", str(cls), "-o", str(out), "--no-copies", "--regrade", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert [x["verdict"] for x in rows(out)] == ["error"]
    # what rocketsheet wrote is trusted: the rerun reuses the row
    r = run_cli("grade", str(cls), "-o", str(out), "--no-copies", cwd=tmp_path)
    assert "(1 already graded, skipped)" in r.stdout, r.stdout
    # ... until someone edits it
    out.write_text(out.read_text(encoding="utf-8").replace("error", "pass"), encoding="utf-8")
    r = run_cli("grade", str(cls), "-o", str(out), "--no-copies", cwd=tmp_path)
    assert r.returncode == 2 and rows(out)[0]["verdict"] == "pass"


def _class(folder: Path, n: int) -> list[Path]:
    folder.mkdir()
    return [team_workbook(folder / f"{folder.name}{i}.xlsx", programmer=f"{folder.name} {i}")
            for i in range(n)]


@pytest.mark.slow
def test_two_runs_on_one_grade_sheet_take_turns_and_keep_every_row(tmp_path):
    _class(tmp_path / "a", 6)
    _class(tmp_path / "b", 6)
    out = tmp_path / "grades.csv"
    cmd = [console_script(), "grade", "-o", str(out), "--no-copies", "--jobs", "1",
           "--parts", "numerical"]
    runs = [subprocess.Popen(cmd + [str(tmp_path / x)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True) for x in ("a", "b")]
    for p in runs:
        stdout, stderr = p.communicate(timeout=240)
        assert p.returncode == 0, stderr
        assert "graded 6 file(s)" in stdout, stdout
    names = sorted(Path(x["file"]).name for x in rows(out))
    assert names == sorted([f"a{i}.xlsx" for i in range(6)] + [f"b{i}.xlsx" for i in range(6)])


def test_the_second_run_waits_for_the_lock(tmp_path):
    cls = tmp_path / "class"
    cls.mkdir()
    (cls / "x.xlsx").write_bytes(b"")
    out = tmp_path / "grades.csv"
    lines: list[str] = []
    with ledger.Lock(out):
        p = subprocess.Popen([console_script(), "grade", str(cls), "-o", str(out),
                              "--no-copies"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
        reader = threading.Thread(target=lambda: lines.extend(p.stderr), daemon=True)
        reader.start()
        deadline = time.monotonic() + 120
        while not lines and time.monotonic() < deadline:
            time.sleep(0.05)
        assert lines and lines[0].startswith("waiting: another rocketsheet grade is writing")
        time.sleep(0.5)
        assert p.poll() is None and not out.exists()      # waiting, nothing written
    p.wait(timeout=120)
    reader.join(10)
    assert p.returncode == 0, lines
    assert [x["verdict"] for x in rows(out)] == ["error"]


def test_grade_makes_the_folder_of_its_output(tmp_path):
    cls = tmp_path / "class"
    cls.mkdir()
    (cls / "x.xlsx").write_bytes(b"")
    r = run_cli("grade", str(cls), "-o", "out/deeper/x.csv", "--no-copies", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert len(rows(tmp_path / "out" / "deeper" / "x.csv")) == 1


def test_state_folder_is_outside_the_graded_tree(tmp_path, monkeypatch):
    monkeypatch.delenv("ROCKETSHEET_STATE_DIR", raising=False)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    assert ledger.state_dir() == tmp_path / "state" / "rocketsheet"
    assert sys.platform != "linux" or ledger.inside(tmp_path, tmp_path / "a" / "b.csv")
    assert not ledger.inside(tmp_path / "a", tmp_path / "b.csv")
