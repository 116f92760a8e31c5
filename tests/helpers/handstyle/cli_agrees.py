"""The corpus tests validate in-process (hs_cli.run_cli_in_process); the console script in a
fresh process must give the same exit code, the same JSON report and the same stderr. One file
of each verdict and one re-saved by LibreOffice (the layout, held out or not, is the corpus
tests' concern: this checks the runner)."""

from __future__ import annotations

import json

from corpus import write_case
from hs_cli import run_cli_in_process, run_cli_subprocess, validate_cmd


def _sample(cases) -> list:
    picked = {}
    for case in cases:
        picked.setdefault(case.verdict, case)
        if case.options.get("lo_resave"):
            picked.setdefault("libreoffice", case)
    return list(picked.values())


def _same(case, folder, again: bool = False):
    meta = write_case(case, folder)
    args = validate_cmd(meta, folder)
    inproc = run_cli_in_process(args)
    cli = run_cli_subprocess(args)
    assert (cli.returncode, cli.stderr) == (inproc.returncode, inproc.stderr), meta["file"]
    assert json.loads(cli.stdout) == json.loads(inproc.stdout), meta["file"]
    if again:          # the in-process runner is repeatable (no state left by earlier runs)
        rerun = run_cli_in_process(args)
        assert (rerun.returncode, rerun.stdout) == (inproc.returncode, inproc.stdout)
    return meta


def assert_cli_agrees(cases, folder) -> None:
    sample = _sample(cases)
    assert {c.verdict for c in sample} >= {"pass", "fail"}
    assert any(c.options.get("lo_resave") for c in sample) or not any(
        c.options.get("lo_resave") for c in cases)
    for n, case in enumerate(sample, start=1):
        _same(case, folder / case.id, again=n == len(sample))     # after the most runs
