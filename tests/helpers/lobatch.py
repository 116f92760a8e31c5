"""The suite's LibreOffice recalculations in one LibreOffice run.

Starting LibreOffice with a fresh profile costs seconds, and each cross-check recalculates a
small workbook or two: so a test module registers the workbooks it wants recalculated when it
is imported (``@recalculate("name")`` on a function that writes them into the folder it is
given), and the session fixture ``recalculated`` (tests/conftest.py) writes every registered
workbook and converts them all with one ``convert_many`` call, the first time a test asks.
Every test that reads it is marked ``@reads_the_run`` (``MARKS``): one xdist group, so one
worker makes that one run.

A test reads ``recalculated[name]``: [(the file written, LibreOffice's recalculated .xlsx)],
in the order its function returned them.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Callable

import pytest

#: name -> (a function that writes its workbooks into the folder it is given and returns
#: their paths, one or a list; the names of the session fixtures it takes after the folder)
BUILDERS: dict[str, tuple[Callable[..., object], tuple[str, ...]]] = {}

#: What a test reading ``recalculated`` carries: it needs LibreOffice, is slow (the one run is
#: charged to whichever test asks first), and runs on the worker that holds the run.
MARKS = [pytest.mark.libreoffice, pytest.mark.slow, pytest.mark.xdist_group("libreoffice")]


def reads_the_run(test):
    """Mark a test that reads ``recalculated`` with ``MARKS`` (a decorator)."""
    for mark in MARKS:
        test = mark(test)
    return test


def recalculate(name: str, uses: tuple[str, ...] = ()):
    """Register ``build(folder, *fixtures) -> Path | list[Path]`` under ``name`` (a
    decorator); ``uses`` names the session fixtures (built files) it is given after the
    folder. A built file it is given is shared: it must not change it."""
    def register(build):
        assert BUILDERS.get(name, (build,))[0] is build, f"{name} registered twice"
        BUILDERS[name] = (build, uses)
        return build
    return register


def recalculate_file(name: str, write: Callable[[Path], Path], filename: str) -> None:
    """Register ``write(path) -> path``, which writes one workbook, under ``name``."""
    recalculate(name)(lambda folder: write(folder / filename))


def only(recalculated: dict, name: str) -> tuple[Path, Path]:
    """The one (file, LibreOffice's .xlsx) registered under ``name``."""
    [pair] = recalculated[name]
    return pair


def run(folder: Path, fixture: Callable[[str], object]) -> dict[str, list[tuple[Path, Path]]]:
    """Write every registered workbook under ``folder`` (``fixture(name)``: a session
    fixture's value) and recalculate them all in one LibreOffice run: name -> [(file,
    LibreOffice's .xlsx)]."""
    from rocketsheet.xlsx.libreoffice import convert_many
    written: dict[str, list[Path]] = {}
    for name, (build, uses) in BUILDERS.items():
        (folder / name).mkdir(parents=True)
        made = build(folder / name, *map(fixture, uses))
        written[name] = [Path(m) for m in (made if isinstance(made, (list, tuple)) else [made])]
    # convert_many names each output by its input's stem: give each file a stem of its own
    inputs = folder / "inputs"
    inputs.mkdir()
    every = [shutil.copyfile(p, inputs / f"{name}.{i}.{p.name}")
             for name, paths in written.items() for i, p in enumerate(paths)]
    outs = iter(convert_many(every, folder / "libreoffice"))
    return {name: [(p, next(outs)) for p in paths] for name, paths in written.items()}


@recalculate("motor_key", uses=("motor_key_file",))
def motor_key(folder: Path, key: Path) -> Path:
    """The paper's key flown on the Estes D12 thrust curve (conftest's motor_key_file;
    sheets/test_libreoffice and model/test_flights read LibreOffice's recalculation of it)."""
    return key


@recalculate("paper_key", uses=("paper_key_file",))
def paper_key(folder: Path, key: Path) -> Path:
    """The paper's answer key (conftest's paper_key_file): LibreOffice's re-save of it
    (sheets/test_libreoffice checks it cell by cell, engine/test_engines reads it)."""
    return key


@recalculate("accumulate_team")
def accumulate_team(folder: Path) -> Path:
    """A team's workbook whose time column adds dt row by row (REFERENCE.md's floating-point
    trap; sheets/test_libreoffice and engine/test_engines read it)."""
    from handmade import team_workbook
    return team_workbook(folder / "acc.xlsx", time_style="accumulate")
