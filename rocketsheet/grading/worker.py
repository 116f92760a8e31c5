"""One piece of work on one untrusted file, in a child process with a time and a memory limit.

The child is forked (so it starts warm), becomes the leader of its own process group (so a
kill reaches anything it started, LibreOffice included), asks the kernel to SIGKILL it when its
parent dies (``PR_SET_PDEATHSIG``, Linux), and sets an address-space limit as a backstop. The
parent watches the clock and the child's resident memory, and reads the child's result from a
pipe. A child that dies before sending its result (killed by the kernel, a crash, ``os._exit``)
is noticed at once: the pipe reaches end of file and its process sentinel fires.

Results travel as :class:`Outcome` values; the work function returns one, and anything it
raises becomes an ``internal`` outcome (a bug in our code, never a verdict on the file).
"""

from __future__ import annotations

import ctypes
import gc
import multiprocessing as mp
import multiprocessing.popen_fork  # noqa: F401 - imported now, not lazily in a signal window
import os
import signal
import time
import traceback
from dataclasses import dataclass
from multiprocessing.connection import wait as _wait
from pathlib import Path

from ..errors import Terminated

#: Kinds of outcome. "ok": ``value`` holds the work's result. The others carry ``message``.
KINDS = ("ok", "unusable", "too large", "timed out", "internal", "died")
#: Address space a worker may take beyond its resident-memory limit (a backstop), MB.
BACKSTOP_MB = 1024
#: How often the parent looks at the clock and at resident memory, seconds.
TICK_S = 0.05
PR_SET_PDEATHSIG = 1
#: How the message of a worker that died without a result begins.
DIED = "the worker checking"


@dataclass(frozen=True)
class Outcome:
    kind: str
    value: object = None
    message: str = ""
    notes: tuple = ()          #: what the work sent on the way (e.g. the file's sha256)
    exitcode: int | None = None

    @property
    def is_bug(self) -> bool:
        """An exception inside our code, or a worker that crashed (not one the kernel killed
        for memory, which SIGKILL usually means)."""
        return self.kind == "internal" or (self.kind == "died"
                                           and self.exitcode != -signal.SIGKILL)


def internal_message(path: str | Path, exc: BaseException) -> str:
    """A short line for an exception inside our own code: the file, the exception and the
    innermost line of rocketsheet it came from."""
    text = str(exc).splitlines()[0][:200] if str(exc) else ""
    return (f"internal error while checking {Path(path).name}: {type(exc).__name__}"
            f"{': ' + text if text else ''}{origin(exc)} (a bug in rocketsheet, not in the "
            "file; please report it)")


def origin(exc: BaseException) -> str:
    """" at rocketsheet/x.py:N", the innermost line of rocketsheet ``exc`` came from ("" if
    none)."""
    for frame in reversed(traceback.extract_tb(exc.__traceback__)):
        parts = Path(frame.filename).parts
        if "rocketsheet" in parts:
            i = len(parts) - 1 - parts[::-1].index("rocketsheet")
            return f" at {'/'.join(parts[i:])}:{frame.lineno}"
    return ""


