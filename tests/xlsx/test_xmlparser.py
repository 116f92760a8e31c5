"""Every XML read goes through one hardened parser (xlsx/xmlparser.py): a part that declares a
document type, an entity or an external entity is refused by the workbook reader, by the
cached-value writer's part walk and by the integrity metadata reader alike."""

from __future__ import annotations

import zipfile

import pytest
from openpyxl import Workbook

from rocketsheet.errors import UnreadableWorkbook, XmlRefused
from rocketsheet.grading.integrity import read_stamp_and_metadata
from rocketsheet.xlsx.cache import sheet_parts
from rocketsheet.xlsx.reader import read_workbook
from rocketsheet.xlsx.xmlparser import parse

#: The classic entity expansion ("billion laughs"), cut short, and an external entity.
LAUGHS = (b'<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol">'
          b'<!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">]>')
EXTERNAL = b'<?xml version="1.0"?><!DOCTYPE x [<!ENTITY e SYSTEM "file:///etc/passwd">]>'
PARAMETER = b'<?xml version="1.0"?><!DOCTYPE x [<!ENTITY % p SYSTEM "http://x/p.dtd"> %p;]>'


@pytest.mark.parametrize("prolog", [LAUGHS, EXTERNAL, PARAMETER])
def test_the_parser_refuses_declarations(prolog):
    with pytest.raises(XmlRefused):
        parse(prolog + b"<a>&lol2;</a>")


def test_the_parser_reads_plain_parts():
    seen = []
    parse(b'<a x="1"><b>t</b></a>', lambda tag, attrs: seen.append((tag, attrs)))
    assert seen == [("a", {"x": "1"}), ("b", {})]


def _workbook_with(tmp_path, part: str, prolog: bytes):
    """A valid workbook whose ``part`` is rewritten to start with ``prolog``."""
    src = tmp_path / "src.xlsx"
    wb = Workbook()
    wb.active["A1"] = "=1+1"
    wb.save(src)
    out = tmp_path / "crafted.xlsx"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(out, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == part:
                body = data.split(b"?>", 1)[1] if data.startswith(b"<?xml") else data
                data = prolog + body
            zout.writestr(item, data)
    return out


@pytest.mark.parametrize("prolog", [LAUGHS, EXTERNAL])
def test_reader_writer_and_integrity_refuse_alike(tmp_path, prolog):
    path = _workbook_with(tmp_path, "xl/workbook.xml", prolog)
    with pytest.raises(UnreadableWorkbook, match="entity declarations"):
        read_workbook(path)
    with zipfile.ZipFile(path) as z, pytest.raises(XmlRefused):
        sheet_parts(z)
    _, meta = read_stamp_and_metadata(path)
    assert meta.document_id == ""


def test_integrity_reads_no_metadata_from_a_refused_part(tmp_path):
    path = _workbook_with(tmp_path, "docProps/core.xml", EXTERNAL)
    _, meta = read_stamp_and_metadata(path)
    assert meta.creator == "" and meta.created == ""
    plain = _workbook_with(tmp_path, "docProps/app.xml", b"")
    _, meta = read_stamp_and_metadata(plain)
    assert meta.created != ""                      # openpyxl writes the creation time
