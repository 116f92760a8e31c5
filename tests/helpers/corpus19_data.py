"""Where the issue-19 development corpus is, and its manifest (tests/data/corpus19, copied
from the corpus a helper built blind for issue 19; its README says how it was made)."""

from __future__ import annotations

import json
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "data" / "corpus19"
MANIFEST = json.loads((DATA / "manifest.json").read_text(encoding="utf-8"))
