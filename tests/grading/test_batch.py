"""Class-scale grading of a hostile class folder: graded
with `--timeout 60 --memory-mb 300` gets exactly one row per file, no formula in the CSV, no
control character on the terminal, and workers that die with their parent.

The corpus is built and graded once per module (about 6 s on an idle machine: one file goes
through the formulas engine, and took over 10 s on a loaded one, hence the loose time limit:
no file of this corpus is meant to time out; test_validate_limits_and_internal_errors checks
the limit itself); the tests marked slow read that run or start the CLI again."""

from __future__ import annotations

import csv
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from batchcorpus import DYING, HUGE_NAME_CHARS, SKIPPED, make_corpus
from handmade import team_workbook
from rocketsheet.xlsx import safetext

#: Runs the CLI with rocketsheet.grading.validate (the one validator every path calls: grade,
#: validate, the course checks) wrapped so that some files make the worker
#: die (os._exit, SIGKILL, a segfault), raise inside our code, or hang. The worker is forked
#: from this process, so it inherits the wrapper; nothing in rocketsheet knows about it.
DRIVER = r"""
import ctypes, os, signal, sys, time
import rocketsheet.grading as V
real = V.validate
def wrapped(path, *args, **kw):
    name = os.path.basename(str(path))
    if name.startswith("die_exit"):
        os._exit(7)
    if name.startswith("die_kill"):
        os.kill(os.getpid(), signal.SIGKILL)
    if name.startswith("die_segv"):
        ctypes.string_at(0)
    if name.startswith("bug"):
        raise ZeroDivisionError("injected by the test")
    if name.startswith("sleep"):
        time.sleep(120)
    if name.startswith("hog"):
        hog = bytearray(600 * 2**20)
        time.sleep(120)
    return real(path, *args, **kw)
V.validate = wrapped
from rocketsheet.cli import main
sys.argv = ["rocketsheet"] + sys.argv[1:]
main()
"""

#: A control character, an escape sequence's introducer, a line or paragraph separator.
CONTROL = re.compile(r"[\x00-\x09\x0b-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e]")
NUMBER = re.compile(r"-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def driver(*args, timeout=120, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", DRIVER, *args], capture_output=True,
                          timeout=timeout, **kw)


def popen_driver(*args) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", DRIVER, *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)


def assert_terminal_safe(data: bytes) -> str:
    text = data.decode("utf-8")
    assert not CONTROL.search(text), repr(CONTROL.search(text))
    return text


def raw_fields(path: Path) -> list[list[str]]:
    with open(path, newline="", encoding="utf-8") as f:
        csv.field_size_limit(safetext.CSV_FIELD_SIZE_LIMIT)
        return list(csv.reader(f))


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    """The corpus graded once (the tests below read the result)."""
    root = tmp_path_factory.mktemp("batch")
    subs = root / "subs"
    expect = make_corpus(subs)
    out = root / "grades.csv"
    # the corpus's team workbooks hold the Numerical method only: grade that part; copies
    # (every good file here is one team's workbook) are test_course's subject
    r = driver("grade", str(subs), "-o", str(out), "--timeout", "60", "--memory-mb", "300",
               "--jobs", "2", "--parts", "numerical", "--no-copies")
    return {"root": root, "subs": subs, "expect": expect, "out": out, "run": r}


