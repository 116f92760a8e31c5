"""The NumPy comparison of a float column gives the rows the scalar rule gives.

The scalar rule is written here as the README states it: a value passes when both it and the
expected value are finite and |found - expected| <= max(abs_tol, rel_tol * |expected|); drag
may have either sign; row 0 of a ROW0_FREE column may be typed as 0."""

from __future__ import annotations

import math
import random
from types import SimpleNamespace

import numpy as np
import pytest

from rocketsheet.grading.checks.numerical import ROW0_FREE, _Numerical
from rocketsheet.grading.report import Tolerances


def scalar_bad(key, head, expected, tol):
    bad = []
    for i, (v, e) in enumerate(zip(head, expected)):
        def close(x):
            return math.isfinite(x) and math.isfinite(e) and \
                abs(x - e) <= max(tol.abs, tol.rel * abs(e))
        if i == 0 and key in ROW0_FREE and (close(v) or v == 0):
            continue
        if close(v) or (key == "drag" and close(-v)):
            continue
        bad.append(i)
    return bad


def near(rng, e, tol):
    """Values around the tolerance edge of e, and the awkward floats."""
    edge = max(tol.abs, tol.rel * abs(e))
    return rng.choice([e, -e, e + edge, e - edge, e + 2 * edge, math.nextafter(e + edge, math.inf),
                       0.0, -0.0, math.nan, math.inf, -math.inf, e * (1 + 1e-12), 1e300])


@pytest.mark.parametrize("key", ["time", "drag", "height", "other"])
def test_vectorised_compare_is_the_scalar_rule(key):
    rng = random.Random(7)
    tol = Tolerances()
    check = SimpleNamespace(ctx=SimpleNamespace(tol=tol))
    for _ in range(300):
        n = rng.randint(1, 40)
        expected = [rng.choice([0.0, 1.0, -2.5, 1e-9, 123.456, rng.uniform(-1e3, 1e3), math.nan])
                    for _ in range(n)]
        head = [near(rng, e if math.isfinite(e) else 1.0, tol) for e in expected]
        got = _Numerical._compare_floats(check, key, head, np.array(expected), key == "drag")
        assert got == scalar_bad(key, head, expected, tol), (head, expected)
