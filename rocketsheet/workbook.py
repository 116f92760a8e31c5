"""Reading a submitted workbook safely: limits first, then openpyxl (with defusedxml).

Every file is untrusted. Before anything parses it, the zip's central directory is checked
(entry count, total uncompressed size, each entry's compression ratio). The XML is parsed by
openpyxl, which uses defusedxml when it is installed (a dependency of rocketsheet), so entity
expansion and external entities fail safely. Nothing but the given file is ever opened: external
references are recorded, never followed.
"""

from __future__ import annotations

import re
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from .errors import UnreadableWorkbook

#: Limits, generous for real coursework (a dt = 0.001 key is about 4 MB unpacked).
MAX_FILE_BYTES = 50 * 1024 * 1024
MAX_ZIP_ENTRIES = 2_000
MAX_UNCOMPRESSED_BYTES = 300 * 1024 * 1024
MAX_COMPRESSION_RATIO = 200          # per entry, for entries over 1 MB uncompressed
MAX_CELLS = 2_000_000

OLE_MAGIC = b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1"   # legacy .xls, and encrypted OOXML


@dataclass
class SheetData:
    title: str
    formulas: dict = field(default_factory=dict)   #: (row, col) -> formula text "=..."
    constants: dict = field(default_factory=dict)  #: (row, col) -> typed value
    cached: dict = field(default_factory=dict)     #: (row, col) -> cached value of formulas
    array_formulas: set = field(default_factory=set)  #: cells holding array formulas
    max_row: int = 0
    max_col: int = 0

    def value_cells(self):
        return {**self.constants, **{k: None for k in self.formulas}}


@dataclass
class WorkbookData:
    path: Path
    sheets: dict                        #: title -> SheetData, in workbook order
    names: dict                         #: defined name (upper case) -> "'Sheet'!$B$6" text
    macros: bool = False                #: the file carries a VBA project (never run)
    external_links: list = field(default_factory=list)  #: parts under xl/externalLinks/

    def sheet(self, title: str) -> SheetData | None:
        for t, s in self.sheets.items():
            if t.lower() == title.lower():
                return s
        return None

    @property
    def formula_count(self) -> int:
        return sum(len(s.formulas) for s in self.sheets.values())


def sniff(path: Path, head: bytes) -> str | None:
    """What a file that is not an OOXML zip is, for the error message."""
    if not head:
        return "an empty file"
    if head.startswith(OLE_MAGIC):
        return "ole"
    if head.startswith(b"%PDF"):
        return "a PDF document"
    if head[:5].lower() in (b"<?xml", b"<html") or head[:9].lower() == b"<!doctype":
        return "an XML or HTML file"
    try:
        text = head.decode("utf-8")
        if "," in text or ";" in text or "\t" in text:
            return "a text (CSV) file"
        return "a text file"
    except UnicodeDecodeError:
        return None


def _check_path(path: Path) -> None:
    if not path.exists():
        raise UnreadableWorkbook(f"{path}: no such file")
    if path.is_dir():
        raise UnreadableWorkbook(f"{path} is a directory; give a .xlsx file (use "
                                 "`rocketsheet grade` for a folder)")
    if not path.is_file():
        raise UnreadableWorkbook(f"{path} is not a regular file")
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise UnreadableWorkbook(f"{path.name} is too large: {size / 2**20:.0f} MB > "
                                 f"{MAX_FILE_BYTES / 2**20:.0f} MB")


def check_zip(path: Path) -> list[str]:
    """Check the file is a sane OOXML zip before parsing; return its entry names."""
    _check_path(path)
    with open(path, "rb") as f:
        head = f.read(512)
    if not zipfile.is_zipfile(path):
        kind = sniff(path, head)
        if kind == "ole":
            if path.suffix.lower() == ".xls":
                raise UnreadableWorkbook(f"{path.name} is a legacy Excel 97-2003 .xls file; "
                                         "save it as .xlsx (Excel Workbook) and submit again")
            raise UnreadableWorkbook(f"{path.name} is password-protected (encrypted) or a "
                                     "legacy .xls; remove the password and save as .xlsx")
        if kind == "an empty file":
            raise UnreadableWorkbook(f"{path.name} is an empty file; submit the saved .xlsx")
        if kind:
            raise UnreadableWorkbook(f"{path.name} is {kind}, not an Excel workbook; submit "
                                     "the .xlsx file")
        if head.startswith(b"PK"):
            raise UnreadableWorkbook(f"{path.name} is a truncated or damaged zip; save the "
                                     "workbook again and resubmit")
        raise UnreadableWorkbook(f"{path.name} is not an Excel workbook (.xlsx)")
    try:
        with zipfile.ZipFile(path) as z:
            infos = z.infolist()
    except (zipfile.BadZipFile, OSError, ValueError) as e:
        raise UnreadableWorkbook(f"{path.name} is a damaged zip ({e}); save the workbook "
                                 "again and resubmit") from None
    if len(infos) > MAX_ZIP_ENTRIES:
        raise UnreadableWorkbook(f"{path.name} is too large: {len(infos)} zip entries > "
                                 f"{MAX_ZIP_ENTRIES}")
    total = 0
    for info in infos:
        total += info.file_size
        if info.file_size > 2**20 and info.compress_size and \
                info.file_size / info.compress_size > MAX_COMPRESSION_RATIO:
            raise UnreadableWorkbook(
                f"{path.name} is too large: entry {info.filename} expands "
                f"{info.file_size / info.compress_size:.0f}:1 (a zip bomb?), limit "
                f"{MAX_COMPRESSION_RATIO}:1")
    if total > MAX_UNCOMPRESSED_BYTES:
        raise UnreadableWorkbook(f"{path.name} is too large: {total / 2**20:.0f} MB "
                                 f"uncompressed > {MAX_UNCOMPRESSED_BYTES / 2**20:.0f} MB")
    names = [i.filename for i in infos]
    if "content.xml" in names and "mimetype" in names:
        raise UnreadableWorkbook(f"{path.name} is an OpenDocument spreadsheet (.ods); save "
                                 "it as .xlsx, or grade it with --convert-ods")
    if "[Content_Types].xml" not in names or not any(n.startswith("xl/") for n in names):
        if "EncryptionInfo" in names:
            raise UnreadableWorkbook(f"{path.name} is password-protected; remove the "
                                     "password and save again")
        raise UnreadableWorkbook(f"{path.name} is a zip file but not an Excel workbook")
    return names


