"""Workbooks written part by part the way Excel 365 writes them: the anchor of a dynamic array
``<c cm="1">`` with ``<f t="array" ref="E2:E6">``, the spilled values as plain cached values,
and ``xl/metadata.xml`` with the XLDAPR dynamic-array property ([MS-XLSX] 2.6.x,
CT_CellMetadata, dynamicArrayProperties; the metadata.xml of a file saved by Excel 365)."""

from __future__ import annotations

import zipfile
from pathlib import Path

MAIN = "http://schemas.openxmlformats.org/spreadsheetml/2006/main"
REL = "http://schemas.openxmlformats.org/officeDocument/2006/relationships"

#: xl/metadata.xml as Excel 365 writes it for a workbook with dynamic arrays.
METADATA = f"""<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<metadata xmlns="{MAIN}" xmlns:xda="http://schemas.microsoft.com/office/spreadsheetml/2017/dynamicarray"><metadataTypes count="1"><metadataType name="XLDAPR" minSupportedVersion="120000" copy="1" pasteAll="1" pasteValues="1" merge="1" splitFirst="1" rowColShift="1" clearFormats="1" clearComments="1" assign="1" coerce="1" cellMeta="1"/></metadataTypes><futureMetadata name="XLDAPR" count="1"><bk><extLst><ext uri="{{bdbb8cdc-fa1e-496e-a857-3c3f30c029c3}}"><xda:dynamicArrayProperties fDynamic="1" fCollapsed="0"/></ext></extLst></bk></futureMetadata><cellMetadata count="1"><bk><rc t="1" v="0"/></bk></cellMetadata></metadata>"""


def cell(ref, body, attrs=""):
    return f'<c r="{ref}"{attrs}>{body}</c>'


def num(ref, x):
    return cell(ref, f"<v>{x!r}</v>")


def string(ref, s):
    return cell(ref, f"<is><t>{s}</t></is>", ' t="inlineStr"')


def formula(ref, text, cached="0", attrs=""):
    return cell(ref, f"<f>{text}</f><v>{cached}</v>", attrs)


def anchor(ref, spill, text, cached="0"):
    return cell(ref, f'<f t="array" ref="{spill}">{text}</f><v>{cached}</v>', ' cm="1"')


def write_excel365(path: Path, rows: dict[int, list[str]], metadata: bool = True) -> Path:
    """A workbook of one sheet "Numerical" with these cells (row -> cell XML), written as
    Excel 365 writes its parts."""
    sheet = "".join(f'<row r="{r}">{"".join(cells)}</row>' for r, cells in sorted(rows.items()))
    parts = {
        "[Content_Types].xml": '<?xml version="1.0" encoding="UTF-8" standalone="yes"?>'
        '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
        '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
        '<Default Extension="xml" ContentType="application/xml"/>'
        '<Override PartName="/xl/workbook.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.sheet.main+xml"/>'
        '<Override PartName="/xl/worksheets/sheet1.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.worksheet+xml"/>'
        '<Override PartName="/xl/metadata.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.sheetMetadata+xml"/>'
        '</Types>',
        "_rels/.rels": f'<?xml version="1.0" encoding="UTF-8" standalone="yes"?>'
        f'<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        f'<Relationship Id="rId1" Type="{REL}/officeDocument" Target="xl/workbook.xml"/>'
        f'</Relationships>',
        "xl/workbook.xml": f'<?xml version="1.0" encoding="UTF-8" standalone="yes"?>'
        f'<workbook xmlns="{MAIN}" xmlns:r="{REL}"><sheets>'
        f'<sheet name="Numerical" sheetId="1" r:id="rId1"/></sheets>'
        f'<calcPr calcId="191029"/></workbook>',
        "xl/_rels/workbook.xml.rels": f'<?xml version="1.0" encoding="UTF-8" standalone="yes"?>'
        f'<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        f'<Relationship Id="rId1" Type="{REL}/worksheet" Target="worksheets/sheet1.xml"/>'
        + (f'<Relationship Id="rId5" Type="{REL}/sheetMetadata" Target="metadata.xml"/>'
           if metadata else "") + '</Relationships>',
        "xl/worksheets/sheet1.xml": f'<?xml version="1.0" encoding="UTF-8" standalone="yes"?>'
        f'<worksheet xmlns="{MAIN}" xmlns:r="{REL}"><sheetData>{sheet}</sheetData></worksheet>',
    }
    if metadata:
        parts["xl/metadata.xml"] = METADATA
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, text in parts.items():
            z.writestr(name, text)
    return path
