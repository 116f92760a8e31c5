"""Table-driven tests of the function library, one table per category: (formula, cells,
expected). Expected values are Excel's documented behaviour (the examples of Microsoft's
function reference, and Excel's rules for blanks, text, booleans and errors); a few rows
are the floating-point cases of REFERENCE.md ("The floating-point trap")."""

from __future__ import annotations

import math
import statistics
from pathlib import Path

import pytest

from rocketsheet.engine import evaluate_fast
from rocketsheet.engine.values import XlErr
from rocketsheet.xlsx.sheet import SheetData
from rocketsheet.xlsx.reader import WorkbookData

E = XlErr  # expected error: E("#DIV/0!")
#: Microsoft's STDEV example (strength of 10 tools); stdev 27.46391572
DATA = [1345, 1301, 1368, 1322, 1310, 1370, 1318, 1350, 1303, 1299]


def calc(formula: str, cells: dict | None = None, names: dict | None = None,
         local: dict | None = None):
    """Evaluate one formula in S!Z100 over ``cells`` ({"A1": value, "B2": "=formula"})."""
    from rocketsheet.engine.address import parse_ref
    sd = SheetData("S")
    for ref, v in (cells or {}).items():
        key = parse_ref(ref)
        if isinstance(v, str) and v.startswith("="):
            sd.formulas[key] = v
        elif isinstance(v, str) and v.startswith("#"):
            sd.constants[key] = XlErr(v)
        else:
            sd.constants[key] = float(v) if isinstance(v, int) and not isinstance(v, bool) else v
    sd.formulas[(100, 26)] = "=" + formula
    wb = WorkbookData(Path("unit.xlsx"), {"S": sd, "T": SheetData("T")}, dict(names or {}),
                      local_names=dict(local or {}))
    ev = evaluate_fast(wb)
    return ev.get("S", 100, 26)


def check(formula, cells, expected):
    got = calc(formula, cells)
    if isinstance(expected, XlErr):
        assert isinstance(got, XlErr) and got.code == expected.code, (formula, got)
    elif isinstance(expected, float) and not isinstance(expected, bool):
        assert isinstance(got, float) and (got == expected or math.isclose(
            got, expected, rel_tol=1e-12, abs_tol=1e-15)), (formula, got, expected)
    else:
        assert got == expected and type(got) is type(expected), (formula, got, expected)


