"""The operators and their precedence (engine/operators.py), a few text operations, defined names
and Excel's formula limits, one row each: (formula, cells, expected). Expected values are
Excel's documented behaviour (the examples of Microsoft's function reference, and Excel's rules
for blanks, text, booleans and errors)."""

from __future__ import annotations

import pytest

from formulacheck import E, calc, check
from rocketsheet.engine.values import XlErr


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


@pytest.mark.parametrize("formula, cells, expected", OPERATORS)
def test_operators(formula, cells, expected):
    check(formula, cells, expected)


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
