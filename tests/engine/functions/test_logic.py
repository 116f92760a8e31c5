"""The logical functions (engine/functions/logic.py), one row each: (formula, cells, expected).
Expected values are Excel's documented behaviour (the examples of Microsoft's function
reference, and Excel's rules for blanks, text, booleans and errors). The first row is the
floating-point case of REFERENCE.md ("The floating-point trap")."""

from __future__ import annotations

import pytest

from formulacheck import E, check


LOGIC = [
    ('IF(A1>=1.65,"burn","coast")', {"A1": 1.6500000000000008}, "burn"),
    ("IF(A1,1,2)", {}, 2.0),                    # a blank condition is FALSE
    ("IF(1>2,1)", {}, False),
    ("IF(1<2,,)", {}, 0.0),
    ('IF("x",1,2)', {}, E("#VALUE!")),
    ('IF("true",1,2)', {}, 1.0),
    ("IF(A1,1,2)", {"A1": "#N/A"}, E("#N/A")),
    ("IF(TRUE,1,1/0)", {}, 1.0),                # only the branch taken is evaluated
    ('_xlfn.IFS(A1>89,"A",A1>79,"B",TRUE,"F")', {"A1": 85}, "B"),
    ('_xlfn.IFS(A1>89,"A")', {"A1": 85}, E("#N/A")),
    ('IFERROR(1/0,"x")', {}, "x"),
    ("IFERROR(A1,7)", {"A1": "#N/A"}, 7.0),
    ("IFERROR(A1,7)", {}, 0.0),
    ('_xlfn.IFNA(A1,"na")', {"A1": "#N/A"}, "na"),
    ('_xlfn.IFNA(1/0,"na")', {}, E("#DIV/0!")),
    ("AND(TRUE,1,2>1)", {}, True),
    ("AND(A1:A3)", {"A1": True, "A2": "x"}, True),     # text and blanks in ranges skipped
    ("AND(A1:A2)", {"A1": "x"}, E("#VALUE!")),         # no logical value at all
    ('AND("x")', {}, E("#VALUE!")),
    ("OR(FALSE,0)", {}, False),
    ("OR(A1:A2,FALSE)", {"A1": 1}, True),
    ("_xlfn.XOR(3>0,2<9)", {}, False),
    ("_xlfn.XOR(3>12,4>6)", {}, False),
    ("_xlfn.XOR(TRUE,FALSE,FALSE)", {}, True),
    ("NOT(0)", {}, True),
    ('NOT("x")', {}, E("#VALUE!")),
    ("TRUE()", {}, True),
    ("FALSE()", {}, False),
    ('CHOOSE(2,"1st","2nd","3rd")', {}, "2nd"),
    ("CHOOSE(4,1,2,3)", {}, E("#VALUE!")),
    ("CHOOSE(2.9,1,2,3)", {}, 2.0),
    ("SUM(CHOOSE(2,A1:A2,B1:B2))", {"A1": 1, "B1": 5, "B2": 6}, 11.0),
]


@pytest.mark.parametrize("formula, cells, expected", LOGIC)
def test_logic(formula, cells, expected):
    check(formula, cells, expected)
