"""COUNTIF, SUMIF and AVERAGEIF criteria against Excel's answers: an error value as the
criterion (it matches the cells holding that error), a logical compared with <= or >=
(logicals only), and blank criteria over whole columns and sheets (counted, never listed).

Each expected value is the one Excel cached in the book named beside it (the formulas
package's test.xlsx, saved by Excel), or the count the row works out."""

from __future__ import annotations

import pytest

from formulacheck import check
from rocketsheet.engine.values import XlErr


E = XlErr

CRITERIA = [
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!AA24
    ("COUNTIF(J24:K24,J24)", {"J24": "#VALUE!", "K24": "#N/A"}, 1.0),
    # formulas-1.2.3/test/test_files/test.xlsx!MATH & TRIG!AA72
    ("SUMIF(J72:K72,J72,L72:M72)", {"J72": "#VALUE!", "K72": "#N/A", "L72": "#DIV/0!",
                                    "M72": "#NAME?"}, E("#DIV/0!")),
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!AB6
    ("AVERAGEIF(K6:L6,K6,M6:N6)", {"K6": "#N/A", "L6": "#DIV/0!", "M6": "#NAME?",
                                   "N6": "#NULL!"}, E("#NAME?")),
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!X24
    ('COUNTIF(H24:I24,"<=TRUE")', {"H24": "29/02/1900", "I24": True}, 1.0),
    # formulas-1.2.3/test/test_files/test.xlsx!MATH & TRIG!X72
    ('SUMIF(H72:I72,"<=TRUE",E72:F72)', {"H72": "ciao", "I72": True, "E72": 10.0,
                                         "F72": -1.0}, -1.0),
    # formulas-1.2.3/test/test_files/test.xlsx!STATISTICAL!X6
    ('AVERAGEIF(H6:I6,"<=TRUE",E6:F6)', {"H6": "ciao", "I6": True, "E6": 10.0, "F6": -1.0},
     -1.0),
    # FALSE < TRUE: one of the two logicals is above FALSE, neither above TRUE
    ('COUNTIF(A1:A3,">FALSE")', {"A1": True, "A2": False, "A3": 1}, 1.0),
    ('COUNTIF(A1:A3,">TRUE")', {"A1": True, "A2": False, "A3": 1}, 0.0),
    # blanks: 1 048 576 rows of column A less the 3 populated; the sum over B's blanks
    ('COUNTIF(A:A,"")', {"A1": 1, "A2": "x", "A5": 2}, 1_048_576.0 - 3),
    ('SUMIF(A:A,"",B:B)', {"A1": 1, "B1": 10, "B2": 20, "B3": 30}, 50.0),
    ('COUNTIF(A1:C3,"=")', {"A1": 1, "B2": ""}, 8.0),        # "" text matches a blank
]


#: the *IFS functions over a long-format log (quantity in A, value in B, flag in C): the
#: counts and sums worked out by hand from the rows
LONG = {"A1": "Apogee", "B1": 103.0, "C1": "ok", "A2": "Burn", "B2": 2.7, "C2": "ok",
        "A3": "apogee", "B3": 82.0, "C3": "C", "A4": "Apogee", "C4": "?",
        "A5": "Burn", "B5": 1.9, "C5": "ok"}
IFS = [
    ('COUNTIFS(A1:A5,"Apogee")', LONG, 3.0),              # text criteria ignore case
    ('COUNTIFS(A1:A5,"Apogee",B1:B5,"<>")', LONG, 2.0),   # the blank B4 left out
    ('COUNTIFS(A1:A5,"Burn",C1:C5,"ok")', LONG, 2.0),
    ('SUMIFS(B1:B5,A1:A5,"Apogee")', LONG, 185.0),
    ('AVERAGEIFS(B1:B5,A1:A5,"Apogee")', LONG, 92.5),     # (103 + 82) / 2: blanks skipped
    ('AVERAGEIFS(B1:B5,A1:A5,"Apogee",C1:C5,"ok")', LONG, 103.0),
    ('MAXIFS(B1:B5,A1:A5,"Burn")', LONG, 2.7),
    ('MINIFS(B1:B5,A1:A5,"Burn")', LONG, 1.9),
    ('MAXIFS(B1:B5,A1:A5,"none")', LONG, 0.0),            # no cell meets it: 0
    ('AVERAGEIFS(B1:B5,A1:A5,"none")', LONG, E("#DIV/0!")),
    ('COUNTIFS(A1:A5,"Apogee",B1:B4,">0")', LONG, E("#VALUE!")),   # ranges of two sizes
    ('COUNTIFS(A:A,"",B:B,"")', LONG, 1_048_576.0 - 5),   # blank in both columns
]


@pytest.mark.parametrize("formula, cells, expected", IFS)
def test_criteria_of_several_ranges(formula, cells, expected):
    check(formula, cells, expected)


@pytest.mark.parametrize("formula, cells, expected", CRITERIA)
def test_criteria(formula, cells, expected):
    check(formula, cells, expected)
