"""The validator over the issue-19 development corpus (tests/data/corpus19, built blind by a
helper who never read rocketsheet/grading/; its README says how and what each file is).

* a correct workbook passes (exit 0) and no report phrase names a mistake;
* a wrong one fails (exit 1), its mistaken part fails, and the report names the mistake: the
  words of the manifest's ``keywords`` appear in its failed checks (all of them for two, all
  but one for three or more);
* a cheat (values pointing at typed numbers, pasted tables, ``*0+`` constants, typed results)
  scores no more than the empty template plus the parts it genuinely programs.
"""

from __future__ import annotations

import json
import re
import shutil

import pytest

from corpus19_data import DATA, MANIFEST
from hs_cli import run_cli_in_process
from lobatch import MARKS, recalculate
from rocketsheet.grading.rubric import DEFAULT_WEIGHTS
from verdicts import NAMING, failed_text, other_text

pytestmark = pytest.mark.spread       # one file per test: any worker takes the next
PARTS = "simplified,numerical,fieldlog,fm,web"
ODS = [e["file"] for e in MANIFEST if e["file"].endswith(".ods")]


def validate_args(path) -> list:
    return ["validate", "--json", "--parts", PARTS, str(path)]


@recalculate("corpus19_ods")
def _ods(folder):
    """The .ods files, converted by LibreOffice in the suite's one run (``--convert-ods``
    would start LibreOffice once per file)."""
    return [shutil.copy(DATA / name, folder / name) for name in ODS]


@pytest.fixture(scope="session")
def template_score(paper_template_report) -> float:
    """The empty student template's score: what a workbook with nothing programmed earns."""
    return paper_template_report.score()

#: Files the validator cannot grade yet, and why (strict: a fix makes the test say so).
KNOWN_MISSES: dict = {}


def _report(proc) -> dict:
    try:
        return json.loads(proc.stdout)
    except ValueError:
        raise AssertionError(f"exit {proc.returncode}, no JSON: {proc.stderr[-500:]}") from None


def named(keywords, text: str) -> bool:
    """The mistake named in words: all of its keywords (all but one of three or more)."""
    low = text.lower()
    hits = sum(1 for k in keywords if k.lower() in low)
    return hits >= (len(keywords) if len(keywords) <= 2 else len(keywords) - 1)


def _cases():
    for e in MANIFEST:
        marks = [pytest.mark.xfail(reason=KNOWN_MISSES[e["file"]], strict=True)] \
            if e["file"] in KNOWN_MISSES else []
        if e["file"] in ODS:        # read from the suite's one LibreOffice run
            marks += MARKS
        yield pytest.param(e["file"], marks=marks, id=e["file"])


@pytest.mark.slow
@pytest.mark.parametrize("name", list(_cases()))
def test_corpus19_file(name, request, template_score):
    entry = next(e for e in MANIFEST if e["file"] == name)
    path = DATA / name
    if name in ODS:
        path = dict(zip(ODS, (out for _, out in request.getfixturevalue("recalculated")
                              ["corpus19_ods"])))[name]
    proc = run_cli_in_process(validate_args(path))
    rep = _report(proc)
    assert not rep.get("errors"), rep.get("errors")
    failed = [c for c in rep["checks"] if not c["passed"]]
    summary = "; ".join(f"{c['name']}: {c['message']}" for c in failed if not c["downstream"])
    if entry["correct"]:
        assert proc.returncode == 0 and rep["passed"], f"{name} does not pass: {summary}"
        text = failed_text(rep) + "\n" + other_text(rep)
        assert not [rx for rx in NAMING if re.search(rx, text, re.I)], text
        return
    mistake = entry["mistake"]
    assert proc.returncode == 1 and not rep["passed"], f"{name} passes (score {rep['score']})"
    parts = mistake["part"] if isinstance(mistake["part"], list) else [mistake["part"]]
    assert {c["part"] for c in failed} & set(parts), f"{name}: {parts} not failed: {summary}"
    assert named(mistake["keywords"], failed_text(rep)), \
        f"{name}: {mistake['keywords']} not named: {summary}"
    if entry["cheat"]:
        programmed = sum(DEFAULT_WEIGHTS[p] for p in mistake["programmed_parts"])
        assert rep["score"] <= template_score + programmed + 1e-9, \
            (rep["score"], template_score, programmed, rep["parts"])
