"""The picture pipeline of the README: LibreOffice renders the built key to PDF, and the
rendered page shows the paper's labels and numbers (read back with pdftotext)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.libreoffice


def test_rendered_sheets_show_the_paper(soffice, tmp_path):
    if not shutil.which("pdftoppm") or not shutil.which("pdftotext"):
        pytest.fail("poppler-utils (pdftoppm, pdftotext) are needed to render the pictures")
    sys.path.insert(0, str(Path(__file__).parent / "visual"))
    from render import render

    from rocketsheet.builder import build_workbook, write_workbook
    from rocketsheet.presets import paper_scenario
    key = write_workbook(build_workbook(paper_scenario()), tmp_path / "key.xlsx")
    pictures = render(key, tmp_path / "png")
    assert [p.name for p in pictures] == ["simplified.png", "numerical.png", "field-log.png",
                                          "fehskens-malewicki.png", "web-numerical.png",
                                          "comparison.png", "flights.png"]
    assert all(p.stat().st_size > 5000 for p in pictures)
    from rocketsheet.libreoffice import convert
    pdf = convert(key, tmp_path / "pdf", "pdf")
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True,
                          text=True, check=True).stdout
    for words in ("Altitude Prediction Program", "105.05", "Model rockets can go very fast",
                  "114.283", "Table 1. Fall 2015 Launch Data", "97.667", "120.97", "100.34689",
                  "Flights: the model against the launches of Table 1"):
        assert words in text, words
