"""Headless LibreOffice for the corpus: re-save workbooks as a team's LibreOffice would, or
recalculate them to read LibreOffice's values. A throw-away profile per call; recalculation on
load forced through that profile's settings."""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

_XCU = """<?xml version="1.0" encoding="UTF-8"?>
<oor:items xmlns:oor="http://openoffice.org/2001/registry"
 xmlns:xs="http://www.w3.org/2001/XMLSchema" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="OOXMLRecalcMode" oor:op="fuse"><value>0</value></prop></item>
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="ODFRecalcMode" oor:op="fuse"><value>0</value></prop></item>
</oor:items>
"""


def convert(soffice: str, files: list[Path], outdir: Path, timeout: float = 240) -> list[Path]:
    """Open each file in LibreOffice (recalculating every formula) and save it as .xlsx in
    ``outdir``, same base name. Returns the new paths."""
    outdir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="hs-lo-") as prof:
        user = Path(prof) / "user"
        user.mkdir()
        (user / "registrymodifications.xcu").write_text(_XCU)
        cmd = [soffice, f"-env:UserInstallation=file://{prof}", "--headless", "--norestore",
               "--convert-to", "xlsx:Calc MS Excel 2007 XML", "--outdir", str(outdir),
               *map(str, files)]
        subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)
    out = [outdir / (f.stem + ".xlsx") for f in files]
    missing = [p.name for p in out if not p.exists()]
    if missing:
        raise RuntimeError(f"LibreOffice did not convert {missing}")
    return out
