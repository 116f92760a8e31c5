"""The validator over the hand-style corpus (tests/helpers/handstyle/generate.py).

Correct workbooks must pass (exit 0) with no mistake named; wrong ones must fail (exit 1) with
the mistake named in words; debatable ones must get a clean verdict. One test per file, each
writing and validating its own file.
"""

from __future__ import annotations

import pytest

import generate
from cli_agrees import assert_cli_agrees
from corpus import validate_case
from verdicts import check

pytestmark = pytest.mark.spread       # one file per test: any worker takes the next
CASES = {c.id: c for c in generate.cases()}


@pytest.mark.slow
@pytest.mark.parametrize("case_id", list(CASES))
def test_handstyle_file(case_id, tmp_path):
    check(*validate_case(CASES[case_id], tmp_path))


@pytest.mark.slow
def test_cli_agrees_with_in_process(tmp_path):
    """The console script gives the exit code and report the in-process run gives."""
    assert_cli_agrees(list(CASES.values()), tmp_path)