OPERATORS = [
    ("1+2*3", {}, 7.0),
    ("-2^2", {}, 4.0),                       # negation binds before ^ in Excel
    ("2^3^2", {}, 64.0),                     # ^ is left-associative
    ("50%", {}, 0.5),
    ("1E3+1", {}, 1001.0),
    ("2.5E-1*4", {}, 1.0),
    ('"3"+1', {}, 4.0),
    ('"50%"+1', {}, 1.5),
    ('" 2 "*2', {}, 4.0),
    ('"1,000"+1', {}, 1001.0),
    ('"1_000"+1', {}, E("#VALUE!")),
    ('"inf"+1', {}, E("#VALUE!")),
    ('""+1', {}, E("#VALUE!")),
    ("TRUE+1", {}, 2.0),
    ("A1+1", {}, 1.0),                       # a blank is 0
    ("--A1", {"A1": True}, 1.0),
    ("+A1", {"A1": "x"}, "x"),               # unary plus converts nothing
    ("1/0", {}, E("#DIV/0!")),
    ("0^0", {}, E("#NUM!")),
    ("0^-1", {}, E("#DIV/0!")),
    ("(-8)^(1/3)", {}, E("#NUM!")),
    ("10^400", {}, E("#NUM!")),
    ("A1/B1", {"A1": "#N/A", "B1": 0}, E("#N/A")),    # the left error wins
    ('"x"*A1', {"A1": "#DIV/0!"}, E("#DIV/0!")),
    # REFERENCE.md, the floating-point trap in subtraction form: Bt - t is 0
    ("1.65-A1", {"A1": 1.6500000000000008}, 0.0),
    ("IF(1.65-A1>=0,1,2)", {"A1": 1.6500000000000008}, 1.0),
    ("A1=1.65", {"A1": 1.6500000000000008}, True),
    ("A1<=1.65", {"A1": 1.6500000000000008}, True),
    ("A1-A2", {"A1": 0.30000000000000004, "A2": 0.3}, 0.0),
    ("A1-A2", {"A1": 1.0, "A2": 0.9999999}, 1.0000000005838672e-07),
    ('"a"&1', {}, "a1"),
    ("A1&B1", {"A1": 0.1, "B1": 0.2}, "0.10.2"),
    ('(0.1+0.2)&""', {}, "0.3"),
    ('1/3&""', {}, "0.333333333333333"),
    ('1E+20&""', {}, "1E+20"),
    ('TRUE&""', {}, "TRUE"),
    ('A1&"x"', {}, "x"),
    # comparisons: blank is 0, "" or FALSE; numbers < text < logical values
    ("A1=FALSE", {}, True),
    ('A1=""', {}, True),
    ("A1=0", {}, True),
    ('"a"="A"', {}, True),
    ('"b">"a"', {}, True),
    ('"1">2', {}, True),
    ("TRUE>5", {}, True),
    ('TRUE>"z"', {}, True),
    ("A1<>B1", {"A1": "#N/A"}, E("#N/A")),
]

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
    ("SUMPRODUCT(A1:A3,B1:B3)", {"A1": 3, "A2": 8, "A3": 1, "B1": 2, "B2": 6, "B3": 5}, 59.0),
    ("SUMPRODUCT((A1:A3>2)*B1:B3)", {"A1": 3, "A2": 8, "A3": 1, "B1": 2, "B2": 6, "B3": 5}, 8.0),
    ("SUMPRODUCT(A1:A3,B1:B2)", {}, E("#VALUE!")),
    ("SUMPRODUCT(A1:A2,B1:B2)", {"A1": "x", "A2": 2, "B1": 3, "B2": 4}, 8.0),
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

