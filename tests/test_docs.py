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
    from rocketsheet.model.params import Inputs
    r = CliRunner().invoke(cli, ["build", "--help"])
    for _name, opt, _unit, _doc in Inputs.describe():
        assert f"--{opt}" in r.output, opt


def test_readme_needs_nothing_outside_the_repository():
    """A user of the repository has no ../shared: the README neither links nor cites it."""
    assert "../shared" not in readme() and "REFERENCE.md" not in readme()


def test_top_level_help_shows_every_command_line_whole():
    r = CliRunner().invoke(cli, ["--help"], terminal_width=80)
    lines = {ln.split()[0]: ln for ln in r.output.split("Commands:")[1].splitlines()
             if ln.strip()}
    assert set(lines) == set(cli.commands)
    for name, line in lines.items():
        assert not line.rstrip().endswith("..."), line
    assert "Grade workbooks (files or folders) into one CSV, a row per file." in lines["grade"]


def test_inputs_lists_defaults_under_a_header():
    """Figure 23's values as the defaults of methods 2 and 3; Figure 22's 0.025 kg and Figure
    31's 0.0211 kg of propellant beside them."""
    out = CliRunner().invoke(cli, ["inputs"]).output.splitlines()
    assert out[0].startswith("Inputs, SI units. Defaults:")
    assert out[1].split() == ["option", "field", "unit", "default", "meaning"]
    row = next(ln for ln in out if ln.startswith("--propellant-mass"))
    assert "0.025 / 0.021 / 0.0211" in row and "kg" in row
    assert next(ln for ln in out if ln.startswith("--dt")).split()[3] == "0.05"


def test_every_package_is_installed():
    """A non-editable install ships only the packages pyproject lists: every folder of the
    source with an __init__.py must be there (CI installs with `pip install .`)."""
    import tomllib
    root = Path(__file__).resolve().parents[1]
    listed = set(tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    found = {".".join(p.parent.relative_to(root).parts)
             for p in (root / "rocketsheet").rglob("__init__.py")}
    assert found <= listed, sorted(found - listed)
