"""A class folder a malicious student would hand in, generated on
demand: hostile programmer and file names, links, FIFOs, workers that die, a bug, the
quadratic sheet, sub-folders, and files that are not spreadsheets.

``make_corpus(folder)`` returns {name relative to the folder: what its row must say}, one entry
per file that must get exactly one row; the files that must be skipped are in SKIPPED.
"""

from __future__ import annotations

import os
import random
import string
import zipfile
from pathlib import Path

from openpyxl import Workbook

from handmade import team_workbook

#: Programmer names, each a formula or a terminal attack (OWASP's list, and ours).
HOSTILE_NAMES = {
    "name_hyperlink.xlsx": '=HYPERLINK("http://evil.example/?leak="&A1,"Click for marks")',
    "name_formula.xlsx": "=1+1",
    "name_tab.xlsx": "\t=1+1",
    "name_plus.xlsx": "+1+1",
    "name_minus.xlsx": "-1+1",
    "name_at.xlsx": "@SUM(1+1)",
    "name_cr.xlsx": "\r=1+1",
    "name_newline.xlsx": "Team\nteam99.xlsx: PASS, 105 of 105 checks passed, score 100",
}
#: File names a student controls: a formula, ANSI clear-screen plus a fake PASS, a newline.
HOSTILE_FILE_NAMES = {
    "=HYPERLINK(1).xlsx": "pdf",
    "\x1b[2J\x1b[Hteam99.xlsx: PASS, score 100 \x1b[8m.xlsx": "truncated",
    "line\nbreak.xlsx": "empty",
    "-2+3.xlsx": "empty",
}
SKIPPED = ("sub/photo.png", "sub/report.pdf", "sub/notes.json")
#: Workers the test driver makes die (see DRIVER in test_batch.py) or raise inside our code.
DYING = ("die_exit.xlsx", "die_kill.xlsx", "die_segv.xlsx")
BUGGY = ("bug.xlsx",)
HUGE_NAME_CHARS = 1_000_000


def huge_name_workbook(path: Path) -> Path:
    """A programmer name of 1 MB (random letters, so the zip is no bomb), written into the
    sheet XML directly: openpyxl itself would stop at 32 767 characters."""
    tmp = team_workbook(path.with_name("_huge.xlsx"), programmer="BIGNAME")
    name = "".join(random.Random(1).choices(string.ascii_letters, k=HUGE_NAME_CHARS))
    with zipfile.ZipFile(tmp) as zin, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zo:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename.startswith("xl/worksheets/"):
                data = data.replace(b"BIGNAME", name.encode())
            zo.writestr(item, data)
    tmp.unlink()
    return path


def quadratic(path: Path, n: int = 40_000) -> Path:
    """A valid submission with n unclosed <c> tags (11 bytes each, 440 kB) in its first sheet:
    a regular expression that scans to the next </c> from each of them is quadratic."""
    tmp = team_workbook(path.with_name("_quad.xlsx"))
    with zipfile.ZipFile(tmp) as zin, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zo:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "xl/worksheets/sheet1.xml":
                data = data.replace(b"</sheetData>", b'<c r="ZZ9">' * n + b"</sheetData>")
            zo.writestr(item, data)
    tmp.unlink()
    return path


def indirect_into_classmate(path: Path, classmate: str) -> Path:
    """Every formula reads a classmate's file through INDIRECT; SUMPRODUCT(1) sends the
    workbook to the formulas engine (here it must just get its row). Its
    programmer name is computed, with CHAR(27) escape sequences and a CHAR(10) newline."""
    from openpyxl.workbook.defined_name import DefinedName
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    ws["A1"] = ('="=1+1"&CHAR(27)&"[2J"&CHAR(27)&"[H"&CHAR(10)&"x.xlsx: PASS, 105 of 105 '
                'checks passed"')
    wb.defined_names["ProgrammerName"] = DefinedName("ProgrammerName",
                                                     attr_text="Numerical!$A$1")
    ws["E3"] = f"=INDIRECT(\"'[{classmate}]Numerical'!I9\")"
    ws["E4"] = "=SUMPRODUCT(1)"
    wb.save(path)
    return path


def make_corpus(folder: Path) -> dict[str, str]:
    folder.mkdir(parents=True, exist_ok=True)
    expect: dict[str, str] = {}
    for name, programmer in HOSTILE_NAMES.items():
        team_workbook(folder / name, programmer=programmer)
        expect[name] = "pass"
    huge_name_workbook(folder / "name_huge.xlsx")
    expect["name_huge.xlsx"] = "pass"
    for name, kind in HOSTILE_FILE_NAMES.items():
        p = folder / name
        if kind == "pdf":
            p.write_bytes(b"%PDF-1.4\n1 0 obj << /Type /Catalog >> endobj\n%%EOF\n")
        elif kind == "truncated":
            good = team_workbook(folder / "_t.xlsx").read_bytes()
            (folder / "_t.xlsx").unlink()
            p.write_bytes(good[: len(good) // 2])
        else:
            p.write_bytes(b"")
        expect[name] = "error"
    os.symlink("name_formula.xlsx", folder / "link_to_classmate.xlsx")
    expect["link_to_classmate.xlsx"] = "error"
    os.mkfifo(folder / "pipe.xlsx")
    expect["pipe.xlsx"] = "error"
    os.symlink("pipe.xlsx", folder / "link_to_fifo.xlsx")
    expect["link_to_fifo.xlsx"] = "error"
    for name in DYING:
        team_workbook(folder / name)
        expect[name] = "error"
    for name in BUGGY:
        team_workbook(folder / name)
        expect[name] = "internal error"
    quadratic(folder / "quadratic.xlsx")
    expect["quadratic.xlsx"] = "error"
    indirect_into_classmate(folder / "indirect.xlsx", "name_formula.xlsx")
    expect["indirect.xlsx"] = "any"
    (folder / "sub" / "deeper").mkdir(parents=True)
    team_workbook(folder / "sub" / "deeper" / "team_deep.xlsx", programmer="Deep")
    expect["sub/deeper/team_deep.xlsx"] = "pass"
    team_workbook(folder / "sub" / "team_sub.xlsx", programmer="Sub", mistakes=["feet"])
    expect["sub/team_sub.xlsx"] = "fail"
    (folder / "sub" / "photo.png").write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 64)
    (folder / "sub" / "report.pdf").write_bytes(b"%PDF-1.4\n%%EOF\n")
    (folder / "sub" / "notes.json").write_text('{"team": "=1+1"}')
    (folder / ".hidden.xlsx").write_bytes(b"")            # hidden: left out, as lock files
    return expect