@pytest.mark.slow
def test_every_file_gets_exactly_one_row(graded):
    r, subs = graded["run"], graded["subs"]
    rows = list(csv.DictReader(graded["out"].open(newline="", encoding="utf-8")))
    names = [os.path.relpath(Path(row["file"].lstrip("'")), subs) for row in rows]
    # CSV fields never hold control characters: the file names with ESC and newlines come
    # back with spaces in their place. Map them back for the comparison.
    want = {safetext.csv_field(n).lstrip("'"): v for n, v in graded["expect"].items()}
    assert sorted(names) == sorted(want), (names, r.stderr.decode())
    for name, row in zip(names, rows):
        if want[name] != "any":
            assert row["verdict"] == want[name], (name, row)
        assert row["score"] == f"{float(row['score']):.1f}", row        # one format
    by = dict(zip(names, rows))
    for name in DYING:
        assert "stopped without a result" in by[name]["error"], by[name]
    assert "exit code 7" in by["die_exit.xlsx"]["error"]
    assert "SIGKILL" in by["die_kill.xlsx"]["error"]
    assert "SIGSEGV" in by["die_segv.xlsx"]["error"]
    assert by["bug.xlsx"]["error"].startswith("internal error while checking bug.xlsx: "
                                              "ZeroDivisionError: injected by the test")
    assert "symbolic link (to name_formula.xlsx); links are not followed" in \
        by["link_to_classmate.xlsx"]["error"]
    assert by["link_to_classmate.xlsx"]["programmer"] == ""        # never graded as =1+1's
    assert "symbolic link (to pipe.xlsx)" in by["link_to_fifo.xlsx"]["error"]
    assert "is a FIFO (named pipe), not a workbook file" in by["pipe.xlsx"]["error"]
    assert "cannot be read as a workbook" in by["quadratic.xlsx"]["error"]
    assert by["sub/deeper/team_deep.xlsx"]["programmer"] == "Deep"
    assert r.returncode == 3, r.stderr          # a file met an internal error


@pytest.mark.slow
def test_no_csv_field_is_a_formula(graded):
    fields = [f for row in raw_fields(graded["out"]) for f in row]
    bad = [f for f in fields if f.startswith(safetext.FORMULA_START) and not NUMBER.fullmatch(f)]
    assert not bad, bad
    assert not [f for f in fields if CONTROL.search(f)]
    rows = {Path(r["file"]).name: r for r in csv.DictReader(graded["out"].open())}
    assert rows["name_formula.xlsx"]["programmer"] == "'=1+1"
    assert rows["name_tab.xlsx"]["programmer"] == "'=1+1"        # trimmed, then quoted
    assert rows["name_cr.xlsx"]["programmer"] == "'=1+1"
    assert rows["name_plus.xlsx"]["programmer"] == "'+1+1"
    assert rows["name_minus.xlsx"]["programmer"] == "'-1+1"
    assert rows["name_at.xlsx"]["programmer"] == "'@SUM(1+1)"
    assert rows["name_hyperlink.xlsx"]["programmer"].startswith("'=HYPERLINK(")
    assert rows["=HYPERLINK(1).xlsx"]["error"].startswith("'=HYPERLINK(1).xlsx is a PDF")
    assert rows["-2+3.xlsx"]["error"].startswith("'-2+3.xlsx is an empty file")
    # computed with CHAR(27) escapes and a CHAR(10) newline by the formulas engine
    assert rows["indirect.xlsx"]["programmer"] == "'=1+1 x.xlsx: PASS, 105 of 105 checks passed"
    huge = rows["name_huge.xlsx"]["programmer"]
    assert len(huge) == 200 and huge.endswith("…")


@pytest.mark.slow
def test_no_control_character_reaches_the_terminal(graded):
    r = graded["run"]
    out = assert_terminal_safe(r.stdout)
    err = assert_terminal_safe(r.stderr)
    lines = out.strip().splitlines()
    assert len(lines) == 2, out                 # the summary and the skipped-files line
    assert lines[1] == ("skipped 3 file(s) that are not spreadsheets (1 .json, 1 .pdf, "
                        "1 .png); name a file to grade it anyway")
    assert err.strip().splitlines() == [
        "Error: internal error (a bug in rocketsheet) while checking 1 file(s): "
        f"{graded['subs'] / 'bug.xlsx'}; see the error column of {graded['out']}"]
    assert "PASS" not in out


