"""Which grade sheet rocketsheet wrote, and one writer at a time on it.

A rerun reuses the rows of an earlier run only from a grade sheet that rocketsheet itself
wrote there: each time it writes one, it records the sheet's SHA-256 under the resolved path,
in the user's state folder (``$ROCKETSHEET_STATE_DIR``, else ``$XDG_STATE_HOME/rocketsheet``,
else ``~/.local/state/rocketsheet``), outside any graded folder. A grade sheet whose bytes are
not the recorded ones (a student's ``grades.csv``, a sheet edited by hand, one from another
machine) is not an earlier run. A grade sheet inside a graded folder is never read as one.

Two runs on one grade sheet take turns: each holds an exclusive lock (``flock``) on a hidden
file beside the sheet, ``.<name>.lock``, for the whole run; the second waits for the first and
then reads what it wrote, so no row is lost.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from ..xlsx.atomic import replacing


def state_dir(environ=os.environ) -> Path:
    """The folder of rocketsheet's records (never inside a graded folder)."""
    if environ.get("ROCKETSHEET_STATE_DIR"):
        return Path(environ["ROCKETSHEET_STATE_DIR"])
    base = environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"), ".local",
                                                         "state")
    return Path(base) / "rocketsheet"


def _record(output: Path) -> Path:
    key = hashlib.sha256(str(output.resolve()).encode("utf-8", "surrogateescape")).hexdigest()
    return state_dir() / "grade-sheets" / f"{key[:32]}.json"


def digest(path: Path) -> str | None:
    """The SHA-256 of a file's bytes (None when it cannot be read)."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def recorded(output: Path) -> list[str]:
    """The SHA-256 digests recorded for ``output`` ([] when none)."""
    try:
        data = json.loads(_record(output).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return []
    digests = data.get("sha256") if isinstance(data, dict) else None
    return [d for d in (digests if isinstance(digests, list) else [digests])
            if isinstance(d, str)]


def remember(output: Path, digests: list[str]) -> None:
    """Record that ``output`` holds what rocketsheet wrote: one of ``digests`` (both the old
    and the new bytes while a new grade sheet replaces the old one, so a kill in between
    leaves a sheet that is still trusted). Without a writable state folder, nothing is
    recorded (a rerun then refuses the sheet without --regrade)."""
    rec = _record(output)
    try:
        rec.parent.mkdir(parents=True, exist_ok=True)
        with replacing(rec, ".record-", ".json.part", encoding="utf-8") as f:
            json.dump({"path": str(output.resolve()), "sha256": list(digests)}, f)
    except OSError:
        pass


def written_by_us(output: Path) -> bool:
    """Whether ``output`` holds exactly what rocketsheet last wrote there."""
    now = digest(output)
    return now is not None and now in recorded(output)


def inside(folder_or_file: Path, output: Path) -> bool:
    """Whether ``output`` is ``folder_or_file`` or lies under it (paths resolved)."""
    try:
        out = output.resolve()
        top = folder_or_file.resolve()
    except (OSError, RuntimeError):
        return False
    return out == top or top in out.parents


class Lock:
    """An exclusive lock on a grade sheet for one run: ``on_wait(message)`` is called once if
    another run holds it, then this one waits for it."""

    def __init__(self, output: Path, on_wait=None):
        self.path = output.with_name(f".{output.name}.lock")
        self.on_wait = on_wait
        self.fd: int | None = None

    def __enter__(self):
        import fcntl
        self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0),
                          0o644)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            if self.on_wait is not None:
                self.on_wait(f"waiting: another rocketsheet grade is writing "
                             f"{self.path.with_name(self.path.name[1:-5])}")
            fcntl.flock(self.fd, fcntl.LOCK_EX)
        return self

    def __exit__(self, *exc):
        import fcntl
        if self.fd is not None:
            fcntl.flock(self.fd, fcntl.LOCK_UN)
            os.close(self.fd)
            self.fd = None
        return False
