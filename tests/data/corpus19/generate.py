#!/usr/bin/env python3
"""Regenerate the corpus: every workbook, then manifest.json.

Needs Python 3, openpyxl and LibreOffice (soffice) only. Run from anywhere:

    python3 generate.py            # all files
    python3 generate.py team01     # only files whose name contains 'team01' (manifest untouched)

Each workbook is written with openpyxl, then re-saved by LibreOffice (which recalculates and
stores the cached values), or, for the Excel 365 and Google Sheets shapes that LibreOffice 7.4
cannot compute, given cached values by our own evaluator (c19/evaluate.py). Zip entry times
and document dates are fixed so that a rerun gives the same files.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from c19 import files as F          # noqa: E402
from c19 import files_correct       # noqa: E402,F401  (registers its files)
from c19 import files_wrong         # noqa: E402,F401
from c19 import files_cheat         # noqa: E402,F401
from c19 import finish as FIN       # noqa: E402


def main(argv):
    only = argv[1:] if len(argv) > 1 else None
    specs = []
    for fn in F.FILES:
        spec = fn()
        if only and not any(o in spec.name for o in only):
            continue
        specs.append(spec)
    names = [s.name for s in specs]
    assert len(set(names)) == len(names), "duplicate file names"
    work = tempfile.mkdtemp(prefix="c19gen-")
    try:
        FIN.finish_all(specs, work, HERE)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if only is None:
        manifest = [FIN.manifest_entry(s) for s in specs]
        with open(os.path.join(HERE, "manifest.json"), "w") as fh:
            json.dump(manifest, fh, indent=1, ensure_ascii=False)
            fh.write("\n")
    print(f"{len(specs)} files written to {HERE}")


if __name__ == "__main__":
    main(sys.argv)
