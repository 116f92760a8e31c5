"""The A1 grammar is written once (engine/address.py); every pattern that finds addresses in
longer text is held here to the address module and to the formula parser.

Expected positions are worked out by hand from the A1 rules (column letters in base 26, A = 1;
the row as written), never taken from the code under test."""

from __future__ import annotations

from pathlib import Path

import pytest

from rocketsheet.engine.address import cell_ref, col_index, col_letter, parse_range, parse_ref
from rocketsheet.engine.shapes import shape_key
from rocketsheet.engine.parse import parse
from rocketsheet.grading.formula import refs
from rocketsheet.xlsx.reader import WorkbookData, resolve_name
from rocketsheet.xlsx.sheet import SheetData, parse_sheet


@pytest.mark.parametrize("letters, n", [("A", 1), ("Z", 26), ("AA", 27), ("AZ", 52),
                                        ("BA", 53), ("ZZ", 702), ("AAA", 703),
                                        ("XFD", 16384), ("xfd", 16384)])
def test_columns(letters, n):
    assert col_index(letters) == n
    assert col_letter(n) == letters.upper()


@pytest.mark.parametrize("text, rc", [("B6", (6, 2)), ("$B$6", (6, 2)), ("b$6", (6, 2)),
                                      (" AA10 ", (10, 27)), ("XFD1048576", (1048576, 16384))])
def test_parse_ref(text, rc):
    assert parse_ref(text) == rc


@pytest.mark.parametrize("text", ["", "B", "6", "B6:C7", "ABCD1", "B-6", "Sheet!B6", "B٣"])
def test_parse_ref_refuses(text):
    with pytest.raises(ValueError):
        parse_ref(text)


@pytest.mark.parametrize("text, expected", [
    ("Numerical!$B$6", ("Numerical", 6, 2, 6, 2)),
    ("'My sheet'!$B$6:$B$9", ("My sheet", 6, 2, 9, 2)),
    ("'It''s'!A1:c3", ("It's", 1, 1, 3, 3)),
    ("B6:A1", (None, 6, 2, 1, 1)),                  # the corners as written
    ("Sheet 1!D4", ("Sheet 1", 4, 4, 4, 4)),
])
def test_parse_range(text, expected):
    assert parse_range(text) == expected


@pytest.mark.parametrize("text", ["Sheet!", "Sheet!B", "'Sheet!B6", "B6:", "A:A", "1:3"])
def test_parse_range_refuses(text):
    with pytest.raises(ValueError):
        parse_range(text)


# ------------------------------------------------------------------------------------------
# The patterns inside formula text: the parser, the shape keys and grading's reference finder
# find the same cells.

FORMULAS = [
    ("=B6+C7*$D$8", [(6, 2), (7, 3), (8, 4)]),
    ("=b6+c$7", [(6, 2), (7, 3)]),
    ("=Numerical!B6+'My sheet'!$AA$10", [(6, 2), (10, 27)]),
    ('="A1"&B2', [(2, 2)]),                              # no address inside a string
    ("=LOG10(B2)+ATAN2(C3,D4)+DEC2BIN(E5)", [(2, 2), (3, 3), (4, 4), (5, 5)]),
    ("=1E5+B2", [(2, 2)]),
    ("=SUM(B2:C3)", [(2, 2), (3, 3)]),
]


def _parsed_cells(tree) -> list:
    out = []
    stack = [tree]
    while stack:
        n = stack.pop()
        if not isinstance(n, tuple) or not n:
            continue
        if n[0] == "ref":
            out += [(n[2], n[3]), (n[4], n[5])]
            continue
        for x in (n if isinstance(n[0], tuple) else n[1:]):
            if isinstance(x, tuple):
                stack.append(x)
    return sorted(set(out))


def _keyed_cells(key, row: int, col: int) -> list:
    """The cells a shape key marks, made absolute again."""
    out = []
    for i in range(1, len(key), 5):
        c = key[i + 1] if key[i] else key[i + 1] + col
        r = key[i + 3] if key[i + 2] else key[i + 3] + row
        out.append((r, c))
    return sorted(set(out))


@pytest.mark.parametrize("text, cells", FORMULAS)
def test_parser_finds_the_cells(text, cells):
    assert _parsed_cells(parse(text)) == sorted(cells)


@pytest.mark.parametrize("text, cells", FORMULAS)
def test_shape_keys_find_what_the_parser_finds(text, cells):
    key = shape_key(text, 20, 9)
    assert _keyed_cells(key, 20, 9) == sorted(cells)


@pytest.mark.parametrize("text, cells", FORMULAS)
def test_grading_finds_what_the_parser_finds(text, cells):
    sheets = {t: SheetData(t) for t in ("Numerical", "My sheet", "S")}
    wb = WorkbookData(Path("x.xlsx"), sheets, {})
    found = set()
    for ref in refs(wb, "S", text):
        found |= {(ref.r1, ref.c1), (ref.r2, ref.c2)}
    assert sorted(found) == sorted(cells)


def test_defined_names_resolve_through_parse_range():
    wb = WorkbookData(Path("x.xlsx"), {"Data": SheetData("Data")},
                      {"CD": "Data!$B$6", "CURVE": "'Data'!$A$2:$A$40", "EXT": "[1]Data!$A$1",
                       "K": "0.75"})
    assert resolve_name(wb, "cd") == ("Data", 6, 2, 6, 2)
    assert resolve_name(wb, "CURVE") == ("Data", 2, 1, 40, 1)
    assert resolve_name(wb, "EXT") is None          # another file's cell: never resolved
    assert resolve_name(wb, "K") is None            # a constant, no cell


# ------------------------------------------------------------------------------------------
# The cell addresses of a worksheet part: both readers place each cell where parse_ref does.

@pytest.mark.parametrize("reader", ["fast", "xml"])
def test_sheet_readers_place_cells_as_parse_ref(reader):
    refs_ = ["A1", "B7", "Z26", "AA27", "XFD1048576"]
    cells = "".join(f'<c r="{r}"><v>{i}</v></c>' for i, r in enumerate(refs_))
    part = (f'<worksheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main">'
            f'<sheetData><row r="1">{cells}</row></sheetData></worksheet>').encode()
    sd = parse_sheet(part, "S", [], reader=reader)
    assert {k: v for k, v in sd.constants.items()} == \
        {parse_ref(r): float(i) for i, r in enumerate(refs_)}
    assert [cell_ref(*parse_ref(r)) for r in refs_] == refs_
