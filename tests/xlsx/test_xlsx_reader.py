"""The two sheet readers (regular expressions, expat) read the same cells from crafted parts,
and the fast one stays linear on malformed XML."""

from __future__ import annotations

import subprocess
import sys

import pytest

from batchcorpus import quadratic
from xlsxparts import NS, part
from rocketsheet.errors import UnreadableWorkbook
from rocketsheet.errors import SheetFallback
from rocketsheet.xlsx.sheet import parse_sheet




SHARED = ["zero", "Apogee (m)"]

#: name: (sheet part, the cells it holds as {(row, col): value}, formulas as {(row, col): text})
CASES = {
    "plain": (part('<row r="1"><c r="A1"><v>1.5</v></c><c r="B1" t="s"><v>1</v></c>'
                   '<c r="C1" t="b"><v>1</v></c><c r="D1" t="str"><v>x</v></c></row>'),
              {(1, 1): 1.5, (1, 2): "Apogee (m)", (1, 3): True, (1, 4): "x"}, {}),
    "cell with no attributes is the next column": (
        part('<row r="2"><c r="A2"><v>1</v></c><c><v>2</v></c><c><v>3</v></c></row>'),
        {(2, 1): 1.0, (2, 2): 2.0, (2, 3): 3.0}, {}),
    "no addresses at all": (
        part('<row><c><v>7</v></c></row><row><c/><c><v>8</v></c></row>'),
        {(1, 1): 7.0, (2, 2): 8.0}, {}),
    "rich inline string, several runs": (
        part('<row r="1"><c r="A1" t="inlineStr"><is><r><rPr><b/><sz val="11"/></rPr>'
             '<t>Apogee</t></r><r><t xml:space="preserve"> (m)</t></r></is></c></row>'),
        {(1, 1): "Apogee (m)"}, {}),
    "inline string with a phonetic run": (
        part('<row r="1"><c r="A1" t="inlineStr"><is><t>Apogee (m)</t>'
             '<rPh sb="0" eb="1"><t>HIDDEN</t></rPh><phoneticPr fontId="1"/></is></c></row>'),
        {(1, 1): "Apogee (m)"}, {}),
    "plain inline string": (
        part('<row r="1"><c r="A1" t="inlineStr"><is><t>Apogee (m)</t></is></c></row>'),
        {(1, 1): "Apogee (m)"}, {}),
    "entities, character references and line ends": (
        part('<row r="1"><c r="A1" t="inlineStr"><is><t>a&amp;b&lt;c&#10;d&#x41;\r\ne</t>'
             '</is></c><c r="B1"><f>IF(A1&lt;&gt;"",1,0)</f><v>1</v></c></row>'),
        {(1, 1): "a&b<c\ndA\ne"}, {(1, 2): '=IF(A1<>"",1,0)'}),
    "shared formulas": (
        part('<row r="1"><c r="A1"><v>1</v></c><c r="B1"><f t="shared" ref="B1:B3" si="0">'
             'A1*2</f><v>2</v></c></row><row r="2"><c r="B2"><f t="shared" si="0"/><v>4</v>'
             '</c></row><row r="3"><c r="B3"><f t="shared" si="0"/></c></row>'),
        {(1, 1): 1.0}, {(1, 2): "=A1*2", (2, 2): "=A2*2", (3, 2): "=A3*2"}),
    "empty value element and empty formula": (
        part('<row r="1"><c r="A1"><f>1+1</f><v/></c><c r="B1" t="str"><f>""</f><v></v></c>'
             '<c r="C1"><f/><v>3</v></c></row>'),
        {(1, 3): 3.0}, {(1, 1): "=1+1", (1, 2): '=""'}),
    "namespace prefix": (
        part('<x:row r="1"><x:c r="A1" t="inlineStr"><x:is><x:t>Apogee (m)</x:t></x:is></x:c>'
             '<x:c r="B1"><x:f>A1</x:f></x:c></x:row>',
             ns='xmlns:x="http://schemas.openxmlformats.org/spreadsheetml/2006/main"',
             root="x:worksheet"),
        {(1, 1): "Apogee (m)"}, {(1, 2): "=A1"}),
    "single-quoted and spaced attributes": (
        part("<row r='1'><c r='A1' t='s'><v>1</v></c><c r = \"B1\" t = \"str\"><v>y</v></c>"
             "</row>"),
        {(1, 1): "Apogee (m)", (1, 2): "y"}, {}),
    "an attribute value holding >": (
        part('<row r="1"><c r="A1" foo="a>b" t="s"><v>1</v></c></row>'),
        {(1, 1): "Apogee (m)"}, {}),
    "unknown child element": (
        part('<row r="1"><c r="A1"><v>5</v><extLst><ext uri="x"/></extLst></c></row>'),
        {(1, 1): 5.0}, {}),
    "error and date values": (
        part('<row r="1"><c r="A1" t="e"><v>#N/A</v></c><c r="B1" t="d"><v>2024-01-01</v>'
             '</c></row>'),
        None, {}),
}


def _cells(sd):
    return {"formulas": sd.formulas, "constants": {k: str(v) for k, v in sd.constants.items()},
            "cached": {k: str(v) for k, v in sd.cached.items()}, "max": (sd.max_row, sd.max_col)}


@pytest.mark.parametrize("name", sorted(CASES))
def test_both_readers_read_the_same_cells(name):
    raw, constants, formulas = CASES[name]
    auto = parse_sheet(raw, "S", SHARED)
    xml = parse_sheet(raw, "S", SHARED, reader="xml")
    assert _cells(auto) == _cells(xml)
    if constants is not None:
        assert auto.constants == constants
    assert auto.formulas == formulas


def test_fast_reader_really_reads_the_common_parts():
    """The crafted parts an Excel-like writer produces go through the fast path itself (so the
    comparison above compares two readers, not the expat reader with itself)."""
    for name in ("plain", "rich inline string, several runs", "plain inline string",
                 "entities, character references and line ends", "shared formulas",
                 "empty value element and empty formula", "namespace prefix"):
        parse_sheet(CASES[name][0], "S", SHARED, reader="fast")
    for name in ("cell with no attributes is the next column", "unknown child element",
                 "single-quoted and spaced attributes"):
        with pytest.raises(SheetFallback):
            parse_sheet(CASES[name][0], "S", SHARED, reader="fast")


def test_malformed_part_is_refused_by_both():
    raw = part('<row r="1"><c r="A1"><v>1</v></c>' + '<c r="ZZ9">' * 50 + "</row>")
    from xml.parsers.expat import ExpatError
    for reader in ("auto", "xml"):
        with pytest.raises(ExpatError):
            parse_sheet(raw, "S", SHARED, reader=reader)


_READ = r"""
import sys
from rocketsheet.xlsx.reader import read_workbook
from rocketsheet.errors import UnreadableWorkbook
try:
    read_workbook(sys.argv[1]); print("read")
except UnreadableWorkbook as e:
    print(e)
"""


@pytest.mark.slow
def test_quadratic_file_refused(tmp_path):
    """A file whose parse was quadratic (79 s) is refused. The child's time limit is only a
    guard against a hang, loose on purpose (a shared machine): the speed is no claim here."""
    path = quadratic(tmp_path / "quadratic.xlsx")
    out = subprocess.run([sys.executable, "-c", _READ, str(path)], capture_output=True,
                         text=True, timeout=120)
    assert "cannot be read as a workbook" in out.stdout, (out.stdout, out.stderr[-300:])
    with pytest.raises(UnreadableWorkbook, match="ExpatError"):
        from rocketsheet.xlsx.reader import read_workbook
        read_workbook(path)
