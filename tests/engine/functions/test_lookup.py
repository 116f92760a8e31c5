"""Lookup, math and engineering functions against Excel's answers: LOOKUP over a 2-D range
with a result vector, INDEX of a 2-D range without a column, SUMPRODUCT's error before its
size check, and the base conversions (two's complement of negatives, places checked first).

Each expected value is the one Excel cached in the book named beside it (pycel's, the formulas
package's and xlcalculator's test books, saved by Excel)."""

from __future__ import annotations

import pytest

from rocketsheet.engine.values import XlErr
from test_functions import check

E = XlErr
#: pycel-15c8dd1/tests/fixtures/lookup.xlsx, sheet Lookup, B5:E9 (the book's own inputs)
TABLE = {"B5": 0.0, "C5": "a", "B6": 1.0, "C6": "e", "B7": 2.0, "C7": "i", "B8": 3.0,
         "C8": "o", "B9": 4.0, "C9": "u", "D6": "plugh", "D7": True, "D8": "#VALUE!",
         "D9": "#N/A", "E5": "#DIV/0!", "E6": "#NAME?", "E7": "#NULL!", "E8": "#NUM!",
         "E9": "#REF!"}

LOOKUP = [
    # pycel-15c8dd1/tests/fixtures/lookup.xlsx!Lookup!C29, D29, C30
    ("LOOKUP(C$3, $B$5:$C$9, $D$5:$D$9)", {"C3": 0.5, **TABLE}, 0.0),
    ("LOOKUP(D$3, $B$5:$C$9, $D$5:$D$9)", {"D3": 2.0, **TABLE}, True),
    ("LOOKUP(C$3, $B$5:$C$9, $E$5:$E$9)", {"C3": 0.5, **TABLE}, E("#DIV/0!")),
    # formulas-1.2.3/test/test_files/test.xlsx!LOOKUP!Q17
    ("INDEX(B16:D17,2)", {"B16": -1.1, "C16": 2.1, "D16": 3.0, "B17": -2.0, "C17": 1.1,
                          "D17": 2.0}, E("#REF!")),
    # formulas-1.2.3/test/test_files/test.xlsx!MATH & TRIG!AD74, AE74
    ("SUMPRODUCT(O74:P74,G74:H74,H74:J74)", {"O74": "#NUM!", "P74": "#REF!", "H74": "ciao",
                                             "I74": True, "J74": "#VALUE!"}, E("#NUM!")),
    ("SUMPRODUCT(P74:Q74,H74:J74,J74:K74)", {"P74": "#REF!", "Q74": -9.6, "H74": "ciao",
                                             "I74": True, "J74": "#VALUE!", "K74": "#N/A"},
     E("#REF!")),
]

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


@pytest.mark.parametrize("formula, cells, expected", LOOKUP)
def test_lookup(formula, cells, expected):
    check(formula, cells, expected)


@pytest.mark.parametrize("formula, cells, expected", ENGINEERING)
def test_engineering(formula, cells, expected):
    check(formula, cells, expected)
