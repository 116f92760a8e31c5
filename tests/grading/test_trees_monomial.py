"""grading.trees.monomial: a product of powers of cells, however it is written."""

from __future__ import annotations

import math

import pytest

from rocketsheet.engine.parse import parse
from rocketsheet.grading.trees import monomial

V, G = (None, 22, 3), (None, 11, 2)


@pytest.mark.parametrize("text", ["C22^2/(2*B11)", "C22*C22/2/B11", "POWER(C22,2)/2/B11",
                                  "0.5*C22*C22/B11", "(C22^2)/(2*B11)", "C22*(C22/(B11*2))",
                                  "SQRT(C22^4)/B11/2"])
def test_half_v_squared_over_g(text):
    coef, ex = monomial(parse(text))
    assert coef == 0.5 and ex == {V: 2.0, G: -1.0}


def test_pi_and_signs():
    coef, ex = monomial(parse("-PI()*C22^2/4"))
    assert coef == -math.pi / 4 and ex == {V: 2.0}


@pytest.mark.parametrize("text", ["C22+B11", "C22^B11", "EXP(C22)", "C22/0", "SQRT(-C22)"])
def test_not_a_monomial(text):
    assert monomial(parse(text)) is None
