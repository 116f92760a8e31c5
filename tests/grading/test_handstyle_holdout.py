"""The held-out hand-style corpus (tests/helpers/handstyle/holdout.py): the same verdicts as
test_handstyle.py, over layouts the matcher was not tuned on."""

from __future__ import annotations

import pytest

import holdout
from corpus import validate_case
from verdicts import check

pytestmark = pytest.mark.spread       # one file per test: any worker takes the next
CASES = {c.id: c for c in holdout.cases()}

#: Held-out cases the validator gets wrong, measured once when the holdout was written and
#: kept failing on purpose (strict xfail: a fix makes this test say so). Fixing them by
#: looking at the case would turn the holdout into tuning data.
KNOWN_MISSES: dict = {}


@pytest.mark.slow
@pytest.mark.parametrize("case_id", [
    pytest.param(c, marks=pytest.mark.xfail(reason=KNOWN_MISSES[c], strict=True))
    if c in KNOWN_MISSES else c for c in CASES])
def test_holdout_file(case_id, tmp_path):
    check(*validate_case(CASES[case_id], tmp_path))
