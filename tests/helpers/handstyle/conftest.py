"""The hand-style corpus, generated once per session, and every file validated once.

The corpus tests read ``validated`` (one ``rocketsheet validate --json --parts ...`` per file)
and assert per file, so a failure names the layout it comes from. The command runs in this
process through click's test runner (the same command code, its exit code and its output,
without a Python start-up per file); test_cli_agrees_with_in_process runs the console script
itself on a few files and requires the same exit code and report.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from hs_cli import run_cli_in_process, validate_cmd  # noqa: E402


def build_and_validate(out: Path, cases) -> dict:
    """Write ``cases`` into ``out``, re-save the LibreOffice ones when LibreOffice is present,
    validate each; return {case id: (meta, CompletedProcess | None)} (None: not validated)."""
    import generate
    from rocketsheet.errors import LibreOfficeMissing
    from rocketsheet.xlsx.libreoffice import convert_many, soffice

    metas = generate.write(out, cases)
    try:
        exe = soffice()
    except LibreOfficeMissing:
        exe = None
    lo_files = [out / m["file"] for m in metas if m["lo_resave"]]
    resaved = set()
    if lo_files and exe:
        src = out / "before-libreoffice"
        src.mkdir()
        moved = []
        for f in lo_files:
            shutil.move(f, src / f.name)
            moved.append(src / f.name)
        # re-saved by LibreOffice as a team's copy would be, under the file's own name
        for f, saved in zip(moved, convert_many(moved, src / "saved")):
            shutil.move(saved, out / f.name)
        resaved = {f.name for f in lo_files}
    elif lo_files and os.environ.get("ROCKETSHEET_REQUIRE_LIBREOFFICE") == "1":
        pytest.fail("LibreOffice (soffice) is required here but is not installed")
    results = {}
    for meta in metas:
        if meta["lo_resave"] and meta["file"] not in resaved:
            results[meta["id"]] = (meta, None)
        else:
            results[meta["id"]] = (meta, run_cli_in_process(validate_cmd(meta, out)))
    return results


class Corpus(dict):
    """{case id: (meta, CompletedProcess | None)}, and the folder the files are in."""

    def __init__(self, folder: Path, results: dict):
        super().__init__(results)
        self.folder = folder


@pytest.fixture(scope="session")
def validated(tmp_path_factory):
    import generate
    d = tmp_path_factory.mktemp("handstyle")
    return Corpus(d, build_and_validate(d, generate.cases()))


@pytest.fixture(scope="session")
def validated_holdout(tmp_path_factory):
    import holdout
    d = tmp_path_factory.mktemp("handstyle-holdout")
    return Corpus(d, build_and_validate(d, holdout.cases()))

