"""Writing an output file so that a reader never sees it half written, and an error leaves
what was there before."""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path


def user_file_mode() -> int:
    """0666 less the umask: the mode bits of a file the user writes (mkstemp makes 0600)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


@contextmanager
def replacing(path: str | Path, prefix: str, suffix: str, perms: int | None = None,
              **open_kw):
    """A text file object for ``path``: written to a temporary file in the same folder, then
    moved over ``path`` when the block ends without an error (on an error the temporary file
    is removed and ``path`` is untouched). ``perms``: the file's mode bits; default 0666 less
    the umask, as for a file the user writes (mkstemp makes 0600)."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=parent)
    try:
        with os.fdopen(fd, "w", **open_kw) as f:
            yield f
        os.chmod(tmp, user_file_mode() if perms is None else perms)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
