"""Every engine path has a bound that does not depend on the machine's patience: the cases
that ran past 30 s (or took gigabytes) where the bound is 15 s, measured as the issue
measured them (`validate --timeout 30`), and their values against Excel's, worked out in
tests/helpers/boundcorpus.py."""

from __future__ import annotations

import json
import random
import re

import pytest

import boundcorpus
from conftest import run_cli

#: The bound of one case: `validate` and `calc` each finish within it.
BOUND_S = 15


@pytest.mark.parametrize("name", sorted(boundcorpus.ALL))
def test_case_finishes_within_its_bound_with_excels_values(tmp_path, name):
    path, expected = boundcorpus.ALL[name](tmp_path)
    r = run_cli("validate", str(path), "--json", "--timeout", "30")
    assert r.returncode == 1, r.stderr        # evaluated; it is just not a rocket workbook
    assert r.seconds < BOUND_S, r.seconds
    r = run_cli("calc", str(path), "--json", "--timeout", "30")
    assert r.returncode == 0, r.stderr
    assert r.seconds < BOUND_S, r.seconds
    sheet = next(iter(json.loads(r.stdout))).split("!")[0]
    got = json.loads(r.stdout)
    assert {k: got[f"{sheet}!{k}"] for k in expected} == expected


def _regex(pattern: str):
    """Excel's wildcards as a regular expression, the independent (backtracking) model."""
    out, i = [], 0
    while i < len(pattern):
        ch = pattern[i]
        if ch == "~" and i + 1 < len(pattern):
            out.append(re.escape(pattern[i + 1]))
            i += 2
            continue
        out.append(".*" if ch == "*" else "." if ch == "?" else re.escape(ch))
        i += 1
    return re.compile("".join(out), re.S | re.I)


def test_wildcard_matcher_agrees_with_a_regular_expression_on_short_patterns():
    from rocketsheet.engine.functions.criteria import Wildcard
    rnd = random.Random(23)
    for _ in range(20_000):
        p = "".join(rnd.choice("ab*?~") for _ in range(rnd.randint(0, 6)))
        t = "".join(rnd.choice("abAB*?~") for _ in range(rnd.randint(0, 8)))
        rx, w = _regex(p), Wildcard(p)
        assert w.fullmatch(t) == bool(rx.fullmatch(t)), (p, t)
        m = rx.search(t)
        assert w.search(t) == (m.start() if m else -1), (p, t)


def test_a_name_cycle_is_a_circular_reference(tmp_path):
    from openpyxl import Workbook
    from openpyxl.workbook.defined_name import DefinedName
    wb = Workbook()
    ws = wb.active
    ws.title = "N"
    wb.defined_names["x"] = DefinedName("x", attr_text="y+1")
    wb.defined_names["y"] = DefinedName("y", attr_text="x*2")
    wb.defined_names["z"] = DefinedName("z", attr_text="N!$A$1")
    ws["A1"], ws["B1"], ws["B2"] = 3, "=z*2", "=x"
    wb.save(tmp_path / "cycle.xlsx")
    r = run_cli("calc", str(tmp_path / "cycle.xlsx"))
    assert r.returncode == 2
    assert r.stderr.strip() == ("Error: circular reference: the defined name X refers to "
                                "itself (X -> Y -> X), used in N!B2")
