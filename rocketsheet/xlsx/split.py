"""Reading a big workbook's worksheet parts in two processes, with the result of one.

Parsing the worksheet parts is most of the time it takes to read a big workbook, and each
part is parsed on its own. Where fork is available and the parts hold at least
:data:`MIN_BYTES` together, :func:`read_sheets` forks one child that parses about half of
them (by size) while this process parses the others; the child sends its sheets back
pickled through a pipe and exits.

The sheets are then taken in workbook order, each one only where reading the parts one by
one, in order, would give the same: a part parsed without an error, whose cells keep the
running count within :data:`~rocketsheet.xlsx.limits.MAX_CELLS`. Any other part (an error,
the limit reached, a child that died or was killed) is read again at its turn, in order,
exactly as the serial reader reads it, so the result and the error raised are those of the
serial reader, whatever happened to the child. The child reads the file this process has
open (by its descriptor, never by its path again), starts no other process, and writes
nothing but the pipe.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import select
import signal
import threading
import time
import zipfile
from pathlib import Path

from .limits import MAX_CELLS
from .sheet import SheetData

#: Worksheet parts (uncompressed) that are read by two processes when they hold this much.
MIN_BYTES = 4_000_000
#: Whether a big workbook may be read by two processes (see one_process).
ENABLED = True
#: How much of a core the load average may hold beyond this process's own, and a core still
#: be taken for idle (see core_free).
IDLE_SLACK = 0.5
#: How long this process waits for the child once its own parts are parsed (a backstop: the
#: child's parts are about as big as its own, and a worker's time limit stops both).
WAIT_S = 120.0


def read_sheets(z: zipfile.ZipFile, path: Path, sheet_list, read) -> dict[str, SheetData]:
    """title -> SheetData of each (title, part) of ``sheet_list``: what ``read(zip, part,
    title, total)`` of each part, in order, with one running cell count ``total`` (a
    one-item list), returns or raises."""
    parsed = _parse_ahead(z, path, sheet_list, read)
    sheets: dict[str, SheetData] = {}
    total = [0]
    for title, part in sheet_list:
        got = parsed.pop((title, part), None)
        if got is not None and total[0] + got[1] <= MAX_CELLS:
            sheets[title] = got[0]
            total[0] += got[1]
        else:                        # as the serial reader reads it, error and limit too
            sheets[title] = read(z, part, title, total)
    return sheets


def _parse_ahead(z, path, sheet_list, read) -> dict:
    """(title, part) -> (SheetData, its cells) of the parts parsed without an error, in two
    processes when that is worth it; {} otherwise (everything is then read in order)."""
    sizes = {item: z.getinfo(item[1]).file_size for item in sheet_list}
    if not ENABLED or len(sizes) < 2 or sum(sizes.values()) < MIN_BYTES or not can_fork() \
            or not core_free():
        return {}
    theirs, mine = _halves(sizes)
    if not theirs or not mine:
        return {}
    read_fd, write_fd = os.pipe()
    try:
        pid = os.fork()
    except OSError:
        os.close(read_fd)
        os.close(write_fd)
        return {}
    if pid == 0:                                       # the child: parse, send, exit
        try:
            os.close(read_fd)
            with zipfile.ZipFile(_Positioned(z.fp.fileno())) as own:   # the same file
                out = _parse_each(own, theirs, read)
            data = pickle.dumps(out, protocol=pickle.HIGHEST_PROTOCOL)
            with os.fdopen(write_fd, "wb") as f:
                f.write(data)
        finally:
            os._exit(0)
    os.close(write_fd)
    data = None
    try:
        parsed = _parse_each(z, mine, read)
        data = _receive(read_fd, WAIT_S)
    finally:
        os.close(read_fd)
        if data is None:                       # interrupted, or too slow: stop it
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        os.waitpid(pid, 0)
    try:
        parsed.update(pickle.loads(data))     # our own child's output, not the file's
    except Exception:                          # noqa: BLE001 - it died: read those in order
        pass
    return parsed


@contextlib.contextmanager
def one_process(when: bool = True):
    """While inside, and ``when``, every workbook is read in one process: for a caller that
    keeps every core busy already (grade's workers), where a child would only add its
    pickling."""
    global ENABLED
    before = ENABLED
    ENABLED = before and not when
    try:
        yield
    finally:
        ENABLED = before


def can_fork() -> bool:
    """Whether :func:`read_sheets` may fork now: fork is there and this process runs one
    thread (a child forked while another thread holds a lock, the import lock say, could
    wait for it for ever)."""
    return hasattr(os, "fork") and threading.active_count() == 1


def core_free() -> bool:
    """Whether a core is idle for the child (the load average of the last minute below the
    number of cores less one, this process's own): on a machine whose cores are all busy the
    child finishes no sooner and only adds its pickling, about a fifth of the CPU time of
    reading the parts it reads."""
    try:
        load = os.getloadavg()[0]
    except (OSError, AttributeError):          # no load average here: as if idle
        return True
    return load < (os.cpu_count() or 1) - 1 + IDLE_SLACK


def _receive(fd: int, wait_s: float) -> bytes | None:
    """Everything the child writes until it closes the pipe; None if that takes longer
    than ``wait_s`` (its parts are then read in order, here)."""
    chunks = []
    deadline = time.monotonic() + wait_s
    while True:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            return None
        chunk = os.read(fd, 1 << 20)
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)


class _Positioned:
    """A read-only file over an open descriptor, read with os.pread: the child reads the
    very file this process opened (never the path again), and moves no offset this
    process's zipfile relies on (a forked descriptor shares its offset)."""

    def __init__(self, fd: int):
        self.fd, self.pos = fd, 0
        self.size = os.fstat(fd).st_size

    def seekable(self) -> bool:
        return True

    def seek(self, offset: int, whence: int = 0) -> int:
        self.pos = offset if whence == 0 else self.pos + offset if whence == 1 else \
            self.size + offset
        return self.pos

    def tell(self) -> int:
        return self.pos

    def read(self, n: int = -1) -> bytes:
        if n is None or n < 0:
            n = max(self.size - self.pos, 0)
        data = os.pread(self.fd, n, self.pos)
        self.pos += len(data)
        return data


def _halves(sizes: dict) -> tuple[list, list]:
    """The parts split in two of about the same size: (the child's, this process's)."""
    bins: tuple[list, list] = ([], [])
    load = [0, 0]
    for item in sorted(sizes, key=lambda k: -sizes[k]):
        i = 0 if load[0] <= load[1] else 1
        bins[i].append(item)
        load[i] += sizes[item]
    return bins


def _parse_each(z, items, read) -> dict:
    out = {}
    for title, part in items:
        total = [0]
        try:
            sd = read(z, part, title, total)
        except Exception:                          # noqa: BLE001 - read again, in order
            continue
        out[(title, part)] = (sd, total[0])
    return out