STATISTICS = [
    ("COUNT(A1:A5)", {"A1": 1, "A2": "x", "A3": True, "A5": 2}, 2.0),
    ('COUNT(1,"2","x",TRUE)', {}, 3.0),
    ("COUNTA(A1:A5)", {"A1": 1, "A2": "x", "A3": True, "A4": "#N/A"}, 4.0),
    ("COUNTA(A1:A2)", {"A1": "=\"\""}, 1.0),
    ("COUNTBLANK(A1:A4)", {"A1": 1, "A2": "=\"\""}, 3.0),
    ('COUNTIF(A1:A4,"apples")', {"A1": "apples", "A2": "oranges", "A3": "peaches",
                                 "A4": "Apples"}, 2.0),
    ('COUNTIF(A1:A4,">55")', {"A1": 32, "A2": 54, "A3": 75, "A4": 86}, 2.0),
    ('COUNTIF(A1:A4,"<>"&A2)', {"A1": 32, "A2": 54, "A3": 75, "A4": 86}, 3.0),
    ('COUNTIF(A1:A4,"?pples")', {"A1": "apples", "A2": "oranges", "A4": "Apples"}, 2.0),
    ('COUNTIF(A1:A4,"")', {"A1": 1, "A2": "=\"\""}, 3.0),
    ('COUNTIF(A1:A4,"<>")', {"A1": 1, "A2": "x"}, 2.0),
    ("AVERAGE(A1:A5)", {"A1": 10, "A2": 7, "A3": 9, "A4": 27, "A5": 2}, 11.0),
    ("AVERAGE(A1:A5,5)", {"A1": 10, "A2": 7, "A3": 9, "A4": 27, "A5": 2}, 10.0),
    ("AVERAGE(A1:A2)", {"A1": "x"}, E("#DIV/0!")),
    ('AVERAGEIF(A1:A4,"<95000")', {"A1": 100000, "A2": 200000, "A3": 300000, "A4": 400000},
     E("#DIV/0!")),
    ('AVERAGEIF(A1:A4,">250000",B1:B4)', {"A1": 100000, "A2": 200000, "A3": 300000,
                                          "A4": 400000, "B1": 1, "B2": 2, "B3": 3, "B4": 5},
     4.0),
    ("MAX(A1:A5,30)", {"A1": 10, "A2": 7, "A3": 9, "A4": 27, "A5": 2}, 30.0),
    ("MIN(A1:A5,0)", {"A1": 10, "A2": 7, "A3": 9, "A4": 27, "A5": 2}, 0.0),
    ("MAX(A1:A2)", {"A1": "x"}, 0.0),
    ("MEDIAN(1,2,3,4,5)", {}, 3.0),
    ("MEDIAN(1,2,3,4,5,6)", {}, 3.5),
    ("MEDIAN(A1:A2)", {}, E("#NUM!")),
    ("STDEV(A1:A10)", dict(zip([f"A{i}" for i in range(1, 11)],
                               [1345, 1301, 1368, 1322, 1310, 1370, 1318, 1350, 1303, 1299])),
     statistics.stdev(DATA)),
    ("_xlfn.STDEV.S(A1:A10)", dict(zip([f"A{i}" for i in range(1, 11)],
                                       [1345, 1301, 1368, 1322, 1310, 1370, 1318, 1350, 1303,
                                        1299])), statistics.stdev(DATA)),
    ("_xlfn.STDEV.P(A1:A10)", dict(zip([f"A{i}" for i in range(1, 11)],
                                       [1345, 1301, 1368, 1322, 1310, 1370, 1318, 1350, 1303,
                                        1299])), statistics.pstdev(DATA)),
    ("VAR(A1:A10)", dict(zip([f"A{i}" for i in range(1, 11)],
                             [1345, 1301, 1368, 1322, 1310, 1370, 1318, 1350, 1303, 1299])),
     754.2666666666670),
    ("_xlfn.VAR.P(A1:A10)", dict(zip([f"A{i}" for i in range(1, 11)],
                                     [1345, 1301, 1368, 1322, 1310, 1370, 1318, 1350, 1303,
                                      1299])), 678.84),
    ("STDEV(A1)", {"A1": 1}, E("#DIV/0!")),
    ("STDEVA(A1:A3)", {"A1": 1, "A2": "x", "A3": True}, 0.5773502691896258),
    ("STDEV(A1:A3)", {"A1": 1, "A2": "x", "A3": 3}, math.sqrt(2)),
    ("LARGE(A1:A5,3)", {"A1": 3, "A2": 5, "A3": 3, "A4": 5, "A5": 4}, 4.0),
    ("LARGE(A1:A5,6)", {"A1": 3, "A2": 5, "A3": 3, "A4": 5, "A5": 4}, E("#NUM!")),
    ("SMALL(A1:A5,2)", {"A1": 3, "A2": 5, "A3": 3, "A4": 5, "A5": 4}, 3.0),
    ("RANK(A3,A1:A5,1)", {"A1": 7, "A2": 3.5, "A3": 3.5, "A4": 1, "A5": 2}, 3.0),
    ("RANK(A2,A1:A5,1)", {"A1": 7, "A2": 3.5, "A3": 3.5, "A4": 1, "A5": 2}, 3.0),
    ("RANK(A1,A1:A5)", {"A1": 7, "A2": 3.5, "A3": 3.5, "A4": 1, "A5": 2}, 1.0),
    ("RANK(42,A1:A5)", {"A1": 7, "A2": 3.5}, E("#N/A")),
]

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

