"""Cached values: each formula cell's value written into the file, as Excel writes it.

openpyxl saves a formula cell as ``<c r="B8"><f>...</f><v/></c>``: a reader that does not
recalculate (a file preview, ``pandas.read_excel``, openpyxl with ``data_only=True``) then shows
an empty cell. :func:`write_cached_values` rewrites the sheets of a saved workbook so that each
formula cell also holds its value: ``<v>114.283...</v>`` for a number, ``t="str"`` for text,
``t="b"`` for a boolean, ``t="e"`` for an error. The formulas stay, and so does the workbook's
full-recalculation flag, so a spreadsheet program still recomputes everything on load.
"""

from __future__ import annotations

import os
import posixpath
import re
import zipfile
from pathlib import Path
from xml.sax.saxutils import escape

from ..engine.address import COLUMN_UPPER, ROW, col_index
from ..errors import CacheError
from .xmlparser import parse


#: A formula cell as openpyxl writes it, with its empty value.
_FORMULA_CELL = re.compile(
    rf'<c r="({COLUMN_UPPER})({ROW})"([^>]*)>(<f(?:\s[^>]*)?>[^<]*</f>)<v\s*/>(</c>)')


def xml_value(value) -> tuple[str | None, str]:
    """(cell type attribute, <v> text) of one computed value, as Excel stores it."""
    if isinstance(value, bool):
        return "b", "1" if value else "0"
    if isinstance(value, (int, float)):
        x = float(value)
        if x != x or x in (float("inf"), float("-inf")):
            return "e", "#NUM!"
        if x == int(x) and abs(x) < 1e15:
            return None, str(int(x))
        return None, repr(x)
    if isinstance(value, str):
        return "str", escape(value)
    code = getattr(value, "code", None)   # an error value (fastcalc.XlErr)
    if isinstance(code, str) and code.startswith("#"):
        return "e", escape(code)
    raise CacheError(f"cannot store a {type(value).__name__} as a cell value")


def sheet_parts(z: zipfile.ZipFile) -> dict[str, str]:
    """Sheet title -> the zip member holding that worksheet (read with xlsx.xmlparser: ``calc
    -o`` uses it on any workbook; sheets whose part is missing are left out)."""
    names = set(z.namelist())
    titles, rels = [], {}

    def wb_start(tag, a):
        if tag.rsplit(":", 1)[-1] == "sheet":
            rid = next((v for k, v in a.items() if k.rsplit(":", 1)[-1] == "id"), None)
            titles.append((a.get("name", ""), rid))

    def rel_start(tag, a):
        if tag.rsplit(":", 1)[-1] == "Relationship":
            rels[a.get("Id")] = a.get("Target", "")
    parse(z.read("xl/workbook.xml"), wb_start)
    if "xl/_rels/workbook.xml.rels" in names:
        parse(z.read("xl/_rels/workbook.xml.rels"), rel_start)
    out = {}
    for title, rid in titles:
        target = rels.get(rid, "")
        part = target.lstrip("/") if target.startswith("/") else \
            posixpath.normpath(posixpath.join("xl", target))
        if part in names:
            out[title] = part
    return out


def _rewrite_sheet(xml: str, values: dict, title: str) -> tuple[str, int]:
    written = 0

    def sub(m: re.Match) -> str:
        nonlocal written
        key = (int(m.group(2)), col_index(m.group(1)))
        if key not in values:
            raise CacheError(f"{title}!{m.group(1)}{m.group(2)}: no value computed")
        attrs = re.sub(r'\st="[^"]*"', "", m.group(3))
        t, text = xml_value(values[key])
        written += 1
        return (f'<c r="{m.group(1)}{m.group(2)}"{attrs}{f" t={chr(34)}{t}{chr(34)}" if t else ""}>'
                f"{m.group(4)}<v>{text}</v>{m.group(5)}")
    return _FORMULA_CELL.sub(sub, xml), written


def write_cached_values(path: str | Path, values: dict[str, dict]) -> int:
    """Write ``values`` (``{sheet title: {(row, col): value}}``) into the formula cells of the
    workbook at ``path``, in place (through a temporary file beside it). Returns the number of
    cells written; every formula cell must have a value."""
    path = Path(path)
    tmp = path.with_name(path.name + ".cache")
    expected = sum(len(v) for v in values.values())
    written = 0
    try:
        with zipfile.ZipFile(path) as zin, \
                zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
            parts = {member: title for title, member in sheet_parts(zin).items()}
            for item in zin.infolist():
                data = zin.read(item.filename)
                title = parts.get(item.filename)
                if title is not None and title in values:
                    xml, n = _rewrite_sheet(data.decode("utf-8"), values[title], title)
                    written += n
                    data = xml.encode("utf-8")
                zout.writestr(item, data)
        if written != expected:
            raise CacheError(f"wrote {written} cached values of {expected} formula cells")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return written
