"""Reading worksheet parts in two processes (xlsx.split) gives what reading them in order gives.

Each workbook is read twice, once with the parts split between this process and a forked
child (split.MIN_BYTES set to 0) and once in order in one process, and the two readings must
hold the same cells, in the same order, or raise the same error. A child that dies, a part
that cannot be read and the cell limit reached part-way are each handled as the in-order
reader handles them.
"""

from __future__ import annotations

import os
import zipfile

import pytest

import hostile
from rocketsheet.errors import UnreadableWorkbook
from rocketsheet.xlsx import reader as reader_module
from rocketsheet.xlsx import sheet as sheet_module
from rocketsheet.xlsx import split
from rocketsheet.xlsx.reader import read_workbook


@pytest.fixture(autouse=True)
def _fork_allowed(monkeypatch):
    """The split is taken even where another test left a thread running in this worker
    (split.can_fork refuses then; test_no_fork_while_another_thread_runs checks that), and
    on a machine whose cores are busy (split.core_free refuses then; tested below)."""
    monkeypatch.setattr(split, "can_fork", lambda: True)
    monkeypatch.setattr(split, "core_free", lambda: True)


def _reading(path, monkeypatch, min_bytes):
    monkeypatch.setattr(split, "MIN_BYTES", min_bytes)
    try:
        wb = read_workbook(path)
    except UnreadableWorkbook as e:
        return ("error", str(e))
    return [(t, list(s.formulas.items()), list(s.constants.items()), list(s.cached.items()),
             sorted(s.array_formulas), s.max_row, s.max_col) for t, s in wb.sheets.items()] + \
        [wb.names, wb.local_names, wb.macros, wb.external_links]


def _same_both_ways(path, monkeypatch):
    split_reading = _reading(path, monkeypatch, 0)
    assert split_reading == _reading(path, monkeypatch, 10**12)
    return split_reading


def test_key_read_in_two_processes_is_the_key_read_in_order(paper_key_file, monkeypatch):
    reading = _same_both_ways(paper_key_file, monkeypatch)
    assert len(reading) == 8 + 4          # eight sheets, then the names, macros, links


def _who_read_each(path) -> tuple[dict, list]:
    """split.read_sheets over the worksheet parts of ``path`` with a ``read`` that returns,
    for a SheetData, the process that parsed the part: ({title: pid}, the titles this process
    read itself)."""
    read_here = []
    me = os.getpid()

    def read(z, part, title, total):
        total[0] += 1
        if os.getpid() == me:
            read_here.append(title)
        return os.getpid()

    with zipfile.ZipFile(path) as z:
        parts = [(f"S{i}", n) for i, n in enumerate(z.namelist()) if "worksheets/sheet" in n]
        return split.read_sheets(z, path, parts, read), read_here


def test_the_child_parses_its_half(paper_key_file, monkeypatch):
    monkeypatch.setattr(split, "MIN_BYTES", 0)
    me = os.getpid()
    pids, read_here = _who_read_each(paper_key_file)
    assert len(pids) == 8 and me in pids.values()
    assert len(set(pids.values())) == 2                    # this process and one child
    theirs = [t for t, pid in pids.items() if pid != me]
    assert sorted(read_here + theirs) == sorted(pids)      # every part once, none read again


def _in_the_child(monkeypatch, action) -> None:
    """Make the forked child run ``action()`` before it parses a part."""
    me = os.getpid()
    original = reader_module.parse_sheet

    def parse_sheet(*args, **kw):
        if os.getpid() != me:
            action()
        return original(*args, **kw)
    monkeypatch.setattr(reader_module, "parse_sheet", parse_sheet)


def test_a_child_that_dies_leaves_its_parts_to_be_read_in_order(paper_key_file, monkeypatch):
    _in_the_child(monkeypatch, lambda: os._exit(3))
    assert _reading(paper_key_file, monkeypatch, 0) == \
        _reading(paper_key_file, monkeypatch, 10**12)


@pytest.mark.parametrize("name", ["truncated", "laughs", "xxe", "zipbomb", "circular", "deep"])
def test_hostile_files_read_or_refused_alike(tmp_path, monkeypatch, name):
    _same_both_ways(hostile.make(name, tmp_path), monkeypatch)


