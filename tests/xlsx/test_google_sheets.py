"""A workbook as Google Sheets exports it reads and evaluates: its own part names and styles,
shared and inline strings, numbers written as "4.0", and formula cells with no cached value.

The parts follow a Google Sheets .xlsx download (File > Download > Microsoft Excel): the
workbook's sheets with ``state="visible"``, a styles part of its own, ``<f>`` without
``<v>`` for cells it did not compute on export. Expected values are worked out by hand.
"""

from __future__ import annotations

import zipfile

from rocketsheet.engine.core import evaluate
from rocketsheet.xlsx.reader import read_workbook

MAIN = "http://schemas.openxmlformats.org/spreadsheetml/2006/main"
REL = "http://schemas.openxmlformats.org/officeDocument/2006/relationships"
PKG = "http://schemas.openxmlformats.org/package/2006/relationships"


def _google_export(path):
    sheet = (f'<worksheet xmlns="{MAIN}" xmlns:r="{REL}"><sheetPr><outlinePr summaryBelow="0" '
             'summaryRight="0"/></sheetPr><sheetFormatPr customHeight="1" defaultColWidth="12.63"'
             ' defaultRowHeight="15.75"/><sheetData>'
             '<row r="1"><c r="A1" s="1" t="s"><v>0</v></c><c r="B1" s="2"><v>0.05</v></c></row>'
             '<row r="2"><c r="A2" s="1" t="inlineStr"><is><t>mass (kg)</t></is></c>'
             '<c r="B2" s="2"><v>4.0</v></c></row>'
             '<row r="3"><c r="A3" s="1" t="s"><v>1</v></c><c r="B3" s="3"><f>B2*B1</f></c>'
             '<c r="C3" s="3"><f>B3+1</f><v>1.2</v></c>'
             '<c r="D3" s="1" t="str"><f>IF(B3&gt;0,"up","down")</f></c></row>'
             '</sheetData><drawing r:id="rId1"/></worksheet>')
    parts = {
        "[Content_Types].xml": '<?xml version="1.0" ?><Types xmlns="http://schemas.openxmlformats.'
        'org/package/2006/content-types"><Default ContentType="application/xml" Extension="xml"/>'
        '<Default ContentType="application/vnd.openxmlformats-package.relationships+xml" '
        'Extension="rels"/><Override ContentType="application/vnd.openxmlformats-officedocument.'
        'spreadsheetml.worksheet+xml" PartName="/xl/worksheets/sheet1.xml"/><Override ContentType='
        '"application/vnd.openxmlformats-officedocument.spreadsheetml.sharedStrings+xml" '
        'PartName="/xl/sharedStrings.xml"/><Override ContentType="application/vnd.openxmlformats-'
        'officedocument.spreadsheetml.styles+xml" PartName="/xl/styles.xml"/><Override ContentType'
        '="application/vnd.openxmlformats-officedocument.spreadsheetml.sheet.main+xml" PartName='
        '"/xl/workbook.xml"/></Types>',
        "_rels/.rels": f'<?xml version="1.0" ?><Relationships xmlns="{PKG}"><Relationship '
        f'Id="rId1" Target="xl/workbook.xml" Type="{REL}/officeDocument"/></Relationships>',
        "xl/workbook.xml": f'<?xml version="1.0" ?><workbook xmlns="{MAIN}" xmlns:r="{REL}">'
        '<workbookPr/><sheets><sheet state="visible" name="Rocket" sheetId="1" r:id="rId4"/>'
        '</sheets><definedNames/><calcPr/></workbook>',
        "xl/_rels/workbook.xml.rels": f'<?xml version="1.0" ?><Relationships xmlns="{PKG}">'
        f'<Relationship Id="rId1" Type="{REL}/styles" Target="styles.xml"/>'
        f'<Relationship Id="rId2" Type="{REL}/sharedStrings" Target="sharedStrings.xml"/>'
        f'<Relationship Id="rId4" Type="{REL}/worksheet" Target="worksheets/sheet1.xml"/>'
        '</Relationships>',
        "xl/sharedStrings.xml": f'<?xml version="1.0" ?><sst xmlns="{MAIN}" count="2" '
        'uniqueCount="2"><si><t>dt (s)</t></si><si><t>impulse</t></si></sst>',
        "xl/styles.xml": f'<?xml version="1.0" ?><styleSheet xmlns="{MAIN}" xmlns:x14ac="http://'
        'schemas.microsoft.com/office/spreadsheetml/2009/9/ac"><fonts count="1"><font><sz val="10.0"'
        '/><color rgb="FF000000"/><name val="Arial"/><scheme val="minor"/></font></fonts>'
        '<fills count="2"><fill><patternFill patternType="none"/></fill><fill><patternFill '
        'patternType="lightGray"/></fill></fills><borders count="1"><border/></borders>'
        '<cellStyleXfs count="1"><xf borderId="0" fillId="0" fontId="0" numFmtId="0" '
        'applyAlignment="1" applyFont="1"/></cellStyleXfs><cellXfs count="4"><xf borderId="0" '
        'fillId="0" fontId="0" numFmtId="0" xfId="0"/><xf borderId="0" fillId="0" fontId="0" '
        'numFmtId="0" xfId="0" applyFont="1"/><xf borderId="0" fillId="0" fontId="0" numFmtId="0"'
        ' xfId="0"/><xf borderId="0" fillId="0" fontId="0" numFmtId="0" xfId="0"/></cellXfs>'
        '<cellStyles count="1"><cellStyle xfId="0" name="Normal" builtinId="0"/></cellStyles>'
        '<dxfs count="0"/></styleSheet>',
        "xl/worksheets/sheet1.xml": sheet,
    }
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, text in parts.items():
            z.writestr(name, text)
    return path


def test_a_google_sheets_export_reads_and_evaluates(tmp_path):
    wb = read_workbook(_google_export(tmp_path / "google.xlsx"))
    sd = wb.sheets["Rocket"]
    assert sd.constants[(1, 1)] == "dt (s)" and sd.constants[(2, 1)] == "mass (kg)"
    assert sd.constants[(2, 2)] == 4.0 and sd.constants[(3, 1)] == "impulse"
    assert sd.formulas[(3, 2)] == "=B2*B1" and sd.cached[(3, 2)] is None   # no cached value
    ev = evaluate(wb)
    assert ev.get("Rocket", 3, 2) == 4.0 * 0.05
    assert ev.get("Rocket", 3, 3) == 4.0 * 0.05 + 1
    assert ev.get("Rocket", 3, 4) == "up"
    assert not ev.fell_back
