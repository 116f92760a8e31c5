"""Structured references (Excel tables) as the A1 references they stand for, form by form,
as Excel stores them in the file (ECMA-376 Part 1, 18.17.6.x; Microsoft's "Using structured
references with Excel tables"): the table name, [#This Row], [#Data], [#Headers], [#All],
[#Totals], their allowed combinations, column ranges, escaped column names, and the forms
other writers store ([@Col], [Col] inside the table). A reference that names nothing is
#REF!; This Row outside the table's data rows is #VALUE!."""

from __future__ import annotations

import pytest

from rocketsheet.engine.structured import TableDef, Tables

#: tblFlight on sheet "Flight data": header row 2, data rows 3..8, totals row 9, columns B..F
FLIGHT = TableDef("tblFlight", "Flight data", 2, 2, 9, 6,
                  ("Time", "Speed", "Height", "Two words", "Mass [kg]"), 1, 1)
#: a table without a header row or a totals row: data rows 20..24, columns H..I
BARE = TableDef("Bare", "Flight data", 20, 8, 24, 9, ("X", "Y"), 0, 0)
TABLES = Tables([FLIGHT, BARE])
HOME = "Flight data"

CASES = [
    # (formula, sheet, row, col, the A1 text)
    ("=SUM(tblFlight[Speed])", HOME, 30, 1, "=SUM($C$3:$C$8)"),
    ("=SUM(tblFlight[[Speed]])", HOME, 30, 1, "=SUM($C$3:$C$8)"),
    ("=SUM(TBLFLIGHT[speed])", HOME, 30, 1, "=SUM($C$3:$C$8)"),           # any case
    ("=SUM(tblFlight)", HOME, 30, 1, "=SUM($B$3:$F$8)"),                  # the name alone
    ("=SUM(tblFlight[])", HOME, 30, 1, "=SUM($B$3:$F$8)"),
    ("=ROWS(tblFlight[#All])", HOME, 30, 1, "=ROWS($B$2:$F$9)"),
    ("=ROWS(tblFlight[#Data])", HOME, 30, 1, "=ROWS($B$3:$F$8)"),
    ("=ROWS(tblFlight[#Headers])", HOME, 30, 1, "=ROWS($B$2:$F$2)"),
    ("=ROWS(tblFlight[#Totals])", HOME, 30, 1, "=ROWS($B$9:$F$9)"),
    ("=tblFlight[[#Headers],[Height]]", HOME, 30, 1, "=$D$2"),
    ("=tblFlight[[#Totals],[Speed]]", HOME, 30, 1, "=$C$9"),
    ("=SUM(tblFlight[[#Headers],[#Data],[Speed]])", HOME, 30, 1, "=SUM($C$2:$C$8)"),
    ("=SUM(tblFlight[[#Data],[#Totals],[Speed]])", HOME, 30, 1, "=SUM($C$3:$C$9)"),
    ("=SUM(tblFlight[[#All],[Speed]])", HOME, 30, 1, "=SUM($C$2:$C$9)"),
    ("=SUM(tblFlight[[Speed]:[Two words]])", HOME, 30, 1, "=SUM($C$3:$E$8)"),
    ("=SUM(tblFlight[[Two words]:[Speed]])", HOME, 30, 1, "=SUM($C$3:$E$8)"),
    ("=SUM(tblFlight[[#Data],[Speed]:[Height]])", HOME, 30, 1, "=SUM($C$3:$D$8)"),
    ("=SUM(tblFlight[ [#Data], [Speed]:[Height] ])", HOME, 30, 1, "=SUM($C$3:$D$8)"),
    ("=SUM(tblFlight[[Mass '[kg']]])", HOME, 30, 1, "=SUM($F$3:$F$8)"),   # ' escapes
    # this row, as Excel stores it: the column absolute, the row relative (filled down)
    ("=tblFlight[[#This Row],[Time]]*2", HOME, 5, 4, "=$B5*2"),
    ("=SUM(tblFlight[[#This Row],[Time]:[Height]])", HOME, 7, 7, "=SUM($B7:$D7)"),
    ("=tblFlight[@Speed]+tblFlight[@[Two words]]", HOME, 4, 8, "=$C4+$E4"),
    ("=[@Speed]+[@[Mass '[kg']]]", HOME, 4, 4, "=$C4+$F4"),     # inside the table
    ("=SUM([Speed])", HOME, 4, 4, "=SUM($C$3:$C$8)"),
    ("=SUM(Bare[Y])", HOME, 30, 1, "=SUM($I$20:$I$24)"),
    # another sheet names the table's sheet, quoted
    ("=MAX(tblFlight[Height])", "Results", 1, 2, "=MAX('Flight data'!$D$3:$D$8)"),
    ("=INDEX(tblFlight[Time],MATCH(B1,tblFlight[Height],0))", "Results", 2, 2,
     "=INDEX('Flight data'!$B$3:$B$8,MATCH(B1,'Flight data'!$D$3:$D$8,0))"),
    # what is not a structured reference stays as it is
    ('="tblFlight[Speed]"&A1', HOME, 30, 1, '="tblFlight[Speed]"&A1'),
    ("=[1]Sheet1!A1+'[Book.xlsx]Sheet'!B2", HOME, 4, 4, "=[1]Sheet1!A1+'[Book.xlsx]Sheet'!B2"),
    ("=tblFlightX+tblFlight.5", HOME, 30, 1, "=tblFlightX+tblFlight.5"),
    # nothing named: #REF!; this row outside the data rows: #VALUE!
    ("=SUM(tblFlight[Nope])", HOME, 30, 1, "=SUM(#REF!)"),
    ("=SUM(Bare[#Headers])", HOME, 30, 1, "=SUM(#REF!)"),
    ("=SUM(Bare[#Totals])", HOME, 30, 1, "=SUM(#REF!)"),
    ("=SUM(tblFlight[[#Headers],[#Totals]])", HOME, 30, 1, "=SUM(#REF!)"),
    ("=SUM(tblFlight[[Time],[Height]])", HOME, 30, 1, "=SUM(#REF!)"),
    ("=SUM(tblFlight[[Time]:[Nope]])", HOME, 30, 1, "=SUM(#REF!)"),
    ("=SUM(tblFlight[[#This Row],[#Data]])", HOME, 5, 1, "=SUM(#REF!)"),
    ("=SUM(tblFlight[[Speed]", HOME, 30, 1, "=SUM(#REF!"),       # unclosed
    ("=tblFlight[[#This Row],[Speed]]", HOME, 9, 1, "=#VALUE!"),  # the totals row
    ("=tblFlight[[#This Row],[Speed]]", "Results", 5, 1, "=#VALUE!"),
]


