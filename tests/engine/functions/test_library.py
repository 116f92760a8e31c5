"""The function library (engine/functions/library.py, registry.py): every function the
assignment needs is registered under its category, and functions that reach outside the
workbook are errors, never run."""

from __future__ import annotations

from formulacheck import calc
from rocketsheet.engine.values import XlErr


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
