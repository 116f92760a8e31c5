"""The corpus is validated in-process (conftest.run_cli_in_process); the console script in a
fresh process must give the same exit code, the same JSON report and the same stderr. One file
of each verdict, one re-saved by LibreOffice, and one held-out file."""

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


def test_cli_agrees_with_in_process(validated):
    sample = _sample(validated)
    assert {m["verdict"] for m in sample} >= {"pass", "fail"}
    assert any(m["lo_resave"] for m in sample) or not any(
        m["lo_resave"] for m, _ in validated.values())
    for meta in sample:
        _same(validated, meta)


def test_cli_agrees_with_in_process_holdout(validated_holdout):
    meta = next(meta for meta, proc in validated_holdout.values()
                if proc is not None and meta["verdict"] == "fail")
    _same(validated_holdout, meta)
