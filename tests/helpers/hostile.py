"""A corpus of hostile, broken and huge files, generated on demand (nothing binary committed).

Each maker writes one file into a folder and returns its path.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

from openpyxl import Workbook

from handmade import team_workbook


def _good(path: Path) -> Path:
    return team_workbook(path)


def empty(d: Path) -> Path:
    p = d / "empty.xlsx"
    p.write_bytes(b"")
    return p


def truncated(d: Path) -> Path:
    good = _good(d / "_full.xlsx").read_bytes()
    (d / "_full.xlsx").unlink()
    p = d / "truncated.xlsx"
    p.write_bytes(good[: len(good) // 2])
    return p


def pdf_renamed(d: Path) -> Path:
    p = d / "report.xlsx"
    p.write_bytes(b"%PDF-1.4\n%\xe2\xe3\xcf\xd3\n1 0 obj << /Type /Catalog >> endobj\n%%EOF\n")
    return p


def csv_renamed(d: Path) -> Path:
    p = d / "data.xlsx"
    p.write_text("time,speed,height\n0,0,0\n0.05,1.6,0.08\n")
    return p


def legacy_xls(d: Path) -> Path:
    p = d / "old.xls"
    p.write_bytes(b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1" + b"\0" * 4088)
    return p


def encrypted(d: Path) -> Path:
    """An encrypted OOXML file is an OLE compound file (EncryptionInfo + EncryptedPackage)."""
    p = d / "locked.xlsx"
    p.write_bytes(b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1" + b"\0" * 504
                  + "EncryptionInfo".encode("utf-16-le") + b"\0" * 3000)
    return p


def ods_minimal(d: Path) -> Path:
    p = d / "calc.ods"
    with zipfile.ZipFile(p, "w") as z:
        z.writestr("mimetype", "application/vnd.oasis.opendocument.spreadsheet")
        z.writestr("content.xml", '<?xml version="1.0"?><office:document-content '
                   'xmlns:office="urn:oasis:names:tc:opendocument:xmlns:office:1.0"/>')
    return p


def zip_bomb(d: Path) -> Path:
    """One 64 MB sheet of zeros, compressed about 1000:1."""
    p = d / "bomb.xlsx"
    with zipfile.ZipFile(p, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("[Content_Types].xml", "<Types/>")
        with z.open("xl/worksheets/sheet1.xml", "w") as f:
            block = b"\0" * (1 << 20)
            for _ in range(64):
                f.write(block)
    return p


def many_entries(d: Path) -> Path:
    p = d / "entries.xlsx"
    with zipfile.ZipFile(p, "w") as z:
        z.writestr("[Content_Types].xml", "<Types/>")
        for i in range(2500):
            z.writestr(f"xl/media/image{i}.png", b"x")
    return p


def _with_doctype(src: Path, dst: Path, part: str, doctype: str, entity: str) -> Path:
    """Copy a workbook, giving one XML part a DOCTYPE and an entity reference in a value."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == part:
                text = data.decode()
                head, sep, body = text.partition("?>")
                text = head + sep + doctype + body if sep else doctype + text
                text = text.replace("<t>Apogee (m)</t>", f"<t>&{entity};</t>", 1)
                data = text.encode()
            zout.writestr(item, data)
    return dst


def billion_laughs(d: Path) -> Path:
    good = _good(d / "_bl.xlsx")
    ents = '<!ENTITY lol "lol">' + "".join(
        f'<!ENTITY lol{i} "{("&lol" + (str(i - 1) if i > 1 else "") + ";") * 10}">'
        for i in range(1, 10))
    p = _with_doctype(good, d / "laughs.xlsx", "xl/worksheets/sheet1.xml",
                      f"<!DOCTYPE worksheet [{ents}]>", "lol9")
    good.unlink()
    return p


def external_entity(d: Path) -> Path:
    good = _good(d / "_xxe.xlsx")
    p = _with_doctype(good, d / "xxe.xlsx", "xl/worksheets/sheet1.xml",
                      '<!DOCTYPE worksheet [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>', "xxe")
    good.unlink()
    return p


def external_reference(d: Path, target_name: str = "alice.xlsx") -> tuple[Path, Path]:
    """A submission whose apogee cell reads another team's file, and that file beside it."""
    target = Workbook()
    target.active.title = "Numerical"
    target.active["M50"] = 12345.678
    target_path = d / target_name
    target.save(target_path)
    p = team_workbook(d / "copycat.xlsx")
    from openpyxl import load_workbook
    wb = load_workbook(p)
    wb["Numerical"]["E3"] = f"='[{target_name}]Numerical'!M50"
    wb.save(p)
    return p, target_path


