"""The held-out hand-style corpus (holdout.py): the same verdicts as test_handstyle.py, over
layouts the matcher was not tuned on."""

from __future__ import annotations

import pytest

import holdout
from verdicts import check

CASES = holdout.cases()


@pytest.mark.parametrize("case_id", [c.id for c in CASES])
def test_holdout_file(case_id, validated_holdout):
    meta, proc = validated_holdout[case_id]
    check(meta, proc)
