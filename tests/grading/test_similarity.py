"""Copy detection on a class built blind: tests/data/corpus20 (see its README.md), 30 honest
teams and 13 copies, each copy disguised (tabs swapped, a number typed in an empty cell, a row
inserted above the table, a LibreOffice re-save, another team's formulas pasted into one's own
template, cells moved, a chart added, an input changed, labels retyped...).

The truth is the corpus's own manifest.json, written by its generator: which file copies which.
"""

from __future__ import annotations

import csv
import json
from itertools import combinations
from pathlib import Path

import pytest

import corpus20_class
from rocketsheet.grading import similarity

CORPUS = corpus20_class.CORPUS
#: one worker for both modules that check this class: its reports are made once
pytestmark = pytest.mark.xdist_group("corpus20")
MANIFEST = json.loads((CORPUS / "manifest.json").read_text(encoding="utf-8"))["files"]
COPIES = {Path(f["file"]).name: f for f in MANIFEST if f["kind"] == "copy"}
HONEST = sorted(Path(f["file"]).name for f in MANIFEST if f["kind"] == "honest")


@pytest.fixture(scope="module")
def pairs():
    entries = list(corpus20_class.submissions().values())
    return {frozenset((p.a, p.b)): p for p in similarity.find_pairs(entries,
                                                                    corpus20_class.course()[0])}


def test_the_corpus_is_what_its_manifest_says():
    assert len(HONEST) == 30 and len(COPIES) == 13
    assert sorted(p.name for p in (CORPUS / "submissions").iterdir()) == \
        sorted(HONEST + list(COPIES))


@pytest.mark.slow
@pytest.mark.parametrize("copy", sorted(COPIES), ids=lambda c: f"{c}:" + "+".join(
    COPIES[c]["disguises"]))
def test_every_planted_copy_is_found_by_its_formulas(pairs, copy):
    original = Path(COPIES[copy]["original"]).name
    pair = pairs.get(frozenset((copy, original)))
    assert pair is not None, f"{copy} (a copy of {original}) not found"
    assert "same formulas" in pair.kinds, pair


@pytest.mark.slow
def test_no_two_honest_teams_are_paired(pairs):
    false = [tuple(sorted(p)) for p in pairs if set(p) <= set(HONEST)]
    assert false == []


@pytest.mark.slow
def test_every_pair_is_a_copy_and_its_original_or_two_copies_of_one(pairs):
    def source(name):
        return Path(COPIES[name]["original"]).name if name in COPIES else name
    for a, b in (tuple(sorted(p)) for p in pairs):
        assert source(a) == source(b), (a, b, pairs[frozenset((a, b))].evidence)


@pytest.mark.slow
def test_copies_with_their_own_inputs_are_found_by_formulas_alone(pairs):
    """t13-b and t16-b pasted another team's formulas into their own template: their own
    inputs and token, so the numbers differ and only the formulas tell."""
    for copy in ("t13-b.xlsx", "t16-b.xlsx"):
        assert COPIES[copy]["token"].startswith("copier's own")
        pair = pairs[frozenset((copy, Path(COPIES[copy]["original"]).name))]
        assert "same formulas" in pair.kinds and "same token" not in pair.kinds, pair


def test_similar_csv_keeps_each_pair_on_one_row(tmp_path):
    pair = similarity.Pair("a\nb.xlsx", "=c.xlsx", ("same formulas",), ("x\ny",))
    out = similarity.write_similar_csv(tmp_path / "similar.csv", [pair])
    rows = list(csv.reader(out.open(newline="", encoding="utf-8")))
    assert rows[0] == list(similarity.SIMILAR_FIELDS) and len(rows) == 2
    assert rows[1][1].startswith("'=")


def test_what_the_whole_class_shares_is_no_evidence():
    """Ten files with one formula column each, the same in all: no pair. Two of them share
    five more items the others lack: that pair, and only it, scores 1."""
    common = {"columns": {"c0": 1}}
    fps = [dict(common) for _ in range(10)]
    for i in (3, 7):
        fps[i] = {"columns": {"c0": 1, **{f"x{k}": 1 for k in range(5)}}}
    scores = similarity.likeness(fps)
    assert set(scores) == {(3, 7)}
    assert scores[(3, 7)].formulas == 1.0 and scores[(3, 7)].shared_formulas == 5
    for i, j in combinations(range(10), 2):
        if (i, j) != (3, 7):
            assert (i, j) not in scores
