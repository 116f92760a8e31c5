"""The corpus is validated in-process (hs_cli.run_cli_in_process); the console script in a
fresh process must give the same exit code, the same JSON report and the same stderr. One file
of each verdict, one re-saved by LibreOffice, and one held-out file. The tests are collected
from test_handstyle.py and test_handstyle_holdout.py, beside the tests that use the same
corpus, so pytest-xdist (--dist loadfile) builds each corpus once."""

from __future__ import annotations

import json

from hs_cli import run_cli_in_process, run_cli_subprocess, validate_cmd


def _sample(corpus) -> list[dict]:
    metas = [meta for meta, proc in corpus.values() if proc is not None]
    picked = {}
    for meta in metas:
        picked.setdefault(meta["verdict"], meta)
        if meta["lo_resave"]:
            picked.setdefault("libreoffice", meta)
    return list(picked.values())


def _same(corpus, meta):
    args = validate_cmd(meta, corpus.folder)
    cli = run_cli_subprocess(args)
    _, inproc = corpus[meta["id"]]
    assert (cli.returncode, cli.stderr) == (inproc.returncode, inproc.stderr), meta["file"]
    assert json.loads(cli.stdout) == json.loads(inproc.stdout), meta["file"]
    # and the in-process runner is repeatable (no state left behind by the corpus run)
    again = run_cli_in_process(args)
    assert (again.returncode, again.stdout) == (inproc.returncode, inproc.stdout)


def assert_cli_agrees(corpus) -> None:
    sample = _sample(corpus)
    assert {m["verdict"] for m in sample} >= {"pass", "fail"}
    assert any(m["lo_resave"] for m in sample) or not any(
        m["lo_resave"] for m, _ in corpus.values())
    for meta in sample:
        _same(corpus, meta)


def assert_cli_agrees_on_one_failure(corpus) -> None:
    meta = next(meta for meta, proc in corpus.values()
                if proc is not None and meta["verdict"] == "fail")
    _same(corpus, meta)
