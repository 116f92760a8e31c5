"""Parts of a workbook written or edited by hand: a worksheet part around given cells, and a
cached value written into a formula cell of a saved file (a stale cache)."""

from __future__ import annotations

import re
import shutil
import zipfile

NS = 'xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main"'


def part(cells: str, ns: str = NS, root: str = "worksheet") -> bytes:
    return (f'<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\n<{root} {ns}>'
            f"<sheetData>{cells}</sheetData></{root}>").encode()


def tamper_cached(path, ref, value):
    """Write a cached value <v> into a formula cell of the first sheet (by editing the XML)."""
    tmp = path.with_suffix(".tmp")
    with zipfile.ZipFile(path) as zin, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "xl/worksheets/sheet1.xml":
                text = data.decode()
                text = re.sub(rf'(<c r="{ref}"[^>]*>\s*<f>[^<]*</f>)(\s*<v>[^<]*</v>|\s*<v\s*/>)?',
                              rf"\1<v>{value}</v>", text)
                data = text.encode()
            zout.writestr(item, data)
    shutil.move(tmp, path)
