"""How the corpus tests run ``rocketsheet validate``: in this process through click's test
runner (the same command code, exit code and output, without a Python start-up per file), or
the console script in a fresh process (cli_agrees.py holds the two to each other)."""

from __future__ import annotations

import shutil
import subprocess
import sys
import traceback
from pathlib import Path

# The validator's names for the parts of the assignment (README: Simplified, Numerical, Field
# Log, Fehskens-Malewicki, Web Numerical, Comparison). Change them here, in one place, if the
# `--parts` option spells them otherwise.
PART_TOKENS = {"simplified": "simplified", "numerical": "numerical", "fieldlog": "fieldlog",
               "fm": "fm", "web": "web", "comparison": "comparison"}


def parts_arg(parts) -> str:
    return ",".join(PART_TOKENS[p] for p in parts)


def _cli() -> str:
    beside = Path(sys.executable).parent / "rocketsheet"
    exe = str(beside) if beside.exists() else shutil.which("rocketsheet")
    assert exe, "the rocketsheet console script is not on PATH"
    return exe


def validate_cmd(meta: dict, folder: Path) -> list[str]:
    """The arguments of ``rocketsheet`` that validate one corpus file."""
    return ["validate", "--json", "--parts", parts_arg(meta["parts"]), str(folder / meta["file"])]


def run_cli_subprocess(args: list[str]) -> subprocess.CompletedProcess:
    """The console script itself, in a fresh process."""
    return subprocess.run([_cli(), *args], capture_output=True, text=True, timeout=120)


def run_cli_in_process(args: list[str]) -> subprocess.CompletedProcess:
    """The same command in this process (click's runner): exit code, stdout and stderr as the
    console script gives them. An exception that escapes the command (which the console
    script would print as a traceback) is returned as exit code -1 with the traceback."""
    from click.testing import CliRunner

    from rocketsheet.cli import cli
    r = CliRunner().invoke(cli, args, prog_name="rocketsheet")
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        tb = "".join(traceback.format_exception(r.exception))
        return subprocess.CompletedProcess(args, -1, r.stdout, r.stderr + tb)
    return subprocess.CompletedProcess(args, r.exit_code, r.stdout, r.stderr)