def die_with_parent(parent_pid: int) -> None:
    """Ask the kernel to SIGKILL this process when its parent dies (Linux); exit now if the
    parent is already gone."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError):       # not Linux: the process group still helps
        pass
    if os.getppid() != parent_pid:
        os._exit(1)


def _child(fn, args, label: str, memory_mb: int, conn, parent_pid: int) -> None:
    signal.signal(signal.SIGTERM, signal.SIG_DFL)     # not the parent's handler
    signal.signal(signal.SIGINT, signal.SIG_IGN)      # the parent decides when we stop
    try:
        os.setpgid(0, 0)
    except OSError:
        pass
    die_with_parent(parent_pid)
    try:
        import resource
        limit = (memory_mb + BACKSTOP_MB) * 2**20
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (ImportError, ValueError, OSError):
        pass

    def note(value) -> None:
        conn.send(("note", value))
    # A worker lives for one piece of work: no cyclic garbage collection. Reading and
    # evaluating a workbook build hundreds of thousands of small containers that all stay
    # alive; the collector walked them again and again (about 12 % of a dt = 0.001
    # validate). Memory stays bounded by the limits above and the parent's watch.
    gc.disable()
    try:
        out = fn(note, *args)
    except MemoryError:
        out = Outcome("too large", message=f"{label} is too large: over the {memory_mb} MB "
                                           "memory limit")
    except BaseException as e:                 # noqa: BLE001 - reported as a bug, by file
        out = Outcome("internal", message=internal_message(label, e))
    try:
        conn.send(("done", out))
    except Exception as e:                     # a result that cannot be pickled is our bug
        conn.send(("done", Outcome("internal", message=internal_message(label, e))))
    finally:
        conn.close()


def _signal_name(code: int | None) -> str:
    if code is None or code >= 0:
        return f"exit code {code}"
    try:
        return signal.Signals(-code).name
    except ValueError:
        return f"signal {-code}"


def _rss_mb(pid: int) -> float:
    """Resident memory of a process, MB (0 where /proc is not there)."""
    try:
        with open(f"/proc/{pid}/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):
        return 0.0


def _context():
    return mp.get_context("fork") if "fork" in mp.get_all_start_methods() else None


class Job:
    """One running child. ``poll()`` returns its Outcome once it is over, else None."""

    def __init__(self, fn, args, *, label: str, timeout_s: float, memory_mb: int):
        ctx = _context()
        self.label, self.timeout_s, self.memory_mb = label, timeout_s, memory_mb
        self.notes: list = []
        self.outcome: Outcome | None = None
        recv, send = ctx.Pipe(duplex=False)
        self.proc = ctx.Process(target=_child, args=(fn, args, label, memory_mb, send,
                                                     os.getpid()), daemon=True)
        self.proc.start()
        try:
            os.setpgid(self.proc.pid, self.proc.pid)   # both sides, so no kill comes too early
        except OSError:
            pass
        send.close()
        self.conn = recv
        self.started = time.monotonic()

    @property
    def waitables(self) -> list:
        return [self.conn, self.proc.sentinel]

    def _finish(self, out: Outcome) -> Outcome:
        self.outcome = Outcome(out.kind, out.value, out.message, tuple(self.notes),
                               out.exitcode)
        self.conn.close()
        return self.outcome

    def poll(self) -> Outcome | None:
        if self.outcome is not None:
            return self.outcome
        # Whether the child is alive is asked before the pipe is read: a child that sends its
        # result and exits between the two would otherwise be found dead with its result
        # still unread ("stopped without a result: exit code 0").
        alive = self.proc.is_alive()
        try:
            while self.conn.poll():
                tag, value = self.conn.recv()
                if tag == "note":
                    self.notes.append(value)
                    continue
                self.proc.join(5)
                if self.proc.is_alive():
                    self.kill()
                return self._finish(value)
        except (EOFError, OSError):            # the child is gone without its result
            return self._finish(self._died())
        if not alive:
            return self._finish(self._died())
        if time.monotonic() - self.started > self.timeout_s:
            self.kill()
            return self._finish(Outcome("timed out",
                                        message=f"timed out after {self.timeout_s:g} s"))
        if _rss_mb(self.proc.pid) > self.memory_mb:
            self.kill()
            return self._finish(Outcome("too large", message=(
                f"{self.label} is too large: it needed more than {self.memory_mb} MB of "
                "memory")))
        return None

    def _died(self) -> Outcome:
        self.proc.join(5)
        code = self.proc.exitcode
        why = _signal_name(code)
        hint = (" (the kernel does this when memory runs out)" if code == -signal.SIGKILL
                else "")
        return Outcome("died", exitcode=code, message=(
            f"{DIED} {self.label} stopped without a result: {why}{hint}"))

    def kill(self) -> None:
        """SIGKILL the child's whole process group, then reap the child."""
        if self.proc.pid is None:
            return
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except OSError:
            pass
        try:
            self.proc.kill()
        except OSError:
            pass
        self.proc.join(5)


def wait_any(jobs, timeout_s: float = TICK_S) -> None:
    """Sleep until one of ``jobs`` has something to say, or ``timeout_s`` passes."""
    waitables = [w for j in jobs for w in j.waitables]
    if waitables:
        _wait(waitables, timeout_s)
    else:
        time.sleep(timeout_s)


def run_limited(fn, args=(), *, label: str, timeout_s: float, memory_mb: int) -> Outcome:
    """Run ``fn(note, *args)`` (which returns an Outcome) in a limited child; its Outcome.

    Without fork (not Linux or macOS), runs in this process with no limits."""
    if _context() is None:
        try:
            return fn(lambda value: None, *args)
        except MemoryError:
            return Outcome("too large", message=f"{label} is too large")
        except Exception as e:                 # noqa: BLE001
            return Outcome("internal", message=internal_message(label, e))
    job = Job(fn, args, label=label, timeout_s=timeout_s, memory_mb=memory_mb)
    try:
        while True:
            out = job.poll()
            if out is not None:
                return out
            wait_any([job])
    finally:
        if job.outcome is None:
            job.kill()


def _on_sigterm(signum, frame):
    raise Terminated(128 + signum)


class stop_on_sigterm:
    """A context in which SIGTERM raises :class:`Terminated` (main thread only)."""

    def __enter__(self):
        self.previous = None
        try:
            self.previous = signal.signal(signal.SIGTERM, _on_sigterm)
        except ValueError:                     # not the main thread
            pass
        return self

    def __exit__(self, *exc):
        if self.previous is not None:
            signal.signal(signal.SIGTERM, self.previous)
        return False