LOOKUP = [
    ("INDEX(A1:B2,2,2)", {"A1": "Apples", "A2": "Bananas", "B1": "Lemons", "B2": "Pears"},
     "Pears"),
    ("INDEX(A1:B2,2,1)", {"A1": "Apples", "A2": "Bananas", "B1": "Lemons", "B2": "Pears"},
     "Bananas"),
    ("INDEX(A1:A3,4)", {}, E("#REF!")),
    ("INDEX(A1:C1,2)", {"B1": 9}, 9.0),
    ("SUM(INDEX(A1:B3,0,2))", {"B1": 1, "B2": 2, "B3": 3}, 6.0),
    ("MATCH(39,B1:B4,1)", {"B1": 25, "B2": 38, "B3": 40, "B4": 41}, 2.0),
    ("MATCH(41,B1:B4,0)", {"B1": 25, "B2": 38, "B3": 40, "B4": 41}, 4.0),
    ("MATCH(40,B1:B4,-1)", {"B1": 25, "B2": 38, "B3": 40, "B4": 41}, E("#N/A")),
    ("MATCH(1,B1:B4)", {"B1": 25, "B2": 38}, E("#N/A")),
    ('MATCH("b*",A1:A3,0)', {"A1": "apple", "A2": "Banana", "A3": "berry"}, 2.0),
    ("MATCH(1.65,A1:A2,0)", {"A1": 1.6, "A2": 1.6500000000000008}, 2.0),
    ("VLOOKUP(1,A1:C3,3,TRUE)", {"A1": 0.457, "A2": 0.525, "A3": 0.616, "C1": 100, "C2": 200,
                                 "C3": 300}, 300.0),
    ("VLOOKUP(0.5,A1:C3,3,TRUE)", {"A1": 0.457, "A2": 0.525, "A3": 0.616, "C1": 100,
                                   "C2": 200, "C3": 300}, 100.0),
    ("VLOOKUP(0.1,A1:C3,3,TRUE)", {"A1": 0.457}, E("#N/A")),
    ("VLOOKUP(0.525,A1:C3,2,FALSE)", {"A1": 0.457, "A2": 0.525, "B2": "x"}, "x"),
    ("VLOOKUP(0.525,A1:C3,2,FALSE)", {"A1": 0.457, "A2": 0.525}, 0.0),
    ("VLOOKUP(1,A1:C3,4)", {"A1": 1}, E("#REF!")),
    ("VLOOKUP(1,A1:C3,0)", {"A1": 1}, E("#VALUE!")),
    ('HLOOKUP("Bearings",A1:C3,2,TRUE)', {"A1": "Axles", "B1": "Bearings", "C1": "Bolts",
                                         "A2": 4, "B2": 4, "C2": 9}, 4.0),
    ('HLOOKUP("B",A1:C3,3,TRUE)', {"A1": "Axles", "B1": "Bearings", "C1": "Bolts",
                                  "A3": 5, "B3": 7, "C3": 10}, 5.0),
    ("LOOKUP(4.19,A1:A5,B1:B5)", {"A1": 4.14, "A2": 4.19, "A3": 5.17, "A4": 5.77, "A5": 6.39,
                                  "B1": "red", "B2": "orange", "B3": "yellow"}, "orange"),
    ("LOOKUP(5,A1:A5,B1:B5)", {"A1": 4.14, "A2": 4.19, "A3": 5.17, "B2": "orange"}, "orange"),
    ("LOOKUP(0,A1:A5,B1:B5)", {"A1": 4.14}, E("#N/A")),
    ('_xlfn.XLOOKUP("b",A1:A3,B1:B3)', {"A1": "a", "A2": "b", "B2": 2}, 2.0),
    ('_xlfn.XLOOKUP("z",A1:A3,B1:B3,"none")', {"A1": "a"}, "none"),
    ('_xlfn.XLOOKUP("z",A1:A3,B1:B3)', {"A1": "a"}, E("#N/A")),
    ("_xlfn.XLOOKUP(25,A1:A3,B1:B3,0,1)", {"A1": 10, "A2": 20, "A3": 30, "B3": 3}, 3.0),
    ("_xlfn.XLOOKUP(25,A1:A3,B1:B3,0,-1)", {"A1": 10, "A2": 20, "A3": 30, "B2": 2}, 2.0),
    ("OFFSET(A1,2,1)", {"B3": 7}, 7.0),
    ("SUM(OFFSET(A1,1,0,2,2))", {"A2": 1, "B2": 2, "A3": 3, "B3": 4}, 10.0),
    ("OFFSET(A1,-1,0)", {}, E("#REF!")),
    ("ROW()", {}, 100.0),
    ("COLUMN()", {}, 26.0),
    ("ROW(C10)", {}, 10.0),
    ("COLUMN(D10)", {}, 4.0),
    ("ROWS(C1:E4)", {}, 4.0),
    ("COLUMNS(C1:E4)", {}, 3.0),
    ('INDIRECT("A2")', {"A2": 1.5}, 1.5),
    ('INDIRECT("A"&B1)', {"A3": 9, "B1": 3}, 9.0),
    ('SUM(INDIRECT("A1:A3"))', {"A1": 1, "A2": 2, "A3": 3}, 6.0),
    ('INDIRECT("R2C1",FALSE)', {"A2": 4}, 4.0),
    ('INDIRECT("no such")', {}, E("#REF!")),
]

