"""The held-out hand-style corpus (holdout.py): the same verdicts as test_handstyle.py, over
layouts the matcher was not tuned on."""

from __future__ import annotations

import pytest

import holdout
from cli_agrees import assert_cli_agrees_on_one_failure
from verdicts import check

CASES = holdout.cases()

#: Held-out cases the validator gets wrong, measured once when the holdout was written and
#: kept failing on purpose (strict xfail: a fix makes this test say so). Fixing them by
#: looking at the case would turn the holdout into tuning data.
KNOWN_MISSES: dict = {}


@pytest.mark.parametrize("case_id", [
    pytest.param(c.id, marks=pytest.mark.xfail(reason=KNOWN_MISSES[c.id], strict=True))
    if c.id in KNOWN_MISSES else c.id for c in CASES])
def test_holdout_file(case_id, validated_holdout):
    meta, proc = validated_holdout[case_id]
    check(meta, proc)


def test_cli_agrees_with_in_process_holdout(validated_holdout):
    """The console script gives the exit code and report the in-process run gave."""
    assert_cli_agrees_on_one_failure(validated_holdout)
