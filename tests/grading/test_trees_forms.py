"""grading.trees: a product of powers (monomial), a weighted sum (linear) and the terms of a sum, however they are written."""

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


from rocketsheet.grading.trees import linear, terms  # noqa: E402

MO, MP = (None, 17, 2), (None, 10, 2)


@pytest.mark.parametrize("text", ["B17-B10/2", "(2*B17-B10)/2", "B17-0.5*B10",
                                  "-(B10/2)+B17", "SUM(B17,-B10/2)"])
def test_linear_burnout_mass(text):
    assert linear(parse(text)) == (0.0, {MO: 1.0, MP: -0.5})


def test_sum_of_a_short_range_is_its_cells():
    assert [(s, n[2]) for s, n in terms(parse("SUM(B6:B7)-B9"))] == [(1, 6), (1, 7), (-1, 9)]
    assert len(terms(parse("SUM(B1:B100)"))) == 1              # a column: one term


def test_linear_reads_a_short_range_as_terms_does():
    # a launch mass of rest + payload written SUM(B6:B7), less half the propellant
    assert linear(parse("SUM(B6:B7)-B10/2")) == (0.0, {(None, 6, 2): 1.0, (None, 7, 2): 1.0,
                                                      MP: -0.5})
    assert linear(parse("SUM(B1:B100)")) is None               # a column is not a weighted sum


def test_nodes_in_pre_order():
    from rocketsheet.grading.trees import nodes
    t = parse("LN(COSH(A1))+LN(1+B2)")
    assert [n[1] for n in nodes(t, lambda n: n[0] == "fn")] == ["LN", "COSH", "LN"]
