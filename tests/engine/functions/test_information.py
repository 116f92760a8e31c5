"""The information functions (engine/functions/information.py), one row each: (formula, cells,
expected). Expected values are Excel's documented behaviour (the examples of Microsoft's
function reference, and Excel's rules for blanks, text, booleans and errors)."""

from __future__ import annotations

import pytest

from formulacheck import E, check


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


@pytest.mark.parametrize("formula, cells, expected", INFORMATION)
def test_information(formula, cells, expected):
    check(formula, cells, expected)
