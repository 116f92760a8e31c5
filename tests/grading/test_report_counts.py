"""Report wording on an unprogrammed table: a count of differing rows never exceeds the rows found."""

from __future__ import annotations

import re

from rocketsheet.sheets.builder import build_workbook, write_workbook
from rocketsheet.grading import validate
from rocketsheet.model.presets import paper_scenario


def test_empty_table_is_reported_as_not_programmed(tmp_path):
    path = write_workbook(build_workbook(paper_scenario(), student=True), tmp_path / "t.xlsx")
    rep = validate(path)
    texts = [c.message for c in rep.failed if c.part == "numerical" and c.name.endswith(" column")]
    assert texts, "the empty template's columns must fail"
    for text in texts:
        m = re.search(r"(\d+) of (\d+) rows differ", text)
        assert m is None or int(m.group(1)) <= int(m.group(2)), text
        assert "not programmed" in text, text
