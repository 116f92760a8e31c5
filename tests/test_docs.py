"""The README and the CLI agree: every command documented, with help; the README's set-up
commands are the ones CI runs."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from rocketsheet.cli import cli

ROOT = Path(__file__).resolve().parent.parent


def readme() -> str:
    return (ROOT / "README.md").read_text()


def test_every_command_documented_with_help():
    text = readme()
    for name, command in cli.commands.items():
        assert f"`rocketsheet {name}" in text, name
        assert command.help, name
        r = CliRunner().invoke(cli, [name, "--help"])
        assert r.exit_code == 0 and "Usage:" in r.output


def test_readme_starts_with_the_two_setup_commands():
    lines = [ln.strip() for ln in readme().splitlines() if ln.startswith("    ")]
    assert lines[0] == ("python3 -m venv .venv && .venv/bin/pip install . && "
                        ".venv/bin/rocketsheet build --dt 0.05")
    assert lines[1].startswith("python3 -m venv .venv && .venv/bin/pip install")
    assert lines[1].endswith(".venv/bin/pytest")
    ci = (ROOT / ".ci" / "run").read_text()
    assert lines[1] in ci, "the README's test command must be the one .ci/run runs"


def test_exit_codes_documented():
    text = readme()
    for code in ("| 0 |", "| 1 |", "| 2 |", "| 3 |"):
        assert code in text
    assert "Grading untrusted files" in text


def test_every_input_has_an_option():
    from rocketsheet.params import Inputs
    r = CliRunner().invoke(cli, ["build", "--help"])
    for _name, opt, _unit, _doc in Inputs.describe():
        assert f"--{opt}" in r.output, opt
