"""The fast sheet reader's one-step path for plain cells (``<c r=.. s=.. t=..><f/><v/></c>``)
reads what the expat reader reads, on each border of the plain form and on random mixes of
plain and other cells."""

from __future__ import annotations

import random
import re

import pytest

from rocketsheet.xlsx.sheet import RX_ANY_CELL, RX_CELL, RX_PLAIN, parse_sheet

NS = 'xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main"'
SHARED = ["zero", "Apogee (m)", "a&b"]


def part(cells: str) -> bytes:
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<worksheet {NS}><sheetData>'
            f'<row r="1">{cells}</row></sheetData></worksheet>').encode()


def _cells(sd):
    return {"formulas": sd.formulas,
            "constants": {k: (type(v).__name__, str(v)) for k, v in sd.constants.items()},
            "cached": {k: (type(v).__name__, str(v)) for k, v in sd.cached.items()},
            "arrays": sorted(sd.array_formulas), "max": (sd.max_row, sd.max_col)}


#: (cell XML, whether it is a plain cell)
BORDERS = [
    ('<c r="A1"><v>1.5</v></c>', True),
    ('<c r="B1" s="3"><f>A1*2</f><v>3</v></c>', True),
    ('<c r="C1" s="3" t="n"><f>IF(A1&gt;0,1,0)</f><v>1</v></c>', True),
    ('<c r="D1" t="s"><v>1</v></c>', True),
    ('<c r="E1" t="b"><v>1</v></c>', True),
    ('<c r="F1" t="e"><f>1/0</f><v>#DIV/0!</v></c>', True),
    ('<c r="G1" t="str"><f>"a"&amp;"b"</f><v>ab</v></c>', True),
    ('<c r="H1" t="str"><f>"x"</f><v>a&amp;b&#10;c</v></c>', True),
    ('<c r="I1" s="2"/>', True),
    ('<c r="J1" s="2"></c>', True),
    ('<c r="K1"><f>A1>0</f><v>1</v></c>', True),                # ">" raw in text
    ('<c r="L1"><f>   </f><v>4</v></c>', True),                # a blank formula: a number
    ('<c r="M1" t="inlineStr"><v>typed</v></c>', True),
    ('<c r="N1"><v>not a number</v></c>', True),
    ('<c r="O1" t="str"><f>""</f></c>', True),
    ('<c r="P1"><f>1+1</f></c>', True),
    ('<c r="Q1" t="d"><v>2024-01-01</v></c>', True),
    ('<c r="AB1"><f>A1\r\n+1</f><v>2</v></c>', True),
    ('<c r="AC1"><f>A1+1</f><v /></c>', True),               # openpyxl: no cached value
    ('<c r="AD1" t="str"><f>"x"</f><v/></c>', True),
    ('<c r="AE1"><v /></c>', True),
    ('<c r="AF1" t="str"><v/></c>', True),
    # not plain: handed to the general pattern (or to expat)
    ('<c r="A2" t="n" s="3"><v>1</v></c>', False),           # attribute order
    ('<c r="B2"><f></f><v>3</v></c>', False),                # empty <f>
    ('<c r="C2"><v></v></c>', False),                        # empty <v>
    ('<c r="D2"><v  /></c>', False),
    ('<c r="E2"><f t="shared" ref="E2:E3" si="0">A1</f><v>1</v></c>', False),
    ('<c r="F2"><f t="array" ref="F2">SUM(A1:B1)</f><v>1</v></c>', False),
    ('<c r="G2" t="inlineStr"><is><t>Apogee</t></is></c>', False),
    ('<c r="H2" cm="1"><v>1</v></c>', False),                # another attribute
    ('<c r="I2"> <v>1</v></c>', False),                      # white space
    ('<c r="J2"><v>1</v><extLst/></c>', False),
    ("<c r='K2'><v>1</v></c>", False),
    ('<c  r="L2"><v>1</v></c>', False),
    ('<c r="M2" t=""><v>1</v></c>', False),
]


@pytest.mark.parametrize("cell,plain", BORDERS)
def test_each_border_reads_as_expat_reads_it(cell, plain):
    raw = part(cell)
    assert bool(re.fullmatch(RX_PLAIN, cell)) is plain
    if plain:                                   # the fast path itself reads it
        fast = parse_sheet(raw, "S", SHARED, reader="fast")
    else:
        fast = parse_sheet(raw, "S", SHARED)
    assert _cells(fast) == _cells(parse_sheet(raw, "S", SHARED, reader="xml"))


def test_plain_match_spans_what_the_general_pattern_spans():
    """Where the plain pattern matches, the general one matches the same span (so every cell
    is read from the same place as by the general pattern alone)."""
    data = "".join(b for b, _ in BORDERS)
    both = [m.span() for m in re.finditer(RX_ANY_CELL, data)]
    general = [m.span() for m in re.finditer(RX_CELL, data)]
    assert both == general and len(both) == len(BORDERS)


def test_random_mixes_read_the_same(tmp_path):
    rng = random.Random(20261212)
    for trial in range(200):
        cells = []
        for c in range(1, rng.randint(1, 12) + 1):
            ref = f"{'ABCDEFGHIJKL'[c - 1]}1"
            form = rng.choice([b for b, _ in BORDERS])
            cells.append(re.sub(r'r="[A-Z]+[0-9]+"', f'r="{ref}"', form, count=1)
                         .replace("r='K2'", f"r='{ref}'"))
        raw = part("".join(cells))
        got = parse_sheet(raw, "S", SHARED)
        want = parse_sheet(raw, "S", SHARED, reader="xml")
        assert _cells(got) == _cells(want), "".join(cells)


def test_an_empty_shared_string_index_is_refused_by_both():
    raw = part('<c r="A1" t="s"><v/></c>')
    for reader in ("auto", "xml"):
        with pytest.raises(ValueError):
            parse_sheet(raw, "S", SHARED, reader=reader)