INFORMATION = [
    ("ISNUMBER(A1)", {"A1": 1}, True),
    ('ISNUMBER("1")', {}, False),
    ("ISNUMBER(A1)", {"A1": True}, False),
    ("ISBLANK(A1)", {}, True),
    ("ISBLANK(A1)", {"A1": '=""'}, False),
    ('ISBLANK("")', {}, False),
    ("ISERROR(A1)", {"A1": "#REF!"}, True),
    ("ISERROR(1/0)", {}, True),
    ("ISERROR(A1)", {"A1": 1}, False),
    ("ISNA(A1)", {"A1": "#N/A"}, True),
    ("ISNA(1/0)", {}, False),
    ("ISTEXT(A1)", {"A1": "x"}, True),
    ("ISTEXT(A1)", {}, False),
    ("NA()", {}, E("#N/A")),
]

TEXT = [
    ('TEXT(1234.567,"$#,##0.00")', {}, "$1,234.57"),
    ('TEXT(0.285,"0.0%")', {}, "28.5%"),
    ('TEXT(1234.5678,"0.00E+00")', {}, "1.23E+03"),
    ('TEXT(0.2335,"0.000")', {}, "0.234"),
    ('TEXT(-1.5,"0")', {}, "-2"),
    ('TEXT(3,"0.0##")', {}, "3.0"),
    ('VALUE("$1,000")', {}, 1000.0),
    ('VALUE("1e3")', {}, 1000.0),
    ('VALUE("50%")', {}, 0.5),
    ('VALUE("x")', {}, E("#VALUE!")),
    ('_xlfn.CONCAT("The"," ","sun")', {}, "The sun"),
    ("_xlfn.CONCAT(A1:B2)", {"A1": "a1", "B1": "b1", "A2": "a2", "B2": "b2"}, "a1b1a2b2"),
    ('CONCATENATE("Stream population for ",A1," is ",A2,"/mile.")',
     {"A1": "brook trout", "A2": 32}, "Stream population for brook trout is 32/mile."),
    ('LEFT("Sale Price",4)', {}, "Sale"),
    ('LEFT("Sweden")', {}, "S"),
    ('RIGHT("Sale Price",5)', {}, "Price"),
    ('RIGHT("Stock Number")', {}, "r"),
    ('LEN("Phoenix, AZ")', {}, 11.0),
    ("LEN(A1)", {}, 0.0),
    ("LEN(A1)", {"A1": 12.5}, 4.0),
    ('MID("Fluid Flow",7,20)', {}, "Flow"),
    ('TRIM(" First Quarter   Earnings ")', {}, "First Quarter Earnings"),
    ('UPPER("total")', {}, "TOTAL"),
    ('REPT("ab",3)', {}, "ababab"),
    ('REPT("x",40000)', {}, E("#VALUE!")),            # past 32 767 characters
    ('LEFT("abc",-1)', {}, E("#VALUE!")),
]


@pytest.mark.parametrize("formula, cells, expected", OPERATORS)
def test_operators(formula, cells, expected):
    check(formula, cells, expected)


@pytest.mark.parametrize("formula, cells, expected", MATH)
def test_math(formula, cells, expected):
    check(formula, cells, expected)


@pytest.mark.parametrize("formula, cells, expected", STATISTICS)
def test_statistics(formula, cells, expected):
    check(formula, cells, expected)


@pytest.mark.parametrize("formula, cells, expected", LOGIC)
def test_logic(formula, cells, expected):
    check(formula, cells, expected)


@pytest.mark.parametrize("formula, cells, expected", LOOKUP)
def test_lookup(formula, cells, expected):
    check(formula, cells, expected)


@pytest.mark.parametrize("formula, cells, expected", INFORMATION)
def test_information(formula, cells, expected):
    check(formula, cells, expected)


