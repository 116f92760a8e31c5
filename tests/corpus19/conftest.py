"""The issue-19 development corpus (tests/data/corpus19), validated once per session.

Each workbook is validated as a user runs it (``rocketsheet validate --json``, in this
process through click's runner, as the hand-style corpus is); the .ods files are converted by
LibreOffice first, all in one batch (``--convert-ods`` would start LibreOffice once per
file), or skipped where LibreOffice is missing (a failure when
ROCKETSHEET_REQUIRE_LIBREOFFICE=1).
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
for folder in (HERE, HERE.parent / "handstyle"):
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))

from corpus19_data import DATA, MANIFEST  # noqa: E402
from hs_cli import run_cli_in_process  # noqa: E402

PARTS = "simplified,numerical,fieldlog,fm,web"


def validate_args(path: Path) -> list:
    return ["validate", "--json", "--parts", PARTS, str(path)]


@pytest.fixture(scope="session")
def corpus19(tmp_path_factory) -> dict:
    """{file name: (manifest entry, CompletedProcess or None)} (None: an .ods file and no
    LibreOffice)."""
    from rocketsheet.errors import LibreOfficeMissing
    from rocketsheet.xlsx.libreoffice import convert_many, soffice
    out = tmp_path_factory.mktemp("corpus19")
    ods = [DATA / e["file"] for e in MANIFEST if e["file"].endswith(".ods")]
    converted = {}
    try:
        soffice()
        have = True
    except LibreOfficeMissing:
        have = False
        if os.environ.get("ROCKETSHEET_REQUIRE_LIBREOFFICE") == "1":
            pytest.fail("LibreOffice (soffice) is required here but is not installed")
    if ods and have:
        src = out / "ods"
        src.mkdir()
        copies = []
        for f in ods:
            shutil.copy(f, src / f.name)
            copies.append(src / f.name)
        for f, saved in zip(ods, convert_many(copies, out / "xlsx")):
            converted[f.name] = saved
    results = {}
    for e in MANIFEST:
        path = converted.get(e["file"], DATA / e["file"])
        if path.suffix == ".ods":
            results[e["file"]] = (e, None)
            continue
        results[e["file"]] = (e, run_cli_in_process(validate_args(path)))
    return results


@pytest.fixture(scope="session")
def template_score(tmp_path_factory) -> float:
    """The empty student template's score: what a workbook with nothing programmed earns."""
    from rocketsheet.grading import validate
    from rocketsheet.model.presets import paper_scenario
    from rocketsheet.sheets.builder import build_workbook, write_workbook
    path = write_workbook(build_workbook(paper_scenario(), student=True),
                          tmp_path_factory.mktemp("template") / "template.xlsx")
    return validate(path).score()
