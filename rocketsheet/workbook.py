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
from xml.parsers import expat
from dataclasses import dataclass, field
from pathlib import Path

from .errors import UnreadableWorkbook
from .refs import cell_ref, col_index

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


@dataclass
class WorkbookData:
    path: Path
    sheets: dict                        #: title -> SheetData, in workbook order
    names: dict                         #: defined name (upper case) -> "'Sheet'!$B$6" text
    macros: bool = False                #: the file carries a VBA project (never run)
    external_links: list = field(default_factory=list)  #: parts under xl/externalLinks/
    #: names defined for one sheet (localSheetId): (sheet title, NAME upper case) -> text
    local_names: dict = field(default_factory=dict)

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
    path = Path(path)
    entries = check_zip(path)
    externals = [n for n in entries if n.startswith("xl/externalLinks/") and n.endswith(".xml")]
    macros = any(n.lower().endswith("vbaproject.bin") for n in entries)
    try:
        sheets, names, local_names = _read_ooxml(path, set(entries))
    except UnreadableWorkbook:
        raise
    except _Refused:
        raise UnreadableWorkbook(f"{path.name} contains XML entity declarations (refused "
                                 "for safety); save the workbook again from Excel") from None
    except (expat.ExpatError, KeyError, ValueError, IndexError, zipfile.BadZipFile,
            OSError, EOFError, UnicodeDecodeError) as e:
        raise UnreadableWorkbook(f"{path.name} cannot be read as a workbook "
                                 f"({type(e).__name__}: {str(e)[:100]}); save it again as "
                                 ".xlsx") from None
    if not sheets:
        raise UnreadableWorkbook(f"{path.name} has no worksheets")
    return WorkbookData(path, sheets, names, macros, externals, local_names)


# ------------------------------------------------------------------------------------------
# A streaming OOXML reader on expat: one pass per sheet gives formulas, constants and cached
# values. Document type declarations are refused outright (OOXML has none), which rules out
# entity expansion and external entities, as defusedxml does.


class _Refused(Exception):
    pass


def _refuse(*args):
    raise _Refused()


def _parser(start, end=None, text=None):
    p = expat.ParserCreate()
    p.StartDoctypeDeclHandler = _refuse
    p.EntityDeclHandler = _refuse
    p.UnparsedEntityDeclHandler = _refuse
    p.ExternalEntityRefHandler = _refuse
    p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    p.buffer_text = True
    p.StartElementHandler = start
    if end:
        p.EndElementHandler = end
    if text:
        p.CharacterDataHandler = text
    return p


def _local(name: str) -> str:
    return name.rsplit(":", 1)[-1]


def _parse_part(z: zipfile.ZipFile, name: str, start, end=None, text=None) -> None:
    p = _parser(start, end, text)
    with z.open(name) as f:
        p.ParseFile(f)


def _rels(z: zipfile.ZipFile, part: str, names: set) -> dict[str, tuple[str, str]]:
    """Relationship id -> (type suffix, target part) of one part."""
    folder, _, base = part.rpartition("/")
    rels_name = f"{folder}/_rels/{base}.rels" if folder else f"_rels/{base}.rels"
    out: dict = {}
    if rels_name not in names:
        return out

    def start(tag, a):
        if _local(tag) == "Relationship":
            target = a.get("Target", "")
            if a.get("TargetMode") == "External":
                out[a.get("Id")] = (a.get("Type", "").rsplit("/", 1)[-1], "external:" + target)
                return
            if target.startswith("/"):
                full = target.lstrip("/")
            else:
                parts = (folder.split("/") if folder else []) + target.split("/")
                stack: list = []
                for x in parts:
                    if x == "..":
                        if stack:
                            stack.pop()
                    elif x not in ("", "."):
                        stack.append(x)
                full = "/".join(stack)
            out[a.get("Id")] = (a.get("Type", "").rsplit("/", 1)[-1], full)
    _parse_part(z, rels_name, start)
    return out