def _one_part_broken(key, path):
    """The key with its third worksheet part cut short (malformed XML)."""
    with zipfile.ZipFile(key) as src, zipfile.ZipFile(path, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "xl/worksheets/sheet3.xml":
                data = data[: len(data) // 2]
            dst.writestr(item, data)
    return path


def test_a_broken_part_raises_what_the_in_order_reader_raises(paper_key_file, tmp_path,
                                                               monkeypatch):
    reading = _same_both_ways(_one_part_broken(paper_key_file, tmp_path / "broken.xlsx"),
                              monkeypatch)
    assert reading[0] == "error" and "cannot be read as a workbook" in reading[1]


def test_the_cell_limit_is_reached_at_the_same_part(paper_key_file, monkeypatch):
    counts = [len(s.formulas) + len(s.constants)
              for s in read_workbook(paper_key_file).sheets.values()]
    limit = sum(counts[:2]) + 1                  # passed in the third part
    monkeypatch.setattr(split, "MAX_CELLS", limit)
    monkeypatch.setattr(sheet_module, "MAX_CELLS", limit)
    reading = _same_both_ways(paper_key_file, monkeypatch)
    assert reading[0] == "error" and "too large" in reading[1]


def test_a_slow_child_is_stopped_and_its_parts_read_here(paper_key_file, monkeypatch):
    import time
    _in_the_child(monkeypatch, lambda: time.sleep(30))
    monkeypatch.setattr(split, "WAIT_S", 0.5)
    started = time.monotonic()
    assert _reading(paper_key_file, monkeypatch, 0) == \
        _reading(paper_key_file, monkeypatch, 10**12)
    assert time.monotonic() - started < 20


def test_no_fork_while_another_thread_runs(paper_key_file, monkeypatch):
    import threading
    monkeypatch.undo()                          # the real split.can_fork
    monkeypatch.setattr(split, "MIN_BYTES", 0)
    stop = threading.Event()
    other = threading.Thread(target=stop.wait)
    other.start()
    try:
        assert not split.can_fork()
        pids, read_here = _who_read_each(paper_key_file)
        assert set(pids.values()) == {os.getpid()} and len(read_here) == len(pids) == 8
    finally:
        stop.set()
        other.join()
    assert split.can_fork() == (threading.active_count() == 1)


@pytest.mark.parametrize("busy", [0, 1, 2])
def test_no_child_while_every_core_is_busy(paper_key_file, monkeypatch, busy):
    """With the load average at the cores less one (this process), a core is idle and a
    child parses half the parts; with a core or two more, every part is read here."""
    monkeypatch.undo()
    monkeypatch.setattr(split, "can_fork", lambda: True)
    monkeypatch.setattr(split, "MIN_BYTES", 0)
    cores = 4
    monkeypatch.setattr(os, "cpu_count", lambda: cores)
    monkeypatch.setattr(os, "getloadavg", lambda: (cores - 1.0 + busy, 0.0, 0.0))
    pids, read_here = _who_read_each(paper_key_file)
    assert len(pids) == 8
    if busy:                                       # every part, in order, by this process
        assert read_here == list(pids) and set(pids.values()) == {os.getpid()}
    else:
        assert len(set(pids.values())) == 2 and 0 < len(read_here) < len(pids)


def test_one_process_inside_a_busy_batch(paper_key_file, monkeypatch):
    monkeypatch.setattr(split, "MIN_BYTES", 0)
    with split.one_process():
        pids, read_here = _who_read_each(paper_key_file)
        assert set(pids.values()) == {os.getpid()} and len(read_here) == len(pids) == 8
    with split.one_process(when=False):
        assert split.ENABLED
        assert len(set(_who_read_each(paper_key_file)[0].values())) == 2
    assert split.ENABLED


@pytest.mark.slow
def test_grade_with_several_workers_reads_each_file_in_one_process(tmp_path, paper_key_file,
                                                                   monkeypatch):
    """grade_batch runs its workers inside split.one_process when more than one runs."""
    from rocketsheet.grading import batch
    seen = []
    monkeypatch.setattr(batch.worker, "Job", _recording_job(seen, batch.worker.Job))
    for name in ("a.xlsx", "b.xlsx"):
        (tmp_path / name).write_bytes(paper_key_file.read_bytes())
    batch.grade_batch([tmp_path], tmp_path / "grades.csv", jobs=2)
    assert seen == [False, False]
    seen.clear()
    batch.grade_batch([tmp_path / "a.xlsx"], tmp_path / "one.csv", jobs=2)
    assert seen == [True]


def _recording_job(seen, job_class):
    def job(*args, **kw):
        seen.append(split.ENABLED)
        return job_class(*args, **kw)
    return job
