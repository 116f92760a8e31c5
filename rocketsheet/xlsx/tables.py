"""Excel tables (ListObjects): the ``xl/tables/tableN.xml`` parts a worksheet's relationships
name, read into :class:`~rocketsheet.engine.structured.TableDef` (name, rectangle, header and
totals rows, column names), so the formulas' structured references can be resolved."""

from __future__ import annotations

from ..engine.address import parse_range
from ..engine.structured import TableDef
from .sheet import _local, decode_escapes

#: more tables than any workbook a student makes; a crafted file's thousands are ignored
MAX_TABLES = 1000


def read_tables(z, names: set, sheet_list, rels_of, parse_part) -> list[TableDef]:
    """The tables of every worksheet in ``sheet_list`` ((title, part) pairs); a table part
    that cannot be read is left out (its references are then #REF!)."""
    out: list[TableDef] = []
    for title, part in sheet_list:
        for kind, target in rels_of(z, part, names).values():
            if kind != "table" or target not in names or len(out) >= MAX_TABLES:
                continue
            t = _read_table(z, target, title, parse_part)
            if t is not None:
                out.append(t)
    return out


def _read_table(z, part, title, parse_part) -> TableDef | None:
    found: dict = {"columns": []}

    def start(tag, a):
        t = _local(tag)
        if t == "table":
            found.update(name=a.get("displayName") or a.get("name") or "", ref=a.get("ref", ""),
                         header=a.get("headerRowCount", "1"),
                         totals=a.get("totalsRowCount", "0"))
        elif t == "tableColumn":
            found["columns"].append(decode_escapes(a.get("name", "")))
    parse_part(z, part, start)
    try:
        _, r1, c1, r2, c2 = parse_range(found.get("ref", ""))
        header, totals = int(found.get("header", 1)), int(found.get("totals", 0))
    except ValueError:
        return None
    r1, r2, c1, c2 = min(r1, r2), max(r1, r2), min(c1, c2), max(c1, c2)
    if not found.get("name") or len(found["columns"]) != c2 - c1 + 1 or \
            header not in (0, 1) or totals not in (0, 1):
        return None
    return TableDef(found["name"], title, r1, c1, r2, c2, tuple(found["columns"]),
                    header, totals)


def resolve_structured(tables: list, sheets: dict, names: dict, local: dict) -> None:
    """Every formula's and defined name's structured references as A1 references, in place
    (``sheets``: title -> SheetData; ``names``, ``local``: name -> text)."""
    from ..engine.structured import Tables
    book = Tables(tables)      # none: a reference to a table is then #REF!
    # with no table only a "[" is one (most workbooks: one test per formula, no call)
    named = bool(book.by_name)
    for title, sd in sheets.items():
        for (r, c), text in sd.formulas.items():
            if (named or "[" in text) and book.mentioned(text):
                sd.formulas[(r, c)] = book.rewrite(text, title, r, c)
    for d in (names, local):
        for k, text in d.items():
            if book.mentioned(text):
                d[k] = book.rewrite(text, None)