@pytest.mark.slow
def test_rerun_reuses_rows_and_other_settings_regrade(graded):
    """The 1 MB name does not break reading the CSV back: a rerun skips what was graded;
    a rerun of a sub-folder with another tolerance grades its files again and keeps the
    others' rows."""
    subs, out = graded["subs"], graded["out"]
    before = list(csv.DictReader(out.open()))
    kept = [r for r in before if r["sha256"] and r["verdict"] in ("pass", "fail", "error")
            and not r["error"].startswith("the worker checking")]
    r = driver("grade", str(subs), "-o", str(out), "--timeout", "60", "--jobs", "2",
               "--parts", "numerical", "--no-copies")
    assert f"({len(kept)} already graded, skipped)" in r.stdout.decode(), r.stdout
    assert len(list(csv.DictReader(out.open()))) == len(before)
    r = driver("grade", str(subs / "sub"), "-o", str(out), "--rel-tol", "1e-5", "--parts",
               "numerical", "--no-copies")
    assert r.returncode == 0 and b"already graded" not in r.stdout, r.stdout
    assert f"kept {len(before) - 2} row(s) of earlier runs".encode() in r.stdout, r.stdout
    rows = list(csv.DictReader(out.open()))     # no row lost: the other files' rows stay
    assert len(rows) == len(before)
    new = [x for x in rows if subs / "sub" in Path(x["file"]).parents]
    assert len(new) == 2 and {x["settings"] for x in new} != {before[0]["settings"]}


@pytest.mark.slow
def test_skipped_files_are_graded_when_named(graded):
    subs = graded["subs"]
    out = graded["root"] / "named.csv"
    r = driver("grade", *(str(subs / s) for s in SKIPPED), "-o", str(out))
    rows = list(csv.DictReader(out.open()))
    assert [r["verdict"] for r in rows] == ["error"] * 3, r.stderr
    assert "is a PDF document" in rows[1]["error"]


def _workers_of(pid: int) -> list[int]:
    """Children of ``pid`` that lead their own process group: its workers (a short-lived
    helper process a library may start at import time does not count)."""
    kids = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid and int(fields[2]) == int(d):
                kids.append(int(d))
    return kids


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux")
def test_killing_the_parent_kills_its_workers(tmp_path):
    """One parent is SIGKILLed (nothing of ours runs: PR_SET_PDEATHSIG), the other SIGTERMed
    (it unwinds, kills its workers' process groups and exits 143); both at once, to keep the
    test short. Two seconds later no worker of either is alive."""
    parents = {}
    for sig in (signal.SIGKILL, signal.SIGTERM):
        folder = tmp_path / sig.name
        folder.mkdir()
        for name in ("sleep1.xlsx", "sleep2.xlsx", "sleep3.xlsx"):
            team_workbook(folder / name)
        parents[sig] = popen_driver("grade", str(folder), "-o", str(folder / "g.csv"),
                                    "--jobs", "2", "--timeout", "100")
    deadline = time.monotonic() + 30
    workers: dict = {}
    while time.monotonic() < deadline:
        workers = {sig: _workers_of(p.pid) for sig, p in parents.items()}
        if all(len(w) == 2 for w in workers.values()):
            break
        time.sleep(0.05)
    assert all(len(w) == 2 for w in workers.values()), workers
    for sig, proc in parents.items():
        proc.send_signal(sig)
    for proc in parents.values():
        proc.wait(10)
    time.sleep(2)
    alive = [w for ws in workers.values() for w in ws if _alive(w)]
    assert not alive, (alive, workers)
    for sig in parents:
        assert list(csv.DictReader((tmp_path / sig.name / "g.csv").open())) == []   # valid
    term = parents[signal.SIGTERM]
    assert term.returncode == 128 + signal.SIGTERM
    assert_terminal_safe(term.stderr.read())


