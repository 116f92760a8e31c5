"""``rocketsheet calc``: recalculate a workbook headlessly and report or store the values.

:func:`calculate` gives every formula cell's recomputed value; :func:`as_json`, :func:`as_csv`
and :func:`as_text` present them; :func:`write_with_cached_values` writes a copy of the
workbook whose formula cells carry the recomputed values as their cached values (what Excel
or LibreOffice would store after a recalculation), through a temporary file and a rename,
never over an existing file unless asked.
"""

from __future__ import annotations

import csv
import io
import json
import os
import re
import tempfile
import zipfile
from pathlib import Path

from ..engine.address import COLUMN_UPPER, ROW, cell_ref, col_index
from ..engine.core import evaluate
from ..engine.values import XlErr, number_text
from ..errors import OutputExists, SheetNotFound
from .cache import sheet_parts
from .safetext import FORMULA_START, terminal


def calculate(wb, sheet: str | None = None, engine: str = "auto"):
    """(evaluation, {(sheet title, row, col): value}) of every formula cell, in sheet and row
    order; ``sheet`` limits it to one sheet (case-insensitive)."""
    if sheet is not None and wb.sheet(sheet) is None:
        raise SheetNotFound(f"no sheet named {sheet!r}; the sheets are "
                            + ", ".join(repr(t) for t in wb.sheets))
    ev = evaluate(wb, engine)
    out = {}
    for title, sd in wb.sheets.items():
        if sheet is not None and title.lower() != sheet.lower():
            continue
        for (r, c) in sorted(sd.formulas):
            out[(title, r, c)] = ev.get(title, r, c)
    return ev, out


def json_value(v):
    """A value as JSON shows it: numbers, text, booleans; errors as their Excel text;
    blanks as null."""
    if isinstance(v, XlErr):
        return v.code
    if isinstance(v, float) and v == int(v) and abs(v) < 2**53:
        return int(v)
    return v


def as_json(values: dict) -> str:
    return json.dumps({f"{t}!{cell_ref(r, c)}": json_value(v)
                       for (t, r, c), v in values.items()}, indent=1, ensure_ascii=False)


def _csv_safe(text: str) -> str:
    """A field a spreadsheet will not read as a formula (OWASP's CSV-injection rule, as
    safetext states it). The text is otherwise kept whole: a cell's value may be long or
    hold newlines, which CSV carries."""
    s = text.strip()
    return "'" + s if s.startswith(FORMULA_START) else s


def _display(v) -> str:
    if v is None:
        return ""
    if isinstance(v, XlErr):
        return v.code
    if isinstance(v, bool):
        return "TRUE" if v else "FALSE"
    if isinstance(v, float):
        return repr(v) if v != int(v) or abs(v) >= 1e15 else number_text(v)
    return str(v)


def as_csv(values: dict) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["sheet", "cell", "value"])
    for (t, r, c), v in values.items():
        text = _display(v)
        if isinstance(v, float):
            w.writerow([_csv_safe(t), cell_ref(r, c), text])     # a number is not a formula
        else:
            w.writerow([_csv_safe(t), cell_ref(r, c), _csv_safe(text)])
    return buf.getvalue()


def as_text(values: dict) -> str:
    """One line a cell: sheet and text made printable by safetext.terminal (a student's
    escape sequences and control characters never reach the terminal)."""
    return "\n".join(f"{terminal(t, 60)}!{cell_ref(r, c)}\t{terminal(_display(v), 200)}"
                     for (t, r, c), v in values.items())


# ------------------------------------------------------------------------------------------
# A copy with cached values.


_C = re.compile(r"<((?:\w+:)?)c\b([^>]*?)(/>|>(.*?)</(?:\w+:)?c>)", re.S)
_R = re.compile(rf'\br="({COLUMN_UPPER})({ROW})"')
_T = re.compile(r'\s+t="[^"]*"')
_V = re.compile(r"<(?:\w+:)?v\s*/>|<(?:\w+:)?v>.*?</(?:\w+:)?v>", re.S)
_F = re.compile(r"<(?:\w+:)?f\b")
_IS = re.compile(r"<(?:\w+:)?is>.*?</(?:\w+:)?is>", re.S)


def _escape(s: str) -> str:
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _cached(v, prefix):
    if isinstance(v, XlErr):
        return "e", _escape(v.code)
    if isinstance(v, bool):
        return "b", "1" if v else "0"
    if isinstance(v, float):
        return None, repr(v)
    if v is None:
        return None, "0"
    return "str", _escape(_CONTROL_XML.sub("", str(v)))


_CONTROL_XML = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f]")


def _rewrite_sheet(xml: str, values: dict) -> str:
    def sub(m):
        prefix, attrs, tail, inner = m.groups()
        if inner is None or not _F.search(inner):
            return m.group(0)
        rm = _R.search(attrs)
        if rm is None:
            return m.group(0)
        key = (int(rm.group(2)), col_index(rm.group(1)))
        if key not in values:
            return m.group(0)
        kind, text = _cached(values[key], prefix)
        attrs = _T.sub("", attrs)
        if kind:
            attrs += f' t="{kind}"'
        inner = _IS.sub("", _V.sub("", inner))
        return f"<{prefix}c{attrs}>{inner}<{prefix}v>{text}</{prefix}v></{prefix}c>"
    return _C.sub(sub, xml)


def write_with_cached_values(src: Path, wb, ev, out: Path, force: bool = False) -> Path:
    """Write a copy of ``src`` whose formula cells cache the recomputed values."""
    src, out = Path(src), Path(out)
    if out.exists() and out.resolve() == src.resolve():
        raise OutputExists(f"{out} is the input workbook; write the copy elsewhere")
    if out.exists() and not force:
        raise OutputExists(f"{out} exists; use --force to overwrite it")
    if out.exists() and out.is_dir():
        raise OutputExists(f"{out} is a directory")
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    os.close(fd)
    try:
        with zipfile.ZipFile(src) as zin, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
            parts = sheet_parts(zin)
            by_part = {}
            for title, part in parts.items():
                if title in wb.sheets:
                    by_part[part] = {k: ev.get(title, *k) for k in wb.sheets[title].formulas}
            for item in zin.infolist():
                data = zin.read(item.filename)
                if item.filename in by_part:
                    data = _rewrite_sheet(data.decode("utf-8"), by_part[item.filename]) \
                        .encode("utf-8")
                elif item.filename == "xl/calcChain.xml":
                    pass
                zout.writestr(item, data)
        os.replace(tmp, out)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return out
