"""Cached values: each formula cell's value written into the file, as Excel writes it.

A writer that does not compute (openpyxl) saves a formula cell as ``<c r="B8"><f>...</f><v/></c>``:
a reader that does not recalculate (a file preview, ``pandas.read_excel``, openpyxl with
``data_only=True``) then shows an empty cell. This module is the one writer of cached values,
used by ``build`` (the fast engine's values of a built workbook) and ``calc -o`` (a copy of any
workbook with its recomputed values): each formula cell gets its value, ``<v>114.283...</v>``
for a number, ``t="str"`` for text, ``t="b"`` for a boolean, ``t="e"`` for an error, by the
one set of rules of :func:`xml_value`. The formulas stay, and so does the workbook's
full-recalculation flag, so a spreadsheet program still recomputes everything on load.
"""

from __future__ import annotations

import posixpath
import re
import zipfile
from pathlib import Path

from ..engine.address import COLUMN_UPPER, ROW, col_index
from ..errors import CacheError
from .atomic import staged
from .xmlparser import parse

#: Characters XML 1.0 cannot hold, even escaped: a text value loses them.
_NOT_XML = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f]")


def _escape(s: str) -> str:
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def xml_value(value) -> tuple[str | None, str]:
    """(cell type attribute, <v> text) of one computed value, as Excel stores it: a number
    (an integer without a decimal point, else the shortest text that reads back to the same
    float), text, a boolean as 1/0, an error; a blank as 0, as Excel caches a formula that
    reads an empty cell; a number that is not finite is #NUM!."""
    if isinstance(value, bool):
        return "b", "1" if value else "0"
    if value is None:
        return None, "0"
    if isinstance(value, (int, float)):
        x = float(value)
        if x - x != 0.0:
            return "e", "#NUM!"
        if x == int(x) and abs(x) < 1e15:
            return None, str(int(x))
        return None, repr(x)
    if isinstance(value, str):
        return "str", _escape(_NOT_XML.sub("", value))
    code = getattr(value, "code", None)   # an error value (engine.values.XlErr)
    if isinstance(code, str) and code.startswith("#"):
        return "e", _escape(code)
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


# ------------------------------------------------------------------------------------------
# One worksheet part: every cell (any writer's, any namespace prefix) whose children include a
# formula gets the value, its old <v> and inline string replaced.

_C = re.compile(r"<((?:\w+:)?)c\b([^>]*?)(/>|>(.*?)</(?:\w+:)?c>)", re.S)
_R = re.compile(rf'\br="({COLUMN_UPPER})({ROW})"')
_T = re.compile(r'\s+t="[^"]*"')
_V = re.compile(r"<(?:\w+:)?v\s*/>|<(?:\w+:)?v>.*?</(?:\w+:)?v>", re.S)
_F = re.compile(r"<(?:\w+:)?f\b")
_IS = re.compile(r"<(?:\w+:)?is>.*?</(?:\w+:)?is>", re.S)


def rewrite_sheet(xml: str, values: dict) -> tuple[str, int, int]:
    """The part with each formula cell's cached value from ``values`` ({(row, col): value};
    cells without one are left as they are), the number of cells written and the number of
    formula cells left without a value."""
    written = missing = 0

    def sub(m):
        nonlocal written, missing
        prefix, attrs, tail, inner = m.groups()
        if inner is None or not _F.search(inner):
            return m.group(0)
        rm = _R.search(attrs)
        if rm is None:
            missing += 1
            return m.group(0)
        key = (int(rm.group(2)), col_index(rm.group(1)))
        if key not in values:
            missing += 1
            return m.group(0)
        kind, text = xml_value(values[key])
        attrs = _T.sub("", attrs)
        if kind:
            attrs += f' t="{kind}"'
        inner = _IS.sub("", _V.sub("", inner))
        written += 1
        return f"<{prefix}c{attrs}>{inner}<{prefix}v>{text}</{prefix}v></{prefix}c>"
    return _C.sub(sub, xml), written, missing


def copy_with_cached_values(src: Path, dst: Path, values: dict[str, dict],
                            complete: bool = False) -> int:
    """Copy the workbook ``src`` to ``dst`` with the cached values of ``values`` ({sheet title:
    {(row, col): value}}); returns the number of cells written. ``complete``: every formula
    cell of those sheets must get a value, and every value its cell (CacheError)."""
    written = missing = 0
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        parts = {member: title for title, member in sheet_parts(zin).items()}
        for item in zin.infolist():
            data = zin.read(item.filename)
            title = parts.get(item.filename)
            if title is not None and title in values:
                xml, n, lacking = rewrite_sheet(data.decode("utf-8"), values[title])
                written += n
                missing += lacking
                data = xml.encode("utf-8")
            zout.writestr(item, data)
    expected = sum(len(v) for v in values.values())
    if complete and (missing or written != expected):
        raise CacheError(f"wrote {written} cached values of {expected} formula cells"
                         + (f"; {missing} formula cell(s) without a value" if missing else ""))
    return written


def write_cached_values(path: str | Path, values: dict[str, dict]) -> int:
    """Write ``values`` (``{sheet title: {(row, col): value}}``) into the formula cells of the
    workbook at ``path``, in place (xlsx.atomic). Every formula cell must have a value, and
    every value its cell; returns the number of cells written."""
    path = Path(path)
    with staged(path, prefix=f".{path.name}.", suffix=".cache") as tmp:
        return copy_with_cached_values(path, tmp, values, complete=True)
