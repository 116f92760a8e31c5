"""LibreOffice, headless: the real spreadsheet engine we check against, and the .ods reader.

Each call runs ``soffice`` with a private, throw-away user profile whose settings force a full
recalculation of every formula on load (OOXML and ODF), so the values read back are
LibreOffice's own, never the cached values stored in the file.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

from ..errors import LibreOfficeFailed, LibreOfficeMissing

_RECALC_ALWAYS = """<?xml version="1.0" encoding="UTF-8"?>
<oor:items xmlns:oor="http://openoffice.org/2001/registry"
 xmlns:xs="http://www.w3.org/2001/XMLSchema" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="OOXMLRecalcMode" oor:op="fuse"><value>0</value></prop></item>
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="ODFRecalcMode" oor:op="fuse"><value>0</value></prop></item>
</oor:items>
"""

#: ... and formula groups calculated on one thread. LibreOffice 7.4's threaded group calculation
#: races on a time-step table whose rows read each other across columns (a density column
#: that the drag reads, from the height of the row before): on one .ods of Figure 31's scheme
#: it left #VALUE! in 1 to 20 cells, a different number each run, where one thread gives none.
#: A file we convert or cross-check must get LibreOffice's values, not a race's.
_ONE_THREAD = _RECALC_ALWAYS.replace("</oor:items>", """\
<item oor:path="/org.openoffice.Office.Calc/Formula/Calculation"><prop oor:name="UseThreadedCalculationForFormulaGroups" oor:op="fuse"><value>false</value></prop></item>
</oor:items>""")


def soffice() -> str:
    exe = shutil.which("soffice") or shutil.which("libreoffice")
    if exe is None:
        raise LibreOfficeMissing("LibreOffice (soffice) is not installed; on Debian: "
                                 "apt-get install libreoffice-calc-nogui")
    return exe


def convert(src: str | Path, outdir: str | Path, to: str = "xlsx", timeout_s: float = 180) -> Path:
    """Open ``src`` in LibreOffice, recalculate everything, and save it as ``to`` in ``outdir``
    (as ``<stem>.recalc.<ext>``)."""
    return convert_many([src], outdir, to, timeout_s)[0]


def convert_many(srcs: list, outdir: str | Path, to: str = "xlsx",
                 timeout_s: float = 600) -> list[Path]:
    """:func:`convert` for several files in one LibreOffice run (one start-up, not one per
    file); outputs in ``outdir`` as ``<stem>.recalc.<ext>``, in the order of ``srcs``."""
    srcs = [Path(s).resolve() for s in srcs]
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    ext = to.split(":")[0]
    with tempfile.TemporaryDirectory(prefix="rocketsheet-lo-") as profile:
        user = Path(profile) / "user"
        user.mkdir()
        (user / "registrymodifications.xcu").write_text(_ONE_THREAD)
        # Convert copies under neutral names, so that an output of the same stem as an input
        # can never overwrite the input.
        work = Path(profile) / "in"
        work.mkdir()
        copies = []
        for i, src in enumerate(srcs):
            copy = work / f"book{i}{src.suffix.lower()}"
            shutil.copyfile(src, copy)
            copies.append(copy)
        cmd = [soffice(), f"-env:UserInstallation={Path(profile).as_uri()}", "--headless",
               "--norestore", "--nolockcheck", "--convert-to", to, "--outdir", str(work / "out"),
               *map(str, copies)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
        targets = []
        for i, src in enumerate(srcs):
            produced = work / "out" / f"book{i}.{ext}"
            if proc.returncode != 0 or not produced.exists():
                raise LibreOfficeFailed(f"LibreOffice could not convert {src.name}: "
                                   f"{(proc.stderr or proc.stdout).strip()[:200]}")
            target = outdir / f"{src.stem}.recalc.{ext}"
            shutil.move(str(produced), target)
            targets.append(target)
    return targets


def values_of(converted: str | Path) -> dict[str, dict[str, object]]:
    """Every cell value of a file LibreOffice saved: {sheet: {"B6": value}}."""
    from openpyxl import load_workbook
    wb = load_workbook(converted, data_only=True, read_only=True)
    values: dict[str, dict[str, object]] = {}
    for ws in wb.worksheets:
        sheet: dict[str, object] = {}
        for row in ws.iter_rows():
            for c in row:
                if c.value is not None and hasattr(c, "coordinate"):
                    sheet[c.coordinate] = c.value
        values[ws.title] = sheet
    wb.close()
    return values


def recalculated_values(src: str | Path, workdir: str | Path) -> dict[str, dict[str, object]]:
    """Every cell value after LibreOffice's recalculation: {sheet: {"B6": value}}."""
    return values_of(convert(src, workdir, "xlsx"))
