"""Every writer writes through xlsx/atomic.py: a temporary file beside the target, synced,
given the user's file mode, then renamed (or linked, when the target must not be replaced)."""

from __future__ import annotations

import os
import stat

import pytest

from rocketsheet.errors import OutputExists
from rocketsheet.xlsx.atomic import replacing, staged


def _mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_a_written_file_has_the_user_mode_and_no_temporary_file_is_left(tmp_path):
    old = os.umask(0o027)
    try:
        with replacing(tmp_path / "out.csv", encoding="utf-8") as f:
            f.write("a,b\n")
    finally:
        os.umask(old)
    assert (tmp_path / "out.csv").read_text() == "a,b\n"
    assert _mode(tmp_path / "out.csv") == 0o640          # 0666 less the umask 027
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def test_an_error_leaves_the_old_file(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("before")
    with pytest.raises(RuntimeError):
        with staged(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("stopped")
    assert target.read_text() == "before"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_no_replace_never_overwrites(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("before")
    with pytest.raises(OutputExists, match="exists; use --force"):
        with staged(target, replace=False) as tmp:
            tmp.write_text("new")
    assert target.read_text() == "before"
    with staged(target, perms=0o600) as tmp:
        tmp.write_text("new")
    assert target.read_text() == "new" and _mode(target) == 0o600