_CELL_REF = re.compile(r"^\$?([A-Z]{1,3})\$?(\d+)$")
_ERRORS = {"#NULL!", "#DIV/0!", "#VALUE!", "#REF!", "#NAME?", "#NUM!", "#N/A",
           "#GETTING_DATA"}


def _translator(*args):
    from openpyxl.formula.translate import Translator   # only for shared formulas
    return Translator(*args)


def _read_ooxml(path: Path, names: set):
    Translator = _translator
    with zipfile.ZipFile(path) as z:
        root = _rels(z, "", names)
        wb_part = next((t for kind, t in root.values() if kind == "officeDocument"),
                       "xl/workbook.xml")
        if wb_part not in names:
            raise UnreadableWorkbook(f"{path.name} has no workbook part; save it again as "
                                     ".xlsx")
        rels = _rels(z, wb_part, names)
        sheet_list: list[tuple[str, str]] = []
        defined: dict[str, str] = {}
        local: dict = {}                  # (localSheetId, NAME) -> text
        every_sheet: list[str] = []       # localSheetId indexes every <sheet>, in order
        state = {"name": None, "buf": [], "local": None}

        def wb_start(tag, a):
            t = _local(tag)
            if t == "sheet":
                every_sheet.append(a.get("name", ""))
                rid = next((v for k, v in a.items() if _local(k) == "id"), None)
                kind, target = rels.get(rid, ("", ""))
                if kind == "worksheet" and target in names:
                    sheet_list.append((a.get("name", ""), target))
            elif t == "definedName":
                state["name"], state["buf"] = a.get("name", ""), []
                state["local"] = a.get("localSheetId")

        def wb_end(tag):
            if _local(tag) == "definedName" and state["name"] is not None:
                text = "".join(state["buf"]).strip()
                if state["local"] is None:
                    defined[state["name"].upper()] = text
                else:
                    local[(state["local"], state["name"].upper())] = text
                state["name"] = None

        def wb_text(data):
            if state["name"] is not None:
                state["buf"].append(data)
        _parse_part(z, wb_part, wb_start, wb_end, wb_text)

        shared: list[str] = []
        sst = next((t for kind, t in rels.values() if kind == "sharedStrings"), None)
        if sst and sst in names:
            cur = {"in_si": False, "in_t": False, "skip": 0, "buf": []}

            def s_start(tag, a):
                t = _local(tag)
                if t == "si":
                    cur["in_si"], cur["buf"] = True, []
                elif t in ("rPh", "phoneticPr"):
                    cur["skip"] += 1
                elif t == "t" and cur["in_si"] and not cur["skip"]:
                    cur["in_t"] = True

            def s_end(tag):
                t = _local(tag)
                if t == "si":
                    shared.append("".join(cur["buf"]))
                    cur["in_si"] = False
                elif t in ("rPh", "phoneticPr"):
                    cur["skip"] -= 1
                elif t == "t":
                    cur["in_t"] = False

            def s_text(data):
                if cur["in_t"]:
                    cur["buf"].append(data)
            _parse_part(z, sst, s_start, s_end, s_text)

        sheets: dict[str, SheetData] = {}
        total = [0]
        for title, part in sheet_list:
            sheets[title] = _read_sheet(z, part, title, shared, total, path, Translator)
    local_names = {}
    for (index, name), text in local.items():
        if index.isdigit() and int(index) < len(every_sheet):
            local_names[(every_sheet[int(index)], name)] = text
    return sheets, defined, local_names


_RX_CELL = re.compile(r"<(?:\w+:)?c\s([^>]*?)(?:/>|>(.*?)</(?:\w+:)?c>)", re.S)
_RX_R = re.compile(r'(?:^|\s)r="([A-Z]{1,3})([0-9]+)"')
_RX_T_ATTR = re.compile(r'(?:^|\s)t="(\w+)"')
_RX_F = re.compile(r"<(?:\w+:)?f\b([^>]*?)(?:/>|>(.*?)</(?:\w+:)?f>)", re.S)
_RX_FATTR = re.compile(r'\b(t|si)="([^"]*)"')
_RX_V = re.compile(r"<(?:\w+:)?v>(.*?)</(?:\w+:)?v>", re.S)
_RX_T = re.compile(r"<(?:\w+:)?t\b[^>]*>(.*?)</(?:\w+:)?t>", re.S)
_RX_ENTITY = re.compile(r"&(#x[0-9A-Fa-f]+|#[0-9]+|lt|gt|amp|quot|apos);")
_NAMED = {"lt": "<", "gt": ">", "amp": "&", "quot": '"', "apos": "'"}


