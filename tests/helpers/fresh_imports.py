"""What a fresh interpreter has imported after importing some modules: for the layer rules
(the model imports no spreadsheet library, say), which a process that already imported them
cannot show."""

from __future__ import annotations

import subprocess
import sys


def imported_after(modules: tuple[str, ...], watched: tuple[str, ...]) -> list[str]:
    """The names of ``watched`` that are in sys.modules of a new Python process once it has
    imported every one of ``modules``, sorted."""
    code = (f"import sys\nfor m in {list(modules)!r}: __import__(m)\n"
            f"print('\\n'.join(sorted(w for w in {list(watched)!r} if w in sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return out.stdout.split()
