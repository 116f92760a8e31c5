#!/usr/bin/env python3
"""Render each sheet of a workbook to PNG through LibreOffice (xlsx -> pdf -> png).

    python tests/visual/render.py [WORKBOOK] [OUTDIR]

Without arguments it builds the answer key and writes tests/visual/<sheet>.png, the pictures
in the README. Each sheet is rendered on its own: the others are hidden, which LibreOffice's
PDF export leaves out, while their formulas still compute.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent


def render(workbook: Path, outdir: Path, dpi: int = 80) -> list[Path]:
    from openpyxl import load_workbook

    from rocketsheet.libreoffice import convert
    if not shutil.which("pdftoppm"):
        raise SystemExit("pdftoppm is missing (Debian: apt-get install poppler-utils)")
    outdir.mkdir(parents=True, exist_ok=True)
    titles = load_workbook(workbook, read_only=True).sheetnames
    pictures = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, title in enumerate(titles):
            wb = load_workbook(workbook)
            for ws in wb.worksheets:
                ws.sheet_state = "visible" if ws.title == title else "hidden"
            wb.active = i
            single = Path(tmp) / f"sheet{i}.xlsx"
            wb.save(single)
            pdf = convert(single, tmp, "pdf")
            stem = outdir / title.lower().replace(" ", "-")
            subprocess.run(["pdftoppm", "-png", "-r", str(dpi), "-f", "1", "-l", "1",
                            "-singlefile", str(pdf), str(stem)], check=True)
            pictures.append(stem.with_suffix(".png"))
    return pictures


def main() -> None:
    if len(sys.argv) > 1:
        book, out = Path(sys.argv[1]), Path(sys.argv[2] if len(sys.argv) > 2 else ".")
    else:
        from rocketsheet.builder import build_workbook, write_workbook
        from rocketsheet.presets import paper_scenario
        tmp = Path(tempfile.mkdtemp())
        book = write_workbook(build_workbook(paper_scenario()), tmp / "rocketsheet.xlsx")
        out = HERE
    for p in render(book, out):
        print(p)


if __name__ == "__main__":
    main()
