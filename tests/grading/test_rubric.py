"""The fixed rubric: missing work is failed, never dropped; scores are monotone in the work."""

from __future__ import annotations

import json
import random

import pytest
from click.testing import CliRunner
from openpyxl import load_workbook

from conftest import build_method_key, copy_into

from rocketsheet import cli as cli_module
from rocketsheet.sheets.builder import write_workbook
from rocketsheet.grading import DEFAULT_WEIGHTS, Rubric, load_rubric, parse_parts, validate
from rocketsheet.model.presets import paper_scenario

#: the sheets of each part, as the key names them
SHEETS = {"simplified": "Simplified", "numerical": "Numerical", "fieldlog": "Field Log",
          "fm": "Fehskens-Malewicki", "web": "Web Numerical"}


@pytest.fixture(scope="module")
def key(tmp_path_factory, method_key_file):
    """The paper's key without the report sheets no part reads (conftest.method_key_file):
    the tests below validate it, or a copy with a cell deleted, one part at a time."""
    return copy_into(method_key_file, tmp_path_factory.mktemp("r"))


#: The deletion tests change and validate a key five times each: they take the paper's key at
#: dt = 0.25 s (the same sheets, parts and formulas in a fifth of the table rows; validate
#: judges a key on its own inputs, so it scores 100 like the paper's) without the report
#: sheets no part reads (conftest.build_method_key), which openpyxl loads and saves and
#: validate checks in about a quarter of the whole dt = 0.05 s key's time.
SHORT_DT_S = 0.25


@pytest.fixture(scope="module")
def short_key(tmp_path_factory):
    scenario = paper_scenario().map(lambda p: p.replace(dt_s=SHORT_DT_S))
    return write_workbook(build_method_key(scenario), tmp_path_factory.mktemp("r") / "short.xlsx")


@pytest.fixture(scope="module")
def key_cells(short_key) -> tuple:
    """(sheet, "B6") of every formula cell of the short key, read once for the module."""
    return tuple(_formula_cells(short_key))


def _delete(src, dst, cells):
    wb = load_workbook(src)
    for sheet, ref in cells:
        wb[sheet][ref] = None
    wb.save(dst)
    return dst


def _formula_cells(path):
    wb = load_workbook(path)
    out = []
    for ws in wb.worksheets:
        for row in ws.iter_rows():
            for c in row:
                if isinstance(c.value, str) and c.value.startswith("="):
                    out.append((ws.title, c.coordinate))
    return out


def test_default_weights_sum_to_100_and_favour_the_numerical_method():
    parts = Rubric().parts
    assert sum(DEFAULT_WEIGHTS[p] for p in parts) == 100
    assert DEFAULT_WEIGHTS["numerical"] == max(DEFAULT_WEIGHTS.values())
    assert DEFAULT_WEIGHTS["fieldlog"] <= 5


@pytest.mark.slow
def test_key_minus_one_part_loses_exactly_that_parts_weight(short_key, key_cells, tmp_path,
                                                             paper_key_report):
    assert paper_key_report.score() == 100
    for part, sheet in SHEETS.items():
        path = _delete(short_key, tmp_path / f"no-{part}.xlsx",
                       [c for c in key_cells if c[0] == sheet])
        rep = validate(path)
        assert rep.score() == pytest.approx(100 - DEFAULT_WEIGHTS[part], abs=0.05), part
        assert not rep.passed


@pytest.mark.slow
def test_removing_work_never_raises_the_score(short_key, key_cells, tmp_path):
    """Random deletions of the key's formula cells, in a chain: each step's score is at most
    the previous one."""
    rng = random.Random(9)
    cells = list(key_cells)
    rng.shuffle(cells)
    path, previous = short_key, 100.0
    for step in range(5):
        chunk = cells[step * 40:(step + 1) * 40] if step < 4 else cells[160:400]
        path = _delete(path, tmp_path / f"step{step}.xlsx", chunk)
        score = validate(path).score()
        assert score <= previous, (step, score, previous)
        previous = score
    assert previous < 100


def test_parts_option_and_parts_table(key, tmp_path):
    assert parse_parts("numerical,simplified") == ("simplified", "numerical")
    assert parse_parts("Fehskens-Malewicki") == ("fm",)
    w = tmp_path / "w.toml"
    w.write_text("[parts]\nnumerical = 60\nsimplified = true\n")
    r = load_rubric(w)
    assert r.parts == ("simplified", "numerical") and r.weight["numerical"] == 60
    runner = CliRunner()
    res = runner.invoke(cli_module.cli, ["validate", str(key), "--parts", "numerical",
                                         "--json"])
    assert res.exit_code == 0, res.output
    d = json.loads(res.output)
    assert set(d["parts"]) == {"numerical"} and d["score"] == 100
    assert {c["part"] for c in d["checks"]} <= {"numerical", "integrity"}
    res = runner.invoke(cli_module.cli, ["validate", str(key), "--parts", "bogus"])
    assert res.exit_code == 2 and "unknown part 'bogus'" in res.output


@pytest.mark.slow
def test_no_expected_hides_the_answers(key, tmp_path):
    cells = [("Numerical", "I9")]
    path = _delete(key, tmp_path / "noapogee.xlsx", cells)
    runner = CliRunner()
    res = runner.invoke(cli_module.cli, ["validate", str(path), "--no-expected", "--parts",
                                         "numerical"])
    assert res.exit_code == 1
    assert "114.283" not in res.output and "expected" not in res.output.split("\n", 1)[1]
    res = runner.invoke(cli_module.cli, ["validate", str(path), "--parts", "numerical"])
    assert "expected 114.283 m" in res.output


def test_an_exception_inside_the_validator_is_exit_3(key, monkeypatch):
    """The one validator every path calls (grading.validate) raising: exit 3, the file and
    the exception named (the worker is forked from this process, so it sees the patch)."""
    import rocketsheet.grading as grading

    def boom(*a, **k):
        raise KeyError("oops")
    monkeypatch.setattr(grading, "validate", boom)
    res = CliRunner().invoke(cli_module.cli, ["validate", str(key)])
    assert res.exit_code == 3
    assert "internal error while checking key.xlsx: KeyError" in res.output


def test_implausible_inputs_warn_and_weigh_only_when_asked(tmp_path):
    """Cd 0.77 (the paper's value before the launch-lug allowance): a warning, judged on
    its own inputs; the plausibility weight is the grader's."""
    from handmade import team_workbook
    path = team_workbook(tmp_path / "cd.xlsx", values={"cd": 0.77})
    rubric = Rubric(parts=("numerical",))
    rep = validate(path, rubric=rubric)
    assert rep.passed and rep.score() == 100
    [w] = rep.warnings
    assert w.found == 0.77 and w.assigned == 0.95 and "Cd" in w.message
    weighted = rubric.with_weights({"plausibility": 10})
    rep = validate(path, rubric=weighted)
    assert rep.passed and rep.score() < 100
