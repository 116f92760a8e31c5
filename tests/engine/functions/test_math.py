"""The math functions (engine/functions/math.py), one row each: (formula, cells, expected).
Expected values are Excel's documented behaviour (the examples of Microsoft's function
reference, and Excel's rules for blanks, text, booleans and errors)."""

from __future__ import annotations

import math

import pytest

from formulacheck import E, check


MATH = [
    ("ABS(-2.5)", {}, 2.5),
    ("SQRT(16)", {}, 4.0),
    ("SQRT(-1)", {}, E("#NUM!")),
    ("EXP(1)", {}, math.e),
    ("LN(0)", {}, E("#NUM!")),
    ("LOG(8,2)", {}, 3.0),
    ("LOG(100)", {}, 2.0),
    ("LOG(10,1)", {}, E("#DIV/0!")),
    ("LOG10(1000)", {}, 3.0),
    ("POWER(5,2)", {}, 25.0),
    ("POWER(98.6,3.2)", {}, 98.6 ** 3.2),
    ("POWER(4,5/4)", {}, 4 ** 1.25),
    ("PI()", {}, math.pi),
    ("SIN(PI()/2)", {}, 1.0),
    ("COS(0)", {}, 1.0),
    ("TAN(0)", {}, 0.0),
    ("ASIN(2)", {}, E("#NUM!")),
    ("ACOS(-1)", {}, math.pi),
    ("ATAN(1)", {}, math.pi / 4),
    ("ATAN2(1,1)", {}, math.pi / 4),
    ("ATAN2(-1,0)", {}, -math.pi / 2 + 0.0 if False else math.atan2(0, -1)),
    ("ATAN2(0,0)", {}, E("#DIV/0!")),
    ("SINH(1)", {}, math.sinh(1)),
    ("COSH(1)", {}, math.cosh(1)),
    ("TANH(0.5)", {}, math.tanh(0.5)),
    ("DEGREES(PI())", {}, 180.0),
    ("RADIANS(270)", {}, 4.71238898038469),
    ("SIGN(-0.00001)", {}, -1.0),
    ("INT(8.9)", {}, 8.0),
    ("INT(-8.9)", {}, -9.0),
    ("TRUNC(8.9)", {}, 8.0),
    ("TRUNC(-8.9)", {}, -8.0),
    ("MOD(3,2)", {}, 1.0),
    ("MOD(-3,2)", {}, 1.0),
    ("MOD(3,-2)", {}, -1.0),
    ("MOD(-3,-2)", {}, -1.0),
    ("MOD(1,0)", {}, E("#DIV/0!")),
    # ROUND: half away from zero, on the 15-digit value Excel shows
    ("ROUND(2.15,1)", {}, 2.2),
    ("ROUND(2.149,1)", {}, 2.1),
    ("ROUND(-1.475,2)", {}, -1.48),
    ("ROUND(21.5,-1)", {}, 20.0),
    ("ROUND(626.3,-3)", {}, 1000.0),
    ("ROUND(1.98,-1)", {}, 0.0),
    ("ROUND(-50.55,-2)", {}, -100.0),
    ("ROUND(1.005,2)", {}, 1.01),
    ("ROUND(0.285,2)", {}, 0.29),
    ("ROUND(1,400)", {}, 1.0),
    ("ROUND(2.5,0)", {}, 3.0),
    ("ROUND(-2.5,0)", {}, -3.0),
    ("ROUNDUP(3.2,0)", {}, 4.0),
    ("ROUNDUP(76.9,0)", {}, 77.0),
    ("ROUNDUP(3.14159,3)", {}, 3.142),
    ("ROUNDUP(-3.14159,1)", {}, -3.2),
    ("ROUNDUP(31415.92654,-2)", {}, 31500.0),
    ("ROUNDDOWN(3.2,0)", {}, 3.0),
    ("ROUNDDOWN(76.9,0)", {}, 76.0),
    ("ROUNDDOWN(3.14159,3)", {}, 3.141),
    ("ROUNDDOWN(-3.14159,1)", {}, -3.1),
    ("ROUNDDOWN(31415.92654,-2)", {}, 31400.0),
    ("CEILING(2.5,1)", {}, 3.0),
    ("CEILING(-2.5,-2)", {}, -4.0),
    ("CEILING(-2.5,2)", {}, -2.0),
    ("CEILING(1.5,0.1)", {}, 1.5),
    ("CEILING(0.234,0.01)", {}, 0.24),
    ("CEILING(2.5,-2)", {}, E("#NUM!")),
    ("FLOOR(3.7,2)", {}, 2.0),
    ("FLOOR(-2.5,-2)", {}, -2.0),
    ("FLOOR(2.5,-2)", {}, E("#NUM!")),
    ("FLOOR(1.58,0.1)", {}, 1.5),
    ("FLOOR(0.234,0.01)", {}, 0.23),
    ("FLOOR(1,0)", {}, E("#DIV/0!")),
    # SUM: typed text and logical values count, in references they do not
    ('SUM("3",2,TRUE)', {}, 6.0),
    ("SUM(A1:A3)", {"A1": "3", "A2": True, "A3": 2}, 2.0),
    ("SUM(A1:A3)", {"A1": 1, "A3": "#REF!"}, E("#REF!")),
    ('SUM("x")', {}, E("#VALUE!")),
    ("SUM(A3:A1)", {"A1": 1, "A2": 2, "A3": 3}, 6.0),
    ("SUM(A:A)", {"A1": 1, "A5": 2, "A1000": 3}, 6.0),
    ("SUM(1:1)", {"A1": 1, "C1": 2, "B2": 5}, 3.0),
    # PRODUCT: Microsoft's examples (5, 15, 30 in A1:A3), text in a range skipped, none: 0
    ("PRODUCT(A1:A3)", {"A1": 5, "A2": 15, "A3": 30}, 2250.0),
    ("PRODUCT(A1:A3,2)", {"A1": 5, "A2": 15, "A3": 30}, 4500.0),
    ("PRODUCT(A1:A3)", {"A1": 5, "A2": "x", "A3": 30}, 150.0),
    ("PRODUCT(A1:A3)", {}, 0.0),
    ("-PRODUCT(0.5,1.22,0.95,A1,A1)", {"A1": 3.2}, -0.5 * 1.22 * 0.95 * 3.2 * 3.2),
    ("SUMPRODUCT(A1:A3,B1:B3)", {"A1": 3, "A2": 8, "A3": 1, "B1": 2, "B2": 6, "B3": 5}, 59.0),
    ("SUMPRODUCT((A1:A3>2)*B1:B3)", {"A1": 3, "A2": 8, "A3": 1, "B1": 2, "B2": 6, "B3": 5}, 8.0),
    ("SUMPRODUCT(A1:A3,B1:B2)", {}, E("#VALUE!")),
    ("SUMPRODUCT(A1:A2,B1:B2)", {"A1": "x", "A2": 2, "B1": 3, "B2": 4}, 8.0),
    # an operator over arrays of one shape goes element by element; a one-column array
    # beside a wider one is repeated across it, and one shorter than another leaves #N/A
    ("SUMPRODUCT((A1:B2>1)*A1:B2)", {"A1": 1, "A2": 2, "B1": 3, "B2": 4}, 9.0),
    ("SUMPRODUCT(A1:B2*A1:A2)", {"A1": 1, "A2": 2, "B1": 3, "B2": 4}, 16.0),
    ("SUMPRODUCT(A1:A3*B1:B2)", {"A1": 1, "A2": 2, "A3": 3, "B1": 3, "B2": 4}, E("#N/A")),
    ('SUMIF(A1:A4,">160000",B1:B4)', {"A1": 100000, "A2": 200000, "A3": 300000, "A4": 400000,
                                      "B1": 7000, "B2": 14000, "B3": 21000, "B4": 28000},
     63000.0),
    ('SUMIF(A1:A4,">160000")', {"A1": 100000, "A2": 200000, "A3": 300000, "A4": 400000},
     900000.0),
    ('SUMIF(A1:A4,300000,B1:B4)', {"A1": 100000, "A2": 200000, "A3": 300000, "A4": 400000,
                                   "B1": 7000, "B2": 14000, "B3": 21000, "B4": 28000}, 21000.0),
    ('SUMIF(A1:A3,"F*",B1:B3)', {"A1": "Fruits", "A2": "Vegetables", "A3": "fish",
                                 "B1": 1, "B2": 2, "B3": 4}, 5.0),
]


@pytest.mark.parametrize("formula, cells, expected", MATH)
def test_math(formula, cells, expected):
    check(formula, cells, expected)


#: SUMPRODUCT's error before its size check, as Excel cached it in the formulas package's
#: test.xlsx (saved by Excel)
SUMPRODUCT_EXCEL_BOOK = [
    # formulas-1.2.3/test/test_files/test.xlsx!MATH & TRIG!AD74, AE74
    ("SUMPRODUCT(O74:P74,G74:H74,H74:J74)", {"O74": "#NUM!", "P74": "#REF!", "H74": "ciao",
                                             "I74": True, "J74": "#VALUE!"}, E("#NUM!")),
    ("SUMPRODUCT(P74:Q74,H74:J74,J74:K74)", {"P74": "#REF!", "Q74": -9.6, "H74": "ciao",
                                             "I74": True, "J74": "#VALUE!", "K74": "#N/A"},
     E("#REF!")),
]


@pytest.mark.parametrize("formula, cells, expected", SUMPRODUCT_EXCEL_BOOK)
def test_sumproduct_as_excel_cached_it(formula, cells, expected):
    check(formula, cells, expected)