_REF_RE = re.compile(r"^'?(.*?)'?!\$?([A-Z]{1,3})\$?(\d+)(?::\$?([A-Z]{1,3})\$?(\d+))?$")


def read_workbook(path: str | Path) -> WorkbookData:
    """Formulas, constants and cached values of every sheet, after the safety checks."""
    import warnings

    from openpyxl import load_workbook
    from openpyxl.worksheet.formula import ArrayFormula

    path = Path(path)
    entries = check_zip(path)
    externals = [n for n in entries if n.startswith("xl/externalLinks/") and n.endswith(".xml")]
    macros = any(n.lower().endswith("vbaproject.bin") for n in entries)
    sheets: dict[str, SheetData] = {}
    cells = 0
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            wb_f = load_workbook(path, read_only=True, data_only=False, keep_links=False)
            wb_v = load_workbook(path, read_only=True, data_only=True, keep_links=False)
        try:
            names = {}
            for name, dn in wb_f.defined_names.items():
                names[name.upper()] = dn.attr_text
            for ws_f, ws_v in zip(wb_f.worksheets, wb_v.worksheets):
                if not hasattr(ws_f, "iter_rows"):
                    continue  # a chartsheet
                sd = SheetData(ws_f.title)
                for row_f, row_v in zip(ws_f.iter_rows(), ws_v.iter_rows()):
                    for cf, cv in zip(row_f, row_v):
                        v = cf.value
                        if v is None or not hasattr(cf, "row"):
                            continue
                        cells += 1
                        if cells > MAX_CELLS:
                            raise UnreadableWorkbook(f"{path.name} is too large: more than "
                                                     f"{MAX_CELLS} cells")
                        key = (cf.row, cf.column)
                        if isinstance(v, ArrayFormula):
                            sd.formulas[key] = v.text if v.text.startswith("=") else "=" + v.text
                            sd.array_formulas.add(key)
                            sd.cached[key] = cv.value
                        elif isinstance(v, str) and v.startswith("=") and len(v) > 1 \
                                and cf.data_type == "f":
                            sd.formulas[key] = v
                            sd.cached[key] = cv.value
                        else:
                            sd.constants[key] = v
                        sd.max_row = max(sd.max_row, cf.row)
                        sd.max_col = max(sd.max_col, cf.column)
                sheets[ws_f.title] = sd
        finally:
            wb_f.close()
            wb_v.close()
    except UnreadableWorkbook:
        raise
    except Exception as e:  # openpyxl raises many kinds for damaged parts
        name = type(e).__name__
        chain, x = [], e
        while x is not None and len(chain) < 10:   # openpyxl wraps defusedxml's refusal
            chain.append(type(x).__name__)
            x = x.__cause__ or x.__context__
        if any(n in ("DTDForbidden", "EntitiesForbidden", "ExternalReferenceForbidden",
                     "NotSupportedError") for n in chain):
            raise UnreadableWorkbook(f"{path.name} contains XML entity declarations (refused "
                                     "for safety); save the workbook again from Excel") from None
        raise UnreadableWorkbook(f"{path.name} cannot be read as a workbook ({name}: "
                                 f"{str(e)[:120]}); save it again as .xlsx") from None
    if not sheets:
        raise UnreadableWorkbook(f"{path.name} has no worksheets")
    return WorkbookData(path, sheets, names, macros, externals)


def resolve_name(wb: WorkbookData, name: str) -> tuple[str, int, int, int, int] | None:
    """A defined name's target: (sheet, row1, col1, row2, col2), or None if not a plain ref."""
    from openpyxl.utils import column_index_from_string
    text = wb.names.get(name.upper())
    if not text:
        return None
    m = _REF_RE.match(text.strip())
    if not m or "[" in text:
        return None
    sheet, c1, r1, c2, r2 = m.groups()
    sheet = sheet.replace("''", "'")
    c2, r2 = c2 or c1, r2 or r1
    return (sheet, int(r1), column_index_from_string(c1), int(r2), column_index_from_string(c2))