def xlsm(d: Path) -> Path:
    """A macro-enabled workbook: our layout with a vbaProject.bin part."""
    good = _good(d / "_m.xlsx")
    p = d / "macro.xlsm"
    with zipfile.ZipFile(good) as zin, zipfile.ZipFile(p, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            zout.writestr(item, zin.read(item.filename))
        zout.writestr("xl/vbaProject.bin", b"\xd0\xcf\x11\xe0 not run")
    good.unlink()
    return p


def _one_sheet(path: Path, title: str, cells: dict) -> Path:
    """A workbook of one sheet holding ``cells`` ({"A1": value or formula})."""
    wb = Workbook()
    ws = wb.active
    ws.title = title
    for ref, value in cells.items():
        ws[ref] = value
    wb.save(path)
    return path


def unknown_function(d: Path) -> Path:
    """A function no engine knows: the cell is #NAME? with a note (not a file error)."""
    return _one_sheet(d / "unknown.xlsx", "Sheet", {"B7": 3, "C7": "=FOOBARIZE(B7)"})


def circular(d: Path) -> Path:
    return _one_sheet(d / "circular.xlsx", "Loop", {"A1": "=B1+1", "B1": "=C1*2", "C1": "=A1"})


def whole_sheet_range(d: Path) -> Path:
    wb = Workbook()
    ws = wb.active
    ws.title = "Data"
    for i in range(1, 11):
        ws.cell(i, 1, i)
    ws2 = wb.create_sheet("Sum")
    ws2["A1"] = "=SUM(Data!A1:XFD1048576)"
    p = d / "wholesheet.xlsx"
    wb.save(p)
    return p


def chain(d: Path, n: int = 100_000) -> Path:
    wb = Workbook(write_only=True)
    ws = wb.create_sheet("Chain")
    ws.append([1])
    for r in range(2, n + 1):
        ws.append([f"=A{r - 1}+1"])
    p = d / "chain.xlsx"
    wb.save(p)
    return p


def deep_nesting(d: Path, depth: int = 1200) -> Path:
    return _one_sheet(d / "deep.xlsx", "Sheet", {"A1": "=" + "ABS(" * depth + "1" + ")" * depth})


def distinct_formulas(d: Path, n: int = 30_000) -> Path:
    """Every formula of its own shape: slow to evaluate, for the time limit (long enough that
    the fast engine needs several seconds for them)."""
    wb = Workbook(write_only=True)
    ws = wb.create_sheet("Slow")
    for r in range(1, n + 1):
        ws.append([f"={r}+{r}*2-{r}/3+SQRT({r})*ABS(-{r})-MAX({r},1)/MIN({r},2)+"
                   f"ROUND({r}/7,2)*INT({r}/3)-MOD({r},5)"])
    p = d / "slow.xlsx"
    wb.save(p)
    return p


ALL = {  # name: (maker, expected exit code, words the one-line message must contain)
    "empty": (empty, 2, "is an empty file"),
    "truncated": (truncated, 2, "truncated or damaged zip"),
    "pdf": (pdf_renamed, 2, "is a PDF document, not an Excel workbook"),
    "csv": (csv_renamed, 2, "is a text (CSV) file, not an Excel workbook"),
    "xls": (legacy_xls, 2, "legacy Excel 97-2003 .xls file; save it as .xlsx"),
    "encrypted": (encrypted, 2, "is password-protected (encrypted)"),
    "ods": (ods_minimal, 2, "OpenDocument spreadsheet (.ods); save it as .xlsx, or grade it "
                            "with --convert-ods"),
    "zipbomb": (zip_bomb, 2, "is too large: entry xl/worksheets/sheet1.xml expands"),
    "entries": (many_entries, 2, "is too large: 2501 zip entries"),
    "laughs": (billion_laughs, 2, "contains XML entity declarations (refused for safety)"),
    "xxe": (external_entity, 2, "contains XML entity declarations (refused for safety)"),
    "circular": (circular, 2, "circular reference: Loop!A1, Loop!B1, Loop!C1"),
    "deep": (deep_nesting, 2, "nested too deeply"),
}


def make(name: str, d: Path) -> Path:
    return ALL[name][0](d)


__all__ = ["ALL", "make", "external_reference", "xlsm", "whole_sheet_range", "chain",
           "distinct_formulas"]
