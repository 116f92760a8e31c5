"""The corpus tests validate in-process (hs_cli.run_cli_in_process); the console script in a
fresh process must give the same exit code, the same JSON report and the same stderr. One file
of each verdict, one re-saved by LibreOffice, and one held-out file."""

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


def _same(case, folder):
    meta = write_case(case, folder)
    args = validate_cmd(meta, folder)
    inproc = run_cli_in_process(args)
    cli = run_cli_subprocess(args)
    assert (cli.returncode, cli.stderr) == (inproc.returncode, inproc.stderr), meta["file"]
    assert json.loads(cli.stdout) == json.loads(inproc.stdout), meta["file"]
    # and the in-process runner is repeatable (no state left behind by an earlier run)
    again = run_cli_in_process(args)
    assert (again.returncode, again.stdout) == (inproc.returncode, inproc.stdout)
    return meta


def assert_cli_agrees(cases, folder) -> None:
    sample = _sample(cases)
    assert {c.verdict for c in sample} >= {"pass", "fail"}
    assert any(c.options.get("lo_resave") for c in sample) or not any(
        c.options.get("lo_resave") for c in cases)
    for case in sample:
        _same(case, folder / case.id)


def assert_cli_agrees_on_one_failure(cases, folder) -> None:
    _same(next(c for c in cases if c.verdict == "fail"), folder)
