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


def charts_per_sheet(path) -> dict:
    """{sheet name: the charts its drawing holds}, read from the saved file's parts (the
    workbook's sheets, each sheet's drawing relationship, the drawing's chart relationships)."""
    import posixpath
    from xml.etree import ElementTree

    rel_ns = "{http://schemas.openxmlformats.org/package/2006/relationships}Relationship"
    r_id = "{http://schemas.openxmlformats.org/officeDocument/2006/relationships}id"

    def rels(z, part):
        folder, name = posixpath.split(part)
        rel_part = posixpath.join(folder, "_rels", name + ".rels")
        if rel_part not in z.namelist():
            return {}
        root = ElementTree.fromstring(z.read(rel_part))
        return {r.get("Id"): (r.get("Type").rsplit("/", 1)[1], posixpath.normpath(
                    posixpath.join(folder, r.get("Target"))).lstrip("/"))   # "/xl/..." too
                for r in root.iter(rel_ns)}

    with zipfile.ZipFile(path) as z:
        book = ElementTree.fromstring(z.read("xl/workbook.xml"))
        book_rels = rels(z, "xl/workbook.xml")
        out = {}
        for sheet in book.iter("{http://schemas.openxmlformats.org/spreadsheetml/2006/main}sheet"):
            part = book_rels[sheet.get(r_id)][1]
            drawings = [t for kind, t in rels(z, part).values() if kind == "drawing"]
            out[sheet.get("name")] = sum(1 for d in drawings for kind, _ in rels(z, d).values()
                                         if kind == "chart")
        return out
