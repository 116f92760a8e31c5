"""What a person sees: LibreOffice prints the key and the template to PDF, and the pages are
read back (pdftotext): the paper's labels and numbers, no '###', body type of 9 pt or more on
paper, every chart whole on one page, no text cut at a cell edge."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "visual"))
from render import page_texts, render, sheet_of  # noqa: E402

from rocketsheet.sheets import layout  # noqa: E402
from rocketsheet.sheets.builder import build_workbook, write_workbook  # noqa: E402
from rocketsheet.model.presets import paper_scenario  # noqa: E402

#: Every test reads the pages one LibreOffice print of the key and the template gives.
pytestmark = [pytest.mark.libreoffice, pytest.mark.slow]

#: pdftotext's word box is 1.301 x the printed size for Liberation Sans (Arial): a 10 pt word
#: at a 90 % print scale is 11.71 pt tall (measured).
BOX_PER_PT = 1.301
MIN_PT = 9.0
CHART_WORDS = {  # each chart's title and axis titles: all on one page
    "Altitude vs. time (Figure 27)": ("Time (sec)", "Apogee, meters"),
    "Speed vs. time (Figure 28)": ("Time (sec)", "Speed, m/s"),
    "Altitude vs. time (Figure 32)": ("Time (sec)", "Altitude Y, m"),
    "Velocity vs. time (Figure 32)": ("Time (sec)", "Velocity V, m/s"),
    "Predicted against measured apogee": ("Measured apogee, m", "Predicted apogee, m"),
}


@pytest.fixture(scope="module")
def printed(soffice, poppler, tmp_path_factory):
    """(xlsx, pdf) of the key and of the template on US Letter, of the key on A4, and of the
    key flown on the Estes D12 thrust curve (``build --motor``) on Letter."""
    from rocketsheet.xlsx.libreoffice import convert_many
    from rocketsheet.model.motors import preset_motor
    from rocketsheet.sheets import style
    d = tmp_path_factory.mktemp("print")
    books = {}
    for name, student, paper, motor in (("key", False, 1, None), ("template", True, 1, None),
                                        ("key-a4", False, 9, None),
                                        ("key-motor", False, 1, "Estes_D12")):
        style.PAPER_SIZE = paper
        try:
            wb = build_workbook(paper_scenario(), student=student,
                                motor=preset_motor(motor) if motor else None)
            books[name] = write_workbook(wb, d / f"{name}.xlsx")
        finally:
            style.PAPER_SIZE = None
    pdfs = convert_many(list(books.values()), d / "pdf", "pdf")     # one LibreOffice run
    return {name: (book, pdf) for (name, book), pdf in zip(books.items(), pdfs)}


def _words(pdf):
    """(page, height of the line of type, text) of every word."""
    xml = subprocess.run(["pdftotext", "-bbox", str(pdf), "-"], capture_output=True,
                         text=True, check=True).stdout
    page = 0
    for line in xml.splitlines():
        if "<page " in line:
            page += 1
        m = re.search(r'xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" yMax="([\d.]+)">'
                      r'(.*)</word>', line)
        if m:
            x0, y0, x1, y1 = map(float, m.group(1, 2, 3, 4))
            word = m.group(5)
            # a word of one or two letters may be turned (an axis title): take its longer side
            yield page, (max(y1 - y0, x1 - x0) if len(word) <= 2 else y1 - y0), word


def test_key_pages_show_the_paper(printed):
    text = "\n".join(page_texts(printed["key"][1]))
    for words in ("Altitude Prediction Program", "105.05", "Model rockets can go very fast",
                  "114.283", "Table 1. Fall 2015 Launch Data", "97.667", "120.97", "100.34689",
                  "Altitude vs. time (Figure 27)", "Velocity vs. time (Figure 32)",
                  "Apogee by method, and the field mean ± SD",
                  "Measured apogees (Table 1) and the",
                  "Flights: the model against the launches of Table 1", "MODEL INPUTS",
                  "Predicted against measured apogee", "123.98", "17.357", "121.36",
                  "Runs for Table 2", "Physical reference", "not the rocket's",
                  "RESIDUAL STUDY", "worsens the fit"):
        assert words in text, words


def test_paper_sizes(printed):
    """Letter is 792 x 612 pt landscape, A4 842 x 595."""
    for which, size in (("key", "792 x 612 pts (letter)"), ("key-a4", "pts (A4)")):
        info = subprocess.run(["pdfinfo", str(printed[which][1])], capture_output=True,
                              text=True).stdout
        assert size in info, (which, info)


@pytest.mark.parametrize("which", ["key", "template", "key-a4", "key-motor"])
def test_no_hashes_and_type_at_least_9pt(printed, which):
    """No number too wide for its column ('###'); every word, cells, charts and footers,
    printed at 9 pt or more."""
    pdf = printed[which][1]
    pages = page_texts(pdf)
    for i, page in enumerate(pages, start=1):
        assert "###" not in page, (which, i, sheet_of(page))
    small = [(p, round(h / BOX_PER_PT, 2), w) for p, h, w in _words(pdf)
             if h / BOX_PER_PT < MIN_PT - 0.05]
    assert small == [], small[:10]


def test_every_chart_is_whole_on_one_page(printed):
    """A chart's title and its axis titles print on the same page, and no page holds a
    strip of a chart alone (every page has the sheet's own words, at least 10)."""
    pages = page_texts(printed["key"][1])
    for title, axes in CHART_WORDS.items():
        on = [i for i, p in enumerate(pages) if title in p]
        assert len(on) == 1, (title, on)
        for axis in axes:
            assert axis in pages[on[0]], (title, axis)
    for i, page in enumerate(pages):           # an axis title without its chart's title:
        for title, axes in CHART_WORDS.items():   # a strip of a chart
            if axes[1] in page and not any(t in page for t, a in CHART_WORDS.items()
                                           if a[1] == axes[1]):
                raise AssertionError(f"page {i + 1}: a fragment of {title!r}")
    for which in ("key", "template", "key-a4", "key-motor"):
        for i, page in enumerate(page_texts(printed[which][1]), start=1):
            assert sheet_of(page), (which, i)
            assert len(page.split()) >= 10, (which, i, page[:200])


@pytest.mark.parametrize("which", ["key", "template", "key-motor"])
def test_no_text_cut_at_a_cell_edge(printed, which):
    """Each text cell fits its column, or spills over empty cells, or wraps (merged notes)."""
    from openpyxl import load_workbook

    from rocketsheet.sheets.style import text_width
    wb = load_workbook(printed[which][0])
    cut = []
    for ws in wb.worksheets:
        merged = {m.start_cell.coordinate: m for m in ws.merged_cells.ranges}
        for row in ws.iter_rows():
            for c in row:
                if not isinstance(c.value, str) or c.value.startswith("="):
                    continue
                if c.alignment and c.alignment.wrap_text:      # wraps: each word must fit
                    span = merged.get(c.coordinate)
                    cols = range(span.min_col, span.max_col + 1) if span else [c.column]
                    room = sum(ws.column_dimensions[ws.cell(1, i).column_letter].width or 8.43
                               for i in cols)
                    if max(text_width(w) for w in c.value.split()) > room - 1:
                        cut.append((ws.title, c.coordinate, c.value[:40]))
                    continue
                room = 0.0
                col = c.column
                span = merged.get(c.coordinate)
                last = span.max_col if span else None
                while True:
                    room += ws.column_dimensions[ws.cell(1, col).column_letter].width or 8.43
                    col += 1
                    if last is not None:
                        if col > last:
                            break
                    elif ws.cell(c.row, col).value is not None or col > 60:
                        break
                if text_width(c.value) > room + 0.5:
                    cut.append((ws.title, c.coordinate, c.value[:40]))
    assert cut == []


#: A data row of a table (a line of numbers only, two or more with decimals) must start with
#: the table's key column: the step and the time, a launch number, or a time (the reference's,
#: its curve's).
NUMBER = re.compile(r"^([+-]?\d+(\.\d+)?%?|n/a|N/A)$")
KEY_COLUMNS = {
    # a time-step row, or a row of the curve table (time, thrust, impulse)
    "Numerical": re.compile(r"^\s*(\d+\s+\d+\.\d\d\s"
                            r"|\d+\.\d{3}\s+\d+\.\d{3}\s+\d+\.\d{4}\s*$)"),
    "Web Numerical": re.compile(r"^\s*\d+\s+\d+\.\d\d\s"),
    "Runs": re.compile(r"^\s*(\d+\s+\d+\.\d\d\s|\d+\.\d{3,4}\s)"),
    "Flights": re.compile(r"^\s*\d+\s"),            # the launch (or a fit's step)
    "Field Log": re.compile(r"^\s*\d+\s"),
}
#: a page holds at least this many words besides its footer (no fragment of a note alone)
MIN_WORDS = 20


@pytest.mark.parametrize("which", ["key", "template", "key-motor"])
def test_every_page_of_a_table_carries_its_key_column(printed, which):
    """Each printed page of a table shows its key column beside its numbers (a table split
    over pages repeats it), and no page holds a stray fragment."""
    for i, page in enumerate(page_texts(printed[which][1]), start=1):
        sheet = sheet_of(page)
        body = page.rstrip().rsplit("\n", 1)[0]
        assert len(body.split()) >= MIN_WORDS, (which, i, sheet, body[:200])
        key = KEY_COLUMNS.get(sheet)
        for line in body.splitlines():
            tokens = line.split()
            if key is None or not all(NUMBER.match(t) for t in tokens) or \
                    sum("." in t for t in tokens) < 2:
                continue      # a label's row, a note, or a chart's axis (whole numbers)
            assert key.match(line), (which, i, sheet, line)


def test_one_font_family(printed):
    """Cells, charts and footers all in Liberation Sans (Arial's metrics)."""
    out = subprocess.run(["pdffonts", str(printed["key"][1])], capture_output=True, text=True,
                         check=True).stdout.splitlines()[2:]
    families = {line.split()[0].split("+")[-1].split("-")[0] for line in out}
    assert families == {"LiberationSans"}, families


def test_rendered_pictures(printed, tmp_path):
    """The README's pictures: the first page of each sheet."""
    pictures = render(printed["key"][0], tmp_path / "png", pdf=printed["key"][1])
    assert [p.name for p in pictures] == ["simplified.png", "numerical.png", "field-log.png",
                                          "fehskens-malewicki.png", "web-numerical.png",
                                          "comparison.png", "runs.png", "flights.png",
                                          "numerical-charts.png", "field-log-charts.png",
                                          "web-numerical-charts.png", "comparison-charts.png",
                                          "flights-charts.png", "flights-fits.png"]
    assert all(p.stat().st_size > 5000 for p in pictures)
    assert len(layout.SHEETS) == 4
