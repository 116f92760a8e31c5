"""The engineering functions (engine/functions/engineering.py), the base conversions: two's
complement of negatives, places checked first. Each expected value is the one Excel cached in
the book named beside it (xlcalculator's BASES.xlsx, saved by Excel), or Microsoft's page."""

from __future__ import annotations

import pytest

from formulacheck import E, check


ENGINEERING = [
    # xlcalculator-0.5.0/tests/resources/BASES.xlsx!places!G27, H27, I27, G38
    ("DEC2BIN(A27,B27)", {"A27": -25.0, "B27": 1.0}, "1111100111"),
    ("DEC2OCT(A27,B27)", {"A27": -25.0, "B27": 1.0}, "7777777747"),
    ("DEC2HEX(A27,B27)", {"A27": -25.0, "B27": 1.0}, "FFFFFFFFE7"),
    ("DEC2BIN(A38,B38)", {"A38": "E", "B38": 0.0}, E("#NUM!")),
    # BASES.xlsx!places: row 23 (123, places 7) and row 4 (10, places 4)
    ("OCT2BIN(123,7)", {}, "1010011"),
    ("HEX2BIN(123,9)", {}, "100100011"),
    ("BIN2OCT(10,4)", {}, "0002"),
    ("HEX2OCT(123,2)", {}, E("#NUM!")),
    # xlcalculator-0.5.0/tests/resources/BASES.xlsx!non-numeric!H3 (""), M18 ("-A"),
    # L4 ("A"), B2 (blank)
    ("DEC2BIN(A3)", {"A3": ""}, E("#VALUE!")),
    ("HEX2DEC(A18)", {"A18": "-A"}, E("#NUM!")),
    ("HEX2OCT(A4)", {"A4": "A"}, "12"),
    ("BIN2OCT(A2)", {}, "0"),
    # Microsoft's pages: the tenth digit is the sign
    ('HEX2DEC("FFFFFFFF5B")', {}, -165.0),
    ('BIN2DEC("1111111111")', {}, -1.0),
    ("DEC2BIN(512)", {}, E("#NUM!")),
]


@pytest.mark.parametrize("formula, cells, expected", ENGINEERING)
def test_engineering(formula, cells, expected):
    check(formula, cells, expected)
