"""Which files a batch grades: the paths given, and the folders' files, listed without
reading any of them and without following a symbolic link.

* A folder is walked into its sub-folders, each level sorted by name; hidden entries and
  office lock files (``~$...``) are left out.
* In a folder, files that are not spreadsheets (by suffix: a PNG, a PDF, a JSON file...) are
  skipped and counted for one summary line; a file named on the command line is always graded.
* A symbolic link, a FIFO, a socket or a device, in a folder or named, becomes its own item
  with the reason it is not graded; its target is never opened (so a link to another team's
  file, or to a FIFO, cannot be graded in place of the student's own work).
"""

from __future__ import annotations

import os
import stat
from dataclasses import dataclass
from pathlib import Path

from ..xlsx import safetext
from ..xlsx.limits import file_kind

#: What a folder contributes: every regular file but hidden ones and lock files (~$...).
SKIP_PREFIXES = (".", "~$")
#: Suffixes graded when found in a folder: spreadsheets, and what a student may mistake for
#: one (each gets a row saying what to submit instead).
SPREADSHEET_SUFFIXES = frozenset((".xlsx", ".xlsm", ".xltx", ".xltm", ".xls", ".xlsb",
                                  ".ods", ".fods", ".numbers", ".csv"))


@dataclass(frozen=True)
class Item:
    path: Path
    problem: str | None = None      #: why it is not graded (a link, a FIFO...), or None


def _not_a_file(path: Path, st: os.stat_result) -> str | None:
    if stat.S_ISLNK(st.st_mode):
        try:
            target = safetext.cap(os.readlink(path), 200)
        except OSError:
            target = "?"
        return (f"{path} is a symbolic link (to {target}); links are not followed: grade the "
                "file it points to by its own path")
    if not stat.S_ISREG(st.st_mode):
        return f"{path} is {file_kind(st.st_mode)}, not a workbook file"
    return None


def collect(paths, output: Path) -> tuple[list[Item], dict[str, int]]:
    """Items to grade, in order (each path as given, each folder walked in name order), and
    the files skipped for not being spreadsheets, counted by suffix."""
    items: list[Item] = []
    skipped: dict[str, int] = {}
    seen: set = set()
    try:
        ost = os.stat(output)
        seen.add((ost.st_dev, ost.st_ino))     # never grade the grade sheet itself
    except OSError:
        pass

    def add(path: Path, st: os.stat_result | None, problem: str | None) -> None:
        if st is not None and stat.S_ISREG(st.st_mode):
            ident = (st.st_dev, st.st_ino)
            if ident in seen:
                return
            seen.add(ident)
        items.append(Item(path, problem))

    def walk(folder: Path) -> None:
        try:
            with os.scandir(folder) as it:
                entries = sorted(it, key=lambda e: e.name)
        except OSError as e:
            items.append(Item(folder, f"{folder}: cannot list the folder ({e.strerror})"))
            return
        for e in entries:
            if e.name.startswith(SKIP_PREFIXES):
                continue
            p = Path(folder, e.name)
            try:
                st = e.stat(follow_symlinks=False)
            except OSError as err:
                add(p, None, f"{p}: cannot be read ({err.strerror})")
                continue
            if stat.S_ISDIR(st.st_mode):
                walk(p)
                continue
            problem = _not_a_file(p, st)
            if problem is None and p.suffix.lower() not in SPREADSHEET_SUFFIXES:
                suffix = p.suffix.lower() or "(no suffix)"
                skipped[suffix] = skipped.get(suffix, 0) + 1
                continue
            add(p, st, problem)

    for raw in paths:
        p = Path(raw)
        try:
            st = os.lstat(p)
        except FileNotFoundError:
            add(p, None, f"{p}: no such file")
            continue
        except OSError as e:
            add(p, None, f"{p}: cannot be read ({e.strerror})")
            continue
        if stat.S_ISDIR(st.st_mode) or (stat.S_ISLNK(st.st_mode) and p.is_dir()):
            walk(p)                            # a folder given by name, even through a link
        else:
            add(p, st, _not_a_file(p, st))
    return items, skipped
