"""The validator over the hand-style corpus (generate.py).

Correct workbooks must pass (exit 0) with no mistake named; wrong ones must fail (exit 1) with
the mistake named in words; debatable ones must get a clean verdict. One test per file.
"""

from __future__ import annotations

import pytest

import generate
from cli_agrees import assert_cli_agrees
from verdicts import check

CASES = generate.cases()


@pytest.mark.parametrize("case_id", [c.id for c in CASES])
def test_handstyle_file(case_id, validated):
    meta, proc = validated[case_id]
    check(meta, proc)


def test_cli_agrees_with_in_process(validated):
    """The console script gives the exit code and report the in-process run gave."""
    assert_cli_agrees(validated)
