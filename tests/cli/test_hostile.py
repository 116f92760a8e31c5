"""Untrusted submissions: hostile, broken and huge files, each with a clear one-line error,
a documented exit code, bounded time and memory, and no other file read."""

from __future__ import annotations

import csv
import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import hostile
from conftest import run_cli
from handmade import team_workbook

#: Bounds for one case, well under grade's default per-file limit of 60 s.
TIME_BOUND_S = 20
MEMORY_BOUND_KB = 1_000_000

def measured(*args, timeout_s: float = 120) -> dict:
    """Run the CLI in a process of its own (conftest.run_cli); its exit code, output, wall
    time and peak memory (os.wait4's rusage: that process and the workers it waited for)."""
    p = run_cli(*args, timeout=timeout_s)
    return {"rc": p.returncode, "out": p.stdout, "err": p.stderr, "seconds": p.seconds,
            "maxrss_kb": p.maxrss_kb}


def _assert_one_line_error(r, words):
    assert r["rc"] == 2, r
    assert "Traceback" not in r["err"]
    lines = r["err"].strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: "), r["err"]
    assert words in lines[0], lines[0]


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(hostile.ALL))
def test_hostile_file_one_line_error_bounded(tmp_path, name):
    maker, code, words = hostile.ALL[name]
    path = maker(tmp_path)
    r = measured("validate", str(path))
    _assert_one_line_error(r, words)
    assert r["rc"] == code
    assert r["seconds"] < TIME_BOUND_S, r["seconds"]
    assert r["maxrss_kb"] < MEMORY_BOUND_KB, r["maxrss_kb"]


def test_zip_bomb_rejected_before_any_entry_is_expanded(tmp_path, monkeypatch):
    """Refused from the zip's directory alone: not one byte of an entry is decompressed."""
    import zipfile
    path = hostile.zip_bomb(tmp_path)
    from rocketsheet.errors import UnreadableWorkbook
    from rocketsheet.xlsx.reader import read_workbook
    opened = []
    real_open = zipfile.ZipFile.open
    monkeypatch.setattr(zipfile.ZipFile, "open",
                        lambda self, name, *a, **k: opened.append(name) or
                        real_open(self, name, *a, **k))
    with pytest.raises(UnreadableWorkbook, match="zip bomb"):
        read_workbook(path)
    assert opened == []


def test_directory_and_missing_path(tmp_path):
    r = measured("validate", str(tmp_path))
    _assert_one_line_error(r, "is a directory; give a .xlsx file")
    r = measured("validate", str(tmp_path / "missing.xlsx"))
    _assert_one_line_error(r, "missing.xlsx: no such file")


_AUDIT = r"""
import os, sys
target = sys.argv[1]
opened = []
def hook(event, args):
    # validate checks the file in a forked worker, which inherits this hook: it reports each
    # open on file descriptor 2 (shared by both processes), not only in a list of its own.
    if event == "open" and args and isinstance(args[0], (str, bytes)) and "alice" in str(args[0]):
        opened.append(str(args[0]))
        os.write(2, ("OPENED-IN-PID %d %s\n" % (os.getpid(), args[0])).encode())
sys.addaudithook(hook)
from rocketsheet.cli import cli
try:
    cli.main(["validate", sys.argv[2], "--json"], standalone_mode=False)
except SystemExit:
    pass
print("OPENED", opened)
"""


@pytest.mark.slow
@pytest.mark.parametrize("engine", ["auto", "fast"])
def test_external_reference_is_reported_never_opened(tmp_path, engine):
    sub, target = hostile.external_reference(tmp_path)
    atime = target.stat().st_atime_ns
    os.utime(target, ns=(atime - 10**12, target.stat().st_mtime_ns))  # atime in the past
    before = target.stat().st_atime_ns
    out = subprocess.run([sys.executable, "-c", _AUDIT, str(target), str(sub)],
                         capture_output=True, text=True, timeout=120)
    assert out.stdout.strip().splitlines()[-1] == "OPENED []", out.stdout + out.stderr
    assert "OPENED-IN-PID" not in out.stderr, out.stderr
    report = json.loads(out.stdout[:out.stdout.rindex("OPENED")])
    assert "12345.678" not in out.stdout
    ext = [c for c in report["checks"] if c["name"] == "external reference"]
    assert ext and ext[0]["cell"] == "E3" and not ext[0]["passed"]
    assert "[alice.xlsx]Numerical" in ext[0]["message"] and "not opened" in ext[0]["message"]
    assert target.stat().st_atime_ns == before


def test_formulas_engine_refuses_external_references(tmp_path):
    sub, _ = hostile.external_reference(tmp_path)
    r = measured("validate", str(sub), "--engine", "formulas")
    _assert_one_line_error(r, "external references, which the formulas engine would follow")


@pytest.mark.slow
def test_xlsm_is_graded_and_macros_never_run(tmp_path):
    r = measured("validate", str(hostile.xlsm(tmp_path)), "--parts", "numerical")
    assert r["rc"] == 0, r
    assert "note: the file contains macros (VBA); they were not run" in r["out"]


