"""The README's "where the code is" table matches the tree: every module of the package is
named in it (a folder named as a whole, ``engine/`` or ``grading/checks/``, covers its files
when the row lists them), and every path it names exists."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "rocketsheet"


def _table_rows() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return [line for line in text.splitlines()
            if line.startswith("| `") and re.match(r"\| `[a-z_/]+(\.py|/)`", line)]


def _covered(row: str) -> set[str]:
    """The modules a row names: the paths of its first column; a bare file name anywhere in
    the row (``fieldlog_sheet.py``) in the folder of its first column's paths; a subfolder it
    names (``functions/``) there, whole; a first-column folder with no file named, whole."""
    first = row.split("|")[1]
    paths = re.findall(r"`([a-z_/]+(?:\.py|/))`", first)
    folders = {p if p.endswith("/") else p.rpartition("/")[0] + "/" for p in paths}
    out = {p for p in paths if p.endswith(".py")}
    names = re.findall(r"`([a-z_/]+(?:\.py|/))`", row)
    for name in names:
        if "/" in name.rstrip("/") and name.endswith(".py"):
            out.add(name)
            continue
        for folder in folders:
            cand = folder + name if folder != "/" else name
            if (PACKAGE / cand).exists():
                out.add(cand)
    for folder in (p for p in paths if p.endswith("/")):
        if not any(n.endswith(".py") for n in names):
            out.add(folder)
    return out


def test_every_path_in_the_table_exists_and_every_module_is_in_it():
    rows = _table_rows()
    assert rows, "no code-layout table in README.md"
    named: set[str] = set()
    for row in rows:
        for p in re.findall(r"`([a-z_/]+(?:\.py|/))`", row.split("|")[1]):
            assert (PACKAGE / p).exists() or (ROOT / p).exists(), f"README names {p}: missing"
        named |= _covered(row)
    missing = []
    for f in sorted(PACKAGE.rglob("*.py")):
        rel = f.relative_to(PACKAGE).as_posix()
        if rel.endswith("__init__.py") and rel != "grading/__init__.py":
            continue
        if rel not in named and not any(rel.startswith(d) for d in named if d.endswith("/")):
            missing.append(rel)
    assert not missing, f"modules the README's table does not name: {missing}"
