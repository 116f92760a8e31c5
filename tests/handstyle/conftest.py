"""The hand-style corpus, generated once per session, and every file validated once.

The corpus tests read ``validated`` (one ``rocketsheet validate --json --parts ...`` run per
file, run two at a time) and assert per file, so a failure names the layout it comes from.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

# The validator's names for the parts of the assignment (README: Simplified, Numerical, Field
# Log, Fehskens-Malewicki, Web Numerical, Comparison). Change them here, in one place, if the
# `--parts` option spells them otherwise.
PART_TOKENS = {"simplified": "simplified", "numerical": "numerical", "fieldlog": "fieldlog",
               "fm": "fm", "web": "web", "comparison": "comparison"}


def parts_arg(parts) -> str:
    return ",".join(PART_TOKENS[p] for p in parts)


def _cli() -> str:
    beside = Path(sys.executable).parent / "rocketsheet"
    exe = str(beside) if beside.exists() else shutil.which("rocketsheet")
    assert exe, "the rocketsheet console script is not on PATH"
    return exe


def _soffice() -> str | None:
    return shutil.which("soffice") or shutil.which("libreoffice")


def build_and_validate(out: Path, cases) -> dict:
    """Write ``cases`` into ``out``, re-save the LibreOffice ones when LibreOffice is present,
    validate each; return {case id: (meta, CompletedProcess | None)} (None: not validated)."""
    import generate
    import hs_libreoffice as lo

    metas = generate.write(out, cases)
    exe = _soffice()
    lo_files = [out / m["file"] for m in metas if m["lo_resave"]]
    resaved = set()
    if lo_files and exe:
        src = out / "before-libreoffice"
        src.mkdir()
        moved = []
        for f in lo_files:
            shutil.move(f, src / f.name)
            moved.append(src / f.name)
        lo.convert(exe, moved, out)
        resaved = {f.name for f in lo_files}
    elif lo_files and os.environ.get("ROCKETSHEET_REQUIRE_LIBREOFFICE") == "1":
        pytest.fail("LibreOffice (soffice) is required here but is not installed")
    cli = _cli()

    def run(meta):
        if meta["lo_resave"] and meta["file"] not in resaved:
            return meta["id"], (meta, None)
        cmd = [cli, "validate", "--json", "--parts", parts_arg(meta["parts"]),
               str(out / meta["file"])]
        return meta["id"], (meta, subprocess.run(cmd, capture_output=True, text=True,
                                                 timeout=120))
    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(run, metas))


@pytest.fixture(scope="session")
def validated(tmp_path_factory):
    import generate
    return build_and_validate(tmp_path_factory.mktemp("handstyle"), generate.cases())


@pytest.fixture(scope="session")
def validated_holdout(tmp_path_factory):
    import holdout
    return build_and_validate(tmp_path_factory.mktemp("handstyle-holdout"), holdout.cases())