@pytest.mark.slow
@pytest.mark.libreoffice
def test_ods_is_read_after_conversion_when_asked(soffice, tmp_path):
    from rocketsheet.xlsx.libreoffice import convert
    ods = convert(team_workbook(tmp_path / "team.xlsx"), tmp_path, "ods")
    r = measured("validate", str(ods))
    _assert_one_line_error(r, "--convert-ods")
    r = measured("validate", str(ods), "--convert-ods", "--parts", "numerical")
    assert r["rc"] == 0, r
    assert "converted from .ods with LibreOffice" in r["out"]


@pytest.fixture(scope="module")
def chain_file(tmp_path_factory):
    """hostile.chain's 100 000-cell chain, written once for this module (~2 s); read only."""
    return hostile.chain(tmp_path_factory.mktemp("chain"))


@pytest.mark.slow
def test_pathological_workbooks_finish_within_bounds(tmp_path, chain_file):
    for path, check in [(hostile.whole_sheet_range(tmp_path), None),
                        (chain_file, None)]:
        r = measured("validate", str(path), "--json")
        assert r["rc"] == 1, r       # evaluated; it is just not a rocket workbook
        assert r["seconds"] < TIME_BOUND_S and r["maxrss_kb"] < MEMORY_BOUND_KB, r
    from rocketsheet.engine.core import evaluate
    from rocketsheet.xlsx.reader import read_workbook
    ev = evaluate(read_workbook(tmp_path / "wholesheet.xlsx"))
    assert ev.get("Sum", 1, 1) == 55.0
    ev = evaluate(read_workbook(chain_file))
    assert ev.get("Chain", 100_000, 1) == 100_000.0


@pytest.mark.slow
def test_grade_limits_time_and_memory(tmp_path, chain_file):
    slow = hostile.distinct_formulas(tmp_path)
    chain = chain_file
    out = tmp_path / "g.csv"
    r = run_cli("grade", str(slow), "-o", str(out), "--timeout", "1")
    assert r.returncode == 0, r.stderr
    row = next(csv.DictReader(out.open()))
    assert row["verdict"] == "timed out" and row["error"] == "timed out after 1 s"
    r = run_cli("grade", str(chain), "-o", str(out), "--memory-mb", "64", "--regrade")
    row = next(x for x in csv.DictReader(out.open()) if x["file"] == str(chain))
    assert row["verdict"] == "too large" and "too large" in row["error"], row


def _digests(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in folder.iterdir()
            if p.is_file()}


@pytest.mark.slow
def test_batch_of_good_and_hostile_files_survives_a_kill(tmp_path):
    """12 good workbooks (every third with a mistake) and 10 hostile files: killed after its
    sixth row, the grade sheet is a valid CSV; the rerun grades only the rest, keeps each row
    once and in order, one error each for the hostile files; the inputs are untouched."""
    subs = tmp_path / "subs"
    subs.mkdir()
    for i in range(12):
        team_workbook(subs / f"good{i:02d}.xlsx", programmer=f"Team {i}",
                      **({"mistakes": ["feet"]} if i % 3 == 1 else {}))
    names = ["empty", "truncated", "pdf", "csv", "xls", "encrypted", "zipbomb", "laughs",
             "deep", "circular"]
    for name in names:
        d = tmp_path / f"h_{name}"
        d.mkdir()
        p = hostile.make(name, d)
        p.rename(subs / f"zz_{name}{p.suffix}")
    before = _digests(subs)
    out = tmp_path / "grades.csv"
    w = tmp_path / "numerical.toml"         # the good workbooks hold the numerical part
    w.write_text("[parts]\nnumerical = true\n")
    exe = Path(sys.executable).parent / "rocketsheet"
    proc = subprocess.Popen([str(exe), "grade", str(subs), "-o", str(out), "--jobs", "1",
                             "--weights", str(w)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if out.exists() and len(list(csv.DictReader(out.open()))) >= 6:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partial = list(csv.DictReader(out.open()))          # still a valid CSV
    assert 6 <= len(partial) < 22
    r = run_cli("grade", str(subs), "-o", str(out), "--weights", str(w))
    assert r.returncode == 0, r.stderr
    assert f"({len(partial)} already graded, skipped)" in r.stdout
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 22
    assert [Path(x["file"]).name for x in rows] == sorted(before)
    good = [x for x in rows if Path(x["file"]).name.startswith("good")]
    for i, x in enumerate(good):
        assert x["verdict"] == ("fail" if i % 3 == 1 else "pass"), x
        assert x["programmer"] == f"Team {i}"
    bad = [x for x in rows if Path(x["file"]).name.startswith("zz_")]
    assert all(x["verdict"] in ("error", "too large") and x["error"] for x in bad)
    assert len({x["error"] for x in bad}) == 10           # each its own error
    assert _digests(subs) == before                       # inputs untouched
    r = run_cli("grade", str(subs), "-o", str(out), "--regrade", "--jobs", "2", "--weights",
                str(w))
    assert "already graded" not in r.stdout and len(list(csv.DictReader(out.open()))) == 22