@pytest.mark.parametrize("formula, cells, expected", TEXT)
def test_text(formula, cells, expected):
    check(formula, cells, expected)


def test_text_doubling_stops_at_excels_limit():
    """=H1&H1 down the rows grows as 2^n: #VALUE! once past 32 767 characters, not GB."""
    cells = {"A1": "ab"}
    for r in range(2, 201):
        cells[f"A{r}"] = f"=A{r - 1}&A{r - 1}"
    assert calc("A200", cells) == XlErr("#VALUE!")
    assert calc("LEN(A14)", cells) == 2.0 ** 14 and calc("A15", cells) == XlErr("#VALUE!")


def test_defined_names_workbook_and_sheet_scoped():
    cells = {"A1": 2, "A2": 5}
    names = {"RATE": "S!$A$1", "TWICE": "S!$A$1*2", "G": "9.81", "GONE": "#REF!"}
    assert calc("Rate*3", cells, names) == 6.0
    assert calc("TWICE+1", cells, names) == 5.0
    assert calc("G", cells, names) == 9.81
    assert calc("GONE", cells, names) == XlErr("#REF!")
    assert calc("NOPE", cells, names) == XlErr("#NAME?")
    # a name scoped to S wins over the workbook's name of the same spelling on S
    assert calc("Rate", cells, names, {("S", "RATE"): "S!$A$2"}) == 5.0
    assert calc("Rate", cells, names, {("T", "RATE"): "S!$A$2"}) == 2.0


def test_formula_limits():
    from rocketsheet.errors import FormulaError
    from rocketsheet.engine.parse import parse
    long_sum = "=" + "+".join(["1"] * 4000)          # 7 999 characters: Excel accepts it
    assert len(long_sum) < 8192
    assert calc(long_sum[1:]) == 4000.0
    with pytest.raises(FormulaError, match="nested too deeply"):
        parse("=" + "ABS(" * 65 + "1" + ")" * 65)
    parse("=" + "ABS(" * 64 + "1" + ")" * 64)
    with pytest.raises(FormulaError, match="longer than Excel allows"):
        parse("=" + "1+" * 4100 + "1")


REQUIRED_FUNCTIONS = """ABS SQRT EXP LN LOG LOG10 POWER PI SIN COS TAN ASIN ACOS ATAN ATAN2 SINH
COSH TANH DEGREES RADIANS SIGN INT TRUNC MOD ROUND ROUNDUP ROUNDDOWN CEILING FLOOR SUM
SUMPRODUCT SUMIF COUNT COUNTA COUNTBLANK COUNTIF AVERAGE AVERAGEIF MIN MAX MEDIAN STDEV STDEV.S
STDEV.P STDEVA VAR VAR.S VAR.P LARGE SMALL RANK IF IFS IFERROR IFNA AND OR NOT XOR TRUE FALSE
CHOOSE INDEX MATCH VLOOKUP HLOOKUP LOOKUP XLOOKUP OFFSET ROW ROWS COLUMN COLUMNS ISNUMBER
ISBLANK ISERROR ISNA ISTEXT NA TEXT VALUE CONCAT CONCATENATE LEFT RIGHT LEN""".split()


def test_every_required_function_is_in_the_registry_with_its_category():
    from rocketsheet.engine.functions.library import find
    for name in REQUIRED_FUNCTIONS:
        for spelled in (name, "_xlfn." + name, "_xlws." + name.lower()):
            spec = find(spelled)
            assert spec is not None, spelled
        assert spec.category in ("math", "statistics", "logic", "lookup", "text",
                                 "information"), name
        assert all(k in ("number", "text", "logical", "value", "criterion", "any", "ref",
                         "array", "numbers", "numbers_a", "logicals") for k in spec.kinds), name


def test_outside_functions_are_errors_never_run():
    for formula in ['WEBSERVICE("http://x")', 'FILTERXML("<a/>","//a")', 'CALL("k","f")',
                    'REGISTER.ID("k","f")', 'RTD("p",,"t")', 'INFO("directory")',
                    'CELL("filename")', "Excel|'[data.xlsx]S'!A1"]:
        assert calc(formula) == XlErr("#REF!"), formula
    assert calc('CELL("row",B7)') == 7.0
