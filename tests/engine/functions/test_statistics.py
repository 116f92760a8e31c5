"""Statistics against Excel's answers: date text where a number is wanted (one rule for
every locale, the engine/dates.py docstring's: ISO, then month first, then day first when
that is the only valid reading), and which error FORECAST names first.

Each expected value is the one Excel cached in the book named beside it. The formulas books
were saved by an Excel that reads dates day first (DATEVALUE("26/8/1987 02:00 AM") = 32015
in the same book): "29/02/1900" is Excel's 29 February 1900, serial 60, which only the
day-first reading gives."""

from __future__ import annotations

import pytest

from rocketsheet.engine.values import XlErr
from test_functions import check

E = XlErr

STATISTICS = [
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!S4
    ('AVERAGE(D4:E4,E4:F4,F4:G4,"29/02/1900")', {"D4": 0.2, "E4": 0.3, "F4": -0.1}, 10.1),
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!S61
    ('MAX(D61:E61,E61:F61,F61:G61,"29/02/1900")', {"D61": 0.2, "E61": 0.3, "F61": -0.1},
     60.0),
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!S95
    ('_xlfn.STDEV.P(D95:E95,E95:F95,F95:G95,"29/02/1900")', {"D95": 0.9, "E95": 2.2,
                                                              "F95": -0.1}, 22.00066286880163),
    # formulas-1.2.3/test/test_files/test.xlsx!COMPATIBILITY!S40
    ('VAR(D40:E40,E40:F40,F40:G40,"29/02/1900")', {"D40": 0.9, "E40": 2.2, "F40": -0.1},
     580.835),
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!Q21: "26/08" is a date (this year)
    ('COUNT(B21:C21,C21:D21,D21:E21,TRUE,"26/08")', {"B21": 0.0, "C21": 0.1, "D21": 0.2,
                                                     "E21": 0.3}, 8.0),
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!R37
    ("FORECAST(H37,C37:E37,D37:F37)", {"H37": "29/02/1900", "C37": 0.1, "D37": 0.2,
                                       "E37": 0.3, "F37": -0.1}, -20.52307692307692),
    # formulas-78e4b77/test/test_files/test.xlsx!TEXT!X53: ISO, the same in every locale
    ("VALUE(I53)", {"I53": "1987-08-26"}, 32015.0),
    # Microsoft's DATEVALUE page: "8/22/2011" is 40777; month first where both are valid
    ('VALUE("8/22/2011")', {}, 40777.0),
    ('VALUE("22-AUG-2011")', {}, 40777.0),
    ('VALUE("3/4/2011")-VALUE("2011-03-04")', {}, 0.0),
    ('VALUE("7/5/1800")', {}, E("#VALUE!")),       # no date before 1900 in Excel
    ('VALUE("12:00")', {}, 0.5),
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!AA37: known_y's error first
    ("FORECAST(Q37,L37:N37,M37:O37)", {"Q37": 31.900000000000006, "L37": "#DIV/0!",
                                       "M37": "#NAME?", "N37": "#NULL!", "O37": "#NUM!"},
     E("#DIV/0!")),
]


@pytest.mark.parametrize("formula, cells, expected", STATISTICS)
def test_statistics(formula, cells, expected):
    check(formula, cells, expected)