@pytest.mark.parametrize("formula, sheet, row, col, want", CASES)
def test_structured_reference_as_a1(formula, sheet, row, col, want):
    assert TABLES.rewrite(formula, sheet, row, col) == want


def test_a_defined_names_text_has_no_row_of_its_own():
    assert TABLES.rewrite("tblFlight[Height]", None) == "'Flight data'!$D$3:$D$8"
    assert TABLES.rewrite("tblFlight[[#This Row],[Height]]", None) == "#REF!"


def test_a_table_the_file_does_not_define_is_ref():
    none = Tables([])
    assert none.rewrite("=SUM(tblFlight[Speed])+1", HOME, 1, 1) == "=SUM(#REF!)+1"
    assert none.rewrite("=[@Speed]*2", HOME, 1, 1) == "=#REF!*2"
    assert none.rewrite("=[1]Sheet1!A1", HOME, 1, 1) == "=[1]Sheet1!A1"


@pytest.mark.parametrize("tables, formula, want", [
    (TABLES, "=SUM(B3:B8)", False),              # no table's name, no bracket
    (TABLES, "=SUM(TBLFLIGHT)", True),           # a name in any case, no bracket
    (TABLES, "=bare*2", True),                   # the second table's name
    (TABLES, "=BAR*2", False),                   # a name's start is not the name
    (Tables([]), "=SUM(tblFlight)", False),      # no table defined: no name to find
    (Tables([]), "=[@Speed]*2", True),           # a bracket is looked at, tables or not
])
def test_mentioned_is_a_table_name_or_a_bracket(tables, formula, want):
    assert tables.mentioned(formula) is want
