"""The one gate every evaluation passes through: no file but the submission is opened.

Whatever engine evaluates a cell, :func:`only_this_file` is active around it. It installs
(once per process) a Python audit hook that refuses to open any file other than the
submission while an evaluation runs, except Python's own modules, the package itself, the
bytecode cache (PYTHONPYCACHEPREFIX, where set) and system files (/etc, /usr, /proc, ...):
a reference the static checks missed (a defined name, an INDIRECT text, a link inside the
formulas package) fails with PermissionError instead of reading a classmate's file, and the
attempt is recorded and reported.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
from pathlib import Path

_state = {"allowed": None, "blocked": []}
_lock = threading.Lock()
_installed = []


def _roots() -> tuple[str, ...]:
    here = Path(__file__).resolve().parents[1]       # the rocketsheet package
    roots = {sys.prefix, sys.base_prefix, sys.exec_prefix, str(here)}
    roots.update(p for p in sys.path if p and os.path.isdir(p))
    if getattr(sys, "pycache_prefix", None):        # PYTHONPYCACHEPREFIX: Python's own
        roots.add(sys.pycache_prefix)               # bytecode of a module imported late
    return tuple(os.path.realpath(r) + os.sep for r in roots)


def _hook(event, args):
    allowed = _state["allowed"]
    if allowed is None or event != "open":
        return
    path = args[0] if args else None
    if not isinstance(path, (str, bytes, os.PathLike)):
        return                                          # an open file descriptor
    name = os.fsdecode(path)
    real = os.path.realpath(name)
    if real in allowed[0] or real == os.devnull or real.startswith(allowed[1]):
        return
    if real.startswith(("/proc/", "/sys/", "/dev/", "/etc/", "/usr/", "/lib/")):
        return
    _state["blocked"].append(name)
    raise PermissionError(f"rocketsheet: evaluation may not open {name}")


@contextlib.contextmanager
def only_this_file(path):
    """While evaluating ``path``, refuse to open any other file. Yields the list of paths
    whose opening was refused."""
    if not _installed:
        sys.addaudithook(_hook)
        _installed.append(True)
    blocked: list = []
    with _lock:
        previous = (_state["allowed"], _state["blocked"])
        _state["allowed"] = ({os.path.realpath(str(path))}, _roots())
        _state["blocked"] = blocked
    try:
        yield blocked
    finally:
        with _lock:
            _state["allowed"], _state["blocked"] = previous