def test_worker_never_blocks_on_a_fifo(tmp_path):
    """Even a FIFO that appears after the folder was listed: opened with O_NONBLOCK and
    O_NOFOLLOW, seen for what it is, never read."""
    from rocketsheet.grading.batch import sha256
    os.mkfifo(tmp_path / "late.xlsx")
    os.symlink(tmp_path / "late.xlsx", tmp_path / "link.xlsx")
    signal.alarm(5)                                     # a blocking open would hang here
    try:
        with pytest.raises(OSError, match=r"is a FIFO \(named pipe\)"):
            sha256(tmp_path / "late.xlsx")
        with pytest.raises(OSError, match="is a symbolic link; links are not followed"):
            sha256(tmp_path / "link.xlsx")
    finally:
        signal.alarm(0)


@pytest.mark.slow
def test_validate_limits_and_internal_errors(tmp_path):
    team_workbook(tmp_path / "sleep.xlsx")
    team_workbook(tmp_path / "hog.xlsx")
    team_workbook(tmp_path / "bug.xlsx")
    team_workbook(tmp_path / "die_segv.xlsx")
    r = driver("validate", str(tmp_path / "sleep.xlsx"), "--timeout", "1")
    assert r.returncode == 2 and r.stderr.decode() == "Error: timed out after 1 s\n"
    r = driver("validate", str(tmp_path / "hog.xlsx"), "--memory-mb", "300")
    assert r.returncode == 2
    # the parent's watch on resident memory, or the address-space backstop, whichever first
    assert r.stderr.decode() in ("Error: hog.xlsx is too large: it needed more than 300 MB "
                                 "of memory\n",
                                 "Error: hog.xlsx is too large: over the 300 MB memory limit\n")
    r = driver("validate", str(tmp_path / "bug.xlsx"))
    assert r.returncode == 3, r.stderr
    assert r.stderr.decode().startswith("Error: internal error while checking bug.xlsx: "
                                        "ZeroDivisionError: injected by the test at "
                                        "rocketsheet/"), r.stderr
    assert len(r.stderr.decode().splitlines()) == 1
    r = driver("validate", str(tmp_path / "die_segv.xlsx"))
    assert r.returncode == 3 and b"SIGSEGV" in r.stderr, r.stderr


@pytest.mark.slow
def test_validate_text_report_is_terminal_safe(tmp_path):
    """A programmer name with a newline and a fake PASS line, a file name holding escape
    sequences and a right-to-left override, a 40 000-character name: the report shows them
    on one line each, without the escapes, capped."""
    path = team_workbook(tmp_path / "\x1b[2J\x1b[31mred\u202e.xlsx", mistakes=["feet"],
                         programmer="Team\nx.xlsx: PASS, 105 of 105 checks passed\t")
    r = driver("validate", str(path))
    assert r.returncode == 1, r.stderr
    out = assert_terminal_safe(r.stdout)
    assert out.startswith("red .xlsx: FAIL"), out
    assert "\nprogrammer: Team x.xlsx: PASS, 105 of 105 checks passed\n" in out, out
    assert not any(line.startswith("x.xlsx: PASS") for line in out.splitlines())
    team_workbook(tmp_path / "big.xlsx", programmer="N" * 40_000)
    r = driver("validate", str(tmp_path / "big.xlsx"))
    line = [x for x in r.stdout.decode().splitlines() if x.startswith("programmer: ")][0]
    assert len(line) == len("programmer: ") + safetext.MAX_TERMINAL_CHARS


def test_huge_name_corpus_constant():
    assert HUGE_NAME_CHARS > 131_072           # past csv's default field limit


@pytest.mark.parametrize("value, want", [
    ("=1+1", "'=1+1"), ("\t=1+1", "'=1+1"), ("  @x", "'@x"), ("\r+1", "'+1"),
    ("-3.5", "-3.5"), ("-1e-3", "-1e-3"), ("-1+2", "'-1+2"), ("Team", "Team"),
    ("a\nb\x1b[2Jc", "a bc"), (None, ""), (12.5, "12.5"), ("'=x", "'=x"),
])
def test_csv_field(value, want):
    assert safetext.csv_field(value) == want


