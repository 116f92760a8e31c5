"""The fast reader's entity decoding is the XML parser's (expat, through minidom): a text cell
read by parse_sheet's fast path, by its expat path and by minidom holds the same text."""

from __future__ import annotations

import random
from xml.dom.minidom import parseString

from rocketsheet.xlsx.sheet import parse_sheet
from xlsxparts import part

ATOMS = ["a", "&lt;", "&gt;", "&amp;", "&quot;", "&apos;", "&amp;lt;", "&#60;", "&#x3C;",
         "&amp;amp;", "&amp;gt;", "IF(B26", ">", "=", "1", " ", '"', "'", "\n"]


def test_unescape_is_the_parsers_text():
    rng = random.Random(3)
    for _ in range(2000):
        text = "a" + "".join(rng.choice(ATOMS) for _ in range(rng.randint(0, 10)))
        want = parseString("<r>" + text + "</r>").documentElement.firstChild.data
        raw = part(f'<row r="1"><c r="A1" t="inlineStr"><is><t xml:space="preserve">{text}'
                   f'</t></is></c></row>')
        for reader in ("fast", "xml"):
            assert parse_sheet(raw, "S", [], reader=reader).constants[(1, 1)] == want, \
                (reader, text)
