"""Writing an output file so that a reader never sees it half written, and an error leaves
what was there before: the one way every writer of rocketsheet writes a file.

The file is written to a temporary file in the target's own folder (so the final rename never
crosses file systems), flushed to disk, given the mode of a file the user writes, and only
then renamed over the target (or, when an existing file must not be replaced, hard-linked to
the target name, which fails if the name exists, so even a race cannot overwrite it).
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from ..errors import OutputExists


def user_file_mode() -> int:
    """0666 less the umask: the mode bits of a file the user writes (mkstemp makes 0600)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _fsync(path: str) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextmanager
def staged(path: str | Path, prefix: str = ".rocketsheet-", suffix: str = ".part",
           perms: int | None = None, replace: bool = True):
    """A temporary path beside ``path`` for the block to write; when the block ends without an
    error, the file is synced, given ``perms`` (default: :func:`user_file_mode`) and moved to
    ``path``. ``replace=False``: an existing ``path`` is never replaced (OutputExists). On an
    error the temporary file is removed and ``path`` is untouched."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=parent)
    os.close(fd)
    try:
        yield Path(tmp)
        _fsync(tmp)
        os.chmod(tmp, user_file_mode() if perms is None else perms)
        if replace:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)
            except FileExistsError:
                raise OutputExists(f"{path} exists; use --force to overwrite it") from None
            except OSError:          # a file system without hard links
                if path.exists():
                    raise OutputExists(f"{path} exists; use --force to overwrite it") from None
                os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


@contextmanager
def replacing(path: str | Path, prefix: str = ".rocketsheet-", suffix: str = ".part",
              perms: int | None = None, **open_kw):
    """A text file object for ``path``, written as :func:`staged` writes a file (``open_kw``:
    encoding, newline)."""
    with staged(path, prefix, suffix, perms) as tmp:
        with open(tmp, "w", **open_kw) as f:
            yield f