def _unescape(text: str) -> str:
    if "&" not in text:
        return text

    def sub(m):
        e = m.group(1)
        if e[0] == "#":
            return chr(int(e[2:], 16) if e[1] in "xX" else int(e[1:]))
        return _NAMED[e]
    return _RX_ENTITY.sub(sub, text)


class _Fallback(Exception):
    """The regular-expression reader met something only a real XML parser should read."""


def _read_sheet_fast(data: str, sd: SheetData, shared, masters, Translator, total, path):
    """The common case, read with regular expressions: every cell has its r="A1" address and
    the part has no DOCTYPE, comment or CDATA section (the caller checked for "<!")."""
    formulas, constants, cached = sd.formulas, sd.constants, sd.cached
    unescape = _unescape
    max_row = max_col = 0
    count = 0
    find_r, find_t = _RX_R.search, _RX_T_ATTR.search
    for m in _RX_CELL.finditer(data):
        attrs, inner = m.groups()
        cm = find_r(attrs)
        if cm is None:
            raise _Fallback()
        r, c = int(cm.group(2)), col_index(cm.group(1))
        kind = find_t(attrs).group(1) if 't="' in attrs else "n"
        count += 1
        if not inner:
            continue
        fm = _RX_F.search(inner) if "f" in inner else None
        if kind == "inlineStr":
            v = unescape("".join(_RX_T.findall(inner)))
        else:
            vm = _RX_V.search(inner)
            v = unescape(vm.group(1)) if vm else None
        if fm is not None:
            fattrs = fm.group(1)
            if "t=" in fattrs or fm.group(2) is None:       # shared, array, data table
                fa = dict(_RX_FATTR.findall(fattrs))
                st = {"key": (r, c), "t": kind, "f": unescape(fm.group(2))
                      if fm.group(2) is not None else ("" if fa.get("t") != "shared" else None),
                      "ftype": fa.get("t"), "si": fa.get("si"), "v": v}
                _store(sd, st, shared, masters, Translator)
                continue
            text = unescape(fm.group(2))
            if text.strip():
                formulas[(r, c)] = "=" + text
                cached[(r, c)] = _value(kind, v, shared)
                if r > max_row:
                    max_row = r
                if c > max_col:
                    max_col = c
                continue
        value = _value(kind, v, shared)
        if value is None or value == "":
            continue
        constants[(r, c)] = value
        if r > max_row:
            max_row = r
        if c > max_col:
            max_col = c
    sd.max_row, sd.max_col = max(sd.max_row, max_row), max(sd.max_col, max_col)
    total[0] += count
    if total[0] > MAX_CELLS:
        raise UnreadableWorkbook(f"{path.name} is too large: more than {MAX_CELLS} cells")


def _read_sheet(z, part, title, shared, total, path, Translator) -> SheetData:
    raw = z.read(part)
    if b"<!" not in raw:
        sd = SheetData(title)
        try:
            _read_sheet_fast(raw.decode("utf-8"), sd, shared, {}, Translator, total, path)
            return sd
        except _Fallback:
            pass
    return _read_sheet_xml(z, part, title, shared, total, path, Translator)


