#!/usr/bin/env python3
"""Render each sheet of a workbook to PNG through LibreOffice (xlsx -> pdf -> png).

    python tests/visual/render.py [WORKBOOK] [OUTDIR]

Without arguments it builds the answer key and writes tests/visual/<sheet>.png, the pictures
in the README. LibreOffice prints the whole workbook once, as a user would; each page's footer
names its sheet ("Numerical, page 3 of 22"), and the first page of each sheet becomes its
picture, a sheet's first page of charts another (<sheet>-charts.png), and the Flights sheet's
page of fits a third (flights-fits.png).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
#: Words on a page of charts (its titles): such a page of a sheet gets a picture of its own.
CHART_MARKERS = ("vs. time (Figure", "Measured apogees (Table 1)",
                 "Predicted against measured apogee", "Apogee by method, and the field mean")
#: Other pages worth a picture of their own: marker -> the picture's suffix.
PAGE_MARKERS = {"WHAT THE FLIGHTS SAY": "fits"}


def page_texts(pdf: Path) -> list[str]:
    """The text of each page (pdftotext -layout), in order."""
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True,
                          text=True, check=True).stdout
    return text.split("\f")[:-1] if text.endswith("\f") else text.split("\f")


def sheet_of(page_text: str) -> str | None:
    m = re.search(r"(\S[^\n]*?), page \d+ of \d+\s*$", page_text.rstrip())
    return m.group(1).strip() if m else None


def render(workbook: Path, outdir: Path, dpi: int = 80, pdf: Path | None = None) -> list[Path]:
    """The first page of each sheet as PNG (``pdf``: LibreOffice's print of ``workbook``,
    made here when not given)."""
    from openpyxl import load_workbook

    from rocketsheet.xlsx.libreoffice import convert
    if not shutil.which("pdftoppm"):
        raise SystemExit("pdftoppm is missing (Debian: apt-get install poppler-utils)")
    outdir.mkdir(parents=True, exist_ok=True)
    titles = load_workbook(workbook, read_only=True).sheetnames
    pictures = []
    with tempfile.TemporaryDirectory() as tmp:
        pdf = pdf or convert(workbook, tmp, "pdf")
        first, charts, extra = {}, {}, {}
        for i, text in enumerate(page_texts(pdf), start=1):
            sheet = sheet_of(text)
            first.setdefault(sheet, i)
            if any(marker in text for marker in CHART_MARKERS) and i != first[sheet]:
                charts.setdefault(sheet, i)
            for marker, suffix in PAGE_MARKERS.items():
                if marker in text:
                    extra.setdefault((sheet, suffix), i)
        pages = [(title.lower().replace(" ", "-"), first[title]) for title in titles]
        pages += [(title.lower().replace(" ", "-") + "-charts", charts[title])
                  for title in titles if title in charts]
        pages += [(f"{sheet.lower().replace(' ', '-')}-{suffix}", page)
                  for (sheet, suffix), page in extra.items()]
        for name, page in pages:
            stem = outdir / name
            subprocess.run(["pdftoppm", "-png", "-r", str(dpi), "-f", str(page), "-l",
                            str(page), "-singlefile", str(pdf), str(stem)], check=True)
            pictures.append(stem.with_suffix(".png"))
    return pictures


def main() -> None:
    if len(sys.argv) > 1:
        book, out = Path(sys.argv[1]), Path(sys.argv[2] if len(sys.argv) > 2 else ".")
    else:
        from rocketsheet.sheets.builder import build_workbook, write_workbook
        from rocketsheet.model.presets import paper_scenario
        tmp = Path(tempfile.mkdtemp())
        book = write_workbook(build_workbook(paper_scenario()), tmp / "rocketsheet.xlsx")
        out = HERE
    for p in render(book, out):
        print(p)


if __name__ == "__main__":
    main()
