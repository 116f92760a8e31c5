"""One hand-style case, written and validated inside the test that asserts on it (so the cases
spread over the test workers), and the cases re-saved by LibreOffice.

A case marked ``lo_resave`` is a team's copy re-saved by LibreOffice. LibreOffice's re-save is
shipped in tests/data/handstyle/ (written by ``python tests/helpers/handstyle/resave.py``, which
generates the case here and converts it with ``soffice --convert-to xlsx``), with the
fingerprint of the generated file it came from in ``sources.json``: a test finds a shipped copy
that no longer matches the generator (regenerate it with resave.py).
"""

from __future__ import annotations

import copy
import hashlib
import json
import shutil
import zipfile
from pathlib import Path

import generate
from hs_cli import run_cli_in_process, validate_cmd

RESAVED = Path(__file__).resolve().parents[2] / "data" / "handstyle"


def fingerprint(path: Path) -> str:
    """sha256 of every part of a generated workbook but its dates (docProps/core.xml)."""
    h = hashlib.sha256()
    with zipfile.ZipFile(path) as z:
        for name in sorted(z.namelist()):
            if name != "docProps/core.xml":
                h.update(name.encode() + b"\0" + z.read(name))
    return h.hexdigest()


def sources() -> dict:
    return json.loads((RESAVED / "sources.json").read_text(encoding="utf-8"))


def write_case(case, folder: Path) -> dict:
    """Write one case into ``folder`` (LibreOffice's shipped re-save in place of a
    ``lo_resave`` case's file); return its manifest entry."""
    folder.mkdir(parents=True, exist_ok=True)
    [meta] = generate.write(folder, [copy.deepcopy(case)])
    if meta["lo_resave"]:
        made = folder / meta["file"]
        assert sources()[meta["file"]] == fingerprint(made), \
            f"tests/data/handstyle/{meta['file']} is stale: run tests/helpers/handstyle/resave.py"
        shutil.copy(RESAVED / meta["file"], made)
    return meta


def validate_case(case, folder: Path):
    """(manifest entry, CompletedProcess of ``rocketsheet validate --json --parts ...``)."""
    meta = write_case(case, folder)
    return meta, run_cli_in_process(validate_cmd(meta, folder))