def _read_sheet_xml(z, part, title, shared, total, path, Translator) -> SheetData:
    sd = SheetData(title)
    st = {"row": 0, "col": 0, "t": "n", "key": None, "in": None, "f": None, "ftype": None,
          "si": None, "v": None, "buf": []}
    masters: dict[str, tuple[str, int, int]] = {}

    def start(tag, a):
        t = _local(tag)
        if t == "c":
            ref = a.get("r")
            if ref:
                m = _CELL_REF.match(ref)
                if not m:
                    raise ValueError(f"bad cell reference {ref!r}")
                st["col"], st["row"] = col_index(m.group(1)), int(m.group(2))
            else:
                st["col"] += 1
            st["t"] = a.get("t", "n")
            st["key"] = (st["row"], st["col"])
            st["f"] = st["v"] = st["ftype"] = st["si"] = None
        elif t == "row":
            r = a.get("r")
            st["row"] = int(r) if r else st["row"] + 1
            st["col"] = 0
        elif t == "f":
            st["in"], st["buf"] = "f", []
            st["ftype"], st["si"] = a.get("t"), a.get("si")
        elif t == "v":
            st["in"], st["buf"] = "v", []
        elif t == "t" and st["key"] is not None:
            st["in"], st["buf"] = "is", st["buf"] if st["in"] == "is" else []

    def text(data):
        if st["in"]:
            st["buf"].append(data)

    def end(tag):
        t = _local(tag)
        if t == "f":
            st["f"] = "".join(st["buf"])
            st["in"] = None
        elif t == "v":
            st["v"] = "".join(st["buf"])
            st["in"] = None
        elif t == "t" and st["in"] == "is":
            st["v"] = "".join(st["buf"])
            st["in"] = "done"
        elif t == "c":
            _store(sd, st, shared, masters, Translator)
            st["key"] = None
            st["in"] = None
            total[0] += 1
            if total[0] > MAX_CELLS:
                raise UnreadableWorkbook(f"{path.name} is too large: more than {MAX_CELLS} "
                                         "cells")
    _parse_part(z, part, start, end, text)
    return sd


def _value(kind: str, v: str | None, shared: list):
    if v is None or (v == "" and kind not in ("str", "inlineStr", "s")):
        return None
    if kind == "s":
        return shared[int(v)]
    if kind in ("str", "inlineStr"):
        return v
    if kind == "b":
        return v.strip() in ("1", "true")
    if kind == "e":
        from .fastcalc import XlErr      # a typed error value, e.g. #N/A
        return XlErr(v.strip())
    if kind == "d":
        return v
    try:
        return float(v)
    except ValueError:
        return v


def _store(sd: SheetData, st: dict, shared: list, masters: dict, Translator) -> None:
    key = st["key"]
    r, c = key
    ftype, ftext = st["ftype"], st["f"]
    is_formula = ftext is not None or ftype == "shared"
    if is_formula:
        text = ftext or ""
        if ftype == "shared":
            si = st["si"]
            if text:
                masters[si] = (text, r, c)
            elif si in masters:
                mtext, mr, mc = masters[si]
                text = Translator("=" + mtext, cell_ref(mr, mc)).translate_formula(
                    cell_ref(r, c))[1:]
            else:
                raise ValueError("a shared formula before its master cell")
        if not text.strip():
            is_formula = False
        else:
            sd.formulas[key] = "=" + text
            if ftype == "array":
                sd.array_formulas.add(key)
            elif ftype not in (None, "normal", "shared"):
                sd.array_formulas.add(key)        # data tables: not evaluated by the fast engine
            cached = _value(st["t"], st["v"], shared)
            sd.cached[key] = cached
    if not is_formula:
        v = _value(st["t"], st["v"], shared)
        if v is None or v == "":
            return
        sd.constants[key] = v
    sd.max_row = max(sd.max_row, r)
    sd.max_col = max(sd.max_col, c)


def resolve_name(wb: WorkbookData, name: str) -> tuple[str, int, int, int, int] | None:
    """A defined name's target: (sheet, row1, col1, row2, col2), or None if not a plain ref."""
    text = wb.names.get(name.upper())
    if not text:
        return None
    m = _REF_RE.match(text.strip())
    if not m or "[" in text:
        return None
    sheet, c1, r1, c2, r2 = m.groups()
    sheet = sheet.replace("''", "'")
    c2, r2 = c2 or c1, r2 or r1
    return (sheet, int(r1), col_index(c1), int(r2), col_index(c2))
