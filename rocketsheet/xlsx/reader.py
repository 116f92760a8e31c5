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

from ..errors import UnreadableWorkbook
from ..refs import cell_ref, col_index
from .limits import (MAX_CELLS, MAX_COMPRESSION_RATIO, MAX_FILE_BYTES,  # noqa: F401
                     MAX_UNCOMPRESSED_BYTES, MAX_ZIP_ENTRIES, OLE_MAGIC, _check_path,
                     check_zip, sniff)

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

    def sheet(self, title: str) -> SheetData | None:
        for t, s in self.sheets.items():
            if t.lower() == title.lower():
                return s
        return None

    @property
    def formula_count(self) -> int:
        return sum(len(s.formulas) for s in self.sheets.values())


_REF_RE = re.compile(r"^'?(.*?)'?!\$?([A-Z]{1,3})\$?(\d+)(?::\$?([A-Z]{1,3})\$?(\d+))?$")


def read_workbook(path: str | Path) -> WorkbookData:
    """Formulas, constants and cached values of every sheet, after the safety checks."""
    path = Path(path)
    entries = check_zip(path)
    externals = [n for n in entries if n.startswith("xl/externalLinks/") and n.endswith(".xml")]
    macros = any(n.lower().endswith("vbaproject.bin") for n in entries)
    try:
        sheets, names = _read_ooxml(path, set(entries))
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
    return WorkbookData(path, sheets, names, macros, externals)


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
    if start:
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
        state = {"name": None, "buf": []}

        def wb_start(tag, a):
            t = _local(tag)
            if t == "sheet":
                rid = next((v for k, v in a.items() if _local(k) == "id"), None)
                kind, target = rels.get(rid, ("", ""))
                if kind == "worksheet" and target in names:
                    sheet_list.append((a.get("name", ""), target))
            elif t == "definedName" and "localSheetId" not in a:
                state["name"], state["buf"] = a.get("name", ""), []

        def wb_end(tag):
            if _local(tag) == "definedName" and state["name"] is not None:
                defined[state["name"].upper()] = "".join(state["buf"]).strip()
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
    return sheets, defined


# ------------------------------------------------------------------------------------------
# Sheet parts. Two readers give the same cells (tests/test_xlsx_reader.py holds them to it on
# crafted parts): a fast one on regular expressions for the common, well-formed case, and the
# expat one for everything else. Every pattern of the fast reader stops at the next "<", so its
# work is linear in the size of the part; it hands the part to the expat reader whenever it
# does not account for every "<c" tag, every attribute and every child of a cell.

_NS = r"(?:[\w.-]+:)?"
#: One cell: attributes (no "<" or ">" inside), then "/>" or a body that holds no other cell.
_RX_CELL = re.compile(
    rf"<{_NS}c(\s[^<>]*?)?(?:/>|>([^<]*+(?:<(?!/?{_NS}c[\s/>])[^<]*+)*+)</{_NS}c\s*>)")
#: Every start of a cell tag, to prove the cell pattern met each one.
_RX_CELL_START = re.compile(rf"<{_NS}c[\s/>]")
_RX_ATTRS = re.compile(r'(?:\s+[\w:.-]+="[^"<]*")*\s*')
_RX_ATTR = re.compile(r'([\w:.-]+)="([^"<]*)"')
#: A cell's children, in schema order: f?, v?, is? (anything else: the expat reader).
_RX_INNER = re.compile(
    rf"\s*(?:<{_NS}f(\s[^<>]*?)?(/>|>([^<]*)</{_NS}f\s*>)\s*)?"
    rf"(?:(?:<{_NS}v\s*/>()|<{_NS}v\s*>([^<]*)</{_NS}v\s*>)\s*)?"
    rf"(?:<{_NS}is\s*>(?:<{_NS}t(?:\s[^<>]*?)?>([^<]*)</{_NS}t\s*>|(.*?))</{_NS}is\s*>\s*)?",
    re.S)
_RX_R = re.compile(r'\sr="([A-Z]{1,3})([0-9]+)"')
_RX_T_ATTR = re.compile(r'\st="(\w*)"')
#: The pieces of an inline string: text runs, run properties and phonetic runs (skipped).
_RX_IS_TOKEN = re.compile(
    rf"\s+|<{_NS}t(?:\s[^<>]*?)?(?:/>|>([^<]*)</{_NS}t\s*>)"
    rf"|<{_NS}r\s*>|</{_NS}r\s*>|<{_NS}rPr\s*>(?:\s*<[\w:.-]+(?:\s[^<>]*?)?/>)*\s*</{_NS}rPr\s*>"
    rf"|<{_NS}rPh(?:\s[^<>]*?)?>\s*<{_NS}t(?:\s[^<>]*?)?>[^<]*</{_NS}t\s*>\s*</{_NS}rPh\s*>"
    rf"|<{_NS}phoneticPr(?:\s[^<>]*?)?/>")
