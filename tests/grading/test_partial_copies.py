"""A partial copy: one team pastes another team's programmed cells of one or two parts into
its own, otherwise honest, workbook (its own inputs and token).

The class is a part of tests/data/corpus20 (30 honest teams built blind, see its README); the
copy is made here: t01's own file with t21's Numerical and Web Numerical formulas pasted over
t01's, cell for cell, as the copier handed it in in place of its own work. Which file copies
which is known by construction.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from openpyxl import load_workbook

import corpus20_class
from rocketsheet.grading import similarity

CORPUS = corpus20_class.CORPUS
#: on the worker of test_similarity, whose reports of the class it reuses
pytestmark = pytest.mark.xdist_group("corpus20")
CLASS = [f"t{n:02d}.xlsx" for n in range(1, 17)] + ["t21.xlsx"]
COPIER, ORIGINAL = "t01.xlsx", "t21.xlsx"


def _programmed(ws) -> set:
    return {c.coordinate for row in ws.iter_rows() for c in row
            if isinstance(c.value, str) and c.value.startswith("=")}


def paste_parts(copier: Path, original: Path, sheets, out: Path) -> Path:
    """The copier's workbook with the programmed cells of ``sheets`` (every cell that holds
    a formula in either file) pasted from the original; the copier's inputs stay."""
    wb, src = load_workbook(copier), load_workbook(original)
    for title in sheets:
        for ref in _programmed(wb[title]) | _programmed(src[title]):
            wb[title][ref] = src[title][ref].value
    wb.save(out)
    return out


def pairs_of(files: list[Path]) -> dict:
    """The pairs of these files: the class's own files from its shared reports, the others
    checked here."""
    handed_in = corpus20_class.submissions()
    entries = [handed_in[f.name] if f.parent == CORPUS / "submissions" else
               corpus20_class.entry(f) for f in files]
    return {frozenset((p.a, p.b)): p for p in similarity.find_pairs(entries,
                                                                    corpus20_class.course()[0])}


@pytest.fixture(scope="module")
def with_copy(tmp_path_factory) -> dict:
    folder = tmp_path_factory.mktemp("class")
    copy = paste_parts(CORPUS / "submissions" / COPIER, CORPUS / "submissions" / ORIGINAL,
                       ("Numerical", "Web Numerical"), folder / COPIER)
    return pairs_of([copy] + [CORPUS / "submissions" / f for f in CLASS if f != COPIER])


@pytest.mark.slow
def test_two_parts_pasted_into_an_honest_workbook_raise_a_pair(with_copy):
    pair = with_copy.get(frozenset((COPIER, ORIGINAL)))
    assert pair is not None, sorted(tuple(sorted(p)) for p in with_copy)
    assert "same part formulas" in pair.kinds and "same token" not in pair.kinds
    text = " ".join(pair.evidence)
    assert "Numerical" in text and "Web Numerical" in text


@pytest.mark.slow
def test_the_rest_of_the_class_raises_no_pair(with_copy):
    assert [tuple(sorted(p)) for p in with_copy if COPIER not in p] == []