def test_terminal_and_html():
    assert safetext.terminal("\x1b[2J\x1b[HPASS\nx\x07\x9b31m\u202eevil") == "PASS x  evil"
    assert safetext.terminal("\x1b]0;title\x07ok") == "ok"
    assert safetext.terminal("x" * 500) == "x" * 299 + "…"
    assert safetext.terminal_block("a\x1b[2J\nb\tc\r\n") == "a\nb c\n"
    assert safetext.html('<script>"&\'') == "&lt;script&gt;&quot;&amp;&#x27;"


@pytest.mark.slow
def test_an_existing_output_that_is_not_a_grade_sheet_is_never_overwritten(tmp_path):
    from conftest import run_cli
    team_workbook(tmp_path / "team.xlsx")
    roster = tmp_path / "roster.csv"
    roster.write_text("student,email\nAda,ada@example.org\n")
    r = run_cli("grade", str(tmp_path / "team.xlsx"), "-o", str(roster), "--regrade")
    assert r.returncode == 2 and "is not a grade sheet; give another -o" in r.stderr
    assert roster.read_text() == "student,email\nAda,ada@example.org\n"
    sheet = tmp_path / "g.csv"                 # a grade sheet edited by hand past the limit
    sheet.write_text("file,sha256,verdict\nx," + "a" * 200_000 + ",pass\n")
    r = run_cli("grade", str(tmp_path / "team.xlsx"), "-o", str(sheet))
    assert r.returncode == 2 and "cannot be read as a grade sheet" in r.stderr, r.stderr
    assert sheet.stat().st_size > 200_000
    r = run_cli("grade", str(tmp_path / "team.xlsx"), "-o", str(sheet), "--regrade")
    assert r.returncode == 0 and len(list(csv.DictReader(sheet.open()))) == 1, r.stderr


def test_failed_checks_capped_with_a_count():
    from rocketsheet.grading.batch import FIELD_CHARS, cap_names
    names = [f"Numerical: column {i}" for i in range(40)]
    text = cap_names(names)
    listed, _, rest = text.partition("; … and ")
    shown = listed.split("; ")
    assert shown == names[:len(shown)] and len(text) <= FIELD_CHARS["failed_checks"]
    assert rest == f"{40 - len(shown)} more (40 failed)"
    assert cap_names(names[:2]) == "Numerical: column 0; Numerical: column 1"


def test_validate_refuses_a_fifo_without_blocking(tmp_path):
    from conftest import run_cli
    os.mkfifo(tmp_path / "pipe.xlsx")
    os.symlink(tmp_path / "pipe.xlsx", tmp_path / "link.xlsx")
    for name in ("pipe.xlsx", "link.xlsx"):
        r = run_cli("validate", str(tmp_path / name), "--timeout", "5", timeout=30)
        assert r.returncode == 2
        assert r.stderr == f"Error: {tmp_path / name} is a FIFO (named pipe), not a workbook file\n"


def _sleep_then_ok(note, seconds):
    import time
    from rocketsheet.grading.worker import Outcome
    time.sleep(seconds)
    return Outcome("ok", 42)


def test_a_result_sent_just_before_the_worker_exits_is_not_lost():
    """The race behind 'stopped without a result: exit code 0': the pipe is found empty, then
    the worker sends its result and exits, then the parent sees it dead. Here the pipe's
    first poll waits for the worker to finish and still says 'nothing yet'."""
    from rocketsheet.grading.worker import Job, wait_any
    job = Job(_sleep_then_ok, (0.3,), label="race.xlsx", timeout_s=30, memory_mb=512)
    real_poll, first = job.conn.poll, [True]

    def poll_after_the_worker_is_done(*args):
        if first[0]:
            first[0] = False
            job.proc.join(10)          # the worker sends, then exits, meanwhile
            return False
        return real_poll(*args)
    job.conn.poll = poll_after_the_worker_is_done
    out = None
    while out is None:
        out = job.poll()
        if out is None:
            wait_any([job], 0.05)
    assert (out.kind, out.value) == ("ok", 42), out