_RX_ENTITY = re.compile(r"&(#x[0-9A-Fa-f]+|#[0-9]+|lt|gt|amp|quot|apos);")
_NAMED = {"lt": "<", "gt": ">", "amp": "&", "quot": '"', "apos": "'"}


class _Fallback(Exception):
    """The regular-expression reader met something only a real XML parser should read."""


def _unescape(text: str) -> str:
    """XML text as a parser gives it: line ends normalised, the five entities and character
    references replaced; anything else with "&" is left to the parser."""
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    if "&" not in text:
        return text
    if text.count("&") != len(_RX_ENTITY.findall(text)):
        raise _Fallback()

    def sub(m):
        e = m.group(1)
        if e[0] == "#":
            try:
                return chr(int(e[2:], 16) if e[1] in "xX" else int(e[1:]))
            except (ValueError, OverflowError):
                raise _Fallback() from None
        return _NAMED[e]
    return _RX_ENTITY.sub(sub, text)


def _inline_text(body: str) -> str:
    """The text of an <is> element: every run's <t>, phonetic runs left out."""
    out, pos, depth = [], 0, 0
    match = _RX_IS_TOKEN.match
    while pos < len(body):
        m = match(body, pos)
        if m is None:
            raise _Fallback()
        tok = m.group(0)
        if m.group(1) is not None:
            out.append(m.group(1))
        elif tok.lstrip().startswith("</"):
            depth -= 1
        elif tok.startswith("<") and _local(tok[1:].split(">", 1)[0].split()[0]) == "r":
            depth += 1
        if depth not in (0, 1):
            raise _Fallback()
        pos = m.end()
    if depth:
        raise _Fallback()
    return _unescape("".join(out))


def _read_sheet_fast(data: str, sd: SheetData, shared, masters, Translator, total, path):
    """The common case, read with regular expressions. The caller checked the part is
    well-formed XML with no DOCTYPE, comment or CDATA section (no "<!")."""
    formulas, constants, cached = sd.formulas, sd.constants, sd.cached
    unescape = _unescape
    max_row = max_col = 0
    count = 0
    attrs_ok, inner_of = _RX_ATTRS.fullmatch, _RX_INNER.fullmatch
    find_r, find_t = _RX_R.search, _RX_T_ATTR.search
    for m in _RX_CELL.finditer(data):
        attrs, inner = m.groups()
        if not attrs or attrs_ok(attrs) is None:
            raise _Fallback()
        cm = find_r(attrs)
        if cm is None:
            raise _Fallback()
        r, c = int(cm.group(2)), col_index(cm.group(1))
        if 't="' in attrs:
            tm = find_t(attrs)
            kind = tm.group(1) if tm else "n"
        else:
            kind = "n"
        count += 1
        if not inner or inner.isspace():
            continue
        im = inner_of(inner)
        if im is None:
            raise _Fallback()
        fattrs, fclose, ftext, vempty, vtext, isplain, isrich = im.groups()
        if vempty is not None:
            vtext = ""
        if kind == "inlineStr" and isplain is not None:
            v = unescape(isplain)
        elif kind == "inlineStr" and isrich is not None:
            v = _inline_text(isrich)
        else:
            v = unescape(vtext) if vtext is not None else None
        if fclose is not None:
            fa = {}
            if fattrs:
                if attrs_ok(fattrs) is None:
                    raise _Fallback()
                fa = dict(_RX_ATTR.findall(fattrs))
            if "t" in fa or ftext is None:       # shared, array, data table, or <f/>
                st = {"key": (r, c), "t": kind, "f": unescape(ftext)
                      if ftext is not None else ("" if fa.get("t") != "shared" else None),
                      "ftype": fa.get("t"), "si": fa.get("si"), "v": v}
                _store(sd, st, shared, masters, Translator)
                continue
            text = unescape(ftext)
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
    if count != len(_RX_CELL_START.findall(data)):
        raise _Fallback()               # some "<c" tag the pattern did not account for
    sd.max_row, sd.max_col = max(sd.max_row, max_row), max(sd.max_col, max_col)
    total[0] += count
    if total[0] > MAX_CELLS:
        raise UnreadableWorkbook(f"{path.name} is too large: more than {MAX_CELLS} cells")


