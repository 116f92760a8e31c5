"""LibreOffice's REGEX, as a LibreOffice team cleans Table 1's flags with it
(=VALUE(REGEX(D4;"[^0-9.]";"";"g")) for "82 C"), stored as LibreOffice writes it in an .xlsx:
``_xlfn.ORG.LIBREOFFICE.REGEX``. The expected values follow LibreOffice's help for REGEX
(the match without a replacement, #N/A where there is none; the first match replaced, every
one with "g", the n-th with an occurrence; $1 a group of the expression); the LibreOffice
test checks the same cells against LibreOffice's own recalculation. A pattern that could
take exponential time on a crafted text is refused."""

from __future__ import annotations

from formulacheck import assert_cells, column_book, file_values, sheet_values
from lobatch import only, reads_the_run, recalculate_file

DATA = ["82 C", "91 S", "11.9 P", "abc123def45", "no digits"]
CELLS = {
    "C1": ('VALUE(_xlfn.ORG.LIBREOFFICE.REGEX(A1,"[^0-9.]","","g"))', 82.0),
    "C2": ('VALUE(_xlfn.ORG.LIBREOFFICE.REGEX(A3,"[^0-9.]","","g"))', 11.9),
    "C3": ('_xlfn.ORG.LIBREOFFICE.REGEX(A4,"[0-9]+")', "123"),
    "C4": ('_xlfn.ORG.LIBREOFFICE.REGEX(A4,"[0-9]+",,2)', "45"),
    "C5": ('_xlfn.ORG.LIBREOFFICE.REGEX(A5,"[0-9]+")', "#N/A"),
    "C6": ('_xlfn.ORG.LIBREOFFICE.REGEX(A5,"[0-9]+","#")', "no digits"),
    "C7": ('_xlfn.ORG.LIBREOFFICE.REGEX(A4,"[0-9]+","#")', "abc#def45"),
    "C8": ('_xlfn.ORG.LIBREOFFICE.REGEX(A4,"[0-9]+","#",2)', "abc123def#"),
    "C9": ('_xlfn.ORG.LIBREOFFICE.REGEX(A2,"([0-9]+) ([A-Z])","$2-$1")', "S-91"),
    "C10": ('_xlfn.ORG.LIBREOFFICE.REGEX(A1,"[a-z]+","x","g")', "82 C"),
}


def _book(path):
    wb, ws = column_book(DATA)
    for ref, (formula, _) in CELLS.items():
        ws[ref] = "=" + formula
    wb.save(path)
    return path


EXPECTED = {ref: want for ref, (_, want) in CELLS.items()}


def test_regex_as_libreoffice_documents_it(tmp_path):
    assert_cells(file_values(_book(tmp_path / "r.xlsx"), "Log"), EXPECTED)


def test_a_pattern_of_nested_quantifiers_is_refused():
    from rocketsheet.engine.functions.text import regex
    from rocketsheet.engine.values import XlErr
    assert regex("a" * 40 + "!", "(a+)+$") == XlErr("#VALUE!")
    assert regex("x", "[" * 300) == XlErr("#VALUE!")
    assert regex("x", "(") == XlErr("#VALUE!")


recalculate_file("regex", _book, "r.xlsx")


@reads_the_run
def test_regex_agrees_with_libreoffice(recalculated):
    assert_cells(sheet_values(only(recalculated, "regex")[1], "Log"), EXPECTED)
