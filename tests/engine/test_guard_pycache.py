"""The file guard lets Python write and read its own bytecode cache when that lives outside
the package (PYTHONPYCACHEPREFIX): a module the engine imports late (a function category met
first in this workbook) is not a file the submission made us open."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from handmade import team_workbook

SCRIPT = r"""
import json, sys
from rocketsheet.engine import evaluate
from rocketsheet.xlsx.reader import read_workbook
ev = evaluate(read_workbook(sys.argv[1]), "fast")
print(json.dumps({"blocked": ev.blocked_files, "external": [t for *_, t in ev.external_refs]}))
"""


def test_late_imports_with_a_pycache_prefix_are_not_external(tmp_path):
    book = team_workbook(tmp_path / "team.xlsx")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = str(tmp_path / "pyc")
    out = subprocess.run([sys.executable, "-c", SCRIPT, str(book)], capture_output=True,
                         text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    got = json.loads(out.stdout)
    assert got == {"blocked": [], "external": []}
    assert any((tmp_path / "pyc").rglob("*.pyc")), "the bytecode cache was written"