def _well_formed(raw: bytes) -> None:
    """Parse with no handlers (C speed): raise ExpatError on malformed XML, so the fast
    reader never reads a part the expat reader would refuse."""
    _parser(None).Parse(raw, True)


def parse_sheet(raw: bytes, title: str, shared: list, total: list | None = None,
                path: Path = Path("sheet.xml"), Translator=None, reader: str = "auto"):
    """One worksheet part's cells. ``reader``: "auto" (fast, else expat), "fast" or "xml"."""
    Translator = Translator or _translator
    total = [0] if total is None else total
    if reader != "xml" and b"<!" not in raw:
        _well_formed(raw)
        sd = SheetData(title)
        before = total[0]
        try:
            _read_sheet_fast(raw.decode("utf-8"), sd, shared, {}, Translator, total, path)
            return sd
        except (_Fallback, UnicodeDecodeError):
            total[0] = before
            if reader == "fast":
                raise _Fallback() from None
    elif reader == "fast":
        raise _Fallback()
    return _parse_sheet_xml(raw, title, shared, total, path, Translator)


def _read_sheet(z, part, title, shared, total, path, Translator) -> SheetData:
    return parse_sheet(z.read(part), title, shared, total, path, Translator)


def _read_sheet_xml(z, part, title, shared, total, path, Translator) -> SheetData:
    return _parse_sheet_xml(z.read(part), title, shared, total, path, Translator)


def _parse_sheet_xml(raw: bytes, title, shared, total, path, Translator) -> SheetData:
    sd = SheetData(title)
    st = {"row": 0, "col": 0, "t": "n", "key": None, "in": None, "f": None, "ftype": None,
          "si": None, "v": None, "is": None, "skip": 0, "buf": []}
    masters: dict[str, tuple[str, int, int]] = {}

    def start(tag, a):
        t = _local(tag)
        if t == "c":
            ref = a.get("r")
            if ref:
                m = _CELL_REF.match(ref)
                if not m:
                    raise ValueError(f"bad cell reference {ref[:20]!r}")
                st["col"], st["row"] = col_index(m.group(1)), int(m.group(2))
            else:
                st["col"] += 1
            st["t"] = a.get("t", "n")
            st["key"] = (st["row"], st["col"])
            st["f"] = st["v"] = st["ftype"] = st["si"] = st["is"] = None
            st["in"], st["skip"] = None, 0
        elif st["key"] is None:
            if t == "row":
                r = a.get("r")
                st["row"] = int(r) if r else st["row"] + 1
                st["col"] = 0
        elif t == "f":
            st["in"], st["buf"] = "f", []
            st["ftype"], st["si"] = a.get("t"), a.get("si")
        elif t == "v":
            st["in"], st["buf"] = "v", []
        elif t == "is":
            st["in"], st["buf"] = "is", []
        elif t in ("rPh", "phoneticPr"):
            st["skip"] += 1
        elif t == "t" and st["in"] == "is" and not st["skip"]:
            st["in"] = "is-t"

    def text(data):
        if st["in"] in ("f", "v", "is-t"):
            st["buf"].append(data)

    def end(tag):
        t = _local(tag)
        if st["key"] is None:
            return
        if t == "f" and st["in"] == "f":
            st["f"] = "".join(st["buf"])
            st["in"] = None
        elif t == "v" and st["in"] == "v":
            st["v"] = "".join(st["buf"])
            st["in"] = None
        elif t == "t" and st["in"] == "is-t":
            st["in"] = "is"
        elif t in ("rPh", "phoneticPr"):
            st["skip"] -= 1
        elif t == "is" and st["in"] == "is":
            st["is"] = "".join(st["buf"])
            st["in"] = None
        elif t == "c":
            if st["t"] == "inlineStr" and st["is"] is not None:
                st["v"] = st["is"]
            _store(sd, st, shared, masters, Translator)
            st["key"] = None
            st["in"] = None
            total[0] += 1
            if total[0] > MAX_CELLS:
                raise UnreadableWorkbook(f"{path.name} is too large: more than {MAX_CELLS} "
                                         "cells")
    p = _parser(start, end, text)
    p.Parse(raw, True)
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
        from ..fastcalc import XlErr      # a typed error value, e.g. #N/A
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
