"""Helpers of the course tests: a roster, its built files, and re-saved student copies."""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

SECRET = b"course-secret-for-the-tests-0123456789"


def roster_text(n: int) -> str:
    """n teams, each with its own rest mass (kg) and drag coefficient."""
    rows = ["team,name,rest-mass,drag-coefficient,rocket_id"]
    for i in range(1, n + 1):
        rows.append(f"t{i:02d},Team {i},{0.200 + 0.003 * i:.3f},{0.80 + 0.01 * i:.2f},"
                    f"{'W' + str(i) if i <= 13 else ''}")
    return "\n".join(rows) + "\n"


def patch_zip(src: Path, dst: Path, strings: dict[str, str] | None = None,
              last_by: str | None = None, modified: str | None = None,
              parts: dict[str, tuple[str, str]] | None = None) -> Path:
    """Copy a workbook, replacing text cells (shared or inline strings), the last-saved-by and the save time (as a
    student's Excel would leave them), and any text in named parts."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            data = zin.read(info.filename)
            if strings and (info.filename == "xl/sharedStrings.xml" or
                            info.filename.startswith("xl/worksheets/sheet")):
                text = data.decode("utf-8")
                for a, b in strings.items():
                    text = text.replace(f">{a}<", f">{b}<")
                data = text.encode("utf-8")
            if info.filename == "docProps/core.xml" and (last_by or modified):
                text = data.decode("utf-8")
                if modified:
                    text = re.sub(r"(<dcterms:modified[^>]*>)[^<]*(</dcterms:modified>)",
                                  rf"\g<1>{modified}\g<2>", text)
                if last_by:
                    text = re.sub(r"<cp:lastModifiedBy>[^<]*</cp:lastModifiedBy>", "", text)
                    text = text.replace("</cp:coreProperties>",
                                        f"<cp:lastModifiedBy>{last_by}</cp:lastModifiedBy>"
                                        "</cp:coreProperties>")
                data = text.encode("utf-8")
            if parts and info.filename in parts:
                a, b = parts[info.filename]
                data = data.replace(a.encode(), b.encode())
            zout.writestr(info, data)
    return dst
