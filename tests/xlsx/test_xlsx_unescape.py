"""The fast reader's entity decoding is the XML parser's (expat, through minidom)."""

from __future__ import annotations

import random
from xml.dom.minidom import parseString

from rocketsheet.xlsx.sheet import _unescape

ATOMS = ["a", "&lt;", "&gt;", "&amp;", "&quot;", "&apos;", "&amp;lt;", "&#60;", "&#x3C;",
         "&amp;amp;", "&amp;gt;", "IF(B26", ">", "=", "1", " ", '"', "'", "\n"]


def test_unescape_is_the_parsers_text():
    rng = random.Random(3)
    for _ in range(5000):
        text = "".join(rng.choice(ATOMS) for _ in range(rng.randint(0, 10)))
        node = parseString("<r>" + text + "</r>").documentElement.firstChild
        assert _unescape(text) == (node.data if node else ""), text
